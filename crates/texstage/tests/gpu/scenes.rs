//! Every showcase scene in `scenes/` renders a non-blank image.

use std::path::{Path, PathBuf};

use texstage_model::scene::Scene;

use crate::harness::with_renderer;

pub fn scene_files() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .expect("scenes/ exists")
        .map(|e| e.expect("dir entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    assert!(files.len() >= 2, "scenes/ holds the showcase scenes");
    files
}

#[test]
fn gpu_every_scene_renders_a_non_blank_image() {
    with_renderer(|r| {
        for file in scene_files() {
            let scene = Scene::load(&file).unwrap_or_else(|e| panic!("{e}"));
            let out = r
                .render_scene(&scene, 1)
                .unwrap_or_else(|e| panic!("{}: {e}", file.display()));
            let clear: Vec<u8> = scene
                .clear
                .to_unit()
                .iter()
                .map(|v| (v * 255.0).round() as u8)
                .collect();
            let pixels: Vec<&[u8]> = out.rgba8.chunks_exact(4).collect();
            let covered = pixels.iter().filter(|p| **p != clear.as_slice()).count();
            let mut distinct: Vec<&[u8]> = pixels.clone();
            distinct.sort();
            distinct.dedup();
            assert!(
                covered > pixels.len() / 4,
                "{}: only {covered} pixels differ from the clear colour",
                file.display()
            );
            assert!(
                distinct.len() > 64,
                "{}: only {} distinct colours",
                file.display(),
                distinct.len()
            );
        }
    });
}
