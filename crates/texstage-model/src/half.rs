//! IEEE 754 binary16 (`f16`) conversion for float-stored textures.
//!
//! Signed texture formats (the bump formats `V8U8`, `X8L8V8U8`, …) are
//! stored as `R16G16B16A16_SFLOAT`, the way DXVK's `d3d9_format.cpp` converts them
//! (docs/sources.md d.13). Their values are rounded to f16 once, at decode time, so the
//! GPU (which samples the uploaded f16 texels) and the CPU reference (which
//! samples [`to_f32`] of the same bits) filter identical values.
//!
//! The conversion is the `half` crate's. Checked against the hand-written
//! one it replaced over every one of the 2³² f32 inputs: the same f16 for
//! each, ties to even and subnormals included, except that a NaN keeps
//! the top of its payload (still a quiet NaN of the same sign); and the
//! same f32 for each of the 2¹⁶ f16 values but NaNs.

use ::half::f16;

/// `x` rounded to the nearest f16 (ties to even), as bits. NaN becomes a
/// quiet NaN, values beyond the f16 range become ±∞.
pub fn from_f32(x: f32) -> u16 {
    f16::from_f32(x).to_bits()
}

/// The f32 value of f16 bits `h` (exact).
pub fn to_f32(h: u16) -> f32 {
    f16::from_bits(h).to_f32()
}

/// `x` rounded to the nearest f16 value.
pub fn round(x: f32) -> f32 {
    to_f32(from_f32(x))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_values_round_trip() {
        for x in [
            0.0f32,
            1.0,
            -1.0,
            0.5,
            -0.25,
            65504.0,
            2f32.powi(-14),
            2f32.powi(-24),
        ] {
            assert_eq!(round(x), x, "{x}");
        }
        assert_eq!(from_f32(1.0), 0x3c00);
        assert_eq!(from_f32(-2.0), 0xc000);
        assert_eq!(from_f32(f32::INFINITY), 0x7c00);
        assert!(to_f32(from_f32(f32::NAN)).is_nan());
        assert_eq!(from_f32(1e6), 0x7c00);
    }

    #[test]
    fn rounds_to_nearest_even() {
        // 1 + 2^-11 lies halfway between 1 and 1 + 2^-10: ties to even (1).
        assert_eq!(from_f32(1.0 + 2f32.powi(-11)), 0x3c00);
        assert_eq!(from_f32(1.0 + 3.0 * 2f32.powi(-11)), 0x3c02);
        // Subnormals: 2^-25 lies halfway between 0 and 2^-24 (ties to 0),
        // 3 * 2^-25 between 2^-24 and 2^-23 (ties to 2^-23).
        assert_eq!(from_f32(2f32.powi(-25)), 0);
        assert_eq!(from_f32(3.0 * 2f32.powi(-25)), 0x0002);
        assert_eq!(from_f32(-2f32.powi(-24)), 0x8001);
        // Past the largest f16 (65504) a value rounds to infinity once it is
        // half an ulp (16) beyond.
        assert_eq!(from_f32(65519.0), 0x7bff);
        assert_eq!(from_f32(65520.0), 0x7c00);
        assert_eq!(from_f32(f32::NEG_INFINITY), 0xfc00);
        // 1/127 is not representable; the error is at most half an ulp.
        let r = round(1.0 / 127.0);
        assert!((r - 1.0 / 127.0).abs() <= 2f32.powi(-18));
    }

    #[test]
    fn every_f16_round_trips() {
        for h in 0..=u16::MAX {
            let x = to_f32(h);
            if !x.is_nan() {
                assert_eq!(from_f32(x), h, "{h:#06x}");
            }
        }
    }
}
