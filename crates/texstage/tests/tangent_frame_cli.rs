//! A mesh whose vertices take the fallback tangent frame (texture
//! coordinates spanning no area, a tangent along the normal) is drawn with
//! the defined frame of docs/scene-format.md ("Meshes", "Tangent frames"),
//! and `texstage render` and `check` say so: one warning per geometry,
//! naming the scene and the mesh, the count and the reason. A mesh with
//! frames of its own gets no such warning.

use std::path::{Path, PathBuf};

mod common;
use common::*;

/// The warning's words that do not depend on the mesh.
const FALLBACK: &str = "vertices take the fallback tangent frame";
const DOCS: &str = "see docs/scene-format.md, \"Meshes\", \"Tangent frames\"";

/// A 16×16 scene in `dir` drawing `obj` (written as `mesh.obj`) with the
/// light in the vertex colour, shown by SELECTARG1(DIFFUSE).
fn mesh_scene(dir: &Path, obj: &str) -> PathBuf {
    std::fs::write(dir.join("mesh.obj"), obj).unwrap();
    std::fs::write(
        dir.join("setup.tss"),
        "stage 0 {\n    color = selectarg1(diffuse)\n    alpha = selectarg1(diffuse)\n}\n",
    )
    .unwrap();
    let scene = dir.join("scene.toml");
    std::fs::write(
        &scene,
        "setup = \"setup.tss\"\nsize = [16, 16]\n\n[geometry]\nobj = \"mesh.obj\"\n\
         light_in_diffuse = true\n\n[light]\nposition = [0.0, 0.0, 2.0]\n",
    )
    .unwrap();
    scene
}

/// A unit square facing +z, two triangles, every corner at the same
/// texture coordinate: no triangle spans an area of the texture.
const ZERO_AREA: &str = "v -0.5 -0.5 0\nv 0.5 -0.5 0\nv 0.5 0.5 0\nv -0.5 0.5 0\n\
vt 0.5 0.5\nvn 0 0 1\nf 1/1/1 2/1/1 3/1/1\nf 1/1/1 3/1/1 4/1/1\n";

/// The same square with the texture across it: frames of its own.
const MAPPED: &str = "v -0.5 -0.5 0\nv 0.5 -0.5 0\nv 0.5 0.5 0\nv -0.5 0.5 0\n\
vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvn 0 0 1\nf 1/1/1 2/2/1 3/3/1\nf 1/1/1 3/3/1 4/4/1\n";

/// One triangle facing the eye (+z) whose u runs along +x, as its vertex
/// normals do.
const U_ALONG_NORMAL: &str = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 1\nvt 1 1\nvt 0 0\nvn 1 0 0\n\
f 1/1/1 2/2/1 3/3/1\n";

fn render(scene: &Path, dir: &Path) -> std::process::Output {
    texstage(&[
        "render",
        scene.to_str().unwrap(),
        "--force",
        "-o",
        dir.join("o.png").to_str().unwrap(),
    ])
}

#[test]
fn gpu_render_warns_once_when_every_vertex_takes_the_fallback_frame() {
    let dir = scratch("tangent-zero-area");
    let scene = mesh_scene(dir.path(), ZERO_AREA);
    let o = render(&scene, dir.path());
    let err = stderr(&o);
    assert!(o.status.success(), "{err}");
    let want = format!(
        "{}: warning: [geometry] (mesh mesh.obj): 4 of 4 {FALLBACK} (T from the world axis \
         least aligned with N, B = −(N × T)): 4 because no triangle they belong to has texture \
         coordinates spanning an area (after uv_scale)",
        scene.display()
    );
    assert!(err.contains(&want), "want {want:?} in:\n{err}");
    assert!(err.contains(DOCS), "{err}");
    assert_eq!(
        err.matches(FALLBACK).count(),
        1,
        "one warning for one geometry:\n{err}"
    );
}

#[test]
fn gpu_render_names_a_tangent_along_the_normal() {
    let dir = scratch("tangent-along-normal");
    let scene = mesh_scene(dir.path(), U_ALONG_NORMAL);
    let o = render(&scene, dir.path());
    let err = stderr(&o);
    assert!(o.status.success(), "{err}");
    assert!(
        err.contains(&format!(
            "(mesh mesh.obj): 3 of 3 {FALLBACK} (T from the world axis least aligned with N, \
             B = −(N × T)): 3 because their tangent (along increasing u) lies along the normal"
        )),
        "{err}"
    );
}

#[test]
fn gpu_a_mesh_with_frames_of_its_own_does_not_warn() {
    let dir = scratch("tangent-mapped");
    let scene = mesh_scene(dir.path(), MAPPED);
    let o = render(&scene, dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(!stderr(&o).contains(FALLBACK), "{}", stderr(&o));
    // Nor does the shipped OBJ scene.
    let o = texstage(&[
        "render",
        &common::scene("dot3_obj.toml"),
        "--size",
        "16x16",
        "--force",
        "-o",
        dir.path().join("prism.png").to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(!stderr(&o).contains(FALLBACK), "{}", stderr(&o));
}

#[test]
fn gpu_check_warns_once_per_scene_over_its_entries() {
    let dir = scratch("tangent-check");
    mesh_scene(dir.path(), ZERO_AREA);
    let manifest = dir.path().join("checks.toml");
    // Two tiers: two entries drawing the same geometry.
    std::fs::write(
        &manifest,
        "size = [16, 16]\n\n[[check]]\nscenes = [\"scene.toml\"]\ntiers = [\"fast\", \"quantized\"]\n",
    )
    .unwrap();
    let o = texstage(&[
        "check",
        manifest.to_str().unwrap(),
        "--bless",
        "-o",
        dir.path().join("out").to_str().unwrap(),
    ]);
    let err = stderr(&o);
    assert!(o.status.success(), "{err}\n{}", stdout(&o));
    assert!(
        err.contains(&format!("(mesh mesh.obj): 4 of 4 {FALLBACK}")),
        "{err}"
    );
    assert_eq!(err.matches(FALLBACK).count(), 1, "{err}");
}

/// The mapped square wound and with normals facing away from the eye
/// (−z): every triangle is back-face culled.
const FACING_AWAY: &str = "v -0.5 -0.5 0\nv 0.5 -0.5 0\nv 0.5 0.5 0\nv -0.5 0.5 0\n\
vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvn 0 0 -1\nf 1/1/1 3/3/1 2/2/1\nf 1/1/1 4/4/1 3/3/1\n";

#[test]
fn gpu_a_mesh_culled_whole_draws_nothing_and_keeps_the_clear_colour() {
    // As Direct3D's DrawPrimitive of culled triangles: no error, the
    // target keeps its clear colour (before, the empty draw failed with
    // "vertex_count is 0").
    let dir = scratch("mesh-facing-away");
    let scene = mesh_scene(dir.path(), FACING_AWAY);
    let text = std::fs::read_to_string(&scene).unwrap();
    std::fs::write(
        &scene,
        text.replace("size = [16, 16]\n", "size = [16, 16]\nclear = \"0xff204060\"\n"),
    )
    .unwrap();
    let o = render(&scene, dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
    let img = image::open(dir.path().join("o.png")).unwrap().to_rgba8();
    assert!(
        img.pixels().all(|p| p.0 == [0x20, 0x40, 0x60, 0xff]),
        "{:?}",
        img.get_pixel(8, 8)
    );
}
