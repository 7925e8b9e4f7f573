//! The card's ordered dither on the GPU (`DrawOptions::dither`): a smooth
//! dark gradient texture drawn into R5G6B5 with `D3DRS_DITHERENABLE` TRUE
//! and the Voodoo3 profile's 4x4 Bayer pattern, against the reference's
//! frame walk (`Frame::with_dither`) and against the dither formula in
//! integers on the texel bytes; then the banding it removes, measured as
//! the 4x4-block means' distance from the 8-bit image.

use texstage::render::DrawOptions;
use texstage::render::PreparedSetup;
use texstage::{DrawDesc, Renderer};
use texstage_model::profile::{self, DitherPattern};
use texstage_model::scene::TargetFormat;
use texstage_model::texture::TextureImage;
use texstage_model::{Arg, ArgSource, StageSetup, TextureOp, MAX_STAGES};
use texstage_reference::dither::{dithered_level_of_byte, Threshold};
use texstage_reference::frame::{rasterize, reference_vertices, Frame, PassInput};

use crate::harness::{fullscreen_quad_uv, with_renderer, UNIT_UV};

const SIZE: [u32; 2] = [256, 16];

/// The gradient's texel at (x, y): red 0..63 across in steps of 1/255
/// every 4 pixels, green the same plus one step a row, blue falling across:
/// dark, so 5 and 6 bits leave wide bands (8 and 4 texel steps a level).
fn texel(x: u32, y: u32) -> [u8; 4] {
    let x = x / 4;
    [x as u8, (x + y) as u8, (63 - x) as u8, 255]
}

/// SELECTARG1(TEXTURE) in colour and alpha over a 256x16 gradient sampled
/// at texel centres (POINT, one texel a pixel), DITHERENABLE = `dither`.
fn gradient(dither: bool) -> PreparedSetup {
    let mut s = StageSetup::default();
    s.render.dither_enable = dither;
    s.stages[0].color.op = TextureOp::SelectArg1;
    s.stages[0].color.args[1] = Arg::plain(ArgSource::Texture);
    s.stages[0].alpha = s.stages[0].color;
    let mut rgba8 = Vec::new();
    for y in 0..SIZE[1] {
        for x in 0..SIZE[0] {
            rgba8.extend(texel(x, y));
        }
    }
    let mut textures: [Option<TextureImage>; MAX_STAGES] = Default::default();
    textures[0] = Some(TextureImage {
        width: SIZE[0],
        height: SIZE[1],
        rgba8,
        rgba16f: Vec::new(),
    });
    PreparedSetup::flat(s, textures)
}

fn voodoo3() -> DitherPattern {
    let p = profile::find("voodoo3").expect("builtin profile");
    p.dither.value.expect("the Voodoo3 dithers")
}

/// `prepared` on the fullscreen quad (Vulkan pixel centres: texel centre
/// at pixel centre) into a `format` target with `dither`.
fn draw(
    r: &mut Renderer,
    prepared: &PreparedSetup,
    format: TargetFormat,
    dither: Option<&DitherPattern>,
) -> Vec<u8> {
    let quad = fullscreen_quad_uv([1.0; 4], [0.0; 4], UNIT_UV);
    let out = r
        .draw(&DrawDesc {
            options: DrawOptions {
                format,
                dither,
                ..DrawOptions::default()
            },
            ..DrawDesc::new(prepared, "dither gradient", &quad, SIZE)
        })
        .unwrap_or_else(|e| panic!("render failed: {e}"));
    if dither.is_some() && prepared.setup.render.dither_enable && format.bits()[0] < 8 {
        assert!(out.key.to_string().contains("| dither=4x4["), "{}", out.key);
    } else {
        assert!(out.key.dither.is_none(), "{}", out.key);
    }
    out.rgba8
}

/// The stored level of an n-bit channel read back as the byte
/// round(k · 255 / (2ⁿ − 1)): k = round(byte · (2ⁿ − 1) / 255).
fn level(byte: u8, bits: u32) -> u32 {
    let max = (1u32 << bits) - 1;
    (u32::from(byte) * max * 2 + 255) / 510
}

/// The reference's stored levels (rgb) of every pixel, `dither` given to
/// the frame walk.
fn reference_levels(prepared: &PreparedSetup, dither: Option<&DitherPattern>) -> Vec<[u32; 3]> {
    let quad = fullscreen_quad_uv([1.0; 4], [0.0; 4], UNIT_UV);
    let (vertices, setup) = reference_vertices(&prepared.setup, &quad);
    let samples = rasterize(&vertices, SIZE);
    let passes = [PassInput {
        setup: &setup,
        bindings: &prepared.bindings,
        samples: &samples,
        tier: prepared.reference_tier(),
    }];
    let bits = TargetFormat::R5G6B5.bits();
    let frame = Frame::new(&passes, [0.0; 4], TargetFormat::R5G6B5).with_dither(dither, SIZE[0]);
    (0..(SIZE[0] * SIZE[1]) as usize)
        .map(|i| {
            let v = frame.walk_pixel(i).expect("reference evaluates").value;
            std::array::from_fn(|c| {
                let max = ((1u32 << bits[c]) - 1) as f32;
                (v[c] * max).round() as u32
            })
        })
        .collect()
}

/// The mean over 4x4 blocks and r, g, b of |block mean of `levels` −
/// block mean of the 8-bit gradient|, in 1/255 steps.
fn block_mean_error(levels: &[[u32; 3]]) -> f64 {
    let bits = TargetFormat::R5G6B5.bits();
    let (mut sum, mut n) = (0.0, 0);
    for by in (0..SIZE[1]).step_by(4) {
        for bx in (0..SIZE[0]).step_by(4) {
            for c in 0..3 {
                let max = f64::from((1u32 << bits[c]) - 1);
                let (mut stored, mut ideal) = (0.0, 0.0);
                for y in by..by + 4 {
                    for x in bx..bx + 4 {
                        stored += f64::from(levels[(y * SIZE[0] + x) as usize][c]) / max;
                        ideal += f64::from(texel(x, y)[c]) / 255.0;
                    }
                }
                sum += ((stored - ideal) / 16.0).abs() * 255.0;
                n += 1;
            }
        }
    }
    sum / f64::from(n)
}

fn gpu_levels(rgba8: &[u8]) -> Vec<[u32; 3]> {
    let bits = TargetFormat::R5G6B5.bits();
    rgba8
        .chunks_exact(4)
        .map(|p| std::array::from_fn(|c| level(p[c], bits[c])))
        .collect()
}

#[test]
fn gpu_ordered_dither_matches_the_reference_and_reduces_banding() {
    let pattern = voodoo3();
    let on = gradient(true);
    let off = gradient(false);
    let bits = TargetFormat::R5G6B5.bits();
    with_renderer(|r| {
        let dithered = gpu_levels(&draw(r, &on, TargetFormat::R5G6B5, Some(&pattern)));
        // Exact, level for level: the shader outputs level / (2ⁿ − 1), which
        // the target stores exactly, and no texel byte lies on a level
        // boundary (texstage_reference::dither's integer test), so float
        // evaluation order cannot move a level.
        let want = reference_levels(&on, Some(&pattern));
        let mut upper = 0;
        for y in 0..SIZE[1] {
            for x in 0..SIZE[0] {
                let i = (y * SIZE[0] + x) as usize;
                assert_eq!(dithered[i], want[i], "pixel ({x}, {y})");
                // The formula in integers on the texel bytes, by hand.
                let t = Threshold::at(&pattern, x, y);
                let hand: [u32; 3] =
                    std::array::from_fn(|c| dithered_level_of_byte(texel(x, y)[c], bits[c], t));
                assert_eq!(dithered[i], hand, "pixel ({x}, {y})");
                let nearest: [u32; 3] = std::array::from_fn(|c| level(texel(x, y)[c], bits[c]));
                upper += usize::from(hand != nearest);
            }
        }
        assert!(
            upper > 100,
            "the dither moves some pixels off the nearest level: {upper}"
        );

        // Undithered: DITHERENABLE FALSE, or no pattern, draw the same image.
        let plain_gpu = gpu_levels(&draw(r, &off, TargetFormat::R5G6B5, Some(&pattern)));
        assert_eq!(plain_gpu, gpu_levels(&draw(r, &on, TargetFormat::R5G6B5, None)));
        assert_ne!(plain_gpu, dithered);
        let plain_reference = reference_levels(&on, None);
        let truncated = plain_gpu
            .iter()
            .zip(&plain_reference)
            .filter(|(a, b)| a != b)
            .count();
        println!(
            "undithered: {truncated} of {} pixels differ from round to nearest",
            plain_gpu.len()
        );

        // Banding: the 4x4-block means of the dithered image are closer to the
        // 8-bit gradient than those of either undithered image.
        let e_dither = block_mean_error(&dithered);
        let e_gpu = block_mean_error(&plain_gpu);
        let e_nearest = block_mean_error(&plain_reference);
        println!(
            "4x4-block mean error vs 8-bit: dithered {e_dither:.3}/255, \
             undithered GPU {e_gpu:.3}/255, undithered round-to-nearest {e_nearest:.3}/255"
        );
        // Measured on lavapipe (Mesa 22.3): 0.154, 1.448 and 2.312 (lavapipe
        // stores undithered 16-bit values by truncation, see render_target.rs).
        // The bound: a block's red and blue are constant, and 16 thresholds in
        // 1/16 steps keep its dithered mean within 1/32 of a 5-bit level,
        // 255 / (31 · 32) = 0.257/255.
        assert!(e_dither <= 0.26, "{e_dither}");
        assert!(
            e_dither < 0.5 * e_nearest && e_dither < 0.5 * e_gpu,
            "{e_dither} {e_nearest} {e_gpu}"
        );

        // An 8-bit target never dithers: same image with and without the pattern.
        let a = draw(r, &on, TargetFormat::A8R8G8B8, Some(&pattern));
        assert_eq!(a, draw(r, &on, TargetFormat::A8R8G8B8, None));
    });
}
