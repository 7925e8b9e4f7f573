//! Cube textures: six square faces in Direct3D's `D3DCUBEMAP_FACES` order
//! (+X, −X, +Y, −Y, +Z, −Z), each stored top row first, and the generated
//! normalisation cube map.
//!
//! The faces are Vulkan's cube layers 0–5 in the same order and
//! orientation (texstage-reference `cube.rs` has the face table). The stage
//! machine sees a cube as one [`TextureImage`] with the faces stacked top
//! to bottom ([`CubeTexture::stacked`]): what the GPU uploads as six
//! layers and what the reference samples.

use crate::texture::TextureImage;

/// The faces in `D3DCUBEMAP_FACES` order.
pub const FACE_NAMES: [&str; 6] = ["+x", "-x", "+y", "-y", "+z", "-z"];

/// A cube texture: six `size`×`size` faces.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CubeTexture {
    /// The edge length of each face, in texels.
    pub size: u32,
    /// +X, −X, +Y, −Y, +Z, −Z.
    pub faces: [TextureImage; 6],
}

/// Why six images do not make a cube.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum CubeError {
    /// A face is not square or not the size of the first.
    #[error(
        "cube face {face} is {width}x{height}; every face must be square and {size}x{size} like face +x"
    )]
    FaceSize {
        /// The face's name (`+x` …).
        face: &'static str,
        /// Its width.
        width: u32,
        /// Its height.
        height: u32,
        /// The first face's size.
        size: u32,
    },
}

impl CubeTexture {
    /// Checks that the faces are square and of one size.
    pub fn new(faces: [TextureImage; 6]) -> Result<Self, CubeError> {
        let size = faces[0].width;
        for (face, img) in FACE_NAMES.iter().zip(&faces) {
            if img.width != size || img.height != size || size == 0 {
                return Err(CubeError::FaceSize {
                    face,
                    width: img.width,
                    height: img.height,
                    size,
                });
            }
        }
        Ok(Self { size, faces })
    }

    /// The six faces stacked top to bottom: `size` wide, `6 × size` high.
    pub fn stacked(&self) -> TextureImage {
        let mut out = TextureImage {
            width: self.size,
            height: 6 * self.size,
            rgba8: Vec::new(),
            rgba16f: Vec::new(),
        };
        for f in &self.faces {
            out.rgba8.extend_from_slice(&f.rgba8);
            out.rgba16f.extend_from_slice(&f.rgba16f);
        }
        out
    }

    /// The normalisation cube map of Kilgard's "A Practical and Robust
    /// Bump-mapping Technique" (appendix code; docs/sources.md h.1, "The normalisation
    /// cube map"): the texel centred at face coordinates (s, t) holds the
    /// unit vector of the direction that hits it, encoded 128 + 127·v per
    /// component (alpha 255), so DOTPRODUCT3 reads it back as a signed unit
    /// vector. The direction is the inverse of the face table in the module
    /// notes, e.g. +X: (1, −tc, −sc) with sc, tc = 2·(i + 0.5)/size − 1.
    pub fn normalization(size: u32) -> Self {
        let size = size.max(1);
        let faces = std::array::from_fn(|face| {
            let mut rgba8 = Vec::with_capacity((size * size * 4) as usize);
            for y in 0..size {
                for x in 0..size {
                    let sc = 2.0 * (x as f64 + 0.5) / f64::from(size) - 1.0;
                    let tc = 2.0 * (y as f64 + 0.5) / f64::from(size) - 1.0;
                    let d = face_direction(face, sc, tc);
                    let len = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
                    for c in d {
                        rgba8.push((128.0 + 127.0 * c / len).round().clamp(0.0, 255.0) as u8);
                    }
                    rgba8.push(255);
                }
            }
            TextureImage {
                width: size,
                height: size,
                rgba8,
                rgba16f: Vec::new(),
            }
        });
        Self { size, faces }
    }
}

/// The mip levels below a stacked cube `image` (six `size`×`size` faces,
/// [`CubeTexture::stacked`]): level 1 down to 1×1 faces, each level six
/// stacked faces, every face box-filtered on its own by
/// [`crate::texture::mip_levels`] (no texel of one face leaks into another).
/// Empty for an image that is not six stacked square faces.
pub fn cube_mip_levels(image: &TextureImage) -> Vec<TextureImage> {
    let size = image.width;
    if size == 0 || image.height != 6 * size {
        return Vec::new();
    }
    let texels = (size as usize).pow(2);
    // One face's bytes: 4 per RGBA8 texel, 8 per RGBA16F texel.
    let face_bytes = |bytes: &[u8], per_texel: usize, f: usize| {
        let n = texels * per_texel;
        bytes.get(f * n..(f + 1) * n).unwrap_or(&[]).to_vec()
    };
    let face_chains: Vec<Vec<TextureImage>> = (0..6)
        .map(|f| {
            let face = TextureImage {
                width: size,
                height: size,
                rgba8: face_bytes(&image.rgba8, 4, f),
                rgba16f: face_bytes(&image.rgba16f, 8, f),
            };
            crate::texture::mip_levels(&face)
        })
        .collect();
    (0..face_chains[0].len())
        .map(|level| {
            let faces: [TextureImage; 6] = std::array::from_fn(|f| face_chains[f][level].clone());
            CubeTexture {
                size: faces[0].width,
                faces,
            }
            .stacked()
        })
        .collect()
}

/// The (unnormalised) direction through face coordinates (sc, tc) in
/// −1..1 of `face`: the inverse of the Vulkan face-selection table.
pub fn face_direction(face: usize, sc: f64, tc: f64) -> [f64; 3] {
    match face {
        0 => [1.0, -tc, -sc],
        1 => [-1.0, -tc, sc],
        2 => [sc, 1.0, tc],
        3 => [sc, -1.0, -tc],
        4 => [sc, -tc, 1.0],
        _ => [-sc, -tc, -1.0],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normalization_cube_encodes_the_axis_at_face_centres() {
        // 3x3 faces: the centre texel (1, 1) is the face's axis.
        let c = CubeTexture::normalization(3);
        let centre = |f: usize| c.faces[f].texel(1, 1);
        assert_eq!(centre(0), [255, 128, 128, 255]);
        assert_eq!(centre(1), [1, 128, 128, 255]);
        assert_eq!(centre(3), [128, 1, 128, 255]);
        assert_eq!(centre(5), [128, 128, 1, 255]);
        // +X top-left texel: sc = tc = -2/3 -> (1, 2/3, 2/3)/|.| = (0.728, 0.485, 0.485).
        let t = c.faces[0].texel(0, 0);
        assert_eq!(t, [220, 190, 190, 255]);
    }

    #[test]
    fn cube_mip_levels_filter_each_face_alone() {
        // 2x2 faces, face f's texels are red 10 f + (0, 4, 8, 12): level 1
        // is 1x1 per face holding the face's own mean, 10 f + 6.
        let faces = std::array::from_fn(|f| {
            let mut t = TextureImage::solid(2, 2, [0; 4]);
            t.rgba8 = (0..4u8).flat_map(|i| [10 * f as u8 + 4 * i, 0, 0, 255]).collect();
            t
        });
        let levels = cube_mip_levels(&CubeTexture::new(faces).unwrap().stacked());
        assert_eq!(levels.len(), 1);
        assert_eq!((levels[0].width, levels[0].height), (1, 6));
        for f in 0..6u32 {
            assert_eq!(levels[0].texel(0, f), [10 * f as u8 + 6, 0, 0, 255]);
        }
        // 8x8 faces: 4, 2, 1.
        let big = CubeTexture::normalization(8).stacked();
        let sizes: Vec<(u32, u32)> = cube_mip_levels(&big)
            .iter()
            .map(|l| (l.width, l.height))
            .collect();
        assert_eq!(sizes, [(4, 24), (2, 12), (1, 6)]);
        assert!(cube_mip_levels(&TextureImage::solid(2, 3, [0; 4])).is_empty());
    }

    #[test]
    fn stacked_faces_and_size_checks() {
        let faces = std::array::from_fn(|i| TextureImage::solid(2, 2, [i as u8, 0, 0, 255]));
        let c = CubeTexture::new(faces).unwrap();
        let s = c.stacked();
        assert_eq!((s.width, s.height), (2, 12));
        assert_eq!(s.texel(1, 11), [5, 0, 0, 255]);
        let mut bad: [TextureImage; 6] = std::array::from_fn(|_| TextureImage::solid(2, 2, [0; 4]));
        bad[3] = TextureImage::solid(2, 3, [0; 4]);
        let e = CubeTexture::new(bad).unwrap_err().to_string();
        assert!(e.contains("-y") && e.contains("2x3"), "{e}");
    }
}
