//! The curved meshes of `[geometry]` (`sphere`, `torus`, `cube`, `obj`):
//! indexed positions, unit normals and texture coordinates in model
//! space, and the per-vertex tangent frames computed from the texture
//! coordinates ([`tangent_frames`]).
//!
//! The frame is the lecture's (§3, "Tangent space"): N along the surface
//! normal, T along increasing u, B along increasing v. Texture v grows
//! downwards (Direct3D), so on a surface whose texture reads unmirrored
//! from outside T × B = −N, as on the tessellated quad (T = +x, B = −y,
//! N = +z); where the texture is mirrored T × B = +N. The generated meshes
//! all map unmirrored: at the point of each facing +z, T = +x, B = −y.
//!
//! Per vertex: each triangle contributes its own T and B (the derivative
//! of position along u and v, Lengyel's formula, "Computing Tangent Space
//! Basis Vectors for an Arbitrary Mesh", 2001), normalised and weighted by
//! the triangle's area; T is then made orthogonal to N (Gram-Schmidt,
//! T' = normalize(T − N(N·T))) and B' = h·(N × T'), with h = −1 unless the
//! summed B points along +(N × T') (a mirrored mapping, h = +1). Fallbacks
//! (documented in docs/scene-format.md, "Meshes"):
//! - a triangle whose texture coordinates span no area contributes nothing;
//! - the vertices of a wrapped seam (same position and normal, texture
//!   coordinates a whole number apart: the sphere's and torus's u = 0 and
//!   u = 1) pool their sums, so the seam has the frame of both sides; a
//!   mirrored seam (sums pointing apart) keeps each side's own;
//! - a vertex left with no T, or a T along N, gets T' from the world axis
//!   least aligned with N (x, then y, then z on ties) made orthogonal to N,
//!   and h = −1 ([`Frame::fallback`] is set);
//! - the sphere's poles are split into one vertex per segment, u at the
//!   segment's middle, so each has the frame of its one triangle: the
//!   limit of the analytic frame along its own meridian.

use glam::{Vec2, Vec3};
use texstage_model::scene::{Geometry, ObjMesh, Shape};

/// An indexed triangle mesh in model space.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Mesh {
    /// Positions.
    pub positions: Vec<Vec3>,
    /// Unit outward normals.
    pub normals: Vec<Vec3>,
    /// Texture coordinates (u, v), v downwards, before `uv_scale`.
    pub uvs: Vec<Vec2>,
    /// Three indices a triangle.
    pub indices: Vec<u32>,
}

/// A vertex's tangent frame: orthonormal.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frame {
    /// Along increasing u.
    pub tangent: Vec3,
    /// Along increasing v.
    pub bitangent: Vec3,
    /// The surface normal.
    pub normal: Vec3,
    /// True when T came from the fallback axis (no usable u direction).
    pub fallback: bool,
}

/// The mesh of a mesh shape (`None` for the quads and explicit vertices).
pub fn for_geometry(g: &Geometry) -> Option<Mesh> {
    match g.shape {
        Shape::Sphere => Some(sphere(g.radius, g.segments[0], g.segments[1])),
        Shape::Torus => Some(torus(g.radius, g.tube_radius, g.segments[0], g.segments[1])),
        Shape::Cube => Some(cube(g.extent, g.divisions)),
        Shape::Obj => g.obj.as_deref().map(from_obj),
        Shape::FullscreenQuad | Shape::TessellatedQuad | Shape::Triangles | Shape::Strip => None,
    }
}

/// The loaded OBJ as a mesh.
pub fn from_obj(o: &ObjMesh) -> Mesh {
    Mesh {
        positions: o.positions.iter().map(|&p| Vec3::from(p)).collect(),
        normals: o.normals.iter().map(|&n| Vec3::from(n)).collect(),
        uvs: o.uvs.iter().map(|&t| Vec2::from(t)).collect(),
        indices: o.indices.clone(),
    }
}

/// The sphere's point at (u, v): longitude φ = 2π(u − ½) (u = ½ faces
/// +z, the seam at the back), colatitude θ = πv from the +y pole.
pub fn sphere_point(u: f32, v: f32) -> Vec3 {
    let (phi, theta) = (std::f32::consts::TAU * (u - 0.5), std::f32::consts::PI * v);
    Vec3::new(theta.sin() * phi.sin(), theta.cos(), theta.sin() * phi.cos())
}

/// The sphere's analytic frame at (u, v) away from the poles.
pub fn sphere_frame(u: f32, v: f32) -> [Vec3; 3] {
    let (phi, theta) = (std::f32::consts::TAU * (u - 0.5), std::f32::consts::PI * v);
    let t = Vec3::new(phi.cos(), 0.0, -phi.sin());
    let b = Vec3::new(theta.cos() * phi.sin(), -theta.sin(), theta.cos() * phi.cos());
    [t, b, sphere_point(u, v)]
}

/// A UV sphere of `radius`: `around` segments of longitude, `across`
/// rows from the +y pole to the −y pole.
pub fn sphere(radius: f32, around: u32, across: u32) -> Mesh {
    let mut m = Mesh::default();
    let push = |m: &mut Mesh, u: f32, v: f32| {
        let n = sphere_point(u, v);
        m.positions.push(n * radius);
        m.normals.push(n);
        m.uvs.push(Vec2::new(u, v));
        m.positions.len() as u32 - 1
    };
    // Rows 1..across-1 as a grid with a duplicated seam column.
    let row_start = |j: u32| (j - 1) * (around + 1);
    for j in 1..across {
        for i in 0..=around {
            push(&mut m, i as f32 / around as f32, j as f32 / across as f32);
        }
    }
    for j in 1..across - 1 {
        for i in 0..around {
            let a = row_start(j) + i;
            let c = row_start(j + 1) + i;
            m.indices.extend([a, c, a + 1, a + 1, c, c + 1]);
        }
    }
    for i in 0..around {
        let u = (i as f32 + 0.5) / around as f32;
        let top = push(&mut m, u, 0.0);
        let a = row_start(1) + i;
        m.indices.extend([top, a, a + 1]);
        let bottom = push(&mut m, u, 1.0);
        let b = row_start(across - 1) + i;
        m.indices.extend([bottom, b + 1, b]);
    }
    m
}

/// The torus's point and normal at (u, v): φ = 2π(u − ½) around the ring
/// (u = ½ faces +z), tube angle ψ = π/2 − 2πv (v = 0 on top of the tube,
/// increasing outwards and down, so v grows down the outside).
pub fn torus_point(radius: f32, tube: f32, u: f32, v: f32) -> (Vec3, Vec3) {
    let phi = std::f32::consts::TAU * (u - 0.5);
    let psi = std::f32::consts::FRAC_PI_2 - std::f32::consts::TAU * v;
    let out = Vec3::new(phi.sin(), 0.0, phi.cos());
    let n = out * psi.cos() + Vec3::Y * psi.sin();
    (out * radius + n * tube, n)
}

/// The torus's analytic frame at (u, v).
pub fn torus_frame(u: f32, v: f32) -> [Vec3; 3] {
    let phi = std::f32::consts::TAU * (u - 0.5);
    let psi = std::f32::consts::FRAC_PI_2 - std::f32::consts::TAU * v;
    let out = Vec3::new(phi.sin(), 0.0, phi.cos());
    let t = Vec3::new(phi.cos(), 0.0, -phi.sin());
    // d/dv of the point is −2π·tube·(−sin ψ·out + cos ψ·y).
    let b = out * psi.sin() - Vec3::Y * psi.cos();
    [t, b, out * psi.cos() + Vec3::Y * psi.sin()]
}

/// A torus about the y axis: ring `radius`, tube `tube`, `around` segments
/// along the ring and `across` around the tube.
pub fn torus(radius: f32, tube: f32, around: u32, across: u32) -> Mesh {
    let mut m = Mesh::default();
    for j in 0..=across {
        for i in 0..=around {
            let (u, v) = (i as f32 / around as f32, j as f32 / across as f32);
            let (p, n) = torus_point(radius, tube, u, v);
            m.positions.push(p);
            m.normals.push(n);
            m.uvs.push(Vec2::new(u, v));
        }
    }
    grid_indices(&mut m.indices, 0, around, across);
    m
}

/// Two triangles per cell of a (w + 1) × (h + 1) vertex grid starting at `base`.
fn grid_indices(out: &mut Vec<u32>, base: u32, w: u32, h: u32) {
    for j in 0..h {
        for i in 0..w {
            let a = base + j * (w + 1) + i;
            let c = a + w + 1;
            out.extend([a, c, a + 1, a + 1, c, c + 1]);
        }
    }
}

/// The cube's faces: (normal, right = T, down = B), each read unmirrored from outside.
pub const CUBE_FACES: [[Vec3; 3]; 6] = [
    [Vec3::Z, Vec3::X, Vec3::NEG_Y],
    [Vec3::NEG_Z, Vec3::NEG_X, Vec3::NEG_Y],
    [Vec3::X, Vec3::NEG_Z, Vec3::NEG_Y],
    [Vec3::NEG_X, Vec3::Z, Vec3::NEG_Y],
    [Vec3::Y, Vec3::X, Vec3::Z],
    [Vec3::NEG_Y, Vec3::X, Vec3::NEG_Z],
];

/// A cube of edge `extent`, each face `divisions`² quads with the whole
/// texture on it.
pub fn cube(extent: f32, divisions: u32) -> Mesh {
    let mut m = Mesh::default();
    for [n, t, b] in CUBE_FACES {
        let base = m.positions.len() as u32;
        for j in 0..=divisions {
            for i in 0..=divisions {
                let (u, v) = (i as f32 / divisions as f32, j as f32 / divisions as f32);
                m.positions
                    .push((n * 0.5 + t * (u - 0.5) + b * (v - 0.5)) * extent);
                m.normals.push(n);
                m.uvs.push(Vec2::new(u, v));
            }
        }
        grid_indices(&mut m.indices, base, divisions, divisions);
    }
    m
}

/// The unit vector of the world axis least aligned with `n` (x, then y,
/// then z on ties), made orthogonal to `n`: the fallback tangent.
pub fn fallback_tangent(n: Vec3) -> Vec3 {
    let a = n.abs();
    let axis = if a.x <= a.y && a.x <= a.z {
        Vec3::X
    } else if a.y <= a.z {
        Vec3::Y
    } else {
        Vec3::Z
    };
    (axis - n * n.dot(axis)).normalize()
}

/// Pools the T and B sums of the vertices of a wrapped seam: vertices at
/// the same position (to 1e-5) with the same normal (to 1e-4) whose
/// texture coordinates differ by whole numbers (the sphere's and torus's
/// u = 0 and u = 1 columns), so each gets the triangles of both sides.
/// A group whose sums point apart (a mirrored seam) is left as it is.
fn weld_wrapped_seams(mesh: &Mesh, uv_scale: Vec2, tangents: &mut [Vec3], bitangents: &mut [Vec3]) {
    use std::collections::HashMap;
    let q = |x: f32, k: f32| (x * k).round() as i64;
    let mut groups: HashMap<[i64; 8], Vec<usize>> = HashMap::new();
    for i in 0..mesh.positions.len() {
        let (p, n, t) = (mesh.positions[i], mesh.normals[i], mesh.uvs[i] * uv_scale);
        let wrapped = |x: f32| q(x, 1e4).rem_euclid(10_000);
        let key = [
            q(p.x, 1e5),
            q(p.y, 1e5),
            q(p.z, 1e5),
            q(n.x, 1e4),
            q(n.y, 1e4),
            q(n.z, 1e4),
            wrapped(t.x),
            wrapped(t.y),
        ];
        groups.entry(key).or_default().push(i);
    }
    for group in groups.values().filter(|g| g.len() > 1) {
        let t: Vec3 = group.iter().map(|&i| tangents[i]).sum();
        let b: Vec3 = group.iter().map(|&i| bitangents[i]).sum();
        let agree = group.iter().all(|&i| {
            tangents[i].dot(tangents[group[0]]) > 0.0 && bitangents[i].dot(bitangents[group[0]]) > 0.0
        });
        if agree {
            for &i in group {
                tangents[i] = t;
                bitangents[i] = b;
            }
        }
    }
}

/// Why a vertex took the fallback frame ([`Frame::fallback`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FallbackReason {
    /// No triangle it belongs to has texture coordinates spanning an area
    /// (or it belongs to none): no T at all.
    NoTangent,
    /// Its summed T lies along its normal: nothing left after Gram-Schmidt.
    TangentAlongNormal,
}

/// How many of a mesh's vertices took the fallback frame, by reason
/// ([`tangent_fallbacks`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct TangentFallbacks {
    /// The mesh's vertices.
    pub vertices: usize,
    /// Those with [`FallbackReason::NoTangent`].
    pub no_tangent: usize,
    /// Those with [`FallbackReason::TangentAlongNormal`].
    pub along_normal: usize,
}

impl TangentFallbacks {
    /// The vertices on the fallback frame, for either reason.
    pub fn total(&self) -> usize {
        self.no_tangent + self.along_normal
    }
}

/// The per-vertex tangent frames of `mesh` under texture coordinates
/// `uvs` (the mesh's, scaled as drawn); see the module notes.
pub fn tangent_frames(mesh: &Mesh, uv_scale: Vec2) -> Vec<Frame> {
    frames_and_reasons(mesh, uv_scale)
        .into_iter()
        .map(|(frame, _)| frame)
        .collect()
}

/// How many vertices of `mesh` (texture coordinates scaled by `uv_scale`,
/// as drawn) [`tangent_frames`] leaves on the fallback frame, and why.
pub fn tangent_fallbacks(mesh: &Mesh, uv_scale: Vec2) -> TangentFallbacks {
    let reasons = frames_and_reasons(mesh, uv_scale);
    let count = |r| reasons.iter().filter(|(_, why)| *why == Some(r)).count();
    TangentFallbacks {
        vertices: reasons.len(),
        no_tangent: count(FallbackReason::NoTangent),
        along_normal: count(FallbackReason::TangentAlongNormal),
    }
}

/// [`tangent_frames`] with each fallback's reason.
fn frames_and_reasons(mesh: &Mesh, uv_scale: Vec2) -> Vec<(Frame, Option<FallbackReason>)> {
    let count = mesh.positions.len();
    let mut tangents = vec![Vec3::ZERO; count];
    let mut bitangents = vec![Vec3::ZERO; count];
    for tri in mesh.indices.chunks_exact(3) {
        let [i0, i1, i2] = [0, 1, 2].map(|k| tri[k] as usize);
        let (p0, p1, p2) = (mesh.positions[i0], mesh.positions[i1], mesh.positions[i2]);
        let [t0, t1, t2] = [i0, i1, i2].map(|i| mesh.uvs[i] * uv_scale);
        let (e1, e2) = (p1 - p0, p2 - p0);
        let (d1, d2) = (t1 - t0, t2 - t0);
        let r = d1.x * d2.y - d2.x * d1.y;
        // Zero UV area (within rounding of the two products): no direction.
        if r.abs() <= f32::EPSILON * ((d1.x * d2.y).abs() + (d2.x * d1.y).abs()) {
            continue;
        }
        let area = e1.cross(e2).length();
        let t = ((e1 * d2.y - e2 * d1.y) / r).normalize_or_zero() * area;
        let b = ((e2 * d1.x - e1 * d2.x) / r).normalize_or_zero() * area;
        for i in [i0, i1, i2] {
            tangents[i] += t;
            bitangents[i] += b;
        }
    }
    weld_wrapped_seams(mesh, uv_scale, &mut tangents, &mut bitangents);
    (0..count)
        .map(|i| {
            let n = mesh.normals[i];
            let t = tangents[i];
            let ortho = t - n * n.dot(t);
            // T along N, or no T: below a millionth of its own length.
            let usable = t.length() > 0.0 && ortho.length() > 1e-6 * t.length();
            let reason = if usable {
                None
            } else if t.length() > 0.0 {
                Some(FallbackReason::TangentAlongNormal)
            } else {
                Some(FallbackReason::NoTangent)
            };
            let fallback = reason.is_some();
            let tangent = if fallback {
                fallback_tangent(n)
            } else {
                ortho.normalize()
            };
            let across = n.cross(tangent);
            let h = if !fallback && across.dot(bitangents[i]) > 0.0 {
                1.0
            } else {
                -1.0
            };
            let frame = Frame {
                tangent,
                bitangent: across * h,
                normal: n,
                fallback,
            };
            (frame, reason)
        })
        .collect()
}

pub mod fallback_warning;

#[cfg(test)]
mod tests;
