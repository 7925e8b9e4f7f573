//! The renderer's shader and pipeline caches on the device: a second draw
//! of one setup and a second capture of one layout compile and build
//! nothing, and both give what the first did.

use texstage::{DrawDesc, PreparedSetup};
use texstage_model::{StageSetup, TextureImage, MAX_STAGES};

use crate::harness::{fullscreen_quad, with_renderer};

#[test]
fn second_draw_and_second_capture_come_from_the_caches() {
    with_renderer(|r| {
        let mut textures: [Option<TextureImage>; MAX_STAGES] = Default::default();
        textures[0] = Some(TextureImage::solid(2, 2, [40, 80, 120, 255]));
        let p = PreparedSetup::flat(StageSetup::default(), textures);
        let v = fullscreen_quad([1.0, 0.5, 0.25, 1.0], [0.0; 4]);
        let draw = |r: &mut texstage::Renderer| r.draw(&DrawDesc::new(&p, "cache test", &v, [4, 4])).unwrap();
        let first = draw(r);
        assert!(
            first.compile_ms > 0.0 && first.pipeline_ms > 0.0,
            "the first draw builds"
        );
        let second = draw(r);
        assert_eq!((second.compile_ms, second.pipeline_ms), (0.0, 0.0));
        assert_eq!(first.rgba8, second.rgba8);
        assert_eq!(r.pipeline_count(), 1);

        let capture = |r: &mut texstage::Renderer| {
            r.capture_interpolants(&v, [4, 4], [0], Default::default(), false)
                .unwrap()
                .samples
        };
        let a = capture(r);
        assert_eq!(r.pipeline_count(), 2, "the capture pair has its own pipeline");
        let b = capture(r);
        assert_eq!(r.pipeline_count(), 2, "and builds it once");
        // Sample has no PartialEq; Debug prints each float's shortest exact form.
        assert_eq!(format!("{a:?}"), format!("{b:?}"));
        assert!(a.iter().all(Option::is_some), "the quad covers the target");
    });
}
