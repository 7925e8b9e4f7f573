//! Writes GLSL for a [`ShaderKey`]: the stage cascade as straight-line code
//! calling the tier's helper library, with declarations for exactly the
//! inputs the body used (collected while the body is written, then emitted
//! first, naga-style sections).

use crate::interface::ShaderInput as _;
use std::collections::{BTreeMap, BTreeSet};
use std::fmt::Write as _;

use texstage_model::stage::{Arg, ArgSource, ResultTarget, TextureOp};
use texstage_model::texgen::TexGen;

use crate::interface::{SamplerSlot, SamplerView, ShaderInterface, UniformSlot, VertexInput};
use crate::key::{KeyCombiner, KeyStage, ShaderKey, StageTexture, Tier};
use crate::GenError;

/// Generated GLSL sources and their interface.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct GeneratedGlsl {
    /// The vertex shader.
    pub vertex: String,
    /// The fragment shader.
    pub fragment: String,
    /// What the host binds.
    pub interface: ShaderInterface,
}

#[derive(Default)]
struct Needs {
    varyings: BTreeSet<VertexInput>,
    uniforms: BTreeSet<UniformSlot>,
    samplers: BTreeSet<u8>,
    /// stage -> (source, matrix): the vertex shader writes `v_stc<stage>`,
    /// the source coordinate (a set, or texgen) times the stage's texture
    /// matrix when `matrix`.
    stage_coords: BTreeMap<u8, (CoordSource, bool)>,
    temp: bool,
    /// CURRENT is read before the cascade has fully written it, so it must
    /// start as the diffuse colour.
    initial_current: bool,
}

/// Where a stage's coordinate comes from before its texture matrix.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum CoordSource {
    /// A vertex's texture-coordinate set.
    Set(u8),
    /// Generated per vertex in camera space.
    Gen(TexGen),
}

struct Writer<'k> {
    key: &'k ShaderKey,
    needs: Needs,
    body: String,
    /// `cur` has been written in all four lanes.
    current_written: bool,
}

fn binding_for_stage(stage: u8) -> u32 {
    1 + u32::from(stage)
}

impl<'k> Writer<'k> {
    fn uniform(&mut self, slot: UniformSlot) -> String {
        self.needs.uniforms.insert(slot);
        format!("u.{}", slot.member())
    }

    fn varying(&mut self, input: VertexInput) -> String {
        self.needs.varyings.insert(input);
        match input {
            // The quantized tier's colour interpolators are 8-bit.
            VertexInput::Diffuse | VertexInput::Specular if self.quantized() => {
                format!("tsq_in8({})", input.varying())
            }
            _ => input.varying(),
        }
    }

    fn quantized(&self) -> bool {
        matches!(self.key.tier, Tier::Quantized(_))
    }

    /// The name of the tier's function for `op` (`ts_add`, `tsq_add`).
    fn op_fn(&self, op: &str) -> String {
        let prefix = if self.quantized() { "tsq_" } else { "ts_" };
        format!("{prefix}{op}")
    }

    fn source(&mut self, stage: &KeyStage, source: ArgSource) -> String {
        match source {
            ArgSource::Diffuse => self.varying(VertexInput::Diffuse),
            ArgSource::Specular => self.varying(VertexInput::Specular),
            ArgSource::Current => {
                self.read_current();
                // After a PREMODULATE stage, this stage reads C·T (docs/sources.md b.6).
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
            ArgSource::TFactor => self.uniform(UniformSlot::TFactor),
            ArgSource::Constant => self.uniform(UniformSlot::Constant(stage.index)),
            ArgSource::Texture => format!("t{}", stage.index),
        }
    }

    fn read_current(&mut self) {
        if !self.current_written {
            self.needs.initial_current = true;
        }
    }

    fn arg(&mut self, stage: &KeyStage, arg: Arg) -> String {
        let mut e = self.source(stage, arg.source);
        if arg.complement {
            e = format!("(1.0 - {e})");
        }
        if arg.alpha_replicate {
            e = format!("{e}.aaaa");
        }
        e
    }

    fn combiner(&mut self, stage: &KeyStage, c: &KeyCombiner) -> Result<String, GenError> {
        let mut args = Vec::new();
        for a in c.read_args() {
            args.push(self.arg(stage, a));
        }
        let args = args.join(", ");
        let blend_alpha = |w: &mut Self, src: ArgSource| {
            let s = w.source(stage, src);
            format!("{}({args}, {s}.a)", w.op_fn("blend"))
        };
        Ok(match c.op {
            TextureOp::BlendDiffuseAlpha => blend_alpha(self, ArgSource::Diffuse),
            TextureOp::BlendTextureAlpha => blend_alpha(self, ArgSource::Texture),
            TextureOp::BlendFactorAlpha => blend_alpha(self, ArgSource::TFactor),
            TextureOp::BlendCurrentAlpha => blend_alpha(self, ArgSource::Current),
            TextureOp::BlendTextureAlphaPm => {
                let t = self.source(stage, ArgSource::Texture);
                format!("{}({args}, {t}.a)", self.op_fn("blendpm"))
            }
            // PREMODULATE outputs ARG1; the next stage's CURRENT reads are
            // modulated by its texture (see `stage`).
            TextureOp::PreModulate => format!("{}({args})", self.op_fn("selectarg1")),
            // The stage writer handles these before any combiner is written.
            TextureOp::Disable | TextureOp::BumpEnvMap | TextureOp::BumpEnvMapLuminance => {
                return Err(GenError::Unsupported {
                    stage: stage.index,
                    state: "COLOROP",
                    what: "a DISABLE or BUMPENVMAP combiner outside the stage writer",
                })
            }
            op => format!("{}({args})", self.op_fn(&op.d3d_name().to_ascii_lowercase())),
        })
    }

    fn sample(&mut self, st: &KeyStage, bump: Option<(u8, bool)>) {
        let n = st.index;
        match st.texture {
            StageTexture::None => {}
            StageTexture::Unbound => {
                let [r, g, b, a] = crate::key::UNBOUND_TEXTURE_RGBA;
                let _ = writeln!(
                    self.body,
                    "    vec4 t{n} = vec4({r:?}, {g:?}, {b:?}, {a:?}); // unbound texture"
                );
            }
            StageTexture::Bound { texcoord } => {
                self.needs.samplers.insert(n);
                let uv = self.coordinate(st, texcoord);
                let coord = match bump {
                    // A cube stage keeps its (u, v, w): the 2D offset does not apply.
                    Some((prev, _)) if !st.cube => {
                        // The offset is added after the projective divide (docs/sources.md b.8).
                        let m = self.uniform(UniformSlot::BumpEnvMat(prev));
                        format!("{uv} + ts_bump_offset(t{prev}, {m})")
                    }
                    _ => uv,
                };
                // The extremes' guards (docs/extremes.md): degenerate cube
                // directions; NaN, Inf and huge 2D coordinates, clamped to
                // the repeat range, so the level of detail reads the
                // derivatives of the coordinate before the clamp.
                if st.cube {
                    // An ordinary direction samples as it is; a degenerate
                    // one (ts_cube_ok false) reads the guarded direction.
                    // Both lookups run, outside any branch, so each keeps
                    // its implicit derivatives.
                    let _ = writeln!(self.body, "    vec4 t{n} = texture(ts_tex{n}, {coord});");
                    let _ = writeln!(
                        self.body,
                        "    vec4 g{n} = texture(ts_tex{n}, ts_cube_dir({coord}));"
                    );
                    let _ = writeln!(self.body, "    if (!ts_cube_ok({coord})) t{n} = g{n};");
                } else {
                    let _ = writeln!(self.body, "    vec2 c{n} = {coord};");
                    let _ = writeln!(
                        self.body,
                        "    vec4 t{n} = textureGrad(ts_tex{n}, ts_coord(c{n}), dFdx(c{n}), dFdy(c{n}));"
                    );
                }
                // The quantized tier's texture unit hands 8 bits on, after
                // the colour key's test of the sample as stored; a bump
                // stage's texel only moves the next stage's coordinates.
                if self.quantized() && !st.color.op.is_bump() && !(n == 0 && self.key.color_key) {
                    let _ = writeln!(self.body, "    t{n} = tsq_in8(t{n});");
                }
                if let Some((prev, true)) = bump {
                    let l = self.uniform(UniformSlot::BumpEnvLuminance(prev));
                    let _ = writeln!(self.body, "    t{n} *= ts_bump_luminance(t{prev}, {l});");
                }
            }
        }
    }

    /// The (u, v) stage `st` samples with from set `set`, after its
    /// `D3DTSS_TEXTURETRANSFORMFLAGS`: the matrix (vertex shader), then
    /// COUNT (missing components read 0) and the per-pixel projective divide
    /// by component COUNT (COUNT3|PROJECTED divides by z).
    ///
    /// A texgen stage reads `v_stc<n>`, generated in the vertex shader. A cube
    /// stage gets (u, v, w): COUNT components, the rest 0, never projected.
    fn coordinate(&mut self, st: &KeyStage, set: u8) -> String {
        let n = st.index;
        let matrix = st.transform.is_some_and(|t| t.matrix);
        let c = if st.texgen != TexGen::PassThru || matrix {
            if matrix {
                for r in 0..4 {
                    self.needs.uniforms.insert(UniformSlot::TexMatrix(n, r));
                }
            }
            let source = if st.texgen == TexGen::PassThru {
                CoordSource::Set(set)
            } else {
                CoordSource::Gen(st.texgen)
            };
            self.needs.stage_coords.insert(n, (source, matrix));
            format!("v_stc{n}")
        } else {
            self.varying(VertexInput::TexCoord(set))
        };
        let Some(t) = st.transform else {
            return if st.cube {
                format!("{c}.xyz")
            } else {
                format!("{c}.xy")
            };
        };
        if st.cube {
            return match t.count {
                1 => format!("vec3({c}.x, 0.0, 0.0)"),
                2 => format!("vec3({c}.xy, 0.0)"),
                _ => format!("{c}.xyz"),
            };
        }
        match (t.projected, t.count) {
            (false, 1) => format!("vec2({c}.x, 0.0)"),
            (false, _) => format!("{c}.xy"),
            // A divisor that is 0 or not a normal float gives (0, 0)
            // (docs/extremes.md; ts_project in the helper library).
            (true, 2) => format!("(abs({c}.y) < TS_FLT_MIN ? vec2(0.0) : vec2({c}.x / {c}.y, 0.0))"),
            (true, 3) => format!("(abs({c}.z) < TS_FLT_MIN ? vec2(0.0) : {c}.xy / {c}.z)"),
            (true, _) => format!("(abs({c}.w) < TS_FLT_MIN ? vec2(0.0) : {c}.xy / {c}.w)"),
        }
    }

    fn stage(&mut self, i: usize, st: &KeyStage) -> Result<(), GenError> {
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
                "    if (all(greaterThanEqual(t0, {lo})) && all(lessThan(t0, {hi}))) discard; // source colour key"
            );
            if self.quantized() && matches!(st.texture, StageTexture::Bound { .. }) {
                let _ = writeln!(self.body, "    t0 = tsq_in8(t0);");
            }
        }
        let (rgb, alpha) = st.premodulated;
        if rgb || alpha {
            {
                self.read_current();
                let t = format!("t{n}");
                // The quantized tier's product is unrounded: the op reading it rounds.
                let product = if self.quantized() {
                    format!("(cur * {t})")
                } else {
                    format!("ts_modulate(cur, {t})")
                };
                let pick = |on: bool, lanes: &str| {
                    if on {
                        format!("{product}.{lanes}")
                    } else {
                        format!("cur.{lanes}")
                    }
                };
                let _ = writeln!(
                    self.body,
                    "    vec4 cur_pm{n} = vec4({}, {}); // after PREMODULATE: C·T",
                    pick(rgb, "rgb"),
                    pick(alpha, "a")
                );
            }
        }
        if matches!(
            st.color.op,
            TextureOp::BumpEnvMap | TextureOp::BumpEnvMapLuminance
        ) {
            // The bump stage's own result is CURRENT unchanged (docs/sources.md b.8).
            return Ok(());
        }
        let writes_current = st.result == ResultTarget::Current;
        let dst = match st.result {
            ResultTarget::Current => "cur",
            ResultTarget::Temp => {
                self.needs.temp = true;
                "tmp"
            }
        };
        let color = self.combiner(st, &st.color)?;
        match &st.alpha {
            None => {
                let _ = writeln!(self.body, "    {dst} = {color};");
            }
            Some(a) if a.op == TextureOp::Disable => {
                // ALPHAOP=DISABLE keeps the destination's previous alpha (docs/sources.md d.10).
                if writes_current {
                    self.read_current();
                }
                let _ = writeln!(self.body, "    {dst}.rgb = ({color}).rgb;");
                return Ok(());
            }
            Some(a) => {
                let alpha = self.combiner(st, a)?;
                let _ = writeln!(self.body, "    {dst} = vec4(({color}).rgb, ({alpha}).a);");
            }
        }
        if writes_current {
            self.current_written = true;
        }
        Ok(())
    }
}

impl Writer<'_> {
    /// After the cascade, in Direct3D's order (docs/sources.md d.15):
    /// specular add on rgb (unclamped), fog on rgb, then the alpha test.
    /// Table fog reads the pixel's depth `gl_FragCoord.z` (Direct3D's z in
    /// 0..1); see `crate::post` and `docs/render-state.md`.
    fn post_cascade(&mut self) {
        use texstage_model::post_cascade::FogFormula;
        let post = self.key.post;
        if post.is_empty() {
            return;
        }
        let _ = writeln!(self.body, "    // after the cascade: {post}");
        if post.specular_add {
            let s = self.varying(VertexInput::Specular);
            let _ = writeln!(self.body, "    cur.rgb = ts_specular_add(cur.rgb, {s});");
        }
        if let Some(fog) = post.fog {
            let factor = match fog {
                FogFormula::SpecularAlpha => {
                    let s = self.varying(VertexInput::Specular);
                    format!("ts_fog_vertex({s})")
                }
                f => {
                    let p = self.uniform(UniformSlot::FogParams);
                    format!("ts_fog_{}(gl_FragCoord.z, {p})", crate::post::fog_name(f))
                }
            };
            let c = self.uniform(UniformSlot::FogColor);
            let _ = writeln!(self.body, "    cur.rgb = ts_fog(cur.rgb, {c}.rgb, {factor});");
        }
        if let Some(func) = post.alpha_test {
            let r = self.uniform(UniformSlot::AlphaRef);
            let name = func.d3d_name().to_ascii_lowercase();
            let _ = writeln!(
                self.body,
                "    if (!ts_alpha_{name}(ts_alpha8(cur.a), {r}.x)) discard; // D3DRS_ALPHAFUNC"
            );
        }
    }
}

/// True when the shader of `key` reads the diffuse or specular vertex
/// colour (what `D3DRS_SHADEMODE` changes).
pub fn reads_vertex_colours(key: &ShaderKey) -> bool {
    generate(key).is_ok_and(|g| {
        g.interface
            .vertex_inputs
            .iter()
            .any(|v| matches!(v, VertexInput::Diffuse | VertexInput::Specular))
    })
}

/// Generates the vertex and fragment shader for `key`.
pub fn generate(key: &ShaderKey) -> Result<GeneratedGlsl, GenError> {
    if let Tier::Exact(precision) = key.tier {
        // Integers throughout, sampled by hand: its own writer.
        return crate::exact_gen::generate(key, &precision);
    }
    let mut w = Writer {
        key,
        needs: Needs::default(),
        body: String::new(),
        current_written: false,
    };
    for (i, st) in key.stages.iter().enumerate() {
        w.stage(i, st)?;
    }
    w.read_current();
    if w.quantized() {
        // The final combiner reads [0, 1] (docs/tiers.md).
        let _ = writeln!(w.body, "    cur = tsq_output(cur);");
    }
    w.post_cascade();
    if let Some(d) = &key.dither {
        w.body.push_str(&d.glsl());
    }
    let _ = writeln!(w.body, "    o_color = cur;");
    if w.needs.initial_current {
        // CURRENT starts as the diffuse colour (docs/sources.md d.9).
        w.needs.varyings.insert(VertexInput::Diffuse);
    }
    Ok(assemble(key, w.needs, w.body))
}

fn assemble(key: &ShaderKey, needs: Needs, body: String) -> GeneratedGlsl {
    let defines = match key.tier {
        Tier::Quantized(p) => crate::quantized::defines(&p),
        _ => String::new(),
    };
    let crate::assembly::Sources {
        mut fs,
        mut vs,
        mut vs_body,
    } = crate::assembly::begin(key, &defines, &needs.varyings);
    let mut extra_inputs = Vec::new();
    let declare = |vs: &mut String, input: VertexInput, extra: &mut Vec<VertexInput>| {
        if !needs.varyings.contains(&input) && !extra.contains(&input) {
            let attr = input.varying().replacen("v_", "a_", 1);
            let _ = writeln!(vs, "layout(location = {}) in vec4 {attr};", input.location());
            extra.push(input);
        }
    };
    for (j, (&n, &(source, matrix))) in needs.stage_coords.iter().enumerate() {
        let loc = needs.varyings.len() + j;
        let _ = writeln!(fs, "layout(location = {loc}) in vec4 v_stc{n};");
        let _ = writeln!(vs, "layout(location = {loc}) out vec4 v_stc{n};");
        let input = match source {
            CoordSource::Set(set) => {
                declare(&mut vs, VertexInput::TexCoord(set), &mut extra_inputs);
                format!("a_tc{set}")
            }
            CoordSource::Gen(g) => {
                // Per vertex, in camera space (texstage-reference texgen.rs
                // has the Direct3D formulas); as a 3-component coordinate,
                // w = 1 (texcoord.rs).
                let v = match g {
                    TexGen::CameraSpaceNormal => {
                        declare(&mut vs, VertexInput::CameraNormal, &mut extra_inputs);
                        "a_cnorm.xyz".to_string()
                    }
                    TexGen::CameraSpacePosition => {
                        declare(&mut vs, VertexInput::CameraPosition, &mut extra_inputs);
                        "a_cpos.xyz".to_string()
                    }
                    _ => {
                        declare(&mut vs, VertexInput::CameraNormal, &mut extra_inputs);
                        declare(&mut vs, VertexInput::CameraPosition, &mut extra_inputs);
                        // LOCALVIEWER: R = 2(E·N)N − E, E = −normalize(P).
                        let _ = writeln!(vs_body, "    vec3 eye{n} = -normalize(a_cpos.xyz);");
                        format!("2.0 * dot(eye{n}, a_cnorm.xyz) * a_cnorm.xyz - eye{n}")
                    }
                };
                let _ = writeln!(
                    vs_body,
                    "    vec4 gen{n} = vec4({v}, 1.0); // D3DTSS_TCI_{}",
                    g.d3d_name()
                );
                format!("gen{n}")
            }
        };
        if matrix {
            // Direct3D's row vector times the matrix: out = in · M, row by row.
            let row = |r: u8| format!("u.{}", UniformSlot::TexMatrix(n, r).member());
            let _ = writeln!(
                vs_body,
                "    v_stc{n} = {input}.x * {} + {input}.y * {} + {input}.z * {} + {input}.w * {};",
                row(0),
                row(1),
                row(2),
                row(3)
            );
        } else {
            let _ = writeln!(vs_body, "    v_stc{n} = {input};");
        }
    }
    let uniforms: Vec<UniformSlot> = needs.uniforms.iter().copied().collect();
    if !uniforms.is_empty() {
        let block = crate::assembly::uniform_block(&uniforms);
        fs.push_str(&block);
        if needs.stage_coords.values().any(|&(_, matrix)| matrix) {
            vs.push_str(&block);
        }
    }
    let samplers: Vec<SamplerSlot> = needs
        .samplers
        .iter()
        .map(|&stage| SamplerSlot {
            binding: binding_for_stage(stage),
            stage,
            view: if key.stages.iter().any(|st| st.index == stage && st.cube) {
                SamplerView::Cube
            } else {
                SamplerView::Flat
            },
        })
        .collect();
    for s in &samplers {
        let cube = key.stages.iter().any(|st| st.index == s.stage && st.cube);
        let _ = writeln!(
            fs,
            "layout(set = 0, binding = {}) uniform {} ts_tex{};",
            s.binding,
            if cube { "samplerCube" } else { "sampler2D" },
            s.stage
        );
    }
    let _ = writeln!(fs, "layout(location = 0) out vec4 o_color;\n\nvoid main() {{");
    if needs.initial_current && matches!(key.tier, Tier::Quantized(_)) {
        let _ = writeln!(fs, "    vec4 cur = tsq_in8(v_diffuse);");
    } else if needs.initial_current {
        let _ = writeln!(fs, "    vec4 cur = v_diffuse;");
    } else {
        let _ = writeln!(fs, "    vec4 cur;");
    }
    if needs.temp {
        // TEMP starts at (0,0,0,0) (docs/sources.md d.9).
        let _ = writeln!(fs, "    vec4 tmp = vec4(0.0);");
    }
    fs.push_str(&body);
    fs.push_str("}\n");
    let _ = write!(vs, "\nvoid main() {{\n{vs_body}}}\n");
    let mut vertex_inputs = vec![VertexInput::Position];
    vertex_inputs.extend(needs.varyings.iter().copied());
    vertex_inputs.extend(extra_inputs);
    GeneratedGlsl {
        vertex: vs,
        fragment: fs,
        interface: ShaderInterface {
            vertex_inputs,
            uniforms,
            samplers,
            ..ShaderInterface::default()
        },
    }
}
