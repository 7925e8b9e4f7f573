//! The meshes' tangent frames against their analytic frames, and the
//! documented fallbacks.

use super::*;

/// Largest angle (degrees) between two directions.
fn angle_deg(a: Vec3, b: Vec3) -> f32 {
    a.normalize()
        .dot(b.normalize())
        .clamp(-1.0, 1.0)
        .acos()
        .to_degrees()
}

/// Orthonormal to 1e-5 (rounding of f32 normalisation and cross
/// products, measured under 1e-6) and of handedness `h` (T × B = h·N).
fn assert_orthonormal(frames: &[Frame], h: f32) {
    for (i, f) in frames.iter().enumerate() {
        for v in [f.tangent, f.bitangent, f.normal] {
            assert!((v.length() - 1.0).abs() < 1e-5, "vertex {i}: {f:?}");
        }
        assert!(f.tangent.dot(f.bitangent).abs() < 1e-5, "vertex {i}: {f:?}");
        assert!(f.tangent.dot(f.normal).abs() < 1e-5, "vertex {i}: {f:?}");
        assert!(f.bitangent.dot(f.normal).abs() < 1e-5, "vertex {i}: {f:?}");
        let handed = f.tangent.cross(f.bitangent).dot(f.normal);
        assert!(
            (handed - h).abs() < 1e-5,
            "vertex {i}: T×B·N = {handed}, want {h}: {f:?}"
        );
    }
}

/// The worst angle between computed and analytic T and B over the
/// vertices `keep` selects.
fn worst(
    mesh: &Mesh,
    frames: &[Frame],
    analytic: impl Fn(Vec2) -> [Vec3; 3],
    keep: impl Fn(Vec2) -> bool,
) -> f32 {
    let mut worst = 0.0f32;
    for (i, f) in frames.iter().enumerate() {
        let uv = mesh.uvs[i];
        if !keep(uv) {
            continue;
        }
        let [t, b, n] = analytic(uv);
        assert!(angle_deg(f.normal, n) < 1e-3, "normal at {uv}");
        worst = worst.max(angle_deg(f.tangent, t)).max(angle_deg(f.bitangent, b));
    }
    worst
}

#[test]
fn generated_meshes_have_orthonormal_unmirrored_frames() {
    for mesh in [
        sphere(1.0, 32, 16),
        torus(1.0, 0.35, 48, 24),
        cube(2.0, 4),
        sphere(2.0, 3, 3),
    ] {
        let frames = tangent_frames(&mesh, Vec2::ONE);
        assert!(frames.iter().all(|f| !f.fallback));
        assert_orthonormal(&frames, -1.0);
    }
}

#[test]
fn sphere_frame_matches_the_analytic_frame_away_from_the_poles() {
    for (around, across, next_to_pole, rest) in [(32, 16, 2.0, 1.0), (128, 64, 0.55, 0.3)] {
        let mesh = sphere(1.0, around, across);
        let frames = tangent_frames(&mesh, Vec2::ONE);
        let step = 1.0 / across as f32;
        let near = |v: f32| (v - step).abs() < 1e-6 || (v - (1.0 - step)).abs() < 1e-6;
        let e_near = worst(&mesh, &frames, |uv| sphere_frame(uv.x, uv.y), |uv| near(uv.y));
        let e_rest = worst(
            &mesh,
            &frames,
            |uv| sphere_frame(uv.x, uv.y),
            |uv| uv.y > 0.0 && uv.y < 1.0 && !near(uv.y),
        );
        println!("sphere {around}x{across}: worst frame angle {e_near:.4}° next to the poles, {e_rest:.4}° elsewhere");
        // Measured 1.82° (32×16) and 0.47° (128×64) on the rows next to
        // the poles, where one side's triangles are the pole fans, and
        // 0.82° / 0.23° elsewhere (each cell's diagonal makes a vertex's
        // neighbourhood asymmetric where the parallels shorten): a
        // discretisation error that falls as 1/segments. Bounds: the
        // measured values plus ~10 % (2.0°, 1.0°; 0.55°, 0.3°).
        assert!(e_near < next_to_pole && e_rest < rest, "{e_near}°, {e_rest}°");
    }
}

#[test]
fn sphere_poles_take_the_limit_of_their_meridian() {
    let (around, across) = (32, 16);
    let mesh = sphere(1.0, around, across);
    let frames = tangent_frames(&mesh, Vec2::ONE);
    let poles: Vec<usize> = (0..mesh.uvs.len())
        .filter(|&i| mesh.uvs[i].y == 0.0 || mesh.uvs[i].y == 1.0)
        .collect();
    assert_eq!(poles.len(), 2 * around as usize);
    let mut e = 0.0f32;
    for &i in &poles {
        let uv = mesh.uvs[i];
        // The analytic frame just off the pole along the vertex's meridian.
        // (The analytic T and B at v = 0 or 1 are that limit.)
        let [t, b, _] = sphere_frame(uv.x, uv.y);
        assert!(!frames[i].fallback);
        e = e
            .max(angle_deg(frames[i].tangent, t))
            .max(angle_deg(frames[i].bitangent, b));
    }
    // Measured 0.020°: the pole triangle is symmetric about the meridian
    // through its pole vertex, so T is the analytic one to float rounding
    // of the seam-side poles (φ = ±π); bound 0.05°.
    println!("sphere poles: worst frame angle {e:.4}°");
    assert!(e < 0.05, "{e}°");
}

#[test]
fn torus_frame_matches_the_analytic_frame() {
    let mesh = torus(1.0, 0.35, 48, 24);
    let frames = tangent_frames(&mesh, Vec2::ONE);
    let e = worst(&mesh, &frames, |uv| torus_frame(uv.x, uv.y), |_| true);
    // Measured 0.119° (the grid's alternating diagonals make each vertex's
    // neighbourhood slightly asymmetric where the tube curves most); the
    // seams are welded, so they are no worse. Bound 0.25°.
    println!("torus 48x24: worst frame angle {e:.4}°");
    assert!(e < 0.25, "{e}°");
}

#[test]
fn cube_faces_have_their_face_frames() {
    let mesh = cube(2.0, 3);
    let frames = tangent_frames(&mesh, Vec2::ONE);
    let per_face = mesh.positions.len() / 6;
    for (i, f) in frames.iter().enumerate() {
        let [n, t, b] = CUBE_FACES[i / per_face];
        assert!(angle_deg(f.tangent, t) < 1e-3 && angle_deg(f.bitangent, b) < 1e-3 && f.normal == n);
    }
}

#[test]
fn the_quad_frame_is_what_its_texture_coordinates_give() {
    // The tessellated quad as a mesh (positions as geometry.rs lays them).
    let mut m = Mesh::default();
    for j in 0..=2 {
        for i in 0..=2 {
            let (s, t) = (i as f32 / 2.0, j as f32 / 2.0);
            m.positions.push(Vec3::new((s - 0.5) * 2.0, (0.5 - t) * 2.0, 0.0));
            m.normals.push(Vec3::Z);
            m.uvs.push(Vec2::new(s, t));
        }
    }
    grid_indices(&mut m.indices, 0, 2, 2);
    for f in tangent_frames(&m, Vec2::new(2.0, 2.0)) {
        assert!(f.tangent.abs_diff_eq(crate::geometry::TANGENT, 1e-6), "{f:?}");
        assert!(f.bitangent.abs_diff_eq(crate::geometry::BITANGENT, 1e-6), "{f:?}");
    }
}

#[test]
fn mirrored_coordinates_flip_the_handedness_and_keep_b_along_v() {
    let mesh = cube(2.0, 2);
    let frames = tangent_frames(&mesh, Vec2::new(-1.0, 1.0));
    assert_orthonormal(&frames, 1.0);
    let per_face = mesh.positions.len() / 6;
    for (i, f) in frames.iter().enumerate() {
        let [_, t, b] = CUBE_FACES[i / per_face];
        assert!(
            angle_deg(f.tangent, -t) < 1e-3 && angle_deg(f.bitangent, b) < 1e-3,
            "{f:?}"
        );
    }
}

#[test]
fn zero_area_coordinates_take_the_fallback_axis() {
    // Every vertex at the same uv: no u direction anywhere.
    let mut mesh = sphere(1.0, 8, 4);
    mesh.uvs.iter_mut().for_each(|t| *t = Vec2::splat(0.25));
    let frames = tangent_frames(&mesh, Vec2::ONE);
    assert!(frames.iter().all(|f| f.fallback));
    assert_orthonormal(&frames, -1.0);
    for f in &frames {
        assert_eq!(f.tangent, fallback_tangent(f.normal));
    }
    // The axis least aligned with the normal, made orthogonal to it.
    assert_eq!(fallback_tangent(Vec3::Z), Vec3::X);
    assert_eq!(fallback_tangent(Vec3::X), Vec3::Y);
    assert_eq!(fallback_tangent(Vec3::NEG_Y), Vec3::X);
    let n = Vec3::new(0.1, 0.0, 1.0).normalize();
    assert_eq!(fallback_tangent(n), Vec3::Y);
    let n = Vec3::new(0.6, 0.1, 0.8).normalize();
    assert_eq!(fallback_tangent(n), (Vec3::Y - n * n.y).normalize());
}

#[test]
fn a_tangent_along_the_normal_takes_the_fallback() {
    // One triangle whose u runs along the vertex normals.
    let mesh = Mesh {
        positions: vec![Vec3::ZERO, Vec3::Z, Vec3::X],
        normals: vec![Vec3::Z; 3],
        uvs: vec![Vec2::ZERO, Vec2::X, Vec2::Y],
        indices: vec![0, 1, 2],
    };
    let frames = tangent_frames(&mesh, Vec2::ONE);
    assert!(frames.iter().all(|f| f.fallback && f.tangent == Vec3::X));
}

#[test]
fn the_fallbacks_are_counted_by_reason() {
    // Every vertex of a sphere at one uv: all without a T.
    let mut flat = sphere(1.0, 8, 4);
    flat.uvs.iter_mut().for_each(|t| *t = Vec2::splat(0.25));
    let n = flat.positions.len();
    assert_eq!(
        tangent_fallbacks(&flat, Vec2::ONE),
        TangentFallbacks {
            vertices: n,
            no_tangent: n,
            along_normal: 0
        }
    );
    // The same sphere with its own coordinates, but uv_scale 0: no area either.
    let scaled = tangent_fallbacks(&sphere(1.0, 8, 4), Vec2::ZERO);
    assert_eq!((scaled.no_tangent, scaled.total()), (n, n));
    // u along the normals: all three along N.
    let along = Mesh {
        positions: vec![Vec3::ZERO, Vec3::Z, Vec3::X],
        normals: vec![Vec3::Z; 3],
        uvs: vec![Vec2::ZERO, Vec2::X, Vec2::Y],
        indices: vec![0, 1, 2],
    };
    let a = tangent_fallbacks(&along, Vec2::ONE);
    assert_eq!((a.vertices, a.no_tangent, a.along_normal), (3, 0, 3));
    // A generated mesh has frames of its own everywhere.
    let good = tangent_fallbacks(&cube(2.0, 4), Vec2::ONE);
    assert_eq!(good.total(), 0);
    assert!(good.vertices > 0);
}
