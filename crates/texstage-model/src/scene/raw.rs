//! The scene file as written: the private serde form [`super::check`]
//! turns into a [`super::Scene`]. Unknown keys are TOML errors
//! (`deny_unknown_fields`); every value that can still be wrong after
//! deserialisation (a range, a finite float, a key that does not apply)
//! keeps its byte span (`toml::Spanned`), so its error names the value's
//! own `file:line:col`. Defaults are applied by the checker, not here.

use std::collections::BTreeMap;
use std::path::PathBuf;

use serde::Deserialize;
use toml::Spanned;

use super::geometry::Shape;
use super::target::{Api, TargetFormat};
use super::value::ColorValue;
use super::view::LightSpace;
use crate::scene_texture::SceneTexture;
use crate::texcoord::TexCoordSizes;
use crate::vertices::SceneVertex;

/// A `[textures]` table: stage key (`"0"`..`"7"`) to entry.
pub(super) type RawTextures = BTreeMap<String, Spanned<SceneTexture>>;

/// The whole file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawScene {
    pub setup: PathBuf,
    #[serde(default)]
    pub size: Option<Spanned<[u32; 2]>>,
    #[serde(default)]
    pub clear: Option<Spanned<ColorValue>>,
    #[serde(default)]
    pub api: Api,
    #[serde(default)]
    pub format: TargetFormat,
    #[serde(default)]
    pub geometry: Option<Spanned<RawGeometry>>,
    #[serde(default)]
    pub camera: Option<Spanned<RawCamera>>,
    #[serde(default)]
    pub light: Option<Spanned<RawLight>>,
    #[serde(default)]
    pub textures: RawTextures,
    #[serde(default)]
    pub passes: Vec<Spanned<RawPass>>,
    #[serde(default)]
    pub technique: Option<String>,
    #[serde(default)]
    pub fallback: Vec<Spanned<RawFallback>>,
    #[serde(default)]
    pub animation: Option<Spanned<RawAnimation>>,
}

/// `[animation]`: what turns from frame to frame besides the light.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawAnimation {
    #[serde(default)]
    pub spin_deg_per_frame: Option<Spanned<[f32; 3]>>,
    #[serde(default)]
    pub bump_matrix_deg_per_frame: Option<Spanned<f32>>,
}

/// One `[[fallback]]` entry: another technique for cards the scene's own
/// setup does not validate on.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawFallback {
    pub name: Spanned<String>,
    pub setup: PathBuf,
    #[serde(default)]
    pub geometry: Option<Spanned<RawGeometry>>,
    #[serde(default)]
    pub light: Option<Spanned<RawLight>>,
    #[serde(default)]
    pub textures: RawTextures,
    #[serde(default)]
    pub passes: Vec<Spanned<RawPass>>,
}

/// `[geometry]`, or a pass's `[passes.geometry]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawGeometry {
    #[serde(default)]
    pub shape: Option<Spanned<Shape>>,
    #[serde(default)]
    pub divisions: Option<Spanned<u32>>,
    #[serde(default)]
    pub extent: Option<Spanned<f32>>,
    #[serde(default)]
    pub segments: Option<Spanned<[u32; 2]>>,
    #[serde(default)]
    pub radius: Option<Spanned<f32>>,
    #[serde(default)]
    pub tube_radius: Option<Spanned<f32>>,
    #[serde(default)]
    pub obj: Option<Spanned<PathBuf>>,
    #[serde(default)]
    pub diffuse: Option<Spanned<ColorValue>>,
    #[serde(default)]
    pub specular: Option<Spanned<ColorValue>>,
    #[serde(default)]
    pub uv_scale: Option<Spanned<[f32; 2]>>,
    #[serde(default)]
    pub light_in_diffuse: Option<Spanned<bool>>,
    #[serde(default)]
    pub emboss: Option<Spanned<RawEmboss>>,
    #[serde(default)]
    pub rotate_deg: Option<Spanned<[f32; 3]>>,
    #[serde(default)]
    pub texcoord_sizes: Option<Spanned<TexCoordSizes>>,
    #[serde(default)]
    pub vertices: Vec<Spanned<SceneVertex>>,
    #[serde(default)]
    pub light_in_texcoord: Option<Spanned<u8>>,
}

/// `emboss = { set, scale }`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawEmboss {
    pub set: Spanned<u8>,
    pub scale: Spanned<f32>,
}

/// `[camera]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawCamera {
    pub eye: Spanned<[f32; 3]>,
    #[serde(default)]
    pub target: Option<Spanned<[f32; 3]>>,
    #[serde(default)]
    pub up: Option<Spanned<[f32; 3]>>,
    #[serde(default)]
    pub fov_y_deg: Option<Spanned<f32>>,
}

/// `[light]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawLight {
    #[serde(default)]
    pub position: Option<Spanned<[f32; 3]>>,
    #[serde(default)]
    pub direction: Option<Spanned<[f32; 3]>>,
    #[serde(default)]
    pub tfactor: bool,
    #[serde(default)]
    pub space: LightSpace,
    #[serde(default)]
    pub orbit: Option<Spanned<RawOrbit>>,
}

/// `orbit = { axis, degrees_per_frame }`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawOrbit {
    pub axis: Spanned<[f32; 3]>,
    pub degrees_per_frame: Spanned<f32>,
}

/// One `[[passes]]` entry.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawPass {
    pub setup: PathBuf,
    #[serde(default)]
    pub geometry: Option<Spanned<RawGeometry>>,
    #[serde(default)]
    pub textures: RawTextures,
}
