//! The card's ordered dither in the key: a setup without DITHERENABLE, a
//! card without a pattern, or an 8-bit target keeps today's key and code;
//! a dithering draw into a 16-bit target gets the pattern and the target's
//! bits, reads `gl_FragCoord`, and compiles.

use texstage_model::profile::{self, DitherPattern};
use texstage_model::scene::TargetFormat;
use texstage_model::{Arg, ArgSource, StageSetup, TextureKind, TextureOp, MAX_STAGES};
use texstage_shadergen::{compile_key, glsl, KeyDither, ShaderKey, Tier};

/// SELECTARG1(TEXTURE) with DITHERENABLE = `dither`.
fn setup(dither: bool) -> StageSetup {
    let mut s = StageSetup::default();
    s.render.dither_enable = dither;
    s.stages[0].color.op = TextureOp::SelectArg1;
    s.stages[0].color.args[1] = Arg::plain(ArgSource::Texture);
    s
}

fn voodoo() -> DitherPattern {
    let p = profile::find("voodoo3").expect("builtin profile");
    p.dither.value.expect("the Voodoo3 dithers")
}

fn keyed(dither: bool, pattern: Option<&DitherPattern>, format: TargetFormat) -> ShaderKey {
    let s = setup(dither);
    let bound = [Some(TextureKind::Flat); MAX_STAGES];
    ShaderKey::new(&s, &bound, Tier::Fast).with_dither(KeyDither::new(
        s.render.dither_enable,
        pattern,
        format,
    ))
}

#[test]
fn without_dither_the_key_and_shader_are_unchanged() {
    let bound = [Some(TextureKind::Flat); MAX_STAGES];
    let today = ShaderKey::new(&setup(false), &bound, Tier::Fast);
    let today_on = ShaderKey::new(&setup(true), &bound, Tier::Fast);
    assert_eq!(today, today_on, "DITHERENABLE alone is not in the key");
    assert_eq!(today.dither, None);
    let p = voodoo();
    for (dither, pattern, format) in [
        (false, Some(&p), TargetFormat::R5G6B5),
        (true, None, TargetFormat::R5G6B5),
        (true, Some(&p), TargetFormat::A8R8G8B8),
        (true, Some(&p), TargetFormat::X8R8G8B8),
    ] {
        let k = keyed(dither, pattern, format);
        assert_eq!(k, today, "{dither} {pattern:?} {format:?}");
        assert_eq!(k.to_string(), today.to_string());
        let g = glsl::generate(&k).expect("generates");
        assert!(!g.fragment.contains("dither") && !g.fragment.contains("gl_FragCoord"));
    }
}

#[test]
fn a_dithering_draw_keys_the_pattern_and_the_bits_and_compiles() {
    let p = voodoo();
    let k = keyed(true, Some(&p), TargetFormat::R5G6B5);
    let d = k.dither.as_ref().expect("dithers");
    assert_eq!((d.side, &d.matrix, d.bits), (4, &p.matrix, [5, 6, 5]));
    assert!(
        k.to_string()
            .ends_with(" | dither=4x4[0.8.2.10.12.4.14.6.3.11.1.9.15.7.13.5]@565"),
        "{k}"
    );
    // Another target, another pattern: other keys.
    let a1 = keyed(true, Some(&p), TargetFormat::A1R5G5B5);
    assert_ne!(a1, k);
    let two = DitherPattern {
        side: 2,
        matrix: vec![0, 2, 3, 1],
    };
    assert_ne!(keyed(true, Some(&two), TargetFormat::R5G6B5), k);
    let compiled = compile_key(k).expect("glslang accepts the dithered shader");
    let fs = &compiled.glsl.fragment;
    assert!(fs.contains("floor(gl_FragCoord.xy)"), "{fs}");
    assert!(fs.contains("ts_dither("), "{fs}");
    // The dither comes last, after everything else wrote `cur`.
    let at = |s: &str| fs.find(s).unwrap_or_else(|| panic!("{s} in {fs}"));
    assert!(at("ts_dither(") < at("o_color = cur;"));
    compile_key(a1).expect("A1R5G5B5 compiles");
}
