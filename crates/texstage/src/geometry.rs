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

use glam::{Mat4, Vec3, Vec4};
use texstage_model::scene::{Geometry, LightSpace, Scene, Shape};
use texstage_model::HostVertex;

/// The tangent frame of the quad (see the module notes).
pub const TANGENT: Vec3 = Vec3::X;
/// The bitangent: direction of increasing v.
pub const BITANGENT: Vec3 = Vec3::NEG_Y;
/// The quad's normal.
pub const NORMAL: Vec3 = Vec3::Z;

/// The unit vector from `world` towards the scene's light, in the tangent
/// space of `g` (the geometry drawn: the scene's, or a pass's own).
///
/// A light exactly at the point (zero-length vector) gives (0, 0, 1): the
/// light straight overhead, which is also what the limit gives for emboss
/// (du = dv = 0, the lecture's "under the light" shortcoming).
pub fn tangent_light(scene: &Scene, g: &Geometry, world: Vec3) -> Vec3 {
    // The tangent frame is a rotation, so normalising after it is the same.
    let l = tangent_light_unnormalized(scene, g, world).normalize_or_zero();
    if l == Vec3::ZERO {
        return Vec3::Z;
    }
    l
}

/// The vector from `world` to the scene's light in tangent space, not
/// normalised (L − V for a point light, the direction for a directional
/// one): what a normalisation cube map is addressed with.
pub fn tangent_light_unnormalized(scene: &Scene, g: &Geometry, world: Vec3) -> Vec3 {
    let frame = model_rotation(g);
    let l = match (scene.light.position, scene.light.direction) {
        (Some(p), _) => Vec3::from(p) - world,
        (None, Some(d)) => Vec3::from(d),
        (None, None) => Vec3::Z,
    };
    match scene.light.space {
        LightSpace::Tangent => Vec3::new(
            l.dot(frame * TANGENT),
            l.dot(frame * BITANGENT),
            l.dot(frame * NORMAL),
        ),
        LightSpace::World => l,
    }
}

/// World to Direct3D camera space (see the module notes) for geometry of `shape`.
pub fn camera_view(scene: &Scene, shape: Shape) -> Mat4 {
    let flip = Mat4::from_scale(Vec3::new(1.0, 1.0, -1.0));
    let view = match (scene.camera, shape) {
        (Some(c), Shape::TessellatedQuad | Shape::Triangles | Shape::Strip) => {
            glam::camera::rh::view::look_at_mat4(c.eye.into(), c.target.into(), c.up.into())
        }
        _ => glam::camera::rh::view::look_at_mat4(Vec3::Z, Vec3::ZERO, Vec3::Y),
    };
    flip * view
}

/// The tessellated quad's rotation (x, then y, then z).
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
pub fn build_for(scene: &Scene, g: &Geometry) -> Vec<HostVertex> {
    if let Some(primitive) = g.shape.primitive() {
        let Ok(drawn) = crate::vertices::build_for(scene, g, None) else {
            unreachable!("without a vertex format nothing can mismatch")
        };
        return texstage_model::assembly::as_triangle_list(&drawn.data, primitive);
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
        Shape::Triangles | Shape::Strip => unreachable!("explicit vertices returned above"),
    };
    let vp = match g.shape {
        Shape::FullscreenQuad => Mat4::IDENTITY,
        _ => view_projection(scene),
    };
    let diffuse = Vec4::from(g.diffuse.to_unit());
    let specular = Vec4::from(g.specular.to_unit());
    let camera = camera_view(scene, g.shape);
    let normal_world = match g.shape {
        Shape::FullscreenQuad => NORMAL,
        Shape::TessellatedQuad => model_rotation(g) * NORMAL,
        Shape::Triangles | Shape::Strip => unreachable!("explicit vertices returned above"),
    };
    let camera_normal = camera.transform_vector3(normal_world).extend(0.0);
    let vertex_at = |i: u32, j: u32| -> HostVertex {
        let s = i as f32 / grid as f32;
        let t = j as f32 / grid as f32;
        let world = to_world(s, t);
        let mut position = vp * world.extend(1.0);
        if scene.camera.is_none() || g.shape == Shape::FullscreenQuad {
            position.z = 0.5;
        }
        let uv = Vec4::new(s * g.uv_scale[0], t * g.uv_scale[1], 0.0, 1.0);
        let light = tangent_light(scene, g, world);
        let mut texcoords = [uv; 8];
        if let Some(e) = g.emboss {
            texcoords[e.set as usize] = uv + Vec4::new(light.x * e.scale, light.y * e.scale, 0.0, 0.0);
        }
        if let Some(set) = g.light_in_texcoord {
            let l = tangent_light_unnormalized(scene, g, world);
            texcoords[usize::from(set & 7)] = l.extend(1.0);
        }
        for (tc, &size) in texcoords.iter_mut().zip(&g.texcoord_sizes.0) {
            *tc = Vec4::from(texstage_model::texcoord::complete(size, tc.to_array()));
        }
        let diffuse = if g.light_in_diffuse {
            encode_vector(light)
        } else {
            diffuse
        };
        HostVertex {
            position: position.to_array(),
            diffuse: diffuse.to_array(),
            specular: specular.to_array(),
            texcoords: texcoords.map(|t| t.to_array()),
            camera_position: camera.transform_point3(world).extend(1.0).to_array(),
            camera_normal: camera_normal.to_array(),
        }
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
