//! Every scene in `scenes/`, pixel by pixel against the CPU reference, fed
//! twice: by texstage's own CPU rasteriser (perspective-correct
//! interpolants; pixels within one pixel of a triangle edge are skipped,
//! coverage rules differ), and by the GPU's captured interpolants (every
//! covered pixel, edges included).

use texstage::accuracy::{compare_passes_with_reference, ErrorStats};
use texstage_model::scene::Scene;

use crate::harness::{with_renderer, ROUNDING};
use crate::scenes::scene_files;

/// Bounds with llvmpipe's float sampling path (texstage_vk::software_sampling,
/// requested by every Renderer): the GPU's 8-bit result is the reference's
/// value rounded ([`ROUNDING`]; measured on Mesa 22.3.6 at 192×192 and on
/// captured interpolants at 96×96: max 0.50/255 on every one-pass scene).
/// With `GALLIVM_PERF` unset, llvmpipe's 8-bit fixed-point filter gave up
/// to 2.38/255 and 10 % of emboss pixels over 1/255.
const MAX_ERROR: f32 = ROUNDING;
const MAX_SHARE_OVER_ONE: f64 = 0.0;
/// A scene of several passes on the GPU's captured interpolants: the later
/// passes blend, which llvmpipe does in 8-bit fixed point (see
/// `post_cascade::BLEND_TOLERANCE`). Measured 0.89/255 on dot3_two_pass
/// (DESTCOLOR × ZERO); held to 1/255, the blend's worst rounding of the
/// source for this factor pair (½ step) over the 0.5 of the store.
const MAX_ERROR_CAPTURED_MULTIPASS: f32 = 1.0;
/// A scene of several passes fed by the CPU rasteriser: its interpolants
/// differ from the GPU's in the last float bits, which can flip the 8-bit
/// rounding of an intermediate pass (one step), which a DESTCOLOR blend
/// then carries into the final pixel. Measured 1.12/255 on dot3_two_pass
/// (0.006 % of pixels); on the GPU's captured interpolants the same scene
/// stays under 1/255.
const MAX_ERROR_CPU_MULTIPASS: f32 = 1.5;
const MAX_SHARE_OVER_ONE_CPU_MULTIPASS: f64 = 0.001;
/// A scene of three or more passes (`emboss_add_passes`: two stored passes
/// before the last, which blends DESTCOLOR / SRCCOLOR, two products in
/// llvmpipe's 8-bit blend): the GPU's rounding in each of the two stored
/// passes plus one step, the bound tests/gpu/cards.rs holds the same
/// three-pass emboss to on a one-texture card (measured there up to
/// 1.62/255; here 1.63/255 fed by the CPU rasteriser, 1.60/255 on captured
/// interpolants; mean 0.84/255). The share over one step: measured 31.0 %
/// (CPU rasteriser, 192²) and 26.4 % (captured, 96²): the blend's two
/// 8-bit products put a third of the pixels past one step, as cards.rs
/// (which bounds no share) sees on the Neon 250; held to 50 %.
const MAX_ERROR_THREE_PASS: f32 = 2.0 * ROUNDING + 1.0;
const MAX_SHARE_OVER_ONE_THREE_PASS: f64 = 0.5;

/// A one-pass scene into a target of fewer than 8 bits a channel
/// (`scenes/dither_r5g6b5`, drawn here without a dithering profile):
/// Vulkan lets the float-to-UNORM conversion return either of the two
/// levels nearest the value ("should" round to nearest; Vulkan spec,
/// "Conversion from Floating-Point to Normalized Fixed-Point"), and
/// lavapipe truncates its 8-bit conversion (tests/gpu/render_target.rs),
/// while the reference rounds to nearest. So the bound is one level of
/// the narrowest channel read back in 8 bits, 255/31 = 8.23/255, plus the
/// readback's 0.5 (measured 8.68/255); any share of pixels may be a level
/// off.
fn low_bit_bounds(scene: &Scene) -> Option<(f32, f64)> {
    let narrowest = scene.format.bits()[..3].iter().copied().min()?;
    (narrowest < 8).then(|| (255.0 / ((1u32 << narrowest) - 1) as f32 + 0.5, 1.0))
}

/// Prints a scene's error and holds it to the bounds; `min_compared` pixels at least.
fn check(file: &std::path::Path, how: &str, e: &ErrorStats, min_compared: usize, bounds: (f32, f64)) {
    let (max_error, max_share) = bounds;
    println!(
        "{}{how}: {} pixels, max {:.2}/255 at {:?}, mean {:.3}, {:.3}% over 1/255",
        file.display(),
        e.compared,
        e.max,
        e.worst,
        e.mean,
        100.0 * e.share_over_one()
    );
    assert!(
        e.compared > min_compared,
        "{}: too few pixels compared",
        file.display()
    );
    assert!(
        e.max <= max_error,
        "{}{how}: max error {:.2}/255 at {:?}",
        file.display(),
        e.max,
        e.worst
    );
    assert!(
        e.share_over_one() <= max_share,
        "{}{how}: {:.3}% of pixels over 1/255",
        file.display(),
        100.0 * e.share_over_one()
    );
}

#[test]
fn gpu_every_scene_matches_the_reference_pixel_by_pixel() {
    with_renderer(|r| {
        for file in scene_files() {
            let mut scene = Scene::load(&file).expect("scene loads");
            scene.size = [192, 192];
            let passes = texstage::render::prepare_passes(&scene).expect("scene prepares");
            let out = r.render_passes(&scene, &passes, 1).expect("scene renders");
            let e = compare_passes_with_reference(&scene, &passes, &out.rgba8).expect("reference evaluates");
            let bounds = if passes.len() > 2 {
                (MAX_ERROR_THREE_PASS, MAX_SHARE_OVER_ONE_THREE_PASS)
            } else if passes.len() > 1 {
                (MAX_ERROR_CPU_MULTIPASS, MAX_SHARE_OVER_ONE_CPU_MULTIPASS)
            } else {
                low_bit_bounds(&scene).unwrap_or((MAX_ERROR, MAX_SHARE_OVER_ONE))
            };
            check(&file, "", &e, 192 * 192 / 4, bounds);
        }
    });
}

/// The same comparison on the GPU's own interpolants (texstage::capture):
/// every pixel the GPU covered, triangle edges included, evaluated by the
/// reference from exactly the diffuse, specular, coordinates, depth and
/// derivatives the device interpolated for it.
#[test]
fn gpu_every_scene_pixel_including_edges_matches_the_reference_on_captured_interpolants() {
    with_renderer(|r| {
        for file in scene_files() {
            let mut scene = Scene::load(&file).expect("scene loads");
            scene.size = [96, 96];
            let passes = texstage::render::prepare_passes(&scene).expect("scene prepares");
            let out = r.render_passes(&scene, &passes, 1).expect("scene renders");
            let e =
                texstage::accuracy::compare_passes_with_reference_captured(r, &scene, &passes, &out.rgba8)
                    .expect("capture and reference evaluate");
            let covered = out.rgba8.len() / 4;
            let bounds = if passes.len() > 2 {
                (MAX_ERROR_THREE_PASS, MAX_SHARE_OVER_ONE_THREE_PASS)
            } else if passes.len() > 1 {
                (MAX_ERROR_CAPTURED_MULTIPASS, MAX_SHARE_OVER_ONE)
            } else {
                low_bit_bounds(&scene).unwrap_or((MAX_ERROR, MAX_SHARE_OVER_ONE))
            };
            check(&file, " (captured)", &e, covered / 4, bounds);
        }
    });
}
