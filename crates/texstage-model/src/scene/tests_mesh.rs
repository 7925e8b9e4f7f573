//! Tests of the mesh keys of `[geometry]` (shapes, segments, radii, OBJ
//! files) and of `[light] orbit`.

use std::path::Path;

use super::*;

fn parse(text: &str) -> Result<Scene, String> {
    Scene::parse(text, Path::new("s.toml")).map_err(|e| e.to_string())
}

#[test]
fn mesh_shapes_take_their_parameters_and_defaults() {
    let s = parse("setup = \"a.tss\"\n[geometry]\nshape = \"torus\"\nradius = 2.0\ntube_radius = 0.5\nsegments = [40, 20]\n").unwrap();
    assert_eq!(s.geometry.shape, Shape::Torus);
    assert_eq!(
        (s.geometry.radius, s.geometry.tube_radius, s.geometry.segments),
        (2.0, 0.5, [40, 20])
    );
    let s = parse("setup = \"a.tss\"\n[geometry]\nshape = \"sphere\"\n").unwrap();
    assert_eq!((s.geometry.radius, s.geometry.segments), (1.0, [32, 16]));
    assert!(s.geometry.shape.is_mesh() && !Shape::TessellatedQuad.is_mesh());
    assert_eq!(
        parse("setup = \"a.tss\"\n[geometry]\nshape = \"cube\"\n")
            .unwrap()
            .geometry
            .shape,
        Shape::Cube
    );
}

#[test]
fn bad_mesh_parameters_are_located() {
    for (text, at, needle) in [
        (
            "setup = \"a.tss\"\n[geometry]\nshape = \"sphere\"\nsegments = [2, 8]\n",
            "s.toml:4:12",
            "out of range",
        ),
        (
            "setup = \"a.tss\"\n[geometry]\nshape = \"sphere\"\nradius = -1.0\n",
            "s.toml:4:10",
            "not positive",
        ),
        (
            "setup = \"a.tss\"\n[geometry]\nshape = \"torus\"\ntube_radius = 1.5\n",
            "s.toml:4:15",
            "not be a ring",
        ),
        (
            "setup = \"a.tss\"\n[geometry]\nshape = \"obj\"\n",
            "s.toml:3:9",
            "needs obj",
        ),
        (
            "setup = \"a.tss\"\n[geometry]\nshape = \"cube\"\nobj = \"m.obj\"\n",
            "s.toml:4:1",
            "obj is given",
        ),
    ] {
        let e = parse(text).unwrap_err();
        assert!(e.starts_with(at) && e.contains(needle), "{text}: {e}");
    }
}

/// A scene in a fresh folder next to `obj` (written as `m.obj`).
fn with_obj(obj: &str) -> (tempfile::TempDir, Result<Scene, String>) {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("m.obj"), obj).unwrap();
    let scene = dir.path().join("s.toml");
    let text = "setup = \"a.tss\"\n[geometry]\nobj = \"m.obj\"\n";
    let r = Scene::parse(text, &scene).map_err(|e| e.to_string());
    (dir, r)
}

#[test]
fn an_obj_file_loads_with_v_flipped_and_normals_made() {
    let (_dir, s) = with_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nf 1/1 2/2 3/3\n");
    let s = s.unwrap();
    assert_eq!(s.geometry.shape, Shape::Obj);
    let m = s.geometry.obj.as_deref().unwrap();
    assert_eq!(m.indices, [0, 1, 2]);
    // OBJ's v is upwards; Direct3D's downwards.
    assert_eq!(m.uvs, [[0.0, 1.0], [1.0, 1.0], [0.0, 0.0]]);
    // No vn: the face normal (counter-clockwise, +z).
    assert_eq!(m.normals, [[0.0, 0.0, 1.0]; 3]);
}

#[test]
fn the_shipped_obj_loads() {
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/dot3_obj.toml");
    let s = Scene::load(&file).unwrap();
    let m = s.geometry.obj.as_deref().unwrap();
    assert_eq!(m.indices.len() / 3, 32);
    assert!(m
        .normals
        .iter()
        .all(|n| ((n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt() - 1.0).abs() < 1e-5));
}

#[test]
fn bad_obj_files_are_located_errors() {
    let dir = tempfile::tempdir().unwrap();
    let text = "setup = \"a.tss\"\n[geometry]\nobj = \"missing.obj\"\n";
    let e = Scene::parse(text, &dir.path().join("s.toml"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("s.toml:3:7") && e.contains("missing.obj: cannot read the OBJ file"),
        "{e}"
    );
    for (obj, needle) in [
        (
            "v 0 0 0\nv 1 0 0\nv 0 x 0\nvt 0 0\nf 1/1 2/1 3/1\n",
            "m.obj:3: malformed OBJ",
        ),
        (
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/1 9/1\n",
            "m.obj:5: malformed OBJ",
        ),
        ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "no texture coordinates"),
        ("v 0 0 0\nvt 0 0\n", "no faces"),
        (
            "v 0 0 0\nv 0 0 0\nv 0 0 0\nvt 0 0\nf 1/1 2/1 3/1\n",
            "normal is zero",
        ),
    ] {
        let (_dir, r) = with_obj(obj);
        let e = r.unwrap_err();
        assert!(e.contains("s.toml:3:7") && e.contains(needle), "{obj:?}: {e}");
    }
}

#[test]
fn an_orbiting_light_turns_by_frame() {
    let text = "setup = \"a.tss\"\n[light]\nposition = [1.0, 0.0, 0.0]\norbit = { axis = [0.0, 0.0, 2.0], degrees_per_frame = 90.0 }\n";
    let s = parse(text).unwrap();
    assert!(s.is_animated());
    assert_eq!(s.at_frame(0).light.position, Some([1.0, 0.0, 0.0]));
    let p = s.at_frame(1).light.position.unwrap();
    // 90° about +z, counter-clockwise: +x to +y.
    assert!(
        (p[0]).abs() < 1e-6 && (p[1] - 1.0).abs() < 1e-6 && p[2] == 0.0,
        "{p:?}"
    );
    let p = s.at_frame(6).light.position.unwrap();
    assert!((p[0] + 1.0).abs() < 1e-6 && p[1].abs() < 1e-5, "{p:?}");
    assert!(!parse("setup = \"a.tss\"\n").unwrap().is_animated());
    let bad = "setup = \"a.tss\"\n[light]\norbit = { axis = [0.0, 0.0, 0.0], degrees_per_frame = 1.0 }\n";
    let e = parse(bad).unwrap_err();
    assert!(e.starts_with("s.toml:3:18") && e.contains("no direction"), "{e}");
}

#[test]
fn animation_spins_every_geometry_and_turns_the_bump_matrix_by_frame() {
    let text = "setup = \"a.tss\"\n[geometry]\nrotate_deg = [10.0, 0.0, 350.0]\n[animation]\nspin_deg_per_frame = [0.0, 30.0, 20.0]\nbump_matrix_deg_per_frame = 90.0\n[[passes]]\nsetup = \"b.tss\"\n[passes.geometry]\nrotate_deg = [0.0, 0.0, 0.0]\n";
    let s = parse(text).unwrap();
    assert!(s.is_animated());
    assert_eq!((s.frame, s.bump_matrix_turn_deg()), (0, 0.0));
    let f = s.at_frame(2);
    // 10 + 0, 0 + 60, 350 + 40 reduced to one turn.
    assert_eq!(f.geometry.rotate_deg, [10.0, 60.0, 30.0]);
    assert_eq!(
        f.further_passes[0].geometry.as_ref().unwrap().rotate_deg,
        [0.0, 60.0, 40.0]
    );
    assert_eq!((f.frame, f.bump_matrix_turn_deg()), (2, 180.0));
    assert_eq!(s.at_frame(5).bump_matrix_turn_deg(), 90.0);
    // Without [animation] nothing turns.
    let still = parse("setup = \"a.tss\"\n").unwrap();
    assert!(!still.is_animated());
    assert_eq!(still.at_frame(7).geometry.rotate_deg, [0.0; 3]);
    // Located errors.
    let e = parse("setup = \"a.tss\"\n[animation]\nbump_matrix_deg_per_frame = nan\n").unwrap_err();
    assert!(e.contains("s.toml:3") && e.contains("non-finite"), "{e}");
    let e = parse("setup = \"a.tss\"\n[animation]\nspin = [1.0, 0.0, 0.0]\n").unwrap_err();
    assert!(e.contains("s.toml:3") && e.contains("spin"), "{e}");
}

#[test]
fn a_turned_bump_matrix_turns_the_displacement() {
    // diag(0.04) turned 90° counter-clockwise: du = 1 now moves along +v,
    // dv = 1 along −u (du' = m00·du + m10·dv, dv' = m01·du + m11·dv).
    let m = Animation::turn_bump_matrix([0.04, 0.0, 0.0, 0.04], 90.0);
    let apply = |du: f32, dv: f32| (m[0] * du + m[2] * dv, m[1] * du + m[3] * dv);
    let (a, b) = apply(1.0, 0.0);
    assert!(a.abs() < 1e-7 && (b - 0.04).abs() < 1e-7, "{m:?}");
    let (a, b) = apply(0.0, 1.0);
    assert!((a + 0.04).abs() < 1e-7 && b.abs() < 1e-7, "{m:?}");
    // A whole turn is the matrix itself.
    let full = Animation::turn_bump_matrix([0.3, -0.1, 0.2, 0.5], 360.0);
    for (x, y) in full.iter().zip([0.3, -0.1, 0.2, 0.5]) {
        assert!((x - y).abs() < 1e-6);
    }
}
