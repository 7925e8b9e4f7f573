//! The card's ordered dither (`D3DRS_DITHERENABLE` with a profile's
//! pattern), as the reference applies it where a pass writes into a target
//! of fewer than 8 bits per colour channel.
//!
//! Direct3D does not specify a pattern (docs/sources.md h.7): the pattern
//! is the card's, a square matrix of thresholds `m` in `0..s²`
//! ([`texstage_model::profile::DitherPattern`]). A colour channel `c`
//! stored with `n` bits becomes the level
//!
//! ```text
//! floor(c·(2ⁿ−1) + (m[y mod s][x mod s] + ½) / s²)   clamped to 0..=2ⁿ−1
//! ```
//!
//! at framebuffer pixel (x, y), instead of round(c·(2ⁿ−1)). The offset
//! (m + ½)/s² is the fraction (2m + 1) / (2s²), exact in binary, and is
//! kept as that integer fraction here ([`Threshold::fraction`]) so an
//! integer tier can use [`dithered_level_of_byte`]. Alpha is never
//! dithered (A1R5G5B5's one bit rounds to nearest). Written from the
//! formula in docs/render-state.md, independently of the shader
//! generator's GLSL.

use texstage_model::profile::DitherPattern;
use texstage_model::scene::TargetFormat;

/// The pattern's entry at one pixel: `m[y mod s][x mod s]` of a side-`s`
/// matrix.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Threshold {
    /// The matrix entry, `0..side²`.
    pub entry: u8,
    /// The matrix side.
    pub side: u8,
}

impl Threshold {
    /// The entry of `pattern` at framebuffer pixel (`x`, `y`).
    pub fn at(pattern: &DitherPattern, x: u32, y: u32) -> Self {
        let s = u32::from(pattern.side);
        let entry = pattern.matrix[((y % s) * s + x % s) as usize];
        Self {
            entry,
            side: pattern.side,
        }
    }

    /// The offset (m + ½) / s² as (numerator, denominator) = (2m + 1, 2s²).
    pub fn fraction(self) -> (u32, u32) {
        let s = u32::from(self.side);
        (2 * u32::from(self.entry) + 1, 2 * s * s)
    }

    /// The offset as a float (exact: the denominator is a power of two).
    pub fn value(self) -> f32 {
        let (num, den) = self.fraction();
        num as f32 / den as f32
    }
}

/// The largest level of an `bits`-bit channel, 2ⁿ − 1.
fn max_level(bits: u32) -> u32 {
    (1u32 << bits) - 1
}

/// The level a unit value `c` is stored as in `bits` bits with the
/// threshold `t`: floor(c·(2ⁿ−1) + (m + ½)/s²), `c` clamped to [0, 1]
/// first (as the target clamps) and the level to 0..=2ⁿ−1. NaN stores 0.
pub fn dithered_level(c: f32, bits: u32, t: Threshold) -> u32 {
    let max = max_level(bits);
    let c = if c.is_nan() { 0.0 } else { c.clamp(0.0, 1.0) };
    let level = (c * max as f32 + t.value()).floor();
    (level.max(0.0) as u32).min(max)
}

/// [`dithered_level`] of the 8-bit value `v` (c = v / 255) in integers
/// only: floor((v·(2ⁿ−1)·2s² + 255·(2m+1)) / (255·2s²)).
pub fn dithered_level_of_byte(v: u8, bits: u32, t: Threshold) -> u32 {
    let max = max_level(bits);
    let (num, den) = t.fraction();
    let level = (u32::from(v) * max * den + 255 * num) / (255 * den);
    level.min(max)
}

/// True when a pass dithers its writes into a `format` target: its setup's
/// `D3DRS_DITHERENABLE` is TRUE, the card has a `pattern`, and the target
/// stores fewer than 8 bits in some colour channel.
pub fn dither_applies(dither_enable: bool, pattern: Option<&DitherPattern>, format: TargetFormat) -> bool {
    dither_enable && pattern.is_some() && format.bits()[..3].iter().any(|&b| b > 0 && b < 8)
}

/// `color` (unit RGBA) with each colour channel of fewer than 8 bits in
/// `format` replaced by its dithered level at pixel (`x`, `y`), as a unit
/// value `level / (2ⁿ−1)` (which the target then stores exactly). Alpha
/// and 8-bit channels are returned unchanged.
pub fn dither_color(
    color: [f32; 4],
    format: TargetFormat,
    pattern: &DitherPattern,
    x: u32,
    y: u32,
) -> [f32; 4] {
    let bits = format.bits();
    let t = Threshold::at(pattern, x, y);
    std::array::from_fn(|i| {
        if i == 3 || bits[i] == 0 || bits[i] >= 8 {
            return color[i];
        }
        dithered_level(color[i], bits[i], t) as f32 / max_level(bits[i]) as f32
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// MAME's Voodoo matrix (voodoo_render.cpp, dither_helper::s_dither_matrix_4x4).
    fn bayer4() -> DitherPattern {
        DitherPattern {
            side: 4,
            matrix: vec![0, 8, 2, 10, 12, 4, 14, 6, 3, 11, 1, 9, 15, 7, 13, 5],
        }
    }

    #[test]
    fn half_grey_on_five_bits_over_the_4x4_matrix() {
        // c·31 = 15.5: level 16 where (m + ½)/16 ≥ ½, i.e. m ≥ 8, else 15.
        let p = bayer4();
        let mut levels = Vec::new();
        for y in 0..4 {
            for x in 0..4 {
                levels.push(dithered_level(0.5, 5, Threshold::at(&p, x, y)));
            }
        }
        let want = [15, 16, 15, 16, 16, 15, 16, 15, 15, 16, 15, 16, 16, 15, 16, 15];
        assert_eq!(levels, want);
        // The average is preserved: the mean level is within half a step of c·31.
        let mean = levels.iter().sum::<u32>() as f64 / 16.0 / 31.0;
        assert!((mean - 0.5).abs() <= 1.0 / (2.0 * 31.0), "{mean}");
        assert_eq!(mean, 0.5);
    }

    #[test]
    fn dark_value_gets_the_right_share_of_the_upper_level() {
        // c = 0.1: c·31 = 3.1, so the fraction 0.1 lifts (m + ½)/16 ≥ 0.9,
        // i.e. m ≥ 13.9: the two entries 14 and 15 give level 4, the rest 3.
        let p = bayer4();
        let levels: Vec<u32> = (0..16)
            .map(|i| dithered_level(0.1, 5, Threshold::at(&p, i % 4, i / 4)))
            .collect();
        assert_eq!(levels.iter().filter(|&&l| l == 4).count(), 2);
        assert_eq!(levels.iter().filter(|&&l| l == 3).count(), 14);
        let mean = levels.iter().sum::<u32>() as f64 / 16.0;
        assert!((mean / 31.0 - 0.1).abs() <= 1.0 / 62.0, "{mean}");
        // On 6 bits: c·63 = 6.3, entries with (m + ½)/16 ≥ 0.7 (m ≥ 10.7) round up: 5 of 16.
        let up6 = (0..16)
            .filter(|&i| dithered_level(0.1, 6, Threshold::at(&p, i % 4, i / 4)) == 7)
            .count();
        assert_eq!(up6, 5);
    }

    #[test]
    fn the_pattern_repeats_and_ends_stay_in_range() {
        let p = bayer4();
        assert_eq!(Threshold::at(&p, 5, 6), Threshold::at(&p, 1, 2));
        assert_eq!(Threshold::at(&p, 1, 2).entry, 11, "row 2 is 3, 11, 1, 9");
        assert_eq!(Threshold::at(&p, 3, 3).fraction(), (11, 32));
        for x in 0..4 {
            for y in 0..4 {
                let t = Threshold::at(&p, x, y);
                assert_eq!(dithered_level(0.0, 5, t), 0);
                assert_eq!(dithered_level(1.0, 5, t), 31);
                assert_eq!(dithered_level(1.7, 6, t), 63);
                assert_eq!(dithered_level(-0.3, 6, t), 0);
                assert_eq!(dithered_level(f32::NAN, 5, t), 0);
            }
        }
    }

    #[test]
    fn the_integer_form_agrees_with_the_float_form_on_every_byte() {
        // No byte lands exactly on a level boundary (v·(2ⁿ−1)·2s² + 255·(2m+1)
        // is odd while 255·2s² is even), so the float form cannot tie either.
        let p = bayer4();
        for bits in [5, 6] {
            for i in 0..16 {
                let t = Threshold::at(&p, i % 4, i / 4);
                for v in 0..=255u8 {
                    let f = dithered_level(f32::from(v) / 255.0, bits, t);
                    assert_eq!(
                        f,
                        dithered_level_of_byte(v, bits, t),
                        "v {v} bits {bits} m {}",
                        t.entry
                    );
                }
            }
        }
    }

    #[test]
    fn only_low_bit_colour_channels_of_enabled_setups_dither() {
        let p = bayer4();
        assert!(dither_applies(true, Some(&p), TargetFormat::R5G6B5));
        assert!(dither_applies(true, Some(&p), TargetFormat::A1R5G5B5));
        assert!(dither_applies(true, Some(&p), TargetFormat::X1R5G5B5));
        assert!(!dither_applies(true, Some(&p), TargetFormat::A8R8G8B8));
        assert!(!dither_applies(true, Some(&p), TargetFormat::X8R8G8B8));
        assert!(!dither_applies(false, Some(&p), TargetFormat::R5G6B5));
        assert!(!dither_applies(true, None, TargetFormat::R5G6B5));
        // Alpha is untouched; colour lands on exact levels.
        let c = dither_color([0.5, 0.5, 0.5, 0.3], TargetFormat::A1R5G5B5, &p, 1, 0);
        assert_eq!(c, [16.0 / 31.0, 16.0 / 31.0, 16.0 / 31.0, 0.3]);
        let g = dither_color([0.5, 0.5, 0.5, 1.0], TargetFormat::R5G6B5, &p, 0, 0);
        // m = 0: 15.5 + 1/32 and 31.5 + 1/32 floor to 15 and 31.
        assert_eq!(g, [15.0 / 31.0, 31.0 / 63.0, 15.0 / 31.0, 1.0]);
        assert_eq!(
            TargetFormat::R5G6B5.store(g),
            [15.0 / 31.0, 31.0 / 63.0, 15.0 / 31.0, 1.0]
        );
    }
}
