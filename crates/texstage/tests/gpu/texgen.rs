//! Texgen (`D3DTSS_TCI_CAMERASPACE*`) on the GPU against the CPU reference
//! (texstage-reference `texgen.rs`, computed per vertex and rasterised) and
//! hand values.
//!
//! The fullscreen quad's camera space (texstage::geometry): position
//! (x, y, 1) for clip (x, y), normal (0, 0, −1) (facing the eye in
//! Direct3D's left-handed camera space). The generated vector addresses a
//! normalisation cube (odd face size, point sampled), so each pixel shows
//! the encoded direction 128 + 127·normalize(g), which is derived by hand:
//!
//! - CAMERASPACENORMAL: g = (0, 0, −1) everywhere -> (128, 128, 1).
//! - CAMERASPACEPOSITION: g = (x, y, 1) at the pixel centre.
//! - CAMERASPACEREFLECTIONVECTOR: E = −(x, y, 1)/L, E·N = 1/L, so
//!   R = 2(E·N)N − E = (x, y, −1)/L: the view ray mirrored in the z = 1 plane.
//!
//! Position and reflection vary across the quad: interpolated per vertex
//! (the GPU) the position is exact, the reflection is the interpolation of
//! the vertices' reflections, which the reference reproduces; the hand
//! values allow the cube's direction quantisation (2/255 on 65² faces;
//! measured 1.18/255). On this quad every corner is √3 from the eye, so
//! the interpolated reflection is (x, y, −1)/√3, the per-pixel direction
//! scaled: the same bound holds for it (measured 1.18/255 as well).

use texstage::{DrawDesc, PreparedSetup, Renderer};
use texstage_model::cube::CubeTexture;
use texstage_model::sampler::TextureFilter;
use texstage_model::stage::TextureTransform;
use texstage_model::texgen::TexGen;

use crate::cube::cube_setup;
use crate::harness::{fullscreen_quad, render_and_compare_framebuffer, with_renderer, EXACT};

const SIZE: [u32; 2] = [16, 16];

fn texgen_setup(mode: TexGen, transform: TextureTransform) -> PreparedSetup {
    let mut p = cube_setup(CubeTexture::normalization(65).stacked(), TextureFilter::Point);
    p.setup.stages[0].texgen = mode;
    // The set the stage names is ignored with texgen.
    p.setup.stages[0].texcoord_index = 6;
    p.setup.stages[0].transform = transform;
    p
}

fn encode(v: [f32; 3]) -> [f32; 3] {
    let l = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    v.map(|c| 128.0 + 127.0 * c / l)
}

/// Renders, compares with the reference ([`EXACT`]: point sampling, measured
/// 0.00/255 on every test) and with `hand(x, y)`
/// at each pixel centre (clip x, y) within `tolerance`.
fn check(
    r: &mut Renderer,
    p: &PreparedSetup,
    what: &str,
    hand: &dyn Fn(f32, f32) -> [f32; 3],
    tolerance: f32,
) {
    let v = fullscreen_quad([1.0; 4], [0.0; 4]);
    let fb = render_and_compare_framebuffer(r, p, &v, SIZE, [0.0; 4]);
    let (x, y, got, want) = fb.cmp.worst;
    assert!(
        fb.cmp.max_error <= EXACT,
        "{what}: GPU and reference differ by {}/255 at ({x}, {y}): GPU {got:?}, reference {:?}",
        fb.cmp.max_error,
        want.map(|c| c * 255.0)
    );
    let out = r.draw(&DrawDesc::new(p, what, &v, SIZE)).expect("renders");
    for py in 0..SIZE[1] {
        for px in 0..SIZE[0] {
            let cx = 2.0 * (px as f32 + 0.5) / SIZE[0] as f32 - 1.0;
            let cy = 1.0 - 2.0 * (py as f32 + 0.5) / SIZE[1] as f32;
            let want = hand(cx, cy);
            let i = 4 * (py * SIZE[0] + px) as usize;
            for c in 0..3 {
                let err = (f32::from(out.rgba8[i + c]) - want[c]).abs();
                assert!(
                    err <= tolerance,
                    "{what}: pixel ({px}, {py}) channel {c}: GPU {} vs hand {want:?}",
                    out.rgba8[i + c]
                );
            }
        }
    }
}

#[test]
fn camera_space_normal_of_a_facing_quad_is_minus_z() {
    let p = texgen_setup(TexGen::CameraSpaceNormal, TextureTransform::default());
    with_renderer(|r| check(r, &p, "CAMERASPACENORMAL", &|_, _| [128.0, 128.0, 1.0], 0.0));
}

#[test]
fn camera_space_position_is_the_view_ray() {
    let p = texgen_setup(TexGen::CameraSpacePosition, TextureTransform::default());
    with_renderer(|r| check(r, &p, "CAMERASPACEPOSITION", &|x, y| encode([x, y, 1.0]), 2.0));
}

#[test]
fn camera_space_reflection_mirrors_the_view_ray() {
    let p = texgen_setup(TexGen::CameraSpaceReflectionVector, TextureTransform::default());
    // Per-vertex reflections interpolated point the per-pixel way here (the
    // module docs): the cube's quantisation bound, as for the position.
    with_renderer(|r| {
        check(
            r,
            &p,
            "CAMERASPACEREFLECTIONVECTOR",
            &|x, y| encode([x, y, -1.0]),
            2.0,
        )
    });
}

#[test]
fn texgen_goes_through_a_count3_texture_matrix() {
    // A 90° turn about y as a row-vector matrix: (x, y, z, 1)·M = (z, y, −x):
    // rows _1 = (0, 0, −1, 0), _2 = (0, 1, 0, 0), _3 = (1, 0, 0, 0), _4 = (0, 0, 0, 1).
    let m = [
        0.0, 0.0, -1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0,
    ];
    let t = TextureTransform { flags: 3, matrix: m };
    // The normal (0, 0, −1) becomes (−1, 0, 0): the −X face's centre.
    let p = texgen_setup(TexGen::CameraSpaceNormal, t);
    with_renderer(|r| check(r, &p, "NORMAL COUNT3", &|_, _| [1.0, 128.0, 128.0], 0.0));
    // The position (x, y, 1) becomes (1, y, −x).
    let p = texgen_setup(TexGen::CameraSpacePosition, t);
    with_renderer(|r| check(r, &p, "POSITION COUNT3", &|x, y| encode([1.0, y, -x]), 2.0));
}

#[test]
fn texgen_feeds_a_2d_stage_through_a_count2_matrix() {
    // CAMERASPACEPOSITION (x, y, 1) times rows _1 = (0.5, 0, 0, 0),
    // _2 = (0, -0.5, 0, 0), _3 = (0.5, 0.5, 0, 0), _4 = 0 gives
    // (u, v) = (0.5 x + 0.5, 0.5 − 0.5 y): the pixel's position on the
    // screen, so a 4×4 texture point-sampled on the 16×16 target shows
    // texel (px / 4, py / 4) at pixel (px, py).
    let m = [
        0.5, 0.0, 0.0, 0.0, 0.0, -0.5, 0.0, 0.0, 0.5, 0.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
    ];
    let p = texgen_setup(
        TexGen::CameraSpacePosition,
        TextureTransform { flags: 2, matrix: m },
    );
    let mut tex = texstage_model::TextureImage::solid(4, 4, [0; 4]);
    tex.rgba8 = (0..16u8)
        .flat_map(|i| [i * 16, 255 - i * 16, 7 * i, 255])
        .collect();
    let mut textures: [Option<texstage_model::TextureImage>; texstage_model::MAX_STAGES] = Default::default();
    textures[0] = Some(tex);
    let p = PreparedSetup::flat(p.setup, textures);
    let texel = |x: f32, y: f32| {
        let (px, py) = (((x + 1.0) * 8.0) as u32, ((1.0 - y) * 8.0) as u32);
        let i = (py / 4 * 4 + px / 4) as f32;
        [i * 16.0, 255.0 - i * 16.0, 7.0 * i]
    };
    with_renderer(|r| check(r, &p, "POSITION COUNT2 on 2D", &texel, 0.0));
}
