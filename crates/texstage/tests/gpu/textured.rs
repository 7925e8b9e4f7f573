//! Textured full-screen renders checked pixel by pixel against the CPU
//! reference, which samples the same texels with its own bilinear filter.

use std::path::Path;

use texstage::textures::load_texture;
use texstage_model::sampler::TextureFilter;
use texstage_model::stage::{Arg, ArgSource, TextureOp};
use texstage_model::texture::TextureImage;
use texstage_model::StageSetup;

use crate::harness::{assert_within, render_and_compare, with_renderer, ROUNDING};

fn scene_texture(name: &str) -> TextureImage {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenes/textures")
        .join(name);
    load_texture(&path, 0, "test").expect("scene texture loads")
}

fn dot3_modulate() -> texstage::PreparedSetup {
    let mut s = StageSetup::default();
    s.render.texture_factor = 0xff9a_a0e0;
    s.stages[0].color.op = TextureOp::DotProduct3;
    s.stages[0].color.args[2] = Arg::plain(ArgSource::TFactor);
    s.stages[1].color.op = TextureOp::Modulate;
    s.stages[1].alpha.op = TextureOp::SelectArg1;
    // Bilinear, as the tolerances below were measured (Direct3D's default is POINT).
    for sampler in &mut s.samplers[..2] {
        (sampler.mag_filter, sampler.min_filter) = (TextureFilter::Linear, TextureFilter::Linear);
    }
    let mut textures: [Option<TextureImage>; 8] = Default::default();
    textures[0] = Some(scene_texture("normal.png"));
    textures[1] = Some(scene_texture("bricks.png"));
    texstage::PreparedSetup::flat(s, textures)
}

#[test]
fn gpu_dot3_textured_at_texel_centres_matches_the_reference() {
    // 256×256 target over 256×256 textures: every sample lands on a texel
    // centre, so filtering weights are exact on both sides.
    with_renderer(|r| {
        let cmp = render_and_compare(r, &dot3_modulate(), [1.0; 4], [0.0; 4], [256, 256]);
        // Measured 0.4999/255.
        assert_within(&cmp, ROUNDING, "DOT3 x bricks at texel centres");
    });
}

#[test]
fn gpu_dot3_textured_magnified_matches_the_reference() {
    // 384×384 over 256×256: bilinear between texels, DOT3 multiplying any
    // filtering error by up to 4. llvmpipe's 8-bit AoS shortcut was 2.21/255
    // off here; its float path (texstage_vk::software_sampling) is within
    // the rounding (measured 0.5003/255, the largest of the suite).
    with_renderer(|r| {
        let cmp = render_and_compare(r, &dot3_modulate(), [1.0; 4], [0.0; 4], [384, 384]);
        assert_within(&cmp, ROUNDING, "DOT3 x bricks magnified");
    });
}
