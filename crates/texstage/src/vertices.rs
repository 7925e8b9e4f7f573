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
use texstage_model::HostVertex;

use crate::geometry::view_projection;

/// Direct3D's diffuse colour for a vertex without one: opaque white
/// (DXVK `D3D9FFShaderKeyVSData::HasColor0`; MSDN "D3DDECLUSAGE").
pub const DEFAULT_DIFFUSE: Vec4 = Vec4::ONE;
/// Direct3D's specular colour for a vertex without one: 0 (`HasColor1`).
pub const DEFAULT_SPECULAR: Vec4 = Vec4::ZERO;
/// What a coordinate set the vertices do not carry reads as: (0, 0, 0, 0).
/// Direct3D leaves it undefined; this is texstage's choice.
pub const MISSING_SET: Vec4 = Vec4::ZERO;

/// The vertices of a draw, with how they form triangles.
#[derive(Debug, Clone, PartialEq)]
pub struct DrawGeometry {
    /// The vertices as the host uploads them.
    pub data: Vec<HostVertex>,
    /// List or strip.
    pub primitive: Primitive,
    /// True when the vertices were pre-transformed (`xyzrhw`, or
    /// `SetFVF(D3DFVF_XYZRHW)`): texture matrices do not apply to them
    /// (docs/sources.md d.14, DXVK PR #4015).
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
            let pre = g.vertices.first().is_some_and(SceneVertex::is_pretransformed);
            let vertices = g
                .vertices
                .iter()
                .map(|v| host_vertex(scene, g.shape, v))
                .collect();
            (vertices, primitive, pre)
        }
        None => {
            let data = crate::geometry::build_for(scene, g);
            // A generated quad without a camera lies in clip space with w = 1:
            // the same as screen pixels with rhw = 1, so XYZRHW may draw it.
            let flat_in_clip_space = g.shape == Shape::FullscreenQuad || scene.camera.is_none();
            if fvf.is_some_and(VertexFormat::is_pretransformed) && !flat_in_clip_space {
                return Err(mismatch(
                    "the setup's SetFVF declares D3DFVF_XYZRHW, but the scene's tessellated quad goes through its camera".into(),
                    "remove the scene's [camera], or declare D3DFVF_XYZ",
                ));
            }
            let pre = fvf.is_some_and(VertexFormat::is_pretransformed);
            (data, Primitive::TriangleList, pre)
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
    if vertices.is_empty() {
        // A mesh whose every triangle faces away from the eye draws
        // nothing, as Direct3D's culled DrawPrimitive does: the target keeps
        // what it held. Vulkan has no empty draw, so the pass draws one
        // triangle of zero area outside the target, which covers no pixel
        // on the GPU or in the reference's rasteriser (which skips zero
        // area).
        let nowhere = HostVertex {
            position: [-2.0, -2.0, 0.5, 1.0],
            ..HostVertex::default()
        };
        vertices = vec![nowhere; 3];
    }
    Ok(DrawGeometry {
        data: vertices,
        primitive,
        pretransformed,
    })
}

/// Keeps what `f` declares and gives the rest Direct3D's defaults.
pub fn apply_format(v: &mut HostVertex, f: &VertexFormat) {
    if !f.diffuse {
        v.diffuse = DEFAULT_DIFFUSE.to_array();
    }
    if !f.specular {
        v.specular = DEFAULT_SPECULAR.to_array();
    }
    for (set, tc) in v.texcoords.iter_mut().enumerate() {
        *tc = if set < usize::from(f.tex_count) {
            complete(f.tex_sizes[set], *tc)
        } else {
            MISSING_SET.to_array()
        };
    }
}

/// One scene vertex in the host layout (positions in Direct3D clip space).
fn host_vertex(scene: &Scene, shape: Shape, v: &SceneVertex) -> HostVertex {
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
            // Scene loading checks 3 or 4 components; a hand-built vertex
            // with fewer reads 0 for the missing ones rather than panicking.
            let at = |i: usize| p.get(i).copied().unwrap_or(0.0);
            let p = Vec4::new(at(0), at(1), at(2), p.get(3).copied().unwrap_or(1.0));
            camera_position = crate::geometry::camera_view(scene, shape) * p;
            view_projection(scene) * p
        }
        // Scene loading refuses a vertex without a position; one built by
        // hand without it gets w = 0, which no triangle covers (clipped on
        // the GPU, skipped by the reference's rasteriser), not a panic.
        (None, None) => Vec4::ZERO,
    };
    let color = |c: Option<texstage_model::scene::ColorValue>, default: Vec4| {
        c.map_or(default, |c| Vec4::from(c.to_unit()))
    };
    let texcoords = std::array::from_fn(|set| match v.tex.get(set) {
        Some(t) => {
            let mut c = [0.0; 4];
            c[..t.len()].copy_from_slice(t);
            complete(t.len() as u8, c)
        }
        None => MISSING_SET.to_array(),
    });
    HostVertex {
        position: position.to_array(),
        diffuse: color(v.diffuse, DEFAULT_DIFFUSE).to_array(),
        specular: color(v.specular, DEFAULT_SPECULAR).to_array(),
        texcoords,
        camera_position: camera_position.to_array(),
        camera_normal: [0.0; 4],
    }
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
        assert_eq!(g.data.len(), 3);
        // (0, 0) with rhw 0.5: w = 2, clip = (-1, 1, 0.25)·2.
        assert_eq!(&g.data[0].position, &[-2.0, 2.0, 0.5, 2.0]);
        // Diffuse defaults to white, specular to 0; set 0 (u, v, 1, 0); set 1 missing.
        assert_eq!(
            [g.data[0].diffuse, g.data[0].specular].concat(),
            &[1.0, 1.0, 1.0, 1.0, 0.0, 0.0, 0.0, 0.0]
        );
        assert_eq!(
            g.data[0].texcoords[..2].concat(),
            &[0.5, 0.25, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0]
        );
        // (100, 50): the bottom-right corner.
        assert_eq!(&g.data[1].position, &[1.0, -1.0, 0.5, 1.0]);
        assert_eq!(&g.data[1].specular, &[0.0, 1.0, 0.0, 1.0]);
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
        assert_eq!(&g.data[0].diffuse, &[1.0; 4]);
        assert_eq!(
            g.data[0].texcoords[..2].concat(),
            &[0.5, 0.25, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0]
        );
        let rhw = VertexFormat::decode(0x104).unwrap();
        let e = build(&s, Some(&rhw)).unwrap_err();
        assert!(e.message.contains("XYZRHW"), "{e}");
    }
}
