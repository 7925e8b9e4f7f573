//! Inline texture data: packed `texels` in a named format (`P8` with its
//! palette) and DXT `blocks`, checked against the format's bits and the
//! entry's `width` / `height`, then decoded.

use std::ops::Range;

use toml::Spanned;

use super::{err, EntryError, SpannedRows, TextureSource, TextureTable, MAX_PALETTE_ENTRIES};
use crate::format::TextureFormat;
use crate::texture::MAX_TEXTURE_DIMENSION;

impl TextureTable {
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

    pub(super) fn resolve_texels(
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

    pub(super) fn resolve_blocks(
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
