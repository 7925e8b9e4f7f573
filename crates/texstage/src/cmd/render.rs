//! `texstage render`: a scene to a PNG, never overwriting without `--force`.

use std::path::Path;

use anyhow::{bail, Result};
use texstage_model::scene::Scene;

use crate::DeviceArgs;
use texstage::output::{check_png_output, write_png, Replace};
use texstage::textures::PngChannels;

/// What `render` was asked for besides the scene and the device.
pub(crate) struct RenderRequest<'a> {
    pub output: &'a Path,
    pub size: Option<[u32; 2]>,
    pub force: bool,
    pub frames: u32,
    pub channels: PngChannels,
    pub profile: Option<&'a texstage_model::profile::Profile>,
    pub tier: texstage_shadergen::TierKind,
    pub shaders: texstage_shadergen::ShaderKind,
}

pub(crate) fn render(scene_path: &Path, request: &RenderRequest<'_>, device: &DeviceArgs) -> Result<()> {
    let RenderRequest {
        output,
        size,
        force,
        frames,
        channels,
        profile,
        tier,
        shaders,
    } = *request;
    // Before any work: a PNG name, not a folder, not an existing file
    // without --force (checked again, atomically, when the file is written).
    check_png_output(output, Replace::from_force(force))?;
    let mut scene = Scene::load(scene_path)?;
    if let Some(size) = size {
        let max = texstage_model::texture::MAX_TEXTURE_DIMENSION;
        if size.iter().any(|&v| v == 0 || v > max) {
            bail!(
                "--size {}x{} is out of range: use 1..={max} per side",
                size[0],
                size[1]
            );
        }
        scene.size = size;
    }
    let mut renderer = device.renderer_with(texstage_shadergen::Options {
        kind: shaders,
        ..Default::default()
    })?;
    // One prepare for the draw and the warnings of every pass; on a card,
    // the technique it runs, its passes and its adapted textures.
    let (scene, passes, card_lines) = crate::cmd::prepare_at(scene, profile, tier)?;
    for line in &card_lines {
        say!("{line}");
    }
    let out = renderer.render_passes(&scene, &passes, frames)?;
    for w in renderer.take_cache_warnings() {
        eprintln!("warning: {w}");
    }
    for e in renderer.take_cache_events() {
        if matches!(e, texstage::cache::CacheEvent::Rejected { .. }) {
            eprintln!("warning: {e}");
        }
    }
    // A setup file two passes share warns once.
    let mut warned = std::collections::HashSet::new();
    for w in passes.iter().flat_map(|p| &p.setup.warnings) {
        if warned.insert(w.to_string()) {
            eprintln!("{w}");
        }
    }
    write_png(
        output,
        out.width,
        out.height,
        &out.rgba8,
        channels,
        Replace::from_force(force),
    )?;
    let messages = texstage_vk::take_validation_messages();
    for m in &messages {
        eprintln!("validation: {m}");
    }
    let first = out.frame_ms.first().copied().unwrap_or(0.0);
    let timing = if out.frame_ms.len() > 1 {
        let mut rest = out.frame_ms[1..].to_vec();
        rest.sort_by(f64::total_cmp);
        format!(
            "first frame {first:.2} ms, median of {} more {:.3} ms/frame",
            rest.len(),
            rest[rest.len() / 2]
        )
    } else {
        format!("draw {first:.2} ms")
    };
    say!(
        "{} -> {} ({}x{}, {} {} on {}, compile {:.1} ms, pipeline {:.1} ms, {timing})",
        scene_path.display(),
        output.display(),
        out.width,
        out.height,
        out.key.tier,
        shaders.name(),
        renderer.device_info().name,
        out.compile_ms,
        out.pipeline_ms,
    );
    if messages.iter().any(|m| m.starts_with("error")) {
        bail!("the Vulkan validation layer reported errors (above)");
    }
    Ok(())
}
