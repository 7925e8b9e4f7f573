//! Builds the scene's vertices as [`HostVertex`]es (the layout the
//! generated vertex shader reads), triangle list.
//!
//! Camera space is Direct3D's (left-handed: x right, y up, z away from the
//! eye): the right-handed view of the camera with z negated. Without a
//! camera (and always for the fullscreen quad) the implied eye sits at
//! world (0, 0, 1) looking towards −z with y up, so the unrotated quad lies
//! at camera-space z = 1 with normal (0, 0, −1), facing the eye.
//!
//! Positions follow Direct3D's clip-space convention (y up, z in 0..1);
//! texture coordinates have (0,0) at the top left, so v grows downwards.
//! The quad lies in the z = 0 plane with tangent frame T = +x (along u),
//! B = −y (along v) and N = +z: the lecture's tangent space (§3), where an
//! unperturbed normal-map texel reads (0, 0, 1).

use glam::{Mat4, Vec2, Vec3, Vec4};
use texstage_model::scene::{Geometry, LightSpace, Scene, Shape};
use texstage_model::HostVertex;

use crate::mesh::{Frame, Mesh};

/// The tangent frame of the quad (see the module notes).
pub const TANGENT: Vec3 = Vec3::X;
/// The bitangent: direction of increasing v.
pub const BITANGENT: Vec3 = Vec3::NEG_Y;
/// The quad's normal.
pub const NORMAL: Vec3 = Vec3::Z;

/// The unit vector from `world` towards the scene's light, in the tangent
/// space of `g` (the geometry drawn: the scene's, or a pass's own) at its
/// quad frame (see [`quad_frame`]).
///
/// A light exactly at the point (zero-length vector) gives (0, 0, 1): the
/// light straight overhead, which is also what the limit gives for emboss
/// (du = dv = 0, the lecture's "under the light" shortcoming).
pub fn tangent_light(scene: &Scene, g: &Geometry, world: Vec3) -> Vec3 {
    let (frame, world) = light_frame(scene, g, &quad_frame(g), world);
    tangent_light_in(scene, &frame, world)
}

/// The frame and point the light vector is computed in for a vertex at
/// `world` with the world-space frame `frame` of `g`: those themselves in
/// tangent space; with `[light] space = "world"` (the lecture's rotation
/// problem, §3) the ones the vertex had with the object unturned
/// (`rotate_deg` undone): the vector computed once for the object at rest
/// and not updated as it turns, so at `rotate_deg = [0, 0, 0]` it is the
/// tangent-space vector, and once the object turns the bricks stay lit
/// from where the light was before.
pub fn light_frame(scene: &Scene, g: &Geometry, frame: &Frame, world: Vec3) -> (Frame, Vec3) {
    match scene.light.space {
        LightSpace::Tangent => (*frame, world),
        LightSpace::World => {
            let undo = model_rotation(g).transpose();
            let rest = Frame {
                tangent: undo * frame.tangent,
                bitangent: undo * frame.bitangent,
                normal: undo * frame.normal,
                fallback: frame.fallback,
            };
            (rest, undo * world)
        }
    }
}

/// [`tangent_light`] in the world-space tangent frame `frame` (a mesh
/// vertex's, [`crate::mesh::tangent_frames`]).
pub fn tangent_light_in(scene: &Scene, frame: &Frame, world: Vec3) -> Vec3 {
    // The tangent frame is a rotation, so normalising after it is the same.
    let l = tangent_light_unnormalized_in(scene, frame, world).normalize_or_zero();
    if l == Vec3::ZERO {
        return Vec3::Z;
    }
    l
}

/// The vector from `world` to the scene's light in tangent space, not
/// normalised (L − V for a point light, the direction for a directional
/// one): what a normalisation cube map is addressed with.
pub fn tangent_light_unnormalized(scene: &Scene, g: &Geometry, world: Vec3) -> Vec3 {
    let (frame, world) = light_frame(scene, g, &quad_frame(g), world);
    tangent_light_unnormalized_in(scene, &frame, world)
}

/// [`tangent_light_unnormalized`] in the tangent frame `frame` (for
/// `[light] space = "world"` the caller passes the frame at rest,
/// [`light_frame`]).
pub fn tangent_light_unnormalized_in(scene: &Scene, frame: &Frame, world: Vec3) -> Vec3 {
    let l = match (scene.light.position, scene.light.direction) {
        (Some(p), _) => Vec3::from(p) - world,
        (None, Some(d)) => Vec3::from(d),
        (None, None) => Vec3::Z,
    };
    Vec3::new(l.dot(frame.tangent), l.dot(frame.bitangent), l.dot(frame.normal))
}

/// The quad's tangent frame ([`TANGENT`], [`BITANGENT`], [`NORMAL`])
/// turned by `g`'s rotation: the frame of the tessellated quad at every
/// vertex (exact; what [`crate::mesh::tangent_frames`] computes from its
/// texture coordinates, to rounding), and the frame TEXTUREFACTOR's light
/// is encoded in for every shape.
pub fn quad_frame(g: &Geometry) -> Frame {
    let r = model_rotation(g);
    Frame {
        tangent: r * TANGENT,
        bitangent: r * BITANGENT,
        normal: r * NORMAL,
        fallback: false,
    }
}

/// World to Direct3D camera space (see the module notes) for geometry of `shape`.
pub fn camera_view(scene: &Scene, shape: Shape) -> Mat4 {
    let flip = Mat4::from_scale(Vec3::new(1.0, 1.0, -1.0));
    let view = match (scene.camera, shape) {
        (Some(c), s) if s != Shape::FullscreenQuad => {
            glam::camera::rh::view::look_at_mat4(c.eye.into(), c.target.into(), c.up.into())
        }
        _ => glam::camera::rh::view::look_at_mat4(Vec3::Z, Vec3::ZERO, Vec3::Y),
    };
    flip * view
}

/// The tessellated quad's or mesh's rotation (x, then y, then z).
pub fn model_rotation(g: &Geometry) -> glam::Mat3 {
    let [x, y, z] = g.rotate_deg.map(f32::to_radians);
    glam::Mat3::from_rotation_z(z) * glam::Mat3::from_rotation_y(y) * glam::Mat3::from_rotation_x(x)
}

/// Encodes a unit vector as a colour the way DOT3 reads it back (x ↦ 0.5x + 0.5).
pub fn encode_vector(v: Vec3) -> Vec4 {
    (v * 0.5 + Vec3::splat(0.5)).extend(1.0)
}

/// The view-projection matrix of the scene's camera (identity without one).
pub fn view_projection(scene: &Scene) -> Mat4 {
    match scene.camera {
        None => Mat4::IDENTITY,
        Some(c) => {
            let aspect = scene.size[0] as f32 / scene.size[1] as f32;
            // Direct3D convention: NDC z in 0..1, y up (the vertex shader flips y for Vulkan).
            let proj =
                glam::camera::rh::proj::directx::perspective(c.fov_y_deg.to_radians(), aspect, 0.05, 100.0);
            let view = glam::camera::rh::view::look_at_mat4(c.eye.into(), c.target.into(), c.up.into());
            proj * view
        }
    }
}

/// Builds the scene's vertices (triangle list); explicit vertices (a
/// strip expanded) without a vertex format.
pub fn build(scene: &Scene) -> Vec<HostVertex> {
    build_for(scene, &scene.geometry)
}

/// [`build`] for the geometry `g` (the scene's, or a pass's own) under the
/// scene's camera, light and target.
#[allow(clippy::unreachable)] // with no vertex format given, build_for cannot fail
pub fn build_for(scene: &Scene, g: &Geometry) -> Vec<HostVertex> {
    if let Some(primitive) = g.shape.primitive() {
        let Ok(drawn) = crate::vertices::build_for(scene, g, None) else {
            unreachable!("without a vertex format nothing can mismatch")
        };
        return texstage_model::assembly::as_triangle_list(&drawn.data, primitive);
    }
    if let Some(mesh) = crate::mesh::for_geometry(g) {
        return build_mesh(scene, g, &mesh);
    }
    let (grid, to_world): (u32, Box<dyn Fn(f32, f32) -> Vec3>) = match g.shape {
        // Clip space directly: x, y in −1..1; the camera does not apply.
        Shape::FullscreenQuad => (1, Box::new(|s, t| Vec3::new(2.0 * s - 1.0, 1.0 - 2.0 * t, 0.0))),
        Shape::TessellatedQuad => {
            let e = g.extent;
            let r = model_rotation(g);
            (
                g.divisions,
                Box::new(move |s, t| r * Vec3::new((s - 0.5) * e, (0.5 - t) * e, 0.0)),
            )
        }
        // An OBJ shape always carries its mesh once checked.
        _ => return Vec::new(),
    };
    let frame = match g.shape {
        Shape::FullscreenQuad => Frame {
            tangent: TANGENT,
            bitangent: BITANGENT,
            normal: NORMAL,
            fallback: false,
        },
        _ => quad_frame(g),
    };
    let drawer = VertexDrawer::new(scene, g);
    let vertex_at = |i: u32, j: u32| -> HostVertex {
        let s = i as f32 / grid as f32;
        let t = j as f32 / grid as f32;
        drawer.vertex(to_world(s, t), Vec2::new(s, t), &frame)
    };
    let mut data = Vec::with_capacity((grid * grid * 6) as usize);
    for j in 0..grid {
        for i in 0..grid {
            let quad = [
                vertex_at(i, j),
                vertex_at(i + 1, j),
                vertex_at(i, j + 1),
                vertex_at(i + 1, j + 1),
            ];
            for k in [0, 2, 1, 1, 2, 3] {
                data.push(quad[k]);
            }
        }
    }
    data
}

/// What every generated vertex of one geometry shares: the transforms,
/// colours and options that turn a world position, texture coordinate and
/// tangent frame into a [`HostVertex`].
struct VertexDrawer<'a> {
    scene: &'a Scene,
    g: &'a Geometry,
    vp: Mat4,
    camera: Mat4,
    diffuse: Vec4,
    specular: Vec4,
    /// Depth fixed at 0.5 (no camera, or the fullscreen quad).
    flat_depth: bool,
}

impl<'a> VertexDrawer<'a> {
    fn new(scene: &'a Scene, g: &'a Geometry) -> Self {
        Self {
            scene,
            g,
            vp: match g.shape {
                Shape::FullscreenQuad => Mat4::IDENTITY,
                _ => view_projection(scene),
            },
            camera: camera_view(scene, g.shape),
            diffuse: Vec4::from(g.diffuse.to_unit()),
            specular: Vec4::from(g.specular.to_unit()),
            flat_depth: scene.camera.is_none() || g.shape == Shape::FullscreenQuad,
        }
    }

    /// The vertex at `world` with set-0 coordinates `st` (before
    /// `uv_scale`) and world-space tangent frame `frame`: the emboss
    /// offset, light-in-diffuse and light-in-texcoord vectors in that frame.
    fn vertex(&self, world: Vec3, st: Vec2, frame: &Frame) -> HostVertex {
        let (scene, g) = (self.scene, self.g);
        let mut position = self.vp * world.extend(1.0);
        if self.flat_depth {
            position.z = 0.5;
        }
        let uv = Vec4::new(st.x * g.uv_scale[0], st.y * g.uv_scale[1], 0.0, 1.0);
        let (light_frame, light_at) = light_frame(scene, g, frame, world);
        let light = tangent_light_in(scene, &light_frame, light_at);
        let mut texcoords = [uv; 8];
        if let Some(e) = g.emboss {
            texcoords[e.set as usize] = uv + Vec4::new(light.x * e.scale, light.y * e.scale, 0.0, 0.0);
        }
        if let Some(set) = g.light_in_texcoord {
            let l = tangent_light_unnormalized_in(scene, &light_frame, light_at);
            texcoords[usize::from(set & 7)] = l.extend(1.0);
        }
        for (tc, &size) in texcoords.iter_mut().zip(&g.texcoord_sizes.0) {
            *tc = Vec4::from(texstage_model::texcoord::complete(size, tc.to_array()));
        }
        let diffuse = if g.light_in_diffuse {
            encode_vector(light)
        } else {
            self.diffuse
        };
        HostVertex {
            position: position.to_array(),
            diffuse: diffuse.to_array(),
            specular: self.specular.to_array(),
            texcoords: texcoords.map(|t| t.to_array()),
            camera_position: self.camera.transform_point3(world).extend(1.0).to_array(),
            camera_normal: self.camera.transform_vector3(frame.normal).extend(0.0).to_array(),
        }
    }
}

/// Where the eye is, for culling and ordering a mesh: the camera's eye,
/// or (no camera: the mesh drawn straight into clip space) a view along
/// −z from infinitely far.
enum Eye {
    At(Vec3),
    AlongNegZ,
}

impl Eye {
    /// The unit-free direction from `p` towards the eye.
    fn towards(&self, p: Vec3) -> Vec3 {
        match self {
            Eye::At(e) => *e - p,
            Eye::AlongNegZ => Vec3::Z,
        }
    }

    /// Larger is farther from the eye.
    fn distance_key(&self, p: Vec3) -> f32 {
        match self {
            Eye::At(e) => (p - *e).length_squared(),
            Eye::AlongNegZ => -p.z,
        }
    }
}

/// The triangles of `mesh` that face the eye, far to near, turned by
/// `g`'s rotation, each vertex with its tangent frame.
///
/// texstage draws without a depth buffer, so a mesh is back-face culled
/// (by its geometric face normal, turned to agree with the vertex
/// normals, whatever the winding) and sorted by the distance of each
/// triangle's centroid from the eye, farthest first, as a Direct3D
/// application without a z-buffer would (the painter's algorithm). A
/// convex mesh (sphere, cube) then has no overlapping triangles; where a
/// torus seen at an angle overlaps itself, the nearer triangle is drawn
/// later and covers the farther one.
pub fn build_mesh(scene: &Scene, g: &Geometry, mesh: &Mesh) -> Vec<HostVertex> {
    let r = model_rotation(g);
    let frames = crate::mesh::tangent_frames(mesh, Vec2::from(g.uv_scale));
    let world: Vec<Vec3> = mesh.positions.iter().map(|&p| r * p).collect();
    let eye = match scene.camera {
        Some(c) => Eye::At(Vec3::from(c.eye)),
        None => Eye::AlongNegZ,
    };
    let mut facing: Vec<(f32, [usize; 3])> = mesh
        .indices
        .chunks_exact(3)
        .filter_map(|tri| {
            let idx = [0, 1, 2].map(|k| tri[k] as usize);
            let [a, b, c] = idx.map(|i| world[i]);
            let mut face = (b - a).cross(c - a);
            let normals: Vec3 = idx.iter().map(|&i| r * mesh.normals[i]).sum();
            if face.dot(normals) < 0.0 {
                face = -face;
            }
            let centroid = (a + b + c) / 3.0;
            (face.dot(eye.towards(centroid)) > 0.0).then(|| (eye.distance_key(centroid), idx))
        })
        .collect();
    facing.sort_by(|x, y| y.0.total_cmp(&x.0));
    let drawer = VertexDrawer::new(scene, g);
    let vertices: Vec<HostVertex> = (0..mesh.positions.len())
        .map(|i| {
            let f = frames[i];
            let frame = Frame {
                tangent: r * f.tangent,
                bitangent: r * f.bitangent,
                normal: r * f.normal,
                fallback: f.fallback,
            };
            drawer.vertex(world[i], mesh.uvs[i], &frame)
        })
        .collect();
    facing
        .iter()
        .flat_map(|(_, idx)| idx.iter().map(|&i| vertices[i]))
        .collect()
}

/// The D3DCOLOR encoding of the tangent-space light at the centre of the
/// quad `g` (for scenes that put the light vector in TEXTUREFACTOR).
pub fn light_tfactor(scene: &Scene, g: &Geometry) -> u32 {
    let l = tangent_light(scene, g, Vec3::ZERO);
    let enc = |v: f32| texstage_model::color::encode_signed_unit(v);
    texstage_model::color::pack_d3dcolor([enc(l.x), enc(l.y), enc(l.z), 255])
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    fn scene(text: &str) -> Scene {
        Scene::parse(text, Path::new("t.toml")).unwrap()
    }

    #[test]
    fn fullscreen_quad_covers_clip_space_with_uv_top_left() {
        let s = scene("setup = \"a.tss\"\n");
        let data = build(&s);
        assert_eq!(data.len(), 6);
        // Vertex 0: top-left, uv (0, 0).
        assert_eq!(&data[0].position, &[-1.0, 1.0, 0.5, 1.0]);
        assert_eq!(&data[0].texcoords[0][0..2], &[0.0, 0.0]);
    }

    #[test]
    fn overhead_light_encodes_straight_up() {
        let s = scene("setup = \"a.tss\"\n[light]\ndirection = [0.0, 0.0, 1.0]\n");
        assert_eq!(light_tfactor(&s, &s.geometry), 0xff80_80ff);
    }

    #[test]
    fn light_at_the_point_is_not_nan() {
        let s = scene("setup = \"a.tss\"\n[light]\nposition = [0.0, 0.0, 0.0]\n");
        assert_eq!(tangent_light(&s, &s.geometry, Vec3::ZERO), Vec3::Z);
    }

    #[test]
    fn light_along_plus_u_shifts_emboss_coordinates_along_u() {
        let s = scene("setup = \"a.tss\"\n[light]\ndirection = [1.0, 0.0, 0.0]\n[geometry]\nemboss = { set = 1, scale = 0.01 }\n");
        let data = build(&s);
        let tc0 = &data[0].texcoords[0][0..2];
        let tc1 = &data[0].texcoords[1][0..2];
        assert!((tc1[0] - tc0[0] - 0.01).abs() < 1e-6 && (tc1[1] - tc0[1]).abs() < 1e-6);
    }
    #[test]
    fn a_sphere_is_culled_to_its_near_half_and_drawn_far_to_near() {
        let s = scene("setup = \"a.tss\"\n[geometry]\nshape = \"sphere\"\nsegments = [16, 8]\n[camera]\neye = [0.0, 0.0, 4.0]\n");
        let data = build(&s);
        let all = 16 * 8 * 2 - 2 * 16;
        let drawn = data.len() / 3;
        // The eye is 4 radii away, so it sees the cap within acos(1/4) =
        // 75.5° of its direction: (1 − 1/4)/2 = 37.5 % of the surface
        // (72 of 224 triangles at this coarse tessellation, 32 %); never
        // half of it, never all.
        assert!(drawn * 4 > all && drawn * 2 < all, "{drawn} of {all}");
        let depth = |t: &[HostVertex]| -t.iter().map(|v| v.camera_position[2]).sum::<f32>();
        let order: Vec<f32> = data.chunks_exact(3).map(depth).collect();
        // Direct3D camera z grows away from the eye: far (large z) first.
        assert!(order.windows(2).all(|w| w[0] <= w[1] + 1e-4), "not far to near");
        assert!(data.iter().all(|v| v.camera_position[2] < 4.0 + 1e-4));
    }

    #[test]
    fn mesh_vectors_are_in_each_vertex_frame() {
        // A directional light along +x, the sphere's light-in-diffuse: at
        // the vertex facing +x (u = 3/4, v = 1/2), the light is straight
        // overhead, (0, 0, 1); at the vertex facing +z (u = 1/2) it runs
        // along +u, (1, 0, 0).
        let s = scene("setup = \"a.tss\"\n[light]\ndirection = [1.0, 0.0, 0.0]\n[geometry]\nshape = \"sphere\"\nsegments = [16, 8]\nlight_in_diffuse = true\nemboss = { set = 1, scale = 0.5 }\n[camera]\neye = [3.0, 0.0, 3.0]\n");
        let data = build(&s);
        let find = |u: f32, v: f32| {
            data.iter()
                .find(|h| (h.texcoords[0][0] - u).abs() < 1e-6 && (h.texcoords[0][1] - v).abs() < 1e-6)
                .unwrap()
        };
        let facing_x = find(0.75, 0.5);
        let d = facing_x.diffuse;
        assert!(
            (d[0] - 0.5).abs() < 1e-5 && (d[1] - 0.5).abs() < 1e-5 && (d[2] - 1.0).abs() < 1e-5,
            "{d:?}"
        );
        let facing_z = find(0.5, 0.5);
        let d = facing_z.diffuse;
        assert!(
            (d[0] - 1.0).abs() < 1e-5 && (d[1] - 0.5).abs() < 1e-5 && (d[2] - 0.5).abs() < 1e-5,
            "{d:?}"
        );
        // Emboss: shifted along +u by the scale there, not at all overhead.
        assert!(
            (facing_z.texcoords[1][0] - 1.0).abs() < 1e-5 && (facing_z.texcoords[1][1] - 0.5).abs() < 1e-5
        );
        assert!((facing_x.texcoords[1][0] - 0.75).abs() < 1e-5);
    }

    #[test]
    fn world_space_light_is_the_unturned_objects_tangent_light() {
        let at = |rotate: &str, space: &str| {
            let s = scene(&format!(
                "setup = \"a.tss\"\n[light]\nposition = [0.5, 0.8, 1.2]\nspace = \"{space}\"\n[geometry]\nshape = \"tessellated_quad\"\nrotate_deg = {rotate}\n"
            ));
            tangent_light_unnormalized(
                &s,
                &s.geometry,
                model_rotation(&s.geometry) * Vec3::new(0.3, -0.2, 0.0),
            )
        };
        let close = |a: Vec3, b: Vec3| (a - b).length() < 1e-5;
        // Unturned, both spaces give the same vector: no axis flip.
        let rest = at("[0.0, 0.0, 0.0]", "tangent");
        assert!(close(at("[0.0, 0.0, 0.0]", "world"), rest));
        // Turned, world space keeps the vector of the quad at rest; tangent space follows the turn.
        assert!(close(at("[0.0, 0.0, 120.0]", "world"), rest));
        assert!(!close(at("[0.0, 0.0, 120.0]", "tangent"), rest));
        // The turned quad's tangent-space vector: the light turned back by −120° about z, seen from the point.
        let undo = glam::Mat3::from_rotation_z(-120f32.to_radians());
        let p = Vec3::new(0.3, -0.2, 0.0);
        let l = undo * Vec3::new(0.5, 0.8, 1.2) - p;
        assert!(close(
            at("[0.0, 0.0, 120.0]", "tangent"),
            Vec3::new(l.x, -l.y, l.z)
        ));
    }

    #[test]
    fn short_sets_get_direct3d_missing_components() {
        let s = scene("setup = \"a.tss\"\n[geometry]\ntexcoord_sizes = [2, 1, 3]\n");
        let data = build(&s);
        // Vertex 0 (uv 0, 0): set 0 (u, v, 1, 0), set 1 (u, 1, 0, 0), set 2 (u, v, 0, 1), set 3 as is.
        assert_eq!(
            data[0].texcoords[..4].concat(),
            &[0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
        );
        let bad = "setup = \"a.tss\"\n[geometry]\ntexcoord_sizes = [5]\n";
        let e = Scene::parse(bad, Path::new("t.toml")).unwrap_err().to_string();
        assert!(e.contains("1 to 4 components") && e.contains("t.toml:3"), "{e}");
    }
}
