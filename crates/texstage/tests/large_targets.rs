//! Large render targets on the CPU side (issue 12): tracing one pixel
//! costs one pixel's work, and a comparison walks the target band by band
//! with the same numbers as walking it whole. CPU only (no GPU draw).

use std::path::Path;

use texstage::accuracy::{compare_passes_with_reference, pass_references};
use texstage_model::scene::Scene;
use texstage_reference::frame::Frame;

fn scene(name: &str, size: [u32; 2]) -> Scene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenes")
        .join(name);
    let mut scene = Scene::load(&path).unwrap();
    scene.size = size;
    scene
}

#[test]
fn one_pixel_of_an_8192_square_target_is_traced_without_the_rest() {
    // Before: the reference rasterised every pixel (~430 bytes each, 29 GB
    // at 8192²) to trace one and aborted on the allocation.
    let scene = scene("dot3_two_pass.toml", [8192, 8192]);
    let passes = texstage::render::prepare_passes(&scene).unwrap();
    let refs = pass_references(&scene, &passes).unwrap();
    let (x, y) = (4100, 4000);
    let at: Vec<_> = refs.iter().map(|r| r.cpu_sample_at(&scene, x, y)).collect();
    assert!(
        at.iter().all(Option::is_some),
        "the centre is covered by every pass"
    );
    // The same sample as the band that holds the pixel.
    for (r, s) in refs.iter().zip(&at) {
        let band = r.cpu_samples_rows(&scene, y..y + 1);
        assert_eq!(band.len(), 8192);
        assert_eq!(band[x as usize], *s);
    }
    let inputs: Vec<_> = refs.iter().map(|r| r.input(&[])).collect();
    let walk = Frame::new(&inputs, scene.clear.to_unit(), scene.format)
        .walk_samples(y as usize * 8192 + x as usize, &at)
        .unwrap();
    assert_eq!(walk.steps.len(), passes.len());
    assert!(walk.steps.iter().all(Option::is_some));
}

#[test]
fn comparing_band_by_band_gives_the_whole_target_walk() {
    // 300x260 is 78 000 pixels: more than one band (65 536 pixels).
    for name in ["dot3_two_pass.toml", "dither_r5g6b5.toml", "emboss.toml"] {
        let scene = scene(name, [300, 260]);
        let passes = texstage::render::prepare_passes(&scene).unwrap();
        let pixels = (scene.size[0] * scene.size[1]) as usize;
        let rgba8: Vec<u8> = (0..pixels * 4).map(|i| (i * 37 % 251) as u8).collect();
        let stats = compare_passes_with_reference(&scene, &passes, &rgba8).unwrap();
        // The whole-target walk, every pixel's samples held at once.
        let refs = pass_references(&scene, &passes).unwrap();
        let samples: Vec<_> = refs.iter().map(|r| r.cpu_samples(&scene)).collect();
        let inputs: Vec<_> = refs.iter().zip(&samples).map(|(r, s)| r.input(s)).collect();
        let frame = Frame::new(&inputs, scene.clear.to_unit(), scene.format)
            .with_dither(refs.first().and_then(|r| r.dither()), scene.size[0]);
        let (mut compared, mut max, mut sum) = (0usize, 0.0f32, 0.0f64);
        for i in 0..pixels {
            if !frame.covered(i) || frame.near_edge(i) {
                continue;
            }
            let v = frame.walk_pixel(i).unwrap().value;
            let err = (0..4)
                .map(|c| (f32::from(rgba8[i * 4 + c]) - v[c].clamp(0.0, 1.0) * 255.0).abs())
                .fold(0.0f32, f32::max);
            compared += 1;
            max = max.max(err);
            sum += f64::from(err);
        }
        assert!(compared > 0, "{name}");
        assert_eq!((stats.compared, stats.max), (compared, max), "{name}");
        assert!((stats.mean - sum / compared as f64).abs() < 1e-9, "{name}");
    }
}
