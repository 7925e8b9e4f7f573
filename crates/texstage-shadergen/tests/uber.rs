//! The ubershader: one pair per tier that glslang compiles and `spirv-val`
//! accepts, keyed by the tier alone (every card's quantized or exact
//! precision shares one shader), binding every stage slot, and refusing
//! what the exact tier refuses with the same error.

use std::io::Write as _;
use std::process::{Command, Stdio};

use texstage_model::profile::{ClampPoint, CombinerPrecision};
use texstage_model::StageSetup;
use texstage_shadergen::exact::ExactPrecision;
use texstage_shadergen::interface::{OutputKind, SamplerView};
use texstage_shadergen::uber::{self, layout};
use texstage_shadergen::{compile_glsl_pair, GenError, ShaderKey, ShaderSource, Tier, TierKind, UberKey};

/// `spirv-val` on the words; `None` when the tool is not installed.
fn spirv_val(words: &[u32]) -> Option<Result<(), String>> {
    let mut child = Command::new("spirv-val")
        .args(["--target-env", "vulkan1.1", "-"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .ok()?;
    let bytes: Vec<u8> = words.iter().flat_map(|w| w.to_le_bytes()).collect();
    child.stdin.take()?.write_all(&bytes).ok()?;
    let out = child.wait_with_output().ok()?;
    Some(if out.status.success() {
        Ok(())
    } else {
        Err(String::from_utf8_lossy(&out.stderr).into_owned() + &String::from_utf8_lossy(&out.stdout))
    })
}

fn precision(bits: u8, range_min: i8, range_max: i8, clamp: ClampPoint) -> CombinerPrecision {
    CombinerPrecision {
        bits,
        range_min,
        range_max,
        clamp,
    }
}

#[test]
fn each_tier_has_one_ubershader_that_compiles_and_validates() {
    for tier in [TierKind::Fast, TierKind::Quantized] {
        let glsl = uber::generate(&UberKey { tier }).expect("generates");
        let (vs, fs, _) = compile_glsl_pair(&glsl).unwrap_or_else(|e| panic!("{e}\n{}", glsl.fragment));
        for words in [&vs, &fs] {
            if let Some(result) = spirv_val(words) {
                result.unwrap_or_else(|e| panic!("spirv-val: {e}"));
            }
        }
        // Every slot's 2D and cube binding, every vertex attribute.
        let samplers = &glsl.interface.samplers;
        assert_eq!(samplers.len(), 2 * layout::SLOTS);
        assert_eq!(
            samplers.iter().filter(|s| s.view == SamplerView::Cube).count(),
            layout::SLOTS
        );
        assert_eq!(glsl.interface.vertex_inputs.len(), 13);
        let source = ShaderSource::Uber(UberKey { tier });
        assert_eq!(source.uniform_binding(&glsl), Some(0));
        assert_eq!(source.to_string(), format!("uber tier={}", tier.name()));
    }
}

#[test]
fn the_quantized_ubershader_is_the_same_for_every_precision() {
    let setup = StageSetup::default();
    let key = |p| ShaderKey::new(&setup, &[None; 8], Tier::Quantized(p));
    let a = key(precision(9, -1, 1, ClampPoint::PerStage));
    let b = key(precision(8, 0, 1, ClampPoint::Final));
    assert_ne!(a, b);
    assert_eq!(UberKey::of(&a).unwrap(), UberKey::of(&b).unwrap());
    // The precision is data: the grid, the range and the clamp point.
    let words = |k: &ShaderKey| layout::state_words(k);
    assert_ne!(words(&a), words(&b));
    assert_eq!(words(&a)[0], layout::Word::Float([255.0, 1.0 / 255.0, -1.0, 1.0]));
}

#[test]
fn the_fast_ubershader_reads_no_precision_and_includes_the_fast_library() {
    let glsl = uber::generate(&UberKey { tier: TierKind::Fast }).unwrap();
    assert!(glsl.fragment.contains("#include \"texstage_fast.glsl\""));
    assert!(!glsl.fragment.contains("tsq_"), "{}", glsl.fragment);
    let q = uber::generate(&UberKey {
        tier: TierKind::Quantized,
    })
    .unwrap();
    assert!(q.fragment.contains("#define TS_Q_RUNTIME 1"));
    assert!(q.fragment.contains("case 4: return tsq_modulate(a1, a2);"));
}

fn exact_precision() -> ExactPrecision {
    ExactPrecision {
        combiner: precision(9, -1, 1, ClampPoint::PerStage),
        bilinear_weight_bits: 6,
        bump_env_bits: 8,
    }
}

#[test]
fn the_exact_ubershader_compiles_validates_and_writes_levels() {
    let glsl = uber::generate(&UberKey {
        tier: TierKind::Exact,
    })
    .expect("generates");
    let (vs, fs, _) = compile_glsl_pair(&glsl).unwrap_or_else(|e| panic!("{e}\n{}", glsl.fragment));
    for words in [&vs, &fs] {
        if let Some(result) = spirv_val(words) {
            result.unwrap_or_else(|e| panic!("spirv-val: {e}"));
        }
    }
    assert!(glsl.fragment.contains("#include \"texstage_exact.glsl\""));
    assert!(glsl.fragment.contains("#define TSX_WB (u.exact.z)"));
    assert_eq!(glsl.interface.output, OutputKind::Levels);
    assert!(glsl.interface.reads_target);
    assert_eq!(
        glsl.interface
            .samplers
            .iter()
            .filter(|s| s.view == SamplerView::CubeLayers)
            .count(),
        layout::SLOTS
    );
    // Every card's exact precision is data: one shader.
    let key = ShaderKey::new(&StageSetup::default(), &[None; 8], Tier::Exact(exact_precision()));
    assert_eq!(
        UberKey::of(&key).unwrap(),
        UberKey {
            tier: TierKind::Exact
        }
    );
}

#[test]
fn what_the_exact_tier_refuses_the_exact_ubershader_refuses_alike() {
    use texstage_model::texgen::TexGen;
    use texstage_model::TextureKind;
    let mut setup = StageSetup::default();
    setup.stages[0].texgen = TexGen::CameraSpaceNormal;
    let mut kinds = [None; 8];
    kinds[0] = Some(TextureKind::Flat);
    let key = ShaderKey::new(&setup, &kinds, Tier::Exact(exact_precision()));
    let specialised = texstage_shadergen::glsl::generate(&key).unwrap_err();
    let uber = UberKey::of(&key).unwrap_err();
    assert!(matches!(uber, GenError::ExactRefused { .. }), "{uber:?}");
    assert_eq!(uber.to_string(), specialised.to_string());
    assert_eq!(uber.state(), specialised.state());
}
