//! The exact tier's framebuffer (docs/tiers.md, "exact", "The
//! framebuffer") through [`Frame`]: integer levels between passes, e(L),
//! the integer blend, the dithered store after the blend, the write mask
//! and discards; expected levels and bytes worked out by hand.

use texstage_model::post_cascade::{Blend, BlendOp, CompareFunc};
use texstage_model::profile::DitherPattern;
use texstage_model::scene::TargetFormat;
use texstage_model::stage::{Arg, ArgSource, TextureOp};
use texstage_model::{Bindings, RenderState, StageSetup, MAX_STAGES};

use crate::dither::Threshold;
use crate::exact::framebuffer::{blend, expand, store};
use crate::exact::ExactParams;
use crate::frame::{Frame, PassInput, Sample};
use crate::{ArithTier, Derivatives, PixelInputs};

const UNBOUND: &Bindings = &Bindings([const { None }; MAX_STAGES]);

/// Colour and alpha SELECTARG1(TFACTOR) with TFACTOR `word` under `render`.
fn tfactor_setup(word: u32, render: RenderState) -> StageSetup {
    let mut s = StageSetup {
        render: RenderState {
            texture_factor: word,
            ..render
        },
        ..StageSetup::default()
    };
    s.stages[0].color.op = TextureOp::SelectArg1;
    s.stages[0].color.args[1] = Arg::plain(ArgSource::TFactor);
    s.stages[0].alpha = s.stages[0].color;
    s
}

fn samples(n: usize) -> Vec<Option<Sample>> {
    let sample = Sample {
        inputs: PixelInputs::default(),
        edge_distance: 4.0,
        texcoord_derivatives: [Derivatives::default(); MAX_STAGES],
    };
    vec![Some(sample); n]
}

fn exact<'a>(setup: &'a StageSetup, samples: &'a [Option<Sample>]) -> PassInput<'a> {
    PassInput {
        setup,
        bindings: UNBOUND,
        samples,
        tier: ArithTier::Exact(ExactParams::default()),
    }
}

/// The image's bytes of `value` (e(L)/255).
fn bytes(value: [f32; 4]) -> [u8; 4] {
    value.map(|v| (v * 255.0).round() as u8)
}

/// A 2×2 Bayer pattern: thresholds 0 2 / 3 1.
fn bayer2() -> DitherPattern {
    DitherPattern {
        side: 2,
        matrix: vec![0, 2, 3, 1],
    }
}

/// ALPHABLENDENABLE with ONE/ONE ADD.
fn add_one_one() -> RenderState {
    RenderState {
        alpha_blend_enable: true,
        src_blend: Blend::One,
        dest_blend: Blend::One,
        ..RenderState::default()
    }
}

#[test]
fn eight_additive_passes_of_8_into_r5g6b5_reach_level_8() {
    // s = 8 each pass, d = e(L): ADD rdiv(8·255 + d·255, 255) = 8 + d, stored
    // as its high 5 bits, v >> 3:
    // L 0: d 0 → 8 → 1, e(1) = rdiv(255, 31) = 8.2 → 8;
    // 16 → 2, e(2) = rdiv(510, 31) = 16.5 → 16;
    // 24 → 3, e(3) = 765/31 = 24.7 → 25;
    // 33 → 4, e(4) = 1020/31 = 32.9 → 33;
    // 41 → 5, e(5) = 1275/31 = 41.1 → 41;
    // 49 → 6, e(6) = 1530/31 = 49.4 → 49;
    // 57 → 7, e(7) = 1785/31 = 57.6 → 58;
    // 66 → 8, e(8) = 2040/31 = 65.8 → 66.
    let setup = tfactor_setup(0xff08_0000, add_one_one());
    let px = samples(1);
    let passes: Vec<_> = (0..8).map(|_| exact(&setup, &px)).collect();
    let frame = Frame::new(&passes, [0.0; 4], TargetFormat::R5G6B5);
    assert!(frame.is_integer());
    let walk = frame.walk_pixel(0).expect("evaluates");
    // Green and blue stay 0 + 0; alpha, which R5G6B5 lacks, reads 255.
    assert_eq!(bytes(walk.value), [66, 0, 0, 255]);
    let e: Vec<i32> = (1..=8).map(|l| expand(l, 5)).collect();
    assert_eq!(e, [8, 16, 25, 33, 41, 49, 58, 66]);
    // Every pass stepped once: the float frame's result differs only by
    // its 8-bit readback, not asserted here.
    assert_eq!(walk.steps.len(), 8);
}

#[test]
fn eight_additive_passes_of_5_into_r5g6b5_keep_red_and_blue_at_0() {
    // s = 5: on red and blue 5 >> 3 = 0 every pass, so d stays e(0) = 0.
    // Green (6 bits) keeps v >> 2: 5 → 1, e(1) = rdiv(255, 63) = 4.05 → 4;
    // 9 → 2, e(2) = 510/63 = 8.1 → 8; 13 → 3, e(3) = 12.1 → 12; 17 → 4,
    // e(4) = 16.2 → 16; 21 → 5, e(5) = 20.2 → 20; 25 → 6, e(6) = 24.3 → 24;
    // 29 → 7, e(7) = 28.3 → 28; 33 → 8, e(8) = 2040/63 = 32.4 → 32. The
    // float tiers' walk gives the same #002000 (`frame::walk::stored`).
    let setup = tfactor_setup(0xff05_0505, add_one_one());
    let px = samples(1);
    let passes: Vec<_> = (0..8).map(|_| exact(&setup, &px)).collect();
    let frame = Frame::new(&passes, [0.0; 4], TargetFormat::R5G6B5);
    let walk = frame.walk_pixel(0).expect("evaluates");
    assert_eq!(bytes(walk.value), [0, 32, 0, 255]);
}

#[test]
fn the_store_without_dither_keeps_the_high_bits() {
    // v >> (8 − b): on 5 bits 0x05 and 0x07 → 0, 0x08 → 1, 0xFF → 31 (not
    // to nearest: rdiv(5·31, 255) would be 1); on 6 bits (green) 0x03 → 0,
    // 0x04 → 1; 4 bits (A4R4G4B4) 0x0F → 0, 0x10 → 1, 0xFF → 15; 1 bit
    // (A1R5G5B5's alpha) 0x7F → 0, 0x80 → 1.
    let five = [0x05, 0x07, 0x08, 0xFF].map(|v| store(v, 5, None));
    assert_eq!(five, [0, 0, 1, 31]);
    assert_eq!([0x03, 0x04, 0xFF].map(|v| store(v, 6, None)), [0, 1, 63]);
    assert_eq!([0x0F, 0x10, 0xFF].map(|v| store(v, 4, None)), [0, 1, 15]);
    assert_eq!([0x7F, 0x80].map(|v| store(v, 1, None)), [0, 1]);
    // Out-of-range values clamp first; 8 bits keep v.
    assert_eq!((store(-3, 5, None), store(300, 5, None)), (0, 31));
    assert_eq!(store(0x05, 8, None), 0x05);
}

#[test]
fn the_dithered_store_of_a_few_values() {
    let p = bayer2();
    let t = |x, y| Some(Threshold::at(&p, x, y));
    // 2s² = 8, thresholds (2m + 1)/8. v = 100 on 5 bits: 100·31·8 = 24800;
    // m = 0: (24800 + 255)/2040 = 12.3 → 12; m = 2 (x 1): (24800 + 1275)/2040
    // = 12.8 → 12; m = 3 (y 1): (24800 + 1785)/2040 = 13.03 → 13; m = 1: 12.5 → 12.
    let levels = [t(0, 0), t(1, 0), t(0, 1), t(1, 1)].map(|t| store(100, 5, t));
    assert_eq!(levels, [12, 12, 13, 12]);
    // v = 128 on 6 bits: 128·63·8 = 64512; m = 0: 64767/2040 = 31.7 → 31;
    // m = 2: 65787/2040 = 32.2 → 32; m = 3: 66297/2040 = 32.5 → 32; m = 1: 65277/2040 = 31.998 → 31.
    let levels = [t(0, 0), t(1, 0), t(0, 1), t(1, 1)].map(|t| store(128, 6, t));
    assert_eq!(levels, [31, 32, 32, 31]);
    // 255 on 5 bits: (63240 + 1785)/2040 = 31.9 → 31 (the top level); 0 → 255/2040 → 0.
    assert_eq!((store(255, 5, t(0, 1)), store(0, 5, t(0, 1))), (31, 0));
    // Without dither: 100 >> 3 = 12; 8 bits keep v.
    assert_eq!((store(100, 5, None), store(100, 8, t(0, 1))), (12, 100));
}

#[test]
fn a_blended_pass_is_dithered_after_the_blend() {
    // Red 200 at alpha 128, SRCALPHA/INVSRCALPHA over black: rdiv(200·128 +
    // 0·127, 255) = 25600/255 = 100.4 → 100, then the dithered store of 100
    // on 5 bits: 12, 12 / 13, 12 (above). e(12) = rdiv(3060, 31) = 98.7 → 99,
    // e(13) = rdiv(3315, 31) = 106.9 → 107.
    let render = RenderState {
        alpha_blend_enable: true,
        src_blend: Blend::SrcAlpha,
        dest_blend: Blend::InvSrcAlpha,
        dither_enable: true,
        ..RenderState::default()
    };
    let setup = tfactor_setup(0x80c8_0000, render);
    let px = samples(4);
    let passes = [exact(&setup, &px)];
    let p = bayer2();
    let frame = Frame::new(&passes, [0.0; 4], TargetFormat::R5G6B5).with_dither(Some(&p), 2);
    let red: Vec<u8> = (0..4)
        .map(|i| bytes(frame.walk_pixel(i).unwrap().value)[0])
        .collect();
    assert_eq!(red, [99, 99, 107, 99]);
    let step = frame.walk_pixel(2).unwrap().steps[0].clone().expect("covers");
    assert_eq!(step.dithered.map(bytes), Some([107, 0, 0, 255]));
    // No pattern: rdiv(100·31, 255) = 12 everywhere → 99.
    let plain = Frame::new(&passes, [0.0; 4], TargetFormat::R5G6B5);
    assert!((0..4).all(|i| bytes(plain.walk_pixel(i).unwrap().value)[0] == 99));
}

#[test]
fn blend_factor_and_srcalphasat() {
    // BLENDFACTOR 0x40804020 = (r 128, g 64, b 32, a 64); source (255, 128,
    // 0, 255), destination (204, 102, 51, 255), ADD:
    // r rdiv(255·128 + 204·127, 255) = 58548/255 = 229.6 → 230;
    // g rdiv(128·64 + 102·191, 255) = 27674/255 = 108.5 → 109;
    // b rdiv(0·32 + 51·223, 255) = 11373/255 = 44.6 → 45;
    // a rdiv(255·64 + 255·191, 255) = 255.
    let render = RenderState {
        alpha_blend_enable: true,
        src_blend: Blend::BlendFactor,
        dest_blend: Blend::InvBlendFactor,
        blend_factor: 0x4080_4020,
        ..RenderState::default()
    };
    assert_eq!(
        blend([255, 128, 0, 255], [204, 102, 51, 255], &render),
        [230, 109, 45, 255]
    );
    // The same through a frame: A8R8G8B8 cleared to (0.8, 0.4, 0.2, 1) holds
    // levels (204, 102, 51, 255).
    let setup = tfactor_setup(0xffff_8000, render);
    let px = samples(1);
    let passes = [exact(&setup, &px)];
    let frame = Frame::new(&passes, [0.8, 0.4, 0.2, 1.0], TargetFormat::A8R8G8B8);
    assert_eq!(bytes(frame.walk_pixel(0).unwrap().value), [230, 109, 45, 255]);
    // SRCALPHASAT over destination alpha 200: f = min(180, 255 − 200) = 55 on
    // rgb, 255 on alpha; DESTBLEND ZERO: rdiv(100·55, 255) = 21.6 → 22;
    // rdiv(50·55, 255) = 10.8 → 11; rdiv(250·55, 255) = 53.9 → 54; alpha 180.
    let sat = RenderState {
        alpha_blend_enable: true,
        src_blend: Blend::SrcAlphaSat,
        dest_blend: Blend::Zero,
        ..RenderState::default()
    };
    assert_eq!(
        blend([100, 50, 250, 180], [0, 0, 0, 200], &sat),
        [22, 11, 54, 180]
    );
    // REVSUBTRACT ONE/ONE: d − s clamped at 0; MIN ignores the factors.
    let rev = RenderState {
        alpha_blend_enable: true,
        src_blend: Blend::One,
        dest_blend: Blend::One,
        blend_op: BlendOp::RevSubtract,
        ..RenderState::default()
    };
    assert_eq!(blend([100, 50, 0, 0], [60, 80, 0, 0], &rev), [0, 30, 0, 0]);
    let min = RenderState {
        blend_op: BlendOp::Min,
        ..rev
    };
    assert_eq!(blend([100, 50, 0, 0], [60, 80, 0, 0], &min), [60, 50, 0, 0]);
}

#[test]
fn the_write_mask_and_discards_keep_levels() {
    // COLORWRITEENABLE R|B: source (10, 20, 30, 40) over (204, 102, 51, 255)
    // writes red and blue only.
    let masked = RenderState {
        color_write_enable: 0x5,
        ..RenderState::default()
    };
    let setup = tfactor_setup(0x280a_141e, masked);
    let px = samples(1);
    let passes = [exact(&setup, &px)];
    let frame = Frame::new(&passes, [0.8, 0.4, 0.2, 1.0], TargetFormat::A8R8G8B8);
    assert_eq!(bytes(frame.walk_pixel(0).unwrap().value), [10, 102, 30, 255]);
    // An alpha test that fails keeps every level.
    let never = RenderState {
        alpha_test_enable: true,
        alpha_func: CompareFunc::Never,
        ..RenderState::default()
    };
    let setup = tfactor_setup(0x280a_141e, never);
    let passes = [exact(&setup, &px)];
    let frame = Frame::new(&passes, [0.8, 0.4, 0.2, 1.0], TargetFormat::A8R8G8B8);
    let walk = frame.walk_pixel(0).unwrap();
    assert_eq!(bytes(walk.value), [204, 102, 51, 255]);
    assert!(walk.steps[0].as_ref().is_some_and(|s| s.result.discarded));
    // The clear of an R5G6B5 target is its levels: 0.5·31 = 15.5 → 16,
    // 0.5·63 = 31.5 → 32; e(16) = rdiv(4080, 31) = 131.6 → 132, e(32) = rdiv(8160, 63) = 129.5 → 130.
    let empty = vec![None];
    let none = [exact(&setup, &empty)];
    let frame = Frame::new(&none, [0.5, 0.5, 0.5, 0.0], TargetFormat::R5G6B5);
    assert_eq!(bytes(frame.walk_pixel(0).unwrap().value), [132, 130, 132, 255]);
}
