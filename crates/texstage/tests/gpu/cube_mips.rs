//! Mipmapped cube maps on the GPU against the CPU reference: per-face
//! box-filtered chains and the level of detail of the Vulkan
//! specification's cube-map derivative rule (texstage-reference `cube.rs`).
//!
//! The textures make a wrong level visible: each channel of level 0 is a
//! checkerboard of its own period (R 2, G 4, B 8, A 16 texels), so the box
//! filter flattens R to grey at level 1, G at level 2, and so on, and the
//! level a pixel read shows in which channels still alternate.
//!
//! Directions vary across one full-screen quad (each corner its own), so
//! the derivatives and λ vary from pixel to pixel and cross level
//! boundaries. The reference is fed the GPU's captured interpolants and
//! derivatives (`texstage::capture`).

use texstage::{DrawDesc, PreparedSetup, Renderer};
use texstage_model::cube::CubeTexture;
use texstage_model::sampler::{MipFilter, TextureFilter};
use texstage_model::{HostVertex, TextureImage};
use texstage_reference::{evaluate_pixel, FloatArith};

use crate::cube::cube_setup_with;
use crate::harness::{quad_triangles, quad_vertex, with_renderer, ROUNDING};

/// A cube of `size`² faces (a power of two ≥ 16) whose channel c is a
/// checkerboard of 2^c-texel squares (0 / 255), inverted on odd faces.
fn checker_cube(size: u32) -> TextureImage {
    let faces = std::array::from_fn(|f| {
        let mut t = TextureImage::solid(size, size, [0; 4]);
        t.rgba8 = (0..size * size)
            .flat_map(|i| {
                let (x, y, f) = (i % size, i / size, f as u32);
                [0, 1, 2, 3].map(|c| {
                    if ((x >> c) ^ (y >> c) ^ f) & 1 == 1 {
                        255
                    } else {
                        0
                    }
                })
            })
            .collect();
        t
    });
    CubeTexture::new(faces).expect("square faces").stacked()
}

/// A full-screen quad whose set 0 holds `corners` (top-left, top-right,
/// bottom-left, bottom-right directions), interpolated across.
fn direction_gradient(corners: [[f32; 3]; 4]) -> Vec<HostVertex> {
    let at =
        |x: f32, y: f32, d: [f32; 3]| quad_vertex(x, y, 0.5, [1.0; 4], [0.0; 4], [d[0], d[1], d[2], 1.0]);
    let c = [
        at(-1.0, -1.0, corners[0]),
        at(1.0, -1.0, corners[1]),
        at(-1.0, 1.0, corners[2]),
        at(1.0, 1.0, corners[3]),
    ];
    quad_triangles(c).to_vec()
}

/// Per-pixel largest channel error (in 1/255) of the GPU against the
/// reference, with the reference fed the GPU's own interpolants and coarse
/// derivatives (`texstage::capture`): the quad's diagonal runs through
/// pixel centres on the square targets, and there the CPU rasteriser's tie
/// rule picks the other triangle (whose plane differs by the corners'
/// jitter) than the device's.
fn pixel_errors(r: &mut Renderer, p: &PreparedSetup, corners: [[f32; 3]; 4], size: [u32; 2]) -> Vec<f32> {
    let v = direction_gradient(corners);
    let out = r
        .draw(&DrawDesc::new(p, "cube mip test", &v, size))
        .unwrap_or_else(|e| panic!("render failed: {e}"));
    let samples = r
        .capture_interpolants(&v, size, [0], texstage::render::DrawOptions::default(), false)
        .unwrap_or_else(|e| panic!("capture failed: {e}"))
        .samples;
    let mut errors = Vec::new();
    for (i, s) in samples.iter().enumerate() {
        let s = s.as_ref().expect("the quad covers the target");
        let want =
            evaluate_pixel::<FloatArith>(&p.setup, &p.bindings, &s.inputs, Some(&s.texcoord_derivatives))
                .expect("reference evaluates")
                .color;
        let got = &out.rgba8[4 * i..4 * i + 4];
        let err = (0..4)
            .map(|c| (f32::from(got[c]) - want[c].clamp(0.0, 1.0) * 255.0).abs())
            .fold(0.0, f32::max);
        if err > 3.0 {
            let d = &s.texcoord_derivatives[0];
            let t = &p.setup.stages[0].transform;
            let tc = s.inputs.texcoords[0];
            let m = |v: [f32; 4]| -> [f32; 3] {
                std::array::from_fn(|j| (0..4).map(|i| v[i] * t.matrix[4 * i + j]).sum())
            };
            let dir = m(tc);
            let fx = texstage_reference::cube::face_derivatives(dir, m(d.dx));
            let fy = texstage_reference::cube::face_derivatives(dir, m(d.dy));
            let lam = (fx[0].hypot(fx[1]).max(fy[0].hypot(fy[1])) * 16.0).log2();
            eprintln!(
                "px {i} size {size:?} got {got:?} want {:?} dir {dir:?} face {:?} lambda {lam}",
                want.map(|c| c * 255.0),
                texstage_reference::cube::face_coords(dir)
            );
        }
        errors.push(err);
    }
    errors
}

fn mip_setup(cube: TextureImage, mip: MipFilter, filter: TextureFilter) -> PreparedSetup {
    cube_setup_with(cube, filter, |s| s.mip_filter = mip)
}

/// Footprints from magnified to the last level: near the +Z centre, across
/// the +X/+Z edge, and a wide view over five faces. The odd offsets keep
/// pixel centres off texel boundaries, where point sampling would turn on
/// the last bit of the coordinate.
const GRADIENTS: [[[f32; 3]; 4]; 3] = [
    [
        [-0.31, 0.29, 1.0],
        [0.33, 0.307, 1.0],
        [-0.293, -0.311, 3.0],
        [0.3, -0.29, 3.0],
    ],
    [
        [0.613, 0.511, 1.0],
        [1.41, 0.49, 1.0],
        [0.607, -0.503, 1.0],
        [1.397, -0.51, 1.0],
    ],
    [
        [-3.03, 2.01, 1.0],
        [2.97, 1.99, 1.0],
        [-2.99, -2.02, 1.0],
        [3.01, -1.97, 1.0],
    ],
];

/// Target sizes: each gradient at three scales, so λ spans −2 … 3.
const SIZES: [[u32; 2]; 3] = [[8, 8], [16, 16], [40, 24]];

/// The largest error over every gradient and size, and how many pixels of
/// all are over 1/255.
fn worst(r: &mut Renderer, p: &PreparedSetup) -> (f32, usize) {
    worst_of(r, p, &GRADIENTS)
}

/// [`worst`] over `gradients` only.
fn worst_of(r: &mut Renderer, p: &PreparedSetup, gradients: &[[[f32; 3]; 4]]) -> (f32, usize) {
    let mut out = (0.0f32, 0);
    for &corners in gradients {
        for size in SIZES {
            let e = pixel_errors(r, p, corners, size);
            out.0 = e.iter().copied().fold(out.0, f32::max);
            out.1 += e.iter().filter(|&&x| x > 1.0).count();
        }
    }
    out
}

/// Pixels (of every gradient and size) where `a` and `b` render
/// differently by more than 64/255 in some channel.
fn differing_pixels(r: &mut Renderer, a: &PreparedSetup, b: &PreparedSetup) -> usize {
    let mut n = 0;
    for corners in GRADIENTS {
        for size in SIZES {
            let v = direction_gradient(corners);
            let draw = |r: &mut Renderer, p: &PreparedSetup| {
                r.draw(&DrawDesc::new(p, "cube mip test", &v, size))
                    .unwrap_or_else(|e| panic!("render failed: {e}"))
                    .rgba8
            };
            let (x, y) = (draw(r, a), draw(r, b));
            n += x
                .chunks_exact(4)
                .zip(y.chunks_exact(4))
                .filter(|(p, q)| p.iter().zip(*q).any(|(&c, &d)| c.abs_diff(d) > 64))
                .count();
        }
    }
    n
}

#[test]
fn point_mips_on_a_cube_read_the_level_the_reference_reads() {
    // A wrong level flips whole channels of the checker cube (0 vs 128 or
    // 255), so "within the rounding everywhere" means the same level
    // everywhere (measured 0.00/255 POINT, 0.50/255 LINEAR).
    with_renderer(|r| {
        for filter in [TextureFilter::Point, TextureFilter::Linear] {
            let p = mip_setup(checker_cube(16), MipFilter::Point, filter);
            let (max, over) = worst(r, &p);
            eprintln!("cube, MIPFILTER POINT, {filter:?}: max {max:.2}/255, {over} pixels over 1/255");
            assert!(
                max <= ROUNDING,
                "{filter:?}: {max}/255 ({over} pixels over 1/255)"
            );
            // The draws do minify: without mips they look different.
            let flat = mip_setup(checker_cube(16), MipFilter::None, filter);
            let changed = differing_pixels(r, &p, &flat);
            eprintln!("  {changed} pixels differ from level 0 by more than 64/255");
            assert!(changed > 50, "only {changed} pixels read below level 0");
        }
        // MAXMIPLEVEL 1 (no level above 1) and MIPMAPLODBIAS +1.
        let p = cube_setup_with(checker_cube(16), TextureFilter::Linear, |s| {
            s.mip_filter = MipFilter::Point;
            s.max_mip_level = 1;
            s.mip_lod_bias = 1.0;
        });
        let (max, over) = worst(r, &p);
        eprintln!("cube, MAXMIPLEVEL 1, MIPMAPLODBIAS 1: max {max:.2}/255, {over} pixels over 1/255");
        assert!(max <= ROUNDING, "{max}/255 ({over} pixels over 1/255)");
    });
}

#[test]
fn linear_mips_on_a_cube_blend_levels_like_the_reference() {
    // lavapipe's λ for a linear mip filter is not the spec's log2: probed
    // from frac(λ) on this texture (GPU interpolants, 501 pixels; the test
    // `lavapipe_cube_lambda_is_a_piecewise_linear_log2_for_linear_mips`), it is
    // ½·(e + m − 1) for ρ² = m·2^e (a piecewise-linear log2 of ρ², as
    // gallivm's fast log2 is) within ±0.004, i.e. 0 to 0.043 below the
    // reference's exact ½·log2(ρ²), 0.029 on average. A blend weight off by
    // 0.043 between levels that differ by up to 128 in a channel (the
    // checker against its flattened next level) is 5.5/255; measured 5.31/255
    // over the views that cross face edges, 0.54/255 on the one-face view
    // (mostly magnified, λ ≤ 0: the rounding plus 0.04 of λ's error at its
    // few minified pixels, held to ROUNDING, which leaves room for that
    // 0.04 twice). The bound across edges is 6/255, far below a wrong
    // level's 64/255 or more.
    with_renderer(|r| {
        let p = mip_setup(checker_cube(16), MipFilter::Linear, TextureFilter::Linear);
        let (max, over) = worst_of(r, &p, &GRADIENTS[..1]);
        eprintln!("cube, MIPFILTER LINEAR, one face: max {max:.2}/255, {over} pixels over 1/255");
        assert!(max <= ROUNDING, "trilinear cube on one face differs by {max}/255");
        let (max, over) = worst_of(r, &p, &GRADIENTS[1..]);
        eprintln!("cube, MIPFILTER LINEAR, across face edges: max {max:.2}/255, {over} pixels over 1/255");
        assert!(max <= 6.0, "trilinear cube differs by {max}/255");
        let flat = mip_setup(checker_cube(16), MipFilter::None, TextureFilter::Linear);
        let changed = differing_pixels(r, &p, &flat);
        eprintln!("  {changed} pixels differ from level 0 by more than 64/255");
        assert!(changed > 50, "only {changed} pixels read below level 0");
    });
}

#[test]
fn a_minified_normalisation_cube_matches_the_reference() {
    // 32² faces seen 16 or 40 pixels across five faces: levels 1–3, whose
    // box-filtered texels average directions (shorter than unit length).
    with_renderer(|r| {
        for mip in [MipFilter::Point, MipFilter::Linear] {
            let p = mip_setup(
                CubeTexture::normalization(32).stacked(),
                mip,
                TextureFilter::Linear,
            );
            let (max, over) = worst(r, &p);
            eprintln!("normalisation cube, MIPFILTER {mip:?}: max {max:.2}/255, {over} pixels over 1/255");
            // POINT: measured 0.50/255. LINEAR blends two levels with
            // lavapipe's approximate λ (see the test above): measured
            // 0.84/255, held to 1/255 (the weight error may grow by half
            // of what it adds over the rounding).
            let bound = if mip == MipFilter::Point { ROUNDING } else { 1.0 };
            assert!(max <= bound, "{mip:?}: {max}/255 ({over} pixels over 1/255)");
        }
    });
}

/// The vector lengths a normalisation cube (decoded as (c − 128)/127)
/// gives over `corners` on a `size` target.
fn normal_lengths(r: &mut Renderer, p: &PreparedSetup, corners: [[f32; 3]; 4], size: [u32; 2]) -> Vec<f32> {
    let v = direction_gradient(corners);
    let out = r
        .draw(&DrawDesc::new(p, "normalisation cube", &v, size))
        .unwrap_or_else(|e| panic!("render failed: {e}"));
    out.rgba8
        .chunks_exact(4)
        .map(|px| {
            px[..3]
                .iter()
                .map(|&c| ((f32::from(c) - 128.0) / 127.0).powi(2))
                .sum::<f32>()
                .sqrt()
        })
        .collect()
}

#[test]
fn a_minified_normalisation_cube_returns_shortened_vectors() {
    // The box filter averages directions: where the vector turns by tens of
    // degrees per pixel (the wide view on 8×8 pixels, 143° across, about
    // 18° a pixel), the levels it reads hold vectors under unit length
    // (measured: shortest 0.907, against 0.994 at level 0); without
    // mips every texel is a unit vector. In a DOT3 scene this happens only
    // where the light vector turns that fast, a few pixels around the
    // light's foot (measured: 12 of 128² pixels under 0.95 with the light
    // 0.01 above a bumped plane), which is why no scene shows it.
    with_renderer(|r| {
        let cube = || CubeTexture::normalization(32).stacked();
        let mipped = mip_setup(cube(), MipFilter::Linear, TextureFilter::Linear);
        let flat = mip_setup(cube(), MipFilter::None, TextureFilter::Linear);
        let min = |l: Vec<f32>| l.into_iter().fold(f32::MAX, f32::min);
        let (with, without) = (
            min(normal_lengths(r, &mipped, GRADIENTS[2], [8, 8])),
            min(normal_lengths(r, &flat, GRADIENTS[2], [8, 8])),
        );
        eprintln!("shortest vector: with mips {with:.3}, without {without:.3}");
        assert!(without > 0.98, "level 0 holds unit vectors: {without}");
        assert!(with < 0.95, "the levels average directions: {with}");
    });
}

#[test]
fn a_texture_matrix_changes_the_cube_footprint_like_the_reference() {
    // COUNT3 with a matrix that stretches x by 3, squashes z to 0.5 and
    // adds x into y: the GPU differentiates the transformed direction, the
    // reference transforms the coordinate's derivatives (the map is
    // linear). Point mips, so a different level shows as a flipped channel.
    with_renderer(|r| {
        let mut p = mip_setup(checker_cube(16), MipFilter::Point, TextureFilter::Linear);
        #[rustfmt::skip]
        let matrix = [
            3.0, 1.0, 0.0, 0.0,
            0.0, 1.0, 0.0, 0.0,
            0.0, 0.0, 0.5, 0.0,
            0.0, 0.0, 0.0, 1.0,
        ];
        p.setup.stages[0].transform = texstage_model::stage::TextureTransform { flags: 3, matrix };
        let (max, over) = worst_of(r, &p, &GRADIENTS[..2]);
        eprintln!("cube, COUNT3 matrix, MIPFILTER POINT: max {max:.2}/255, {over} pixels over 1/255");
        assert!(max <= ROUNDING, "{max}/255 ({over} pixels over 1/255)");
        let plain = mip_setup(checker_cube(16), MipFilter::Point, TextureFilter::Linear);
        let changed = differing_pixels(r, &p, &plain);
        assert!(
            changed > 50,
            "the matrix should change what is read: {changed} pixels"
        );
    });
}

#[test]
fn captured_derivatives_of_all_four_components_match_the_cpu_rasteriser() {
    // The capture records dFdxCoarse/dFdyCoarse of u, v, w and q (cube maps
    // need w, which varies here: z runs 1 → 3 down the quad). Away from
    // the triangles' shared edge they must be the CPU rasteriser's 2×2-quad
    // differences. On the edge (the diagonal runs through pixel centres on
    // this square target) the device's tie rule and the CPU rasteriser's
    // pick different triangles, whose planes differ by the corners' jitter:
    // those pixels are left out and counted.
    with_renderer(|r| {
        let size = [16, 16];
        let v = direction_gradient(GRADIENTS[0]);
        let captured = r
            .capture_interpolants(&v, size, [0], texstage::render::DrawOptions::default(), false)
            .unwrap_or_else(|e| panic!("capture failed: {e}"));
        let cpu = texstage_reference::frame::rasterize(&v, size);
        let (mut worst, mut on_edge, mut dw) = (0.0f32, 0, 0.0f32);
        for (c, g) in cpu.iter().zip(&captured.samples) {
            let c = c.as_ref().expect("covered");
            let g = g.as_ref().expect("the GPU covered it too");
            if c.edge_distance < 0.5 {
                on_edge += 1;
                continue;
            }
            let (cd, gd) = (c.texcoord_derivatives[0], g.texcoord_derivatives[0]);
            for k in 0..4 {
                worst = worst
                    .max((cd.dx[k] - gd.dx[k]).abs())
                    .max((cd.dy[k] - gd.dy[k]).abs());
            }
            dw = dw.max(gd.dy[2].abs());
        }
        eprintln!("largest derivative difference {worst:e} ({on_edge} edge pixels left out), |dw/dy| {dw}");
        assert!(dw > 0.1, "w should vary down the quad: {dw}");
        assert!(worst < 1e-5, "captured derivatives differ by {worst}");
        assert!(on_edge <= 2 * 16, "{on_edge} pixels on the edge");
    });
}

#[test]
fn lavapipe_cube_lambda_is_a_piecewise_linear_log2_for_linear_mips() {
    // What the trilinear bound rests on, measured: with POINT filtering and
    // LINEAR mips, channel k of the checker cube at λ in (k, k + 1) blends a
    // 0 or 255 texel of level k with 128 (flat at level k + 1), so
    // frac(λ) = |out − v| / |128 − v|. The device's frac(λ) is compared with
    // ½·(e + m − 1) for ρ² = m·2^e, ρ from the GPU's own derivatives by the
    // Vulkan cube rule (texstage-reference `cube.rs`), over every probed
    // pixel away from integer λ (where the checker cannot tell).
    with_renderer(|r| {
        let p = mip_setup(checker_cube(16), MipFilter::Linear, TextureFilter::Point);
        let (mut probed, mut worst_fast, mut worst_exact) = (0, 0.0f64, 0.0f64);
        for corners in GRADIENTS {
            for size in SIZES {
                let v = direction_gradient(corners);
                let out = r
                    .draw(&DrawDesc::new(&p, "cube lambda probe", &v, size))
                    .unwrap_or_else(|e| panic!("render failed: {e}"))
                    .rgba8;
                let samples = r
                    .capture_interpolants(&v, size, [0], texstage::render::DrawOptions::default(), false)
                    .unwrap_or_else(|e| panic!("capture failed: {e}"))
                    .samples;
                for (i, s) in samples.iter().enumerate() {
                    let s = s.as_ref().expect("covered");
                    let d = &s.texcoord_derivatives[0];
                    let dir = [
                        s.inputs.texcoords[0][0],
                        s.inputs.texcoords[0][1],
                        s.inputs.texcoords[0][2],
                    ];
                    let face =
                        |d: [f32; 4]| texstage_reference::cube::face_derivatives(dir, [d[0], d[1], d[2]]);
                    let (fx, fy) = (face(d.dx), face(d.dy));
                    let sq = |f: [f32; 2]| f64::from(f[0]).powi(2) + f64::from(f[1]).powi(2);
                    let rho2 = sq(fx).max(sq(fy)) * 16.0 * 16.0;
                    let exact = 0.5 * rho2.log2();
                    let e = rho2.log2().floor();
                    let fast = 0.5 * (e + rho2 / e.exp2() - 1.0);
                    let near_integer = (exact - exact.round()).abs() < 0.06;
                    if !(0.0..4.0).contains(&exact) || near_integer || fast.floor() != exact.floor() {
                        continue;
                    }
                    let k = exact.floor() as usize;
                    let want = evaluate_pixel::<FloatArith>(
                        &p.setup,
                        &p.bindings,
                        &s.inputs,
                        Some(&s.texcoord_derivatives),
                    )
                    .expect("reference evaluates")
                    .color;
                    // The level-k texel: 0 or 255 (the reference read it too).
                    let texel = if want[k] < 0.5 { 0.0 } else { 255.0 };
                    let frac = (f64::from(out[4 * i + k]) - texel) / (128.0 - texel);
                    worst_fast = worst_fast.max((frac - fast.fract()).abs());
                    worst_exact = worst_exact.max((frac - exact.fract()).abs());
                    probed += 1;
                }
            }
        }
        eprintln!(
            "frac(λ) over {probed} pixels: within {worst_fast:.4} of ½(e + m − 1), {worst_exact:.4} of ½log2(ρ²)"
        );
        assert!(probed > 300, "only {probed} pixels probed");
        // 1/255 of output is 1/128 of frac(λ): the quantisation bound.
        assert!(
            worst_fast < 1.0 / 128.0,
            "not the piecewise-linear log2: {worst_fast}"
        );
        assert!(
            worst_exact > 0.02,
            "lavapipe now matches the exact log2: update the docs"
        );
    });
}
