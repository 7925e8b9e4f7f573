//! The exact tier's texturing (docs/tiers.md, "exact", "Coordinates",
//! "Filtering", "Cube maps") against positions and texels worked out by
//! hand: addressing tables, POINT and LINEAR at 8 and 4 weight bits, the
//! bump offset and luminance in fixed point, the cube face position, the
//! colour key on integers and the refusals.

use texstage_model::legacy::ColorKeyRange;
use texstage_model::{ArgSource as Src, TextureImage, TextureOp as Op, MAX_STAGES};

use super::{a, op12, select, Fixture};
use crate::evaluate::{evaluate_stages_with, StageTexture};
use crate::exact::arith::I4;
use crate::exact::cube::{face_position, sample_cube};
use crate::exact::sample::{address, bump_offset, filtered, luminance_factor, matrix_entry, position, Level};
use crate::exact::{ExactArith, ExactParams};
use crate::texture::{Address, Filter, MipFilter, SamplerState};
use crate::{PixelResult, ReferenceError};

/// 2×2, row-major: (0,0), (1,0), (0,1), (1,1).
fn two_by_two() -> TextureImage {
    let texels: [[u8; 4]; 4] = [
        [0, 100, 200, 255],
        [255, 0, 100, 255],
        [40, 80, 120, 0],
        [200, 200, 0, 0],
    ];
    TextureImage {
        width: 2,
        height: 2,
        rgba8: texels.concat(),
        rgba16f: Vec::new(),
    }
}

const CLAMP: (Address, Address) = (Address::Clamp, Address::Clamp);

fn at(image: &TextureImage, modes: (Address, Address), filter: Filter, u: f32, v: f32, wb: u32) -> I4 {
    let (xs, ys) = (position(u, image.width), position(v, image.height));
    filtered(&Level::whole(image), modes, filter, xs, ys, wb)
}

#[test]
fn positions_are_floor_of_u_times_256_w() {
    // 0.3·512 = 153.6 → 153; 0.7·512 = 358.4 → 358; −0.1·512 = −51.2 → −52.
    assert_eq!(position(0.3, 2), 153);
    assert_eq!(position(0.7, 2), 358);
    assert_eq!(position(-0.1, 2), -52);
    // Held to ±2³⁰; NaN reads as 0.
    assert_eq!(position(1e30, 2048), 1 << 30);
    assert_eq!(position(f32::NEG_INFINITY, 4), -(1 << 30));
    assert_eq!(position(f32::NAN, 4), 0);
}

#[test]
fn point_takes_the_texel_of_xs_and_ys_shifted() {
    let img = two_by_two();
    // Xs = 153 >> 8 = 0, Ys = 358 >> 8 = 1: texel (0, 1).
    assert_eq!(at(&img, CLAMP, Filter::Point, 0.3, 0.7, 8), [40, 80, 120, 0]);
    // u = −0.1 → Xs = −52 >> 8 = −1: WRAP gives texel 1, CLAMP texel 0.
    let wrap = (Address::Wrap, Address::Wrap);
    assert_eq!(at(&img, wrap, Filter::Point, -0.1, 0.2, 8), [255, 0, 100, 255]);
    assert_eq!(at(&img, CLAMP, Filter::Point, -0.1, 0.2, 8), [0, 100, 200, 255]);
}

#[test]
fn linear_weights_at_8_and_4_bits() {
    let img = two_by_two();
    // Centre: X = Y = 256 − 128 = 128, wx = wy = 128: each weight 128·128 =
    // 16384 of 65536. r: (0 + 255 + 40 + 200)·16384 + 32768 >> 16 = 124.25 → 124;
    // g: 380/4 = 95; b: 420/4 = 105; a: 510/4 = 127.5 → 128 (ties up).
    assert_eq!(at(&img, CLAMP, Filter::Linear, 0.5, 0.5, 8), [124, 95, 105, 128]);
    // u = 0.3: X = 153 − 128 = 25, x0 = 0, wx = 25; v = 0.5: wy = 128.
    // wb = 8: weights T00 231·128 = 29568, T10 25·128 = 3200, T01 29568, T11 3200.
    // r: 255·3200 + 40·29568 + 200·3200 = 2638720; + 32768 >> 16 = 40.76 → 40.
    // g: 100·29568 + 80·29568 + 200·3200 = 5962240; + 32768 >> 16 = 91.48 → 91.
    let eight = at(&img, CLAMP, Filter::Linear, 0.3, 0.5, 8);
    assert_eq!((eight[0], eight[1]), (40, 91));
    // wb = 4: wx = 25 >> 4 = 1, wy = 128 >> 4 = 8, F = 16: weights T00 15·8 =
    // 120, T10 1·8 = 8, T01 120, T11 8. r: 255·8 + 40·120 + 200·8 = 8440;
    // + 128 >> 8 = 33.5 → 33. g: 100·120 + 80·120 + 200·8 = 23200; + 128 >> 8 = 91.1 → 91.
    let four = at(&img, CLAMP, Filter::Linear, 0.3, 0.5, 4);
    assert_eq!((four[0], four[1]), (33, 91));
    // WRAP at u = 0, v = 0.25: X = −128 → x0 = −1 (texel 1), wx = 128; Y = 0,
    // wy = 0: r = (0·128·256 + 255·128·256 + 32768) >> 16 = 128.
    let wrap = at(&img, (Address::Wrap, Address::Wrap), Filter::Linear, 0.0, 0.25, 8);
    assert_eq!(wrap[0], 128);
}

#[test]
fn address_modes_on_integer_indices() {
    // n = 4, i = −5..=8.
    let table = |mode| {
        (-5..=8)
            .map(|i| address(mode, i, 4).unwrap_or(-9))
            .collect::<Vec<_>>()
    };
    // WRAP: i mod 4 (floor mod).
    assert_eq!(table(Address::Wrap), [3, 0, 1, 2, 3, 0, 1, 2, 3, 0, 1, 2, 3, 0]);
    // MIRROR: j = i mod 8, j < 4 ? j : 7 − j.
    assert_eq!(table(Address::Mirror), [3, 3, 2, 1, 0, 0, 1, 2, 3, 3, 2, 1, 0, 0]);
    // MIRRORONCE: i < 0 ? −1 − i : i, clamped to 0..3.
    assert_eq!(
        table(Address::MirrorOnce),
        [3, 3, 2, 1, 0, 0, 1, 2, 3, 3, 3, 3, 3, 3]
    );
    assert_eq!(table(Address::Clamp), [0, 0, 0, 0, 0, 0, 1, 2, 3, 3, 3, 3, 3, 3]);
    let border = [9, 8, 7, 6];
    let b: Vec<_> = (-1..=4).map(|i| address(Address::Border(border), i, 4)).collect();
    assert_eq!(b, [Err(border), Ok(0), Ok(1), Ok(2), Ok(3), Err(border)]);
    // A BORDER tap outside on either axis reads the border's bytes.
    let img = two_by_two();
    let modes = (Address::Wrap, Address::Border(border));
    assert_eq!(at(&img, modes, Filter::Point, 0.25, 1.25, 8), [9, 8, 7, 6]);
    assert_eq!(at(&img, modes, Filter::Point, 1.25, 0.25, 8), [0, 100, 200, 255]);
}

#[test]
fn bump_offsets_in_fixed_point() {
    // eb = 8: M00 = 0.5 → 0.5·256 + 0.5 → 128; M01 = −0.25 → −64 + 0.5 =
    // −63.5 → −64; M10 = 0.125 → 32; M11 = 1 → 256.
    assert_eq!(
        [0.5, -0.25, 0.125, 1.0].map(|m| matrix_entry(m, 8)),
        [128, -64, 32, 256]
    );
    // Held to ±2^(eb+1): 3·256 = 768 → 512.
    assert_eq!(matrix_entry(3.0, 8), 512);
    // du = 100, dv = −50 on a 4×8 level: ou = (128·100 + 32·(−50))·4 = 44800,
    // rdiv(44800, 255) = 175.7 → 176; ov = (−64·100 + 256·(−50))·8 = −153600,
    // rdiv = −602.35 → −602.
    assert_eq!(
        bump_offset(100, -50, [0.5, -0.25, 0.125, 1.0], 4, 8, 8),
        [176, -602]
    );
    // M00 = 0.3: eb = 8 → 76.8 + 0.5 → 77: (77·100 + 32·(−50))·4 = 24400 → 95.7 → 96;
    // eb = 4 → 4.8 + 0.5 → 5, M10 → 2: (5·100 + 2·(−50))·4·2⁴ = 25600 → 100.4 → 100.
    let m = [0.3, 0.0, 0.125, 0.0];
    assert_eq!(bump_offset(100, -50, m, 4, 8, 8)[0], 96);
    assert_eq!(bump_offset(100, -50, m, 4, 8, 4)[0], 100);
}

#[test]
fn luminance_factor_in_fixed_point() {
    // LSq = 0.5·256 + 0.5 → 128; LOq = 0.25·255 + 0.5 = 64.25 → 64;
    // k = fdiv(200·128 + 128, 256) + 64 = 100 + 64 = 164.
    assert_eq!(luminance_factor(200, 0.5, 0.25, 8), 164);
    // LSCALE 20 → 5120 is held to 2^11 = 2048: fdiv(255·2048 + 128, 256) = 2040 → 255.
    assert_eq!(luminance_factor(255, 20.0, 0.0, 8), 255);
    // LOFFSET −1 → −254.5 → −255: 100 − 255 → 0.
    assert_eq!(luminance_factor(200, 0.5, -1.0, 8), 0);
}

/// Stage 0 BUMPENVMAPLUMINANCE over a 1×1 float-stored bump texel, stage 1
/// SELECTARG1(TEXTURE) of a 4×1 POINT texture with red 10, 20, 30, 40.
fn bump_fixture(du: f32, lscale: f32, loffset: f32) -> Fixture {
    let mut f = Fixture::new();
    f.textures = std::array::from_fn(|_| None);
    f.textures[0] = Some(TextureImage::from_f32(1, 1, &[[du, 0.0, 200.0 / 255.0, 1.0]]));
    let strip: [[u8; 4]; 4] = [[10, 0, 0, 0], [20, 0, 0, 0], [30, 0, 0, 0], [40, 0, 0, 0]];
    f.textures[1] = Some(TextureImage {
        width: 4,
        height: 1,
        rgba8: strip.concat(),
        rgba16f: Vec::new(),
    });
    f.setup.stages[0].color = op12(Op::BumpEnvMapLuminance, a(Src::Texture), a(Src::Current));
    f.setup.stages[0].bump_env_mat = [1.0, 0.0, 0.0, 1.0];
    f.setup.stages[0].bump_env_lscale = lscale;
    f.setup.stages[0].bump_env_loffset = loffset;
    f.stage(1, select(Src::Texture), select(Src::Texture));
    // Stage 1 at Xs = floor(0.24853515625·1024) = 254.
    f.inputs.texcoords[1] = [254.5 / 1024.0, 0.5, 0.0, 1.0];
    f
}

fn run(f: &Fixture) -> Result<PixelResult, ReferenceError> {
    let stages: [Option<StageTexture<'_>>; MAX_STAGES] = std::array::from_fn(|n| {
        f.textures[n].as_ref().map(|image| StageTexture {
            levels: std::slice::from_ref(image),
            cube: false,
            sampler: f.samplers[n],
        })
    });
    evaluate_stages_with::<ExactArith>(&f.setup, &stages, &f.inputs, None, &ExactParams::default())
}

#[test]
fn a_bump_stage_offsets_the_next_stage_in_256ths_and_scales_it() {
    // du = f16(0.5) → q = 127.5 + 0.5 → 128; ou = 256·128·4 = 131072,
    // rdiv(131072, 255) = 514.5 → 514: Xs = 254 + 514 = 768 → texel 3 (the
    // float tiers' 0.5 of the width is 512: 766, texel 2).
    // Luminance L = 200, LSCALE 0.5, LOFFSET 0.25: k = 164 (above); texel 3
    // = (40, 0, 0, 0): m(40, 164) = 6560/255 = 25.7 → 26.
    let r = run(&bump_fixture(0.5, 0.5, 0.25)).expect("evaluates");
    assert_eq!(r.trace.stages[1].texture, [26.0 / 255.0, 0.0, 0.0, 0.0]);
    // LOFFSET 1 (→ 255) and LSCALE 0: k = 255, the texel unscaled.
    let r = run(&bump_fixture(0.5, 0.0, 1.0)).expect("evaluates");
    assert_eq!(r.color[0], 40.0 / 255.0);
}

#[test]
fn cube_faces_and_positions() {
    // +X centre: sc = tc = −0, ma = 1: E = 0, P = 2¹⁴, MA = 16384, S = 0,
    // A = 16384·4: Xs = 4·128 = 512 = 128·W.
    assert_eq!(face_position([1.0, 0.0, 0.0], 4), (0, 512, 512));
    // (2, 1, −0.5): +X, sc = −rz = 0.5, tc = −ry = −1, ma = 2: E = 1, P = 2¹³,
    // MA = 16384, S = 4096, T = −8192; A = 20480·4 = 81920 → Xs = 5·128 = 640
    // (s = 0.625); A = 8192·4 → Ys = 2·128 = 256 (t = 0.25).
    assert_eq!(face_position([2.0, 1.0, -0.5], 4), (0, 640, 256));
    // (−3, 1, 1): −X, sc = rz = 1, tc = −ry = −1, ma = 3: E = 1, P = 8192,
    // MA = 24576, S = 8192, T = −8192. A = 32768·2 = 65536: Xs = 2·128 +
    // (16384·128)/24576 = 256 + 85 = 341; A = 16384·2 = 32768: Ys = 128 +
    // (8192·128)/24576 = 128 + 42 = 170.
    assert_eq!(face_position([-3.0, 1.0, 1.0], 2), (1, 341, 170));
    // ma = 0 and NaN: +X at its centre.
    assert_eq!(face_position([0.0, 0.0, 0.0], 4), (0, 512, 512));
    assert_eq!(face_position([f32::NAN, 0.0, 0.0], 4), (0, 512, 512));
    // An x = y tie picks x: (1, 1, 0.5) is +X, sc = −0.5, tc = −1:
    // Xs = (8192·4 / 16384)·128 = 256, Ys = 0. (−1, 1, 0) is −X, sc = 0: Xs = 512.
    assert_eq!(face_position([1.0, 1.0, 0.5], 4), (0, 256, 0));
    assert_eq!(face_position([-1.0, 1.0, 0.0], 4), (1, 512, 0));
    // A y = z tie picks y: (0.5, −1, 1) is −Y, sc = rx = 0.5, tc = −rz = −1:
    // Xs = (24576·4 / 16384)·128 = 768, Ys = 0.
    assert_eq!(face_position([0.5, -1.0, 1.0], 4), (3, 768, 0));
}

#[test]
fn cube_faces_are_filtered_clamped_inside_the_face() {
    // 2×2 faces stacked; face f, texel i holds red 40·f + i.
    let mut rgba8 = Vec::new();
    for f in 0..6u8 {
        for i in 0..4u8 {
            rgba8.extend([40 * f + i, 0, 0, 255]);
        }
    }
    let cube = [TextureImage {
        width: 2,
        height: 12,
        rgba8,
        rgba16f: Vec::new(),
    }];
    let p = ExactParams::default();
    let point = SamplerState::default();
    let linear = SamplerState {
        mag_filter: Filter::Linear,
        min_filter: Filter::Linear,
        ..SamplerState::default()
    };
    // −Z (face 5), sc = −rx = −0.5, tc = −0.5: Xs = Ys = 128 → texel 0 = 200.
    assert_eq!(sample_cube(&cube, &point, [0.5, 0.5, -1.0], &p)[0], 200);
    // +X centre, LINEAR: the four texels 0..3 at 1/4 each: 1.5 → 2 (ties up).
    assert_eq!(sample_cube(&cube, &linear, [1.0, 0.0, 0.0], &p)[0], 2);
    // (1, −1, −1): +X with sc = tc = 1: Xs = Ys = 512, X = 384, x0 = 1 and
    // x0 + 1 = 2 clamped to 1 (no seam): all four taps texel 3.
    assert_eq!(sample_cube(&cube, &linear, [1.0, -1.0, -1.0], &p)[0], 3);
}

#[test]
fn the_colour_key_tests_the_integer_texel() {
    // low = ceil(255·99.5/255) = 100, high = ceil(255·100.5/255) = 101: only 100 is keyed.
    let range = ColorKeyRange {
        low: [99.5 / 255.0, -1.0, -1.0, -1.0],
        high: [100.5 / 255.0, 2.0, 2.0, 2.0],
    };
    let keyed = |red: u8| {
        let mut f = Fixture::new();
        f.textures[0] = Some(TextureImage::solid(1, 1, [red, 0, 0, 255]));
        f.setup.color_key_test = Some(range);
        f.stage(0, select(Src::Texture), select(Src::Texture));
        run(&f).expect("evaluates").discarded
    };
    assert!(keyed(100));
    assert!(!keyed(99) && !keyed(101));
}

#[test]
fn the_tier_refuses_what_it_does_not_model() {
    let refusal = |f: &Fixture, levels: &[TextureImage], sampler: SamplerState| {
        let mut stages: [Option<StageTexture<'_>>; MAX_STAGES] = [None; MAX_STAGES];
        stages[0] = Some(StageTexture {
            levels,
            cube: false,
            sampler,
        });
        match evaluate_stages_with::<ExactArith>(&f.setup, &stages, &f.inputs, None, &ExactParams::default())
        {
            Err(e @ ReferenceError::NotModelledByExactTier { stage: Some(0), .. }) => e.to_string(),
            other => panic!("not refused: {other:?}"),
        }
    };
    let mut f = Fixture::new();
    f.stage(0, select(Src::Texture), select(Src::Texture));
    let one = [TextureImage::solid(2, 2, [1, 2, 3, 4])];
    let two = [one[0].clone(), TextureImage::solid(1, 1, [1, 2, 3, 4])];
    let mips = SamplerState {
        mip_filter: MipFilter::Point,
        ..SamplerState::default()
    };
    assert!(refusal(&f, &two, mips).contains("mipmapping"));
    // A one-level chain under a MIPFILTER is refused too, as the shader
    // key refuses it (it sees the sampler state, not the level count).
    assert!(refusal(&f, &one, mips).contains("mipmapping"));
    // MIPFILTER NONE reads level 0: accepted.
    let mut accepted: [Option<StageTexture<'_>>; MAX_STAGES] = [None; MAX_STAGES];
    accepted[0] = Some(StageTexture {
        levels: &one,
        cube: false,
        sampler: SamplerState::default(),
    });
    assert!(evaluate_stages_with::<ExactArith>(
        &f.setup,
        &accepted,
        &f.inputs,
        None,
        &ExactParams::default()
    )
    .is_ok());
    let mixed = SamplerState {
        min_filter: Filter::Linear,
        ..SamplerState::default()
    };
    let message = refusal(&f, &one, mixed);
    assert!(
        message.contains("MIN and MAG") && message.ends_with("use --tier quantized"),
        "{message}"
    );
    let wide = [TextureImage::solid(2049, 1, [0; 4])];
    assert!(refusal(&f, &wide, SamplerState::default()).contains("2048"));
    f.setup.stages[0].transform.flags = 2 | texstage_model::stage::D3DTTFF_PROJECTED;
    assert!(refusal(&f, &one, SamplerState::default()).contains("PROJECTED"));
}
