//! The checked geometry of a scene or a pass (`[geometry]`,
//! `[passes.geometry]`): the shape drawn, generated-quad and mesh options,
//! a loaded OBJ mesh and explicit vertices. Built by `check` from the raw table.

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
    /// A UV sphere of `radius` about the origin, poles on ±y, split into
    /// `segments` = [around, pole to pole] quads (the pole rows triangles).
    Sphere,
    /// A torus about the y axis: ring `radius`, tube `tube_radius`, split
    /// into `segments` = [around the ring, around the tube] quads.
    Torus,
    /// A cube of edge `extent` about the origin, each face split into
    /// `divisions`² quads.
    Cube,
    /// The triangles of an OBJ file (`obj = "file.obj"`).
    Obj,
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
            _ => None,
        }
    }

    /// True for the closed meshes (sphere, torus, cube, OBJ), which are
    /// back-face culled and drawn far to near (there is no depth buffer).
    pub fn is_mesh(self) -> bool {
        matches!(self, Shape::Sphere | Shape::Torus | Shape::Cube | Shape::Obj)
    }
}

/// The triangles of an OBJ file as loaded (one index per corner), v of
/// the texture coordinates already flipped to Direct3D's (0 at the top).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ObjMesh {
    /// The file, as the scene names it (relative to the scene file).
    pub path: std::path::PathBuf,
    /// Vertex positions.
    pub positions: Vec<[f32; 3]>,
    /// Unit vertex normals (the file's, or area-weighted face normals when it has none).
    pub normals: Vec<[f32; 3]>,
    /// Texture coordinates (u, v), v downwards.
    pub uvs: Vec<[f32; 2]>,
    /// Three indices a triangle.
    pub indices: Vec<u32>,
}

/// Emboss texture-coordinate offsetting (the lecture's §1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EmbossOffset {
    /// The coordinate set that receives set 0 shifted by the light (1..=7).
    pub set: u8,
    /// The lecture's Scale (≪ 1), finite.
    pub scale: f32,
}

/// The most quads per side of a tessellated quad (and per mesh segment count).
pub const MAX_DIVISIONS: u32 = 512;

/// The fewest segments of a sphere or torus in either direction.
pub const MIN_SEGMENTS: u32 = 3;

/// What a scene (or a pass) draws: checked, every float finite, explicit
/// vertices of one Direct3D vertex format ([`crate::vertices::check_vertices`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Geometry {
    /// The shape.
    pub shape: Shape,
    /// Quads per side of a tessellated quad (1..=[`MAX_DIVISIONS`]).
    pub divisions: u32,
    /// Side length of the tessellated quad (the cube's edge) in world units.
    pub extent: f32,
    /// Segments of a sphere ([around, pole to pole]) or torus ([around
    /// the ring, around the tube]), each [`MIN_SEGMENTS`]..=[`MAX_DIVISIONS`].
    pub segments: [u32; 2],
    /// The sphere's radius, the torus's ring radius (> 0).
    pub radius: f32,
    /// The torus's tube radius (0 < tube_radius < radius).
    pub tube_radius: f32,
    /// The loaded OBJ mesh (`shape = "obj"`).
    pub obj: Option<std::sync::Arc<ObjMesh>>,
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
    /// Rotation of the tessellated quad or mesh about x, then y, then z, in
    /// degrees; its tangent frames turn with it.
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
            segments: [32, 16],
            radius: 1.0,
            tube_radius: 0.35,
            obj: None,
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
