//! Decoded texture images as the stage machine sees them: RGBA, 8 bits a
//! channel for unsigned formats, f16 for signed (bump) ones.
//!
//! Unsigned texels are kept as integers (as the card stored them) so both
//! float and integer tiers read the same texels. Signed texels are stored
//! as `R16G16B16A16_SFLOAT` values (DXVK's conversion, docs/sources.md d.13),
//! already rounded to f16 so GPU and reference filter identical signed
//! values (Vulkan SNORM/float semantics: filter after decoding). [`mip_levels`] builds the box-filtered mip
//! chain that the GPU uploads and the reference samples, so both read the
//! same levels.

/// The largest width or height texstage accepts (Direct3D 9 cards of the
/// period stopped at 2048–4096; 8192 leaves headroom without letting a
/// 100000×100000 file exhaust memory).
pub const MAX_TEXTURE_DIMENSION: u32 = 8192;

/// An RGBA image, rows top to bottom, texel (0,0) at texture coordinate
/// (0,0): RGBA8 (`rgba8`) or RGBA16F (`rgba16f`), exactly one non-empty.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct TextureImage {
    /// Width in texels.
    pub width: u32,
    /// Height in texels.
    pub height: u32,
    /// `width * height * 4` bytes, R, G, B, A per texel (UNORM); empty
    /// for a float-stored image.
    pub rgba8: Vec<u8>,
    /// `width * height * 8` bytes, R, G, B, A f16 little-endian per texel;
    /// empty for an RGBA8 image.
    pub rgba16f: Vec<u8>,
}

impl TextureImage {
    /// A `width`×`height` image filled with one colour.
    pub fn solid(width: u32, height: u32, rgba: [u8; 4]) -> Self {
        let n = (width as usize) * (height as usize);
        Self {
            width,
            height,
            rgba8: rgba.repeat(n),
            rgba16f: Vec::new(),
        }
    }

    /// A float-stored image of `texels` (row 0 first), each value rounded
    /// to f16.
    pub fn from_f32(width: u32, height: u32, texels: &[[f32; 4]]) -> Self {
        let rgba16f = texels
            .iter()
            .flatten()
            .flat_map(|&c| crate::half::from_f32(c).to_le_bytes())
            .collect();
        Self {
            width,
            height,
            rgba8: Vec::new(),
            rgba16f,
        }
    }

    /// True when the texels are stored as f16 (`rgba16f`).
    pub fn is_float(&self) -> bool {
        !self.rgba16f.is_empty()
    }

    /// The texel bytes as uploaded: `rgba16f` when float-stored, else `rgba8`.
    pub fn bytes(&self) -> &[u8] {
        if self.is_float() {
            &self.rgba16f
        } else {
            &self.rgba8
        }
    }

    /// Texel (x, y) as floats: f16 values, or bytes / 255; `None` outside
    /// the stored data.
    pub fn texel_f32(&self, x: u32, y: u32) -> Option<[f32; 4]> {
        let i = (y as usize)
            .checked_mul(self.width as usize)?
            .checked_add(x as usize)?;
        if self.is_float() {
            let t = self.rgba16f.get(i.checked_mul(8)?..i.checked_mul(8)? + 8)?;
            Some(std::array::from_fn(|c| {
                crate::half::to_f32(u16::from_le_bytes([t[2 * c], t[2 * c + 1]]))
            }))
        } else {
            let t = self.rgba8.get(i.checked_mul(4)?..i.checked_mul(4)? + 4)?;
            Some(std::array::from_fn(|c| f32::from(t[c]) / 255.0))
        }
    }

    /// The image as a bump stage reads an RGBA8 texture of no declared
    /// format (`X8L8V8U8`-like): R = du and G = dv two's-complement signed
    /// bytes / 127 (−128 → −1, Vulkan SNORM), B = L and A unsigned / 255,
    /// float-stored so the signed values are what gets filtered. A float
    /// image is returned unchanged.
    pub fn bump_decoded(&self) -> TextureImage {
        if self.is_float() {
            return self.clone();
        }
        let snorm = |b: u8| (f32::from(b as i8) / 127.0).max(-1.0);
        let texels: Vec<[f32; 4]> = self
            .rgba8
            .chunks_exact(4)
            .map(|t| {
                [
                    snorm(t[0]),
                    snorm(t[1]),
                    f32::from(t[2]) / 255.0,
                    f32::from(t[3]) / 255.0,
                ]
            })
            .collect();
        TextureImage::from_f32(self.width, self.height, &texels)
    }

    /// The texel at (x, y); the caller keeps x < width and y < height.
    pub fn texel(&self, x: u32, y: u32) -> [u8; 4] {
        let i = ((y as usize) * (self.width as usize) + x as usize) * 4;
        [
            self.rgba8[i],
            self.rgba8[i + 1],
            self.rgba8[i + 2],
            self.rgba8[i + 3],
        ]
    }
}

/// The mip levels below `image`: level 1 (half size, rounded down, at
/// least 1) down to 1×1, each a box filter of the level above (the mean of
/// each 2×2 block, or 2×1 / 1×2 once one side is 1; on an odd side the last
/// row or column is left out). RGBA8 means are rounded to nearest;
/// float-stored (signed) images average their values and round to f16.
pub fn mip_levels(image: &TextureImage) -> Vec<TextureImage> {
    let mut levels: Vec<TextureImage> = Vec::new();
    loop {
        let above = levels.last().unwrap_or(image);
        if (above.width <= 1 && above.height <= 1) || above.width == 0 || above.height == 0 {
            return levels;
        }
        let next = half(above);
        levels.push(next);
    }
}

/// `image` followed by its [`mip_levels`]: the whole chain, level 0 first.
pub fn mip_chain(image: &TextureImage) -> Vec<TextureImage> {
    let mut chain = vec![image.clone()];
    chain.extend(mip_levels(image));
    chain
}

fn half(above: &TextureImage) -> TextureImage {
    let (w, h) = ((above.width / 2).max(1), (above.height / 2).max(1));
    let (sx, sy) = (u32::from(above.width > 1) + 1, u32::from(above.height > 1) + 1);
    let n = i32::try_from(sx * sy).unwrap_or(1);
    let mut means: Vec<[f32; 4]> = Vec::new();
    let mut rgba8 = Vec::new();
    for y in 0..h {
        for x in 0..w {
            let mut sum = [0i32; 4];
            let mut fsum = [0f64; 4];
            for dy in 0..sy {
                for dx in 0..sx {
                    let (tx, ty) = (x * sx + dx, y * sy + dy);
                    if above.is_float() {
                        let t = above.texel_f32(tx, ty).unwrap_or([0.0; 4]);
                        for c in 0..4 {
                            fsum[c] += f64::from(t[c]);
                        }
                    } else {
                        let i = ((ty as usize) * (above.width as usize) + tx as usize) * 4;
                        let t = above.rgba8.get(i..i + 4).unwrap_or(&[0; 4]);
                        for c in 0..4 {
                            sum[c] += i32::from(t[c]);
                        }
                    }
                }
            }
            if above.is_float() {
                means.push(fsum.map(|t| (t / f64::from(n)) as f32));
            } else {
                // Round half up, as a box filter in integers does.
                rgba8.extend(sum.map(|total| ((total + n / 2) / n).clamp(0, 255) as u8));
            }
        }
    }
    if above.is_float() {
        return TextureImage::from_f32(w, h, &means);
    }
    TextureImage {
        width: w,
        height: h,
        rgba8,
        rgba16f: Vec::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mip_levels_halve_down_to_one_texel() {
        let img = TextureImage::solid(8, 2, [10, 20, 30, 40]);
        let sizes: Vec<(u32, u32)> = mip_levels(&img).iter().map(|l| (l.width, l.height)).collect();
        assert_eq!(sizes, [(4, 1), (2, 1), (1, 1)]);
        assert!(mip_levels(&TextureImage::solid(1, 1, [0; 4])).is_empty());
        assert_eq!(mip_chain(&img).len(), 4);
    }

    #[test]
    fn box_filter_averages_and_rounds() {
        let img = TextureImage {
            width: 2,
            height: 2,
            rgba8: [[0, 255, 1, 0], [255, 255, 2, 0], [0, 0, 2, 0], [255, 0, 2, 255]].concat(),
            rgba16f: Vec::new(),
        };
        let l1 = &mip_levels(&img)[0];
        // (0+255+0+255)/4 = 127.5 -> 128; (1+2+2+2)/4 = 1.75 -> 2; 255/4 = 63.75 -> 64.
        assert_eq!(l1.rgba8, [128, 128, 2, 64]);
    }

    #[test]
    fn float_images_average_signed_values() {
        // du = +127 and -127 (0x81) average to 0, not to 0x80 (= -128).
        let img = TextureImage {
            width: 2,
            height: 1,
            rgba8: [[0x7f, 0x81, 200, 0], [0x81, 0x81, 100, 0]].concat(),
            rgba16f: Vec::new(),
        }
        .bump_decoded();
        let l1 = &mip_levels(&img)[0];
        assert!(l1.is_float());
        let t = l1.texel_f32(0, 0).unwrap();
        assert_eq!(t[0], 0.0);
        assert_eq!(t[1], crate::half::round(-1.0));
        let r = crate::half::round;
        assert_eq!(t[2], r((r(200.0 / 255.0) + r(100.0 / 255.0)) / 2.0));
    }

    #[test]
    fn bump_decode_reads_twos_complement() {
        let img = TextureImage {
            width: 4,
            height: 1,
            rgba8: [
                [0x7f, 0x80, 255, 0],
                [0x81, 0, 0, 255],
                [0xf0, 0x0f, 1, 1],
                [0xff, 1, 0, 0],
            ]
            .concat(),
            rgba16f: Vec::new(),
        }
        .bump_decoded();
        let r = crate::half::round;
        assert_eq!(img.texel_f32(0, 0), Some([1.0, -1.0, 1.0, 0.0]));
        assert_eq!(img.texel_f32(1, 0), Some([-1.0, 0.0, 0.0, 1.0]));
        assert_eq!(
            img.texel_f32(2, 0),
            Some([r(-16.0 / 127.0), r(15.0 / 127.0), r(1.0 / 255.0), r(1.0 / 255.0)])
        );
        assert_eq!(img.texel_f32(3, 0).map(|t| t[0]), Some(r(-1.0 / 127.0)));
        assert_eq!(img.texel_f32(4, 0), None);
        assert_eq!(img.bytes().len(), 32);
    }

    #[test]
    fn malformed_images_do_not_panic() {
        let img = TextureImage {
            width: 4,
            height: 4,
            rgba8: vec![1; 8],
            rgba16f: Vec::new(),
        };
        assert_eq!(mip_levels(&img).len(), 2);
    }
}
