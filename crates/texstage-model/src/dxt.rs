//! DXT1–5 (S3TC, Vulkan BC1–3) block decoding to RGBA8.
//!
//! Block layout and palette rules follow the Khronos Data Format
//! Specification, "S3TC Compressed Texture Image Formats" (BC1–BC3):
//! - Colour block (8 bytes): `c0`, `c1` as little-endian R5G6B5, then 32
//!   bits of 2-bit indices, texel (x, y) at bit `2·(4y + x)`. `c0 > c1`
//!   (as integers) or any DXT2–5 block: four colours c0, c1,
//!   (2c0 + c1)/3, (c0 + 2c1)/3. `c0 ≤ c1` in DXT1: three colours c0, c1,
//!   (c0 + c1)/2 and index 3 transparent black (BC1 with alpha, which DXVK
//!   maps DXT1 to, `src/d3d9/d3d9_format.cpp`).
//! - DXT2/3 alpha (8 bytes before the colour block): 4 bits a texel, texel
//!   (x, y) at bit `4·(4y + x)`, expanded as x·17.
//! - DXT4/5 alpha (8 bytes before the colour block): `a0`, `a1`, then 48
//!   bits of 3-bit indices, texel (x, y) at bit `3·(4y + x)`. `a0 > a1`:
//!   a0, a1 and six steps `((7−k)·a0 + k·a1)/7`, k = 1..6; else a0, a1,
//!   four steps `((5−k)·a0 + k·a1)/5`, k = 1..4, then 0 and 255.
//! - DXT2 and DXT4 decode exactly like DXT3 and DXT5: Direct3D does not
//!   un-premultiply (DXVK maps them to BC2/BC3 too).
//!
//! Rounding: interpolated colours are computed exactly from the endpoint
//! values normalised per channel (x/31, x/63; Vulkan's BC decoding works
//! in float) and rounded once to 8 bits, half up; alpha steps likewise
//! from the 8-bit endpoints. Endpoints themselves expand as
//! [`crate::format::unorm8`] (`round(x·255/(2ⁿ−1))`).

use crate::format::{unorm8, TextureFormat};
use crate::texture::TextureImage;

/// `round(255·(w0·a + w1·b) / ((w0 + w1)·m))`, half up: a weighted mean of
/// two `m`-max channel values in 8 bits.
fn mix(a: u32, b: u32, w0: u32, w1: u32, m: u32) -> u8 {
    let num = 255 * (w0 * a + w1 * b);
    let den = (w0 + w1) * m;
    ((2 * num + den) / (2 * den)) as u8
}

/// The four RGBA colours of a colour block (`four` forces four-colour mode).
fn colour_palette(block: &[u8], four: bool) -> [[u8; 4]; 4] {
    let c0 = u32::from(u16::from_le_bytes([block[0], block[1]]));
    let c1 = u32::from(u16::from_le_bytes([block[2], block[3]]));
    let split = |c: u32| [(c >> 11) & 31, (c >> 5) & 63, c & 31];
    let (e0, e1) = (split(c0), split(c1));
    const MAX: [u32; 3] = [31, 63, 31];
    let end = |e: [u32; 3]| [unorm8(e[0], 5), unorm8(e[1], 6), unorm8(e[2], 5), 255];
    let step = |w0: u32, w1: u32| {
        let [r, g, b] = std::array::from_fn(|c| mix(e0[c], e1[c], w0, w1, MAX[c]));
        [r, g, b, 255]
    };
    if four || c0 > c1 {
        [end(e0), end(e1), step(2, 1), step(1, 2)]
    } else {
        [end(e0), end(e1), step(1, 1), [0, 0, 0, 0]]
    }
}

/// The 16 alpha values (texel order) of a DXT4/5 alpha block.
fn interpolated_alpha(block: &[u8]) -> [u8; 16] {
    let (a0, a1) = (u32::from(block[0]), u32::from(block[1]));
    let bits = block[2..8]
        .iter()
        .rev()
        .fold(0u64, |acc, &byte| (acc << 8) | u64::from(byte));
    let value = |k: u32| -> u8 {
        match k {
            0 => a0 as u8,
            1 => a1 as u8,
            _ if a0 > a1 => mix(a0, a1, 8 - k, k - 1, 255),
            2..=5 => mix(a0, a1, 6 - k, k - 1, 255),
            6 => 0,
            _ => 255,
        }
    };
    std::array::from_fn(|i| value(((bits >> (3 * i)) & 7) as u32))
}

/// The 16 RGBA texels (row-major within the block) of one block.
pub fn decode_block(format: TextureFormat, block: &[u8]) -> [[u8; 4]; 16] {
    let (alpha, colour): (Option<[u8; 16]>, &[u8]) = match format {
        TextureFormat::Dxt2 | TextureFormat::Dxt3 => {
            let a = std::array::from_fn(|i| ((block[i / 2] >> (4 * (i % 2))) & 15) * 17);
            (Some(a), &block[8..16])
        }
        TextureFormat::Dxt4 | TextureFormat::Dxt5 => (Some(interpolated_alpha(block)), &block[8..16]),
        _ => (None, &block[0..8]),
    };
    let palette = colour_palette(colour, alpha.is_some());
    let indices = u32::from_le_bytes([colour[4], colour[5], colour[6], colour[7]]);
    std::array::from_fn(|i| {
        let mut t = palette[((indices >> (2 * i)) & 3) as usize];
        if let Some(a) = alpha {
            t[3] = a[i];
        }
        t
    })
}

/// Decodes a `width`×`height` DXT image from its blocks (row-major,
/// `ceil(width/4)` a row, each `format.block_bytes()` long); texels of
/// partial edge blocks beyond the image are dropped. `None` when `format`
/// is not a block format or `blocks` is too short.
pub fn decode_blocks(format: TextureFormat, width: u32, height: u32, blocks: &[u8]) -> Option<TextureImage> {
    let size = format.block_bytes()?;
    let (bw, bh) = (width.div_ceil(4) as usize, height.div_ceil(4) as usize);
    if blocks.len() < bw * bh * size {
        return None;
    }
    let (w, h) = (width as usize, height as usize);
    let mut rgba8 = vec![0u8; w * h * 4];
    for by in 0..bh {
        for bx in 0..bw {
            let start = (by * bw + bx) * size;
            let texels = decode_block(format, &blocks[start..start + size]);
            for (i, t) in texels.iter().enumerate() {
                let (x, y) = (bx * 4 + i % 4, by * 4 + i / 4);
                if x < w && y < h {
                    let o = (y * w + x) * 4;
                    rgba8[o..o + 4].copy_from_slice(t);
                }
            }
        }
    }
    Some(TextureImage {
        width,
        height,
        rgba8,
        rgba16f: Vec::new(),
    })
}
