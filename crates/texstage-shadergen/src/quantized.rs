//! The quantized tier's parameters as the generated shader receives them:
//! `#define`s ahead of `shaders/texstage_quantized.glsl`, derived from the
//! card's combiner precision by the rule of docs/tiers.md (restated here,
//! not shared with the CPU reference).

use std::fmt::Write as _;

use texstage_model::profile::{ClampPoint, CombinerPrecision};

/// More fraction bits than this: a float combiner, not rounded (docs/tiers.md).
const FLOAT_FRACTION_BITS: u8 = 20;

/// The grid steps per unit of `p`: 2^f − 1 for f = bits − sign bit −
/// integer bits (⌈log2⌉ of the largest magnitude of the range), at
/// least 1; `None` past [`FLOAT_FRACTION_BITS`].
pub fn grid_steps(p: &CombinerPrecision) -> Option<u32> {
    let signed = p.range_min < 0;
    let largest = i16::from(p.range_min).abs().max(i16::from(p.range_max)).max(1);
    let mut integer_bits = 0u8;
    while (1i16 << integer_bits) < largest {
        integer_bits += 1;
    }
    let used = integer_bits + u8::from(signed);
    let fraction = if p.bits > used { p.bits - used } else { 1 };
    (fraction <= FLOAT_FRACTION_BITS).then(|| (1u32 << fraction) - 1)
}

/// The `#define`s the quantized helper library reads: `TS_Q_ROUND` and
/// `TS_Q_STEPS`/`TS_Q_STEP` (the grid), `TS_Q_CLAMP` and `TS_Q_LO`/
/// `TS_Q_HI` (the range, per stage).
pub fn defines(p: &CombinerPrecision) -> String {
    let mut s = String::new();
    let steps = grid_steps(p);
    let n = steps.unwrap_or(1) as f32;
    let _ = writeln!(s, "#define TS_Q_ROUND {}", u8::from(steps.is_some()));
    let _ = writeln!(s, "#define TS_Q_STEPS {n:?}");
    let _ = writeln!(s, "#define TS_Q_STEP {:?}", 1.0 / n);
    let _ = writeln!(
        s,
        "#define TS_Q_CLAMP {}",
        u8::from(p.clamp == ClampPoint::PerStage)
    );
    let _ = writeln!(s, "#define TS_Q_LO {:?}", f32::from(p.range_min));
    let _ = writeln!(s, "#define TS_Q_HI {:?}", f32::from(p.range_max));
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(bits: u8, range_min: i8, range_max: i8) -> CombinerPrecision {
        CombinerPrecision {
            bits,
            range_min,
            range_max,
            clamp: ClampPoint::PerStage,
        }
    }

    #[test]
    fn the_grid_of_each_kind_of_card() {
        assert_eq!(grid_steps(&p(8, 0, 1)), Some(255));
        assert_eq!(grid_steps(&p(9, -1, 1)), Some(255));
        assert_eq!(grid_steps(&p(12, -8, 8)), Some(255));
        assert_eq!(grid_steps(&p(10, 0, 1)), Some(1023));
        assert_eq!(grid_steps(&p(32, 0, 1)), None);
    }
}
