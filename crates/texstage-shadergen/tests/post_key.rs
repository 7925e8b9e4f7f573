//! The post-cascade part of the key and the shader: dead render state
//! (fog with FOGENABLE FALSE, the alpha test's values with ALPHATESTENABLE
//! FALSE or ALPHAFUNC ALWAYS, blending, which is pipeline state) never
//! changes the key; live state always does; uniforms and the specular
//! varying are declared only when used; every combination compiles.

#[allow(dead_code)]
mod common;

use common::*;
use proptest::prelude::*;
use texstage_model::binding::flat_kinds;
use texstage_model::post_cascade::{Blend, BlendOp, CompareFunc, FogFormula, FogMode};
use texstage_model::setup::StateRef;
use texstage_model::{RenderState, SourceLocation, StageSetup, MAX_STAGES};
use texstage_shadergen::{compile, dropped_state, glsl, Options, ShaderKey, Tier, UniformSlot, VertexInput};

fn key(setup: &StageSetup, bound: &[bool; MAX_STAGES]) -> ShaderKey {
    ShaderKey::new(setup, &flat_kinds(bound), Tier::Fast)
}

fn fog_mode() -> impl Strategy<Value = FogMode> {
    proptest::sample::select(FogMode::ALL)
}

fn finite() -> impl Strategy<Value = f32> {
    -4.0f32..4.0
}

/// Random values for every fog, alpha-test-value and blend state.
fn scramble() -> impl Strategy<Value = RenderState> {
    (
        (fog_mode(), fog_mode(), any::<u32>(), finite(), finite(), finite()),
        (0u32..256, proptest::sample::select(CompareFunc::ALL)),
        (
            any::<bool>(),
            proptest::sample::select(Blend::ALL),
            proptest::sample::select(Blend::ALL),
            proptest::sample::select(BlendOp::ALL),
            any::<u32>(),
            0u32..16,
        ),
    )
        .prop_map(
            |((table, vertex, fc, start, end, density), (aref, func), blend)| RenderState {
                fog_table_mode: table,
                fog_vertex_mode: vertex,
                fog_color: fc,
                fog_start: start,
                fog_end: end,
                fog_density: density,
                alpha_ref: aref,
                alpha_func: func,
                alpha_blend_enable: blend.0,
                src_blend: blend.1,
                dest_blend: blend.2,
                blend_op: blend.3,
                blend_factor: blend.4,
                color_write_enable: blend.5,
                ..RenderState::default()
            },
        )
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    /// With FOGENABLE and ALPHATESTENABLE FALSE, no fog, alpha-test or
    /// blend value changes the key or the generated shader.
    #[test]
    fn dead_post_state_never_changes_the_key(
        (setup, bound) in setup_with(stage_with(ops(), alpha_ops())),
        junk in scramble(),
        specular in any::<bool>(),
    ) {
        let mut base = setup.clone();
        base.render.specular_enable = specular;
        let mut changed = base.clone();
        changed.render = RenderState {
            texture_factor: base.render.texture_factor,
            specular_enable: specular,
            fog_enable: false,
            alpha_test_enable: false,
            ..junk
        };
        prop_assert_eq!(key(&base, &bound), key(&changed, &bound));
        if let (Ok(a), Ok(b)) = (glsl::generate(&key(&base, &bound)), glsl::generate(&key(&changed, &bound))) {
            prop_assert_eq!(a, b);
        }
    }

    /// With fog and the alpha test on, the values that are uniforms
    /// (FOGCOLOR, FOGSTART/END/DENSITY, ALPHAREF) and the blend state still
    /// never change the key; the formulas do.
    #[test]
    fn uniform_and_pipeline_state_stays_out_of_the_key(
        (setup, bound) in setup_with(stage_with(ops(), alpha_ops())),
        a in scramble(),
        b in scramble(),
    ) {
        let mut x = setup.clone();
        x.render = RenderState { fog_enable: true, alpha_test_enable: true, ..a };
        let mut y = setup;
        y.render = RenderState {
            fog_table_mode: a.fog_table_mode,
            fog_vertex_mode: a.fog_vertex_mode,
            alpha_func: a.alpha_func,
            fog_enable: true,
            alpha_test_enable: true,
            ..b
        };
        prop_assert_eq!(key(&x, &bound), key(&y, &bound));
    }
}

#[test]
fn live_post_state_changes_the_key() {
    let bound = [true; MAX_STAGES];
    let base = StageSetup::default();
    let k0 = key(&base, &bound);
    assert!(k0.post.is_empty());
    let mut seen = vec![k0.clone()];
    let mut with = |f: &dyn Fn(&mut RenderState)| {
        let mut s = base.clone();
        f(&mut s.render);
        let k = key(&s, &bound);
        assert!(!seen.contains(&k), "{k} repeats an earlier key");
        seen.push(k);
    };
    with(&|r| r.specular_enable = true);
    for m in [FogMode::None, FogMode::Exp, FogMode::Exp2, FogMode::Linear] {
        with(&|r| {
            r.fog_enable = true;
            r.fog_table_mode = m;
        });
    }
    for &f in CompareFunc::ALL.iter().filter(|&&f| f != CompareFunc::Always) {
        with(&|r| {
            r.alpha_test_enable = true;
            r.alpha_func = f;
        });
    }
    // ALWAYS is the same as no alpha test; vertex EXP is table EXP.
    let mut s = base.clone();
    s.render.alpha_test_enable = true;
    assert_eq!(key(&s, &bound), k0);
    let mut v = base.clone();
    v.render.fog_enable = true;
    v.render.fog_vertex_mode = FogMode::Exp;
    let mut t = v.clone();
    t.render.fog_table_mode = FogMode::Exp;
    assert_eq!(key(&v, &bound), key(&t, &bound));
    assert_eq!(key(&v, &bound).post.fog, Some(FogFormula::Exp));
}

#[test]
fn every_post_combination_compiles_and_declares_only_what_it_uses() {
    let bound = [false; MAX_STAGES];
    let fogs = [
        None,
        Some(FogMode::None),
        Some(FogMode::Linear),
        Some(FogMode::Exp),
        Some(FogMode::Exp2),
    ];
    for specular in [false, true] {
        for fog in fogs {
            for &func in CompareFunc::ALL {
                let mut s = StageSetup::default();
                s.stages[0].color.op = texstage_model::TextureOp::SelectArg1;
                s.stages[0].color.args[1] = texstage_model::Arg::plain(texstage_model::ArgSource::Diffuse);
                s.stages[0].alpha.args[1] = texstage_model::Arg::plain(texstage_model::ArgSource::Diffuse);
                s.render.specular_enable = specular;
                s.render.fog_enable = fog.is_some();
                s.render.fog_table_mode = fog.unwrap_or(FogMode::None);
                s.render.alpha_test_enable = true;
                s.render.alpha_func = func;
                let shader = compile(&s, &flat_kinds(&bound), &Options::default())
                    .unwrap_or_else(|e| panic!("{specular} {fog:?} {func:?}: {e}"));
                let i = &shader.glsl.interface;
                let uses_specular = specular || fog == Some(FogMode::None);
                assert_eq!(i.vertex_inputs.contains(&VertexInput::Specular), uses_specular);
                let depth_fog = matches!(fog, Some(FogMode::Linear | FogMode::Exp | FogMode::Exp2));
                assert_eq!(i.uniforms.contains(&UniformSlot::FogParams), depth_fog);
                assert_eq!(i.uniforms.contains(&UniformSlot::FogColor), fog.is_some());
                let tests = func != CompareFunc::Always;
                assert_eq!(i.uniforms.contains(&UniformSlot::AlphaRef), tests);
                assert_eq!(
                    shader.glsl.fragment.contains("discard"),
                    tests,
                    "{}",
                    shader.glsl.fragment
                );
                assert_eq!(shader.glsl.fragment.contains("gl_FragCoord.z"), depth_fog);
            }
        }
    }
}

#[test]
fn post_order_is_specular_then_fog_then_alpha_test() {
    let mut s = StageSetup::default();
    s.render.specular_enable = true;
    s.render.fog_enable = true;
    s.render.fog_table_mode = FogMode::Linear;
    s.render.alpha_test_enable = true;
    s.render.alpha_func = CompareFunc::Greater;
    let g = glsl::generate(&key(&s, &[true; MAX_STAGES])).unwrap();
    let at = |needle: &str| {
        g.fragment
            .find(needle)
            .unwrap_or_else(|| panic!("{needle}\n{}", g.fragment))
    };
    assert!(at("ts_specular_add") < at("ts_fog("));
    assert!(at("ts_fog(") < at("discard"));
    assert!(at("discard") < at("o_color = cur"));
    assert!(key(&s, &[true; MAX_STAGES])
        .to_string()
        .ends_with(" | post: spec+fog=linear+atest=greater"));
}

#[test]
fn dropped_render_state_has_reasons() {
    let mut s = StageSetup::default();
    let here = SourceLocation::new(std::path::Path::new("x.tss"), 1, 1);
    for name in [
        "ALPHAREF",
        "ALPHAFUNC",
        "FOGCOLOR",
        "FOGTABLEMODE",
        "FOGVERTEXMODE",
        "FOGSTART",
        "FOGEND",
        "FOGDENSITY",
        "SRCBLEND",
        "DESTBLEND",
        "BLENDOP",
        "BLENDFACTOR",
        "SPECULARENABLE",
        "COLORWRITEENABLE",
    ] {
        s.origins.insert(StateRef::render(name), here.clone());
    }
    let reasons = |s: &StageSetup| -> Vec<String> {
        dropped_state(s, &key(s, &[false; MAX_STAGES]))
            .into_iter()
            .map(|d| d.to_string())
            .collect()
    };
    let all = reasons(&s);
    assert!(
        all.contains(&"ALPHAREF: ALPHATESTENABLE is FALSE".to_string()),
        "{all:#?}"
    );
    assert!(
        all.contains(&"FOGDENSITY: FOGENABLE is FALSE".to_string()),
        "{all:#?}"
    );
    assert!(
        all.contains(&"BLENDOP: ALPHABLENDENABLE is FALSE".to_string()),
        "{all:#?}"
    );
    assert!(!all
        .iter()
        .any(|d| d.starts_with("SPECULARENABLE") || d.starts_with("COLORWRITEENABLE")));
    s.render.fog_enable = true;
    s.render.fog_table_mode = FogMode::Linear;
    s.render.alpha_test_enable = true;
    s.render.alpha_blend_enable = true;
    s.render.src_blend = Blend::BothSrcAlpha;
    let live = reasons(&s);
    for want in [
        "FOGVERTEXMODE: FOGTABLEMODE is not NONE, and table fog takes precedence over vertex fog",
        "FOGDENSITY: the fog is neither EXP nor EXP2",
        "ALPHAREF: ALPHAFUNC ALWAYS passes every pixel",
        "DESTBLEND: SRCBLEND BOTHSRCALPHA/BOTHINVSRCALPHA sets the destination factor too",
        "BLENDFACTOR: no blend factor is BLENDFACTOR or INVBLENDFACTOR",
    ] {
        assert!(live.contains(&want.to_string()), "{want}\n{live:#?}");
    }
    for alive in [
        "FOGSTART",
        "FOGEND",
        "FOGCOLOR",
        "ALPHAFUNC",
        "SRCBLEND",
        "BLENDOP",
    ] {
        assert!(
            !live.iter().any(|d| d.starts_with(&format!("{alive}:"))),
            "{alive}\n{live:#?}"
        );
    }
}
