//! Loads the textures a scene binds: PNG files decoded to RGBA8, with the
//! size checked from the header before anything is decoded, so a
//! 100000×100000 file is refused instead of exhausting memory.

use std::path::{Path, PathBuf};

use texstage_model::cube::{CubeError, CubeTexture};
use texstage_model::scene_cube::CubeSource;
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

/// Loads a scene's cube for `stage`: six PNG faces (square, one size) or a
/// generated cube, returned stacked ([`CubeTexture::stacked`]).
pub fn load_cube(source: &CubeSource, stage: usize, named_in: &str) -> Result<TextureImage, TextureError> {
    let cube = match source {
        CubeSource::Normalization(size) => CubeTexture::normalization(*size),
        CubeSource::Files(paths) => {
            let mut faces = Vec::with_capacity(6);
            for p in paths {
                faces.push(load_texture(p, stage, named_in)?);
            }
            let faces: [TextureImage; 6] = faces.try_into().unwrap_or_else(|_| unreachable!("six paths"));
            CubeTexture::new(faces).map_err(|error| TextureError::Cube {
                path: paths[0].clone(),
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

/// Writes RGBA8 pixels to a PNG file.
pub fn write_png(path: &Path, width: u32, height: u32, rgba8: &[u8]) -> Result<(), image::ImageError> {
    image::save_buffer(path, rgba8, width, height, image::ExtendedColorType::Rgba8)
}
