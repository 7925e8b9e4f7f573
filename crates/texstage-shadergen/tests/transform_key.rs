//! `D3DTSS_TEXTURETRANSFORMFLAGS` and the texture matrix in the key, the
//! generated code and the dropped-state report.

use std::path::Path;

use texstage_model::binding::flat_kinds;
use texstage_model::tss::parse_tss;
use texstage_model::MAX_STAGES;
use texstage_shadergen::key::KeyTransform;
use texstage_shadergen::{dropped_state, glsl, ShaderKey, Tier, UniformSlot};

const BOUND: [bool; MAX_STAGES] = [true; MAX_STAGES];
const MATRIX: &str = "D3DXMATRIX m(2,0,0,0, 0,2,0,0, 0,0,1,0, 0,0,0,1);";

fn key_of(text: &str, bound: &[bool; MAX_STAGES]) -> (ShaderKey, texstage_model::StageSetup) {
    let s = parse_tss(text, Path::new("t.tss")).expect("parses");
    (ShaderKey::new(&s, &flat_kinds(bound), Tier::Fast), s)
}

#[test]
fn transform_on_a_stage_that_samples_nothing_is_dead() {
    let base = "SetTextureStageState(0, D3DTSS_COLOROP, D3DTOP_SELECTARG1);
SetTextureStageState(0, D3DTSS_COLORARG1, D3DTA_DIFFUSE);
SetTextureStageState(0, D3DTSS_ALPHAARG1, D3DTA_DIFFUSE);";
    let with = format!(
        "{base}\n{MATRIX}\nSetTransform(D3DTS_TEXTURE0, &m);
SetTextureStageState(0, D3DTSS_TEXTURETRANSFORMFLAGS, D3DTTFF_COUNT3 | D3DTTFF_PROJECTED);"
    );
    let (plain, _) = key_of(base, &BOUND);
    let (k, s) = key_of(&with, &BOUND);
    assert_eq!(plain, k);
    let dropped = dropped_state(&s, &k);
    for state in ["stage 0 TEXTURETRANSFORMFLAGS", "stage 0 TEXTURETRANSFORM"] {
        let d = dropped
            .iter()
            .find(|d| d.state == state)
            .unwrap_or_else(|| panic!("{dropped:?}"));
        assert!(d.reason.contains("samples no texture"), "{d}");
    }
    // Sampled (implicitly, by BLENDTEXTUREALPHA's α) but unbound: still dead.
    let sampled = "SetTextureStageState(0, D3DTSS_COLOROP, D3DTOP_BLENDTEXTUREALPHA);
SetTextureStageState(0, D3DTSS_COLORARG1, D3DTA_TFACTOR);
SetTextureStageState(0, D3DTSS_TEXTURETRANSFORMFLAGS, D3DTTFF_COUNT3 | D3DTTFF_PROJECTED);";
    let (k, s) = key_of(sampled, &[false; MAX_STAGES]);
    assert!(k.stages[0].transform.is_none());
    assert!(dropped_state(&s, &k)
        .iter()
        .any(|d| d.reason.contains("no texture is bound")));
}

#[test]
fn the_key_records_count_projection_and_matrix() {
    let flags = |f: &str, m: bool| {
        let set = if m {
            format!("{MATRIX}\nSetTransform(D3DTS_TEXTURE0, &m);")
        } else {
            String::new()
        };
        let text = format!("{set}\nSetTextureStageState(0, D3DTSS_TEXTURETRANSFORMFLAGS, {f});");
        key_of(&text, &BOUND)
    };
    let (k, s) = flags("D3DTTFF_COUNT2", false);
    assert_eq!(k.stages[0].transform, None);
    assert!(dropped_state(&s, &k)
        .iter()
        .any(|d| d.reason.contains("leaves (u, v) unchanged")));
    let (k, _) = flags("D3DTTFF_DISABLE", true);
    assert_eq!(k.stages[0].transform, None);
    let (k, _) = flags("D3DTTFF_COUNT3 | D3DTTFF_PROJECTED", false);
    let want = KeyTransform {
        count: 3,
        projected: true,
        matrix: false,
    };
    assert_eq!(k.stages[0].transform, Some(want));
    let g = glsl::generate(&k).expect("generates");
    assert!(g.fragment.contains("v_tc0.xy / v_tc0.z"), "{}", g.fragment);
    assert!(!g.vertex.contains("uniform"), "{}", g.vertex);
    let (k, _) = flags("D3DTTFF_COUNT4 | D3DTTFF_PROJECTED", true);
    assert_eq!(
        k.stages[0].transform,
        Some(KeyTransform {
            count: 4,
            projected: true,
            matrix: true
        })
    );
    assert!(k.to_string().contains("count4|projected matrix"), "{k}");
    let g = glsl::generate(&k).expect("generates");
    assert!(g.fragment.contains("v_stc0.xy / v_stc0.w"), "{}", g.fragment);
    assert!(g.vertex.contains("u.texmatrix0_0"), "{}", g.vertex);
    assert!((0..4).all(|r| g.interface.uniforms.contains(&UniformSlot::TexMatrix(0, r))));
    let lines = texstage_shadergen::modelled_stages(&k).join("\n");
    assert!(
        lines.contains("texture matrix (vertex shader), COUNT4 PROJECTED (divides by component 4)"),
        "{lines}"
    );
    texstage_shadergen::compile_key(k).expect("compiles");
}

#[test]
fn matrix_values_are_uniforms_not_key() {
    let a = format!("{MATRIX}\nSetTransform(D3DTS_TEXTURE0, &m);\nSetTextureStageState(0, D3DTSS_TEXTURETRANSFORMFLAGS, D3DTTFF_COUNT2);");
    let b = a.replace("2,0,0,0, 0,2", "3,0,0,0, 0,5");
    assert_eq!(key_of(&a, &BOUND).0, key_of(&b, &BOUND).0);
}
