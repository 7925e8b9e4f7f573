//! The README's pictures are `ci/demo`'s own output: every
//! `docs/images/NAME.png` the README shows is `scenes/NAME.toml` rendered as
//! `texstage render` writes it (the scene's size, RGB), so they cannot drift
//! from what the code draws. `ci/demo --bless` refreshes them.

use std::path::{Path, PathBuf};

use texstage::textures::{png_pixels, PngChannels};
use texstage_model::scene::Scene;

use crate::harness::with_renderer;

/// One llvmpipe step: on this machine the pictures match byte for byte
/// (measured max 0); a CPU with other SIMD widths may round a float
/// differently in LLVM's code, by one 8-bit step at most.
const MAX_STEP: u8 = 1;

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The `docs/images/*.png` names the README shows, in order.
fn readme_pictures() -> Vec<String> {
    let readme = std::fs::read_to_string(repo().join("README.md")).expect("README.md");
    let mut names: Vec<String> = readme
        .split("](docs/images/")
        .skip(1)
        .filter_map(|rest| rest.split_once(".png)").map(|(name, _)| name.to_string()))
        .collect();
    names.dedup();
    names
}

#[test]
fn gpu_readme_pictures_are_the_demo_output() {
    let names = readme_pictures();
    assert!(names.len() >= 5, "README pictures: {names:?}");
    with_renderer(|r| {
        for name in names {
            let scene = Scene::load(&repo().join(format!("scenes/{name}.toml"))).expect("scene loads");
            let out = r.render_scene(&scene, 1).expect("scene renders");
            let png = repo().join(format!("docs/images/{name}.png"));
            let img = image::open(&png).unwrap_or_else(|e| panic!("{}: {e}", png.display()));
            assert_eq!(
                img.color(),
                image::ColorType::Rgb8,
                "{name}: the README shows RGB, as the screen did"
            );
            let img = img.into_rgb8();
            assert_eq!(img.dimensions(), (out.width, out.height), "{name}: size");
            let want = png_pixels(&out.rgba8, PngChannels::Rgb);
            let diffs: Vec<u8> = img
                .as_raw()
                .iter()
                .zip(&want)
                .map(|(a, b)| a.abs_diff(*b))
                .collect();
            let max = diffs.iter().copied().max().unwrap_or(0);
            let differing = diffs.iter().filter(|&&d| d > 0).count();
            println!("{name}: max {max}/255, {differing} channels differ");
            assert!(
                max <= MAX_STEP,
                "docs/images/{name}.png differs from what scenes/{name}.toml renders now (max {max}/255, \
                 {differing} channels): run `ci/demo --bless` to refresh the README's pictures"
            );
        }
    });
}
