//! Loads the textures a scene binds: PNG files decoded to RGBA8, with the
//! size checked from the header before anything is decoded, so a
//! 100000×100000 file is refused instead of exhausting memory.

use std::path::{Path, PathBuf};

use texstage_model::scene::Scene;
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

/// Writes RGBA8 pixels to a PNG file.
pub fn write_png(path: &Path, width: u32, height: u32, rgba8: &[u8]) -> Result<(), image::ImageError> {
    image::save_buffer(path, rgba8, width, height, image::ExtendedColorType::Rgba8)
}
