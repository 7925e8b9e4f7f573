//! `texstage trace`: one pixel through the CPU reference, stage by stage, next to the GPU's value.

use std::path::Path;

use anyhow::{bail, Result};
use texstage_model::scene::Scene;

use crate::DeviceArgs;

pub(crate) fn trace(
    scene_path: &Path,
    pixel: [u32; 2],
    cpu_interpolants: bool,
    device: &DeviceArgs,
) -> Result<()> {
    use texstage_model::MAX_STAGES;
    let scene = Scene::load(scene_path)?;
    let [x, y] = pixel;
    if x >= scene.size[0] || y >= scene.size[1] {
        bail!(
            "--pixel {x},{y} is outside the {}x{} render target",
            scene.size[0],
            scene.size[1]
        );
    }
    let passes = texstage::render::prepare_passes(&scene)?;
    let mut renderer = device.renderer()?;
    let out = renderer.render_passes(&scene, &passes, 1)?;
    let i = ((y * out.width + x) * 4) as usize;
    let gpu = &out.rgba8[i..i + 4];
    say!("{}: pixel ({x}, {y}), key {}", scene_path.display(), out.key);
    let pixel = (y * scene.size[0] + x) as usize;
    let format = scene.format;
    // The target before the first pass: the clear colour as stored.
    let mut dst = format.store(texstage::render::target_clear(scene.clear.to_unit(), format));
    let mut near_edge = false;
    for (n, prepared) in passes.iter().enumerate() {
        if passes.len() > 1 {
            say!("pass {} of {}:", n + 1, passes.len());
        }
        // Texgen per vertex on the CPU; the traced setup reads stage n's
        // coordinate from set n when a stage generates (texstage::texgen).
        let draw = texstage::accuracy::ReferenceDraw::new(&scene, scene.pass_geometry(n), prepared)?;
        let cpu = draw.cpu_samples(&scene)[pixel];
        // The GPU's own interpolants for this pixel (texstage::capture).
        let sets = draw.sets_read();
        let gpu_sample = draw.captured_samples(&mut renderer, &scene)?[pixel];
        let source = if cpu_interpolants {
            "CPU rasteriser"
        } else {
            "GPU (captured)"
        };
        if let (Some(c), Some(g)) = (&cpu, &gpu_sample) {
            let d = interpolant_difference(&c.inputs, &g.inputs, &sets);
            say!("interpolants from the {source}; CPU rasteriser and GPU differ by at most {d:e}");
        } else if cpu.is_some() != gpu_sample.is_some() {
            say!(
                "coverage differs: CPU rasteriser {}, GPU {}",
                if cpu.is_some() { "covers" } else { "misses" },
                if gpu_sample.is_some() { "covers" } else { "misses" }
            );
        }
        let Some(sample) = (if cpu_interpolants { cpu } else { gpu_sample }) else {
            say!("no triangle covers this pixel ({source}): the target keeps its value");
            continue;
        };
        near_edge |= sample.edge_distance < 1.0;
        let inputs = &sample.inputs;
        say!(
            "interpolated: diffuse {:?} specular {:?}",
            inputs.diffuse,
            inputs.specular
        );
        for &set in &sets {
            say!("  texcoord set {set}: {:?}", inputs.texcoords[usize::from(set)]);
        }
        // The stages' levels and sampler states, as the GPU samples them.
        let chains: [Option<Vec<texstage_model::TextureImage>>; MAX_STAGES] =
            std::array::from_fn(|i| prepared.chain(i));
        let textures: [Option<&[texstage_model::TextureImage]>; MAX_STAGES] =
            std::array::from_fn(|i| chains[i].as_deref());
        let samplers = texstage::samplers::reference_samplers(&prepared.setup);
        let result = texstage_reference::evaluate_pixel_kinds::<texstage_reference::FloatArith>(
            &draw.setup,
            &textures,
            &prepared.cubes,
            &samplers,
            inputs,
            Some(&sample.texcoord_derivatives),
        )?;
        say!("{}", result.trace);
        if result.discarded {
            say!("the alpha test discarded the pixel: the target keeps its value");
        }
        // Blended over what the target holds, stored in its format's bits.
        let render = texstage::render::target_render_state(&prepared.setup.render, format);
        dst = format.store(texstage_reference::framebuffer(&result, dst, &render));
    }
    let want = dst.map(|v| (v.clamp(0.0, 1.0) * 255.0).round() as u8);
    let diff = (0..4)
        .map(|c| (i32::from(gpu[c]) - i32::from(want[c])).abs())
        .max()
        .unwrap_or(0);
    say!("reference {want:?}  GPU {gpu:?}  max difference {diff}/255");
    if near_edge {
        say!("(the pixel is within one pixel of a triangle edge; coverage may differ)");
    }
    Ok(())
}

/// The largest absolute difference between two pixels' interpolants
/// (colours, depth and the coordinate sets `sets`).
fn interpolant_difference(
    a: &texstage_reference::PixelInputs,
    b: &texstage_reference::PixelInputs,
    sets: &[u8],
) -> f32 {
    let flat = |p: &texstage_reference::PixelInputs| {
        let mut v: Vec<f32> = p.diffuse.iter().chain(&p.specular).copied().collect();
        v.extend(sets.iter().flat_map(|&s| p.texcoords[usize::from(s)]));
        v.push(p.depth);
        v
    };
    flat(a)
        .iter()
        .zip(flat(b))
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f32::max)
}
