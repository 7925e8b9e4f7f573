//! One `[textures]` entry of a scene: a PNG path (`0 = "file.png"`) or a
//! table naming a file and/or a format with inline texels or DXT blocks.
//!
//! ```toml
//! [textures.0]
//! format = "R5G6B5"
//! texels = [[0xF800, 0x07E0], [0x001F, 0xFFFF]]   # rows, top first, packed values
//! [textures.1]
//! file = "textures/bricks.png"
//! format = "A4R4G4B4"          # optional: the PNG as the card would store it
//! [textures.2]
//! format = "P8"
//! palette = ["0xFF0000FF", "0x80FF0000"]   # D3DCOLOR, alpha = peFlags
//! texels = [[0, 1], [1, 0]]
//! [textures.3]
//! format = "DXT1"
//! blocks = [["00F8E007AAAAAAAA"]]   # rows of 4×4 blocks, bytes in memory order
//! [textures.4]
//! kind = "cube"                     # a cube map (crate::scene_cube)
//! generate = "normalization_cube"   # or faces = [six PNG files, +X −X +Y −Y +Z −Z]
//! size = 16
//! ```
//!
//! The raw entry keeps each value's byte span so [`SceneTexture::resolve`]
//! can name `file:line:col` in its errors; the resolved form is a
//! [`TextureSource`].

use std::ops::Range;
use std::path::PathBuf;

use serde::Deserialize;
use toml::Spanned;

use crate::format::TextureFormat;
use crate::scene::HexColor;
use crate::texture::{TextureImage, MAX_TEXTURE_DIMENSION};

/// Palette entries `P8` can index (`PALETTEENTRY[256]`).
pub const MAX_PALETTE_ENTRIES: usize = 256;

/// A `[textures]` entry as written.
#[derive(Debug, Clone, PartialEq)]
pub enum SceneTexture {
    /// `0 = "file.png"`.
    Path(PathBuf),
    /// `[textures.0]` with keys (boxed: it is much larger than a path).
    Table(Box<TextureTable>),
}

/// Rows of values, each with its span: `[[a, b], [c, d]]`.
pub type SpannedRows<T> = Spanned<Vec<Spanned<Vec<Spanned<T>>>>>;

/// The table form of a texture entry; see the module notes.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TextureTable {
    /// A PNG file, relative to the scene file.
    #[serde(default)]
    pub file: Option<Spanned<PathBuf>>,
    /// A `D3DFORMAT` name (`"R5G6B5"`, `"D3DFMT_DXT1"`).
    #[serde(default)]
    pub format: Option<Spanned<String>>,
    /// Width in texels (inline forms; defaults to the data's).
    #[serde(default)]
    pub width: Option<Spanned<u32>>,
    /// Height in texels (inline forms; defaults to the data's).
    #[serde(default)]
    pub height: Option<Spanned<u32>>,
    /// Rows of packed texel values, top row first.
    #[serde(default)]
    pub texels: Option<SpannedRows<i64>>,
    /// `P8` palette, `"0xAARRGGBB"` each.
    #[serde(default)]
    pub palette: Option<Spanned<Vec<Spanned<HexColor>>>>,
    /// Rows of DXT blocks, each a hex string of its bytes in memory order.
    #[serde(default)]
    pub blocks: Option<SpannedRows<String>>,
    /// `"2d"` (the default) or `"cube"`.
    #[serde(default)]
    pub kind: Option<Spanned<String>>,
    /// A cube's six face files, +X −X +Y −Y +Z −Z.
    #[serde(default)]
    pub faces: Option<Spanned<Vec<PathBuf>>>,
    /// A generated cube: `"normalization_cube"`.
    #[serde(default)]
    pub generate: Option<Spanned<String>>,
    /// A generated cube's face size in texels.
    #[serde(default)]
    pub size: Option<Spanned<u32>>,
}

impl<'de> Deserialize<'de> for SceneTexture {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct EntryVisitor;
        impl<'de> serde::de::Visitor<'de> for EntryVisitor {
            type Value = SceneTexture;
            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str("a PNG path or a table with file / format / texels / palette / blocks")
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<SceneTexture, E> {
                Ok(SceneTexture::Path(PathBuf::from(v)))
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(self, map: A) -> Result<SceneTexture, A::Error> {
                TextureTable::deserialize(serde::de::value::MapAccessDeserializer::new(map))
                    .map(|t| SceneTexture::Table(Box::new(t)))
            }
        }
        d.deserialize_any(EntryVisitor)
    }
}

/// What a texture entry resolves to.
#[derive(Debug, Clone, PartialEq)]
pub enum TextureSource {
    /// A PNG file (resolved against the scene's directory by the caller),
    /// optionally quantised to `format` ([`TextureFormat::quantise`]).
    File {
        /// The path as written.
        path: PathBuf,
        /// The format the PNG is stored in, when named.
        format: Option<TextureFormat>,
    },
    /// Texels written in the scene, decoded.
    Inline {
        /// The format they were written in.
        format: TextureFormat,
        /// The decoded image.
        image: TextureImage,
    },
    /// A cube map (`kind = "cube"`).
    Cube(crate::scene_cube::CubeSource),
}

/// A texture entry that does not make sense, with the span it is about.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct EntryError {
    /// Byte range in the scene text (`None`: the entry as a whole).
    pub span: Option<Range<usize>>,
    /// What is wrong.
    pub message: String,
    /// What to do.
    pub help: String,
}

fn err<T>(span: Range<usize>, message: String, help: impl Into<String>) -> Result<T, EntryError> {
    Err(EntryError {
        span: Some(span),
        message,
        help: help.into(),
    })
}

impl SceneTexture {
    /// The PNG path when the entry names one (string form or `file = …`).
    pub fn file(&self) -> Option<&PathBuf> {
        match self {
            SceneTexture::Path(p) => Some(p),
            SceneTexture::Table(t) => t.file.as_ref().map(Spanned::get_ref),
        }
    }

    /// Checks the entry and decodes inline texels.
    pub fn resolve(&self) -> Result<TextureSource, EntryError> {
        match self {
            SceneTexture::Path(p) => Ok(TextureSource::File {
                path: p.clone(),
                format: None,
            }),
            SceneTexture::Table(t) => t.resolve(),
        }
    }
}

impl TextureTable {
    fn format(&self) -> Result<Option<TextureFormat>, EntryError> {
        let Some(name) = &self.format else {
            return Ok(None);
        };
        match TextureFormat::parse(name.get_ref()) {
            Some(f) => Ok(Some(f)),
            None => err(
                name.span(),
                format!("unknown texture format {:?}", name.get_ref()),
                format!(
                    "use one of {}",
                    TextureFormat::ALL.map(TextureFormat::name).join(", ")
                ),
            ),
        }
    }

    fn resolve(&self) -> Result<TextureSource, EntryError> {
        match self.kind.as_ref().map(|k| (k.get_ref().as_str(), k.span())) {
            Some(("cube", span)) => return self.resolve_cube(span).map(TextureSource::Cube),
            Some(("2d", _)) | None => {}
            Some((other, span)) => {
                return err(
                    span,
                    format!("unknown texture kind {other:?}"),
                    "use kind = \"2d\" (the default) or kind = \"cube\"",
                )
            }
        }
        let cube_key = [
            self.faces.as_ref().map(Spanned::span),
            self.generate.as_ref().map(Spanned::span),
            self.size.as_ref().map(Spanned::span),
        ]
        .into_iter()
        .flatten()
        .next();
        if let Some(span) = cube_key {
            return err(
                span,
                "faces, generate and size describe a cube texture".into(),
                "add kind = \"cube\"",
            );
        }
        let format = self.format()?;
        let any_span = [
            self.file.as_ref().map(Spanned::span),
            self.format.as_ref().map(Spanned::span),
            self.texels.as_ref().map(Spanned::span),
            self.blocks.as_ref().map(Spanned::span),
        ]
        .into_iter()
        .flatten()
        .next();
        match (&self.file, &self.texels, &self.blocks) {
            (Some(file), None, None) => self.resolve_file(file, format),
            (None, Some(texels), None) => self.resolve_texels(texels, format),
            (None, None, Some(blocks)) => self.resolve_blocks(blocks, format),
            (None, None, None) => Err(EntryError {
                span: any_span,
                message: "texture entry has no file, texels or blocks".into(),
                help: "add `file = \"x.png\"`, `texels = [[…]]` with a format, or DXT `blocks`".into(),
            }),
            _ => Err(EntryError {
                span: any_span,
                message: "texture entry has more than one of file, texels and blocks".into(),
                help: "keep exactly one of them".into(),
            }),
        }
    }

    /// A `kind = "cube"` entry: six face files or a generated cube, and
    /// none of the 2D keys.
    fn resolve_cube(&self, kind: Range<usize>) -> Result<crate::scene_cube::CubeSource, EntryError> {
        use crate::scene_cube::{CubeSource, DEFAULT_CUBE_SIZE, MAX_GENERATED_CUBE_SIZE};
        let flat = [
            self.file.as_ref().map(Spanned::span),
            self.format.as_ref().map(Spanned::span),
            self.width.as_ref().map(Spanned::span),
            self.height.as_ref().map(Spanned::span),
            self.texels.as_ref().map(Spanned::span),
            self.palette.as_ref().map(Spanned::span),
            self.blocks.as_ref().map(Spanned::span),
        ]
        .into_iter()
        .flatten()
        .next();
        if let Some(span) = flat {
            return err(
                span,
                "a cube texture takes faces or generate (and size), not 2D texture keys".into(),
                "remove file, format, width, height, texels, palette and blocks",
            );
        }
        match (&self.faces, &self.generate) {
            (Some(_), Some(g)) => err(
                g.span(),
                "a cube has both faces and generate".into(),
                "keep one: six face files or generate = \"normalization_cube\"",
            ),
            (None, None) => err(
                kind,
                "a cube needs faces or generate".into(),
                "write faces = [\"+x.png\", ...] (six files) or generate = \"normalization_cube\"",
            ),
            (Some(f), None) => {
                if let Some(size) = &self.size {
                    return err(
                        size.span(),
                        "size only applies to a generated cube".into(),
                        "the faces' PNG files give the size",
                    );
                }
                <[PathBuf; 6]>::try_from(f.get_ref().clone())
                    .map(CubeSource::Files)
                    .or_else(|v| {
                        err(
                            f.span(),
                            format!("a cube has six faces, found {}", v.len()),
                            "list +X, -X, +Y, -Y, +Z, -Z in that order",
                        )
                    })
            }
            (None, Some(g)) if g.get_ref() == "normalization_cube" => {
                let (size, span) = self
                    .size
                    .as_ref()
                    .map_or((DEFAULT_CUBE_SIZE, g.span()), |s| (*s.get_ref(), s.span()));
                if !(1..=MAX_GENERATED_CUBE_SIZE).contains(&size) {
                    return err(
                        span,
                        format!("cube size {size} is out of range"),
                        format!("use 1..={MAX_GENERATED_CUBE_SIZE} texels"),
                    );
                }
                Ok(CubeSource::Normalization(size))
            }
            (None, Some(g)) => err(
                g.span(),
                format!("unknown generated cube {:?}", g.get_ref()),
                "texstage generates \"normalization_cube\"",
            ),
        }
    }

    fn no_palette(&self, format: TextureFormat) -> Result<(), EntryError> {
        match &self.palette {
            Some(p) if format != TextureFormat::P8 => err(
                p.span(),
                format!("a palette is only read by P8 textures, not {format}"),
                "remove the palette or use format = \"P8\"",
            ),
            _ => Ok(()),
        }
    }

    fn resolve_file(
        &self,
        file: &Spanned<PathBuf>,
        format: Option<TextureFormat>,
    ) -> Result<TextureSource, EntryError> {
        if let Some(dim) = self.width.as_ref().or(self.height.as_ref()) {
            return err(
                dim.span(),
                "width and height of a file texture come from the PNG".into(),
                "remove width and height",
            );
        }
        if let Some(f) = format {
            if f.pack_rgba8([0; 4]).is_none() {
                let span = self.format.as_ref().map_or(file.span(), Spanned::span);
                return err(
                    span,
                    format!("texstage does not convert a PNG to {f}"),
                    "write the texels (P8) or blocks (DXT) inline, or pick an unsigned or signed format",
                );
            }
            self.no_palette(f)?;
        } else if let Some(p) = &self.palette {
            return err(
                p.span(),
                "a palette needs format = \"P8\" and inline texels".into(),
                "remove it",
            );
        }
        Ok(TextureSource::File {
            path: file.get_ref().clone(),
            format,
        })
    }

    /// Checks a `width`/`height` key against the data's size.
    fn dimension(
        &self,
        key: &Option<Spanned<u32>>,
        name: &str,
        from_data: u32,
        data_span: Range<usize>,
        fits: impl Fn(u32) -> bool,
    ) -> Result<u32, EntryError> {
        let (value, span) = match key {
            Some(k) => (*k.get_ref(), k.span()),
            None => (from_data, data_span),
        };
        if value == 0 || value > MAX_TEXTURE_DIMENSION {
            return err(
                span,
                format!("texture {name} {value} is out of range"),
                format!("use 1..={MAX_TEXTURE_DIMENSION}"),
            );
        }
        if !fits(value) {
            return err(
                span,
                format!("{name} = {value} does not match the data ({from_data})"),
                "make the rows match width and height",
            );
        }
        Ok(value)
    }

    fn resolve_texels(
        &self,
        texels: &SpannedRows<i64>,
        format: Option<TextureFormat>,
    ) -> Result<TextureSource, EntryError> {
        let Some(format) = format else {
            return err(
                texels.span(),
                "inline texels need a format".into(),
                "add format = \"A8R8G8B8\" (or another D3DFORMAT name)",
            );
        };
        if format.block_bytes().is_some() {
            return err(
                texels.span(),
                format!("{format} is block-compressed; its data is written as blocks"),
                "write blocks = [[\"<hex bytes>\", …], …] instead of texels",
            );
        }
        self.no_palette(format)?;
        let rows = texels.get_ref();
        let first_len = rows.first().map_or(0, |r| r.get_ref().len());
        let height = self.dimension(&self.height, "height", rows.len() as u32, texels.span(), |h| {
            h as usize == rows.len()
        })?;
        let first_span = rows.first().map_or(texels.span(), Spanned::span);
        let width = self.dimension(&self.width, "width", first_len as u32, first_span, |w| {
            w as usize == first_len
        })?;
        let palette: Vec<u32> = self.palette(format)?;
        let max = i64::from(format.max_texel().unwrap_or(0));
        let limit = if format == TextureFormat::P8 {
            palette.len() as i64 - 1
        } else {
            max
        };
        let mut packed = Vec::with_capacity(width as usize * height as usize);
        for row in rows {
            if row.get_ref().len() != width as usize {
                return err(
                    row.span(),
                    format!("texel row has {} values; width is {width}", row.get_ref().len()),
                    "give every row width values",
                );
            }
            for v in row.get_ref() {
                let value = *v.get_ref();
                if !(0..=limit).contains(&value) {
                    let (message, help) = if format == TextureFormat::P8 {
                        (
                            format!(
                                "palette index {value} is past the palette's {} entries",
                                palette.len()
                            ),
                            "use an index into the palette".to_string(),
                        )
                    } else {
                        (
                            format!(
                                "texel {value:#x} does not fit {format} ({} bits)",
                                format.bits_per_texel()
                            ),
                            format!("write the packed value, 0..={max:#x}"),
                        )
                    };
                    return err(v.span(), message, help);
                }
                packed.push(value as u32);
            }
        }
        let image = format.decode_texels(width, height, &packed, &palette);
        Ok(TextureSource::Inline { format, image })
    }

    fn palette(&self, format: TextureFormat) -> Result<Vec<u32>, EntryError> {
        if format != TextureFormat::P8 {
            return Ok(Vec::new());
        }
        let Some(p) = &self.palette else {
            return err(
                self.format.as_ref().map_or(0..0, Spanned::span),
                "a P8 texture needs a palette".into(),
                "add palette = [\"0xAARRGGBB\", …] (up to 256 D3DCOLORs; alpha is peFlags)",
            );
        };
        let entries = p.get_ref();
        if entries.is_empty() || entries.len() > MAX_PALETTE_ENTRIES {
            return err(
                p.span(),
                format!("palette has {} entries", entries.len()),
                format!("give 1..={MAX_PALETTE_ENTRIES} colours"),
            );
        }
        Ok(entries.iter().map(|c| c.get_ref().0).collect())
    }

    fn resolve_blocks(
        &self,
        blocks: &SpannedRows<String>,
        format: Option<TextureFormat>,
    ) -> Result<TextureSource, EntryError> {
        let Some(size) = format.and_then(TextureFormat::block_bytes) else {
            return err(
                self.format.as_ref().map_or(blocks.span(), Spanned::span),
                "blocks are only read by DXT1–DXT5 textures".into(),
                "use format = \"DXT1\" (…\"DXT5\"), or texels for other formats",
            );
        };
        let format = format.unwrap_or(TextureFormat::Dxt1);
        if let Some(p) = &self.palette {
            return err(p.span(), format!("{format} has no palette"), "remove the palette");
        }
        let rows = blocks.get_ref();
        let cols = rows.first().map_or(0, |r| r.get_ref().len());
        let height = self.dimension(
            &self.height,
            "height",
            4 * rows.len() as u32,
            blocks.span(),
            |h| h.div_ceil(4) as usize == rows.len(),
        )?;
        let first_span = rows.first().map_or(blocks.span(), Spanned::span);
        let width = self.dimension(&self.width, "width", 4 * cols as u32, first_span, |w| {
            w.div_ceil(4) as usize == cols
        })?;
        let mut bytes = Vec::with_capacity(rows.len() * cols * size);
        for row in rows {
            if row.get_ref().len() != cols {
                return err(
                    row.span(),
                    format!(
                        "block row has {} blocks; the first row has {cols}",
                        row.get_ref().len()
                    ),
                    "give every row ceil(width/4) blocks",
                );
            }
            for b in row.get_ref() {
                let block = parse_hex_bytes(b.get_ref()).filter(|v| v.len() == size);
                let Some(block) = block else {
                    return err(
                        b.span(),
                        format!("block {:?} is not {size} bytes of hex", b.get_ref()),
                        format!("write {} hex digits, the block's bytes in memory order", 2 * size),
                    );
                };
                bytes.extend(block);
            }
        }
        let image = crate::dxt::decode_blocks(format, width, height, &bytes).unwrap_or_default();
        Ok(TextureSource::Inline { format, image })
    }
}

/// Hex digits (optional `0x`, spaces and `_` ignored) to bytes, first
/// pair first; `None` on an odd count or a non-hex character.
pub fn parse_hex_bytes(s: &str) -> Option<Vec<u8>> {
    let s = s.trim();
    let s = s.strip_prefix("0x").or_else(|| s.strip_prefix("0X")).unwrap_or(s);
    let digits: Vec<u8> = s
        .chars()
        .filter(|c| !c.is_whitespace() && *c != '_')
        .map(|c| c.to_digit(16).map(|d| d as u8))
        .collect::<Option<_>>()?;
    if !digits.len().is_multiple_of(2) {
        return None;
    }
    Some(digits.chunks(2).map(|p| (p[0] << 4) | p[1]).collect())
}

#[cfg(test)]
#[path = "scene_texture_tests.rs"]
mod tests;
