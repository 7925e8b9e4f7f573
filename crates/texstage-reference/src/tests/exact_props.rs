//! Property tests of the exact tier: random setups (the generators of
//! `props`, plus float-stored and cube textures, texture transforms,
//! post-cascade states and card parameters) never panic; what leaves the
//! cascade, and every pixel and frame value, is a whole number of 1/255
//! in [0, 255]; every register stays in the card's range or the guard.

use proptest::prelude::*;
use texstage_model::post_cascade::{Blend, BlendOp, CompareFunc, FogMode};
use texstage_model::profile::DitherPattern;
use texstage_model::scene::TargetFormat;
use texstage_model::{Bindings, RenderState, StageSetup, TextureImage, MAX_STAGES};

use super::props::{image, inputs, sampler, setup};
use crate::evaluate::{evaluate_stages_with, StageTexture};
use crate::exact::{ExactArith, ExactParams, GUARD};
use crate::frame::{Frame, PassInput, Sample};
use crate::{ArithTier, Derivatives, PixelInputs, PixelResult, ReferenceError, SamplerState};

/// A texture as a stage sees it: 8-bit, float-stored (signed values, any
/// f32 rounded to f16) or six stacked cube faces.
#[derive(Debug, Clone)]
struct Bound {
    image: TextureImage,
    cube: bool,
}

fn texture() -> impl Strategy<Value = Option<Bound>> {
    let flat = image().prop_map(|i| i.map(|image| Bound { image, cube: false }));
    let float = (1u32..4, 1u32..4).prop_flat_map(|(w, h)| {
        prop::collection::vec(prop::array::uniform4(-3.0f32..3.0), (w * h) as usize).prop_map(move |t| {
            Some(Bound {
                image: TextureImage::from_f32(w, h, &t),
                cube: false,
            })
        })
    });
    let cube = (1u32..3).prop_flat_map(|s| {
        prop::collection::vec(any::<u8>(), (s * s * 24) as usize).prop_map(move |rgba8| {
            Some(Bound {
                image: TextureImage {
                    width: s,
                    height: 6 * s,
                    rgba8,
                    rgba16f: Vec::new(),
                },
                cube: true,
            })
        })
    });
    prop_oneof![3 => flat, 1 => float, 1 => cube]
}

fn params() -> impl Strategy<Value = ExactParams> {
    (
        prop::sample::select(vec![(0, 255), (-255, 255), (-2040, 2040)]),
        any::<bool>(),
        1u32..=8,
        1u32..=8,
    )
        .prop_map(|((lo, hi), per_stage, weight_bits, bump_bits)| ExactParams {
            lo,
            hi,
            per_stage,
            weight_bits,
            bump_bits,
        })
}

/// Post-cascade and framebuffer states: specular, vertex or table fog,
/// the alpha test, blending, the write mask, dither.
fn render() -> impl Strategy<Value = RenderState> {
    (
        (
            any::<bool>(),
            any::<bool>(),
            prop::bool::weighted(0.1),
            any::<u32>(),
        ),
        (any::<bool>(), 0usize..8, any::<u32>()),
        (
            any::<bool>(),
            prop::sample::select(Blend::ALL.to_vec()),
            prop::sample::select(Blend::ALL.to_vec()),
            prop::sample::select(vec![
                BlendOp::Add,
                BlendOp::Subtract,
                BlendOp::RevSubtract,
                BlendOp::Min,
                BlendOp::Max,
            ]),
        ),
        (any::<u32>(), 0u32..16, any::<bool>()),
    )
        .prop_map(
            |(
                (spec, fog, table, fog_color),
                (test, func, aref),
                (blend, src, dst, op),
                (factor, mask, dither),
            )| {
                RenderState {
                    specular_enable: spec,
                    fog_enable: fog,
                    fog_table_mode: if table { FogMode::Linear } else { FogMode::None },
                    fog_color,
                    alpha_test_enable: test,
                    alpha_func: CompareFunc::ALL[func],
                    alpha_ref: aref,
                    alpha_blend_enable: blend,
                    src_blend: src,
                    dest_blend: dst,
                    blend_op: op,
                    blend_factor: factor,
                    color_write_enable: mask,
                    dither_enable: dither,
                    ..RenderState::default()
                }
            },
        )
}

type Case = (
    StageSetup,
    [Option<Bound>; MAX_STAGES],
    [SamplerState; MAX_STAGES],
    PixelInputs,
    ExactParams,
);

fn case() -> impl Strategy<Value = Case> {
    (
        setup(prop_oneof![19 => 0u32..8, 1 => any::<u32>()], any::<f32>()),
        prop::array::uniform8(texture()),
        prop::array::uniform8(sampler()),
        inputs(any::<f32>(), any::<f32>()),
        params(),
        render(),
        prop::array::uniform8((
            0u32..=4,
            prop::bool::weighted(0.05),
            prop::array::uniform16(-4.0f32..4.0),
        )),
    )
        .prop_map(
            |(mut s, textures, samplers, inputs, params, render, transforms)| {
                s.render = RenderState {
                    texture_factor: s.render.texture_factor,
                    ..render
                };
                for (stage, (count, projected, matrix)) in s.stages.iter_mut().zip(transforms) {
                    let projected = if projected {
                        texstage_model::stage::D3DTTFF_PROJECTED
                    } else {
                        0
                    };
                    stage.transform = texstage_model::stage::TextureTransform {
                        flags: count | projected,
                        matrix,
                    };
                }
                (s, textures, samplers, inputs, params)
            },
        )
}

fn run(case: &Case) -> Result<PixelResult, ReferenceError> {
    let (setup, textures, samplers, inputs, params) = case;
    let stages: [Option<StageTexture<'_>>; MAX_STAGES] = std::array::from_fn(|n| {
        textures[n].as_ref().map(|b| StageTexture {
            levels: std::slice::from_ref(&b.image),
            cube: b.cube,
            sampler: samplers[n],
        })
    });
    evaluate_stages_with::<ExactArith>(setup, &stages, inputs, None, params)
}

/// `v` is k/255 for an integer k in [lo, hi].
fn on_grid(v: [f32; 4], lo: i32, hi: i32) -> bool {
    v.iter().all(|&x| {
        let k = x * 255.0;
        k.is_finite() && (k - k.round()).abs() < 1e-3 && (lo as f32..=hi as f32).contains(&k.round())
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, ..ProptestConfig::default() })]

    #[test]
    fn random_setups_never_panic_and_stay_on_the_grid(case in case()) {
        let (lo, hi) = if case.4.per_stage { (case.4.lo.min(0), case.4.hi.max(255)) } else { (-GUARD, GUARD) };
        match run(&case) {
            Ok(r) => {
                prop_assert!(on_grid(r.trace.cascade_output, 0, 255), "{:?}", r.trace.cascade_output);
                prop_assert!(on_grid(r.color, 0, 255), "{:?}", r.color);
                // PREMODULATE's m(CURRENT, T) is not clamped (docs/tiers.md) and a
                // signed texel is signed on any card: CURRENT as read lies in
                // ±max(|lo|, |hi|), whatever the card's range.
                let reach = lo.abs().max(hi.abs());
                for s in &r.trace.stages {
                    for v in [s.color.result, s.alpha.result, s.temp_after, s.current_after] {
                        prop_assert!(on_grid(v, lo, hi), "stage {}: {:?}\n{}", s.stage, v, r.trace);
                    }
                    prop_assert!(on_grid(s.current_in, -reach, reach), "stage {}: {:?}", s.stage, s.current_in);
                    prop_assert!(on_grid(s.texture, -255, 255), "stage {}: {:?}", s.stage, s.texture);
                }
                let _ = r.trace.to_string();
            }
            Err(e) => {
                // Only the evaluator's own input errors and the tier's refusals.
                let _ = e.to_string();
            }
        }
    }

    #[test]
    fn random_exact_frames_store_levels(
        case in case(),
        formats in prop::sample::select(vec![
            TargetFormat::A8R8G8B8,
            TargetFormat::X8R8G8B8,
            TargetFormat::R5G6B5,
            TargetFormat::A1R5G5B5,
            TargetFormat::X1R5G5B5,
        ]),
        clear in prop::array::uniform4(any::<f32>()),
        passes in 1usize..4,
    ) {
        let (setup, textures, samplers, inputs, params) = &case;
        let bindings = Bindings::new(
            setup,
            std::array::from_fn(|n| textures[n].as_ref().map(|b| {
                let kind = if b.cube {
                    texstage_model::TextureKind::Cube
                } else {
                    texstage_model::TextureKind::Flat
                };
                (b.image.clone(), kind)
            })),
        );
        let _ = samplers;
        let sample = Sample {
            inputs: *inputs,
            edge_distance: 4.0,
            texcoord_derivatives: [Derivatives::default(); MAX_STAGES],
        };
        let px = vec![Some(sample); 4];
        let pass = PassInput { setup, bindings: &bindings, samples: &px, tier: ArithTier::Exact(*params) };
        let all = vec![pass; passes];
        let pattern = DitherPattern { side: 2, matrix: vec![0, 2, 3, 1] };
        let frame = Frame::new(&all, clear, formats).with_dither(Some(&pattern), 2);
        for i in 0..4 {
            if let Ok(walk) = frame.walk_pixel(i) {
                prop_assert!(on_grid(walk.value, 0, 255), "{:?}", walk.value);
            }
        }
    }
}

#[test]
fn most_random_setups_are_evaluated_not_refused() {
    // The properties above mean something only if most cases get past the
    // tier's refusals (projected coordinates, table fog).
    use proptest::strategy::ValueTree;
    let mut runner = proptest::test_runner::TestRunner::deterministic();
    let strategy = case();
    let evaluated = (0..256)
        .filter(|_| run(&strategy.new_tree(&mut runner).expect("a case").current()).is_ok())
        .count();
    // Measured: 193 of 256 with the generators' seeds; the bound leaves room
    // for other seeds' share of refusals and out-of-range TEXCOORDINDEX.
    assert!(evaluated > 128, "{evaluated} of 256 evaluated");
}
