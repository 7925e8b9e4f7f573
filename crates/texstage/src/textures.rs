//! Loads the textures a scene binds: PNG files decoded to RGBA8, with the
//! size checked from the header before anything is decoded, so a
//! 100000×100000 file is refused instead of exhausting memory.
//!
//! A [`TextureLoader`] decodes each file once however many stages and
//! passes bind it, and bounds the texel data one pass binds
//! ([`MAX_PASS_TEXTURE_BYTES`]), refusing from the header before decoding.

use std::collections::HashMap;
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
    /// One pass would bind more texel data than [`MAX_PASS_TEXTURE_BYTES`].
    #[error(
        "{path}: binding this texture on stage {stage} brings the pass's textures to {} MiB; \
         texstage binds at most {} MiB per pass (4 bytes per texel of each stage's base level)\n  \
         help: use smaller textures, or bind fewer large ones in one pass",
        total >> 20,
        max >> 20
    )]
    PassTotal {
        /// The texture file that went over.
        path: PathBuf,
        /// Which stage binds it.
        stage: usize,
        /// The pass's texel bytes with it.
        total: u64,
        /// The limit.
        max: u64,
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
    TextureLoader::new().load_cube(source, base, stage, named_in)
}

/// Loads `path` as RGBA8; `stage` and `named_in` go into errors. The size
/// is read from the header and checked before anything is decoded.
pub fn load_texture(path: &Path, stage: usize, named_in: &str) -> Result<TextureImage, TextureError> {
    let (width, height) = header_size(path, stage, named_in)?;
    decode(path, stage, named_in, width, height)
}

/// The most texel data one pass (one draw) may bind: 512 MiB, counted
/// as 4 bytes per texel of each bound stage's base level (a file bound on
/// two stages counts twice: each stage holds its own levels). Two 8192²
/// textures, or eight 4096² ones, reach it. Each binding then holds its
/// mip chain (a third more) and the GPU its upload, so the draw's real
/// footprint is a small multiple of this.
pub const MAX_PASS_TEXTURE_BYTES: u64 = 512 << 20;

/// Loads texture files for a scene: each file decoded once (later
/// bindings get a copy of the decoded image), and the texel data of one
/// pass bounded by [`MAX_PASS_TEXTURE_BYTES`] before anything is decoded.
#[derive(Debug, Default)]
pub struct TextureLoader {
    decoded: HashMap<PathBuf, TextureImage>,
    /// Bytes the current pass binds so far.
    pass_bytes: u64,
}

impl TextureLoader {
    /// An empty loader.
    pub fn new() -> Self {
        Self::default()
    }

    /// Starts counting a new pass's texel data (the decoded files are kept).
    pub fn start_pass(&mut self) {
        self.pass_bytes = 0;
    }

    /// How many distinct files were decoded.
    pub fn decoded_files(&self) -> usize {
        self.decoded.len()
    }

    /// `path` as RGBA8 ([`load_texture`]), decoded on its first use only;
    /// refused when the pass would bind more than [`MAX_PASS_TEXTURE_BYTES`].
    pub fn load(&mut self, path: &Path, stage: usize, named_in: &str) -> Result<TextureImage, TextureError> {
        let key = std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf());
        if let Some(image) = self.decoded.get(&key) {
            let (width, height) = (image.width, image.height);
            self.charge(path, stage, width, height)?;
            return Ok(self.decoded[&key].clone());
        }
        let (width, height) = header_size(path, stage, named_in)?;
        self.charge(path, stage, width, height)?;
        let image = decode(path, stage, named_in, width, height)?;
        self.decoded.insert(key, image.clone());
        Ok(image)
    }

    fn charge(&mut self, path: &Path, stage: usize, width: u32, height: u32) -> Result<(), TextureError> {
        let bytes = u64::from(width) * u64::from(height) * 4;
        let total = self.pass_bytes + bytes;
        if total > MAX_PASS_TEXTURE_BYTES {
            return Err(TextureError::PassTotal {
                path: path.to_path_buf(),
                stage,
                total,
                max: MAX_PASS_TEXTURE_BYTES,
            });
        }
        self.pass_bytes = total;
        Ok(())
    }

    /// A scene's cube for `stage` ([`load_cube`]), its faces through this loader.
    pub fn load_cube(
        &mut self,
        source: &CubeSource,
        base: &Path,
        stage: usize,
        named_in: &str,
    ) -> Result<TextureImage, TextureError> {
        let cube = match source {
            CubeSource::Normalization(size) => CubeTexture::normalization(*size),
            CubeSource::Files(paths) => {
                let mut faces: [TextureImage; 6] = Default::default();
                for (face, p) in faces.iter_mut().zip(paths) {
                    *face = self.load(&base.join(p), stage, named_in)?;
                }
                CubeTexture::new(faces).map_err(|error| TextureError::Cube {
                    path: base.join(&paths[0]),
                    stage,
                    error,
                })?
            }
        };
        Ok(cube.stacked())
    }

    /// One scene texture entry ([`load_scene_texture`]) through this loader.
    pub fn load_scene_texture(
        &mut self,
        scene: &Scene,
        stage: usize,
        source: &TextureSource,
    ) -> Result<TextureImage, TextureError> {
        match source {
            TextureSource::Inline { image, .. } => Ok(image.clone()),
            TextureSource::Cube(cube) => {
                self.load_cube(cube, &scene.base_dir, stage, &scene.file.display().to_string())
            }
            TextureSource::File { path, format } => {
                let image = self.load(
                    &scene.base_dir.join(path),
                    stage,
                    &scene.file.display().to_string(),
                )?;
                // Scene validation only lets through formats a PNG quantises to.
                Ok(format.and_then(|f| f.quantise(&image)).unwrap_or(image))
            }
        }
    }
}

fn open_error(path: &Path, stage: usize, named_in: &str, source: std::io::Error) -> TextureError {
    TextureError::Open {
        path: path.to_path_buf(),
        stage,
        named_in: named_in.to_string(),
        source,
    }
}

fn decode_error(path: &Path, stage: usize, e: image::ImageError) -> TextureError {
    TextureError::Decode {
        path: path.to_path_buf(),
        stage,
        message: e.to_string(),
    }
}

/// The image's size from its header, checked against
/// [`MAX_TEXTURE_DIMENSION`]; nothing decoded.
fn header_size(path: &Path, stage: usize, named_in: &str) -> Result<(u32, u32), TextureError> {
    let reader = image::ImageReader::open(path)
        .and_then(image::ImageReader::with_guessed_format)
        .map_err(|e| open_error(path, stage, named_in, e))?;
    let (width, height) = match png_header_size(path) {
        // The PNG's own IHDR first: the image crate refuses a huge header
        // ("Memory limit exceeded") without saying its size.
        Some(size) => size,
        None => reader
            .into_dimensions()
            .map_err(|e| decode_error(path, stage, e))?,
    };
    if width == 0 || height == 0 || width > MAX_TEXTURE_DIMENSION || height > MAX_TEXTURE_DIMENSION {
        return Err(TextureError::Size {
            path: path.to_path_buf(),
            stage,
            width,
            height,
            max: MAX_TEXTURE_DIMENSION,
        });
    }
    Ok((width, height))
}

/// Width and height from a PNG file's IHDR chunk (PNG specification,
/// section 11.2.2: the 8-byte signature, then the IHDR chunk's length and
/// type, then width and height as big-endian u32), when the file starts so.
fn png_header_size(path: &Path) -> Option<(u32, u32)> {
    use std::io::Read as _;
    let mut head = [0u8; 24];
    std::fs::File::open(path).ok()?.read_exact(&mut head).ok()?;
    let signature = [0x89, b'P', b'N', b'G', 0x0d, 0x0a, 0x1a, 0x0a];
    if head[..8] != signature || &head[12..16] != b"IHDR" {
        return None;
    }
    let be = |i: usize| u32::from_be_bytes([head[i], head[i + 1], head[i + 2], head[i + 3]]);
    Some((be(16), be(20)))
}

/// Decodes `path` (of the checked size `width` × `height`) to RGBA8.
fn decode(
    path: &Path,
    stage: usize,
    named_in: &str,
    width: u32,
    height: u32,
) -> Result<TextureImage, TextureError> {
    let image = image::ImageReader::open(path)
        .and_then(image::ImageReader::with_guessed_format)
        .map_err(|e| open_error(path, stage, named_in, e))?
        .decode()
        .map_err(|e| decode_error(path, stage, e))?
        .into_rgba8();
    if (image.width(), image.height()) != (width, height) {
        return Err(TextureError::Decode {
            path: path.to_path_buf(),
            stage,
            message: format!(
                "decoded {}x{}, its header said {width}x{height}",
                image.width(),
                image.height()
            ),
        });
    }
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
    TextureLoader::new().load_scene_texture(scene, stage, source)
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

    /// A PNG signature and IHDR claiming `width` × `height`, nothing else.
    fn png_header_only(width: u32, height: u32) -> tempfile::NamedTempFile {
        let mut bytes = vec![0x89, b'P', b'N', b'G', 0x0d, 0x0a, 0x1a, 0x0a, 0, 0, 0, 13];
        bytes.extend_from_slice(b"IHDR");
        bytes.extend_from_slice(&width.to_be_bytes());
        bytes.extend_from_slice(&height.to_be_bytes());
        bytes.extend_from_slice(&[8, 6, 0, 0, 0, 0, 0, 0, 0]);
        let file = tempfile::Builder::new().suffix(".png").tempfile().unwrap();
        std::fs::write(file.path(), bytes).unwrap();
        file
    }

    #[test]
    fn a_header_claiming_2_to_the_31_per_side_gets_the_size_message() {
        // Before: the decoder's "Memory limit exceeded", where 100000² got
        // the size limit.
        for side in [0x7fff_ffff, 100_000, 0] {
            let file = png_header_only(side, side);
            let e = load_texture(file.path(), 2, "test").unwrap_err();
            assert!(
                matches!(e, TextureError::Size { width, max: 8192, .. } if width == side),
                "{side}: {e}"
            );
            assert!(e.to_string().contains("accepts 1..=8192 per side"), "{e}");
        }
    }

    #[test]
    fn one_file_on_several_stages_and_passes_is_decoded_once() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/textures/bricks.png");
        let mut loader = TextureLoader::new();
        let first = loader.load(&path, 0, "test").unwrap();
        for stage in 1..8 {
            assert_eq!(loader.load(&path, stage, "test").unwrap(), first);
        }
        loader.start_pass();
        let dotted = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/./textures/bricks.png");
        assert_eq!(loader.load(&dotted, 0, "test").unwrap(), first);
        assert_eq!(loader.decoded_files(), 1);
    }

    #[test]
    fn a_pass_binding_over_512_mib_of_texels_is_refused_before_decoding() {
        // The case: an 8192² PNG on 8 stages (256 MiB each). The
        // third binding is refused from its header: the file here is only
        // a header, so reaching its decoder would fail differently.
        let file = png_header_only(8192, 8192);
        let mut loader = TextureLoader::new();
        loader.charge(file.path(), 0, 8192, 8192).unwrap();
        loader.charge(file.path(), 1, 8192, 8192).unwrap();
        let e = loader.load(file.path(), 2, "test").unwrap_err();
        assert!(
            matches!(e, TextureError::PassTotal { stage: 2, total, max, .. } if total == 768 << 20 && max == MAX_PASS_TEXTURE_BYTES),
            "{e}"
        );
        assert!(e.to_string().contains("at most 512 MiB per pass"), "{e}");
        // A new pass starts from nothing.
        loader.start_pass();
        loader.charge(file.path(), 0, 8192, 8192).unwrap();
    }
}
