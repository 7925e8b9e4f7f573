//! Writes the exact tier's GLSL (docs/tiers.md, "exact") for a
//! [`ShaderKey`]: the cascade on `ivec4` integers (x meaning x/255)
//! calling `shaders/texstage_exact.glsl`, each stage sampled by hand
//! ([`crate::exact_sample`]), then the post-cascade and the framebuffer
//! (the blend against the previous pass's levels, the dither, the stored
//! levels) in integers; declarations for exactly what the body used, as
//! [`crate::glsl`] does for the float tiers, whose code this module leaves
//! alone.

use std::collections::BTreeSet;
use std::fmt::Write as _;

use texstage_model::post_cascade::{Blend, BlendOp, CompareFunc, FogFormula};
use texstage_model::setup::StateRef;
use texstage_model::stage::{Arg, ArgSource, ResultTarget, TextureOp};
use texstage_model::texgen::TexGen;

use crate::exact::{ExactPrecision, KeyFramebuffer};
use crate::glsl::GeneratedGlsl;
use crate::interface::{
    OutputKind, SamplerSlot, SamplerView, ShaderInput as _, ShaderInterface, UniformSlot, VertexInput,
    PREVIOUS_TARGET_BINDING,
};
use crate::key::{KeyCombiner, KeyStage, ShaderKey};
use crate::GenError;

/// A register the shader converts to integers once, ahead of the cascade.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub(crate) enum Register {
    /// `q(diffuse, 255, 0, 255)`.
    Diffuse,
    /// `q(specular, 255, 0, 255)`.
    Specular,
    /// TFACTOR's bytes.
    TFactor,
    /// Stage n's CONSTANT bytes.
    Constant(u8),
}

/// What the body used, declared ahead of it.
#[derive(Default)]
pub(crate) struct Needs {
    pub varyings: BTreeSet<VertexInput>,
    pub uniforms: BTreeSet<UniformSlot>,
    /// Stages whose texture is bound at `1 + stage`.
    pub samplers: BTreeSet<u8>,
    pub registers: BTreeSet<Register>,
    pub temp: bool,
    /// CURRENT is read before the cascade has written it: it starts as DIFFUSE.
    pub initial_current: bool,
    /// The previous pass's levels are read (the framebuffer blends).
    pub reads_target: bool,
}

/// The exact tier's body writer.
pub(crate) struct Writer<'k> {
    pub key: &'k ShaderKey,
    pub needs: Needs,
    pub body: String,
    /// `cur` has been written in all four lanes.
    current_written: bool,
}

impl Writer<'_> {
    pub(crate) fn uniform(&mut self, slot: UniformSlot) -> String {
        self.needs.uniforms.insert(slot);
        format!("u.{}", slot.member())
    }

    pub(crate) fn varying(&mut self, input: VertexInput) -> String {
        self.needs.varyings.insert(input);
        input.varying()
    }

    fn register(&mut self, r: Register) -> String {
        self.needs.registers.insert(r);
        match r {
            Register::Diffuse => {
                self.needs.varyings.insert(VertexInput::Diffuse);
                "r_diffuse".into()
            }
            Register::Specular => {
                self.needs.varyings.insert(VertexInput::Specular);
                "r_specular".into()
            }
            Register::TFactor => {
                self.needs.uniforms.insert(UniformSlot::TFactor);
                "r_tfactor".into()
            }
            Register::Constant(n) => {
                self.needs.uniforms.insert(UniformSlot::Constant(n));
                format!("r_constant{n}")
            }
        }
    }

    pub(crate) fn read_current(&mut self) {
        if !self.current_written {
            self.needs.initial_current = true;
        }
    }

    fn source(&mut self, stage: &KeyStage, source: ArgSource) -> String {
        match source {
            ArgSource::Diffuse => self.register(Register::Diffuse),
            ArgSource::Specular => self.register(Register::Specular),
            ArgSource::Current => {
                self.read_current();
                // After a PREMODULATE stage, this stage reads m(cur, t).
                if stage.premodulated != (false, false) {
                    format!("cur_pm{}", stage.index)
                } else {
                    "cur".into()
                }
            }
            ArgSource::Temp => {
                self.needs.temp = true;
                "tmp".into()
            }
            ArgSource::TFactor => self.register(Register::TFactor),
            ArgSource::Constant => self.register(Register::Constant(stage.index)),
            ArgSource::Texture => format!("t{}", stage.index),
        }
    }

    /// An argument after its modifiers: COMPLEMENT (255 − x), then ALPHAREPLICATE.
    fn arg(&mut self, stage: &KeyStage, arg: Arg) -> String {
        let mut e = self.source(stage, arg.source);
        if arg.complement {
            e = format!("tsx_complement({e})");
        }
        if arg.alpha_replicate {
            e = format!("{e}.aaaa");
        }
        e
    }

    fn combiner(&mut self, stage: &KeyStage, c: &KeyCombiner) -> String {
        let mut args = Vec::new();
        for a in c.read_args() {
            args.push(self.arg(stage, a));
        }
        let args = args.join(", ");
        // α is the raw register's alpha (no modifier).
        let mut blend = |src: ArgSource, f: &str| {
            let s = self.source(stage, src);
            format!("tsx_{f}({args}, {s}.a)")
        };
        match c.op {
            TextureOp::BlendDiffuseAlpha => blend(ArgSource::Diffuse, "blend"),
            TextureOp::BlendTextureAlpha => blend(ArgSource::Texture, "blend"),
            TextureOp::BlendFactorAlpha => blend(ArgSource::TFactor, "blend"),
            TextureOp::BlendCurrentAlpha => blend(ArgSource::Current, "blend"),
            TextureOp::BlendTextureAlphaPm => blend(ArgSource::Texture, "blendpm"),
            // PREMODULATE outputs ARG1; the next stage's CURRENT reads see m(cur, t).
            TextureOp::PreModulate => format!("tsx_selectarg1({args})"),
            op => format!("tsx_{}({args})", op.d3d_name().to_ascii_lowercase()),
        }
    }

    fn stage(&mut self, i: usize, st: &KeyStage) {
        let n = st.index;
        let _ = writeln!(
            self.body,
            "    // stage {n}: {}",
            crate::key::combiner_text(&st.color)
        );
        let bump = st.bumped_by_previous.and_then(|lum| {
            let prev = self.key.stages.get(i.checked_sub(1)?)?;
            Some((prev.index, lum))
        });
        self.sample(st, bump);
        if n == 0 && self.key.color_key {
            let lo = self.uniform(UniformSlot::ColorKeyLow);
            let hi = self.uniform(UniformSlot::ColorKeyHigh);
            let _ = writeln!(
                self.body,
                "    if (tsx_color_keyed(t0, {lo}, {hi})) discard; // source colour key"
            );
        }
        let (rgb, alpha) = st.premodulated;
        if rgb || alpha {
            self.read_current();
            let pick = |on: bool, lanes: &str| {
                if on {
                    format!("tsx_m(cur, t{n}).{lanes}")
                } else {
                    format!("cur.{lanes}")
                }
            };
            let _ = writeln!(
                self.body,
                "    ivec4 cur_pm{n} = ivec4({}, {}); // after PREMODULATE: m(cur, t)",
                pick(rgb, "rgb"),
                pick(alpha, "a")
            );
        }
        if st.color.op.is_bump() {
            // The bump stage's own result is CURRENT unchanged.
            return;
        }
        let writes_current = st.result == ResultTarget::Current;
        let dst = match st.result {
            ResultTarget::Current => "cur",
            ResultTarget::Temp => {
                self.needs.temp = true;
                "tmp"
            }
        };
        let color = self.combiner(st, &st.color);
        match &st.alpha {
            None => {
                let _ = writeln!(self.body, "    {dst} = {color};");
            }
            Some(a) if a.op == TextureOp::Disable => {
                // ALPHAOP=DISABLE keeps the destination's previous alpha.
                if writes_current {
                    self.read_current();
                }
                let _ = writeln!(self.body, "    {dst}.rgb = ({color}).rgb;");
                return;
            }
            Some(a) => {
                let alpha = self.combiner(st, a);
                let _ = writeln!(self.body, "    {dst} = ivec4(({color}).rgb, ({alpha}).a);");
            }
        }
        if writes_current {
            self.current_written = true;
        }
    }

    /// After the cascade, in Direct3D's order: the specular add, vertex
    /// fog, the alpha test, all in integers on the clamped CURRENT.
    fn post_cascade(&mut self) {
        let post = self.key.post;
        if post.is_empty() {
            return;
        }
        let _ = writeln!(self.body, "    // after the cascade: {post}");
        if post.specular_add {
            let s = self.register(Register::Specular);
            let _ = writeln!(self.body, "    cur.rgb = tsx_specular_add(cur.rgb, {s});");
        }
        if post.fog == Some(FogFormula::SpecularAlpha) {
            let s = self.register(Register::Specular);
            let c = self.uniform(UniformSlot::FogColor);
            let _ = writeln!(
                self.body,
                "    cur.rgb = tsx_fog(cur.rgb, tsx_bytes({c}).rgb, {s}.a); // vertex fog"
            );
        }
        if let Some(func) = post.alpha_test {
            let r = self.uniform(UniformSlot::AlphaRef);
            let r = format!("int({r}.x)");
            let fails = match func {
                CompareFunc::Never => "true".to_string(),
                CompareFunc::Less => format!("cur.a >= {r}"),
                CompareFunc::Equal => format!("cur.a != {r}"),
                CompareFunc::LessEqual => format!("cur.a > {r}"),
                CompareFunc::Greater => format!("cur.a <= {r}"),
                CompareFunc::NotEqual => format!("cur.a == {r}"),
                CompareFunc::GreaterEqual => format!("cur.a < {r}"),
                CompareFunc::Always => "false".to_string(),
            };
            let _ = writeln!(
                self.body,
                "    if ({fails}) discard; // D3DRS_ALPHAFUNC {}",
                func.d3d_name()
            );
        }
    }

    /// The framebuffer: the pixel blended in integers against the previous
    /// pass's levels read as bytes (e(L)), then stored as the target's
    /// levels, dithered where the card dithers.
    fn framebuffer(&mut self, fb: &KeyFramebuffer) {
        let _ = writeln!(self.body, "    // the framebuffer: {fb}");
        let [r, g, b, a] = fb.bits;
        let _ = writeln!(self.body, "    const ivec4 tsx_bits = ivec4({r}, {g}, {b}, {a});");
        let _ = writeln!(self.body, "    ivec4 px = cur;");
        if let Some(blend) = fb.blend {
            self.needs.reads_target = true;
            let bf = if blend.src.reads_blend_factor() || blend.dst.reads_blend_factor() {
                format!("tsx_bytes({})", self.uniform(UniformSlot::BlendFactor))
            } else {
                "ivec4(0)".into()
            };
            let _ = writeln!(
                self.body,
                "    ivec4 dst = tsx_target_bytes(texelFetch(ts_target, ivec2(gl_FragCoord.xy), 0), tsx_bits);"
            );
            let _ = writeln!(
                self.body,
                "    px = tsx_blend_pixel(px, dst, {}, {}, {}, {bf});",
                blend_factor_constant(blend.src),
                blend_factor_constant(blend.dst),
                blend_op_constant(blend.op)
            );
        }
        let lanes = ["r", "g", "b", "a"];
        let stored: Vec<String> = match &self.key.dither {
            Some(d) => {
                let entries: Vec<String> = d.matrix.iter().map(u8::to_string).collect();
                let _ = writeln!(self.body, "    // ordered dither of the blended value: {d}");
                let _ = writeln!(
                    self.body,
                    "    const int ts_dither_matrix[{}] = int[]({});",
                    d.matrix.len(),
                    entries.join(", ")
                );
                let _ = writeln!(
                    self.body,
                    "    ivec2 ts_px = ivec2(floor(gl_FragCoord.xy)) % {};",
                    d.side
                );
                let _ = writeln!(
                    self.body,
                    "    int ts_m = ts_dither_matrix[ts_px.y * {} + ts_px.x];",
                    d.side
                );
                // Alpha is never dithered.
                (0..4)
                    .map(|c| match c {
                        3 => "tsx_store(px.a, tsx_bits.a)".to_string(),
                        _ => format!(
                            "tsx_store_dithered(px.{0}, tsx_bits.{0}, ts_m, {1})",
                            lanes[c], d.side
                        ),
                    })
                    .collect()
            }
            None => lanes
                .iter()
                .map(|l| format!("tsx_store(px.{l}, tsx_bits.{l})"))
                .collect(),
        };
        let _ = writeln!(self.body, "    o_levels = uvec4(ivec4({}));", stored.join(", "));
    }
}

/// The library's name for a blend factor (BOTH* are resolved by the key).
fn blend_factor_constant(b: Blend) -> &'static str {
    match b {
        Blend::Zero => "TSX_ZERO",
        Blend::One => "TSX_ONE",
        Blend::SrcColor => "TSX_SRCCOLOR",
        Blend::InvSrcColor => "TSX_INVSRCCOLOR",
        Blend::SrcAlpha | Blend::BothSrcAlpha => "TSX_SRCALPHA",
        Blend::InvSrcAlpha | Blend::BothInvSrcAlpha => "TSX_INVSRCALPHA",
        Blend::DestAlpha => "TSX_DESTALPHA",
        Blend::InvDestAlpha => "TSX_INVDESTALPHA",
        Blend::DestColor => "TSX_DESTCOLOR",
        Blend::InvDestColor => "TSX_INVDESTCOLOR",
        Blend::SrcAlphaSat => "TSX_SRCALPHASAT",
        Blend::BlendFactor => "TSX_BLENDFACTOR",
        Blend::InvBlendFactor => "TSX_INVBLENDFACTOR",
    }
}

fn blend_op_constant(op: BlendOp) -> &'static str {
    match op {
        BlendOp::Add => "TSX_OP_ADD",
        BlendOp::Subtract => "TSX_OP_SUBTRACT",
        BlendOp::RevSubtract => "TSX_OP_REVSUBTRACT",
        BlendOp::Min => "TSX_OP_MIN",
        BlendOp::Max => "TSX_OP_MAX",
    }
}

fn refused(at: StateRef, what: &'static str) -> GenError {
    GenError::ExactRefused { at, what }
}

/// What the exact tier refuses (docs/tiers.md, "exact"), as an error
/// located at the state that asks for it.
pub(crate) fn check_refusals(key: &ShaderKey) -> Result<(), GenError> {
    for st in &key.stages {
        let at = |name| StateRef::stage(st.index.into(), name);
        if st.texgen != TexGen::PassThru {
            return Err(refused(
                at("TEXCOORDINDEX"),
                "texture coordinate generation in the shader: the exact tier draws the host's \
                 per-vertex texgen (texstage_reference::frame::ReferenceDraw)",
            ));
        }
        if st.transform.is_some_and(|t| t.projected) {
            return Err(refused(
                at("TEXTURETRANSFORMFLAGS"),
                "D3DTTFF_PROJECTED: its divide has no exact model",
            ));
        }
        if let Some(s) = &st.exact_sampler {
            if s.mipmapped {
                return Err(refused(
                    at("MIPFILTER"),
                    "mipmapping (MIPFILTER not NONE): the level of detail is a log2 of derivatives \
                     no two drivers compute alike, so the tier reads level 0 only",
                ));
            }
            if s.min != s.mag {
                return Err(refused(
                    at("MINFILTER"),
                    "a MINFILTER other than MAGFILTER: choosing between them needs the level of detail",
                ));
            }
        }
    }
    if matches!(key.post.fog, Some(f) if f != FogFormula::SpecularAlpha) {
        return Err(refused(
            StateRef::render("FOGENABLE"),
            "fog of the pixel's depth (FOGTABLEMODE, or FOGVERTEXMODE, LINEAR, EXP or EXP2): \
             only vertex fog (the specular alpha) has an exact model",
        ));
    }
    Ok(())
}

/// Generates the exact tier's vertex and fragment shader for `key`.
pub(crate) fn generate(key: &ShaderKey, precision: &ExactPrecision) -> Result<GeneratedGlsl, GenError> {
    check_refusals(key)?;
    let mut w = Writer {
        key,
        needs: Needs::default(),
        body: String::new(),
        current_written: false,
    };
    for (i, st) in key.stages.iter().enumerate() {
        w.stage(i, st);
    }
    w.read_current();
    // CURRENT leaves the cascade clamped to [0, 255].
    let _ = writeln!(w.body, "    cur = tsx_output(cur);");
    w.post_cascade();
    let fb = key.framebuffer.unwrap_or(KeyFramebuffer::DEFAULT);
    w.framebuffer(&fb);
    if w.needs.initial_current {
        w.register(Register::Diffuse);
    }
    Ok(assemble(key, precision, w.needs, &w.body))
}

fn assemble(key: &ShaderKey, precision: &ExactPrecision, needs: Needs, body: &str) -> GeneratedGlsl {
    let crate::assembly::Sources {
        mut fs,
        mut vs,
        vs_body,
    } = crate::assembly::begin(key, &precision.defines(), &needs.varyings);
    let uniforms: Vec<UniformSlot> = needs.uniforms.iter().copied().collect();
    if !uniforms.is_empty() {
        fs.push_str(&crate::assembly::uniform_block(&uniforms));
    }
    let samplers: Vec<SamplerSlot> = needs
        .samplers
        .iter()
        .map(|&stage| SamplerSlot {
            binding: 1 + u32::from(stage),
            stage,
            view: if key.stages.iter().any(|st| st.index == stage && st.cube) {
                SamplerView::CubeLayers
            } else {
                SamplerView::Flat
            },
        })
        .collect();
    for s in &samplers {
        let ty = match s.view {
            SamplerView::CubeLayers => "sampler2DArray",
            _ => "sampler2D",
        };
        let _ = writeln!(
            fs,
            "layout(set = 0, binding = {}) uniform {ty} ts_tex{};",
            s.binding, s.stage
        );
    }
    if needs.reads_target {
        let _ = writeln!(
            fs,
            "layout(set = 0, binding = {PREVIOUS_TARGET_BINDING}) uniform usampler2D ts_target; // the previous pass's levels"
        );
    }
    let _ = writeln!(fs, "layout(location = 0) out uvec4 o_levels;\n\nvoid main() {{");
    for r in &needs.registers {
        let _ = match r {
            Register::Diffuse => writeln!(fs, "    ivec4 r_diffuse = tsx_color_in(v_diffuse);"),
            Register::Specular => writeln!(fs, "    ivec4 r_specular = tsx_color_in(v_specular);"),
            Register::TFactor => writeln!(fs, "    ivec4 r_tfactor = tsx_bytes(u.tfactor);"),
            Register::Constant(n) => writeln!(fs, "    ivec4 r_constant{n} = tsx_bytes(u.constant{n});"),
        };
    }
    if needs.initial_current {
        // CURRENT starts as the diffuse colour.
        let _ = writeln!(fs, "    ivec4 cur = r_diffuse;");
    } else {
        let _ = writeln!(fs, "    ivec4 cur;");
    }
    if needs.temp {
        // TEMP starts at (0, 0, 0, 0).
        let _ = writeln!(fs, "    ivec4 tmp = ivec4(0);");
    }
    fs.push_str(body);
    fs.push_str("}\n");
    let _ = write!(vs, "\nvoid main() {{\n{vs_body}}}\n");
    let mut vertex_inputs = vec![VertexInput::Position];
    vertex_inputs.extend(needs.varyings.iter().copied());
    GeneratedGlsl {
        vertex: vs,
        fragment: fs,
        interface: ShaderInterface {
            vertex_inputs,
            uniforms,
            samplers,
            output: OutputKind::Levels,
            reads_target: needs.reads_target,
        },
    }
}
