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

fn shipped(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join(format!("../../scenes/{name}.toml"))
        .to_str()
        .unwrap()
        .to_owned()
}

/// The frames of an APNG, decoded by the `png` crate, as RGB images.
fn apng_frames(path: &Path) -> (u32, Vec<image::RgbImage>) {
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).unwrap()));
    let mut reader = decoder.read_info().unwrap();
    let count = reader.info().animation_control.unwrap().num_frames;
    let (w, h) = (reader.info().width, reader.info().height);
    let mut frames = Vec::new();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    for _ in 0..count {
        reader.next_frame(&mut buf).unwrap();
        frames.push(image::RgbImage::from_raw(w, h, buf[..(w * h * 3) as usize].to_vec()).unwrap());
    }
    (count, frames)
}

#[test]
fn the_apng_holds_the_strips_frames_and_the_bump_matrix_turns() {
    let tmp = scratch("apng");
    let (strip, anim) = (tmp.path().join("s.png"), tmp.path().join("a.png"));
    let o = texstage(&[
        "render",
        &shipped("embm_water"),
        "--size",
        "32x32",
        "--strip",
        "3",
        "--apng",
        anim.to_str().unwrap(),
        "-o",
        strip.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let strip = decode(&strip);
    let (count, frames) = apng_frames(&anim);
    assert_eq!(count, 3);
    for (k, f) in frames.iter().enumerate() {
        let panel = image::imageops::crop_imm(&strip, 32 * k as u32, 0, 32, 32).to_image();
        assert_eq!(&panel, f, "APNG frame {k} is the strip's panel {k}");
    }
    // The ripples move: the bump matrix turns 30° a frame.
    assert_ne!(frames[0], frames[1]);
}

#[test]
fn a_spinning_object_in_world_space_matches_tangent_space_only_at_rest() {
    let tmp = scratch("spin");
    let render = |name: &str| {
        let out = tmp.path().join(format!("{name}.png"));
        let o = texstage(&[
            "render",
            &shipped(name),
            "--size",
            "48x48",
            "--strip",
            "2",
            "-o",
            out.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        let strip = decode(&out);
        [0, 1].map(|k| image::imageops::crop_imm(&strip, 48 * k, 0, 48, 48).to_image())
    };
    let (tangent, world) = (render("dot3_spin_tangent"), render("dot3_spin_world"));
    assert_eq!(
        tangent[0], world[0],
        "frame 0: the sphere at rest, the same vector"
    );
    assert_ne!(
        tangent[1], world[1],
        "frame 1: turned 30°, world space no longer matches"
    );
    assert_ne!(tangent[0], tangent[1], "the sphere turned");
}

#[test]
fn preparing_a_frame_turns_every_stages_bump_matrix() {
    let scene = texstage_model::scene::Scene::load(Path::new(&shipped("embm_water"))).unwrap();
    let at = |frame: u32| {
        texstage::prepare::prepare_passes(&scene.at_frame(frame)).unwrap()[0]
            .setup
            .stages[0]
            .bump_env_mat
    };
    assert_eq!(at(0), [0.05, 0.0, 0.0, 0.05]);
    // Frame 3: 90° counter-clockwise, R·M.
    let m = at(3);
    let want = [0.0, 0.05, -0.05, 0.0];
    assert!(m.iter().zip(want).all(|(a, b)| (a - b).abs() < 1e-6), "{m:?}");
}
