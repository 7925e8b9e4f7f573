//! The source colour key in the key and the shader: a setup without a
//! resolved key gets no colour-key code, uniforms or key flag; with one,
//! stage 0 samples its texture (even when no op reads it), the shader
//! discards inside the key's bounds, and it compiles.

use texstage_model::binding::flat_kinds;
use texstage_model::format::TextureFormat;
use texstage_model::legacy::{resolve_color_key, ColorKey};
use texstage_model::stage::{Arg, ArgSource, TextureOp};
use texstage_model::{StageSetup, MAX_STAGES};
use texstage_shadergen::key::StageTexture;
use texstage_shadergen::{compile, dropped_state, glsl, Options, ShaderKey, Tier, UniformSlot};

const BOUND: [bool; MAX_STAGES] = [true; MAX_STAGES];

/// Stage 0 SELECTARG1(DIFFUSE): no op reads the texture.
fn diffuse_only() -> StageSetup {
    let mut s = StageSetup::default();
    s.stages[0].color.op = TextureOp::SelectArg1;
    s.stages[0].color.args[1] = Arg::plain(ArgSource::Diffuse);
    s.stages[0].alpha = s.stages[0].color;
    s
}

fn keyed(mut s: StageSetup, enable: bool) -> StageSetup {
    s.render.color_key_enable = enable;
    s.color_keys[0] = Some(ColorKey {
        low: 0x00ff_00ff,
        high: 0x00ff_00ff,
    });
    let mut formats = [None; MAX_STAGES];
    formats[0] = Some(TextureFormat::X8R8G8B8);
    resolve_color_key(&mut s, &formats).unwrap();
    s
}

#[test]
fn no_key_no_code() {
    for s in [
        StageSetup::default(),
        diffuse_only(),
        keyed(diffuse_only(), false),
    ] {
        let key = ShaderKey::new(&s, &flat_kinds(&BOUND), Tier::Fast);
        assert!(!key.color_key);
        assert!(!key.to_string().contains("colorkey"), "{key}");
        let g = glsl::generate(&key).unwrap();
        assert!(!g.fragment.contains("colour key"), "{}", g.fragment);
        assert!(!g.interface.uniforms.contains(&UniformSlot::ColorKeyLow));
    }
    // Without a texture on stage 0 nothing is keyed either.
    let s = keyed(diffuse_only(), true);
    let mut bound = BOUND;
    bound[0] = false;
    assert!(!ShaderKey::new(&s, &flat_kinds(&bound), Tier::Fast).color_key);
}

#[test]
fn a_key_samples_stage_zero_and_discards() {
    let plain = ShaderKey::new(&diffuse_only(), &flat_kinds(&BOUND), Tier::Fast);
    assert_eq!(plain.stages[0].texture, StageTexture::None);
    let s = keyed(diffuse_only(), true);
    let key = ShaderKey::new(&s, &flat_kinds(&BOUND), Tier::Fast);
    assert!(key.color_key);
    assert!(key.to_string().ends_with("| colorkey"), "{key}");
    assert!(matches!(
        key.stages[0].texture,
        StageTexture::Bound { texcoord: 0 }
    ));
    let g = glsl::generate(&key).unwrap();
    assert!(
        g.fragment.contains(
            "if (all(greaterThanEqual(t0, u.colorkey_low)) && all(lessThan(t0, u.colorkey_high))) discard;"
        ),
        "{}",
        g.fragment
    );
    for slot in [UniformSlot::ColorKeyLow, UniformSlot::ColorKeyHigh] {
        assert!(g.interface.uniforms.contains(&slot));
    }
    assert!(g.interface.samplers.iter().any(|s| s.stage == 0));
    compile(&s, &flat_kinds(&BOUND), &Options::default()).unwrap_or_else(|e| panic!("{e}"));
}

#[test]
fn a_stage_zero_writing_unread_temp_keeps_the_test() {
    let mut s = keyed(diffuse_only(), true);
    s.stages[0].result = texstage_model::ResultTarget::Temp;
    let key = ShaderKey::new(&s, &flat_kinds(&BOUND), Tier::Fast);
    assert!(key.color_key);
    assert!(glsl::generate(&key)
        .unwrap()
        .fragment
        .contains("discard; // source colour key"));
}

#[test]
fn explain_says_why_a_key_does_nothing() {
    let mut s = keyed(diffuse_only(), true);
    let at = texstage_model::SourceLocation::new(std::path::Path::new("t.tss"), 1, 1);
    s.origins
        .insert(texstage_model::setup::StateRef::stage(1, "COLORKEY"), at.clone());
    s.origins
        .insert(texstage_model::setup::StateRef::render("COLORKEYENABLE"), at);
    let mut bound = BOUND;
    bound[0] = false;
    let key = ShaderKey::new(&s, &flat_kinds(&bound), Tier::Fast);
    let dropped = dropped_state(&s, &key);
    let names: Vec<&str> = dropped.iter().map(|d| d.state.as_str()).collect();
    assert!(names.contains(&"COLORKEYENABLE"), "{names:?}");
    assert!(names.contains(&"stage 1 COLORKEY"), "{names:?}");
}
