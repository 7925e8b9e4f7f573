//! The card's ordered dither in the shader key and the fragment shader:
//! present only when it changes the pixel (`D3DRS_DITHERENABLE` TRUE, a
//! pattern given by the card's profile, a target with fewer than 8 bits
//! in some colour channel), so every other setup keeps its key and its
//! code.
//!
//! The shader dithers its final colour to the target's levels, after the
//! post-cascade (alpha test included) and before Vulkan's fixed-function
//! blend (docs/render-state.md, "Dither"): per channel of n bits,
//! `floor(c·(2ⁿ−1) + (m + ½)/s²) / (2ⁿ−1)` with m the pattern's entry at
//! `floor(gl_FragCoord.xy)` mod s. The matrix is a constant array in the
//! shader (it is part of the key, like every other constant the key fixes);
//! `ts_dither` in the helper library does the arithmetic.

use std::fmt;
use std::fmt::Write as _;

use texstage_model::profile::DitherPattern;
use texstage_model::scene::TargetFormat;

/// The dither a shader applies: the pattern and the target's colour bits.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct KeyDither {
    /// The matrix side (2, 4 or 8).
    pub side: u8,
    /// `side × side` thresholds `0..side²`, row-major.
    pub matrix: Vec<u8>,
    /// Bits of the target's r, g, b.
    pub bits: [u8; 3],
}

impl KeyDither {
    /// The dither of a setup with `D3DRS_DITHERENABLE` = `enabled`, drawn
    /// by a card with `pattern` into a `format` target; `None` where it
    /// changes nothing (disabled, no pattern, or 8 bits in every colour
    /// channel).
    pub fn new(enabled: bool, pattern: Option<&DitherPattern>, format: TargetFormat) -> Option<Self> {
        let pattern = pattern.filter(|_| enabled)?;
        let [r, g, b, _] = format.bits();
        if [r, g, b].iter().all(|&n| n >= 8) {
            return None;
        }
        Some(Self {
            side: pattern.side,
            matrix: pattern.matrix.clone(),
            bits: [r, g, b].map(|n| n as u8),
        })
    }

    /// The GLSL that dithers `cur.rgb`, for the end of `main`.
    pub(crate) fn glsl(&self) -> String {
        let entries: Vec<String> = self.matrix.iter().map(u8::to_string).collect();
        let levels = self.bits.map(|n| format!("{}.0", (1u32 << n) - 1));
        let mut s = String::new();
        let _ = writeln!(s, "    // ordered dither to the target's bits: {self}");
        let _ = writeln!(
            s,
            "    const int ts_dither_matrix[{}] = int[]({});",
            self.matrix.len(),
            entries.join(", ")
        );
        let _ = writeln!(
            s,
            "    ivec2 ts_px = ivec2(floor(gl_FragCoord.xy)) % {};",
            self.side
        );
        let _ = writeln!(
            s,
            "    cur.rgb = ts_dither(cur.rgb, vec3({}), ts_dither_matrix[ts_px.y * {} + ts_px.x], {});",
            levels.join(", "),
            self.side,
            u32::from(self.side) * u32::from(self.side)
        );
        s
    }
}

impl fmt::Display for KeyDither {
    /// `4x4[0.8.2.10.12.4.14.6.3.11.1.9.15.7.13.5]@565`: the whole matrix,
    /// since two patterns of one side make two shaders.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let entries: Vec<String> = self.matrix.iter().map(u8::to_string).collect();
        let [r, g, b] = self.bits;
        write!(f, "{0}x{0}[{1}]@{r}{g}{b}", self.side, entries.join("."))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bayer2() -> DitherPattern {
        DitherPattern {
            side: 2,
            matrix: vec![0, 2, 3, 1],
        }
    }

    #[test]
    fn only_a_low_bit_target_of_an_enabled_setup_with_a_pattern_dithers() {
        let p = bayer2();
        let d = KeyDither::new(true, Some(&p), TargetFormat::R5G6B5).unwrap();
        assert_eq!((d.side, d.bits), (2, [5, 6, 5]));
        assert_eq!(d.to_string(), "2x2[0.2.3.1]@565");
        assert_eq!(
            KeyDither::new(true, Some(&p), TargetFormat::A1R5G5B5)
                .unwrap()
                .bits,
            [5, 5, 5]
        );
        assert_eq!(KeyDither::new(false, Some(&p), TargetFormat::R5G6B5), None);
        assert_eq!(KeyDither::new(true, None, TargetFormat::R5G6B5), None);
        assert_eq!(KeyDither::new(true, Some(&p), TargetFormat::A8R8G8B8), None);
        assert_eq!(KeyDither::new(true, Some(&p), TargetFormat::X8R8G8B8), None);
    }

    #[test]
    fn the_glsl_indexes_the_matrix_by_the_pixel() {
        let d = KeyDither::new(true, Some(&bayer2()), TargetFormat::R5G6B5).unwrap();
        let g = d.glsl();
        assert!(g.contains("int[](0, 2, 3, 1)"), "{g}");
        assert!(g.contains("ivec2(floor(gl_FragCoord.xy)) % 2"), "{g}");
        assert!(g.contains("vec3(31.0, 63.0, 31.0)"), "{g}");
        assert!(g.contains("ts_px.y * 2 + ts_px.x], 4)"), "{g}");
    }
}
