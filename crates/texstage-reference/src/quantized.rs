//! The quantized tier's arithmetic (docs/tiers.md): every op's result
//! rounded to the card's combiner precision and clamped to its range, the
//! texture samples and interpolated colours rounded to 8 bits before the
//! cascade, CURRENT clamped to [0, 1] where it leaves the cascade.
//!
//! The op formulas are those of [`crate::FloatArith`] (docs/sources.md
//! section b) without its saturation: where the float tier clamps to
//! [0, 1] inside an op, this tier clamps the op's result to the card's
//! range `[range_min, range_max]` ([`Precision::card`]), so a card with
//! signed combiners (GeForce 256: 9-bit signed [-1, 1],
//! NV_register_combiners.txt) keeps a negative intermediate that a [0, 1]
//! card (RIVA TNT2) saturates at 0. Values are `f32` on the card's grid.

use texstage_model::profile::{ClampPoint, CombinerPrecision};
use texstage_model::TextureOp;

use crate::arith::{BumpCarry, CombinerArith, FloatArith, OpContext};

/// Above this many fraction bits a combiner counts as float (the
/// `reference` profile's 32 bits): its values are not rounded, since an
/// `f32` cannot hold a finer grid over the range anyway.
pub const FLOAT_FRACTION_BITS: u32 = 20;

/// Added to `x·steps + 0.5` before the floor: a value that is a tie in
/// exact arithmetic (ADDSIGNED's bias of 0.5 makes a half step of every
/// sum on the 1/255 grid) rounds up whatever the last `f32` bit says, so
/// the CPU and the GPU, whose rounding of the op before may differ by an
/// ulp, agree. 2⁻¹⁰ of a step: far above `f32` noise on values up to 8,
/// far below anything an image shows.
pub const TIE_BIAS: f32 = 1.0 / 1024.0;

/// A card's combiner precision as this tier applies it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Precision {
    /// The lowest value.
    pub lo: f32,
    /// The highest value.
    pub hi: f32,
    /// Clamp to [lo, hi] after every op ([`ClampPoint::PerStage`]); with
    /// [`ClampPoint::Final`] only the cascade's output is clamped.
    pub per_stage: bool,
    /// Grid steps per unit, 2^f − 1 for f fraction bits; `None` for a float
    /// combiner (more than [`FLOAT_FRACTION_BITS`]).
    pub steps: Option<f32>,
}

impl Precision {
    /// The reference card's (`profiles/reference.toml`: 32-bit float,
    /// [0, 1], clamped per stage): no rounding.
    pub const FLOAT: Precision = Precision {
        lo: 0.0,
        hi: 1.0,
        per_stage: true,
        steps: None,
    };

    /// `c` as this tier applies it. Of `bits`, one is the sign when
    /// `range_min` < 0 and ⌈log2(max(|range_min|, range_max))⌉ carry the
    /// integer part; the rest, f, are fraction bits, and the grid step is
    /// 1/(2^f − 1) so that 1 is on it (8-bit unsigned [0, 1]: 1/255;
    /// GeForce 256's 9-bit signed [-1, 1]: 1/255; Radeon 8500's 12-bit
    /// [-8, 8]: 12 − 1 − 3 = 8, 1/255).
    pub fn of(c: &CombinerPrecision) -> Self {
        let sign = u32::from(c.range_min < 0);
        let magnitude = u32::from(c.range_min.unsigned_abs()).max(c.range_max.max(1) as u32);
        let integer_bits = 32 - (magnitude - 1).leading_zeros();
        let fraction = u32::from(c.bits).saturating_sub(sign + integer_bits).max(1);
        Self {
            lo: f32::from(c.range_min),
            hi: f32::from(c.range_max),
            per_stage: c.clamp == ClampPoint::PerStage,
            steps: (fraction <= FLOAT_FRACTION_BITS).then(|| ((1u32 << fraction) - 1) as f32),
        }
    }

    /// `x` as the card's combiner holds it after an op: clamped to the range
    /// (per stage), then rounded to nearest on the grid. NaN becomes 0.
    pub fn card(&self, x: f32) -> f32 {
        if x.is_nan() {
            return 0.0;
        }
        let x = if self.per_stage {
            x.clamp(self.lo, self.hi)
        } else {
            x
        };
        match self.steps {
            Some(s) => round_to(x, s),
            None => x,
        }
    }
}

/// `x` rounded to nearest on the grid of `steps` per unit (ties up,
/// [`TIE_BIAS`]), as `floor(x·steps + 0.5 + bias) · (1/steps)`.
fn round_to(x: f32, steps: f32) -> f32 {
    (x * steps + (0.5 + TIE_BIAS)).floor() * (1.0 / steps)
}

/// An input of the cascade (texture sample, interpolated colour) rounded
/// to 8 bits: to nearest 1/255, not clamped (a signed sample keeps its sign).
pub fn input8(x: f32) -> f32 {
    round_to(x, 255.0)
}

/// The quantized tier (docs/tiers.md). Its precision comes with each op
/// ([`OpContext::precision`]); its inputs are 8-bit ([`input8`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct QuantizedArith;

type F4 = [f32; 4];

fn lanes(f: impl Fn(usize) -> f32) -> F4 {
    std::array::from_fn(f)
}

/// `x·α + y·(1 − α)` on every lane.
fn blend(x: F4, y: F4, alpha: f32) -> F4 {
    lanes(|i| x[i] * alpha + y[i] * (1.0 - alpha))
}

/// Each op's formula before the card's clamp and rounding (the float
/// tier's formulas without its saturation).
fn unclamped(op: TextureOp, [a0, a1, a2]: [F4; 3], ctx: &OpContext<F4>) -> F4 {
    use TextureOp as O;
    match op {
        O::Disable | O::BumpEnvMap | O::BumpEnvMapLuminance => ctx.dest,
        O::SelectArg1 | O::PreModulate => a1,
        O::SelectArg2 => a2,
        O::Modulate => lanes(|i| a1[i] * a2[i]),
        O::Modulate2x => lanes(|i| 2.0 * a1[i] * a2[i]),
        O::Modulate4x => lanes(|i| 4.0 * a1[i] * a2[i]),
        O::Add => lanes(|i| a1[i] + a2[i]),
        O::AddSigned => lanes(|i| a1[i] + a2[i] - 0.5),
        O::AddSigned2x => lanes(|i| 2.0 * (a1[i] + a2[i] - 0.5)),
        O::Subtract => lanes(|i| a1[i] - a2[i]),
        O::AddSmooth => lanes(|i| a1[i] + a2[i] * (1.0 - a1[i])),
        O::BlendDiffuseAlpha => blend(a1, a2, ctx.diffuse[3]),
        O::BlendTextureAlpha => blend(a1, a2, ctx.texture[3]),
        O::BlendFactorAlpha => blend(a1, a2, ctx.tfactor[3]),
        O::BlendCurrentAlpha => blend(a1, a2, ctx.current[3]),
        O::BlendTextureAlphaPm => lanes(|i| a1[i] + a2[i] * (1.0 - ctx.texture[3])),
        O::ModulateAlphaAddColor => lanes(|i| a1[i] + a1[3] * a2[i]),
        O::ModulateColorAddAlpha => lanes(|i| a1[i] * a2[i] + a1[3]),
        O::ModulateInvAlphaAddColor => lanes(|i| a1[i] + (1.0 - a1[3]) * a2[i]),
        O::ModulateInvColorAddAlpha => lanes(|i| (1.0 - a1[i]) * a2[i] + a1[3]),
        O::DotProduct3 => {
            let d: f32 = (0..3).map(|i| (a1[i] - 0.5) * (a2[i] - 0.5)).sum();
            [4.0 * d; 4]
        }
        O::MultiplyAdd => lanes(|i| a1[i] * a2[i] + a0[i]),
        O::Lerp => lanes(|i| a0[i] * a1[i] + (1.0 - a0[i]) * a2[i]),
    }
}

impl CombinerArith for QuantizedArith {
    type V = F4;
    type Params = Precision;
    const NAME: &'static str = "quantized";

    fn params_of(precision: &Precision) -> Precision {
        *precision
    }

    /// Rounded to 8 bits: what the card's texture unit and colour
    /// interpolators hand the combiners.
    fn from_unit(rgba: F4) -> F4 {
        rgba.map(input8)
    }

    // Register plumbing is the fast tier's: only the inputs and the ops round.
    fn to_unit(v: F4) -> F4 {
        FloatArith::to_unit(v)
    }

    fn from_d3dcolor(c: u32) -> F4 {
        FloatArith::from_d3dcolor(c)
    }

    fn complement(v: F4) -> F4 {
        FloatArith::complement(v)
    }

    fn alpha_replicate(v: F4) -> F4 {
        FloatArith::alpha_replicate(v)
    }

    fn merge(rgb: F4, alpha: F4) -> F4 {
        FloatArith::merge(rgb, alpha)
    }

    /// PREMODULATE's C·T, unrounded: the op of the stage that reads it rounds.
    fn modulate(a: F4, b: F4) -> F4 {
        FloatArith::modulate(a, b)
    }

    fn luminance(t: F4, carry: &BumpCarry<F4>, params: &Precision) -> F4 {
        FloatArith::luminance(t, carry, params)
    }

    fn apply_op(op: TextureOp, args: [F4; 3], ctx: &OpContext<F4>) -> F4 {
        unclamped(op, args, ctx).map(|x| ctx.precision.card(x))
    }

    /// Clamped to [0, 1]: the card's final combiner reads unsigned values
    /// (NV_register_combiners.txt: the final combiner's inputs map with
    /// UNSIGNED_IDENTITY, which clamps negatives to 0).
    fn cascade_output(v: F4) -> F4 {
        v.map(|x| if x.is_nan() { 0.0 } else { x.clamp(0.0, 1.0) })
    }
}
