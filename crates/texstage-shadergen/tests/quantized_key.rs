//! The quantized tier in the key: the fast key and its code are what they
//! were (the snapshots hold them byte for byte); a quantized key carries
//! the card's combiner precision, so two precisions give two keys and two
//! shaders and two cards of one precision share one; the quantized shader
//! calls the quantized helpers only, and compiles.

use texstage_model::profile;
use texstage_model::{Arg, ArgSource, StageSetup, TextureKind, TextureOp, MAX_STAGES};
use texstage_shadergen::{compile_key, glsl, ShaderKey, Tier, TierKind};

const BOUND: [Option<TextureKind>; MAX_STAGES] = [Some(TextureKind::Flat); MAX_STAGES];

/// Stage 0 ADDSIGNED(TEXTURE, DIFFUSE), stage 1 ADD(CURRENT, SPECULAR).
fn signed_chain() -> StageSetup {
    let mut s = StageSetup::default();
    s.stages[0].color.op = TextureOp::AddSigned;
    s.stages[0].color.args[1] = Arg::plain(ArgSource::Texture);
    s.stages[0].color.args[2] = Arg::plain(ArgSource::Diffuse);
    s.stages[1].color.op = TextureOp::Add;
    s.stages[1].color.args[1] = Arg::plain(ArgSource::Current);
    s.stages[1].color.args[2] = Arg::plain(ArgSource::Specular);
    s
}

fn profile(card: &str) -> profile::Profile {
    profile::find(card).expect("shipped profile")
}

#[test]
fn the_fast_key_is_unchanged_and_the_quantized_key_carries_the_precision() {
    let s = signed_chain();
    let fast = ShaderKey::new(&s, &BOUND, Tier::Fast);
    assert_eq!(TierKind::Fast.on(&profile("geforce256")), Tier::Fast);
    assert!(
        fast.to_string().starts_with("tier=fast | s0: ADDSIGNED"),
        "{fast}"
    );
    let at = |card: &str| ShaderKey::new(&s, &BOUND, TierKind::Quantized.on(&profile(card)));
    let (gf, tnt, r8500) = (at("geforce256"), at("riva_tnt2"), at("radeon8500"));
    assert_ne!(gf, fast);
    assert_ne!(gf, tnt);
    assert_ne!(gf, r8500);
    // The stages are the fast key's: only the tier differs.
    assert_eq!(gf.stages, fast.stages);
    assert!(
        gf.to_string()
            .starts_with("tier=quantized(9 bits [-1, 1] per_stage) | s0:"),
        "{gf}"
    );
    // The GeForce2 GTS has the GeForce 256's combiners: one shader.
    assert_eq!(at("geforce2_gts"), gf);
    assert_eq!(at("voodoo3"), tnt);
}

#[test]
fn the_quantized_shader_rounds_every_stage_and_compiles() {
    let s = signed_chain();
    let fast = glsl::generate(&ShaderKey::new(&s, &BOUND, Tier::Fast)).unwrap();
    assert!(!fast.fragment.contains("tsq_") && !fast.fragment.contains("#define"));
    for card in ["geforce256", "riva_tnt2", "radeon8500", "reference"] {
        let key = ShaderKey::new(&s, &BOUND, TierKind::Quantized.on(&profile(card)));
        let g = glsl::generate(&key).unwrap();
        let fs = &g.fragment;
        assert!(fs.contains("#include \"texstage_quantized.glsl\""), "{fs}");
        assert!(fs.contains("tsq_addsigned(t0, tsq_in8(v_diffuse))"), "{fs}");
        assert!(fs.contains("tsq_add(cur, tsq_in8(v_specular))"), "{fs}");
        assert!(fs.contains("t0 = tsq_in8(t0);"), "{fs}");
        assert!(fs.contains("cur = tsq_output(cur);"), "{fs}");
        assert!(!fs.contains(" ts_add"), "no fast-tier op: {fs}");
        // The interface is the fast shader's.
        assert_eq!(g.interface, fast.interface);
        let want_lo = match card {
            "geforce256" => "#define TS_Q_LO -1.0",
            "radeon8500" => "#define TS_Q_LO -8.0",
            _ => "#define TS_Q_LO 0.0",
        };
        assert!(fs.contains(want_lo), "{card}: {fs}");
        let round = if card == "reference" {
            "#define TS_Q_ROUND 0"
        } else {
            "#define TS_Q_ROUND 1"
        };
        assert!(fs.contains(round), "{card}: {fs}");
        compile_key(key).unwrap_or_else(|e| panic!("{card}: {e}"));
    }
}
