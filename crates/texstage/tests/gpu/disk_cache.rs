//! Disk cache through the Renderer: a second renderer on the same cache
//! directory compiles nothing and draws the same pixels.

use texstage::cache::{CacheEvent, DiskCache};
use texstage_model::scene::Scene;

use crate::harness::with_gpu;

#[test]
fn second_renderer_hits_the_disk_cache() {
    let dir = tempfile::tempdir().expect("a temporary cache directory");
    let scene = Scene::load(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenes/dot3.toml"
    )))
    .unwrap();
    // Both renderers inside one `with_gpu`: serialised with the other GPU
    // tests, and the validation canary covers everything they do.
    with_gpu(|gpu| {
        let open = || gpu.renderer(Some(DiskCache::open(dir.path()).unwrap()));
        let mut first = open();
        let a = first.render_scene(&scene, 1).unwrap();
        let ev = first.take_cache_events();
        eprintln!("{ev:?}");
        assert!(matches!(ev[0], CacheEvent::Miss { .. }), "pipeline cache first");
        assert!(ev.iter().any(|e| matches!(e, CacheEvent::Stored { .. })));
        drop(first);
        assert!(dir.path().join("pipeline-cache.bin").exists());
        let mut second = open();
        let b = second.render_scene(&scene, 1).unwrap();
        let ev = second.take_cache_events();
        eprintln!("{ev:?} warnings {:?}", second.take_cache_warnings());
        assert!(ev.iter().all(|e| matches!(e, CacheEvent::Hit { .. })), "{ev:?}");
        assert_eq!(b.compile_ms, 0.0);
        assert_eq!(a.rgba8, b.rgba8);
    });
}
