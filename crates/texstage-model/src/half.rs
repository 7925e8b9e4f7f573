//! IEEE 754 binary16 (`f16`) conversion for float-stored textures.
//!
//! Signed texture formats (the bump formats `V8U8`, `X8L8V8U8`, …) are
//! stored as `R16G16B16A16_SFLOAT`, the way DXVK's `d3d9_format.cpp` converts them
//! (docs/sources.md d.13). Their values are rounded to f16 once, at decode time, so the
//! GPU (which samples the uploaded f16 texels) and the CPU reference (which
//! samples [`to_f32`] of the same bits) filter identical values.

/// `x` rounded to the nearest f16 (ties to even), as bits. NaN becomes a
/// quiet NaN, values beyond the f16 range become ±∞.
pub fn from_f32(x: f32) -> u16 {
    let bits = x.to_bits();
    let sign = ((bits >> 16) & 0x8000) as u16;
    let exp = ((bits >> 23) & 0xff) as i32;
    let man = bits & 0x007f_ffff;
    if exp == 0xff {
        return sign | 0x7c00 | if man != 0 { 0x0200 } else { 0 };
    }
    let e = exp - 127 + 15;
    if e >= 0x1f {
        return sign | 0x7c00;
    }
    if e <= 0 {
        // Subnormal f16 (or zero): shift the implicit-one mantissa down.
        if e < -10 {
            return sign;
        }
        let m = man | 0x0080_0000;
        let shift = (14 - e) as u32;
        let half = m >> shift;
        let rem = m & ((1 << shift) - 1);
        let mid = 1 << (shift - 1);
        let round = u32::from(rem > mid || (rem == mid && half & 1 == 1));
        return sign | (half + round) as u16;
    }
    let half = ((e as u32) << 10) | (man >> 13);
    let rem = man & 0x1fff;
    let round = u32::from(rem > 0x1000 || (rem == 0x1000 && half & 1 == 1));
    // A carry out of the mantissa correctly bumps the exponent (up to ∞).
    sign | (half + round) as u16
}

/// The f32 value of f16 bits `h` (exact).
pub fn to_f32(h: u16) -> f32 {
    let sign = if h & 0x8000 != 0 { -1.0 } else { 1.0 };
    let exp = i32::from((h >> 10) & 0x1f);
    let man = f32::from(h & 0x3ff);
    match exp {
        0 => sign * man * 2f32.powi(-24),
        0x1f if man == 0.0 => sign * f32::INFINITY,
        0x1f => f32::NAN,
        _ => sign * (1.0 + man / 1024.0) * 2f32.powi(exp - 15),
    }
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
