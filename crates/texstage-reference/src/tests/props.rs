//! Property tests: random setups of up to eight stages never panic, and
//! with inputs in [0, 1] every value stays in [0, 1] (every op either
//! saturates or is a convex combination of in-range values).

use proptest::prelude::*;
use texstage_model::stage::Combiner;
use texstage_model::{Arg, ArgSource, ResultTarget, StageSetup, TextureImage, TextureOp, MAX_STAGES};

use crate::texture::{Address, Filter};
use crate::{PixelInputs, SamplerState};

/// f32 rounding in the unclamped blends may overshoot by an ulp or so.
const SLACK: f32 = 1e-6;

fn arg() -> impl Strategy<Value = Arg> {
    (prop::sample::select(ArgSource::ALL), any::<bool>(), any::<bool>()).prop_map(
        |(source, complement, alpha_replicate)| Arg {
            source,
            complement,
            alpha_replicate,
        },
    )
}

fn combiner() -> impl Strategy<Value = Combiner> {
    (prop::sample::select(TextureOp::ALL), [arg(), arg(), arg()]).prop_map(|(op, args)| Combiner { op, args })
}

fn stage_state(
    texcoord: impl Strategy<Value = u32>,
    real: impl Strategy<Value = f32> + Clone,
) -> impl Strategy<Value = texstage_model::Stage> {
    (
        combiner(),
        combiner(),
        any::<bool>(),
        texcoord,
        [real.clone(), real.clone(), real.clone(), real.clone()],
        real.clone(),
        real,
        any::<u32>(),
    )
        .prop_map(
            |(color, alpha, temp, texcoord_index, bump_env_mat, lscale, loffset, constant)| {
                texstage_model::Stage {
                    color,
                    alpha,
                    result: if temp {
                        ResultTarget::Temp
                    } else {
                        ResultTarget::Current
                    },
                    texcoord_index,
                    bump_env_mat,
                    texgen: Default::default(),
                    bump_env_lscale: lscale,
                    bump_env_loffset: loffset,
                    constant,
                    transform: Default::default(),
                }
            },
        )
}

pub(super) fn setup(
    texcoord: impl Strategy<Value = u32> + Clone,
    real: impl Strategy<Value = f32> + Clone,
) -> impl Strategy<Value = StageSetup> {
    (
        prop::collection::vec(stage_state(texcoord, real), 1..=MAX_STAGES),
        any::<u32>(),
    )
        .prop_map(|(stages, tf)| {
            let mut s = StageSetup::default();
            s.render.texture_factor = tf;
            for (slot, st) in s.stages.iter_mut().zip(stages) {
                *slot = st;
            }
            s
        })
}

pub(super) fn image() -> impl Strategy<Value = Option<TextureImage>> {
    prop::option::weighted(
        0.8,
        (1u32..4, 1u32..4).prop_flat_map(|(w, h)| {
            prop::collection::vec(any::<u8>(), (w * h * 4) as usize).prop_map(move |rgba8| TextureImage {
                width: w,
                height: h,
                rgba8,
                rgba16f: Vec::new(),
            })
        }),
    )
}

fn address() -> impl Strategy<Value = Address> {
    prop_oneof![
        Just(Address::Wrap),
        Just(Address::Mirror),
        Just(Address::Clamp),
        Just(Address::MirrorOnce),
        any::<[u8; 4]>().prop_map(Address::Border),
    ]
}

pub(super) fn sampler() -> impl Strategy<Value = SamplerState> {
    (
        prop_oneof![Just(Filter::Point), Just(Filter::Linear)],
        address(),
        address(),
    )
        .prop_map(|(filter, address_u, address_v)| SamplerState {
            mag_filter: filter,
            min_filter: filter,
            address_u,
            address_v,
            ..SamplerState::default()
        })
}

pub(super) fn inputs(
    real: impl Strategy<Value = f32> + Clone,
    coord: impl Strategy<Value = f32> + Clone,
) -> impl Strategy<Value = PixelInputs> {
    let rgba = [real.clone(), real.clone(), real.clone(), real];
    let tc = [coord.clone(), coord.clone(), coord.clone(), coord];
    (rgba.clone(), rgba, prop::array::uniform8(tc)).prop_map(|(diffuse, specular, texcoords)| PixelInputs {
        diffuse,
        specular,
        texcoords,
        depth: 0.5,
    })
}

type Case = (
    StageSetup,
    [Option<TextureImage>; MAX_STAGES],
    [SamplerState; MAX_STAGES],
    PixelInputs,
);

fn run(case: &Case) -> Result<crate::PixelResult, crate::ReferenceError> {
    super::evaluate_2d(&case.0, &case.1, &case.2, &case.3)
}

fn in_unit_range(v: [f32; 4]) -> bool {
    v.iter()
        .all(|c| c.is_finite() && (-SLACK..=1.0 + SLACK).contains(c))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, ..ProptestConfig::default() })]

    #[test]
    fn in_range_inputs_give_in_range_values(
        case in (setup(0u32..8, -2.0f32..2.0), prop::array::uniform8(image()), prop::array::uniform8(sampler()),
                 inputs(0.0f32..=1.0, -3.0f32..3.0))
    ) {
        let r = run(&case).expect("valid setups evaluate");
        prop_assert!(in_unit_range(r.color), "{:?}", r.color);
        prop_assert_eq!(r.trace.stages.len(), case.0.active_stage_count());
        for s in &r.trace.stages {
            for v in [s.texture, s.current_in, s.color.result, s.alpha.result, s.temp_after, s.current_after] {
                prop_assert!(in_unit_range(v), "stage {}: {:?}\n{}", s.stage, v, r.trace);
            }
        }
    }

    #[test]
    fn arbitrary_inputs_never_panic(
        case in (setup(prop_oneof![0u32..8, any::<u32>()], any::<f32>()), prop::array::uniform8(image()),
                 prop::array::uniform8(sampler()), inputs(any::<f32>(), any::<f32>()))
    ) {
        if let Ok(r) = run(&case) {
            let _ = r.trace.to_string();
        }
    }

    #[test]
    fn evaluation_is_deterministic(
        case in (setup(0u32..8, -2.0f32..2.0), prop::array::uniform8(image()), prop::array::uniform8(sampler()),
                 inputs(0.0f32..=1.0, -3.0f32..3.0))
    ) {
        let (x, y) = (run(&case), run(&case));
        prop_assert_eq!(format!("{x:?}"), format!("{y:?}"));
    }
}
