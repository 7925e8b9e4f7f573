//! Cube entries (`kind = "cube"`): six face files or a generated cube,
//! and none of the 2D keys ([`crate::scene_cube`]).

use std::ops::Range;
use std::path::PathBuf;

use toml::Spanned;

use super::{err, EntryError, TextureTable};

impl TextureTable {
    /// A `kind = "cube"` entry: six face files or a generated cube, and
    /// none of the 2D keys.
    pub(super) fn resolve_cube(
        &self,
        kind: Range<usize>,
    ) -> Result<crate::scene_cube::CubeSource, EntryError> {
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
}
