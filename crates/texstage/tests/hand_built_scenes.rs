//! A `Scene` built or changed in code skips the loader's checks; the
//! library still returns values or errors for it, never panics (issue 12:
//! no `unwrap`/`unreachable!` on user-controlled data).

use std::path::Path;

use texstage_model::scene::Scene;

fn triangle_scene() -> Scene {
    let text = "setup = \"dot3.tss\"\nsize = [16, 16]\n[geometry]\nshape = \"triangles\"\n\
        [[geometry.vertices]]\nposition = [-1, -1, 0.5]\n\
        [[geometry.vertices]]\nposition = [1, -1, 0.5]\n\
        [[geometry.vertices]]\nposition = [-1, 1, 0.5]\n";
    Scene::parse(
        text,
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/x.toml"),
    )
    .unwrap()
}

#[test]
fn a_vertex_without_a_position_or_with_too_few_components_draws_nothing_there() {
    // Before: unreachable!("the scene checks every vertex has a position")
    // and an index out of bounds on a two-component position.
    let mut scene = triangle_scene();
    scene.geometry.vertices[0].position = None;
    scene.geometry.vertices[1].position = Some(vec![0.5]);
    let drawn = texstage::vertices::build_for(&scene, &scene.geometry, None).unwrap();
    assert_eq!(drawn.data.len(), 3);
    assert_eq!(drawn.data[0].position[3], 0.0, "w = 0: covers nothing");
    assert!(drawn
        .data
        .iter()
        .all(|v| v.position.iter().all(|c| c.is_finite())));
}
