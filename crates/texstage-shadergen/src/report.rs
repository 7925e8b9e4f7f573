//! Why the key looks the way it does: every piece of state the setup wrote
//! that the key drops, named with its stage and the reason (for
//! `texstage explain`).

use std::fmt;

use texstage_model::setup::StateRef;
use texstage_model::stage::{ArgSource, TextureOp};
use texstage_model::{StageSetup, MAX_STAGES};

use crate::key::{KeyStage, ShaderKey, StageTexture};

/// One piece of written state the shader does not model.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Dropped {
    /// The state, e.g. `stage 3 COLOROP`.
    pub state: String,
    /// Why it cannot change the pixel.
    pub reason: String,
}

impl fmt::Display for Dropped {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.state, self.reason)
    }
}

const ARG_NAMES: [[&str; 3]; 2] = [
    ["COLORARG0", "COLORARG1", "COLORARG2"],
    ["ALPHAARG0", "ALPHAARG1", "ALPHAARG2"],
];

/// Why a combiner's op and arguments are dropped when it reads TEXTURE and
/// no texture is bound ([`crate::key::UnboundRewrite`]).
const UNBOUND_REASON: &str =
    "the op takes TEXTURE and no texture is bound, so the combiner runs as SELECTARG1(CURRENT) (wined3d is_invalid_op)";

/// Which combiners of the written `stage` its key stage `ks` runs as
/// SELECTARG1(CURRENT) for want of a texture: a stage that reads TEXTURE
/// samples a bound texture, so anything else means nothing was bound.
fn unbound_rewrite(stage: &texstage_model::Stage, ks: &KeyStage) -> crate::key::UnboundRewrite {
    let bound = matches!(ks.texture, StageTexture::Bound { .. });
    crate::key::as_run(stage, bound).1
}

/// Lists the state `setup` wrote (its origins) that `key` does not model.
pub fn dropped_state(setup: &StageSetup, key: &ShaderKey) -> Vec<Dropped> {
    let active = setup.active_stage_count();
    let mut out = Vec::new();
    let mut drop = |state: StateRef, reason: String| {
        out.push(Dropped {
            state: state.to_string(),
            reason,
        })
    };
    let key_stage = |n: usize| key.stages.iter().find(|s| usize::from(s.index) == n);
    for (&state, _) in setup.origins.iter() {
        let Some(n) = state.stage.map(usize::from) else {
            if state.name == "TEXTUREFACTOR" && !reads_tfactor(key) {
                drop(state, "no active stage reads TFACTOR".into());
            } else if state.name == "COLORKEYENABLE" && setup.render.color_key_enable && !key.color_key {
                drop(
                    state,
                    "no colour key applies: stage 0 has no 2D texture with a SetColorKey key (or is DISABLE or a bump stage)"
                        .into(),
                );
            } else if let Some(reason) = crate::post::dropped_render_state(state, &setup.render) {
                drop(state, reason);
            }
            continue;
        };
        if n >= MAX_STAGES {
            continue;
        }
        if n == active && state.name == "COLOROP" {
            continue; // the DISABLE that ends the cascade is modelled: it is where the shader stops
        }
        if n >= active {
            let reason = format!("the cascade ends at stage {active} (COLOROP = DISABLE)");
            drop(state, reason);
            continue;
        }
        let s = &setup.stages[n];
        let Some(ks) = key_stage(n) else {
            if state.name != "RESULTARG" {
                drop(state, format!("stage {n} writes TEMP and no stage reads TEMP"));
            } else {
                drop(state, "TEMP is never read, so the stage's result is dead".into());
            }
            continue;
        };
        let reason = match state.name {
            "ALPHAOP" | "ALPHAARG0" | "ALPHAARG1" | "ALPHAARG2" if ks.alpha.is_none() => {
                Some(if s.color.op.is_bump() {
                    format!("{} stage: its result is CURRENT unchanged", s.color.op.d3d_name())
                } else {
                    "DOTPRODUCT3 as the colour op writes alpha too".into()
                })
            }
            "COLOROP" | "COLORARG0" | "COLORARG1" | "COLORARG2" if unbound_rewrite(s, ks).color => {
                Some(UNBOUND_REASON.into())
            }
            "ALPHAOP" | "ALPHAARG0" | "ALPHAARG1" | "ALPHAARG2" if unbound_rewrite(s, ks).alpha => {
                Some(UNBOUND_REASON.into())
            }
            name => {
                let channel = ARG_NAMES.iter().position(|names| names.contains(&name));
                match channel {
                    Some(c) => {
                        let slot = ARG_NAMES[c].iter().position(|&a| a == name).unwrap_or(0);
                        let op = if c == 0 { s.color.op } else { s.alpha.op };
                        (!op.reads_args()[slot]).then(|| format!("{} does not read ARG{slot}", op.d3d_name()))
                    }
                    None => match name {
                        "COLORKEY" if n != 0 => {
                            Some("only stage 0's texture is colour keyed (Wine keys texture 0)".into())
                        }
                        "COLORKEY" if !key.color_key => {
                            Some("COLORKEYENABLE is FALSE, or stage 0 has no 2D texture to key".into())
                        }
                        "TEXTURE" if ks.texture == StageTexture::None => {
                            Some("no argument of the stage reads TEXTURE, so nothing is bound".into())
                        }
                        "TEXCOORDINDEX"
                        | "ADDRESSU"
                        | "ADDRESSV"
                        | "ADDRESSW"
                        | "BORDERCOLOR"
                        | "MAGFILTER"
                        | "MINFILTER"
                        | "MIPFILTER"
                        | "MIPMAPLODBIAS"
                        | "MAXMIPLEVEL"
                        | "MAXANISOTROPY"
                        | "TEXTURETRANSFORMFLAGS"
                        | "TEXTURETRANSFORM"
                            if ks.texture == StageTexture::None =>
                        {
                            Some("the stage samples no texture".into())
                        }
                        "TEXTURETRANSFORMFLAGS" | "TEXTURETRANSFORM"
                            if ks.texture == StageTexture::Unbound =>
                        {
                            Some("no texture is bound, so no coordinate is sampled".into())
                        }
                        "TEXTURETRANSFORMFLAGS" if ks.transform.is_none() && s.transform.count() > 0 => Some(
                            "an unprojected COUNT2+ with the identity matrix leaves (u, v) unchanged".into(),
                        ),
                        "TEXTURETRANSFORM" if s.transform.count() == 0 => {
                            Some("TEXTURETRANSFORMFLAGS is DISABLE, so the matrix is not applied".into())
                        }
                        "TEXTURETRANSFORM" if !ks.transform.is_some_and(|t| t.matrix) => {
                            Some("the matrix is the identity".into())
                        }
                        // Sampler states that change nothing (samplers are Vulkan objects, not shader code).
                        "ADDRESSW" => Some("2D textures have no w coordinate".into()),
                        "BORDERCOLOR" if !setup.samplers[n].uses_border() => {
                            Some("neither ADDRESSU nor ADDRESSV is BORDER".into())
                        }
                        "MAXMIPLEVEL" if !setup.samplers[n].uses_mips() => {
                            Some("MIPFILTER is NONE: only the full-size image is sampled".into())
                        }
                        "MAXANISOTROPY" => Some("anisotropic filtering is read as LINEAR".into()),
                        "BUMPENVMAT00" | "BUMPENVMAT01" | "BUMPENVMAT10" | "BUMPENVMAT11"
                            if !s.color.op.is_bump() =>
                        {
                            Some("only a BUMPENVMAP(LUMINANCE) stage uses its matrix".into())
                        }
                        "BUMPENVLSCALE" | "BUMPENVLOFFSET"
                            if s.color.op != TextureOp::BumpEnvMapLuminance =>
                        {
                            Some("only a BUMPENVMAPLUMINANCE stage uses it".into())
                        }
                        "CONSTANT"
                            if !ks.color.reads(ArgSource::Constant)
                                && !ks.alpha.is_some_and(|a| a.reads(ArgSource::Constant)) =>
                        {
                            Some("no argument of the stage reads CONSTANT".into())
                        }
                        _ => None,
                    },
                }
            }
        };
        if let Some(reason) = reason {
            drop(state, reason);
        }
    }
    out
}

fn reads_tfactor(key: &ShaderKey) -> bool {
    key.reads(ArgSource::TFactor)
        || key.stages.iter().any(|s| {
            s.color.op == TextureOp::BlendFactorAlpha
                || s.alpha.is_some_and(|a| a.op == TextureOp::BlendFactorAlpha)
        })
}

/// What the key models, one line per active stage, in words, then one
/// line per thing done after the cascade.
pub fn modelled_stages(key: &ShaderKey) -> Vec<String> {
    let exact = match key.tier {
        crate::key::Tier::Exact(p) => Some(p),
        _ => None,
    };
    let mut lines: Vec<String> = key
        .stages
        .iter()
        .map(|s| {
            let mut line = format!(
                "stage {}: colour {}",
                s.index,
                crate::key::combiner_text(&s.color)
            );
            match &s.alpha {
                Some(a) if a.op == TextureOp::Disable => line.push_str(", alpha kept (ALPHAOP = DISABLE)"),
                Some(a) => line.push_str(&format!(", alpha {}", crate::key::combiner_text(a))),
                None if s.color.op.is_bump() => line.push_str(", result = CURRENT unchanged (bump stage)"),
                None => line.push_str(", alpha written by DOTPRODUCT3"),
            }
            if s.result == texstage_model::ResultTarget::Temp {
                line.push_str(", writes TEMP (read later)");
            }
            match s.texture {
                StageTexture::None => {}
                StageTexture::Bound { texcoord } => {
                    let kind = if s.cube { "cube texture" } else { "texture" };
                    if s.texgen == texstage_model::texgen::TexGen::PassThru {
                        line.push_str(&format!(", samples its {kind} with set {texcoord}"))
                    } else {
                        let g = s.texgen.d3d_name();
                        line.push_str(&format!(", samples its {kind} with D3DTSS_TCI_{g} (per vertex)"))
                    }
                }
                StageTexture::Unbound => {
                    line.push_str(", samples implicitly with no texture bound: (0,0,0,1)")
                }
            }
            if let Some(lum) = s.bumped_by_previous {
                line.push_str(if lum {
                    ", coordinates bumped + luminance"
                } else {
                    ", coordinates bumped"
                });
            }
            if let Some(sampler) = &s.exact_sampler {
                line.push_str(&format!(", filtered by hand ({sampler}, level 0)"));
            }
            if let Some(t) = s.transform {
                if t.matrix && exact.is_some() {
                    line.push_str(", texture matrix (fragment shader, f32 per pixel)");
                } else if t.matrix {
                    line.push_str(", texture matrix (vertex shader)");
                }
                line.push_str(&format!(", COUNT{}", t.count));
                if t.projected {
                    line.push_str(&format!(" PROJECTED (divides by component {})", t.count));
                }
            }
            line
        })
        .collect();
    if key.color_key {
        lines.insert(
            0,
            "before the cascade: a pixel whose stage-0 texel lies in the texture's source colour key \
             (COLORKEYENABLE) is discarded"
                .to_string(),
        );
    }
    match exact {
        Some(p) => lines.extend(modelled_exact(key, &p)),
        None => lines.extend(crate::post::modelled_post(&key.post)),
    }
    lines
}

/// The exact tier's arithmetic, post-cascade and framebuffer in words
/// (docs/tiers.md, "exact").
fn modelled_exact(key: &ShaderKey, p: &crate::exact::ExactPrecision) -> Vec<String> {
    use texstage_model::post_cascade::FogFormula;
    let (lo, hi) = p.op_range();
    let mut out = vec![format!(
        "exact tier: integers on the 1/255 scale, every op's result clamped to [{lo}, {hi}], \
         bilinear weights of {} bits, bump matrix of {} bits; CURRENT leaves clamped to [0, 255]",
        p.weight_bits(),
        p.bump_bits()
    )];
    if key.post.specular_add {
        out.push("after the cascade: specular rgb added (SPECULARENABLE), clamped to [0, 255]".into());
    }
    if key.post.fog == Some(FogFormula::SpecularAlpha) {
        out.push("then vertex fog: factor = the specular alpha, in integers".into());
    }
    if let Some(func) = key.post.alpha_test {
        out.push(format!(
            "then the alpha test: discard unless alpha {} ALPHAREF",
            func.d3d_name()
        ));
    }
    let fb = match &key.framebuffer {
        Some(fb) => fb.to_string(),
        None => format!(
            "none given with the key, so {} (as for an unblended A8R8G8B8 target)",
            crate::exact::KeyFramebuffer::DEFAULT
        ),
    };
    out.push(format!(
        "the framebuffer, in the shader: {fb}{}; the levels are written to an R8G8B8A8_UINT target",
        if key.dither.is_some() {
            ", dithered after the blend"
        } else {
            ""
        }
    ));
    out
}

/// The number of instructions in a SPIR-V module (after the 5-word header);
/// `None` if the word stream is malformed.
pub fn spirv_instruction_count(words: &[u32]) -> Option<usize> {
    let mut i = 5;
    let mut count = 0;
    while i < words.len() {
        let len = (words[i] >> 16) as usize;
        if len == 0 {
            return None;
        }
        i += len;
        count += 1;
    }
    (i == words.len()).then_some(count)
}
