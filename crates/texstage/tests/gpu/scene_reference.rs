//! Every scene in `scenes/`, pixel by pixel against the CPU reference fed
//! by texstage's own CPU rasteriser (perspective-correct interpolants).
//! Pixels within one pixel of a triangle edge are skipped (coverage rules
//! differ); everything else is compared.

use texstage::accuracy::compare_passes_with_reference;
use texstage_model::scene::Scene;

use crate::harness::with_renderer;
use crate::scenes::scene_files;

/// Bounds set on llvmpipe (Mesa 22.3.6, LLVM 15) at 192×192: its bilinear
/// filter uses 8-bit fixed-point weights, which the f32 reference does not
/// model, and DOT3 (×4) and MODULATE2X amplify the difference on the
/// high-contrast brick textures. Measured: dot3 max 1.97/255 (2.5 % of
/// pixels over 1/255), dot3_diffuse 1.41 (0.7 %), emboss 2.38 (10.3 %).
const MAX_ERROR: f32 = 3.0;
const MAX_SHARE_OVER_ONE: f64 = 0.15;

#[test]
fn gpu_every_scene_matches_the_reference_pixel_by_pixel() {
    with_renderer(|r| {
        for file in scene_files() {
            let mut scene = Scene::load(&file).expect("scene loads");
            scene.size = [192, 192];
            let passes = texstage::render::prepare_passes(&scene).expect("scene prepares");
            let out = r.render_scene(&scene, 1).expect("scene renders");
            let e = compare_passes_with_reference(&scene, &passes, &out.rgba8).expect("reference evaluates");
            println!(
                "{}: {} pixels, max {:.2}/255 at {:?}, mean {:.3}, {:.3}% over 1/255",
                file.display(),
                e.compared,
                e.max,
                e.worst,
                e.mean,
                100.0 * e.share_over_one()
            );
            assert!(
                e.compared > 192 * 192 / 4,
                "{}: too few pixels compared",
                file.display()
            );
            assert!(
                e.max <= MAX_ERROR,
                "{}: max error {:.2}/255 at {:?}",
                file.display(),
                e.max,
                e.worst
            );
            assert!(
                e.share_over_one() <= MAX_SHARE_OVER_ONE,
                "{}: {:.3}% of pixels over 1/255",
                file.display(),
                100.0 * e.share_over_one()
            );
        }
    });
}
