//! Property tests of the generated shaders (GLSL and SPIR-V):
//!
//! - a one-stage setup declares at most one sampler, whatever later
//!   (disabled) stages say;
//! - fragment SPIR-V grows with the active stages, not with the stages a
//!   file writes after the first DISABLE;
//! - the fast tier contains no quantisation: the helper library quantises
//!   only in `ts_alpha8` (bump textures are decoded to signed RGBA16F at
//!   load, so `ts_bump_dudv` reads them as sampled; the alpha test's
//!   documented 8-bit comparison, which decides a discard and never changes
//!   a colour; called only by the alpha-test line), `main()` never quantises, and the
//!   compiled SPIR-V (glslang emits only the helpers a shader calls) has no
//!   rounding, float-to-int conversion or 255/256 constant unless an active
//!   stage is a BUMPENVMAP stage.

#[allow(dead_code)]
mod common;

use std::collections::BTreeSet;

use common::*;
use proptest::prelude::*;
use texstage_model::binding::flat_kinds;
use texstage_model::stage::{Arg, ArgSource, ResultTarget, TextureOp};
use texstage_model::{StageSetup, TextureKind, MAX_STAGES};
use texstage_shadergen::spirv::HELPER_LIBRARIES;
use texstage_shadergen::{compile, CompiledShader, Options, ShaderKey, Tier};

fn compile_ok(setup: &StageSetup, bound: &[bool; MAX_STAGES]) -> CompiledShader {
    compile(setup, &flat_kinds(bound), &Options::default()).unwrap_or_else(|e| panic!("{e}"))
}

/// Rounding and integer conversion in GLSL source (comments stripped).
const GLSL_QUANTISATION: &[&str] = &[
    "floor(",
    "round(",
    "roundEven(",
    "trunc(",
    "ceil(",
    "fract(",
    "mod(",
    "int(",
    "ivec",
    "uvec",
    "255",
    "256",
];

fn strip_comments(src: &str) -> String {
    src.lines()
        .map(|l| l.split("//").next().unwrap_or(""))
        .collect::<Vec<_>>()
        .join("\n")
}

fn glsl_quantisation(src: &str) -> Vec<&'static str> {
    let src = strip_comments(src);
    GLSL_QUANTISATION
        .iter()
        .copied()
        .filter(|t| src.contains(t))
        .collect()
}

/// The text of the fragment shader's `main()`.
fn main_body(fragment: &str) -> &str {
    let at = fragment.find("void main() {").expect("fragment has main()");
    &fragment[at..]
}

/// Quantising instructions in SPIR-V: GLSL.std.450 Round, RoundEven, Trunc,
/// Floor, Ceil, Fract, Modf(Struct); OpConvertFToU/S, OpFRem, OpFMod; and
/// float constants 127, 255 and 256.
fn spirv_quantisation(words: &[u32]) -> Vec<String> {
    let mut found = Vec::new();
    let mut glsl_std = None;
    let mut float_types = BTreeSet::new();
    let mut i = 5;
    while i < words.len() {
        let count = (words[i] >> 16) as usize;
        let ins = &words[i..i + count.max(1)];
        match words[i] & 0xffff {
            11 => {
                let name: Vec<u8> = ins[2..].iter().flat_map(|w| w.to_le_bytes()).collect();
                if name.starts_with(b"GLSL.std.450\0") {
                    glsl_std = Some(ins[1]);
                }
            }
            12 if Some(ins[3]) == glsl_std && [1, 2, 3, 8, 9, 10, 35, 36].contains(&ins[4]) => {
                found.push(format!("GLSL.std.450 instruction {}", ins[4]));
            }
            22 => {
                float_types.insert(ins[1]);
            }
            43 if float_types.contains(&ins[1])
                && [127.0, 255.0, 256.0].contains(&f32::from_bits(ins[3])) =>
            {
                found.push(format!("float constant {}", f32::from_bits(ins[3])));
            }
            op @ (109 | 110 | 140 | 141) => found.push(format!("opcode {op}")),
            _ => {}
        }
        i += count.max(1);
    }
    found
}

fn has_bump_stage(key: &ShaderKey) -> bool {
    key.stages.iter().any(|st| st.color.op.is_bump())
}

/// The helper library's functions, by name, with their bodies.
fn helper_functions(src: &str) -> Vec<(String, String)> {
    let src = strip_comments(src);
    let mut out = Vec::new();
    let mut rest = src.as_str();
    while let Some(open) = rest.find('{') {
        let head = rest[..open].trim_end();
        let name = head[..head.rfind('(').expect("function head")]
            .rsplit(|c: char| c.is_whitespace())
            .next()
            .expect("function name")
            .to_string();
        let mut depth = 0;
        let close = rest[open..]
            .char_indices()
            .find_map(|(k, c)| {
                depth += match c {
                    '{' => 1,
                    '}' => -1,
                    _ => 0,
                };
                (depth == 0).then_some(open + k)
            })
            .expect("balanced braces");
        out.push((name, rest[open..=close].to_string()));
        rest = &rest[close + 1..];
    }
    out
}

#[test]
fn helper_library_quantises_only_in_the_bump_texel_decode() {
    let (_, src) = HELPER_LIBRARIES
        .iter()
        .find(|(name, _)| *name == Tier::Fast.helper_library())
        .expect("fast-tier helper library");
    let on_disk = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shaders/texstage_fast.glsl"),
    )
    .expect("shaders/texstage_fast.glsl");
    assert_eq!(*src, on_disk, "the embedded helper library is the checkout's");
    let functions = helper_functions(src);
    assert!(functions.iter().any(|(n, _)| n == "ts_modulate"), "{functions:?}");
    let quantising: Vec<&str> = functions
        .iter()
        .filter(|(_, body)| !glsl_quantisation(body).is_empty())
        .map(|(n, _)| n.as_str())
        .collect();
    // ts_alpha8 decides the alpha test only; ts_dither is the card's
    // ordered dither to a 16-bit target's levels (docs/render-state.md,
    // "Dither"), generated only for a draw that dithers.
    assert_eq!(quantising, ["ts_alpha8", "ts_dither"]);
    assert!(
        !functions.iter().any(|(_, body)| body.contains("ts_dither(")),
        "only generated dither code calls ts_dither"
    );
    assert!(
        !functions.iter().any(|(_, body)| body.contains("ts_alpha8(")),
        "only generated alpha-test code calls ts_alpha8"
    );
    // Everything that reaches ts_bump_dudv, transitively.
    let mut reach = BTreeSet::from(["ts_bump_dudv".to_string()]);
    loop {
        let more: Vec<String> = functions
            .iter()
            .filter(|(n, body)| !reach.contains(n) && reach.iter().any(|r| body.contains(&format!("{r}("))))
            .map(|(n, _)| n.clone())
            .collect();
        if more.is_empty() {
            break;
        }
        reach.extend(more);
    }
    assert_eq!(
        reach,
        BTreeSet::from(["ts_bump_dudv".into(), "ts_bump_offset".into()])
    );
}

#[test]
fn spirv_grows_with_active_stages_not_with_written_stages() {
    let texture_current = |setup: &mut StageSetup, n: usize, op: TextureOp| {
        let st = &mut setup.stages[n];
        st.color.op = op;
        st.color.args[1] = Arg::plain(ArgSource::Texture);
        st.color.args[2] = Arg::plain(ArgSource::Current);
        st.alpha = st.color;
        st.texcoord_index = n as u32;
    };
    let bound = [true; MAX_STAGES];
    let mut last_len = 0;
    for k in 1..=MAX_STAGES {
        let mut active_only = StageSetup::default();
        (0..k).for_each(|n| texture_current(&mut active_only, n, TextureOp::Modulate));
        let mut written = active_only.clone();
        if k < MAX_STAGES {
            // Stage k: COLOROP=DISABLE with a live-looking alpha op; then dead stages.
            written.stages[k].alpha.op = TextureOp::Add;
            (k + 1..MAX_STAGES).for_each(|n| texture_current(&mut written, n, TextureOp::Lerp));
        }
        let a = compile_ok(&active_only, &bound);
        let b = compile_ok(&written, &bound);
        assert_eq!(a.fragment_spirv.len(), b.fragment_spirv.len(), "k = {k}");
        assert_eq!(a.fragment_spirv, b.fragment_spirv, "k = {k}");
        assert_eq!(a.glsl.interface.samplers.len(), k);
        assert!(
            a.fragment_spirv.len() > last_len,
            "k = {k}: not larger than k - 1"
        );
        last_len = a.fragment_spirv.len();
    }
}

#[test]
fn bump_shader_does_not_quantise() {
    let mut s = StageSetup::default();
    s.stages[0].color.op = TextureOp::BumpEnvMap;
    s.stages[1].color.op = TextureOp::SelectArg1;
    s.stages[1].alpha.op = TextureOp::SelectArg1;
    let shader = compile_ok(&s, &[true; MAX_STAGES]);
    let found = spirv_quantisation(&shader.fragment_spirv);
    // The bump texel arrives decoded (signed RGBA16F): no byte decode.
    assert!(found.is_empty(), "{found:?}");
    assert!(main_body(&shader.glsl.fragment).contains("ts_bump_offset("));
    assert!(glsl_quantisation(main_body(&shader.glsl.fragment)).is_empty());
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn one_stage_setup_declares_at_most_one_sampler(
        stage0 in stage_with(ops().into_iter().filter(|&op| op != TextureOp::Disable).collect(), alpha_ops()),
        (mut setup, bound) in setup_with(any_stage()),
    ) {
        setup.stages[0] = stage0;
        setup.stages[1].color.op = TextureOp::Disable;
        prop_assert_eq!(setup.active_stage_count(), 1);
        let shader = compile_ok(&setup, &bound);
        let declared = shader.glsl.fragment.matches("uniform sampler2D").count();
        let samplers = shader.glsl.interface.samplers.len();
        prop_assert_eq!(declared, samplers);
        prop_assert!(samplers <= 1, "{}", shader.glsl.fragment);
        // A lone stage writing TEMP that nothing reads shows nothing (the pixel is CURRENT).
        let shown = stage0.result == ResultTarget::Current
            || stage0.color.op.is_bump()
            || stage_reads(&stage0, ArgSource::Temp);
        prop_assert_eq!(samplers, usize::from(shown && stage_samples(&stage0) && bound[0]));
    }

    #[test]
    fn fast_tier_quantises_only_for_bump_stages(
        (setup, bound) in setup_with(stage_with(ops(), alpha_ops())),
    ) {
        let shader = compile_ok(&setup, &bound);
        let main = main_body(&shader.glsl.fragment);
        prop_assert!(glsl_quantisation(main).is_empty(), "{}", main);
        prop_assert!(!main.contains("ts_bump_dudv"), "{}", main);
        let bump = has_bump_stage(&shader.key);
        prop_assert!(bump || !main.contains("ts_bump_"), "{}", main);
        let found = spirv_quantisation(&shader.fragment_spirv);
        prop_assert!(bump || found.is_empty(), "{:?} in\n{}", found, shader.glsl.fragment);
    }
}

/// ALPHAOP=BUMPENVMAP is colour-only in Direct3D, but a `.tss` file can
/// write it; the generator must not panic (it keeps the alpha, as DISABLE).
#[test]
fn alpha_bump_op_is_an_error_not_a_panic() {
    for op in [TextureOp::BumpEnvMap, TextureOp::BumpEnvMapLuminance] {
        let mut s = StageSetup::default();
        s.stages[0].alpha.op = op;
        let result = std::panic::catch_unwind(|| {
            compile(&s, &[Some(TextureKind::Flat); MAX_STAGES], &Options::default())
        });
        assert!(result.is_ok(), "ALPHAOP={} panicked the generator", op.d3d_name());
    }
}
