//! Explicit vertices in a scene (`[geometry] shape = "triangles" | "strip"`
//! with `[[geometry.vertices]]`), and the checks that make them one
//! Direct3D vertex format.
//!
//! A vertex is either pre-transformed, `xyzrhw = [x, y, z, rhw]` (screen
//! pixels, D3DFVF_XYZRHW: no transform, the viewport already applied), or
//! `position = [x, y, z]` / `[x, y, z, w]`: clip space without a camera,
//! world space through the scene's camera with one. `diffuse` and
//! `specular` default to Direct3D's values for a vertex without them,
//! opaque white and 0 (DXVK's fixed-function vertex shader key,
//! `D3D9FFShaderKeyVSData::HasColor0/HasColor1`; MSDN "D3DDECLUSAGE"),
//! and `tex = [[u, v], [u, v, w], ...]` gives up to 8 sets of 1–4
//! components; the components a set lacks get Direct3D's values
//! ([`crate::texcoord::complete`], docs/sources.md d.14).
//!
//! Every vertex of a scene has the same format: all pre-transformed or all
//! not, the same number of sets with the same sizes.

use serde::Deserialize;

use crate::scene::ColorValue;

/// The most texture-coordinate sets a vertex carries (`D3DFVF_TEX8`).
pub const MAX_TEXCOORD_SETS: usize = 8;

/// One `[[geometry.vertices]]` entry as written.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneVertex {
    /// Pre-transformed screen position (pixels) and reciprocal homogeneous w.
    #[serde(default)]
    pub xyzrhw: Option<[f32; 4]>,
    /// Clip-space (no camera) or world-space (with a camera) position, 3 or 4 components.
    #[serde(default)]
    pub position: Option<Vec<f32>>,
    /// Diffuse colour (default opaque white).
    #[serde(default)]
    pub diffuse: Option<ColorValue>,
    /// Specular colour (default 0).
    #[serde(default)]
    pub specular: Option<ColorValue>,
    /// Texture-coordinate sets 0.., 1–4 components each.
    #[serde(default)]
    pub tex: Vec<Vec<f32>>,
}

/// A problem with the scene's vertices: what, the vertex (index into the
/// list, for the location) and a fix.
#[derive(Debug, Clone, PartialEq)]
pub struct VertexProblem {
    /// The vertex the problem is at; `None` for the list as a whole.
    pub vertex: Option<usize>,
    /// What is wrong.
    pub message: String,
    /// How to fix it.
    pub help: String,
}

fn problem(vertex: Option<usize>, message: String, help: &str) -> VertexProblem {
    VertexProblem {
        vertex,
        message,
        help: help.into(),
    }
}

impl SceneVertex {
    /// True for a pre-transformed (`xyzrhw`) vertex.
    pub fn is_pretransformed(&self) -> bool {
        self.xyzrhw.is_some()
    }

    /// The sizes of the vertex's coordinate sets.
    pub fn set_sizes(&self) -> Vec<usize> {
        self.tex.iter().map(Vec::len).collect()
    }

    fn check(&self, i: usize) -> Result<(), VertexProblem> {
        let at = Some(i);
        let floats = self
            .xyzrhw
            .iter()
            .flatten()
            .chain(self.position.iter().flatten())
            .chain(self.tex.iter().flatten())
            .copied()
            .chain(self.diffuse.iter().flat_map(|c| c.to_unit()))
            .chain(self.specular.iter().flat_map(|c| c.to_unit()));
        if let Some(v) = floats.clone().find(|v| !v.is_finite()) {
            return Err(problem(
                at,
                format!("vertex {i} holds a non-finite value ({v})"),
                "write finite numbers",
            ));
        }
        if let Some(v) = floats.clone().find(|v| crate::tss::is_denormal(*v)) {
            return Err(problem(
                at,
                format!("vertex {i} holds a denormal value ({v:e}): cards and Vulkan drivers flush it to 0"),
                "write 0, or a number of magnitude at least 1.2e-38 (f32's smallest normal)",
            ));
        }
        match (&self.xyzrhw, &self.position) {
            (Some(_), Some(_)) => {
                return Err(problem(
                    at,
                    format!("vertex {i} has both xyzrhw and position"),
                    "a vertex is pre-transformed (xyzrhw) or not (position); keep one",
                ))
            }
            (None, None) => {
                return Err(problem(
                    at,
                    format!("vertex {i} has no position"),
                    "add xyzrhw = [x, y, z, rhw] (screen pixels) or position = [x, y, z]",
                ))
            }
            (Some([.., rhw]), None) if *rhw <= 0.0 => {
                return Err(problem(
                    at,
                    format!("vertex {i} has rhw = {rhw}; it must be positive"),
                    "rhw is 1/w of the vertex; use e.g. 1.0 (no perspective)",
                ))
            }
            (None, Some(p)) if !(3..=4).contains(&p.len()) => {
                return Err(problem(
                    at,
                    format!("vertex {i} has a position of {} components", p.len()),
                    "write position = [x, y, z] or [x, y, z, w]",
                ))
            }
            (None, Some(p)) if p.len() == 4 && p[3] <= 0.0 => {
                return Err(problem(
                    at,
                    format!("vertex {i} has w = {}; texstage does not clip", p[3]),
                    "keep every vertex in front of the eye (w > 0)",
                ))
            }
            _ => {}
        }
        if self.tex.len() > MAX_TEXCOORD_SETS {
            return Err(problem(
                at,
                format!("vertex {i} has {} texture-coordinate sets", self.tex.len()),
                "Direct3D vertices carry at most 8 sets (D3DFVF_TEX8)",
            ));
        }
        if let Some((set, t)) = self
            .tex
            .iter()
            .enumerate()
            .find(|(_, t)| !(1..=4).contains(&t.len()))
        {
            return Err(problem(
                at,
                format!("vertex {i} set {set} has {} components", t.len()),
                "a texture-coordinate set has 1 to 4 components (D3DFVF_TEXCOORDSIZE1..4)",
            ));
        }
        Ok(())
    }
}

/// How the vertices form triangles.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Primitive {
    /// Every three vertices form a triangle (`D3DPT_TRIANGLELIST`).
    #[default]
    TriangleList,
    /// Each vertex after the second forms a triangle with the two before it
    /// (`D3DPT_TRIANGLESTRIP`).
    TriangleStrip,
}

/// Checks a vertex list for `primitive`: each vertex alone, then that
/// they share one format and that their count makes whole triangles.
pub fn check_vertices(vertices: &[SceneVertex], primitive: Primitive) -> Result<(), VertexProblem> {
    for (i, v) in vertices.iter().enumerate() {
        v.check(i)?;
    }
    let n = vertices.len();
    match primitive {
        Primitive::TriangleList if n < 3 || !n.is_multiple_of(3) => {
            return Err(problem(
                None,
                format!("a triangle list needs a multiple of 3 vertices, found {n}"),
                "add or remove vertices, or use shape = \"strip\"",
            ))
        }
        Primitive::TriangleStrip if n < 3 => {
            return Err(problem(
                None,
                format!("a triangle strip needs at least 3 vertices, found {n}"),
                "add vertices",
            ))
        }
        _ => {}
    }
    let first = &vertices[0];
    for (i, v) in vertices.iter().enumerate().skip(1) {
        if v.is_pretransformed() != first.is_pretransformed() {
            return Err(problem(
                Some(i),
                format!("vertex {i} mixes xyzrhw and position vertices"),
                "one scene has one vertex format: write every vertex with xyzrhw or every one with position",
            ));
        }
        if v.set_sizes() != first.set_sizes() {
            return Err(problem(
                Some(i),
                format!(
                    "vertex {i} has texture-coordinate sets of sizes {:?}, vertex 0 {:?}",
                    v.set_sizes(),
                    first.set_sizes()
                ),
                "every vertex gives the same sets with the same number of components (one vertex format)",
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(text: &str) -> SceneVertex {
        toml::from_str(text).expect("vertex parses")
    }

    #[test]
    fn a_good_list_passes_and_bad_vertices_name_themselves() {
        let a = v("xyzrhw = [0.0, 0.0, 0.5, 1.0]\ntex = [[0.0, 0.0]]");
        assert!(check_vertices(&[a.clone(), a.clone(), a.clone()], Primitive::TriangleList).is_ok());
        assert!(check_vertices(&[a.clone(), a.clone()], Primitive::TriangleStrip).is_err());
        let bad_rhw = v("xyzrhw = [0.0, 0.0, 0.5, 0.0]");
        let e = check_vertices(&[a.clone(), a.clone(), bad_rhw], Primitive::TriangleList).unwrap_err();
        assert_eq!(e.vertex, Some(2));
        assert!(e.message.contains("rhw"), "{e:?}");
        let clip = v("position = [0.0, 0.0, 0.5]\ntex = [[0.0, 0.0]]");
        let e = check_vertices(&[a.clone(), clip, a.clone()], Primitive::TriangleList).unwrap_err();
        assert!(e.message.contains("mixes"), "{e:?}");
        let three = v("xyzrhw = [0.0, 0.0, 0.5, 1.0]\ntex = [[0.0, 0.0, 0.0]]");
        let e = check_vertices(&[a.clone(), a.clone(), three], Primitive::TriangleList).unwrap_err();
        assert!(e.message.contains("sizes"), "{e:?}");
        let nine = v(
            "xyzrhw = [0.0, 0.0, 0.5, 1.0]\ntex = [[0.0],[0.0],[0.0],[0.0],[0.0],[0.0],[0.0],[0.0],[0.0]]",
        );
        assert!(nine
            .check(0)
            .unwrap_err()
            .message
            .contains("9 texture-coordinate sets"));
        let five = v("position = [0.0, 0.0, 0.5]\ntex = [[0.0, 0.0, 0.0, 0.0, 0.0]]");
        assert!(five.check(0).unwrap_err().message.contains("5 components"));
    }
}
