//! Cube textures on the GPU against the CPU reference (texstage-reference
//! `cube.rs`, its own face table) and hand values: point-sampled face
//! selection for directions near each face's centre and near its corners,
//! bilinear filtering inside the faces (away from the edges, where Vulkan
//! filters seamlessly and the reference clamps), and the generated
//! normalisation cube.
//!
//! Each direction is drawn as its own one-pixel quad with constant
//! coordinates, so a target of n pixels tests n directions exactly.

use texstage::{DrawDesc, PreparedSetup, Renderer};
use texstage_model::cube::CubeTexture;
use texstage_model::sampler::{SamplerState, TextureFilter};
use texstage_model::stage::{Arg, ArgSource, Combiner};
use texstage_model::{HostVertex, StageSetup, TextureImage, TextureKind, TextureOp, MAX_STAGES};

use crate::harness::{
    quad_triangles, quad_vertex, render_and_compare_framebuffer, with_renderer, EXACT, ROUNDING,
};

/// Stage 0 selects its cube texture (colour and alpha) with `filter`.
pub fn cube_setup(cube: TextureImage, filter: TextureFilter) -> PreparedSetup {
    cube_setup_with(cube, filter, |_| {})
}

/// [`cube_setup`] with stage 0's sampler state changed by `sampler` before
/// the cube is bound (the binding's levels follow the sampler state).
pub fn cube_setup_with(
    cube: TextureImage,
    filter: TextureFilter,
    sampler: impl FnOnce(&mut SamplerState),
) -> PreparedSetup {
    let mut s = StageSetup::default();
    let sel = Combiner {
        op: TextureOp::SelectArg1,
        args: [ArgSource::Current, ArgSource::Texture, ArgSource::Current].map(Arg::plain),
    };
    (s.stages[0].color, s.stages[0].alpha) = (sel, sel);
    for sampler in &mut s.samplers {
        (sampler.mag_filter, sampler.min_filter) = (filter, filter);
    }
    sampler(&mut s.samplers[0]);
    let mut textures: [Option<(TextureImage, TextureKind)>; MAX_STAGES] = Default::default();
    textures[0] = Some((cube, TextureKind::Cube));
    PreparedSetup::new(s, textures)
}

/// One one-pixel quad per direction, left to right on a `dirs.len()`×1
/// target; every set holds (x, y, z, 1).
pub fn direction_quads(dirs: &[[f32; 3]]) -> (Vec<HostVertex>, [u32; 2]) {
    let n = dirs.len() as f32;
    let mut data = Vec::new();
    for (i, d) in dirs.iter().enumerate() {
        let (x0, x1) = (2.0 * i as f32 / n - 1.0, 2.0 * (i + 1) as f32 / n - 1.0);
        let corner = |x: f32, y: f32| quad_vertex(x, y, 0.5, [1.0; 4], [0.0; 4], [d[0], d[1], d[2], 1.0]);
        let c = [
            corner(x0, 1.0),
            corner(x1, 1.0),
            corner(x0, -1.0),
            corner(x1, -1.0),
        ];
        data.extend(quad_triangles(c));
    }
    (data, [dirs.len() as u32, 1])
}

/// A cube of `size`² faces whose texel (x, y) of face f is
/// (40 f + 7, 255 x / (size − 1), 255 y / (size − 1), 255).
fn labelled_cube(size: u32) -> TextureImage {
    let faces = std::array::from_fn(|f| {
        let mut t = TextureImage::solid(size, size, [0; 4]);
        let scale = |v: u32| (255 * v / (size - 1)) as u8;
        t.rgba8 = (0..size * size)
            .flat_map(|i| [40 * f as u8 + 7, scale(i % size), scale(i / size), 255])
            .collect();
        t
    });
    CubeTexture::new(faces).expect("square faces").stacked()
}

fn draw(r: &mut Renderer, p: &PreparedSetup, dirs: &[[f32; 3]]) -> Vec<u8> {
    let (v, size) = direction_quads(dirs);
    r.draw(&DrawDesc::new(p, "cube test", &v, size))
        .unwrap_or_else(|e| panic!("render failed: {e}"))
        .rgba8
}

#[test]
fn point_sampling_selects_each_face_and_its_corner_texels() {
    // Per face: (direction near the centre, direction near the first
    // corner (s, t ≈ 0), near the opposite corner (s, t ≈ 1)), and the
    // texel each hits on a 4x4 face, by hand from the Vulkan table
    // (s = (sc/|ma| + 1)/2, t = (tc/|ma| + 1)/2, texel = floor(4 s)).
    // +X: sc = -rz, tc = -ry.
    // (2, 0.2, 0.2): s = t = (−0.1 + 1)/2 = 0.45 -> texel (1, 1).
    // (1, 0.9, 0.9): s = t = 0.05 -> (0, 0); (1, -0.9, -0.9): 0.95 -> (3, 3).
    let cases: [([f32; 3], u8, [u32; 2]); 18] = [
        ([2.0, 0.2, 0.2], 0, [1, 1]),
        ([1.0, 0.9, 0.9], 0, [0, 0]),
        ([1.0, -0.9, -0.9], 0, [3, 3]),
        // -X: sc = +rz, tc = -ry.
        ([-2.0, 0.2, 0.2], 1, [2, 1]),
        ([-1.0, 0.9, -0.9], 1, [0, 0]),
        ([-1.0, -0.9, 0.9], 1, [3, 3]),
        // +Y: sc = rx, tc = rz.
        ([0.2, 3.0, 0.2], 2, [2, 2]),
        ([-0.9, 1.0, -0.9], 2, [0, 0]),
        ([0.9, 1.0, 0.9], 2, [3, 3]),
        // -Y: sc = rx, tc = -rz.
        ([0.2, -3.0, 0.2], 3, [2, 1]),
        ([-0.9, -1.0, 0.9], 3, [0, 0]),
        ([0.9, -1.0, -0.9], 3, [3, 3]),
        // +Z: sc = rx, tc = -ry.
        ([0.2, 0.2, 0.5], 4, [2, 1]),
        ([-0.9, 0.9, 1.0], 4, [0, 0]),
        ([0.9, -0.9, 1.0], 4, [3, 3]),
        // -Z: sc = -rx, tc = -ry.
        ([0.2, 0.2, -0.5], 5, [1, 1]),
        ([0.9, 0.9, -1.0], 5, [0, 0]),
        ([-0.9, -0.9, -1.0], 5, [3, 3]),
    ];
    let dirs: Vec<[f32; 3]> = cases.iter().map(|c| c.0).collect();
    let p = cube_setup(labelled_cube(4), TextureFilter::Point);
    with_renderer(|r| {
        let got = draw(r, &p, &dirs);
        for (i, (d, face, [x, y])) in cases.iter().enumerate() {
            let want = [40 * face + 7, (85 * x) as u8, (85 * y) as u8, 255];
            assert_eq!(&got[4 * i..4 * i + 4], &want, "direction {d:?}");
        }
        let (v, size) = direction_quads(&dirs);
        let fb = render_and_compare_framebuffer(r, &p, &v, size, [0.0; 4]);
        assert!(
            fb.cmp.max_error <= EXACT,
            "reference differs by {}",
            fb.cmp.max_error
        );
    });
}

#[test]
fn bilinear_inside_faces_matches_the_reference() {
    // Directions whose (s, t) stay at least a texel from the face edges
    // on 8x8 faces (|sc|, |tc| <= 0.7 |ma|), on every face.
    let mut dirs = Vec::new();
    for axis in 0..3 {
        for sign in [1.0f32, -1.0] {
            for (a, b) in [
                (0.13, -0.61),
                (-0.7, 0.37),
                (0.05, 0.44),
                (0.66, 0.66),
                (-0.29, -0.08),
            ] {
                let mut d = [a, b, b * 0.5];
                d[axis] = sign * 1.3;
                let others: Vec<usize> = (0..3).filter(|&k| k != axis).collect();
                d[others[0]] = a * 1.3;
                d[others[1]] = b * 1.3;
                dirs.push(d);
            }
        }
    }
    let p = cube_setup(labelled_cube(8), TextureFilter::Linear);
    with_renderer(|r| {
        let (v, size) = direction_quads(&dirs);
        let fb = render_and_compare_framebuffer(r, &p, &v, size, [0.0; 4]);
        let (x, _, got, want) = fb.cmp.worst;
        assert!(
            fb.cmp.max_error <= ROUNDING,
            "bilinear cube differs by {}/255 at {:?}: GPU {got:?}, reference {:?}",
            fb.cmp.max_error,
            dirs[x as usize],
            want.map(|c| c * 255.0)
        );
    });
}

#[test]
fn normalisation_cube_returns_the_encoded_axis_and_matches_the_reference() {
    // 5x5 faces: the axis hits the centre texel (2, 2), which encodes the
    // axis itself: 128 + 127·(±1, 0, 0) -> (255 or 1, 128, 128).
    let axes = [
        ([3.0, 0.0, 0.0], [255, 128, 128]),
        ([-0.5, 0.0, 0.0], [1, 128, 128]),
        ([0.0, 2.0, 0.0], [128, 255, 128]),
        ([0.0, -2.0, 0.0], [128, 1, 128]),
        ([0.0, 0.0, 0.1], [128, 128, 255]),
        ([0.0, 0.0, -9.0], [128, 128, 1]),
    ];
    let dirs: Vec<[f32; 3]> = axes.iter().map(|a| a.0).collect();
    let p = cube_setup(CubeTexture::normalization(5).stacked(), TextureFilter::Point);
    with_renderer(|r| {
        let got = draw(r, &p, &dirs);
        for (i, (d, rgb)) in axes.iter().enumerate() {
            assert_eq!(&got[4 * i..4 * i + 3], rgb, "direction {d:?}");
        }
        let (v, size) = direction_quads(&dirs);
        let fb = render_and_compare_framebuffer(r, &p, &v, size, [0.0; 4]);
        assert!(
            fb.cmp.max_error <= EXACT,
            "reference differs by {}",
            fb.cmp.max_error
        );
    });
}

#[test]
fn bilinear_across_face_edges_and_corners_is_seamless_like_the_reference() {
    // Footprints that straddle an edge (one coordinate within half a texel
    // of ±1) or a corner (both): Vulkan reads the adjacent face, and the
    // reference does the same (texstage-reference cube.rs).
    let mut dirs = Vec::new();
    for &edge in &[0.97f32, 0.99, 1.0] {
        for &(a, b) in &[(0.3f32, 1.0f32), (-0.55, 1.0), (1.0, 1.0), (-1.0, 1.0)] {
            for sign in [1.0f32, -1.0] {
                dirs.push([sign, a * edge, b * edge]);
                dirs.push([b * edge, sign, a * edge]);
                dirs.push([a * edge, -b * edge, sign]);
            }
        }
    }
    let p = cube_setup(labelled_cube(8), TextureFilter::Linear);
    with_renderer(|r| {
        let (v, size) = direction_quads(&dirs);
        let fb = render_and_compare_framebuffer(r, &p, &v, size, [0.0; 4]);
        let (x, _, got, want) = fb.cmp.worst;
        assert!(
            fb.cmp.max_error <= ROUNDING,
            "seamless cube differs by {}/255 at {:?}: GPU {got:?}, reference {:?}",
            fb.cmp.max_error,
            dirs[x as usize],
            want.map(|c| c * 255.0)
        );
    });
}

/// The shortest and longest light vector a scene's stage 0 delivers, its
/// setup cut down to stage 0 alone (colour = the stage's `arg`), decoded
/// with `decode` from each covered pixel.
fn light_vector_lengths(r: &mut Renderer, scene: &str, arg: ArgSource, decode: fn(u8) -> f32) -> (f32, f32) {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenes")
        .join(scene);
    let scene = texstage_model::scene::Scene::load(&path).expect("scene loads");
    let mut p = texstage::prepare(&scene).expect("scene prepares");
    let s = &mut p.setup.stages;
    s[0].color = Combiner {
        op: TextureOp::SelectArg1,
        args: [ArgSource::Current, arg, ArgSource::Current].map(Arg::plain),
    };
    s[1].color.op = TextureOp::Disable;
    let v = texstage::geometry::build(&scene);
    let out = r
        .draw(&DrawDesc::new(&p, "light vector", &v, scene.size))
        .expect("renders");
    let mut range = (f32::MAX, 0.0f32);
    for px in out.rgba8.chunks_exact(4).filter(|px| px[3] == 255) {
        let l = px[..3].iter().map(|&c| decode(c).powi(2)).sum::<f32>().sqrt();
        range = (range.0.min(l), range.1.max(l));
    }
    range
}

#[test]
fn normalisation_cube_keeps_the_light_vector_unit_length_where_the_vertex_colour_shortens() {
    // The lecture's shortcoming (§3, "Problem with the vertex colour") and its
    // fix, on the scenes themselves: dot3_diffuse interpolates the encoded
    // unit vector in the diffuse colour (0.5 v + 0.5) and it shortens between
    // vertices; dot3_normcube renormalises per pixel (128 + 127 v).
    with_renderer(|r| {
        let diffuse = light_vector_lengths(r, "dot3_diffuse.toml", ArgSource::Diffuse, |c| {
            2.0 * f32::from(c) / 255.0 - 1.0
        });
        let cube = light_vector_lengths(r, "dot3_normcube.toml", ArgSource::Texture, |c| {
            (f32::from(c) - 128.0) / 127.0
        });
        eprintln!("light vector length: vertex colour {diffuse:?}, normalisation cube {cube:?}");
        assert!(
            diffuse.0 < 0.8,
            "the vertex colour should shorten visibly: {diffuse:?}"
        );
        assert!(
            cube.0 > 0.98 && cube.1 < 1.02,
            "the cube keeps unit length: {cube:?}"
        );
    });
}
