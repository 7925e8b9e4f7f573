//! Property test: random setups drawn with the ubershader and with their
//! specialised shaders give the same image, over what the shipped scenes
//! leave out: up to eight stages of any op and arguments (COMPLEMENT,
//! ALPHAREPLICATE, TEMP, PREMODULATE, ALPHAOP DISABLE), bump pairs with
//! luminance, TEXCOORDINDEX and texture transforms, texgen, cube and
//! unbound stages, the colour key, the post-cascade (specular add, every
//! fog formula, every alpha test), flat shading and the dither, at the
//! fast tier, the quantized tier of a float and a 9-bit combiner, and the
//! exact tier (where both kinds must refuse alike or draw alike).
//!
//! Every stage samples bilinearly with WRAP, and the ubershader's dummies
//! do too, so llvmpipe's shader variants (one per combination of sampler
//! states, Mesa's `lp_state_fs.c`) stay few. One pair of renderers runs
//! every case; the cases come from a fixed seed unless `PROPTEST_RNG_SEED`
//! asks for others.

use std::cell::RefCell;

use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed, TestCaseError, TestRunner};
use texstage::render::DrawOptions;
use texstage::{DrawDesc, PreparedSetup, Renderer};
use texstage_model::binding::{StageBinding, TextureKind};
use texstage_model::legacy::ColorKeyRange;
use texstage_model::post_cascade::{CompareFunc, FogMode, ShadeMode};
use texstage_model::profile::{self, DitherPattern};
use texstage_model::sampler::TextureFilter;
use texstage_model::scene::TargetFormat;
use texstage_model::stage::{Combiner, ResultTarget, TextureOp, TextureTransform};
use texstage_model::texgen::TexGen;
use texstage_model::{StageSetup, TextureImage, MAX_STAGES};
use texstage_shadergen::{Options, ShaderKind, TierKind};

use crate::harness::{fullscreen_quad_sets, with_gpu};
use crate::random_setups::{
    alpha_op, bump, combiner, combining_op, signed_texture, texture, transform, unit, unsigned_texture,
    uv_range, BumpCase, TextureCase,
};

const SIZE: [u32; 2] = [32, 32];

/// Cases per run: each a specialised compile and pipeline, and two draws.
/// 48 measured 97 s with Mesa's shader cache cold on this 2-core machine
/// under other builds (each new combination of sampler states and blend
/// is a JIT of an ubershader), 19 s warm. Their keys: 9 fast, 15
/// quantized on a float and 7 on a 9-bit combiner, 17 exact; 7
/// PREMODULATE pairs, 10 bumped stages, 2 colour keys, 16 vertex and 19
/// table fogs, 19 alpha tests, 22 flat, 12 dithered, 10 cube, 7 unbound,
/// 28 TEMP and 31 transformed stages, 7 ALPHAOP DISABLE. Measured:
/// byte-identical on every case.
const CASES: u32 = 48;

const SEED: u64 = 0x0b3e_5eed;

/// What a stage samples.
#[derive(Debug, Clone, Copy)]
enum Bound {
    Flat,
    Cube,
    Unbound,
}

#[derive(Debug, Clone, Copy)]
struct StageCase {
    color: Combiner,
    alpha: Combiner,
    temp: bool,
    constant: u32,
    bump: Option<BumpCase>,
    texcoord_index: u32,
    texgen: TexGen,
    transform: TextureTransform,
    bound: Bound,
    texture: TextureCase,
}

fn stage() -> impl Strategy<Value = StageCase> {
    let bound = prop::sample::select(vec![
        Bound::Flat,
        Bound::Flat,
        Bound::Flat,
        Bound::Cube,
        Bound::Unbound,
    ]);
    let texgen = prop::sample::select(vec![
        TexGen::PassThru,
        TexGen::PassThru,
        TexGen::PassThru,
        TexGen::CameraSpaceNormal,
        TexGen::CameraSpacePosition,
        TexGen::CameraSpaceReflectionVector,
    ]);
    (
        (
            combiner(combining_op()),
            combiner(alpha_op()),
            any::<bool>(),
            any::<u32>(),
        ),
        prop::option::weighted(0.15, bump()),
        (0u32..8, texgen, transform()),
        bound,
        texture(),
    )
        .prop_map(
            |((color, alpha, temp, constant), bump, (texcoord_index, texgen, transform), bound, texture)| {
                StageCase {
                    color,
                    alpha,
                    temp,
                    constant,
                    bump,
                    texcoord_index,
                    texgen,
                    transform,
                    bound,
                    texture,
                }
            },
        )
}

/// The render state and target around the cascade.
#[derive(Debug, Clone, Copy)]
struct FrameCase {
    tfactor: u32,
    specular_add: bool,
    /// 0: no fog; 1: vertex (specular alpha); 2..4: LINEAR, EXP, EXP2 table fog.
    fog: u8,
    fog_color: u32,
    alpha_test: Option<(CompareFunc, u32)>,
    flat: bool,
    dither: bool,
    color_key: Option<([f32; 4], [f32; 4])>,
    /// 0: fast; 1: quantized on the reference profile (float); 2: on a
    /// GeForce 256 (9 bits); 3: exact on a GeForce 256.
    tier: u8,
}

fn frame() -> impl Strategy<Value = FrameCase> {
    (
        (any::<u32>(), any::<bool>(), 0u8..5, any::<u32>()),
        prop::option::weighted(0.3, (prop::sample::select(CompareFunc::ALL.to_vec()), 0u32..256)),
        (any::<bool>(), prop::bool::weighted(0.2)),
        prop::option::weighted(0.2, (unit(), unit())),
        0u8..4,
    )
        .prop_map(
            |((tfactor, specular_add, fog, fog_color), alpha_test, (flat, dither), color_key, tier)| {
                FrameCase {
                    tfactor,
                    specular_add,
                    fog,
                    fog_color,
                    alpha_test,
                    flat,
                    dither,
                    color_key: color_key.map(|(a, b)| {
                        let low = std::array::from_fn(|i| a[i].min(b[i]));
                        let high = std::array::from_fn(|i| a[i].max(b[i]));
                        (low, high)
                    }),
                    tier,
                }
            },
        )
}

fn prepared(stages: &[StageCase], f: &FrameCase) -> PreparedSetup {
    // The exact tier refuses PROJECTED and fog of the depth (both kinds
    // alike: tests/gpu/uber.rs); its cases leave them out to draw.
    let exact = f.tier == 3;
    let mut s = StageSetup::default();
    let r = &mut s.render;
    r.texture_factor = f.tfactor;
    r.specular_enable = f.specular_add;
    r.fog_enable = f.fog > 0;
    r.fog_color = f.fog_color;
    (r.fog_start, r.fog_end, r.fog_density) = (0.2, 0.9, 1.5);
    match f.fog {
        _ if exact => {}
        2 => r.fog_table_mode = FogMode::Linear,
        3 => r.fog_table_mode = FogMode::Exp,
        4 => r.fog_table_mode = FogMode::Exp2,
        _ => {}
    }
    if let Some((func, reference)) = f.alpha_test {
        (r.alpha_test_enable, r.alpha_func, r.alpha_ref) = (true, func, reference);
    }
    if f.flat {
        r.shade_mode = ShadeMode::Flat;
    }
    r.dither_enable = f.dither;
    s.color_key_test = f.color_key.map(|(low, high)| ColorKeyRange { low, high });
    let mut images: [Option<(TextureImage, TextureKind)>; MAX_STAGES] = Default::default();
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
        st.texgen = case.texgen;
        st.transform = case.transform;
        if exact {
            st.transform.flags &= !texstage_model::stage::D3DTTFF_PROJECTED;
        }
        let sampler = &mut s.samplers[n];
        (sampler.mag_filter, sampler.min_filter) = (TextureFilter::Linear, TextureFilter::Linear);
        images[n] = match (case.bump, case.bound) {
            (_, Bound::Unbound) => None,
            (Some(b), _) => {
                st.color.op = if b.luminance {
                    TextureOp::BumpEnvMapLuminance
                } else {
                    TextureOp::BumpEnvMap
                };
                st.bump_env_mat = b.matrix;
                st.bump_env_lscale = b.lscale;
                st.bump_env_loffset = b.loffset;
                Some((signed_texture(case.texture), TextureKind::Flat))
            }
            (None, Bound::Cube) => Some((
                texstage_model::cube::CubeTexture::normalization(8).stacked(),
                TextureKind::Cube,
            )),
            (None, Bound::Flat) => Some((unsigned_texture(case.texture), TextureKind::Flat)),
        };
    }
    // Each stage's binding as the setup samples it.
    let mut p = PreparedSetup::new(s, Default::default());
    for (n, image) in images.into_iter().enumerate() {
        p.bindings.0[n] = image.map(|(image, kind)| StageBinding::new(&p.setup, n, image, kind));
    }
    let card = match f.tier {
        2 | 3 => profile::find("geforce256").unwrap(),
        _ => profile::find("reference").unwrap(),
    };
    let tier = match f.tier {
        0 => TierKind::Fast,
        3 => TierKind::Exact,
        _ => TierKind::Quantized,
    };
    p.at_tier(tier, &card)
}

fn renderer(gpu: &crate::harness::Gpu, kind: ShaderKind) -> Renderer {
    gpu.renderer_with(
        Options {
            kind,
            ..Options::default()
        },
        None,
    )
}

#[test]
fn gpu_random_setups_draw_the_same_image_with_the_ubershader() {
    let mut config = Config {
        cases: CASES,
        failure_persistence: None,
        ..Config::default()
    };
    if std::env::var_os("PROPTEST_RNG_SEED").is_none() {
        config.rng_seed = RngSeed::Fixed(SEED);
    }
    let strategy = (
        prop::collection::vec(stage(), 0..=MAX_STAGES),
        frame(),
        prop::array::uniform8(uv_range()),
        (unit(), unit(), unit()),
    );
    let bayer = DitherPattern {
        side: 4,
        matrix: vec![0, 8, 2, 10, 12, 4, 14, 6, 3, 11, 1, 9, 15, 7, 13, 5],
    };
    with_gpu(|gpu| {
        let renderers = RefCell::new((
            renderer(gpu, ShaderKind::Specialised),
            renderer(gpu, ShaderKind::Uber),
        ));
        let worst = RefCell::new((0u8, 0usize, String::new()));
        let refused = std::cell::Cell::new(0u32);
        let drawn = RefCell::new([0u32; 4]);
        let mut runner = TestRunner::new(config);
        let result = runner.run(&strategy, |(stages, f, sets, (diffuse, specular, corner))| {
            let p = prepared(&stages, &f);
            let mut vertices = fullscreen_quad_sets(diffuse, specular, &sets);
            // Colours that differ per vertex, so flat shading shows.
            for (i, v) in vertices.iter_mut().enumerate() {
                let w = (i % 3) as f32 / 2.0;
                v.diffuse = std::array::from_fn(|c| diffuse[c] * (1.0 - w) + corner[c] * w);
                v.specular = std::array::from_fn(|c| specular[c] * w + corner[c] * (1.0 - w));
            }
            let desc = DrawDesc {
                options: DrawOptions {
                    format: if f.dither {
                        TargetFormat::R5G6B5
                    } else {
                        TargetFormat::A8R8G8B8
                    },
                    dither: Some(&bayer),
                    ..DrawOptions::default()
                },
                ..DrawDesc::new(&p, "random setup", &vertices, SIZE)
            };
            let (specialised, uber) = &mut *renderers.borrow_mut();
            let (a, b) = match (specialised.draw(&desc), uber.draw(&desc)) {
                (Ok(a), Ok(b)) => (a, b),
                // What the exact tier refuses, both kinds refuse alike.
                (Err(a), Err(b)) if a.to_string() == b.to_string() => {
                    refused.set(refused.get() + 1);
                    return Ok(());
                }
                (a, b) => {
                    return Err(TestCaseError::fail(format!(
                        "specialised {:?}, uber {:?}",
                        a.map(|r| r.key.to_string()),
                        b.map(|r| r.key.to_string())
                    )))
                }
            };
            drawn.borrow_mut()[usize::from(f.tier)] += 1;
            let (max, differing) = crate::uber::difference(&a.rgba8, &b.rgba8);
            let mut w = worst.borrow_mut();
            if (max, differing) > (w.0, w.1) {
                *w = (max, differing, a.key.to_string());
            }
            let share = differing as f64 / f64::from(SIZE[0] * SIZE[1]);
            let bound = match p.tier.kind() {
                TierKind::Quantized => {
                    max <= crate::uber::QUANTIZED_MAX_STEPS && share <= crate::uber::QUANTIZED_MAX_SHARE
                }
                // The fast and exact tiers: byte-identical.
                _ => differing == 0,
            };
            if bound {
                Ok(())
            } else {
                Err(TestCaseError::fail(format!(
                    "{max}/255 on {differing} px, key {}",
                    a.key
                )))
            }
        });
        let (max, differing, key) = worst.into_inner();
        eprintln!(
            "random setups with the ubershader: worst {max}/255 on {differing} px ({key}); drawn {:?} \
             (fast, quantized float, quantized 9-bit, exact), {} refused by both",
            drawn.borrow(),
            refused.get()
        );
        let (specialised, uber) = renderers.into_inner();
        assert_eq!(
            uber.shader_count(),
            TierKind::ALL.len(),
            "one ubershader per tier, however many setups"
        );
        assert!(specialised.shader_count() > 10);
        if let Err(e) = result {
            panic!("{e}");
        }
    });
}
