//! Every scene in `scenes/`, pixel by pixel against the CPU reference fed
//! by texstage's own CPU rasteriser (perspective-correct interpolants).
//! Pixels within one pixel of a triangle edge are skipped (coverage rules
//! differ); everything else is compared.

use texstage::raster::sample_at;
use texstage_model::scene::Scene;
use texstage_model::texture::TextureImage;
use texstage_model::MAX_STAGES;
use texstage_reference::{evaluate_pixel, FloatArith, SamplerState};

use crate::harness::with_renderer;
use crate::scenes::scene_files;

/// Per-scene result: worst error, and the share of pixels above 1/255.
struct SceneError {
    compared: usize,
    max: f32,
    over_one: usize,
    worst: (u32, u32),
}

fn compare_scene(r: &mut texstage::Renderer, scene: &Scene) -> SceneError {
    let prepared = texstage::prepare(scene).expect("scene prepares");
    let out = r.render_scene(scene, 1).expect("scene renders");
    let (vertices, _) = texstage::geometry::build(scene);
    let textures: [Option<&TextureImage>; MAX_STAGES] =
        std::array::from_fn(|i| prepared.textures[i].as_ref());
    let samplers = [SamplerState::default(); MAX_STAGES];
    let mut e = SceneError {
        compared: 0,
        max: 0.0,
        over_one: 0,
        worst: (0, 0),
    };
    for y in 0..scene.size[1] {
        for x in 0..scene.size[0] {
            let Some(sample) = sample_at(&vertices, scene.size, x, y) else {
                continue;
            };
            if sample.edge_distance < 1.0 {
                continue;
            }
            let want = evaluate_pixel::<FloatArith>(&prepared.setup, &textures, &samplers, &sample.inputs)
                .expect("reference evaluates")
                .color;
            let i = ((y * scene.size[0] + x) * 4) as usize;
            let err = (0..4)
                .map(|c| (f32::from(out.rgba8[i + c]) - want[c].clamp(0.0, 1.0) * 255.0).abs())
                .fold(0.0f32, f32::max);
            e.compared += 1;
            if err > 1.0 {
                e.over_one += 1;
            }
            if err > e.max {
                e.max = err;
                e.worst = (x, y);
            }
        }
    }
    e
}

#[test]
fn gpu_every_scene_matches_the_reference_pixel_by_pixel() {
    with_renderer(|r| {
        for file in scene_files() {
            let mut scene = Scene::load(&file).expect("scene loads");
            scene.size = [192, 192];
            let e = compare_scene(r, &scene);
            let share = e.over_one as f64 / e.compared.max(1) as f64;
            println!(
                "{}: {} pixels, max {:.2}/255 at {:?}, {:.3}% over 1/255",
                file.display(),
                e.compared,
                e.max,
                e.worst,
                100.0 * share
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
                share <= MAX_SHARE_OVER_ONE,
                "{}: {:.3}% of pixels over 1/255",
                file.display(),
                100.0 * share
            );
        }
    });
}

/// Bounds set on llvmpipe (Mesa 22.3.6, LLVM 15) at 192×192: its bilinear
/// filter uses 8-bit fixed-point weights, which the f32 reference does not
/// model, and DOT3 (×4) and MODULATE2X amplify the difference on the
/// high-contrast brick textures. Measured: dot3 max 1.97/255 (2.5 % of
/// pixels over 1/255), dot3_diffuse 1.41 (0.7 %), emboss 2.38 (10.3 %).
const MAX_ERROR: f32 = 3.0;
const MAX_SHARE_OVER_ONE: f64 = 0.15;
