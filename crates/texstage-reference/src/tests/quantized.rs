//! The quantized tier (docs/tiers.md) against values computed by hand:
//! 8-bit rounding of every stage, the card's range kept between stages
//! (a signed card keeps a negative intermediate, a [0, 1] card clamps it),
//! and the grid each shipped profile's precision gives.

use texstage_model::profile::{find, ClampPoint, CombinerPrecision};
use texstage_model::{ArgSource as Src, TextureOp as Op};

use super::{a, op12, select, Fixture};
use crate::evaluate::{evaluate_stages, StageTexture};
use crate::quantized::{input8, QuantizedArith};
use crate::{FloatArith, PixelResult, Precision};

fn card(name: &str) -> Precision {
    Precision::of(&find(name).expect("shipped profile").combiner.value)
}

/// `f` evaluated without textures with arithmetic `A` at `precision`.
fn run<A: crate::CombinerArith>(f: &Fixture, precision: &Precision) -> PixelResult {
    let stages = std::array::from_fn(|n| {
        f.textures[n].as_ref().map(|image| StageTexture {
            levels: std::slice::from_ref(image),
            cube: false,
            sampler: f.samplers[n],
        })
    });
    evaluate_stages::<A>(&f.setup, &stages, &f.inputs, None, precision).expect("evaluates")
}

/// k/255 as the tier holds it.
fn q(k: f32) -> f32 {
    k * (1.0 / 255.0)
}

#[track_caller]
fn assert_steps(got: f32, want_steps: f32, what: &str) {
    assert!(
        (got * 255.0 - want_steps).abs() < 1e-3,
        "{what}: got {} /255, want {want_steps} /255",
        got * 255.0
    );
}

/// Diffuse (64, 64, 64, 255)/255 and TFACTOR (32, 32, 32, 255)/255 with no
/// textures; stage 0 ADDSIGNED(DIFFUSE, TFACTOR), stage 1
/// SUBTRACT(DIFFUSE, CURRENT), alpha SELECTARG1(DIFFUSE).
fn signed_chain() -> Fixture {
    let mut f = Fixture::new();
    f.textures = std::array::from_fn(|_| None);
    f.inputs.diffuse = [q(64.0), q(64.0), q(64.0), 1.0];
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
    f
}

#[test]
fn the_shipped_cards_all_step_by_one_255th_and_reference_is_float() {
    for name in ["riva_tnt2", "geforce256", "radeon8500", "voodoo3"] {
        assert_eq!(card(name).steps, Some(255.0), "{name}");
    }
    assert_eq!((card("geforce256").lo, card("geforce256").hi), (-1.0, 1.0));
    assert_eq!((card("radeon8500").lo, card("radeon8500").hi), (-8.0, 8.0));
    assert_eq!((card("riva_tnt2").lo, card("riva_tnt2").hi), (0.0, 1.0));
    assert_eq!(card("reference"), Precision::FLOAT);
    // 10 bits unsigned [0, 1]: 1/1023; 10 bits signed [-2, 2]: 10 − 1 − 1 = 8.
    let p = |bits, range_min, range_max| {
        Precision::of(&CombinerPrecision {
            bits,
            range_min,
            range_max,
            clamp: ClampPoint::PerStage,
        })
    };
    assert_eq!(p(10, 0, 1).steps, Some(1023.0));
    assert_eq!(p(10, -2, 2).steps, Some(255.0));
}

#[test]
fn a_signed_card_keeps_the_negative_intermediate_a_tnt2_clamps() {
    let f = signed_chain();
    // Stage 0: 64/255 + 32/255 − 0.5 = −31.5/255: GeForce rounds the tie up
    // to −31/255; TNT2 clamps to 0 first.
    let gf = run::<QuantizedArith>(&f, &card("geforce256"));
    assert_steps(gf.trace.stages[0].current_after[0], -31.0, "geforce stage 0");
    let tnt = run::<QuantizedArith>(&f, &card("riva_tnt2"));
    assert_steps(tnt.trace.stages[0].current_after[0], 0.0, "tnt2 stage 0");
    // Stage 1: 64/255 − CURRENT: 95/255 on the GeForce, 64/255 on the TNT2.
    assert_steps(gf.color[0], 95.0, "geforce");
    assert_steps(tnt.color[0], 64.0, "tnt2");
    // The float tier saturates inside ADDSIGNED, as the TNT2 does.
    let fast = run::<FloatArith>(&f, &Precision::FLOAT);
    assert_steps(fast.color[0], 64.0, "fast");
    // Alpha: SELECTARG1(DIFFUSE) = 1 everywhere.
    assert_eq!(gf.color[3], 1.0);
}

#[test]
fn every_stage_is_rounded_to_the_cards_grid() {
    let mut f = Fixture::new();
    f.textures = std::array::from_fn(|_| None);
    f.inputs.diffuse = [q(100.0), q(100.0), q(100.0), q(100.0)];
    f.setup.render.texture_factor = 0x6464_6464; // 100/255 in every channel
    f.stage(
        0,
        op12(Op::Modulate, a(Src::Diffuse), a(Src::TFactor)),
        op12(Op::Modulate, a(Src::Diffuse), a(Src::TFactor)),
    );
    f.stage(
        1,
        op12(Op::Modulate4x, a(Src::Current), a(Src::TFactor)),
        select(Src::Current),
    );
    let tnt = run::<QuantizedArith>(&f, &card("riva_tnt2"));
    // Stage 0: 100·100/255 = 39.216 → 39; alpha the same.
    assert_steps(tnt.trace.stages[0].current_after[0], 39.0, "stage 0 rgb");
    assert_steps(tnt.trace.stages[0].current_after[3], 39.0, "stage 0 alpha");
    // Stage 1: 4·39·100/255 = 61.18 → 61 (the float tier: 4·39.216·100/255 = 61.51).
    assert_steps(tnt.color[0], 61.0, "stage 1");
    let fast = run::<FloatArith>(&f, &Precision::FLOAT);
    assert!((fast.color[0] * 255.0 - 61.51).abs() < 0.01, "{:?}", fast.color);
    // The reference card's float precision leaves the float tier's values.
    let float = run::<QuantizedArith>(&f, &Precision::FLOAT);
    assert!((float.color[0] - fast.color[0]).abs() < 1e-6);
}

#[test]
fn the_radeon_8500_keeps_values_above_one_between_stages() {
    let mut f = Fixture::new();
    f.textures = std::array::from_fn(|_| None);
    f.inputs.diffuse = [q(200.0), q(200.0), q(200.0), 1.0];
    f.setup.render.texture_factor = 0xffc8_c8c8; // 200/255
    f.stage(
        0,
        op12(Op::Add, a(Src::Diffuse), a(Src::TFactor)),
        select(Src::Diffuse),
    );
    f.stage(
        1,
        op12(Op::Subtract, a(Src::Current), a(Src::Diffuse)),
        select(Src::Diffuse),
    );
    // 400/255 survives on [-8, 8]; a [0, 1] card (and a 9-bit [-1, 1] one) clamps it to 1.
    assert_steps(
        run::<QuantizedArith>(&f, &card("radeon8500")).color[0],
        200.0,
        "radeon8500",
    );
    assert_steps(
        run::<QuantizedArith>(&f, &card("geforce256")).color[0],
        55.0,
        "geforce256",
    );
    assert_steps(
        run::<QuantizedArith>(&f, &card("riva_tnt2")).color[0],
        55.0,
        "riva_tnt2",
    );
}

#[test]
fn inputs_are_rounded_to_8_bits_and_the_output_clamped_to_0_1() {
    assert_eq!(input8(0.5), 128.0 / 255.0, "127.5/255 rounds up");
    assert_eq!(input8(0.25), 64.0 / 255.0, "63.75 → 64");
    assert_eq!(input8(-0.25), -64.0 / 255.0, "a signed sample keeps its sign");
    let mut f = Fixture::new();
    f.textures = std::array::from_fn(|_| None);
    f.inputs.diffuse = [0.25, 0.1, 0.9, 0.5];
    f.stage(0, select(Src::Diffuse), select(Src::Diffuse));
    let r = run::<QuantizedArith>(&f, &card("riva_tnt2"));
    for (c, k) in [64.0, 26.0, 230.0, 128.0].into_iter().enumerate() {
        assert_steps(r.color[c], k, "diffuse rounded");
    }
    // A negative CURRENT leaves the cascade as 0 on a signed card.
    let mut f = signed_chain();
    f.stage(1, select(Src::Current), select(Src::Diffuse));
    let gf = run::<QuantizedArith>(&f, &card("geforce256"));
    assert_steps(gf.trace.stages[0].current_after[0], -31.0, "kept in the cascade");
    assert_eq!(gf.trace.cascade_output[0], 0.0);
}
