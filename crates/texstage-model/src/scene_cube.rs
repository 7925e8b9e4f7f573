//! Cube textures in a scene: a `[textures.N]` table with `kind = "cube"`
//! ([`crate::scene_texture`]), from six PNG files or generated; the keys
//! are documented in `docs/scene-format.md`, "Cube textures".

use std::path::PathBuf;

/// The default face size of a generated cube (Doom 3 used 32, the lecture's
/// shortcoming shows at 16 and below; docs/sources.md h.2).
pub const DEFAULT_CUBE_SIZE: u32 = 16;

/// The largest generated face (2048: a GeForce 2 GTS's largest texture,
/// docs/sources.md h.3).
pub const MAX_GENERATED_CUBE_SIZE: u32 = 2048;

/// What a cube entry describes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum CubeSource {
    /// Six files, +X −X +Y −Y +Z −Z, as written (relative to the scene file).
    Files([PathBuf; 6]),
    /// The normalisation cube with faces of this size.
    Normalization(u32),
}
