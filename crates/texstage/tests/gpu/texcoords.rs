//! Texture-coordinate transforms on the GPU against the CPU reference and
//! hand-computed Direct3D values: `D3DTSS_TEXTURETRANSFORMFLAGS` (COUNTn,
//! PROJECTED) and the stage texture matrix (Direct3D 9
//! `D3DTEXTURETRANSFORMFLAGS`: out = (u, v, w, q) · M, COUNTn components
//! passed on, PROJECTED divides the first n−1 by the n-th).
//!
//! Every test samples a 4×4 texture with POINT filtering at texel centres
//! on a 4×4 target, with coordinates affine in the screen position, so
//! interpolation (and the per-pixel divide) is exact; pixels must be the
//! texel both the reference and the hand value name ([`EXACT`]; measured
//! 0.00/255 on every test).

use texstage::{DrawDesc, PreparedSetup, Rendered, Renderer};
use texstage_model::sampler::TextureFilter;
use texstage_model::stage::{Arg, ArgSource, Combiner, TextureTransform, IDENTITY};
use texstage_model::{StageSetup, TextureImage, TextureOp, MAX_STAGES};
use texstage_reference::{evaluate_pixel, FloatArith, PixelInputs};

use crate::harness::{fullscreen_quad, with_renderer, EXACT};

const SIZE: [u32; 2] = [4, 4];
const COUNT1: u32 = 1;
const COUNT2: u32 = 2;
const COUNT3: u32 = 3;
const COUNT4: u32 = 4;
const PROJECTED: u32 = 256;

/// R encodes the column, G the row, A both.
fn env() -> TextureImage {
    let mut t = TextureImage::solid(4, 4, [0; 4]);
    let texel = |n: u8| [n % 4 * 64 + 32, n / 4 * 64 + 32, n % 5 * 50, 255 - n * 16];
    t.rgba8 = (0..16).flat_map(texel).collect();
    t
}

fn env_at(x: i32, y: i32) -> [f32; 4] {
    env()
        .texel(x.rem_euclid(4) as u32, y.rem_euclid(4) as u32)
        .map(|b| f32::from(b) / 255.0)
}

/// Stage 0 selects its texture (colour and alpha) with `transform`.
fn prepared(transform: TextureTransform) -> PreparedSetup {
    let mut s = StageSetup::default();
    let sel = Combiner {
        op: TextureOp::SelectArg1,
        args: [ArgSource::Current, ArgSource::Texture, ArgSource::Current].map(Arg::plain),
    };
    (s.stages[0].color, s.stages[0].alpha) = (sel, sel);
    s.stages[0].transform = transform;
    for sampler in &mut s.samplers {
        (sampler.mag_filter, sampler.min_filter) = (TextureFilter::Point, TextureFilter::Point);
    }
    let mut textures: [Option<TextureImage>; MAX_STAGES] = Default::default();
    textures[0] = Some(env());
    PreparedSetup::flat(s, textures)
}

fn xf(flags: u32, matrix: [f32; 16]) -> TextureTransform {
    TextureTransform { flags, matrix }
}

/// Draws with every coordinate set `tc(u, v)` (u, v: the pixel's position
/// in 0..1) and checks each pixel against the reference and `want(x, y)`.
fn check(
    r: &mut Renderer,
    p: &PreparedSetup,
    what: &str,
    tc: &dyn Fn(f32, f32) -> [f32; 4],
    want: &dyn Fn(i32, i32) -> [f32; 4],
) -> Rendered {
    let mut vertices = fullscreen_quad([1.0; 4], [0.0; 4]);
    for v in &mut vertices {
        let c = tc((v.position[0] + 1.0) / 2.0, (1.0 - v.position[1]) / 2.0);
        v.texcoords = [c; 8];
    }
    let out = r.draw(&DrawDesc::new(p, what, &vertices, SIZE));
    let out = out.unwrap_or_else(|e| panic!("{what}: render failed: {e}"));
    let mut worst = 0.0f32;
    for (n, got) in out.rgba8.chunks(4).enumerate() {
        let (x, y) = ((n as u32 % out.width) as i32, (n as u32 / out.width) as i32);
        let at = |i: i32, s: u32| (i as f32 + 0.5) / s as f32;
        let inputs = PixelInputs {
            diffuse: [1.0; 4],
            texcoords: [tc(at(x, SIZE[0]), at(y, SIZE[1])); MAX_STAGES],
            ..PixelInputs::default()
        };
        let px = evaluate_pixel::<FloatArith>(&p.setup, &p.bindings, &inputs, None);
        let reference = px.expect("reference evaluates").color;
        for (who, w) in [("the reference", reference), ("Direct3D", want(x, y))] {
            for c in 0..4 {
                let e = (f32::from(got[c]) - w[c].clamp(0.0, 1.0) * 255.0).abs();
                worst = worst.max(e);
                assert!(
                    e <= EXACT,
                    "{what}: ({x}, {y}) is {got:?}, {who} says {:?}",
                    w.map(|v| v * 255.0)
                );
            }
        }
    }
    eprintln!("{what}: worst error {worst:.3}/255");
    out
}

fn vertex_glsl(out: &Rendered) -> String {
    texstage_shadergen::glsl::generate(&out.key)
        .expect("generates")
        .vertex
}

#[test]
fn identity_count2_matches_disable_and_is_not_in_the_key() {
    with_renderer(|r| {
        let tc = |u: f32, v: f32| [u, v, 0.5, 2.0];
        let out = check(
            r,
            &prepared(xf(COUNT2, IDENTITY)),
            "identity COUNT2",
            &tc,
            &env_at,
        );
        assert!(out.key.stages[0].transform.is_none(), "{}", out.key);
        assert!(!vertex_glsl(&out).contains("texmatrix"));
    });
}

#[test]
fn count2_scale_translate_and_rotate() {
    // u' = 2u − 1/8 (translation in row 4, read through q = 1): texel 2x.
    let mut scale = IDENTITY;
    (scale[0], scale[5], scale[12], scale[13]) = (2.0, 2.0, -0.125, -0.125);
    // u' = 1 − v, v' = u: a quarter turn.
    let mut rot = [0.0; 16];
    (rot[4], rot[1], rot[12], rot[10], rot[15]) = (-1.0, 1.0, 1.0, 1.0, 1.0);
    with_renderer(|r| {
        let tc = |u: f32, v: f32| [u, v, 0.0, 1.0];
        let out = check(
            r,
            &prepared(xf(COUNT2, scale)),
            "COUNT2 scale+translate",
            &tc,
            &|x, y| env_at(2 * x, 2 * y),
        );
        assert!(out.key.stages[0].transform.is_some_and(|t| t.matrix));
        assert!(vertex_glsl(&out).contains("u.texmatrix0_3"));
        check(r, &prepared(xf(COUNT2, rot)), "COUNT2 rotate", &tc, &|x, y| {
            env_at(3 - y, x)
        });
        // DISABLE ignores the matrix.
        check(r, &prepared(xf(0, rot)), "DISABLE with a matrix", &tc, &env_at);
    });
}

#[test]
fn count3_projected_divides_by_z() {
    let mut m = IDENTITY;
    (m[0], m[5], m[10]) = (2.0, 2.0, 2.0);
    with_renderer(|r| {
        let tc = |u: f32, v: f32| [2.0 * u, 2.0 * v, 2.0, 4.0];
        check(
            r,
            &prepared(xf(COUNT3 | PROJECTED, IDENTITY)),
            "COUNT3|PROJECTED",
            &tc,
            &env_at,
        );
        // The matrix doubles u, v, z; the divide undoes it.
        let tc = |u: f32, v: f32| [u, v, 1.0, 5.0];
        check(
            r,
            &prepared(xf(COUNT3 | PROJECTED, m)),
            "COUNT3|PROJECTED matrix",
            &tc,
            &env_at,
        );
    });
}

#[test]
fn count4_projected_divides_by_q() {
    let mut half = IDENTITY;
    half.iter_mut().for_each(|e| *e *= 0.5);
    with_renderer(|r| {
        let tc = |u: f32, v: f32| [3.0 * u, 3.0 * v, 7.0, 3.0];
        check(
            r,
            &prepared(xf(COUNT4 | PROJECTED, IDENTITY)),
            "COUNT4|PROJECTED",
            &tc,
            &env_at,
        );
        check(
            r,
            &prepared(xf(COUNT4 | PROJECTED, half)),
            "COUNT4|PROJECTED matrix",
            &tc,
            &env_at,
        );
    });
}

#[test]
fn count1_and_count2_projected_zero_the_missing_v() {
    with_renderer(|r| {
        let tc = |u: f32, v: f32| [u, v, 0.0, 1.0];
        check(r, &prepared(xf(COUNT1, IDENTITY)), "COUNT1", &tc, &|x, _| {
            env_at(x, 0)
        });
        // (u/v, 0): v = 2 everywhere, u' = u.
        let tc = |u: f32, _v: f32| [2.0 * u, 2.0, 0.0, 1.0];
        check(
            r,
            &prepared(xf(COUNT2 | PROJECTED, IDENTITY)),
            "COUNT2|PROJECTED",
            &tc,
            &|x, _| env_at(x, 0),
        );
    });
}

/// Missing components (docs/sources.md d.14): a 2-component set reaches the matrix
/// as (u, v, 1, 0) in Direct3D, so a 2D translation in `_31`/`_32` moves
/// it (Vulkan's own default (u, v, 0, 1) would not); the host fills the
/// vertex with [`texstage_model::texcoord::complete`], as scenes with
/// `texcoord_sizes` do.
#[test]
fn two_component_sets_read_one_in_z_and_zero_in_w() {
    use texstage_model::texcoord::complete;
    let mut m = IDENTITY;
    (m[8], m[9]) = (0.25, -0.5); // _31, _32: one texel right, two up
    m[12] = 9.0; // _41: multiplied by w = 0, so it must not matter
    with_renderer(|r| {
        let tc = |u: f32, v: f32| complete(2, [u, v, 7.0, 7.0]);
        assert_eq!(tc(0.5, 0.5), [0.5, 0.5, 1.0, 0.0]);
        check(
            r,
            &prepared(xf(COUNT2, m)),
            "2-component set, _31/_32 translation",
            &tc,
            &|x, y| env_at(x + 1, y - 2),
        );
        // COUNT3|PROJECTED on a 2-component set divides by the supplied 1.
        let tc = |u: f32, v: f32| complete(2, [u, v, 0.0, 0.0]);
        check(
            r,
            &prepared(xf(COUNT3 | PROJECTED, IDENTITY)),
            "2-component COUNT3|PROJECTED",
            &tc,
            &env_at,
        );
        // A 1-component set reads (u, 1, 0, 0): v' = _21·1 with _21 = 0 by default.
        let tc = |u: f32, v: f32| complete(1, [u, v, 0.0, 0.0]);
        let mut m1 = IDENTITY;
        (m1[4], m1[5]) = (0.0, 0.625); // v' = 0.625: row 2
        check(r, &prepared(xf(COUNT2, m1)), "1-component set", &tc, &|x, _| {
            env_at(x, 2)
        });
    });
}
