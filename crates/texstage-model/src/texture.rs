//! Decoded texture images as the stage machine sees them: RGBA, 8 bits a channel.
//!
//! Kept as integers (as the card stored them) so both float and integer
//! tiers read the same texels.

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
