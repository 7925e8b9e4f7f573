//! Texgen and cube stages in the generator: the key records them, the
//! vertex shader reads exactly the camera-space inputs a mode needs, a cube
//! stage samples a `samplerCube` with three components, and every variant
//! compiles with glslang.

use texstage_model::stage::{TextureOp, IDENTITY};
use texstage_model::texgen::TexGen;
use texstage_model::{StageKinds, StageSetup, TextureKind, MAX_STAGES};
use texstage_shadergen::{compile_key, ShaderKey, Tier, VertexInput};

const BOUND: StageKinds = [Some(TextureKind::Flat); MAX_STAGES];

fn one_stage(texgen: TexGen, flags: u32, matrix: [f32; 16]) -> StageSetup {
    let mut s = StageSetup::default();
    s.stages[0].color.op = TextureOp::SelectArg1;
    s.stages[0].texcoord_index = 5;
    s.stages[0].texgen = texgen;
    s.stages[0].transform.flags = flags;
    s.stages[0].transform.matrix = matrix;
    s
}

fn kinds(cube: bool) -> StageKinds {
    [Some(if cube {
        TextureKind::Cube
    } else {
        TextureKind::Flat
    }); MAX_STAGES]
}

#[test]
fn each_texgen_mode_reads_only_its_camera_space_inputs() {
    let cases = [
        (TexGen::CameraSpaceNormal, vec![VertexInput::CameraNormal]),
        (TexGen::CameraSpacePosition, vec![VertexInput::CameraPosition]),
        (
            TexGen::CameraSpaceReflectionVector,
            vec![VertexInput::CameraNormal, VertexInput::CameraPosition],
        ),
    ];
    for (mode, wanted) in cases {
        for cube in [false, true] {
            let key = ShaderKey::new(&one_stage(mode, 0, IDENTITY), &kinds(cube), Tier::Fast);
            assert_eq!(key.stages[0].texgen, mode);
            let text = key.to_string();
            assert!(
                text.contains(&format!("tex@{}", mode.d3d_name().to_ascii_lowercase())),
                "{text}"
            );
            assert_eq!(text.contains(" cube"), cube, "{text}");
            let shader = compile_key(key).unwrap_or_else(|e| panic!("{mode:?}: {e}"));
            let inputs = &shader.glsl.interface.vertex_inputs;
            for w in &wanted {
                assert!(inputs.contains(w), "{mode:?} lacks {w:?}: {inputs:?}");
            }
            // The vertex's own set 5 is not read.
            assert!(!inputs.contains(&VertexInput::TexCoord(5)), "{inputs:?}");
            let sampler = if cube { "samplerCube" } else { "sampler2D" };
            assert!(shader.glsl.fragment.contains(sampler), "{}", shader.glsl.fragment);
        }
    }
}

#[test]
fn passthru_keeps_the_set_and_texgen_ignores_it() {
    let a = ShaderKey::new(&one_stage(TexGen::PassThru, 0, IDENTITY), &BOUND, Tier::Fast);
    assert!(a.to_string().contains("tex@tc5"), "{a}");
    // With texgen the set number is unused: two setups differing only in it share a key.
    let mut other = one_stage(TexGen::CameraSpaceNormal, 0, IDENTITY);
    other.stages[0].texcoord_index = 2;
    let b = ShaderKey::new(
        &one_stage(TexGen::CameraSpaceNormal, 0, IDENTITY),
        &BOUND,
        Tier::Fast,
    );
    assert_eq!(b, ShaderKey::new(&other, &BOUND, Tier::Fast));
}

#[test]
fn cube_coordinates_take_three_components_and_count3_matrix_compiles() {
    let mut m = IDENTITY;
    m[0] = 0.0;
    m[2] = 1.0; // x' = z
    m[10] = 0.0;
    m[8] = 1.0; // z' = x
    let key = ShaderKey::new(
        &one_stage(TexGen::CameraSpaceReflectionVector, 3, m),
        &kinds(true),
        Tier::Fast,
    );
    let t = key.stages[0].transform.expect("a matrix is recorded");
    assert!(t.matrix && t.count == 3 && !t.projected);
    let shader = compile_key(key).expect("compiles");
    assert!(
        shader.glsl.fragment.contains("texture(ts_tex0, v_stc0.xyz)"),
        "{}",
        shader.glsl.fragment
    );
    assert!(
        shader.glsl.vertex.contains("u.texmatrix0_2"),
        "{}",
        shader.glsl.vertex
    );
    // COUNT3 with the identity on a cube changes nothing and is dropped;
    // PROJECTED is never applied to a cube coordinate.
    let plain = ShaderKey::new(
        &one_stage(TexGen::PassThru, 3 | 256, IDENTITY),
        &kinds(true),
        Tier::Fast,
    );
    assert_eq!(plain.stages[0].transform, None);
    let shader = compile_key(plain).expect("compiles");
    assert!(
        shader.glsl.fragment.contains("texture(ts_tex0, v_tc5.xyz)"),
        "{}",
        shader.glsl.fragment
    );
}
