//! Property test: random setups of up to eight stages (Direct3D's maximum)
//! with random constant inputs render on the GPU as the CPU reference
//! computes them.

use proptest::prelude::*;
use texstage_model::stage::{Arg, ArgSource, ResultTarget, TextureOp};
use texstage_model::StageSetup;

use crate::harness::{assert_within, render_and_compare, with_renderer, with_solid_textures};

fn op() -> impl Strategy<Value = TextureOp> {
    prop::sample::select(
        TextureOp::ALL
            .iter()
            .copied()
            .filter(|op| {
                !matches!(
                    op,
                    TextureOp::Disable | TextureOp::BumpEnvMap | TextureOp::BumpEnvMapLuminance
                )
            })
            .collect::<Vec<_>>(),
    )
}

fn arg() -> impl Strategy<Value = Arg> {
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

fn stage() -> impl Strategy<Value = (TextureOp, [Arg; 3], TextureOp, [Arg; 3], bool, u32)> {
    (
        op(),
        [arg(), arg(), arg()],
        op(),
        [arg(), arg(), arg()],
        any::<bool>(),
        any::<u32>(),
    )
}

fn unit() -> impl Strategy<Value = [f32; 4]> {
    [0.0f32..=1.0, 0.0f32..=1.0, 0.0f32..=1.0, 0.0f32..=1.0]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn gpu_random_setups_match_the_reference(
        stages in prop::collection::vec(stage(), 1..=8),
        texels in prop::collection::vec(any::<[u8; 4]>(), 8),
        diffuse in unit(),
        specular in unit(),
        tfactor in any::<u32>(),
    ) {
        let mut s = StageSetup::default();
        s.render.texture_factor = tfactor;
        for (n, (cop, cargs, aop, aargs, temp, constant)) in stages.iter().enumerate() {
            let st = &mut s.stages[n];
            st.color.op = *cop;
            st.color.args = *cargs;
            st.alpha.op = *aop;
            st.alpha.args = *aargs;
            st.result = if *temp { ResultTarget::Temp } else { ResultTarget::Current };
            st.constant = *constant;
        }
        let prepared = with_solid_textures(s, &texels);
        let cmp = with_renderer(|r| render_and_compare(r, &prepared, diffuse, specular, [4, 4]));
        assert_within(&cmp, 1.0, &format!("random setup {stages:?}"));
    }
}
