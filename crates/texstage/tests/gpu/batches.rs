//! Frames drawn in fenced batches (texstage-vk `FRAMES_PER_BATCH`, what
//! `bench` times): a one-pass and a two-pass scene drawn 23 times (three
//! batches, the last a short one) leave exactly the image of one draw, and
//! the validation layer sees the back-to-back submits of one command
//! buffer and stays silent.

use crate::harness::{shipped_scene, with_renderer};

#[test]
fn gpu_frames_in_fenced_batches_leave_the_image_of_one_frame() {
    with_renderer(|r| {
        for name in ["dot3.toml", "dot3_two_pass.toml"] {
            let scene = shipped_scene(name, [64, 64]);
            let one = r.render_scene(&scene, 1).unwrap();
            let many = r.render_scene(&scene, 23).unwrap();
            assert_eq!(one.rgba8, many.rgba8, "{name}");
            // Every frame is timed: one entry per frame and pass, none negative.
            assert!(many.frame_ms.len() >= 23, "{name}: {}", many.frame_ms.len());
            assert!(many.frame_ms.iter().all(|&ms| ms >= 0.0), "{name}");
        }
    });
}
