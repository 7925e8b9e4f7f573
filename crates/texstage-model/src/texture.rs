//! Decoded texture images as the stage machine sees them: RGBA, 8 bits a channel.
//!
//! Kept as integers (as the card stored them) so both float and integer
//! tiers read the same texels. [`mip_levels`] builds the box-filtered mip
//! chain that the GPU uploads and the reference samples, so both read the
//! same levels.

/// The largest width or height texstage accepts (Direct3D 9 cards of the
/// period stopped at 2048–4096; 8192 leaves headroom without letting a
/// 100000×100000 file exhaust memory).
pub const MAX_TEXTURE_DIMENSION: u32 = 8192;

/// An RGBA8 image, rows top to bottom, texel (0,0) at texture coordinate (0,0).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TextureImage {
    /// Width in texels.
    pub width: u32,
    /// Height in texels.
    pub height: u32,
    /// `width * height * 4` bytes, R, G, B, A per texel.
    pub rgba8: Vec<u8>,
}

impl TextureImage {
    /// A `width`×`height` image filled with one colour.
    pub fn solid(width: u32, height: u32, rgba: [u8; 4]) -> Self {
        let n = (width as usize) * (height as usize);
        Self {
            width,
            height,
            rgba8: rgba.repeat(n),
        }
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
/// row or column is left out), rounded to nearest. With `signed_rg`, red
/// and green are averaged as signed bytes (the `V8U8` du/dv of a bump map)
/// and blue and alpha as unsigned ones.
pub fn mip_levels(image: &TextureImage, signed_rg: bool) -> Vec<TextureImage> {
    let mut levels: Vec<TextureImage> = Vec::new();
    loop {
        let above = levels.last().unwrap_or(image);
        if (above.width <= 1 && above.height <= 1) || above.width == 0 || above.height == 0 {
            return levels;
        }
        let next = half(above, signed_rg);
        levels.push(next);
    }
}

/// `image` followed by its [`mip_levels`]: the whole chain, level 0 first.
pub fn mip_chain(image: &TextureImage, signed_rg: bool) -> Vec<TextureImage> {
    let mut chain = vec![image.clone()];
    chain.extend(mip_levels(image, signed_rg));
    chain
}

fn half(above: &TextureImage, signed_rg: bool) -> TextureImage {
    let (w, h) = ((above.width / 2).max(1), (above.height / 2).max(1));
    let (sx, sy) = (u32::from(above.width > 1) + 1, u32::from(above.height > 1) + 1);
    let n = i32::try_from(sx * sy).unwrap_or(1);
    let texel = |x: u32, y: u32| -> [u8; 4] {
        let i = ((y as usize) * (above.width as usize) + x as usize) * 4;
        above
            .rgba8
            .get(i..i + 4)
            .map_or([0; 4], |t| [t[0], t[1], t[2], t[3]])
    };
    let mut rgba8 = Vec::with_capacity((w as usize) * (h as usize) * 4);
    for y in 0..h {
        for x in 0..w {
            let mut sum = [0i32; 4];
            for dy in 0..sy {
                for dx in 0..sx {
                    let t = texel(x * sx + dx, y * sy + dy);
                    for c in 0..4 {
                        sum[c] += if signed_rg && c < 2 {
                            i32::from(t[c] as i8)
                        } else {
                            i32::from(t[c])
                        };
                    }
                }
            }
            for (c, total) in sum.into_iter().enumerate() {
                // Round half away from zero, as a box filter in integers does.
                let mean = if total >= 0 {
                    (total + n / 2) / n
                } else {
                    (total - n / 2) / n
                };
                rgba8.push(if signed_rg && c < 2 {
                    mean.clamp(-128, 127) as i8 as u8
                } else {
                    mean.clamp(0, 255) as u8
                });
            }
        }
    }
    TextureImage {
        width: w,
        height: h,
        rgba8,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mip_levels_halve_down_to_one_texel() {
        let img = TextureImage::solid(8, 2, [10, 20, 30, 40]);
        let sizes: Vec<(u32, u32)> = mip_levels(&img, false)
            .iter()
            .map(|l| (l.width, l.height))
            .collect();
        assert_eq!(sizes, [(4, 1), (2, 1), (1, 1)]);
        assert!(mip_levels(&TextureImage::solid(1, 1, [0; 4]), false).is_empty());
        assert_eq!(mip_chain(&img, false).len(), 4);
    }

    #[test]
    fn box_filter_averages_and_rounds() {
        let img = TextureImage {
            width: 2,
            height: 2,
            rgba8: [[0, 255, 1, 0], [255, 255, 2, 0], [0, 0, 2, 0], [255, 0, 2, 255]].concat(),
        };
        let l1 = &mip_levels(&img, false)[0];
        // (0+255+0+255)/4 = 127.5 -> 128; (1+2+2+2)/4 = 1.75 -> 2; 255/4 = 63.75 -> 64.
        assert_eq!(l1.rgba8, [128, 128, 2, 64]);
    }

    #[test]
    fn signed_rg_averages_as_twos_complement() {
        // du = +127 and -127 (0x81) average to 0, not to 0x80 (= -128).
        let img = TextureImage {
            width: 2,
            height: 1,
            rgba8: [[0x7f, 0x81, 200, 0], [0x81, 0x81, 100, 0]].concat(),
        };
        assert_eq!(mip_levels(&img, true)[0].rgba8, [0, 0x81, 150, 0]);
        assert_eq!(mip_levels(&img, false)[0].rgba8, [128, 129, 150, 0]);
    }

    #[test]
    fn malformed_images_do_not_panic() {
        let img = TextureImage {
            width: 4,
            height: 4,
            rgba8: vec![1; 8],
        };
        assert_eq!(mip_levels(&img, false).len(), 2);
    }
}
