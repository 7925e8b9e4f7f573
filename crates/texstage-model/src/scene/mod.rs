#![doc = include_str!("../../../../docs/scene-format.md")]
//!
//! # In the code
//!
//! [`Scene::parse`] reads the text into a private serde form (`raw`,
//! every value that can be wrong kept with its span), which `check` turns
//! into the checked [`Scene`]; every error is located at its own value.
//! The parts: [`geometry`] ([`Geometry`], [`Shape`]), [`view`] ([`Camera`],
//! [`Light`]), [`target`] ([`TargetFormat`], [`Api`]), [`value`]
//! ([`ColorValue`]); texture entries are [`crate::scene_texture`].
//! [`Scene::passes`] lists what each pass draws with.

mod check;
pub mod geometry;
pub mod obj;
mod raw;
pub mod target;
pub mod value;
pub mod view;

#[cfg(test)]
mod tests;
#[cfg(test)]
mod tests_mesh;

use std::path::{Path, PathBuf};

use crate::diag::{Diagnostic, Diagnostics, Severity, SourceLocation};
use crate::scene_texture::TextureSource;

pub use geometry::{EmbossOffset, Geometry, ObjMesh, Shape, MAX_DIVISIONS, MIN_SEGMENTS};
pub use target::{Api, PixelCentre, TargetFormat};
pub use value::{ColorValue, HexColor};
pub use view::{Animation, Camera, Light, LightSpace, Orbit};

/// A further pass (`[[passes]]`), checked: drawn after the scene's own
/// setup into the same framebuffer, blended by its own render state, with
/// its own geometry (or the scene's) and its own texture overrides.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct Pass {
    /// The pass's stage-setup file, relative to the scene file.
    pub setup: PathBuf,
    /// `[passes.geometry]`; `None` draws the scene's `[geometry]`.
    pub geometry: Option<Geometry>,
    /// The pass's `textures`, by stage, in every form the scene's own
    /// `[textures]` accepts, overriding the pass setup's `SetTexture`.
    pub texture_sources: Vec<(usize, TextureSource)>,
    /// The `color_key` of the pass's texture entries, by stage.
    pub texture_color_keys: Vec<TextureColorKey>,
}

/// A texture entry's `color_key` (`[textures.N] color_key = [...]`): the
/// stage, the key, and where the scene wrote it.
#[derive(Debug, Clone, PartialEq)]
pub struct TextureColorKey {
    /// The stage whose texture it keys.
    pub stage: usize,
    /// The key as written.
    pub key: crate::legacy::ColorKey,
    /// Where the scene wrote it.
    pub location: SourceLocation,
}

/// Another technique for the scene (`[[fallback]]`), checked: what a card
/// the scene's own setup does not validate on draws instead (as games fell
/// back from DOT3 to emboss to a plain texture). Each part it leaves out
/// is the scene's.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct Fallback {
    /// Its name ("emboss").
    pub name: String,
    /// Its stage-setup file, relative to the scene file.
    pub setup: PathBuf,
    /// Its geometry; `None` draws the scene's.
    pub geometry: Option<Geometry>,
    /// Its light; `None` keeps the scene's.
    pub light: Option<Light>,
    /// Its `textures`, replacing the scene's `[textures]`.
    pub texture_sources: Vec<(usize, TextureSource)>,
    /// The colour keys its `textures` entries carry.
    pub texture_color_keys: Vec<TextureColorKey>,
    /// Its `[[fallback.passes]]`, replacing the scene's `[[passes]]`.
    pub passes: Vec<Pass>,
}

/// What one pass draws with: its setup, its geometry and its texture
/// overrides (see [`Scene::passes`]).
#[derive(Debug, Clone, PartialEq)]
pub struct PassSpec<'a> {
    /// 0 for the scene's own setup, n for the n-th `[[passes]]` entry.
    pub index: usize,
    /// The stage-setup file, resolved against the scene's directory.
    pub setup_path: PathBuf,
    /// The geometry the pass draws: its own, or the scene's.
    pub geometry: &'a Geometry,
    /// Texture overrides by stage (paths relative to the scene file).
    pub texture_sources: &'a [(usize, TextureSource)],
    /// The colour keys of those texture entries.
    pub texture_color_keys: &'a [TextureColorKey],
}

/// A parsed and checked scene file. Only [`Scene::parse`] (and
/// [`Scene::load`]) make one; every float in it is finite, every range
/// checked, every texture entry decoded.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct Scene {
    /// The stage-setup file, relative to the scene file.
    pub setup: PathBuf,
    /// Render-target size `[width, height]`.
    pub size: [u32; 2],
    /// Clear colour.
    pub clear: ColorValue,
    /// The API whose pixel-centre convention the scene follows (default `"d3d9"`).
    pub api: Api,
    /// The render target's format (default `"A8R8G8B8"`).
    pub format: TargetFormat,
    /// Geometry.
    pub geometry: Geometry,
    /// Camera; `None` draws the geometry in clip space.
    pub camera: Option<Camera>,
    /// The light.
    pub light: Light,
    /// The scene's `[textures]` by stage, overriding the setup's
    /// `SetTexture` ([`crate::scene_texture`]).
    pub texture_sources: Vec<(usize, TextureSource)>,
    /// The `color_key` of the scene's `[textures]` entries, by stage.
    pub texture_color_keys: Vec<TextureColorKey>,
    /// The `[[passes]]` after the scene's own setup (the first pass,
    /// which clears the target); each loads what the earlier ones drew.
    pub further_passes: Vec<Pass>,
    /// The name of the scene's own technique (`technique`, default the
    /// setup file's stem).
    pub technique: String,
    /// `[[fallback]]`: other techniques in the order a card tries them.
    pub fallbacks: Vec<Fallback>,
    /// `[animation]`: the object's spin and the bump matrix's turn per frame.
    pub animation: Animation,
    /// The animation frame this scene is at ([`Scene::at_frame`]; 0 as loaded).
    pub frame: u32,
    /// The directory of the scene file.
    pub base_dir: PathBuf,
    /// The scene file.
    pub file: PathBuf,
}

/// The most `[[passes]]` a scene may list.
pub const MAX_PASSES: usize = 8;

/// The most `[[fallback]]` techniques a scene may list.
pub const MAX_FALLBACKS: usize = 8;

/// A scene file could not be loaded.
#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    /// The file could not be read.
    #[error("{path}: cannot read scene: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The error.
        source: std::io::Error,
    },
    /// The file is malformed or holds an invalid value.
    #[error("{0}")]
    Invalid(Diagnostics),
    /// A stage setup (`.tss`) was given where a scene is read.
    #[error(
        "{path}: is a stage setup (.tss), and this command takes a scene .toml\n  \
         help: write a scene naming it (`setup = \"{}\"`, docs/scene-format.md); \
         `texstage explain` also takes a .tss alone",
        path.file_name().map_or_else(String::new, |n| n.to_string_lossy().into_owned())
    )]
    SetupNotScene {
        /// The file given.
        path: PathBuf,
    },
}

/// Converts a byte offset in `text` to a 1-based line and column.
pub fn line_col(text: &str, offset: usize) -> (u32, u32) {
    let mut line = 1u32;
    let mut col = 1u32;
    for (i, ch) in text.char_indices() {
        if i >= offset {
            break;
        }
        if ch == '\n' {
            line += 1;
            col = 1;
        } else {
            col += 1;
        }
    }
    (line, col)
}

impl Scene {
    /// Reads and checks a scene file.
    pub fn load(path: &Path) -> Result<Scene, SceneError> {
        if path.extension().is_some_and(|e| e.eq_ignore_ascii_case("tss")) {
            return Err(SceneError::SetupNotScene {
                path: path.to_path_buf(),
            });
        }
        let text = crate::text_file::read(path).map_err(|source| SceneError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Self::parse(&text, path)
    }

    /// Parses scene text; `path` names it in errors and is the base for relative paths.
    pub fn parse(text: &str, path: &Path) -> Result<Scene, SceneError> {
        let raw: raw::RawScene = toml::from_str(text).map_err(|e| {
            let (line, col) = e.span().map_or((1, 1), |s| line_col(text, s.start));
            SceneError::Invalid(Diagnostics::one(
                Diagnostic {
                    severity: Severity::Error,
                    location: SourceLocation::new(path, line, col),
                    message: e.message().to_string(),
                    help: Some("see docs/scene-format.md for the keys a scene file accepts".into()),
                    source_line: None,
                }
                .with_source(text),
            ))
        })?;
        let mut scene = check::Checker::new(text, path).scene(raw)?;
        scene.base_dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
        scene.file = path.to_path_buf();
        Ok(scene)
    }

    /// Every pass in drawing order: the scene's own setup (with its
    /// geometry and `[textures]`) first, then each `[[passes]]` entry with
    /// its own geometry, or the scene's when it has none.
    pub fn passes(&self) -> impl Iterator<Item = PassSpec<'_>> {
        let rest = self.further_passes.iter().enumerate().map(|(i, p)| PassSpec {
            index: i + 1,
            setup_path: self.base_dir.join(&p.setup),
            geometry: p.geometry.as_ref().unwrap_or(&self.geometry),
            texture_sources: &p.texture_sources,
            texture_color_keys: &p.texture_color_keys,
        });
        std::iter::once(self.first_pass()).chain(rest)
    }

    /// The first pass: the scene's own setup, geometry and `[textures]`.
    pub fn first_pass(&self) -> PassSpec<'_> {
        PassSpec {
            index: 0,
            setup_path: self.setup_path(),
            geometry: &self.geometry,
            texture_sources: &self.texture_sources,
            texture_color_keys: &self.texture_color_keys,
        }
    }

    /// The geometry pass `index` draws (0: the scene's own setup; a
    /// `[[passes]]` entry without `[passes.geometry]`, or an index past
    /// the last pass, draws the scene's `[geometry]`).
    pub fn pass_geometry(&self, index: usize) -> &Geometry {
        index
            .checked_sub(1)
            .and_then(|i| self.further_passes.get(i))
            .and_then(|p| p.geometry.as_ref())
            .unwrap_or(&self.geometry)
    }

    /// The scene's cube textures (`kind = "cube"` entries), by stage.
    pub fn cube_sources(&self) -> Vec<(usize, crate::scene_cube::CubeSource)> {
        self.texture_sources
            .iter()
            .filter_map(|(n, s)| match s {
                TextureSource::Cube(c) => Some((*n, c.clone())),
                _ => None,
            })
            .collect()
    }

    /// The scene's PNG texture overrides (path and table `file` forms), by
    /// stage, resolved against the scene's directory; see
    /// [`Scene::texture_sources`] for every entry.
    pub fn texture_overrides(&self) -> Vec<(usize, PathBuf)> {
        self.texture_sources
            .iter()
            .filter_map(|(n, s)| match s {
                TextureSource::File { path, .. } => Some((*n, self.base_dir.join(path))),
                _ => None,
            })
            .collect()
    }

    /// The scene's own technique, then each `[[fallback]]` as a scene of
    /// its own (its setup, geometry, light, textures and passes; the rest
    /// the scene's), in the order a card tries them.
    pub fn techniques(&self) -> Vec<Scene> {
        let own = Scene {
            fallbacks: Vec::new(),
            ..self.clone()
        };
        let rest = self.fallbacks.iter().map(|f| Scene {
            setup: f.setup.clone(),
            technique: f.name.clone(),
            geometry: f.geometry.clone().unwrap_or_else(|| self.geometry.clone()),
            light: f.light.unwrap_or(self.light),
            texture_sources: f.texture_sources.clone(),
            texture_color_keys: f.texture_color_keys.clone(),
            further_passes: f.passes.clone(),
            fallbacks: Vec::new(),
            ..self.clone()
        });
        std::iter::once(own).chain(rest).collect()
    }

    /// The scene at animation frame `frame`: its light, and each
    /// fallback's own, turned by their `orbit` ([`Light::at_frame`]); every
    /// geometry turned by `[animation] spin_deg_per_frame`; the frame kept
    /// for the bump matrix's turn ([`Scene::bump_matrix_turn_deg`]).
    pub fn at_frame(&self, frame: u32) -> Scene {
        let mut scene = self.clone();
        scene.frame = frame;
        scene.light = self.light.at_frame(frame);
        let a = self.animation;
        let spin = |g: &mut Geometry| g.rotate_deg = a.rotate_at(g.rotate_deg, frame);
        spin(&mut scene.geometry);
        for p in &mut scene.further_passes {
            p.geometry.as_mut().map(spin);
        }
        for f in &mut scene.fallbacks {
            f.light = f.light.map(|l| l.at_frame(frame));
            f.geometry.as_mut().map(spin);
            for p in &mut f.passes {
                p.geometry.as_mut().map(spin);
            }
        }
        scene
    }

    /// The bump matrix's turn at this scene's frame, degrees
    /// ([`Animation::bump_turn_at`]).
    pub fn bump_matrix_turn_deg(&self) -> f32 {
        self.animation.bump_turn_at(self.frame)
    }

    /// True when something of the scene moves from frame to frame: a
    /// light, the object or the bump matrix.
    pub fn is_animated(&self) -> bool {
        self.animation.is_animated()
            || self.light.orbit.is_some()
            || self
                .fallbacks
                .iter()
                .any(|f| f.light.is_some_and(|l| l.orbit.is_some()))
    }

    /// The setup file, resolved against the scene's directory.
    pub fn setup_path(&self) -> PathBuf {
        self.base_dir.join(&self.setup)
    }
}
