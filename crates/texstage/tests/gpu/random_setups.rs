//! Property test: random cascades of up to eight stages (Direct3D's
//! maximum) render on the GPU as the CPU reference computes them.
//!
//! Every stage has its own texture, 16 to 64 texels a side (random value
//! noise or ramps), its own address modes, coordinate set (`TEXCOORDINDEX`, over
//! eight sets spanning different ranges of −1..2) and texture transform
//! (`COUNT1..4`, `PROJECTED`); some stages are BUMPENVMAP or
//! BUMPENVMAPLUMINANCE over signed textures, perturbing the next stage's
//! lookup. The 32×32 target magnifies some textures and minifies others.
//! Filtering is bilinear: a random coordinate can land within float error
//! of a texel edge, where POINT sampling may take either texel (the
//! sampler tests check POINT at chosen coordinates).
//!
//! One renderer runs every case (inside [`with_renderer`], so serialised
//! and under the validation canary). The cases come from a fixed seed
//! ([`SEED`]) unless `PROPTEST_RNG_SEED` asks for others. Failing cases
//! persist in `proptest-regressions/random_setups.txt` beside this file,
//! which is committed: proptest replays the seeds there before new cases,
//! so a failure found while exploring other seeds stays in every run.

use std::cell::{Cell, RefCell};

use proptest::prelude::*;
use proptest::test_runner::{Config, FileFailurePersistence, RngSeed, TestCaseError, TestRunner};
use texstage::PreparedSetup;
use texstage_model::sampler::{TextureAddress, TextureFilter};
use texstage_model::stage::{
    Arg, ArgSource, Combiner, ResultTarget, TextureOp, TextureTransform, D3DTTFF_PROJECTED,
};
use texstage_model::{StageSetup, TextureImage, MAX_STAGES};

use crate::harness::{render_and_compare_sets, with_renderer, UvRange};

/// The target: large enough that the textures are filtered, magnified
/// (16 texels over 32 pixels) and minified (64 over 32, and more through
/// the transforms).
const SIZE: [u32; 2] = [32, 32];

/// Cases per run (each a shader compile, a pipeline, a draw and 1024
/// reference pixels): 192 measured 44 s with Mesa's shader cache off on
/// this 2-core machine while it ran other builds (load 6.8; 24 s of CPU),
/// 5 s with the cache warm.
const CASES: u32 = 192;

/// The generator's seed unless `PROPTEST_RNG_SEED` is set.
const SEED: u64 = 0x7e57_a6e5;

/// Measured 0.501/255 on the cases of [`SEED`], and at most 0.505/255 over
/// 480 cases each of `PROPTEST_RNG_SEED` 1, 2 and 3: the 8-bit rounding;
/// bump offsets and transforms move the lookups, but the device filters
/// the same float coordinates as the reference. The margin, as
/// [`crate::harness::ROUNDING`]'s, is for the float evaluation order.
const TOLERANCE: f32 = crate::harness::ROUNDING;

/// A stage's texture: its size, a seed for its texels, and whether they
/// are ramps rather than noise.
#[derive(Debug, Clone, Copy)]
pub(crate) struct TextureCase {
    width: u32,
    height: u32,
    seed: u32,
    ramps: bool,
}

/// A bump stage's settings.
#[derive(Debug, Clone, Copy)]
pub(crate) struct BumpCase {
    pub(crate) luminance: bool,
    pub(crate) matrix: [f32; 4],
    pub(crate) lscale: f32,
    pub(crate) loffset: f32,
}

#[derive(Debug, Clone, Copy)]
struct StageCase {
    color: Combiner,
    alpha: Combiner,
    temp: bool,
    constant: u32,
    /// Set when the colour op is a bump op; the texture is then signed.
    bump: Option<BumpCase>,
    texcoord_index: u32,
    transform: TextureTransform,
    address: (TextureAddress, TextureAddress),
    border: u32,
    texture: TextureCase,
}

pub(crate) fn combining_op() -> impl Strategy<Value = TextureOp> {
    prop::sample::select(
        TextureOp::ALL
            .iter()
            .copied()
            .filter(|op| op.combines())
            .collect::<Vec<_>>(),
    )
}

/// Any op an alpha channel may name: a bump op there changes nothing.
pub(crate) fn alpha_op() -> impl Strategy<Value = TextureOp> {
    prop::sample::select(
        TextureOp::ALL
            .iter()
            .copied()
            .filter(|&op| op != TextureOp::Disable)
            .collect::<Vec<_>>(),
    )
}

pub(crate) fn arg() -> impl Strategy<Value = Arg> {
    (
        prop::sample::select(ArgSource::ALL.to_vec()),
        any::<bool>(),
        any::<bool>(),
    )
        .prop_map(|(source, complement, alpha_replicate)| Arg {
            source,
            complement,
            alpha_replicate,
        })
}

pub(crate) fn combiner(op: impl Strategy<Value = TextureOp>) -> impl Strategy<Value = Combiner> {
    (op, [arg(), arg(), arg()]).prop_map(|(op, args)| Combiner { op, args })
}

pub(crate) fn bump() -> impl Strategy<Value = BumpCase> {
    (
        any::<bool>(),
        [-0.5f32..0.5, -0.5f32..0.5, -0.5f32..0.5, -0.5f32..0.5],
        0.0f32..2.0,
        -0.5f32..0.5,
    )
        .prop_map(|(luminance, matrix, lscale, loffset)| BumpCase {
            luminance,
            matrix,
            lscale,
            loffset,
        })
}

/// DISABLE, COUNT1..4, or COUNT2..4 | PROJECTED, with a matrix that keeps
/// the coordinates within a few periods; a projected divisor (column
/// count − 1) stays between 0.4 and 2.6 for coordinates in −1..2.
pub(crate) fn transform() -> impl Strategy<Value = TextureTransform> {
    let flags = prop::sample::select(vec![
        0,
        1,
        2,
        3,
        4,
        2 | D3DTTFF_PROJECTED,
        3 | D3DTTFF_PROJECTED,
        4 | D3DTTFF_PROJECTED,
    ]);
    (
        flags,
        prop::array::uniform16(-1.5f32..1.5),
        [-0.15f32..0.15, -0.15f32..0.15],
        1.0f32..2.0,
    )
        .prop_map(|(flags, mut matrix, slopes, offset)| {
            let count = (flags & 0xff) as usize;
            if flags & D3DTTFF_PROJECTED != 0 {
                let j = count - 1;
                // Rows: u, v, w (0 here), q (1 here).
                matrix[j] = slopes[0];
                matrix[4 + j] = slopes[1];
                matrix[12 + j] = offset;
            }
            TextureTransform { flags, matrix }
        })
}

pub(crate) fn texture() -> impl Strategy<Value = TextureCase> {
    let side = || prop::sample::select(vec![16u32, 32, 64]);
    (side(), side(), any::<u32>(), any::<bool>()).prop_map(|(width, height, seed, ramps)| TextureCase {
        width,
        height,
        seed,
        ramps,
    })
}

fn stage() -> impl Strategy<Value = StageCase> {
    (
        (
            combiner(combining_op()),
            combiner(alpha_op()),
            any::<bool>(),
            any::<u32>(),
        ),
        prop::option::weighted(0.2, bump()),
        (0u32..8, transform()),
        (
            prop::sample::select(TextureAddress::ALL.to_vec()),
            prop::sample::select(TextureAddress::ALL.to_vec()),
            any::<u32>(),
        ),
        texture(),
    )
        .prop_map(
            |((color, alpha, temp, constant), bump, (texcoord_index, transform), (u, v, border), texture)| {
                StageCase {
                    color,
                    alpha,
                    temp,
                    constant,
                    bump,
                    texcoord_index,
                    transform,
                    address: (u, v),
                    border,
                    texture,
                }
            },
        )
}

pub(crate) fn uv_range() -> impl Strategy<Value = UvRange> {
    [-1.0f32..2.0, -1.0f32..2.0, -1.0f32..2.0, -1.0f32..2.0].prop_map(|[u0, v0, u1, v1]| ([u0, v0], [u1, v1]))
}

pub(crate) fn unit() -> impl Strategy<Value = [f32; 4]> {
    [0.0f32..=1.0, 0.0f32..=1.0, 0.0f32..=1.0, 0.0f32..=1.0]
}

/// The next value of a linear congruential generator over `state`.
fn next(state: &mut u32) -> u32 {
    *state = state.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
    *state >> 8
}

/// Texels per cell of [`value_noise`]: neighbouring texels differ by at
/// most a quarter of the range.
const NOISE_CELL: u32 = 4;

/// Random values in 0..1 on a lattice of [`NOISE_CELL`]-texel cells (wrapping
/// at the edges), interpolated bilinearly between lattice points: texture
/// detail at every scale down to a few texels, without the full-range jumps
/// of white noise between neighbours. Those jumps would let a coordinate's
/// last-bit difference (a bump offset, a transform) move a filtered texel
/// by whole steps, which cascades of MODULATE4X then multiply: the float
/// error of the coordinates, not the stage machine (measured with white
/// noise: 1.09/255 in 480 cases, a bump offset into a MODULATE4X chain).
fn value_noise(width: u32, height: u32, state: &mut u32) -> Vec<[f32; 4]> {
    let (cw, ch) = (width / NOISE_CELL, height / NOISE_CELL);
    let lattice: Vec<[f32; 4]> = (0..cw * ch)
        .map(|_| std::array::from_fn(|_| (next(state) % 65536) as f32 / 65535.0))
        .collect();
    let at = |x: u32, y: u32| lattice[((y % ch) * cw + x % cw) as usize];
    (0..height)
        .flat_map(|y| (0..width).map(move |x| (x, y)))
        .map(|(x, y)| {
            let (fx, fy) = (
                (x % NOISE_CELL) as f32 / NOISE_CELL as f32,
                (y % NOISE_CELL) as f32 / NOISE_CELL as f32,
            );
            let (cx, cy) = (x / NOISE_CELL, y / NOISE_CELL);
            let (a, b, c, d) = (at(cx, cy), at(cx + 1, cy), at(cx, cy + 1), at(cx + 1, cy + 1));
            std::array::from_fn(|k| {
                let top = a[k] + (b[k] - a[k]) * fx;
                let bottom = c[k] + (d[k] - c[k]) * fx;
                top + (bottom - top) * fy
            })
        })
        .collect()
}

/// RGBA8 texels: [`value_noise`], or ramps (red across, green down, blue
/// and alpha diagonal) offset by the seed.
pub(crate) fn unsigned_texture(t: TextureCase) -> TextureImage {
    let mut state = t.seed;
    let mut image = TextureImage::solid(t.width, t.height, [0; 4]);
    image.rgba8 = if t.ramps {
        let base: [u32; 4] = std::array::from_fn(|_| next(&mut state) % 256);
        (0..t.height)
            .flat_map(|y| (0..t.width).map(move |x| (x, y)))
            .flat_map(|(x, y)| {
                let (fx, fy) = (x * 255 / (t.width - 1), y * 255 / (t.height - 1));
                let ramp = [fx, fy, (fx + fy) / 2, 255 - (fx + fy) / 2];
                std::array::from_fn::<u8, 4, _>(|c| ((ramp[c] + base[c]) % 256) as u8)
            })
            .collect()
    } else {
        value_noise(t.width, t.height, &mut state)
            .iter()
            .flatten()
            .map(|&v| (v * 255.0).round() as u8)
            .collect()
    };
    image
}

/// Signed bump texels as a bump format decodes them: du, dv in −1..1, L in
/// 0..1 ([`value_noise`], f16-stored as `TextureImage::from_f32` rounds them).
pub(crate) fn signed_texture(t: TextureCase) -> TextureImage {
    let mut state = t.seed;
    let texels: Vec<[f32; 4]> = value_noise(t.width, t.height, &mut state)
        .into_iter()
        .map(|[u, v, l, _]| [2.0 * u - 1.0, 2.0 * v - 1.0, l, 1.0])
        .collect();
    TextureImage::from_f32(t.width, t.height, &texels)
}

fn prepared(stages: &[StageCase], tfactor: u32) -> PreparedSetup {
    let mut s = StageSetup::default();
    s.render.texture_factor = tfactor;
    let mut textures: [Option<TextureImage>; MAX_STAGES] = Default::default();
    for (n, case) in stages.iter().enumerate() {
        let st = &mut s.stages[n];
        st.color = case.color;
        st.alpha = case.alpha;
        st.result = if case.temp {
            ResultTarget::Temp
        } else {
            ResultTarget::Current
        };
        st.constant = case.constant;
        st.texcoord_index = case.texcoord_index;
        st.transform = case.transform;
        let sampler = &mut s.samplers[n];
        (sampler.mag_filter, sampler.min_filter) = (TextureFilter::Linear, TextureFilter::Linear);
        (sampler.address_u, sampler.address_v) = case.address;
        sampler.border_color = case.border;
        textures[n] = Some(match case.bump {
            Some(b) => {
                st.color.op = if b.luminance {
                    TextureOp::BumpEnvMapLuminance
                } else {
                    TextureOp::BumpEnvMap
                };
                st.bump_env_mat = b.matrix;
                st.bump_env_lscale = b.lscale;
                st.bump_env_loffset = b.loffset;
                signed_texture(case.texture)
            }
            None => unsigned_texture(case.texture),
        });
    }
    PreparedSetup::flat(s, textures)
}

#[test]
fn gpu_random_setups_match_the_reference() {
    let mut config = Config {
        cases: CASES,
        source_file: Some(file!()),
        failure_persistence: Some(Box::new(FileFailurePersistence::Direct(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/tests/gpu/proptest-regressions/random_setups.txt"
        )))),
        ..Config::default()
    };
    // The same cases every run (CI included), on which TOLERANCE was
    // measured; PROPTEST_RNG_SEED=<n> explores others.
    if std::env::var_os("PROPTEST_RNG_SEED").is_none() {
        config.rng_seed = RngSeed::Fixed(SEED);
    }
    let strategy = (
        prop::collection::vec(stage(), 1..=MAX_STAGES),
        prop::array::uniform8(uv_range()),
        unit(),
        unit(),
        any::<u32>(),
    );
    with_renderer(|r| {
        let mut runner = TestRunner::new(config);
        // proptest calls the test through `Fn`.
        let (r, worst, count) = (RefCell::new(r), Cell::new(0.0f32), Cell::new(0u32));
        let result = runner.run(&strategy, |(stages, sets, diffuse, specular, tfactor)| {
            let p = prepared(&stages, tfactor);
            let cmp = render_and_compare_sets(&mut r.borrow_mut(), &p, diffuse, specular, SIZE, &sets);
            worst.set(worst.get().max(cmp.max_error));
            count.set(count.get() + 1);
            let (x, y, got, want) = cmp.worst;
            if cmp.max_error <= TOLERANCE {
                Ok(())
            } else {
                Err(TestCaseError::fail(format!(
                    "GPU and reference differ by {:.3}/255 at pixel ({x}, {y}): GPU {got:?}, reference {:?}",
                    cmp.max_error,
                    want.map(|v| v * 255.0)
                )))
            }
        });
        eprintln!(
            "random setups: {} cases, max error {:.3}/255",
            count.get(),
            worst.get()
        );
        if let Err(e) = result {
            panic!("{e}");
        }
    });
}
