//! The checked geometry of a scene or a pass (`[geometry]`,
//! `[passes.geometry]`): the shape drawn, generated-quad options and
//! explicit vertices. Built by `check` from the raw table.

use serde::Deserialize;

use super::value::{ColorValue, HexColor};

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

/// Emboss texture-coordinate offsetting (the lecture's §1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EmbossOffset {
    /// The coordinate set that receives set 0 shifted by the light (1..=7).
    pub set: u8,
    /// The lecture's Scale (≪ 1), finite.
    pub scale: f32,
}

/// The most quads per side of a tessellated quad.
pub const MAX_DIVISIONS: u32 = 512;

/// What a scene (or a pass) draws: checked, every float finite, explicit
/// vertices of one Direct3D vertex format ([`crate::vertices::check_vertices`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Geometry {
    /// The shape.
    pub shape: Shape,
    /// Quads per side of a tessellated quad (1..=[`MAX_DIVISIONS`]).
    pub divisions: u32,
    /// Side length of the tessellated quad in world units.
    pub extent: f32,
    /// Per-vertex diffuse colour.
    pub diffuse: ColorValue,
    /// Per-vertex specular colour.
    pub specular: ColorValue,
    /// Scale of texture-coordinate set 0 (repeat count).
    pub uv_scale: [f32; 2],
    /// Put the normalised tangent-space light vector, encoded, in the diffuse colour.
    pub light_in_diffuse: bool,
    /// Emboss coordinate shifting.
    pub emboss: Option<EmbossOffset>,
    /// Rotation of the tessellated quad about x, then y, then z, in degrees;
    /// its tangent frame turns with it.
    pub rotate_deg: [f32; 3],
    /// Components per coordinate set (`D3DFVF_TEXCOORDSIZEn`), sets 0..;
    /// missing components get Direct3D's values ([`crate::texcoord`]).
    pub texcoord_sizes: crate::texcoord::TexCoordSizes,
    /// Explicit vertices (`shape = "triangles"` or `"strip"`), see [`crate::vertices`].
    pub vertices: Vec<crate::vertices::SceneVertex>,
    /// Put the unnormalised tangent-space vector to the light (L − V, or the
    /// light direction) in this coordinate set (0..=7) as (x, y, z, 1), for a
    /// normalisation cube map.
    pub light_in_texcoord: Option<u8>,
}

impl Default for Geometry {
    fn default() -> Self {
        Self {
            shape: Shape::default(),
            divisions: 8,
            extent: 2.0,
            diffuse: ColorValue::Hex(HexColor(0xffff_ffff)),
            specular: ColorValue::Hex(HexColor(0)),
            uv_scale: [1.0, 1.0],
            light_in_diffuse: false,
            emboss: None,
            rotate_deg: [0.0; 3],
            texcoord_sizes: Default::default(),
            vertices: Vec::new(),
            light_in_texcoord: None,
        }
    }
}
