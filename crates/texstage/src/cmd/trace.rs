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
    let prepared = texstage::prepare(&scene)?;
    let mut renderer = device.renderer()?;
    let out = renderer.render_scene(&scene, 1)?;
    let i = ((y * out.width + x) * 4) as usize;
    let gpu = &out.rgba8[i..i + 4];
    say!("{}: pixel ({x}, {y}), key {}", scene_path.display(), out.key);
    let pixel = (y * scene.size[0] + x) as usize;
    let cpu = texstage::accuracy::scene_samples(&scene, &prepared)?[pixel];
    // The GPU's own interpolants for this pixel (texstage::capture).
    let sets = texstage::accuracy::sets_read(&prepared);
    let gpu_sample = texstage::accuracy::captured_samples(&mut renderer, &scene, &prepared)?[pixel];
    let sample = if cpu_interpolants { cpu } else { gpu_sample };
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
    let Some(sample) = sample else {
        say!("no triangle covers this pixel ({source}): GPU {gpu:?} (the clear colour)");
        return Ok(());
    };
    let inputs = &sample.inputs;
    say!(
        "interpolated: diffuse {:?} specular {:?}",
        inputs.diffuse,
        inputs.specular
    );
    for set in 0..MAX_STAGES {
        if prepared
            .setup
            .stages
            .iter()
            .take(prepared.setup.active_stage_count())
            .any(|s| s.texcoord_index as usize == set)
        {
            say!("  texcoord set {set}: {:?}", inputs.texcoords[set]);
        }
    }
    // The stages' mip chains and sampler states, as the GPU samples them.
    let chains: [Option<Vec<texstage_model::TextureImage>>; MAX_STAGES] = std::array::from_fn(|i| {
        let image = prepared.textures[i].as_ref()?;
        Some(texstage::samplers::reference_chain(&prepared.setup, i, image))
    });
    let textures: [Option<&[texstage_model::TextureImage]>; MAX_STAGES] =
        std::array::from_fn(|i| chains[i].as_deref());
    let samplers = texstage::samplers::reference_samplers(&prepared.setup);
    let result = texstage_reference::evaluate_pixel_lod::<texstage_reference::FloatArith>(
        &prepared.setup,
        &textures,
        &samplers,
        inputs,
        Some(&sample.texcoord_derivatives),
    )?;
    say!("{}", result.trace);
    // The target's value: blended over the stored clear colour (or the
    // clear colour itself when the alpha test discarded the pixel).
    let clear = scene
        .clear
        .to_unit()
        .map(|c| (c.clamp(0.0, 1.0) * 255.0).round() / 255.0);
    let stored = texstage_reference::framebuffer(&result, clear, &prepared.setup.render);
    if result.discarded {
        say!("the alpha test discarded the pixel: the target keeps the clear colour");
    }
    let want = stored.map(|v| (v.clamp(0.0, 1.0) * 255.0).round() as u8);
    let diff = (0..4)
        .map(|c| (i32::from(gpu[c]) - i32::from(want[c])).abs())
        .max()
        .unwrap_or(0);
    say!("reference {want:?}  GPU {gpu:?}  max difference {diff}/255");
    if sample.edge_distance < 1.0 {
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
