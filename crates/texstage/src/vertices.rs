//! A scene's geometry as drawn: explicit `[[geometry.vertices]]` turned
//! into host vertices, or the generated quads of [`crate::geometry::build`];
//! then the setup's `SetFVF` vertex format applied to either.
//!
//! Pre-transformed (`xyzrhw`) vertices become clip space on the CPU, the
//! inverse of Direct3D's viewport mapping for a full-target viewport:
//! with w = 1/rhw, x_clip = (2x/W − 1)·w, y_clip = (1 − 2y/H)·w (Direct3D
//! clip space has y up, screen y down), z_clip = z·w. The GPU's
//! perspective division then gives back (x, y, z) on screen, and
//! interpolation divided by w = 1/rhw is Direct3D's perspective-correct
//! interpolation of pre-transformed vertices.
//!
//! Culling is not modelled: every triangle is drawn whatever its winding,
//! as with `D3DRS_CULLMODE = D3DCULL_NONE` (Direct3D's default is CCW).

use glam::Vec4;
use texstage_model::fvf::{FvfPosition, VertexFormat};
use texstage_model::scene::{Geometry, Scene, Shape};
use texstage_model::texcoord::complete;
use texstage_model::vertices::{Primitive, SceneVertex};
use texstage_shadergen::VERTEX_VEC4S;

use crate::geometry::{view_projection, Vertex};

const FLOATS: usize = VERTEX_VEC4S * 4;

/// Direct3D's diffuse colour for a vertex without one: opaque white
/// (DXVK `D3D9FFShaderKeyVSData::HasColor0`; MSDN "D3DDECLUSAGE").
pub const DEFAULT_DIFFUSE: Vec4 = Vec4::ONE;
/// Direct3D's specular colour for a vertex without one: 0 (`HasColor1`).
pub const DEFAULT_SPECULAR: Vec4 = Vec4::ZERO;
/// What a coordinate set the vertices do not carry reads as: (0, 0, 0, 0).
/// Direct3D leaves it undefined; this is texstage's choice.
pub const MISSING_SET: Vec4 = Vec4::ZERO;

/// The vertices of a draw, in the host layout, with how they form triangles.
#[derive(Debug, Clone, PartialEq)]
pub struct DrawGeometry {
    /// `VERTEX_VEC4S` vec4s per vertex.
    pub data: Vec<f32>,
    /// Number of vertices.
    pub count: u32,
    /// List or strip.
    pub primitive: Primitive,
    /// True when the vertices were pre-transformed (`xyzrhw`, or
    /// `SetFVF(D3DFVF_XYZRHW)`): texture matrices do not apply to them
    /// (peers-fixed-function.md d.14, DXVK PR #4015).
    pub pretransformed: bool,
}

/// The scene's vertices disagree with the setup's `SetFVF`.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{message}")]
pub struct FormatMismatch {
    /// What disagrees.
    pub message: String,
    /// How to fix it.
    pub help: String,
}

/// Builds what `scene` draws under the setup's vertex format `fvf`.
pub fn build(scene: &Scene, fvf: Option<&VertexFormat>) -> Result<DrawGeometry, FormatMismatch> {
    build_for(scene, &scene.geometry, fvf)
}

/// [`build`] for the geometry `g` (the scene's, or a pass's own:
/// [`texstage_model::scene::PassSpec::geometry`]) under the scene's
/// camera, light and target size.
pub fn build_for(
    scene: &Scene,
    g: &Geometry,
    fvf: Option<&VertexFormat>,
) -> Result<DrawGeometry, FormatMismatch> {
    let mismatch = |message: String, help: &str| FormatMismatch {
        message,
        help: help.into(),
    };
    let (mut vertices, primitive, pretransformed) = match g.shape.primitive() {
        Some(primitive) => {
            let given: Vec<&SceneVertex> = g.vertices.iter().collect();
            let pre = given.first().is_some_and(|v| v.is_pretransformed());
            (
                given
                    .iter()
                    .map(|v| host_vertex(scene, g.shape, v))
                    .collect::<Vec<_>>(),
                primitive,
                pre,
            )
        }
        None => {
            let (data, _) = crate::geometry::build_for(scene, g);
            // A generated quad without a camera lies in clip space with w = 1:
            // the same as screen pixels with rhw = 1, so XYZRHW may draw it.
            let flat_in_clip_space = g.shape == Shape::FullscreenQuad || scene.camera.is_none();
            if fvf.is_some_and(VertexFormat::is_pretransformed) && !flat_in_clip_space {
                return Err(mismatch(
                    "the setup's SetFVF declares D3DFVF_XYZRHW, but the scene's tessellated quad goes through its camera".into(),
                    "remove the scene's [camera], or declare D3DFVF_XYZ",
                ));
            }
            let vertices = data.chunks_exact(FLOATS).map(read_vertex).collect();
            let pre = fvf.is_some_and(VertexFormat::is_pretransformed);
            (vertices, Primitive::TriangleList, pre)
        }
    };
    if let (Some(f), Some(_)) = (fvf, g.shape.primitive()) {
        match (f.position, pretransformed) {
            (FvfPosition::Xyzrhw, false) => {
                return Err(mismatch(
                    "the setup's SetFVF declares D3DFVF_XYZRHW, but the scene's vertices give position"
                        .into(),
                    "write the vertices with xyzrhw = [x, y, z, rhw], or declare D3DFVF_XYZ",
                ))
            }
            (FvfPosition::Xyz | FvfPosition::Xyzw, true) => return Err(mismatch(
                "the setup's SetFVF declares an untransformed position, but the scene's vertices give xyzrhw"
                    .into(),
                "declare D3DFVF_XYZRHW, or write the vertices with position = [x, y, z]",
            )),
            _ => {}
        }
    }
    if let Some(f) = fvf {
        for v in &mut vertices {
            apply_format(v, f);
        }
    }
    let mut data = Vec::with_capacity(vertices.len() * FLOATS);
    for v in &vertices {
        v.write(&mut data);
    }
    Ok(DrawGeometry {
        count: vertices.len() as u32,
        data,
        primitive,
        pretransformed,
    })
}

/// Keeps what `f` declares and gives the rest Direct3D's defaults.
pub fn apply_format(v: &mut Vertex, f: &VertexFormat) {
    if !f.diffuse {
        v.diffuse = DEFAULT_DIFFUSE;
    }
    if !f.specular {
        v.specular = DEFAULT_SPECULAR;
    }
    for (set, tc) in v.texcoords.iter_mut().enumerate() {
        *tc = if set < usize::from(f.tex_count) {
            Vec4::from(complete(f.tex_sizes[set], tc.to_array()))
        } else {
            MISSING_SET
        };
    }
}

fn read_vertex(v: &[f32]) -> Vertex {
    let at = |k: usize| Vec4::from_slice(&v[4 * k..4 * k + 4]);
    Vertex {
        position: at(0),
        diffuse: at(1),
        specular: at(2),
        texcoords: std::array::from_fn(|set| at(3 + set)),
        camera_position: at(11),
        camera_normal: at(12),
    }
}

/// One scene vertex in the host layout (positions in Direct3D clip space).
fn host_vertex(scene: &Scene, shape: Shape, v: &SceneVertex) -> Vertex {
    let [width, height] = scene.size.map(|s| s as f32);
    // Camera space for texgen: a `position` vertex through the scene's view
    // (a pre-transformed one has none: Direct3D does no vertex processing
    // on XYZRHW); explicit vertices carry no normal, so it reads 0.
    let mut camera_position = Vec4::ZERO;
    let position = match (v.xyzrhw, &v.position) {
        (Some([x, y, z, rhw]), _) => {
            let w = 1.0 / rhw;
            Vec4::new(
                (2.0 * x / width - 1.0) * w,
                (1.0 - 2.0 * y / height) * w,
                z * w,
                w,
            )
        }
        (None, Some(p)) => {
            let p = Vec4::new(p[0], p[1], p[2], p.get(3).copied().unwrap_or(1.0));
            camera_position = crate::geometry::camera_view(scene, shape) * p;
            view_projection(scene) * p
        }
        (None, None) => unreachable!("the scene checks every vertex has a position"),
    };
    let color = |c: Option<texstage_model::scene::ColorValue>, default: Vec4| {
        c.map_or(default, |c| Vec4::from(c.to_unit()))
    };
    let texcoords = std::array::from_fn(|set| match v.tex.get(set) {
        Some(t) => {
            let mut c = [0.0; 4];
            c[..t.len()].copy_from_slice(t);
            Vec4::from(complete(t.len() as u8, c))
        }
        None => MISSING_SET,
    });
    Vertex {
        position,
        diffuse: color(v.diffuse, DEFAULT_DIFFUSE),
        specular: color(v.specular, DEFAULT_SPECULAR),
        texcoords,
        camera_position,
        camera_normal: Vec4::ZERO,
    }
}

/// The triangles of `count` vertices drawn as `primitive`, as vertex
/// indices, provoking (first) vertex first. A strip's triangle i is
/// (i, i+1, i+2) for even i and (i+1, i, i+2) for odd i, the order
/// Vulkan's TRIANGLE_STRIP uses (its first vertex is vertex i, the
/// provoking vertex of Vulkan's default first-vertex convention and the
/// vertex Direct3D's flat shading takes colours from: MSDN "Flat Shading
/// (Direct3D 9)" names the first vertex of the triangle).
pub fn triangles(count: usize, primitive: Primitive) -> Vec<[usize; 3]> {
    match primitive {
        Primitive::TriangleList => (0..count / 3).map(|t| [3 * t, 3 * t + 1, 3 * t + 2]).collect(),
        Primitive::TriangleStrip => (0..count.saturating_sub(2))
            .map(|i| {
                if i % 2 == 0 {
                    [i, i + 1, i + 2]
                } else {
                    [i, i + 2, i + 1]
                }
            })
            .collect(),
    }
}

/// `data` drawn as `primitive`, expanded to a triangle list (for the CPU rasteriser).
pub fn as_triangle_list(data: &[f32], primitive: Primitive) -> Vec<f32> {
    let count = data.len() / FLOATS;
    triangles(count, primitive)
        .into_iter()
        .flatten()
        .flat_map(|i| data[i * FLOATS..(i + 1) * FLOATS].iter().copied())
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    fn scene(text: &str) -> Scene {
        Scene::parse(text, Path::new("t.toml")).unwrap()
    }

    const TRI: &str = "setup = \"a.tss\"\nsize = [100, 50]\n[geometry]\nshape = \"triangles\"\n";

    #[test]
    fn xyzrhw_maps_screen_pixels_to_clip_space() {
        let s = scene(&format!(
            "{TRI}[[geometry.vertices]]\nxyzrhw = [0.0, 0.0, 0.25, 0.5]\ntex = [[0.5, 0.25]]\n\
             [[geometry.vertices]]\nxyzrhw = [100.0, 50.0, 0.5, 1.0]\nspecular = \"0xff00ff00\"\n\
             tex = [[1.0, 1.0]]\n[[geometry.vertices]]\nxyzrhw = [50.0, 25.0, 0.5, 1.0]\ntex = [[0.0, 0.0]]\n"
        ));
        let g = build(&s, None).unwrap();
        assert!(g.pretransformed);
        assert_eq!(g.count, 3);
        // (0, 0) with rhw 0.5: w = 2, clip = (-1, 1, 0.25)·2.
        assert_eq!(&g.data[0..4], &[-2.0, 2.0, 0.5, 2.0]);
        // Diffuse defaults to white, specular to 0; set 0 (u, v, 1, 0); set 1 missing.
        assert_eq!(&g.data[4..12], &[1.0, 1.0, 1.0, 1.0, 0.0, 0.0, 0.0, 0.0]);
        assert_eq!(&g.data[12..20], &[0.5, 0.25, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
        // (100, 50): the bottom-right corner.
        assert_eq!(&g.data[FLOATS..FLOATS + 4], &[1.0, -1.0, 0.5, 1.0]);
        assert_eq!(&g.data[FLOATS + 8..FLOATS + 12], &[0.0, 1.0, 0.0, 1.0]);
    }

    #[test]
    fn the_fvf_drops_and_defaults_components() {
        let s = scene(&format!(
            "{TRI}[[geometry.vertices]]\nposition = [0.0, 0.0, 0.5]\ndiffuse = \"0xff102030\"\n\
             tex = [[0.5, 0.25, 0.75], [0.1, 0.2]]\n\
             [[geometry.vertices]]\nposition = [1.0, 0.0, 0.5]\ntex = [[0.0, 0.0, 0.0], [0.0, 0.0]]\n\
             [[geometry.vertices]]\nposition = [0.0, 1.0, 0.5]\ntex = [[0.0, 0.0, 0.0], [0.0, 0.0]]\n"
        ));
        // XYZ | TEX1, set 0 of two components: diffuse dropped, set 0 (u, v, 1, 0), set 1 gone.
        let f = VertexFormat::decode(0x102).unwrap();
        let g = build(&s, Some(&f)).unwrap();
        assert!(!g.pretransformed);
        assert_eq!(&g.data[4..8], &[1.0; 4]);
        assert_eq!(&g.data[12..20], &[0.5, 0.25, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
        let rhw = VertexFormat::decode(0x104).unwrap();
        let e = build(&s, Some(&rhw)).unwrap_err();
        assert!(e.message.contains("XYZRHW"), "{e}");
    }

    #[test]
    fn strips_alternate_winding_and_keep_the_first_vertex_first() {
        assert_eq!(
            triangles(5, Primitive::TriangleStrip),
            vec![[0, 1, 2], [1, 3, 2], [2, 3, 4]]
        );
        assert_eq!(triangles(6, Primitive::TriangleList), vec![[0, 1, 2], [3, 4, 5]]);
        let data: Vec<f32> = (0..4 * FLOATS).map(|i| (i / FLOATS) as f32).collect();
        let list = as_triangle_list(&data, Primitive::TriangleStrip);
        let order: Vec<f32> = list.chunks_exact(FLOATS).map(|v| v[0]).collect();
        assert_eq!(order, vec![0.0, 1.0, 2.0, 1.0, 3.0, 2.0]);
    }
}
