//! Direct3D texture formats (`D3DFORMAT`) and their decoding into the
//! [`TextureImage`]s the stage machine samples.
//!
//! Decode rules (one rule per kind of channel, used by every format):
//! - **Unsigned n-bit channels → 8 bits:** `round(x·255/(2ⁿ−1))`, the
//!   value Vulkan's UNORM conversion gives (`x/(2ⁿ−1)`, Vulkan spec
//!   "Conversion from Normalized Fixed-Point to Floating-Point") rounded
//!   to the 8 bits texstage stores; DXVK samples these formats as Vulkan
//!   UNORM (`src/d3d9/d3d9_format.cpp`). 4-bit values become x·17, 1-bit
//!   values 0 or 255. Stored as RGBA8.
//! - **Missing channels:** X-formats and formats without alpha read
//!   alpha 1; `A8` reads (0, 0, 0, A); `L8` (L, L, L, 1); `A8L8` and
//!   `A4L4` (L, L, L, A) — DXVK's component swizzles in `d3d9_format.cpp`.
//! - **P8:** the index selects a 256-entry palette of `D3DCOLOR`s whose
//!   alpha byte is the `PALETTEENTRY`'s `peFlags` (MSDN
//!   "IDirect3DDevice9::SetPaletteEntries": since Direct3D 9 peFlags is
//!   the alpha of 8-bit palettised formats).
//! - **Signed n-bit channels → float:** `max(x/(2ⁿ⁻¹−1), −1)`, so −128
//!   and −127 both read −1.0 and 127 reads 1.0 (Vulkan SNORM conversion;
//!   DXVK's `snormalize` in `src/d3d9/shaders/d3d9_convert_common.h`;
//!   docs/sources.md d.13). Signed formats are float-stored
//!   (f16, [`TextureImage::from_f32`]) as DXVK converts them to
//!   `R16G16B16A16_SFLOAT`; channels a format lacks read 1 (V8U8 and
//!   V16U16 (U, V, 1, 1): DXVK swizzles ONE into B and A).
//! - **DXT1–5:** see [`crate::dxt`].

use crate::texture::TextureImage;

/// A Direct3D 9 texture format texstage decodes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum TextureFormat {
    /// 32-bit ARGB, 8 bits each.
    A8R8G8B8,
    /// 32-bit RGB, 8 bits each; the top byte is ignored.
    X8R8G8B8,
    /// 16-bit RGB 5:6:5.
    R5G6B5,
    /// 16-bit RGB 5:5:5; the top bit is ignored.
    X1R5G5B5,
    /// 16-bit ARGB 1:5:5:5.
    A1R5G5B5,
    /// 16-bit ARGB 4:4:4:4.
    A4R4G4B4,
    /// 8-bit RGB 3:3:2.
    R3G3B2,
    /// 8-bit alpha only.
    A8,
    /// 8-bit luminance.
    L8,
    /// 16-bit alpha and luminance, 8 bits each.
    A8L8,
    /// 8-bit alpha and luminance, 4 bits each.
    A4L4,
    /// 8-bit palette index.
    P8,
    /// S3TC colour with 1-bit alpha, 4×4 blocks of 8 bytes.
    Dxt1,
    /// DXT3 layout, colour premultiplied by alpha (decoded like DXT3).
    Dxt2,
    /// S3TC colour with explicit 4-bit alpha, 16-byte blocks.
    Dxt3,
    /// DXT5 layout, colour premultiplied by alpha (decoded like DXT5).
    Dxt4,
    /// S3TC colour with interpolated alpha, 16-byte blocks.
    Dxt5,
    /// 16-bit signed du (U) and dv (V), 8 bits each.
    V8U8,
    /// 16-bit signed 5-bit U and V with unsigned 6-bit luminance.
    L6V5U5,
    /// 32-bit signed 8-bit U and V with unsigned 8-bit luminance.
    X8L8V8U8,
    /// 32-bit signed U, V, W, Q, 8 bits each.
    Q8W8V8U8,
    /// 32-bit signed U and V, 16 bits each.
    V16U16,
}

/// `MAKEFOURCC(a, b, c, d)` as d3d9types.h defines it.
const fn fourcc(s: &[u8; 4]) -> u32 {
    (s[0] as u32) | ((s[1] as u32) << 8) | ((s[2] as u32) << 16) | ((s[3] as u32) << 24)
}

impl TextureFormat {
    /// Every format, in `D3DFORMAT` order.
    pub const ALL: [TextureFormat; 22] = [
        Self::A8R8G8B8,
        Self::X8R8G8B8,
        Self::R5G6B5,
        Self::X1R5G5B5,
        Self::A1R5G5B5,
        Self::A4R4G4B4,
        Self::R3G3B2,
        Self::A8,
        Self::P8,
        Self::L8,
        Self::A8L8,
        Self::A4L4,
        Self::V8U8,
        Self::L6V5U5,
        Self::X8L8V8U8,
        Self::Q8W8V8U8,
        Self::V16U16,
        Self::Dxt1,
        Self::Dxt2,
        Self::Dxt3,
        Self::Dxt4,
        Self::Dxt5,
    ];

    /// The name without the `D3DFMT_` prefix, as d3d9types.h spells it.
    pub fn name(self) -> &'static str {
        match self {
            Self::A8R8G8B8 => "A8R8G8B8",
            Self::X8R8G8B8 => "X8R8G8B8",
            Self::R5G6B5 => "R5G6B5",
            Self::X1R5G5B5 => "X1R5G5B5",
            Self::A1R5G5B5 => "A1R5G5B5",
            Self::A4R4G4B4 => "A4R4G4B4",
            Self::R3G3B2 => "R3G3B2",
            Self::A8 => "A8",
            Self::L8 => "L8",
            Self::A8L8 => "A8L8",
            Self::A4L4 => "A4L4",
            Self::P8 => "P8",
            Self::Dxt1 => "DXT1",
            Self::Dxt2 => "DXT2",
            Self::Dxt3 => "DXT3",
            Self::Dxt4 => "DXT4",
            Self::Dxt5 => "DXT5",
            Self::V8U8 => "V8U8",
            Self::L6V5U5 => "L6V5U5",
            Self::X8L8V8U8 => "X8L8V8U8",
            Self::Q8W8V8U8 => "Q8W8V8U8",
            Self::V16U16 => "V16U16",
        }
    }

    /// The `D3DFORMAT` value (d3d9types.h); DXTn are FOURCC codes.
    pub fn code(self) -> u32 {
        match self {
            Self::A8R8G8B8 => 21,
            Self::X8R8G8B8 => 22,
            Self::R5G6B5 => 23,
            Self::X1R5G5B5 => 24,
            Self::A1R5G5B5 => 25,
            Self::A4R4G4B4 => 26,
            Self::R3G3B2 => 27,
            Self::A8 => 28,
            Self::P8 => 41,
            Self::L8 => 50,
            Self::A8L8 => 51,
            Self::A4L4 => 52,
            Self::V8U8 => 60,
            Self::L6V5U5 => 61,
            Self::X8L8V8U8 => 62,
            Self::Q8W8V8U8 => 63,
            Self::V16U16 => 64,
            Self::Dxt1 => fourcc(b"DXT1"),
            Self::Dxt2 => fourcc(b"DXT2"),
            Self::Dxt3 => fourcc(b"DXT3"),
            Self::Dxt4 => fourcc(b"DXT4"),
            Self::Dxt5 => fourcc(b"DXT5"),
        }
    }

    /// Parses `"R5G6B5"` or `"D3DFMT_R5G6B5"`, case-insensitive.
    pub fn parse(name: &str) -> Option<TextureFormat> {
        let upper = name.trim().to_ascii_uppercase();
        let bare = upper.strip_prefix("D3DFMT_").unwrap_or(&upper);
        Self::ALL.into_iter().find(|f| f.name() == bare)
    }

    /// Bits per texel (DXT1: 4, DXT2–5: 8, averaged over a 4×4 block).
    pub fn bits_per_texel(self) -> u32 {
        match self {
            Self::A8R8G8B8 | Self::X8R8G8B8 | Self::X8L8V8U8 | Self::Q8W8V8U8 | Self::V16U16 => 32,
            Self::R5G6B5
            | Self::X1R5G5B5
            | Self::A1R5G5B5
            | Self::A4R4G4B4
            | Self::A8L8
            | Self::V8U8
            | Self::L6V5U5 => 16,
            Self::R3G3B2 | Self::A8 | Self::L8 | Self::A4L4 | Self::P8 => 8,
            Self::Dxt1 => 4,
            Self::Dxt2 | Self::Dxt3 | Self::Dxt4 | Self::Dxt5 => 8,
        }
    }

    /// Bytes per 4×4 block of a block-compressed format; `None` otherwise.
    pub fn block_bytes(self) -> Option<usize> {
        match self {
            Self::Dxt1 => Some(8),
            Self::Dxt2 | Self::Dxt3 | Self::Dxt4 | Self::Dxt5 => Some(16),
            _ => None,
        }
    }

    /// True for the signed (bump) formats, which decode to float storage.
    pub fn is_signed(self) -> bool {
        matches!(
            self,
            Self::V8U8 | Self::L6V5U5 | Self::X8L8V8U8 | Self::Q8W8V8U8 | Self::V16U16
        )
    }

    /// The largest packed texel value (`2^bits − 1`); `None` for block formats.
    pub fn max_texel(self) -> Option<u32> {
        if self.block_bytes().is_some() {
            return None;
        }
        Some(((1u64 << self.bits_per_texel()) - 1) as u32)
    }

    /// Decodes one packed texel (the format's bit layout, as d3d9types.h
    /// documents it most significant channel first) of a non-block format
    /// into RGBA: 8-bit values for unsigned formats, floats for signed
    /// ones. `palette` (`D3DCOLOR`s) is read by `P8` only; an index past
    /// its end reads opaque black (scene validation refuses such indices).
    /// Block formats decode through [`crate::dxt`]; here they read black.
    pub fn decode_texel(self, v: u32, palette: &[u32]) -> Texel {
        let field = |shift: u32, bits: u32| (v >> shift) & ((1u32 << bits) - 1);
        let u = |shift: u32, bits: u32| unorm8(field(shift, bits), bits);
        let s = |shift: u32, bits: u32| snorm(field(shift, bits), bits);
        let uf = |shift: u32, bits: u32| field(shift, bits) as f32 / ((1u32 << bits) - 1) as f32;
        match self {
            Self::A8R8G8B8 => Texel::Unorm([u(16, 8), u(8, 8), u(0, 8), u(24, 8)]),
            Self::X8R8G8B8 => Texel::Unorm([u(16, 8), u(8, 8), u(0, 8), 255]),
            Self::R5G6B5 => Texel::Unorm([u(11, 5), u(5, 6), u(0, 5), 255]),
            Self::X1R5G5B5 => Texel::Unorm([u(10, 5), u(5, 5), u(0, 5), 255]),
            Self::A1R5G5B5 => Texel::Unorm([u(10, 5), u(5, 5), u(0, 5), u(15, 1)]),
            Self::A4R4G4B4 => Texel::Unorm([u(8, 4), u(4, 4), u(0, 4), u(12, 4)]),
            Self::R3G3B2 => Texel::Unorm([u(5, 3), u(2, 3), u(0, 2), 255]),
            Self::A8 => Texel::Unorm([0, 0, 0, u(0, 8)]),
            Self::L8 => Texel::Unorm([u(0, 8), u(0, 8), u(0, 8), 255]),
            Self::A8L8 => Texel::Unorm([u(0, 8), u(0, 8), u(0, 8), u(8, 8)]),
            Self::A4L4 => Texel::Unorm([u(0, 4), u(0, 4), u(0, 4), u(4, 4)]),
            Self::P8 => {
                let c = palette.get(field(0, 8) as usize).copied().unwrap_or(0xff00_0000);
                Texel::Unorm(crate::color::unpack_d3dcolor(c))
            }
            Self::V8U8 => Texel::Float([s(0, 8), s(8, 8), 1.0, 1.0]),
            Self::L6V5U5 => Texel::Float([s(0, 5), s(5, 5), uf(10, 6), 1.0]),
            Self::X8L8V8U8 => Texel::Float([s(0, 8), s(8, 8), uf(16, 8), 1.0]),
            Self::Q8W8V8U8 => Texel::Float([s(0, 8), s(8, 8), s(16, 8), s(24, 8)]),
            Self::V16U16 => Texel::Float([s(0, 16), s(16, 16), 1.0, 1.0]),
            Self::Dxt1 | Self::Dxt2 | Self::Dxt3 | Self::Dxt4 | Self::Dxt5 => Texel::Unorm([0, 0, 0, 255]),
        }
    }

    /// Decodes `width`×`height` packed texels (row 0 first) of a
    /// non-block format; `palette` is for `P8`.
    pub fn decode_texels(self, width: u32, height: u32, texels: &[u32], palette: &[u32]) -> TextureImage {
        if self.is_signed() {
            let floats: Vec<[f32; 4]> = texels
                .iter()
                .map(|&v| match self.decode_texel(v, palette) {
                    Texel::Float(f) => f,
                    Texel::Unorm(b) => b.map(|c| f32::from(c) / 255.0),
                })
                .collect();
            return TextureImage::from_f32(width, height, &floats);
        }
        let rgba8 = texels
            .iter()
            .flat_map(|&v| match self.decode_texel(v, palette) {
                Texel::Unorm(b) => b,
                Texel::Float(f) => f.map(|c| (c.clamp(0.0, 1.0) * 255.0).round() as u8),
            })
            .collect();
        TextureImage {
            width,
            height,
            rgba8,
            rgba16f: Vec::new(),
        }
    }

    /// Packs an RGBA8 texel (as a PNG holds it) into this format, the way
    /// the card would store it: unsigned channels rounded to n bits
    /// (`round(c·(2ⁿ−1)/255)`), luminance from the red channel, signed
    /// formats reading the bytes as two's-complement U = R, V = G, L or
    /// W = B, Q = A (as [`TextureImage::bump_decoded`] reads a PNG bump
    /// map; 5-bit U/V are the top 5 bits, V16U16 rescales the signed
    /// byte). `None` for P8 and the block formats, which texstage does
    /// not quantise to.
    pub fn pack_rgba8(self, [r, g, b, a]: [u8; 4]) -> Option<u32> {
        let q = |c: u8, bits: u32| -> u32 {
            let m = (1u32 << bits) - 1;
            (u32::from(c) * m + 127) / 255
        };
        let (r32, g32, b32, a32) = (u32::from(r), u32::from(g), u32::from(b), u32::from(a));
        let s16 = |c: u8| -> u32 {
            let unit = (f32::from(c as i8) / 127.0).max(-1.0);
            u32::from((unit * 32767.0).round() as i16 as u16)
        };
        Some(match self {
            Self::A8R8G8B8 | Self::X8R8G8B8 => (a32 << 24) | (r32 << 16) | (g32 << 8) | b32,
            Self::R5G6B5 => (q(r, 5) << 11) | (q(g, 6) << 5) | q(b, 5),
            Self::X1R5G5B5 | Self::A1R5G5B5 => (q(a, 1) << 15) | (q(r, 5) << 10) | (q(g, 5) << 5) | q(b, 5),
            Self::A4R4G4B4 => (q(a, 4) << 12) | (q(r, 4) << 8) | (q(g, 4) << 4) | q(b, 4),
            Self::R3G3B2 => (q(r, 3) << 5) | (q(g, 3) << 2) | q(b, 2),
            Self::A8 => a32,
            Self::L8 => r32,
            Self::A8L8 => (a32 << 8) | r32,
            Self::A4L4 => (q(a, 4) << 4) | q(r, 4),
            Self::V8U8 => (g32 << 8) | r32,
            Self::L6V5U5 => ((b32 >> 2) << 10) | ((g32 >> 3) << 5) | (r32 >> 3),
            Self::X8L8V8U8 | Self::Q8W8V8U8 => (a32 << 24) | (b32 << 16) | (g32 << 8) | r32,
            Self::V16U16 => (s16(g) << 16) | s16(r),
            Self::P8 | Self::Dxt1 | Self::Dxt2 | Self::Dxt3 | Self::Dxt4 | Self::Dxt5 => return None,
        })
    }

    /// `image` (RGBA8, from a PNG) stored in this format and decoded back
    /// ([`Self::pack_rgba8`] then [`Self::decode_texels`]); `None` where
    /// `pack_rgba8` is, or for a float-stored image.
    pub fn quantise(self, image: &TextureImage) -> Option<TextureImage> {
        if image.is_float() {
            return None;
        }
        let packed: Option<Vec<u32>> = image
            .rgba8
            .chunks_exact(4)
            .map(|t| self.pack_rgba8([t[0], t[1], t[2], t[3]]))
            .collect();
        Some(self.decode_texels(image.width, image.height, &packed?, &[]))
    }
}

impl std::fmt::Display for TextureFormat {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// One decoded texel: 8-bit unsigned channels or signed floats.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Texel {
    /// R, G, B, A in 0..=255.
    Unorm([u8; 4]),
    /// R, G, B, A as floats (signed formats).
    Float([f32; 4]),
}

/// An unsigned `bits`-bit value expanded to 8 bits: `round(x·255/(2ⁿ−1))`
/// (Vulkan UNORM conversion rounded to 8 bits; see the module notes).
pub fn unorm8(x: u32, bits: u32) -> u8 {
    let m = (1u32 << bits) - 1;
    ((x.min(m) * 255 + m / 2) / m) as u8
}

/// A two's-complement `bits`-bit value as a float: `max(x/(2ⁿ⁻¹−1), −1)`
/// (Vulkan SNORM conversion; DXVK `snormalize`, d3d9_convert_common.h).
pub fn snorm(x: u32, bits: u32) -> f32 {
    let shift = 32 - bits;
    let signed = ((x << shift) as i32) >> shift;
    let range = ((1i32 << (bits - 1)) - 1) as f32;
    (signed as f32 / range).max(-1.0)
}

#[cfg(test)]
#[path = "format_tests.rs"]
mod tests;
