//! A stage whose op reads TEXTURE with no texture bound, as Direct3D drivers
//! run it: SELECTARG1(CURRENT). Wine's d3d9 `test_shademode` draws a
//! Gouraud triangle with the default MODULATE(TEXTURE, CURRENT) and nothing
//! bound, and native drivers show the interpolated diffuse (not black, and
//! not diffuse²); wined3d implements it in `is_invalid_op`.

use std::path::{Path, PathBuf};

use texstage::accuracy::compare_passes_with_reference_captured;
use texstage_model::scene::Scene;
use texstage_model::{ArgSource, TextureOp};
use texstage_shadergen::key::{KeyCombiner, StageTexture};

use crate::harness::with_renderer;

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/gpu/data")
        .join(name)
}

#[test]
fn gpu_unbound_modulate_passes_the_gouraud_diffuse_through() {
    with_renderer(|r| {
        let unbound = Scene::load(&data("unbound_gouraud.toml")).expect("scene loads");
        let passes = texstage::render::prepare_passes(&unbound).expect("scene prepares");
        let out = r.render_passes(&unbound, &passes, 1).expect("scene renders");
        let stage = &out.key.stages[0];
        let select_current = |c: &KeyCombiner| {
            (c.op, c.args[1].map(|a| a.source)) == (TextureOp::SelectArg1, Some(ArgSource::Current))
        };
        assert!(select_current(&stage.color), "key {}", out.key);
        assert!(
            stage.alpha.as_ref().is_some_and(select_current),
            "key {}",
            out.key
        );
        assert_eq!(
            stage.texture,
            StageTexture::None,
            "nothing is sampled: key {}",
            out.key
        );

        // Exactly the image SELECTARG1(DIFFUSE) draws on the same triangle.
        let diffuse = Scene::load(&data("diffuse_gouraud.toml")).expect("scene loads");
        let want = r.render_scene(&diffuse, 1).expect("scene renders");
        let differ = out.rgba8.iter().zip(&want.rgba8).filter(|(a, b)| a != b).count();
        assert_eq!(differ, 0, "bytes differing from SELECTARG1(DIFFUSE)");
        // The triangle is drawn, Gouraud-shaded: many distinct colours.
        let mut colours: Vec<&[u8]> = out.rgba8.chunks(4).collect();
        colours.sort_unstable();
        colours.dedup();
        assert!(colours.len() > 100, "{} distinct colours", colours.len());

        // And the reference, fed the GPU's interpolants, agrees pixel by pixel.
        let e = compare_passes_with_reference_captured(r, &unbound, &passes, &out.rgba8).expect("reference");
        // Measured 0.50/255 (the target's rounding of the same float); 0.1 margin
        // for interpolant bits.
        assert!(e.compared > 1000, "{} pixels compared", e.compared);
        assert!(e.max <= 0.6, "max {:.2}/255 at {:?}", e.max, e.worst);
    });
}
