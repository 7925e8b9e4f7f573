//! `texstage render`: a scene to a PNG, never overwriting without `--force`;
//! with `--frame K` the scene's animation frame K (its `[light] orbit`
//! turned K times), with `--strip N` frames K..K+N side by side in one PNG,
//! each drawn through the same renderer as a single frame; with `--apng
//! PATH` those frames also as an animated PNG.

use std::path::Path;

use anyhow::{bail, Result};
use texstage_model::scene::Scene;

use crate::DeviceArgs;
use texstage::output::{check_png_output, write_png, Replace};
use texstage::textures::PngChannels;

/// The widest frame strip `--strip` writes (pixels).
const MAX_STRIP_WIDTH: u32 = 16384;

/// What `render` was asked for besides the scene and the device.
pub(crate) struct RenderRequest<'a> {
    pub output: &'a Path,
    pub size: Option<[u32; 2]>,
    pub force: bool,
    pub frames: u32,
    pub animation: std::ops::Range<u32>,
    pub channels: PngChannels,
    pub profile: Option<&'a texstage_model::profile::Profile>,
    pub tier: texstage_shadergen::TierKind,
    pub shaders: texstage_shadergen::ShaderKind,
    /// Also write the animation frames as an APNG here.
    pub apng: Option<&'a Path>,
    /// How long the APNG shows each frame.
    pub frame_delay_ms: u16,
}

pub(crate) fn render(scene_path: &Path, request: &RenderRequest<'_>, device: &DeviceArgs) -> Result<()> {
    let RenderRequest {
        output,
        size,
        force,
        frames,
        ref animation,
        channels,
        profile,
        tier,
        shaders,
        apng,
        frame_delay_ms,
    } = *request;
    // Before any work: a PNG name, not a folder, not an existing file
    // without --force (checked again, atomically, when the file is written).
    check_png_output(output, Replace::from_force(force))?;
    if let Some(path) = apng {
        check_png_output(path, Replace::from_force(force))?;
    }
    let mut scene = Scene::load(scene_path)?;
    if let Some(size) = size {
        check_size(size)?;
        scene.size = size;
    }
    let strip_width = u64::from(scene.size[0]) * u64::from(animation.end - animation.start);
    if strip_width > u64::from(MAX_STRIP_WIDTH) {
        bail!("--strip of {} frames {} wide is {strip_width} pixels wide: at most {MAX_STRIP_WIDTH}; draw fewer or smaller frames", animation.end - animation.start, scene.size[0]);
    }
    let mut renderer = device.renderer_with(texstage_shadergen::Options {
        kind: shaders,
        ..Default::default()
    })?;
    let mut strip: Vec<texstage::render::Rendered> = Vec::new();
    for k in animation.clone() {
        let out = render_frame(
            &mut renderer,
            scene.at_frame(k),
            profile,
            tier,
            frames,
            k == animation.start,
        )?;
        strip.push(out);
    }
    let Some(out) = strip.first() else {
        bail!("--strip draws at least one frame");
    };
    let (width, height) = (out.width, out.height);
    let rgba8 = side_by_side(&strip);
    write_png(
        output,
        width * strip.len() as u32,
        height,
        &rgba8,
        channels,
        Replace::from_force(force),
    )?;
    if let Some(path) = apng {
        let frames: Vec<&[u8]> = strip.iter().map(|f| f.rgba8.as_slice()).collect();
        texstage::apng::write_apng(
            path,
            width,
            height,
            &frames,
            frame_delay_ms,
            Replace::from_force(force),
        )?;
        say!(
            "{} -> {} (APNG, {} frames of {width}x{height}, {frame_delay_ms} ms each)",
            scene_path.display(),
            path.display(),
            frames.len()
        );
    }
    let messages = texstage_vk::take_validation_messages();
    for m in &messages {
        eprintln!("validation: {m}");
    }
    let out = &strip[0];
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
        width * strip.len() as u32,
        height,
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

/// One animation frame: prepared (warnings and card lines printed with
/// the first) and drawn `frames` times.
fn render_frame(
    renderer: &mut texstage::Renderer,
    scene: Scene,
    profile: Option<&texstage_model::profile::Profile>,
    tier: texstage_shadergen::TierKind,
    frames: u32,
    first: bool,
) -> Result<texstage::render::Rendered> {
    // One prepare for the draw and the warnings of every pass; on a card,
    // the technique it runs, its passes and its adapted textures.
    let (scene, passes, card_lines) = crate::cmd::prepare_at(scene, profile, tier)?;
    draw_prepared(renderer, &scene, &passes, &card_lines, frames, first)
}

/// Draws a frame [`crate::cmd::prepare_at`] prepared `frames` times,
/// printing its card lines and warnings when `first`: `render`'s draw,
/// which `texstage view` shares (docs/viewer.md).
pub(crate) fn draw_prepared(
    renderer: &mut texstage::Renderer,
    scene: &Scene,
    passes: &[texstage::render::PreparedSetup],
    card_lines: &[String],
    frames: u32,
    first: bool,
) -> Result<texstage::render::Rendered> {
    for line in card_lines {
        if first {
            say!("{line}");
        }
    }
    let out = renderer.render_passes(scene, passes, frames)?;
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
        if first && warned.insert(w.to_string()) {
            eprintln!("{w}");
        }
    }
    // A mesh with vertices on the fallback tangent frame, once a geometry.
    if first {
        for w in texstage::mesh::fallback_warning::tangent_frame_warnings(scene) {
            eprintln!("{w}");
        }
    }
    Ok(out)
}

/// The frames' pixels side by side, left to right (all the same size).
fn side_by_side(frames: &[texstage::render::Rendered]) -> Vec<u8> {
    let mut rgba8 = Vec::with_capacity(frames.iter().map(|f| f.rgba8.len()).sum());
    let Some(first) = frames.first() else { return rgba8 };
    let row = first.width as usize * 4;
    for y in 0..first.height as usize {
        for f in frames {
            rgba8.extend_from_slice(&f.rgba8[y * row..(y + 1) * row]);
        }
    }
    rgba8
}

/// Refuses a `--size` outside 1..=MAX_TEXTURE_DIMENSION per side.
pub(crate) fn check_size(size: [u32; 2]) -> Result<()> {
    let max = texstage_model::texture::MAX_TEXTURE_DIMENSION;
    if size.iter().any(|&v| v == 0 || v > max) {
        bail!(
            "--size {}x{} is out of range: use 1..={max} per side",
            size[0],
            size[1]
        );
    }
    Ok(())
}
