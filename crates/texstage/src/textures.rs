//! Loads the textures a scene binds: PNG files decoded to RGBA8, with the
//! size checked from the header before anything is decoded, so a
//! 100000×100000 file is refused instead of exhausting memory.

use std::path::{Path, PathBuf};

use texstage_model::cube::{CubeError, CubeTexture};
use texstage_model::scene::Scene;
use texstage_model::scene_cube::CubeSource;
use texstage_model::scene_texture::TextureSource;
use texstage_model::texture::{TextureImage, MAX_TEXTURE_DIMENSION};

/// A texture could not be loaded.
#[derive(Debug, thiserror::Error)]
pub enum TextureError {
    /// The file is missing or unreadable.
    #[error("{path}: cannot open texture for stage {stage}: {source}\n  help: check the path in {named_in} (paths are relative to that file)")]
    Open {
        /// The texture file.
        path: PathBuf,
        /// Which stage binds it.
        stage: usize,
        /// The file that named it.
        named_in: String,
        /// The error.
        source: std::io::Error,
    },
    /// The file is not a decodable image.
    #[error("{path}: texture for stage {stage} is not a readable image: {message}\n  help: texstage reads PNG files")]
    Decode {
        /// The texture file.
        path: PathBuf,
        /// Which stage binds it.
        stage: usize,
        /// The decoder's message.
        message: String,
    },
    /// Six faces that do not make a cube.
    #[error("{path}: the cube for stage {stage} is malformed: {error}\n  help: cube faces are square PNG files of one size")]
    Cube {
        /// The first face's file.
        path: PathBuf,
        /// Which stage binds it.
        stage: usize,
        /// What is wrong.
        error: CubeError,
    },
    /// The image is empty or too large.
    #[error("{path}: texture for stage {stage} is {width}x{height}; texstage accepts 1..={max} per side\n  help: scale the image down")]
    Size {
        /// The texture file.
        path: PathBuf,
        /// Which stage binds it.
        stage: usize,
        /// Width from the header.
        width: u32,
        /// Height from the header.
        height: u32,
        /// The limit.
        max: u32,
    },
}

/// Loads a scene's cube for `stage`: six PNG faces (square, one size;
/// paths relative to `base`) or a generated cube, returned stacked
/// ([`CubeTexture::stacked`]).
pub fn load_cube(
    source: &CubeSource,
    base: &Path,
    stage: usize,
    named_in: &str,
) -> Result<TextureImage, TextureError> {
    let cube = match source {
        CubeSource::Normalization(size) => CubeTexture::normalization(*size),
        CubeSource::Files(paths) => {
            let mut faces = Vec::with_capacity(6);
            for p in paths {
                faces.push(load_texture(&base.join(p), stage, named_in)?);
            }
            let faces: [TextureImage; 6] = faces.try_into().unwrap_or_else(|_| unreachable!("six paths"));
            CubeTexture::new(faces).map_err(|error| TextureError::Cube {
                path: base.join(&paths[0]),
                stage,
                error,
            })?
        }
    };
    Ok(cube.stacked())
}

/// Loads `path` as RGBA8; `stage` and `named_in` go into errors.
pub fn load_texture(path: &Path, stage: usize, named_in: &str) -> Result<TextureImage, TextureError> {
    let open_err = |source| TextureError::Open {
        path: path.to_path_buf(),
        stage,
        named_in: named_in.to_string(),
        source,
    };
    let decode_err = |e: image::ImageError| TextureError::Decode {
        path: path.to_path_buf(),
        stage,
        message: e.to_string(),
    };
    // Opened twice: the first reader only reads the header, so the size is
    // checked before anything is decoded.
    let reader = || image::ImageReader::open(path)?.with_guessed_format();
    let (width, height) = reader()
        .map_err(open_err)?
        .into_dimensions()
        .map_err(decode_err)?;
    if width == 0 || height == 0 || width > MAX_TEXTURE_DIMENSION || height > MAX_TEXTURE_DIMENSION {
        return Err(TextureError::Size {
            path: path.to_path_buf(),
            stage,
            width,
            height,
            max: MAX_TEXTURE_DIMENSION,
        });
    }
    let image = reader()
        .map_err(open_err)?
        .decode()
        .map_err(decode_err)?
        .into_rgba8();
    Ok(TextureImage {
        width,
        height,
        rgba8: image.into_raw(),
        rgba16f: Vec::new(),
    })
}

/// True when the PNG at `path` has an alpha channel (RGBA, grey with
/// alpha, or a palette or colour with transparency, which the decoder
/// expands to alpha): read from the header, nothing decoded.
pub fn png_has_alpha(path: &Path, stage: usize, named_in: &str) -> Result<bool, TextureError> {
    use image::ImageDecoder as _;
    let decode_err = |e: image::ImageError| TextureError::Decode {
        path: path.to_path_buf(),
        stage,
        message: e.to_string(),
    };
    let reader = image::ImageReader::open(path)
        .and_then(image::ImageReader::with_guessed_format)
        .map_err(|source| TextureError::Open {
            path: path.to_path_buf(),
            stage,
            named_in: named_in.to_string(),
            source,
        })?;
    Ok(reader
        .into_decoder()
        .map_err(decode_err)?
        .color_type()
        .has_alpha())
}

/// The image of one scene texture entry: an inline texture as decoded, or
/// a PNG (relative to the scene file) quantised to the entry's format
/// when it names one.
pub fn load_scene_texture(
    scene: &Scene,
    stage: usize,
    source: &TextureSource,
) -> Result<TextureImage, TextureError> {
    match source {
        TextureSource::Inline { image, .. } => Ok(image.clone()),
        TextureSource::Cube(cube) => {
            load_cube(cube, &scene.base_dir, stage, &scene.file.display().to_string())
        }
        TextureSource::File { path, format } => {
            let image = load_texture(
                &scene.base_dir.join(path),
                stage,
                &scene.file.display().to_string(),
            )?;
            // Scene validation only lets through formats a PNG quantises to.
            Ok(format.and_then(|f| f.quantise(&image)).unwrap_or(image))
        }
    }
}

/// Which channels of the framebuffer a PNG keeps.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum PngChannels {
    /// What the screen showed: red, green and blue. A monitor never showed
    /// the framebuffer's alpha, and an image viewer that honours it would
    /// wash out a picture whose alpha is a by-product (DOT3's N·L in alpha).
    #[default]
    Rgb,
    /// The framebuffer as stored, alpha included (`texstage render --alpha`).
    Rgba,
}

/// `rgba8` with only the channels `channels` keeps, as the PNG stores them.
pub fn png_pixels(rgba8: &[u8], channels: PngChannels) -> Vec<u8> {
    match channels {
        PngChannels::Rgba => rgba8.to_vec(),
        PngChannels::Rgb => rgba8.chunks_exact(4).flat_map(|p| [p[0], p[1], p[2]]).collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scene(body: &str) -> Scene {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/x.toml");
        Scene::parse(&format!("setup = \"dot3.tss\"\n{body}"), &dir).unwrap_or_else(|e| panic!("{e}"))
    }

    #[test]
    fn png_with_a_format_is_quantised_to_it() {
        let s = scene("[textures.0]\nfile = \"textures/bricks.png\"\nformat = \"A4R4G4B4\"\n");
        let (stage, source) = &s.texture_sources[0];
        let img = load_scene_texture(&s, *stage, source).unwrap();
        let png = load_texture(&s.base_dir.join("textures/bricks.png"), 0, "test").unwrap();
        assert_eq!((img.width, img.height), (png.width, png.height));
        // 4-bit channels read back as multiples of 17, each the nearest to the PNG's byte.
        for (q, p) in img.rgba8.iter().zip(&png.rgba8) {
            assert_eq!(q % 17, 0);
            assert!((i32::from(*q) - i32::from(*p)).abs() <= 8, "{p} -> {q}");
        }
        assert_ne!(img.rgba8, png.rgba8, "bricks.png is not already 4-bit");
    }

    #[test]
    fn png_with_a_signed_format_is_float_stored() {
        let s = scene("[textures.0]\nfile = \"textures/bump.png\"\nformat = \"V8U8\"\n");
        let (stage, source) = &s.texture_sources[0];
        let img = load_scene_texture(&s, *stage, source).unwrap();
        assert!(img.is_float());
        let png = load_texture(&s.base_dir.join("textures/bump.png"), 0, "test").unwrap();
        // du = R as a signed byte / 127; B and A read 1 (V8U8 has neither).
        let t = img.texel_f32(3, 5).unwrap();
        let r = png.texel(3, 5)[0] as i8;
        assert_eq!(
            t[0],
            texstage_model::half::round((f32::from(r) / 127.0).max(-1.0))
        );
        assert_eq!(t[2..], [1.0, 1.0]);
    }
}
