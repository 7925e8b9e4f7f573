//! Render-target formats: the colour attachment's Vulkan format and the
//! conversions between its bytes and the RGBA8 rows callers exchange.
//!
//! 16-bit targets (`R5G6B5_UNORM_PACK16`, `A1R5G5B5_UNORM_PACK16`, the
//! Vulkan formats of Direct3D's R5G6B5 and A1R5G5B5 / X1R5G5B5) are read
//! back and expanded to 8 bits per channel by round(v · 255 / (2ⁿ − 1)),
//! which is exact for every n-bit value; 8-bit values going in (a later
//! pass's initial contents) are packed by round(c · (2ⁿ − 1) / 255). A
//! channel the format lacks reads as 255 (alpha of R5G6B5).
//!
//! `R8G8B8A8_UINT` (a framebuffer's levels, written by a shader that
//! quantises itself) goes in and out as its bytes, unconverted.

use ash::vk;

pub use crate::types::TargetFormat;

impl TargetFormat {
    pub(crate) fn vk(self) -> vk::Format {
        match self {
            TargetFormat::Rgba8Unorm => vk::Format::R8G8B8A8_UNORM,
            TargetFormat::R5G6B5Unorm => vk::Format::R5G6B5_UNORM_PACK16,
            TargetFormat::A1R5G5B5Unorm => vk::Format::A1R5G5B5_UNORM_PACK16,
            TargetFormat::Rgba8Uint => vk::Format::R8G8B8A8_UINT,
        }
    }

    /// True for the integer target (`R8G8B8A8_UINT`): no blending, a
    /// uint clear value.
    pub fn is_integer(self) -> bool {
        self == TargetFormat::Rgba8Uint
    }

    /// Bytes per pixel in the attachment.
    pub fn bytes_per_pixel(self) -> usize {
        match self {
            TargetFormat::Rgba8Unorm | TargetFormat::Rgba8Uint => 4,
            TargetFormat::R5G6B5Unorm | TargetFormat::A1R5G5B5Unorm => 2,
        }
    }

    /// (bits, shift) of r, g, b, a in a 16-bit texel; `None` for RGBA8.
    fn fields(self) -> Option<[(u32, u32); 4]> {
        match self {
            TargetFormat::Rgba8Unorm | TargetFormat::Rgba8Uint => None,
            TargetFormat::R5G6B5Unorm => Some([(5, 11), (6, 5), (5, 0), (0, 0)]),
            TargetFormat::A1R5G5B5Unorm => Some([(5, 10), (5, 5), (5, 0), (1, 15)]),
        }
    }

    /// The attachment's bytes as RGBA8 rows.
    pub fn expand(self, bytes: &[u8]) -> Vec<u8> {
        let Some(fields) = self.fields() else {
            return bytes.to_vec();
        };
        bytes
            .chunks_exact(2)
            .flat_map(|t| {
                let v = u32::from(u16::from_le_bytes([t[0], t[1]]));
                fields.map(|(bits, shift)| {
                    if bits == 0 {
                        return 255;
                    }
                    let max = (1 << bits) - 1;
                    (((v >> shift) & max) * 255 * 2 + max) / (2 * max)
                } as u8)
            })
            .collect()
    }

    /// RGBA8 rows as the attachment's bytes.
    pub fn pack(self, rgba8: &[u8]) -> Vec<u8> {
        let Some(fields) = self.fields() else {
            return rgba8.to_vec();
        };
        rgba8
            .chunks_exact(4)
            .flat_map(|p| {
                let v = fields.iter().zip(p).fold(0u32, |acc, (&(bits, shift), &c)| {
                    let max = (1u32 << bits) - 1;
                    acc | (((u32::from(c) * max * 2 + 255) / 510) << shift)
                });
                (v as u16).to_le_bytes()
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sixteen_bit_values_round_trip_and_round_to_nearest() {
        for f in [TargetFormat::R5G6B5Unorm, TargetFormat::A1R5G5B5Unorm] {
            for v in 0..=u16::MAX {
                let bytes = v.to_le_bytes();
                let rgba = f.expand(&bytes);
                let back = f.pack(&rgba);
                // R5G6B5 has no alpha; A1R5G5B5 uses every bit.
                assert_eq!(back, bytes, "{f:?} {v:#06x} -> {rgba:?}");
            }
        }
        // 5 bits: 16 -> round(16 * 255 / 31) = 132; 6 bits: 1 -> 4.
        let red16 = TargetFormat::R5G6B5Unorm.expand(&(16u16 << 11 | 1 << 5).to_le_bytes());
        assert_eq!(red16, [132, 4, 0, 255]);
        // 128 -> round(128 * 31 / 255) = 16 (15.56); 127 -> 15 (15.44).
        assert_eq!(
            TargetFormat::R5G6B5Unorm.pack(&[128, 0, 0, 255]),
            (16u16 << 11).to_le_bytes()
        );
        assert_eq!(
            TargetFormat::R5G6B5Unorm.pack(&[127, 0, 0, 255]),
            (15u16 << 11).to_le_bytes()
        );
    }
}
