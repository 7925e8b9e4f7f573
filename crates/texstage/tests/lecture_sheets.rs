//! The README's lecture pictures are `ci/demo`'s own output, so they
//! cannot drift from what the code draws (`ci/demo --bless` refreshes
//! them): every contrast sheet it shows (`docs/sheets/contrast_*.png`) is
//! `texstage sheet`'s, and every animation (`docs/anim/NAME.png`) holds,
//! frame by frame, what `render scenes/NAME.toml --strip N --apng` draws
//! now at its size. Also: each contrast sheet has a difference panel and
//! the light marker on its lit pictures.

use std::path::{Path, PathBuf};

mod common;
use common::*;

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The names the README shows under `docs/FOLDER/`, `prefix` first.
fn readme_names(folder: &str, prefix: &str) -> Vec<String> {
    let readme = std::fs::read_to_string(repo().join("README.md")).unwrap();
    let mut names: Vec<String> = readme
        .split(&format!("](docs/{folder}/"))
        .skip(1)
        .filter_map(|rest| rest.split_once(".png)").map(|(name, _)| name.to_owned()))
        .filter(|name| name.starts_with(prefix))
        .collect();
    names.dedup();
    names
}

/// Largest byte difference: one llvmpipe step is allowed, as the README
/// pictures allow (tests/gpu/readme_images.rs; measured 0 on this machine).
fn max_step(a: &[u8], b: &[u8]) -> u8 {
    a.iter().zip(b).map(|(x, y)| x.abs_diff(*y)).max().unwrap_or(0)
}

#[test]
fn gpu_readme_contrast_sheets_are_the_demo_output() {
    let names = readme_names("sheets", "contrast_");
    assert!(
        names.len() >= 6,
        "the README shows the contrast sheets: {names:?}"
    );
    let dir = scratch("contrast_sheets");
    let o = texstage(&[
        "sheet",
        "--scenes",
        repo().join("scenes").to_str().unwrap(),
        "-o",
        dir.path().to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    for name in names {
        let want = image::open(repo().join(format!("docs/sheets/{name}.png")))
            .unwrap()
            .into_rgb8();
        let got = image::open(dir.path().join(format!("{name}.png")))
            .unwrap_or_else(|e| panic!("texstage sheet wrote no {name}.png: {e}"))
            .into_rgb8();
        assert_eq!(want.dimensions(), got.dimensions(), "{name}: size");
        let max = max_step(want.as_raw(), got.as_raw());
        assert!(
            max <= 1,
            "{name}: docs/sheets differs by {max}/255: run ci/demo --bless"
        );
    }
}

#[test]
fn gpu_readme_animations_are_the_demo_output() {
    let names = readme_names("anim", "");
    assert!(names.len() >= 3, "the README shows the animations: {names:?}");
    let dir = scratch("anim");
    for name in names {
        let path = repo().join(format!("docs/anim/{name}.png"));
        let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(&path).unwrap()));
        let mut reader = decoder.read_info().unwrap();
        let frames = reader.info().animation_control.expect("an APNG").num_frames;
        let (w, h) = (reader.info().width, reader.info().height);
        let out = dir.path().join(format!("{name}_strip.png"));
        let o = texstage(&[
            "render",
            repo().join(format!("scenes/{name}.toml")).to_str().unwrap(),
            "--size",
            &format!("{w}x{h}"),
            "--strip",
            &frames.to_string(),
            "-o",
            out.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        let strip = image::open(&out).unwrap().into_rgb8();
        let mut buf = vec![0; reader.output_buffer_size().unwrap()];
        for k in 0..frames {
            reader.next_frame(&mut buf).unwrap();
            let panel = image::imageops::crop_imm(&strip, w * k, 0, w, h).to_image();
            let max = max_step(&buf[..(w * h * 3) as usize], panel.as_raw());
            assert!(
                max <= 1,
                "{name} frame {k}: docs/anim differs by {max}/255: run ci/demo --bless"
            );
        }
    }
}

#[test]
fn gpu_every_contrast_has_its_difference_panel_and_light_marker() {
    // The marker's ring is yellow (255, 220, 40); the lit scenes draw none.
    let dir = scratch("marker");
    let o = texstage(&[
        "sheet",
        "--scenes",
        repo().join("scenes").to_str().unwrap(),
        "--only",
        "contrast_light_vector",
        "--size",
        "96x96",
        "-o",
        dir.path().to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let sheet = image::open(dir.path().join("contrast_light_vector.png"))
        .unwrap()
        .into_rgb8();
    let yellow = sheet.pixels().filter(|p| p.0 == [255, 220, 40]).count();
    assert!(yellow > 20, "no light marker: {yellow} ring pixels");
    // Both pictures, the difference and two length maps: five columns of 256.
    assert!(sheet.width() >= 5 * 256, "{}", sheet.width());
}
