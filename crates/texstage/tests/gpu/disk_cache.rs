//! Disk cache through the Renderer: a second renderer on the same cache
//! directory compiles nothing and draws the same pixels.

use texstage::cache::{CacheEvent, DiskCache};
use texstage::Renderer;
use texstage_model::scene::Scene;
use texstage_vk::{ContextDesc, ValidationMode};

#[test]
fn second_renderer_hits_the_disk_cache() {
    let dir = std::env::temp_dir().join(format!("texstage-render-cache-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let desc = ContextDesc {
        validation: ValidationMode::Required,
        ..Default::default()
    };
    let scene = Scene::load(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenes/dot3.toml"
    )))
    .unwrap();
    let open = || {
        crate::harness::request_exact_sampling();
        Renderer::with_disk_cache(&desc, Default::default(), Some(DiskCache::open(&dir).unwrap())).unwrap()
    };
    let mut first = open();
    let a = first.render_scene(&scene, 1).unwrap();
    let ev = first.take_cache_events();
    eprintln!("{ev:?}");
    assert!(matches!(ev[0], CacheEvent::Miss { .. }), "pipeline cache first");
    assert!(ev.iter().any(|e| matches!(e, CacheEvent::Stored { .. })));
    drop(first);
    assert!(dir.join("pipeline-cache.bin").exists());
    let mut second = open();
    let b = second.render_scene(&scene, 1).unwrap();
    let ev = second.take_cache_events();
    eprintln!("{ev:?} warnings {:?}", second.take_cache_warnings());
    assert!(ev.iter().all(|e| matches!(e, CacheEvent::Hit { .. })), "{ev:?}");
    assert_eq!(b.compile_ms, 0.0);
    assert_eq!(a.rgba8, b.rgba8);
    drop(second);
    assert!(texstage_vk::take_validation_messages().is_empty());
    let _ = std::fs::remove_dir_all(&dir);
}
