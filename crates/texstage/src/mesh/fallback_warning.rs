//! The warning a scene gets when vertices of one of its meshes take the
//! fallback tangent frame ([`crate::mesh::Frame::fallback`]): texture
//! coordinates that span no area, or a tangent along the normal, give the
//! defined frame of docs/scene-format.md ("Meshes", "Tangent frames"), and
//! the user is told so. The library returns the warnings; the CLI prints
//! them (`texstage render`, `check`, `view`).

use std::fmt;
use std::path::PathBuf;

use glam::Vec2;
use texstage_model::scene::{Geometry, Scene, Shape};

use super::{for_geometry, tangent_fallbacks, TangentFallbacks};

/// Where the tangent frames are documented, as the warning points to it.
pub const TANGENT_FRAME_DOCS: &str = "docs/scene-format.md, \"Meshes\", \"Tangent frames\"";

/// One geometry of a scene with vertices on the fallback tangent frame.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TangentFallbackWarning {
    /// The scene file.
    pub scene: PathBuf,
    /// Which geometry: `[geometry]`, or a `[[passes]]` entry's own.
    pub geometry: String,
    /// The mesh: the OBJ file as the scene names it, or the generated shape.
    pub mesh: String,
    /// How many vertices took the fallback frame, and why.
    pub fallbacks: TangentFallbacks,
}

impl fmt::Display for TangentFallbackWarning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let n = &self.fallbacks;
        let mut reasons = Vec::new();
        if n.no_tangent > 0 {
            reasons.push(format!(
                "{} because no triangle they belong to has texture coordinates spanning an area \
                 (after uv_scale)",
                n.no_tangent
            ));
        }
        if n.along_normal > 0 {
            reasons.push(format!(
                "{} because their tangent (along increasing u) lies along the normal",
                n.along_normal
            ));
        }
        write!(
            f,
            "{}: warning: {} ({}): {} of {} vertices take the fallback tangent frame \
             (T from the world axis least aligned with N, B = −(N × T)): {}\n  help: give the \
             mesh texture coordinates that vary across each triangle for a frame that follows \
             the texture; see {TANGENT_FRAME_DOCS}",
            self.scene.display(),
            self.geometry,
            self.mesh,
            n.total(),
            n.vertices,
            reasons.join(", ")
        )
    }
}

/// The mesh `g` draws, named for a warning: the OBJ file as the scene
/// names it, or the generated shape.
fn mesh_name(g: &Geometry) -> String {
    match (&g.obj, g.shape) {
        (Some(obj), _) => format!("mesh {}", obj.path.display()),
        (None, Shape::Sphere) => "shape \"sphere\"".into(),
        (None, Shape::Torus) => "shape \"torus\"".into(),
        (None, Shape::Cube) => "shape \"cube\"".into(),
        (None, shape) => format!("shape {shape:?}"),
    }
}

/// One warning per mesh geometry of `scene` (its `[geometry]` and each
/// `[[passes]]` entry's own) with vertices on the fallback tangent frame;
/// none for a scene whose meshes all have frames of their own, or that
/// draws no mesh.
pub fn tangent_frame_warnings(scene: &Scene) -> Vec<TangentFallbackWarning> {
    let mut seen: Vec<&Geometry> = Vec::new();
    let mut warnings = Vec::new();
    for pass in scene.passes() {
        let g = pass.geometry;
        if seen.iter().any(|s| std::ptr::eq(*s, g)) {
            continue;
        }
        seen.push(g);
        let Some(mesh) = for_geometry(g) else {
            continue;
        };
        let fallbacks = tangent_fallbacks(&mesh, Vec2::from(g.uv_scale));
        if fallbacks.total() == 0 {
            continue;
        }
        let geometry = if std::ptr::eq(g, &scene.geometry) {
            "[geometry]".to_string()
        } else {
            format!("[[passes]] entry {}'s [passes.geometry]", pass.index)
        };
        warnings.push(TangentFallbackWarning {
            scene: scene.file.clone(),
            geometry,
            mesh: mesh_name(g),
            fallbacks,
        });
    }
    warnings
}
