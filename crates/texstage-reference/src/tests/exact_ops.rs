//! The exact tier's numbers and op table (docs/tiers.md, "exact",
//! "Numbers", "The ops", "After the cascade") against values worked out by
//! hand from the doc's formulas; each expected integer has its arithmetic
//! beside it.

use texstage_model::post_cascade::{CompareFunc, FogMode};
use texstage_model::profile::{find, ClampPoint, CombinerPrecision};
use texstage_model::{ArgSource as Src, RenderState, TextureOp as Op};

use super::{a, op12, select, Fixture};
use crate::evaluate::{evaluate_stages_with, StageTexture};
use crate::exact::arith::{apply_op, fdiv, m, post_cascade, q, rdiv, I4};
use crate::exact::{ExactArith, ExactParams};
use crate::{CombinerArith, OpContext, PixelResult};

fn card(name: &str) -> ExactParams {
    ExactParams::of_profile(&find(name).expect("shipped profile"))
}

const A0: I4 = [64, 128, 255, 0];
const A1: I4 = [200, 100, 50, 128];
const A2: I4 = [100, 200, 30, 64];

/// `op` on (A0, A1, A2) with DIFFUSE alpha 51, TEXTURE alpha 102, TFACTOR
/// alpha 153 and CURRENT alpha 204, at `p`.
fn op_at(op: Op, args: [I4; 3], p: ExactParams) -> I4 {
    let ctx = OpContext {
        diffuse: [0, 0, 0, 51],
        texture: [0, 0, 0, 102],
        tfactor: [0, 0, 0, 153],
        current: [0, 0, 0, 204],
        dest: [7, 7, 7, 7],
        precision: p,
    };
    apply_op(op, args, &ctx)
}

fn tnt2(op: Op) -> I4 {
    op_at(op, [A0, A1, A2], card("riva_tnt2"))
}

#[test]
fn fdiv_and_rdiv_floor_and_round_negatives() {
    assert_eq!(fdiv(7, 2), 3);
    // −7/2 = −3.5 floors to −4: −((7 + 1) / 2).
    assert_eq!(fdiv(-7, 2), -4);
    // −6/2 is exact: −((6 + 1) / 2) = −3.
    assert_eq!(fdiv(-6, 2), -3);
    // −1/255 floors to −1: −((1 + 254) / 255).
    assert_eq!(fdiv(-1, 255), -1);
    assert_eq!(fdiv(0, 5), 0);
    // Ties go up: 2.5 → fdiv(6, 2) = 3; −2.5 → fdiv(−4, 2) = −2; −3.5 → fdiv(−6, 2) = −3.
    assert_eq!(rdiv(5, 2), 3);
    assert_eq!(rdiv(-5, 2), -2);
    assert_eq!(rdiv(-7, 2), -3);
    // −128/255 = −0.502 → −1 (fdiv(−1, 255)); −127/255 = −0.498 → 0 (fdiv(0, 255)).
    assert_eq!(rdiv(-128, 255), -1);
    assert_eq!(rdiv(-127, 255), 0);
}

#[test]
fn m_is_the_product_to_nearest() {
    // 255·255 = 65025: (65025 + 127)/255 = 255.5 → 255.
    assert_eq!(m(255, 255), 255);
    // 128·128 = 16384 = 64.25 steps: (16384 + 127)/255 = 64.7 → 64.
    assert_eq!(m(128, 128), 64);
    // −16384 → fdiv(−16257, 255) = −((16257 + 254)/255) = −64.
    assert_eq!(m(-128, 128), -64);
    // 20000/255 = 78.43 → 78.
    assert_eq!(m(100, 200), 78);
    // −65025 → fdiv(−64898, 255) = −(65152/255) = −255.
    assert_eq!(m(-255, 255), -255);
    assert_eq!(m(0, -200), 0);
}

#[test]
fn q_rounds_half_up_clamps_and_zeroes_nan() {
    // 0.5·255 = 127.5, + 0.5 = 128.
    assert_eq!(q(0.5, 255.0, 0, 255), 128);
    // 0.25·255 = 63.75, + 0.5 = 64.25 → 64.
    assert_eq!(q(0.25, 255.0, 0, 255), 64);
    // −63.75 + 0.5 = −63.25 → floor −64 (nearest).
    assert_eq!(q(-0.25, 255.0, -255, 255), -64);
    // 2·255 + 0.5 = 510.5 → 510, clamped to 255; below lo to lo.
    assert_eq!(q(2.0, 255.0, 0, 255), 255);
    assert_eq!(q(-0.25, 255.0, 0, 255), 0);
    assert_eq!(q(f32::NAN, 255.0, -255, 255), 0);
    assert_eq!(q(f32::INFINITY, 255.0, 0, 255), 255);
    assert_eq!(q(f32::NEG_INFINITY, 255.0, -255, 255), -255);
}

#[test]
fn params_follow_the_profiles_with_the_holds() {
    let tnt = card("riva_tnt2");
    assert_eq!((tnt.lo, tnt.hi, tnt.per_stage), (0, 255, true));
    assert_eq!((tnt.weight_bits, tnt.bump_bits), (8, 8));
    let gf = card("geforce256");
    assert_eq!((gf.lo, gf.hi), (-255, 255));
    let radeon = card("radeon8500");
    assert_eq!((radeon.lo, radeon.hi), (-2040, 2040));
    // The reference's 32-bit float combiner runs as [0, 255] per stage;
    // its 32 weight and matrix bits are held to 8.
    assert_eq!(card("reference"), ExactParams::default());
    // The GeForce3's float EMBM matrix (32 bits) runs at 8.
    assert_eq!(card("geforce3").bump_bits, 8);
    let final_clamp = CombinerPrecision {
        bits: 9,
        range_min: -1,
        range_max: 1,
        clamp: ClampPoint::Final,
    };
    let p = ExactParams::of(&final_clamp, 0, 12);
    assert_eq!((p.per_stage, p.weight_bits, p.bump_bits), (false, 1, 8));
    assert_eq!((p.clamp(5000), p.clamp(-5000), p.clamp(300)), (4080, -4080, 300));
}

#[test]
fn products_and_sums_on_an_unsigned_card() {
    // MODULATE: m(200,100) = 20127/255 → 78; m(100,200) → 78;
    // m(50,30) = 1627/255 → 6; m(128,64) = 8319/255 → 32.
    assert_eq!(tnt2(Op::Modulate), [78, 78, 6, 32]);
    assert_eq!(tnt2(Op::Modulate2x), [156, 156, 12, 64]);
    // 4·78 = 312 clamps to 255 on [0, 255].
    assert_eq!(tnt2(Op::Modulate4x), [255, 255, 24, 128]);
    // 200 + 100 = 300 → 255; 50 + 30 = 80; 128 + 64 = 192.
    assert_eq!(tnt2(Op::Add), [255, 255, 80, 192]);
    // a1 + a2 − 128: 172, 172, −48 → 0, 64.
    assert_eq!(tnt2(Op::AddSigned), [172, 172, 0, 64]);
    // 2·(a1 + a2 − 128): 344 → 255, 344 → 255, −96 → 0, 128.
    assert_eq!(tnt2(Op::AddSigned2x), [255, 255, 0, 128]);
    // a1 − a2: 100, −100 → 0, 20, 64.
    assert_eq!(tnt2(Op::Subtract), [100, 0, 20, 64]);
    assert_eq!(tnt2(Op::SelectArg1), A1);
    assert_eq!(tnt2(Op::SelectArg2), A2);
    assert_eq!(tnt2(Op::PreModulate), A1);
    assert_eq!(tnt2(Op::Disable), [7; 4], "the destination passes through");
}

#[test]
fn a_signed_card_keeps_negative_results() {
    let gf = |op| op_at(op, [A0, A1, A2], card("geforce256"));
    assert_eq!(gf(Op::AddSigned), [172, 172, -48, 64]);
    // 2·(−48) = −96.
    assert_eq!(gf(Op::AddSigned2x), [255, 255, -96, 128]);
    assert_eq!(gf(Op::Subtract), [100, -100, 20, 64]);
    // The Radeon 8500 keeps 4·78 = 312 (its range is ±2040).
    let radeon = op_at(Op::Modulate4x, [A0, A1, A2], card("radeon8500"));
    assert_eq!(radeon, [312, 312, 24, 128]);
    // Products of negative values round to nearest: m(−100, 200) =
    // fdiv(−20000 + 127, 255) = −((19873 + 254)/255) = −78.
    let neg = op_at(
        Op::Modulate,
        [A0, [-100, 0, 0, 0], [200, 0, 0, 0]],
        card("geforce256"),
    );
    assert_eq!(neg, [-78, 0, 0, 0]);
}

#[test]
fn the_blend_and_modulate_add_families() {
    // ADDSMOOTH a1 + m(a2, 255 − a1): m(100,55) = 5627/255 → 22 → 222;
    // m(200,155) = 31127/255 → 122 → 222; m(30,205) = 6277/255 → 24 → 74;
    // m(64,127) = 8255/255 → 32 → 160.
    assert_eq!(tnt2(Op::AddSmooth), [222, 222, 74, 160]);
    // BLENDDIFFUSEALPHA, α = 51: rdiv(a1·51 + a2·204, 255):
    // (10200 + 20400)/255 = 120; (5100 + 40800)/255 = 180;
    // (2550 + 6120)/255 = 34; (6528 + 13056 = 19584)/255 = 76.8 → 77.
    assert_eq!(tnt2(Op::BlendDiffuseAlpha), [120, 180, 34, 77]);
    // BLENDCURRENTALPHA, α = 204 (CURRENT's, the doc's α): rdiv(a1·204 + a2·51, 255):
    // (40800 + 5100)/255 = 180; (20400 + 10200)/255 = 120;
    // (10200 + 1530)/255 = 46; (26112 + 3264 = 29376)/255 = 115.2 → 115.
    assert_eq!(tnt2(Op::BlendCurrentAlpha), [180, 120, 46, 115]);
    // BLENDTEXTUREALPHAPM, texture α = 102: a1 + m(a2, 153):
    // m(100,153) = 60 → 260 → 255; m(200,153) = 120 → 220;
    // m(30,153) = 18 → 68; m(64,153) = 9792/255 = 38.4 → 38 → 166.
    assert_eq!(tnt2(Op::BlendTextureAlphaPm), [255, 220, 68, 166]);
    // MODULATEALPHA_ADDCOLOR a1 + m(a1.a = 128, a2): m(128,100) = 50.2 → 50 → 250;
    // m(128,200) = 100.4 → 100 → 200; m(128,30) = 15.06 → 15 → 65; m(128,64) = 32 → 160.
    assert_eq!(tnt2(Op::ModulateAlphaAddColor), [250, 200, 65, 160]);
    // MODULATECOLOR_ADDALPHA m(a1, a2) + 128: 78 + 128, 78 + 128, 6 + 128, 32 + 128.
    assert_eq!(tnt2(Op::ModulateColorAddAlpha), [206, 206, 134, 160]);
    // MODULATEINVALPHA_ADDCOLOR a1 + m(127, a2): m(127,100) = 49.8 → 50 → 250;
    // m(127,200) = 99.6 → 100 → 200; m(127,30) = 14.9 → 15 → 65; m(127,64) = 31.9 → 32 → 160.
    assert_eq!(tnt2(Op::ModulateInvAlphaAddColor), [250, 200, 65, 160]);
    // MODULATEINVCOLOR_ADDALPHA m(255 − a1, a2) + 128: m(55,100) = 21.6 → 22 → 150;
    // m(155,200) = 121.6 → 122 → 250; m(205,30) = 24.1 → 24 → 152; m(127,64) = 32 → 160.
    assert_eq!(tnt2(Op::ModulateInvColorAddAlpha), [150, 250, 152, 160]);
    // MULTIPLYADD a0 + m(a1, a2): 64 + 78, 128 + 78, 255 + 6 → 255, 0 + 32.
    assert_eq!(tnt2(Op::MultiplyAdd), [142, 206, 255, 32]);
    // LERP rdiv(a0·a1 + (255 − a0)·a2, 255): (12800 + 19100)/255 = 125.1 → 125;
    // (12800 + 25400)/255 = 149.8 → 150; 12750/255 = 50; 255·64/255 = 64.
    assert_eq!(tnt2(Op::Lerp), [125, 150, 50, 64]);
}

#[test]
fn dot3_expands_clamped_inputs_and_writes_all_four_lanes() {
    // (2·200 − 255)(2·100 − 255) + (2·100 − 255)(2·200 − 255) + (100 − 255)(60 − 255)
    // = 145·(−55)·2 + (−155)(−195) = −15950 + 30225 = 14275; /255 = 55.98 → 56.
    assert_eq!(tnt2(Op::DotProduct3), [56; 4]);
    // Opposed vectors: 255·(−255) + (−255)·255 + 1·1 = −130049; /255 = −509.996
    // → −510: −255 on the GeForce's [−255, 255], 0 on the TNT2.
    let (x, y) = ([255, 0, 128, 0], [0, 255, 128, 0]);
    assert_eq!(op_at(Op::DotProduct3, [A0, x, y], card("geforce256")), [-255; 4]);
    assert_eq!(op_at(Op::DotProduct3, [A0, x, y], card("riva_tnt2")), [0; 4]);
    // A negative input reads 0 (EXPAND_NORMAL of max(0, x)): (−255)·255 +
    // 255·255 + 255·255 = 65025 → 255; unclamped it would be −455·255 + 130050 → 55.
    let neg = [-100, 255, 255, 0];
    assert_eq!(
        op_at(Op::DotProduct3, [A0, neg, [255; 4]], card("geforce256")),
        [255; 4]
    );
}

#[test]
fn a_final_clamp_card_holds_the_guard_range() {
    let p = ExactParams {
        per_stage: false,
        ..card("geforce256")
    };
    // 3000 + 3000 = 6000 → 4080; −3000 − 3000 → −4080; 300 stays.
    let big = [3000, -3000, 150, 0];
    let other = [3000, -3000, 150, 0];
    assert_eq!(op_at(Op::Add, [A0, big, other], p), [4080, -4080, 300, 0]);
}

/// `f` evaluated without derivatives by the exact tier at `p`.
fn run(f: &Fixture, p: &ExactParams) -> PixelResult {
    let stages = std::array::from_fn(|n| {
        f.textures[n].as_ref().map(|image| StageTexture {
            levels: std::slice::from_ref(image),
            cube: false,
            sampler: f.samplers[n],
        })
    });
    evaluate_stages_with::<ExactArith>(&f.setup, &stages, &f.inputs, None, p).expect("evaluates")
}

#[test]
fn the_signed_chain_with_the_0x80_bias() {
    // Diffuse 64/255, TFACTOR 0x20 = 32: ADDSIGNED = 64 + 32 − 128 = −32 on
    // the GeForce (the quantized tier's exact half bias gives −31.5 → −31),
    // 0 on the TNT2; then SUBTRACT(DIFFUSE, CURRENT): 64 + 32 = 96 / 64.
    let mut f = Fixture::new();
    f.textures = std::array::from_fn(|_| None);
    f.inputs.diffuse = [64.0 / 255.0, 64.0 / 255.0, 64.0 / 255.0, 1.0];
    f.setup.render.texture_factor = 0xff20_2020;
    f.stage(
        0,
        op12(Op::AddSigned, a(Src::Diffuse), a(Src::TFactor)),
        select(Src::Diffuse),
    );
    f.stage(
        1,
        op12(Op::Subtract, a(Src::Diffuse), a(Src::Current)),
        select(Src::Diffuse),
    );
    let gf = run(&f, &card("geforce256"));
    assert_eq!(gf.trace.tier, "exact");
    assert_eq!(gf.trace.stages[0].current_after[0], -32.0 / 255.0);
    assert_eq!(gf.color, [96.0 / 255.0, 96.0 / 255.0, 96.0 / 255.0, 1.0]);
    let tnt = run(&f, &card("riva_tnt2"));
    assert_eq!(tnt.trace.stages[0].current_after[0], 0.0);
    assert_eq!(tnt.color[0], 64.0 / 255.0);
    // A negative CURRENT leaves the cascade as 0.
    f.stage(1, select(Src::Current), select(Src::Diffuse));
    assert_eq!(run(&f, &card("geforce256")).trace.cascade_output[0], 0.0);
}

#[test]
fn inputs_become_integers_as_the_doc_says() {
    // DIFFUSE q(c, 255, 0, 255): 0.25 → 64; 0.5 → 128; −0.3 → 0; 1.7 → 255.
    assert_eq!(ExactArith::from_unit([0.25, 0.5, -0.3, 1.7]), [64, 128, 0, 255]);
    // TFACTOR 0xAARRGGBB: bytes.
    assert_eq!(ExactArith::from_d3dcolor(0x80ff_4020), [0xff, 0x40, 0x20, 0x80]);
    assert_eq!(ExactArith::complement([0, 255, -10, 300]), [255, 0, 265, -45]);
    // PREMODULATE's product m(cur, t): m(200, 128) = 25600/255 = 100.4 → 100.
    assert_eq!(
        ExactArith::modulate([200, 0, 0, 0], [128, 0, 0, 0]),
        [100, 0, 0, 0]
    );
    assert_eq!(ExactArith::to_unit([255, 0, -255, 51]), [1.0, 0.0, -1.0, 0.2]);
}

#[test]
fn the_post_cascade_in_integers() {
    let render = RenderState {
        specular_enable: true,
        fog_enable: true,
        fog_color: 0x0020_4060,
        alpha_test_enable: true,
        alpha_func: CompareFunc::Greater,
        alpha_ref: 0x180,
        ..RenderState::default()
    };
    // Specular add: 200 + 100 = 300 → 255, 100 + 10 = 110, 50 + 0 = 50.
    // Fog f = 64, colour (32, 64, 96): rdiv(255·64 + 32·191, 255) = 22432/255
    // = 87.97 → 88; rdiv(110·64 + 64·191, 255) = 19264/255 = 75.5 → 76;
    // rdiv(50·64 + 96·191, 255) = 21536/255 = 84.45 → 84.
    // Alpha 128 GREATER ALPHAREF 0x180 & 0xff = 128: fails.
    let out = post_cascade([200, 100, 50, 128], [100, 10, 0, 64], &render);
    let unit = |v: [i32; 4]| v.map(|x| x as f32 / 255.0);
    assert_eq!(out.color, unit([88, 76, 84, 128]));
    assert!(out.discarded);
    let test = out.trace.alpha_test.expect("tested");
    assert_eq!((test.alpha8, test.reference, test.passed), (128, 128, false));
    assert_eq!(out.trace.fog.map(|f| f.factor), Some(64.0 / 255.0));
    // CURRENT is clamped to [0, 255] as it leaves the cascade.
    let plain = post_cascade([-20, 300, 5, 255], [0; 4], &RenderState::default());
    assert_eq!(plain.cascade_output, unit([0, 255, 5, 255]));
    assert!(!plain.discarded);
    // Table fog is refused before the cascade.
    let mut f = Fixture::new();
    f.setup.render.fog_enable = true;
    f.setup.render.fog_table_mode = FogMode::Exp;
    let stages = std::array::from_fn(|_| None);
    let err = evaluate_stages_with::<ExactArith>(&f.setup, &stages, &f.inputs, None, &card("riva_tnt2"));
    assert!(
        matches!(
            err,
            Err(crate::ReferenceError::NotModelledByExactTier { stage: None, .. })
        ),
        "{err:?}"
    );
}
