//! `texstage::measure` against `texstage::accuracy`: over the same scene,
//! passes and image, the bench's max and mean are the accuracy
//! comparison's (they walk the same reference frame over the same pixels).
//! CPU only: the "GPU image" is a fixed byte pattern.

use std::path::Path;

use texstage::accuracy::compare_passes_with_reference;
use texstage::measure::{ImageError, ReferenceImage};
use texstage_model::scene::Scene;

#[test]
fn measure_agrees_with_the_accuracy_comparison() {
    for name in [
        "dot3.toml",
        "emboss.toml",
        "dot3_two_pass.toml",
        "dither_r5g6b5.toml",
    ] {
        let path = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../scenes")
            .join(name);
        let mut scene = Scene::load(&path).unwrap();
        scene.size = [128, 96];
        let passes = texstage::render::prepare_passes(&scene).unwrap();
        let pixels = (scene.size[0] * scene.size[1]) as usize;
        let rgba8: Vec<u8> = (0..pixels * 4).map(|i| (i * 37 % 251) as u8).collect();
        let stats = compare_passes_with_reference(&scene, &passes, &rgba8).unwrap();
        let reference = ReferenceImage::float_reference(&scene, &passes).unwrap();
        let e = ImageError::of(&reference, &rgba8);
        assert_eq!(e.compared, stats.compared, "{name}");
        assert_eq!(e.max, f64::from(stats.max), "{name}");
        assert!(
            (e.mean - stats.mean).abs() < 1e-9,
            "{name}: {} against {}",
            e.mean,
            stats.mean
        );
        assert_eq!(e.over_one, stats.over_one, "{name}");
        assert!(
            e.compared > 0 && e.differing > 0,
            "{name}: {} compared; a byte pattern is not the scene",
            e.compared
        );
    }
}
