//! `D3DRS_SHADEMODE` in the key: FLAT is recorded only when the shader
//! reads a vertex colour, and then makes exactly the colour varyings `flat`.

use texstage_model::post_cascade::ShadeMode;
use texstage_model::{Arg, ArgSource, StageSetup, TextureKind, TextureOp, MAX_STAGES};
use texstage_shadergen::{compile, glsl, Options, ShaderKey, Tier};

fn select(source: ArgSource, shade: ShadeMode) -> StageSetup {
    let mut s = StageSetup::default();
    s.render.shade_mode = shade;
    s.stages[0].color.op = TextureOp::SelectArg1;
    s.stages[0].color.args[1] = Arg::plain(source);
    s.stages[0].alpha.op = TextureOp::SelectArg1;
    s.stages[0].alpha.args[1] = Arg::plain(source);
    s
}

#[test]
fn flat_is_keyed_only_when_a_vertex_colour_is_read() {
    let bound = [Some(TextureKind::Flat); MAX_STAGES];
    let key = |s: &StageSetup| ShaderKey::new(s, &bound, Tier::Fast);
    let gouraud = key(&select(ArgSource::Diffuse, ShadeMode::Gouraud));
    let flat = key(&select(ArgSource::Diffuse, ShadeMode::Flat));
    let phong = key(&select(ArgSource::Diffuse, ShadeMode::Phong));
    assert!(flat.flat_colours && !gouraud.flat_colours);
    assert_eq!(phong, gouraud, "PHONG shades as GOURAUD");
    assert!(flat.to_string().ends_with("shade=flat"), "{flat}");
    // TFACTOR only: no colour varying, so FLAT changes nothing.
    let tf_flat = key(&select(ArgSource::TFactor, ShadeMode::Flat));
    assert_eq!(tf_flat, key(&select(ArgSource::TFactor, ShadeMode::Gouraud)));
    let mut spec = select(ArgSource::Specular, ShadeMode::Flat);
    spec.render.specular_enable = true;
    let g = glsl::generate(&key(&spec)).expect("generates");
    assert!(g.fragment.contains("flat in vec4 v_specular"), "{}", g.fragment);
    let g = glsl::generate(&flat).expect("generates");
    assert!(g.fragment.contains("flat in vec4 v_diffuse"), "{}", g.fragment);
    assert!(g.vertex.contains("flat out vec4 v_diffuse"), "{}", g.vertex);
    compile(
        &select(ArgSource::Diffuse, ShadeMode::Flat),
        &bound,
        &Options::default(),
    )
    .expect("compiles");
}
