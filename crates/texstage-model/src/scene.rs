//! Scene files (TOML): which stage setup, geometry, camera, light, textures
//! and render-target size. Unknown keys are errors (`deny_unknown_fields`),
//! and every error names `file:line:col`.
//!
//! ```toml
//! setup = "dot3.tss"              # relative to this file
//! size = [256, 256]
//! clear = "0xff000000"            # D3DCOLOR, or [r, g, b, a] in 0..1
//!
//! [geometry]
//! shape = "tessellated_quad"      # or "fullscreen_quad"
//! divisions = 8                   # quads per side (tessellated_quad)
//! extent = 2.0                    # side length in world units
//! diffuse = "0xffffffff"
//! specular = "0x00000000"
//! uv_scale = [1.0, 1.0]
//! light_in_diffuse = false        # encode the tangent-space light vector per vertex
//! emboss = { set = 1, scale = 0.004 }  # set 1 = set 0 + (du, dv)·scale
//! rotate_deg = [0.0, 30.0, 0.0]   # turn the quad (x, then y, then z), tangent frame with it
//! texcoord_sizes = [2, 2]         # components of sets 0, 1.. (default 4); see `texcoord`
//! light_in_texcoord = 1           # set 1 := unnormalised tangent-space vector to the light
//!
//! [camera]                        # optional; absent = geometry in clip space
//! eye = [0.0, -1.2, 2.2]
//! target = [0.0, 0.0, 0.0]
//! fov_y_deg = 50.0
//!
//! [light]
//! position = [0.6, 0.6, 1.5]      # or direction = [x, y, z] (towards the light)
//! tfactor = true                  # TEXTUREFACTOR := encoded tangent-space light vector
//!
//! [textures]
//! 0 = "normal.png"                # overrides the setup's SetTexture for stage 0
//! [textures.1]                    # or a table: file and/or format, inline texels
//! format = "R5G6B5"               # or DXT blocks ([`crate::scene_texture`])
//! texels = [[0xF800, 0x07E0]]
//! [textures.2]                    # a cube map ([`crate::scene_texture`], "Cube textures")
//! kind = "cube"
//! generate = "normalization_cube" # or faces = ["+x.png", "-x.png", ... six files]
//! size = 16
//! ```

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::Deserialize;

use crate::diag::{Diagnostic, Severity, SourceLocation};
use crate::scene_texture::{SceneTexture, TextureSource};
use crate::texture::MAX_TEXTURE_DIMENSION;

/// A colour written as a `D3DCOLOR` string (`"0xAARRGGBB"`) or `[r, g, b, a]` in 0..1.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(untagged)]
pub enum ColorValue {
    /// `"0xAARRGGBB"`.
    Hex(HexColor),
    /// Unit floats.
    Unit([f32; 4]),
}

/// A `D3DCOLOR` parsed from a `"0x…"` string.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct HexColor(pub u32);

impl<'de> Deserialize<'de> for HexColor {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let s = String::deserialize(d)?;
        let digits = s
            .strip_prefix("0x")
            .or_else(|| s.strip_prefix("0X"))
            .ok_or_else(|| {
                serde::de::Error::custom(format!("colour {s:?} must be \"0xAARRGGBB\" or [r, g, b, a]"))
            })?;
        u32::from_str_radix(digits, 16)
            .map(HexColor)
            .map_err(|_| serde::de::Error::custom(format!("colour {s:?} is not a hexadecimal D3DCOLOR")))
    }
}

impl ColorValue {
    /// The colour as unit floats `[r, g, b, a]`.
    pub fn to_unit(self) -> [f32; 4] {
        match self {
            ColorValue::Hex(HexColor(c)) => crate::color::d3dcolor_to_unit(c),
            ColorValue::Unit(v) => v,
        }
    }
}

/// The shape of the scene's geometry.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Shape {
    /// Two triangles covering the render target; uv (0,0) top left.
    #[default]
    FullscreenQuad,
    /// A square in the z = 0 plane split into `divisions`² quads.
    TessellatedQuad,
    /// `[[geometry.vertices]]`, every three a triangle (`D3DPT_TRIANGLELIST`).
    Triangles,
    /// `[[geometry.vertices]]` as a triangle strip (`D3DPT_TRIANGLESTRIP`).
    Strip,
}

impl Shape {
    /// The primitive of an explicit-vertex shape; `None` for generated shapes.
    pub fn primitive(self) -> Option<crate::vertices::Primitive> {
        use crate::vertices::Primitive;
        match self {
            Shape::Triangles => Some(Primitive::TriangleList),
            Shape::Strip => Some(Primitive::TriangleStrip),
            Shape::FullscreenQuad | Shape::TessellatedQuad => None,
        }
    }
}

/// The API whose rasterisation conventions the scene follows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Api {
    /// Direct3D 7: pixel centres at integer coordinates, as Direct3D 9.
    D3d7,
    /// Direct3D 8: as Direct3D 9.
    D3d8,
    /// Direct3D 9: pixel (x, y) is shaded at screen position (x, y).
    #[default]
    D3d9,
    /// Direct3D 10 and later: pixel centres at (x + 0.5, y + 0.5), as Vulkan.
    D3d10,
    /// Vulkan: pixel centres at (x + 0.5, y + 0.5).
    Vulkan,
}

/// The render target's `D3DFORMAT`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Deserialize, Default)]
pub enum TargetFormat {
    /// 8 bits per channel with alpha (`D3DFMT_A8R8G8B8`).
    #[default]
    A8R8G8B8,
    /// 8 bits per colour channel, no alpha: destination alpha reads 1.
    X8R8G8B8,
    /// 5-6-5 bits, no alpha.
    R5G6B5,
    /// 5-5-5 bits and 1 bit of alpha.
    A1R5G5B5,
    /// 5-5-5 bits, no alpha.
    X1R5G5B5,
}

impl TargetFormat {
    /// Bits of r, g, b, a the format stores (0: the channel reads as 1).
    pub fn bits(self) -> [u32; 4] {
        match self {
            TargetFormat::A8R8G8B8 => [8, 8, 8, 8],
            TargetFormat::X8R8G8B8 => [8, 8, 8, 0],
            TargetFormat::R5G6B5 => [5, 6, 5, 0],
            TargetFormat::A1R5G5B5 => [5, 5, 5, 1],
            TargetFormat::X1R5G5B5 => [5, 5, 5, 0],
        }
    }

    /// True when the format stores no alpha: what is written there is
    /// dropped and the destination alpha reads as 1.
    pub fn lacks_alpha(self) -> bool {
        self.bits()[3] == 0
    }

    /// A unit colour as the target stores it, read back as unit floats:
    /// each channel rounded to its bits (round to nearest), 1 where the
    /// format has no such channel.
    pub fn store(self, c: [f32; 4]) -> [f32; 4] {
        let bits = self.bits();
        std::array::from_fn(|i| {
            if bits[i] == 0 {
                return 1.0;
            }
            let max = ((1u32 << bits[i]) - 1) as f32;
            (c[i].clamp(0.0, 1.0) * max).round() / max
        })
    }
}

/// Where a pixel's sample point lies relative to its integer coordinates.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum PixelCentre {
    /// At (x + 0.5, y + 0.5): Vulkan, OpenGL, Direct3D 10+.
    #[default]
    HalfIntegers,
    /// At (x, y): Direct3D 9 and earlier ("Directly Mapping Texels to
    /// Pixels (Direct3D 9)", MSDN).
    Integers,
}

impl Api {
    /// The API's pixel-centre convention.
    pub fn pixel_centre(self) -> PixelCentre {
        match self {
            Api::D3d7 | Api::D3d8 | Api::D3d9 => PixelCentre::Integers,
            Api::D3d10 | Api::Vulkan => PixelCentre::HalfIntegers,
        }
    }
}

/// Emboss texture-coordinate offsetting (the lecture's §1).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EmbossOffset {
    /// The coordinate set that receives set 0 shifted by the light.
    pub set: u8,
    /// The lecture's Scale (≪ 1).
    pub scale: f32,
}

/// Geometry of the scene.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Geometry {
    /// The shape.
    #[serde(default)]
    pub shape: Shape,
    /// Quads per side of a tessellated quad.
    #[serde(default = "default_divisions")]
    pub divisions: u32,
    /// Side length of the tessellated quad in world units.
    #[serde(default = "default_extent")]
    pub extent: f32,
    /// Per-vertex diffuse colour.
    #[serde(default = "white")]
    pub diffuse: ColorValue,
    /// Per-vertex specular colour.
    #[serde(default = "transparent_black")]
    pub specular: ColorValue,
    /// Scale of texture-coordinate set 0 (repeat count).
    #[serde(default = "one_one")]
    pub uv_scale: [f32; 2],
    /// Put the normalised tangent-space light vector, encoded, in the diffuse colour.
    #[serde(default)]
    pub light_in_diffuse: bool,
    /// Emboss coordinate shifting.
    #[serde(default)]
    pub emboss: Option<EmbossOffset>,
    /// Rotation of the tessellated quad about x, then y, then z, in degrees;
    /// its tangent frame turns with it.
    #[serde(default)]
    pub rotate_deg: [f32; 3],
    /// Components per coordinate set (`D3DFVF_TEXCOORDSIZEn`), sets 0..;
    /// missing components get Direct3D's values ([`crate::texcoord`]).
    #[serde(default)]
    pub texcoord_sizes: crate::texcoord::TexCoordSizes,
    /// Explicit vertices (`shape = "triangles"` or `"strip"`), see [`crate::vertices`].
    #[serde(default)]
    pub vertices: Vec<toml::Spanned<crate::vertices::SceneVertex>>,
    /// Put the unnormalised tangent-space vector to the light (L − V, or the
    /// light direction) in this coordinate set as (x, y, z, 1), for a
    /// normalisation cube map.
    #[serde(default)]
    pub light_in_texcoord: Option<u8>,
}

impl Default for Geometry {
    fn default() -> Self {
        Self {
            shape: Shape::default(),
            divisions: default_divisions(),
            extent: default_extent(),
            diffuse: white(),
            specular: transparent_black(),
            uv_scale: one_one(),
            light_in_diffuse: false,
            emboss: None,
            rotate_deg: [0.0; 3],
            texcoord_sizes: Default::default(),
            vertices: Vec::new(),
            light_in_texcoord: None,
        }
    }
}

fn default_divisions() -> u32 {
    8
}
fn default_extent() -> f32 {
    2.0
}
fn white() -> ColorValue {
    ColorValue::Hex(HexColor(0xffff_ffff))
}
fn transparent_black() -> ColorValue {
    ColorValue::Hex(HexColor(0))
}
fn one_one() -> [f32; 2] {
    [1.0, 1.0]
}

/// A perspective camera (right-handed, y up).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Camera {
    /// Eye position.
    pub eye: [f32; 3],
    /// Point looked at.
    #[serde(default)]
    pub target: [f32; 3],
    /// Up vector.
    #[serde(default = "up")]
    pub up: [f32; 3],
    /// Vertical field of view in degrees.
    #[serde(default = "fov")]
    pub fov_y_deg: f32,
}

fn up() -> [f32; 3] {
    [0.0, 1.0, 0.0]
}
fn fov() -> f32 {
    45.0
}

/// The scene's one light.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct Light {
    /// A point light's world position.
    #[serde(default)]
    pub position: Option<[f32; 3]>,
    /// A directional light: the direction towards the light.
    #[serde(default)]
    pub direction: Option<[f32; 3]>,
    /// Store the encoded tangent-space light vector in TEXTUREFACTOR.
    #[serde(default)]
    pub tfactor: bool,
    /// The space the light vector is expressed in before it is encoded:
    /// `"tangent"` (right) or `"world"` (the lecture's rotation problem: the
    /// vector no longer matches a tangent-space normal map once the object turns).
    #[serde(default)]
    pub space: LightSpace,
}

/// See [`Light::space`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum LightSpace {
    /// Transformed into the surface's tangent space.
    #[default]
    Tangent,
    /// Left in world space.
    World,
}

/// A further pass (`[[passes]]`): drawn after the scene's own setup, over
/// the same geometry, into the same framebuffer, blended by its own
/// render state.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Pass {
    /// The pass's stage-setup file, relative to the scene file.
    pub setup: PathBuf,
    /// Texture per stage index, overriding the pass setup's `SetTexture`.
    #[serde(default)]
    pub textures: BTreeMap<String, PathBuf>,
}

/// A parsed scene file.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// The stage-setup file, relative to the scene file.
    pub setup: PathBuf,
    /// Render-target size `[width, height]`.
    #[serde(default = "default_size")]
    pub size: [u32; 2],
    /// Clear colour.
    #[serde(default = "opaque_black")]
    pub clear: ColorValue,
    /// The API whose pixel-centre convention the scene follows (default `"d3d9"`).
    #[serde(default)]
    pub api: Api,
    /// The render target's format (default `"A8R8G8B8"`).
    #[serde(default)]
    pub format: TargetFormat,
    /// Geometry.
    #[serde(default)]
    pub geometry: Geometry,
    /// Camera; `None` draws the geometry in clip space.
    #[serde(default)]
    pub camera: Option<Camera>,
    /// The light.
    #[serde(default)]
    pub light: Light,
    /// Texture per stage index (`"0"`..`"7"`), overriding the setup's
    /// `SetTexture`: a path or a table ([`crate::scene_texture`]).
    #[serde(default)]
    pub textures: BTreeMap<String, toml::Spanned<SceneTexture>>,
    /// The checked `textures` by stage (set by [`Scene::parse`]).
    #[serde(skip)]
    pub texture_sources: Vec<(usize, TextureSource)>,
    /// Further passes after the scene's own setup (the first pass, which
    /// clears the target); each loads what the earlier ones drew.
    #[serde(default)]
    pub passes: Vec<toml::Spanned<Pass>>,
    /// The directory of the scene file (set by [`Scene::load`]).
    #[serde(skip)]
    pub base_dir: PathBuf,
    /// The scene file (set by [`Scene::load`]).
    #[serde(skip)]
    pub file: PathBuf,
}

/// The most `[[passes]]` a scene may list.
pub const MAX_PASSES: usize = 8;

fn default_size() -> [u32; 2] {
    [256, 256]
}
fn opaque_black() -> ColorValue {
    ColorValue::Hex(HexColor(0xff00_0000))
}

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
    Invalid(Diagnostic),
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
    /// Reads and validates a scene file.
    pub fn load(path: &Path) -> Result<Scene, SceneError> {
        let text = std::fs::read_to_string(path).map_err(|source| SceneError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Self::parse(&text, path)
    }

    /// Parses scene text; `path` names it in errors and is the base for relative paths.
    pub fn parse(text: &str, path: &Path) -> Result<Scene, SceneError> {
        let mut scene: Scene = toml::from_str(text).map_err(|e| {
            let (line, col) = e.span().map_or((1, 1), |s| line_col(text, s.start));
            SceneError::Invalid(Diagnostic {
                severity: Severity::Error,
                location: SourceLocation::new(path, line, col),
                message: e.message().to_string(),
                help: Some("see docs/scene-format.md for the keys a scene file accepts".into()),
            })
        })?;
        scene.base_dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
        scene.file = path.to_path_buf();
        scene.validate(text)?;
        scene.texture_sources = scene.resolve_textures(text)?;
        Ok(scene)
    }

    fn error_at(&self, text: &str, key: &str, message: String, help: &str) -> SceneError {
        // Locate the key's first occurrence for the error; fall back to 1:1.
        let offset = text.find(key).unwrap_or(0);
        let (line, col) = line_col(text, offset);
        SceneError::Invalid(Diagnostic {
            severity: Severity::Error,
            location: SourceLocation::new(&self.file, line, col),
            message,
            help: Some(help.into()),
        })
    }

    fn validate(&self, text: &str) -> Result<(), SceneError> {
        let [w, h] = self.size;
        if w == 0 || h == 0 || w > MAX_TEXTURE_DIMENSION || h > MAX_TEXTURE_DIMENSION {
            return Err(self.error_at(
                text,
                "size",
                format!("render-target size {w}x{h} is out of range"),
                &format!("use 1..={MAX_TEXTURE_DIMENSION} for width and height"),
            ));
        }
        let g = &self.geometry;
        self.validate_vertices(text)?;
        if g.divisions == 0 || g.divisions > 512 {
            return Err(self.error_at(
                text,
                "divisions",
                format!("divisions = {} is out of range", g.divisions),
                "use 1..=512",
            ));
        }
        let mut floats = vec![
            ("extent", g.extent),
            ("uv_scale", g.uv_scale[0]),
            ("uv_scale", g.uv_scale[1]),
        ];
        floats.extend(g.diffuse.to_unit().map(|v| ("diffuse", v)));
        floats.extend(g.rotate_deg.map(|v| ("rotate_deg", v)));
        floats.extend(g.specular.to_unit().map(|v| ("specular", v)));
        floats.extend(self.clear.to_unit().map(|v| ("clear", v)));
        if let Some(e) = g.emboss {
            floats.push(("scale", e.scale));
            if e.set as usize >= crate::MAX_STAGES || e.set == 0 {
                return Err(self.error_at(
                    text,
                    "emboss",
                    format!("emboss set {} is out of range", e.set),
                    "use a texture-coordinate set 1..=7",
                ));
            }
        }
        if let Some(c) = self.camera {
            floats.extend(c.eye.iter().chain(&c.target).chain(&c.up).map(|&v| ("camera", v)));
            floats.push(("fov_y_deg", c.fov_y_deg));
            if !(1.0..=179.0).contains(&c.fov_y_deg) {
                return Err(self.error_at(
                    text,
                    "fov_y_deg",
                    format!("fov_y_deg = {} is out of range", c.fov_y_deg),
                    "use 1..=179 degrees",
                ));
            }
        }
        for v in self
            .light
            .position
            .iter()
            .chain(self.light.direction.iter())
            .flatten()
        {
            floats.push(("light", *v));
        }
        if let Some((key, v)) = floats.iter().find(|(_, v)| !v.is_finite()) {
            return Err(self.error_at(
                text,
                key,
                format!("{key} holds a non-finite value ({v})"),
                "write a finite number",
            ));
        }
        if self.light.position.is_some() && self.light.direction.is_some() {
            return Err(self.error_at(
                text,
                "[light]",
                "the light has both a position and a direction".into(),
                "keep one of them",
            ));
        }
        if self.passes.len() > MAX_PASSES {
            return Err(self.error_at(
                text,
                "[[passes]]",
                format!(
                    "{} passes; texstage draws at most {MAX_PASSES}",
                    self.passes.len()
                ),
                "merge passes, or split the scene",
            ));
        }
        for k in self.passes.iter().flat_map(|p| p.get_ref().textures.keys()) {
            if !matches!(k.parse::<usize>(), Ok(n) if n < crate::MAX_STAGES) {
                return Err(self.error_at(
                    text,
                    "[passes.textures]",
                    format!("pass texture key {k:?} is not a stage index"),
                    "use \"0\" to \"7\"",
                ));
            }
        }
        if let Some(set) = self.geometry.light_in_texcoord.filter(|&s| s > 7) {
            return Err(self.error_at(
                text,
                "light_in_texcoord",
                format!("light_in_texcoord = {set} is not a coordinate set"),
                "use a set from 0 to 7",
            ));
        }
        for (k, entry) in &self.textures {
            match k.parse::<usize>() {
                Ok(n) if n < crate::MAX_STAGES => {}
                _ => {
                    // Point at the entry itself (its value's span).
                    let (line, col) = line_col(text, entry.span().start);
                    return Err(SceneError::Invalid(Diagnostic {
                        severity: Severity::Error,
                        location: SourceLocation::new(&self.file, line, col),
                        message: format!("texture key {k:?} is not a stage index"),
                        help: Some("use \"0\" to \"7\"".into()),
                    }));
                }
            }
        }
        Ok(())
    }

    fn validate_vertices(&self, text: &str) -> Result<(), SceneError> {
        let g = &self.geometry;
        let located = |offset: usize, message: String, help: &str| {
            let (line, col) = line_col(text, offset);
            SceneError::Invalid(Diagnostic {
                severity: Severity::Error,
                location: SourceLocation::new(&self.file, line, col),
                message,
                help: Some(help.into()),
            })
        };
        let Some(primitive) = g.shape.primitive() else {
            if let Some(v) = g.vertices.first() {
                return Err(located(
                    v.span().start,
                    format!("vertices are given but shape is {:?}", g.shape),
                    "set shape = \"triangles\" or \"strip\" to draw them",
                ));
            }
            return Ok(());
        };
        let generated_only = [
            ("light_in_diffuse", g.light_in_diffuse),
            ("emboss", g.emboss.is_some()),
            ("texcoord_sizes", g.texcoord_sizes != Default::default()),
            ("rotate_deg", g.rotate_deg != [0.0; 3]),
        ];
        if let Some((key, _)) = generated_only.iter().find(|(_, set)| *set) {
            return Err(self.error_at(
                text,
                key,
                format!("{key} applies to generated quads, not to explicit vertices"),
                "give each vertex its own colours and coordinates (tex = [[u, v], ...])",
            ));
        }
        let vertices: Vec<_> = g.vertices.iter().map(|v| v.get_ref().clone()).collect();
        if vertices.is_empty() {
            return Err(self.error_at(
                text,
                "shape",
                format!("shape {:?} needs [[geometry.vertices]]", g.shape),
                "add vertices: [[geometry.vertices]] with xyzrhw = [x, y, z, rhw] or position = [x, y, z]",
            ));
        }
        crate::vertices::check_vertices(&vertices, primitive).map_err(|p| {
            let offset = match p.vertex {
                Some(i) => g.vertices[i].span().start,
                None => text.find("shape").unwrap_or(0),
            };
            located(offset, p.message, &p.help)
        })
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

    /// Checks and decodes every texture entry, errors located in `text`.
    fn resolve_textures(&self, text: &str) -> Result<Vec<(usize, TextureSource)>, SceneError> {
        let mut out = Vec::new();
        for (k, entry) in &self.textures {
            let stage = k.parse::<usize>().unwrap_or_default();
            let source = entry.get_ref().resolve().map_err(|e| {
                let span = e.span.unwrap_or(entry.span());
                let (line, col) = line_col(text, span.start);
                SceneError::Invalid(Diagnostic {
                    severity: Severity::Error,
                    location: SourceLocation::new(&self.file, line, col),
                    message: e.message,
                    help: Some(e.help),
                })
            })?;
            out.push((stage, source));
        }
        Ok(out)
    }

    /// The scene's PNG texture overrides (path and table `file` forms), by
    /// stage, resolved against the scene's directory; see
    /// [`Scene::texture_sources`] for every entry.
    pub fn texture_overrides(&self) -> Vec<(usize, PathBuf)> {
        self.textures
            .iter()
            .filter_map(|(k, e)| Some((k.parse::<usize>().ok()?, self.base_dir.join(e.get_ref().file()?))))
            .collect()
    }

    /// Texture overrides of `pass`, by stage, resolved against the scene's directory.
    pub fn pass_texture_overrides(&self, pass: &Pass) -> Vec<(usize, PathBuf)> {
        pass.textures
            .iter()
            .filter_map(|(k, p)| Some((k.parse::<usize>().ok()?, self.base_dir.join(p))))
            .collect()
    }

    /// The setup file, resolved against the scene's directory.
    pub fn setup_path(&self) -> PathBuf {
        self.base_dir.join(&self.setup)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn minimal_scene_takes_defaults() {
        let s = Scene::parse("setup = \"a.tss\"\n", Path::new("scenes/x.toml")).unwrap();
        assert_eq!(s.size, [256, 256]);
        assert_eq!(s.geometry.shape, Shape::FullscreenQuad);
        assert_eq!(s.setup_path(), Path::new("scenes/a.tss"));
    }

    #[test]
    fn unknown_key_is_a_located_error() {
        let text = "setup = \"a.tss\"\n[geometry]\nshape = \"fullscreen_quad\"\ncolour = 1\n";
        let e = Scene::parse(text, Path::new("s.toml")).unwrap_err().to_string();
        assert!(e.starts_with("s.toml:4:1: error:"), "{e}");
        assert!(e.contains("colour"), "{e}");
    }

    #[test]
    fn colours_accept_hex_and_unit_floats() {
        let text = "setup = \"a.tss\"\nclear = [0.0, 0.5, 1.0, 1.0]\n[geometry]\ndiffuse = \"0x80ff0000\"\n";
        let s = Scene::parse(text, Path::new("s.toml")).unwrap();
        assert_eq!(s.clear.to_unit(), [0.0, 0.5, 1.0, 1.0]);
        assert_eq!(s.geometry.diffuse.to_unit()[0], 1.0);
        let bad = Scene::parse("setup = \"a.tss\"\nclear = \"red\"\n", Path::new("s.toml")).unwrap_err();
        assert!(bad.to_string().starts_with("s.toml:2:9: error:"), "{bad}");
    }

    #[test]
    fn out_of_range_values_are_rejected() {
        for (text, needle) in [
            ("setup = \"a.tss\"\nsize = [100000, 100000]\n", "size"),
            ("setup = \"a.tss\"\n[geometry]\ndivisions = 0\n", "divisions"),
            ("setup = \"a.tss\"\n[geometry]\nextent = nan\n", "non-finite"),
            ("setup = \"a.tss\"\n[textures]\n9 = \"x.png\"\n", "stage index"),
        ] {
            let e = Scene::parse(text, Path::new("s.toml")).unwrap_err().to_string();
            assert!(e.contains(needle), "{e}");
        }
    }

    #[test]
    fn vertex_errors_are_located_at_the_vertex() {
        let v = |body: &str| format!("[[geometry.vertices]]\n{body}\n");
        let good = v("xyzrhw = [0.0, 0.0, 0.5, 1.0]");
        let head = "setup = \"a.tss\"\n[geometry]\nshape = \"triangles\"\n";
        let cases = [
            // Vertex 2 (line 8) has rhw 0.
            (
                format!("{head}{good}{good}{}", v("xyzrhw = [1.0, 0.0, 0.5, 0.0]")),
                "s.toml:8:1:",
                "rhw",
            ),
            (
                format!("{head}{good}{good}{}", v("position = [0.0, 0.0, 0.5]")),
                "s.toml:8:1:",
                "mixes",
            ),
            (
                format!("{head}{good}{good}{}", v("xyzrhw = [nan, 0.0, 0.5, 1.0]")),
                "s.toml:8:1:",
                "non-finite",
            ),
            (
                format!(
                    "{head}{good}{}",
                    v("position = [0.0, 0.0, 0.5]\nxyzrhw = [0.0, 0.0, 0.5, 1.0]")
                ),
                "s.toml:6:1:",
                "both",
            ),
            (format!("{head}{good}{good}"), "s.toml:3:1:", "multiple of 3"),
            (
                format!("setup = \"a.tss\"\n[geometry]\nshape = \"strip\"\n{good}{good}"),
                "s.toml:3:1:",
                "at least 3",
            ),
            (
                format!("setup = \"a.tss\"\n[geometry]\n{good}"),
                "s.toml:3:1:",
                "shape is",
            ),
            (
                format!("{head}emboss = {{ set = 1, scale = 0.1 }}\n{good}{good}{good}"),
                "s.toml:4:1:",
                "generated quads",
            ),
            (
                "setup = \"a.tss\"\napi = \"d3d11\"\n".to_string(),
                "s.toml:2:7:",
                "unknown variant",
            ),
        ];
        for (text, at, needle) in cases {
            let e = Scene::parse(&text, Path::new("s.toml")).unwrap_err().to_string();
            assert!(e.starts_with(at) && e.contains(needle), "{e}\n---\n{text}");
            assert!(e.contains("help:"), "{e}");
        }
        let ok = Scene::parse(
            &format!("api = \"vulkan\"\n{head}{good}{good}{good}"),
            Path::new("s.toml"),
        )
        .unwrap();
        assert_eq!(ok.api.pixel_centre(), PixelCentre::HalfIntegers);
        assert_eq!(ok.geometry.vertices.len(), 3);
    }

    #[test]
    fn cube_entries_parse_and_bad_ones_are_located() {
        let ok = "setup = \"a.tss\"\n[geometry]\nlight_in_texcoord = 1\n[textures.0]\nkind = \"cube\"\ngenerate = \"normalization_cube\"\nsize = 8\n[textures.2]\nkind = \"cube\"\nfaces = [\"a\", \"b\", \"c\", \"d\", \"e\", \"f\"]\n[textures.3]\nkind = \"2d\"\nfile = \"x.png\"\n";
        let s = Scene::parse(ok, Path::new("scenes/c.toml")).unwrap();
        assert_eq!(s.geometry.light_in_texcoord, Some(1));
        let c = s.cube_sources();
        assert_eq!(c.len(), 2);
        assert_eq!(c[0], (0, crate::scene_cube::CubeSource::Normalization(8)));
        match &c[1] {
            (2, crate::scene_cube::CubeSource::Files(f)) => assert_eq!(f[5], Path::new("f")),
            other => panic!("{other:?}"),
        }
        let cube = "[textures.0]\nkind = \"cube\"\n";
        let bad = [
            (format!("{cube}size = 4\n"), "needs faces or generate", 3),
            (format!("{cube}generate = \"sky\"\n"), "unknown generated cube", 4),
            (format!("{cube}faces = [\"a\"]\n"), "six faces, found 1", 4),
            (
                format!("{cube}generate = \"normalization_cube\"\nsize = 0\n"),
                "size 0",
                5,
            ),
            (
                format!("{cube}faces = [\"a\",\"b\",\"c\",\"d\",\"e\",\"f\"]\nsize = 4\n"),
                "only applies to a generated",
                5,
            ),
            (
                format!("{cube}file = \"x.png\"\ngenerate = \"normalization_cube\"\n"),
                "not 2D texture keys",
                4,
            ),
            (
                "[textures.0]\ngenerate = \"normalization_cube\"\n".to_string(),
                "add kind",
                3,
            ),
            (
                "[textures.0]\nkind = \"volume\"\nfile = \"x.png\"\n".to_string(),
                "unknown texture kind",
                3,
            ),
            (
                "[geometry]\nlight_in_texcoord = 8\n".to_string(),
                "not a coordinate set",
                3,
            ),
        ];
        for (tail, want, line) in bad {
            let text = format!("setup = \"a.tss\"\n{tail}");
            let e = Scene::parse(&text, Path::new("c.toml")).unwrap_err().to_string();
            assert!(
                e.contains(want) && e.contains(&format!("c.toml:{line}:")),
                "{tail}: {e}"
            );
        }
    }
}
