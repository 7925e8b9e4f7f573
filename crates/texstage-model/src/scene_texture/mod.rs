//! One `[textures]` entry of a scene (or of a pass): a PNG path
//! (`0 = "file.png"`) or a table naming a file and/or a format with inline
//! texels or DXT blocks, or a cube. The format is documented once, in
//! `docs/scene-format.md` ("Textures", "Cube textures"), which is the
//! [`crate::scene`] module's documentation.
//!
//! The raw entry (crate-private, like the rest of a scene's serde form)
//! keeps each value's byte span so its check can name `file:line:col` in
//! its errors; the resolved form is a [`TextureSource`]. This file holds
//! the entry, its dispatch and PNG files; `inline` checks and decodes
//! texels and DXT blocks, `cube` the cube entries.

use std::ops::Range;
use std::path::PathBuf;

use serde::Deserialize;
use toml::Spanned;

use crate::format::TextureFormat;
use crate::scene::HexColor;
use crate::texture::TextureImage;

/// Palette entries `P8` can index (`PALETTEENTRY[256]`).
pub const MAX_PALETTE_ENTRIES: usize = 256;

/// A `[textures]` entry as written.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum SceneTexture {
    /// `0 = "file.png"`.
    Path(PathBuf),
    /// `[textures.0]` with keys (boxed: it is much larger than a path).
    Table(Box<TextureTable>),
}

/// Rows of values, each with its span: `[[a, b], [c, d]]`.
pub(crate) type SpannedRows<T> = Spanned<Vec<Spanned<Vec<Spanned<T>>>>>;

/// The table form of a texture entry; see the module notes.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct TextureTable {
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
    /// The texture's source colour key (`DDCKEY_SRCBLT`): `["0xLOW"]` or
    /// `["0xLOW", "0xHIGH"]`, texel values in the texture's format.
    #[serde(default)]
    pub color_key: Option<Spanned<Vec<Spanned<HexColor>>>>,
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
pub(crate) struct EntryError {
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

impl SceneTexture {
    /// The entry's `color_key`, with the span of the key, checked: one
    /// value (the key is that colour) or two, low then high, low ≤ high;
    /// only on 2D textures.
    pub fn color_key(&self) -> Result<Option<(crate::legacy::ColorKey, Range<usize>)>, EntryError> {
        let SceneTexture::Table(t) = self else {
            return Ok(None);
        };
        let Some(key) = &t.color_key else {
            return Ok(None);
        };
        let help =
            "write color_key = [\"0x00ff00ff\"] for one colour, or [\"0xLOW\", \"0xHIGH\"] for a range, \
                    as texel values of the texture's format";
        if let Some(kind) = t.kind.as_ref().filter(|k| k.get_ref() == "cube") {
            return err(
                kind.span(),
                "a cube texture has no colour key".into(),
                "colour keys apply to 2D textures on stage 0: remove color_key",
            );
        }
        let (low, high) = match key.get_ref().as_slice() {
            [one] => (one.get_ref().0, one.get_ref().0),
            [lo, hi] if hi.get_ref().0 < lo.get_ref().0 => {
                return err(
                    hi.span(),
                    format!(
                        "the colour key's high value {:#010x} is below its low value {:#010x}",
                        hi.get_ref().0,
                        lo.get_ref().0
                    ),
                    "swap them: DDCOLORKEY runs from dwColorSpaceLowValue up to dwColorSpaceHighValue",
                )
            }
            [lo, hi] => (lo.get_ref().0, hi.get_ref().0),
            other => {
                return err(
                    key.span(),
                    format!("a colour key has one or two values, not {}", other.len()),
                    help,
                )
            }
        };
        Ok(Some((crate::legacy::ColorKey { low, high }, key.span())))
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
}

mod cube;
mod inline;
#[cfg(test)]
mod tests;

pub use inline::parse_hex_bytes;
