//! The scene's `[cubes]` section: cube textures by stage index, from six
//! PNG files or generated.
//!
//! ```toml
//! [cubes.0]
//! generate = "normalization_cube"   # Kilgard's normalisation cube (crate::cube)
//! size = 16                         # face edge in texels (default 16)
//!
//! [cubes.1]
//! faces = ["px.png", "nx.png", "py.png", "ny.png", "pz.png", "nz.png"]  # +X −X +Y −Y +Z −Z
//! ```
//!
//! A stage is either in `[textures]` or in `[cubes]`, not both.

use std::path::PathBuf;

use serde::Deserialize;

/// The default face size of a generated cube (Doom 3 used 32, the lecture's
/// shortcoming shows at 16 and below; hardware-profiles.md §9).
pub const DEFAULT_CUBE_SIZE: u32 = 16;

/// The largest generated face (2048: a GeForce 2 GTS's largest texture,
/// hardware-profiles.md).
pub const MAX_GENERATED_CUBE_SIZE: u32 = 2048;

/// One `[cubes.N]` entry as written.
#[derive(Debug, Clone, PartialEq, Eq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CubeEntry {
    /// Six face files, +X −X +Y −Y +Z −Z, relative to the scene file.
    #[serde(default)]
    pub faces: Option<Vec<PathBuf>>,
    /// A generated cube: `"normalization_cube"`.
    #[serde(default)]
    pub generate: Option<String>,
    /// Face size of a generated cube.
    #[serde(default)]
    pub size: Option<u32>,
}

/// What a checked entry describes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum CubeSource {
    /// Six files, +X −X +Y −Y +Z −Z, resolved against the scene's directory.
    Files([PathBuf; 6]),
    /// The normalisation cube with faces of this size.
    Normalization(u32),
}

impl CubeEntry {
    /// The checked source, or a message and a help line.
    pub fn source(&self, base: &std::path::Path) -> Result<CubeSource, (String, &'static str)> {
        match (&self.faces, &self.generate) {
            (Some(_), Some(_)) => Err((
                "a cube has both faces and generate".into(),
                "keep one: six face files or generate = \"normalization_cube\"",
            )),
            (None, None) => Err((
                "a cube needs faces or generate".into(),
                "write faces = [\"+x.png\", ...] (six files) or generate = \"normalization_cube\"",
            )),
            (Some(f), None) => {
                if self.size.is_some() {
                    return Err((
                        "size only applies to a generated cube".into(),
                        "the faces' PNG files give the size",
                    ));
                }
                let files: Vec<PathBuf> = f.iter().map(|p| base.join(p)).collect();
                <[PathBuf; 6]>::try_from(files)
                    .map(CubeSource::Files)
                    .map_err(|v| {
                        (
                            format!("a cube has six faces, found {}", v.len()),
                            "list +X, -X, +Y, -Y, +Z, -Z in that order",
                        )
                    })
            }
            (None, Some(g)) if g == "normalization_cube" => {
                let size = self.size.unwrap_or(DEFAULT_CUBE_SIZE);
                if !(1..=MAX_GENERATED_CUBE_SIZE).contains(&size) {
                    return Err((format!("cube size {size} is out of range"), "use 1..=2048 texels"));
                }
                Ok(CubeSource::Normalization(size))
            }
            (None, Some(g)) => Err((
                format!("unknown generated cube {g:?}"),
                "texstage generates \"normalization_cube\"",
            )),
        }
    }
}
