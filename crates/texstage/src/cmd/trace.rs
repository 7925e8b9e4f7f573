//! `texstage trace`: one pixel through the CPU reference, stage by stage, next to the GPU's value.

use std::path::Path;

use anyhow::{bail, Result};
use texstage_model::scene::Scene;

use crate::DeviceArgs;

pub(crate) fn trace(scene_path: &Path, pixel: [u32; 2], device: &DeviceArgs) -> Result<()> {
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
    let (vertices, _) = texstage::geometry::build(&scene);
    // Texgen per vertex on the CPU; the traced setup reads stage n's
    // coordinate from set n when a stage generates (texstage::texgen).
    let (vertices, setup) = texstage::texgen::reference_vertices(&prepared.setup, &vertices);
    let Some(sample) = texstage::raster::sample_at(&vertices, scene.size, x, y) else {
        say!("no triangle covers this pixel: GPU {gpu:?} (the clear colour)");
        return Ok(());
    };
    let inputs = &sample.inputs;
    say!(
        "interpolated: diffuse {:?} specular {:?}",
        inputs.diffuse,
        inputs.specular
    );
    for set in 0..MAX_STAGES {
        if setup
            .stages
            .iter()
            .take(setup.active_stage_count())
            .any(|s| s.texcoord_index as usize == set)
        {
            say!("  texcoord set {set}: {:?}", inputs.texcoords[set]);
        }
    }
    // The stages' mip chains and sampler states, as the GPU samples them.
    let chains: [Option<Vec<texstage_model::TextureImage>>; MAX_STAGES] =
        std::array::from_fn(|i| prepared.chain(i));
    let textures: [Option<&[texstage_model::TextureImage]>; MAX_STAGES] =
        std::array::from_fn(|i| chains[i].as_deref());
    let samplers = texstage::samplers::reference_samplers(&prepared.setup);
    let result = texstage_reference::evaluate_pixel_kinds::<texstage_reference::FloatArith>(
        &setup,
        &textures,
        &prepared.cubes,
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
