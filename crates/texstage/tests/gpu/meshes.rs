//! The mesh shapes (sphere, torus, cube, OBJ) on the GPU against the CPU
//! reference, with the bounds of `scene_reference` (the GPU's 8-bit
//! result is the reference's value rounded): without a camera (drawn
//! straight into clip space), turned, and a torus seen at an angle, whose
//! triangles overlap (the far inside of the tube shows through the hole
//! behind the near tube), so the painter's order decides what is seen.

use std::path::Path;

use texstage::accuracy::{compare_passes_with_reference, compare_passes_with_reference_captured};
use texstage_model::scene::Scene;
use texstage_model::HostVertex;

use crate::harness::{with_renderer, ROUNDING};

/// A scene written as if it lay in `scenes/` (its setup and textures resolve there).
fn scene(name: &str, text: &str) -> Scene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenes")
        .join(name);
    Scene::parse(text, &path).unwrap_or_else(|e| panic!("{e}"))
}

const DOT3: &str = "setup = \"dot3_diffuse.tss\"\nsize = [128, 128]\nclear = \"0xff101020\"\n[light]\nposition = [1.5, 1.2, 2.0]\n";
const EMBOSS: &str = "setup = \"emboss.tss\"\nsize = [128, 128]\nclear = \"0xff101020\"\n[light]\nposition = [1.5, 1.2, 2.0]\n";

fn cases() -> Vec<(&'static str, Scene)> {
    vec![
        (
            "sphere, no camera",
            scene("s.toml", &format!("{DOT3}[geometry]\nshape = \"sphere\"\nradius = 0.9\nsegments = [16, 8]\nlight_in_diffuse = true\nuv_scale = [4.0, 2.0]\n")),
        ),
        (
            "cube, turned, no camera",
            scene("c.toml", &format!("{EMBOSS}[geometry]\nshape = \"cube\"\nextent = 1.0\ndivisions = 2\nrotate_deg = [30.0, 40.0, 0.0]\nemboss = {{ set = 1, scale = 0.006 }}\n")),
        ),
        (
            "torus at an angle",
            scene("t.toml", &format!("{EMBOSS}[geometry]\nshape = \"torus\"\nradius = 1.0\ntube_radius = 0.45\nsegments = [24, 12]\nuv_scale = [6.0, 2.0]\nemboss = {{ set = 1, scale = 0.006 }}\n[camera]\neye = [0.0, 0.9, 2.6]\n")),
        ),
        (
            "obj, light in texcoord",
            scene("o.toml", "setup = \"dot3_normcube.tss\"\nsize = [128, 128]\n[geometry]\nobj = \"meshes/prism.obj\"\nlight_in_texcoord = 1\nrotate_deg = [20.0, 0.0, 0.0]\n[camera]\neye = [0.0, 1.0, 2.6]\n[light]\nposition = [1.0, 1.5, 1.5]\n[textures.0]\nkind = \"cube\"\ngenerate = \"normalization_cube\"\nsize = 32\n"),
        ),
    ]
}

/// Pixels whose centre two or more of the triangles cover.
fn overlapped_pixels(data: &[HostVertex], size: [u32; 2]) -> usize {
    let mut count = vec![0u8; (size[0] * size[1]) as usize];
    for tri in data.chunks_exact(3) {
        let p = [&tri[0], &tri[1], &tri[2]].map(|v| {
            let [x, y, _, w] = v.position;
            [
                (x / w * 0.5 + 0.5) * size[0] as f32,
                (0.5 - y / w * 0.5) * size[1] as f32,
            ]
        });
        let edge = |a: [f32; 2], b: [f32; 2], c: [f32; 2]| {
            (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
        };
        let area = edge(p[0], p[1], p[2]);
        let (x0, x1) = (
            p.iter().map(|q| q[0]).fold(f32::MAX, f32::min),
            p.iter().map(|q| q[0]).fold(f32::MIN, f32::max),
        );
        let (y0, y1) = (
            p.iter().map(|q| q[1]).fold(f32::MAX, f32::min),
            p.iter().map(|q| q[1]).fold(f32::MIN, f32::max),
        );
        for y in (y0.max(0.0) as u32)..(y1.ceil().min(size[1] as f32) as u32) {
            for x in (x0.max(0.0) as u32)..(x1.ceil().min(size[0] as f32) as u32) {
                let c = [x as f32 + 0.5, y as f32 + 0.5];
                // Strictly inside (by a margin of area), so shared edges do not count.
                let w = [edge(p[1], p[2], c), edge(p[2], p[0], c), edge(p[0], p[1], c)].map(|w| w / area);
                if w.iter().all(|&w| w > 0.05) {
                    count[(y * size[0] + x) as usize] += 1;
                }
            }
        }
    }
    count.iter().filter(|&&n| n > 1).count()
}

#[test]
fn the_torus_case_overlaps_itself() {
    let (_, torus) = cases().swap_remove(2);
    let data = texstage::geometry::build(&torus);
    let n = overlapped_pixels(&data, torus.size);
    println!("torus at an angle: {n} pixels under two triangles");
    // Measured 630 of 16 384 pixels from this eye; a view that lost the
    // overlap would test nothing about the order.
    assert!(n > 300, "{n}");
}

#[test]
fn gpu_meshes_match_the_reference() {
    with_renderer(|r| {
        for (name, scene) in cases() {
            let passes = texstage::render::prepare_passes(&scene).expect("scene prepares");
            let out = r.render_passes(&scene, &passes, 1).expect("scene renders");
            let cpu =
                compare_passes_with_reference(&scene, &passes, &out.rgba8).expect("reference evaluates");
            let captured = compare_passes_with_reference_captured(r, &scene, &passes, &out.rgba8)
                .expect("capture and reference evaluate");
            for (how, e) in [("CPU rasteriser", &cpu), ("captured", &captured)] {
                println!(
                    "{name} ({how}): {} pixels, max {:.2}/255 at {:?}, {:.3}% over 1/255",
                    e.compared,
                    e.max,
                    e.worst,
                    100.0 * e.share_over_one()
                );
                // A fifth of the target at least: the meshes cover about half.
                assert!(
                    e.compared > 128 * 128 / 5,
                    "{name} ({how}): {} pixels",
                    e.compared
                );
                assert!(
                    e.max <= ROUNDING,
                    "{name} ({how}): max {:.2}/255 at {:?}",
                    e.max,
                    e.worst
                );
                assert_eq!(e.share_over_one(), 0.0, "{name} ({how})");
            }
        }
    });
}
