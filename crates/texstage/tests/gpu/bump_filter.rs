//! A LINEAR-filtered bump texture with a sign change between neighbouring
//! texels (du = +127 next to du = 0x80 = −128): the GPU must filter the
//! signed values, as the reference does. With the old decode-after-filter
//! shader the filtered byte jumps from +1 to −1 where the reference ramps
//! through 0, a shift of the environment lookup of half the matrix.

use texstage::PreparedSetup;
use texstage_model::sampler::{TextureAddress, TextureFilter};
use texstage_model::stage::Combiner;
use texstage_model::{Arg, ArgSource, StageSetup, TextureImage, TextureOp, MAX_STAGES};

use crate::harness::{assert_within, render_and_compare, with_renderer, ROUNDING};

fn select(a1: ArgSource) -> Combiner {
    let args = [ArgSource::Current, a1, ArgSource::Current].map(Arg::plain);
    Combiner {
        op: TextureOp::SelectArg1,
        args,
    }
}

/// A horizontal ramp: red 0..255 over `n` texels.
fn ramp(n: u32) -> TextureImage {
    let mut t = TextureImage::solid(n, 1, [0; 4]);
    t.rgba8 = (0..n)
        .flat_map(|i| [(i * 255 / (n - 1)) as u8, 128, 64, 255])
        .collect();
    t
}

#[test]
fn linear_bump_filter_crosses_the_sign_change() {
    let mut s = StageSetup::default();
    s.stages[0].color = select(ArgSource::Current);
    s.stages[0].alpha = select(ArgSource::Current);
    s.stages[0].color.op = TextureOp::BumpEnvMap;
    s.stages[0].bump_env_mat = [0.25, 0.0, 0.0, 0.0];
    s.stages[1].color = select(ArgSource::Texture);
    s.stages[1].alpha = select(ArgSource::Texture);
    for sampler in &mut s.samplers {
        (sampler.mag_filter, sampler.min_filter) = (TextureFilter::Linear, TextureFilter::Linear);
        (sampler.address_u, sampler.address_v) = (TextureAddress::Clamp, TextureAddress::Clamp);
    }
    let mut bump = TextureImage::solid(2, 1, [0; 4]);
    bump.rgba8 = [[0x7f, 0x00, 255, 255], [0x80, 0x00, 255, 255]].concat();
    let mut textures: [Option<TextureImage>; MAX_STAGES] = Default::default();
    textures[0] = Some(bump);
    textures[1] = Some(ramp(64));
    let prepared = PreparedSetup::flat(s, textures);
    with_renderer(|r| {
        let cmp = render_and_compare(r, &prepared, [0.5; 4], [0.0; 4], [32, 8]);
        eprintln!("linear bump sign change: max error {:.3}/255", cmp.max_error);
        // Measured 0.50/255.
        assert_within(&cmp, ROUNDING, "linear bump sign change");
    });
}
