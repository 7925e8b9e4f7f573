//! `texstage render --frame K --strip N` end to end: a frame strip is the
//! frames side by side, each what `--frame` alone draws, and the orbiting
//! light changes the picture from frame to frame.

use std::path::Path;

mod common;
use common::*;

fn decode(path: &Path) -> image::RgbImage {
    image::open(path).unwrap().to_rgb8()
}

#[test]
fn a_strip_is_its_frames_side_by_side() {
    let tmp = scratch("strip");
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/dot3_sphere.toml");
    let strip = tmp.path().join("strip.png");
    let one = tmp.path().join("one.png");
    let scene = scene.to_str().unwrap();
    let o = texstage(&[
        "render",
        scene,
        "--size",
        "32x32",
        "--strip",
        "3",
        "-o",
        strip.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = texstage(&[
        "render",
        scene,
        "--size",
        "32x32",
        "--frame",
        "1",
        "-o",
        one.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (strip, one) = (decode(&strip), decode(&one));
    assert_eq!(strip.dimensions(), (96, 32));
    let panel = |k: u32| image::imageops::crop_imm(&strip, 32 * k, 0, 32, 32).to_image();
    assert_eq!(panel(1), one, "the strip's second panel is frame 1");
    assert_ne!(panel(0), panel(1), "the light moved between frames 0 and 1");
    assert_ne!(panel(1), panel(2), "the light moved between frames 1 and 2");
    // Nothing is replaced without --force.
    let o = texstage(&[
        "render",
        scene,
        "--size",
        "32x32",
        "--strip",
        "2",
        "-o",
        tmp.path().join("strip.png").to_str().unwrap(),
    ]);
    assert!(!o.status.success());
}

#[test]
fn a_strip_too_wide_is_refused_before_drawing() {
    let tmp = scratch("wide");
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/dot3_sphere.toml");
    let out = tmp.path().join("w.png");
    let o = texstage(&[
        "render",
        scene.to_str().unwrap(),
        "--size",
        "1024x16",
        "--strip",
        "20",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("at most 16384"), "{}", stderr(&o));
    assert!(!out.exists());
}
