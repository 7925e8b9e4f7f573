//! The post-cascade part of the shader key: what the fragment shader does
//! after the last texture stage, normalised like the stage part (state that
//! cannot change the pixel is left out), and why written render state is
//! dropped (for `texstage explain`).
//!
//! Order (docs/sources.md d.15): the specular add (rgb
//! only, unclamped: the UNORM target clamps, docs/sources.md b.10 "Where clamping
//! happens"), then fog on rgb, then the alpha test. Blending and the colour
//! write mask are fixed-function pipeline state, not shader code: they are
//! in the renderer's pipeline key, never here.

use std::fmt;

use texstage_model::post_cascade::{Blend, CompareFunc, FogFormula, FogMode};
use texstage_model::setup::StateRef;
use texstage_model::RenderState;

/// What the shader does after the cascade.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct PostKey {
    /// `D3DRS_SPECULARENABLE` TRUE: rgb += specular.rgb.
    pub specular_add: bool,
    /// The fog factor's formula, when `D3DRS_FOGENABLE` is TRUE.
    pub fog: Option<FogFormula>,
    /// The alpha test's function, when `D3DRS_ALPHATESTENABLE` is TRUE and
    /// `D3DRS_ALPHAFUNC` is not ALWAYS.
    pub alpha_test: Option<CompareFunc>,
}

impl PostKey {
    /// The post-cascade key of `render`.
    pub fn new(render: &RenderState) -> Self {
        Self {
            specular_add: render.specular_enable,
            fog: render.fog(),
            alpha_test: render.alpha_test(),
        }
    }

    /// True when the shader does nothing after the cascade.
    pub fn is_empty(&self) -> bool {
        *self == PostKey::default()
    }
}

/// The lower-case name of a fog formula, as keys and the GLSL helpers spell it.
pub fn fog_name(f: FogFormula) -> &'static str {
    match f {
        FogFormula::SpecularAlpha => "vertex",
        FogFormula::Linear => "linear",
        FogFormula::Exp => "exp",
        FogFormula::Exp2 => "exp2",
    }
}

impl fmt::Display for PostKey {
    /// `spec+fog=linear+atest=greater`, or nothing when empty.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut parts = Vec::new();
        if self.specular_add {
            parts.push("spec".to_string());
        }
        if let Some(fog) = self.fog {
            parts.push(format!("fog={}", fog_name(fog)));
        }
        if let Some(func) = self.alpha_test {
            parts.push(format!("atest={}", func.d3d_name().to_ascii_lowercase()));
        }
        write!(f, "{}", parts.join("+"))
    }
}

/// The post-cascade key in words, one line per thing done (for `explain`).
pub fn modelled_post(key: &PostKey) -> Vec<String> {
    let mut out = Vec::new();
    if key.specular_add {
        out.push("after the cascade: specular rgb added (SPECULARENABLE), unclamped".to_string());
    }
    match key.fog {
        Some(FogFormula::SpecularAlpha) => {
            out.push("then fog: factor = interpolated specular alpha (vertex fog, FOGVERTEXMODE NONE)".into())
        }
        Some(f) => out.push(format!(
            "then fog: {} factor on the pixel depth z (gl_FragCoord.z)",
            fog_name(f).to_ascii_uppercase()
        )),
        None => {}
    }
    if let Some(func) = key.alpha_test {
        out.push(format!(
            "then the alpha test: discard unless round(alpha*255) {} ALPHAREF",
            func.d3d_name()
        ));
    }
    out
}

/// Why the render state `state` (written by the setup) cannot change the
/// pixel, or `None` when it can. `TEXTUREFACTOR` is handled by the caller.
pub fn dropped_render_state(state: StateRef, render: &RenderState) -> Option<String> {
    let fog = render.fog();
    let blend = render.blend();
    let reason = match state.name {
        "ALPHAREF" | "ALPHAFUNC" if !render.alpha_test_enable => "ALPHATESTENABLE is FALSE",
        "ALPHAREF" if render.alpha_func == CompareFunc::Always => "ALPHAFUNC ALWAYS passes every pixel",
        "ALPHAREF" if render.alpha_func == CompareFunc::Never => "ALPHAFUNC NEVER discards every pixel",
        "FOGCOLOR" | "FOGTABLEMODE" | "FOGVERTEXMODE" | "FOGSTART" | "FOGEND" | "FOGDENSITY"
            if !render.fog_enable =>
        {
            "FOGENABLE is FALSE"
        }
        "FOGVERTEXMODE" if render.fog_table_mode != FogMode::None => {
            "FOGTABLEMODE is not NONE, and table fog takes precedence over vertex fog"
        }
        "FOGSTART" | "FOGEND" if fog != Some(FogFormula::Linear) => "the fog is not LINEAR",
        "FOGDENSITY" if !matches!(fog, Some(FogFormula::Exp | FogFormula::Exp2)) => {
            "the fog is neither EXP nor EXP2"
        }
        "SRCBLEND" | "DESTBLEND" | "BLENDOP" | "BLENDFACTOR" if blend.is_none() => {
            "ALPHABLENDENABLE is FALSE"
        }
        "DESTBLEND" if matches!(render.src_blend, Blend::BothSrcAlpha | Blend::BothInvSrcAlpha) => {
            "SRCBLEND BOTHSRCALPHA/BOTHINVSRCALPHA sets the destination factor too"
        }
        "BLENDFACTOR" if !blend.is_some_and(|b| b.src.reads_blend_factor() || b.dst.reads_blend_factor()) => {
            "no blend factor is BLENDFACTOR or INVBLENDFACTOR"
        }
        _ => return None,
    };
    Some(reason.to_string())
}
