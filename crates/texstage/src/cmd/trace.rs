//! `texstage trace`: one pixel through the CPU reference, stage by stage, next to the GPU's value.
//! [`trace_scene`] is the walk itself, writing to any `Write`: `trace`
//! prints it for a scene file, `texstage view` for the pixel clicked.

use std::io::Write;
use std::path::Path;

use anyhow::{bail, Result};
use texstage_model::scene::Scene;
use texstage_reference::frame::Frame;

use crate::DeviceArgs;

/// `writeln!` into the trace's output.
macro_rules! out {
    ($w:expr, $($arg:tt)*) => {
        writeln!($w, $($arg)*)?
    };
}

pub(crate) fn trace(
    scene_path: &Path,
    pixel: [u32; 2],
    cpu_interpolants: bool,
    profile: Option<&texstage_model::profile::Profile>,
    tier: texstage_shadergen::TierKind,
    device: &DeviceArgs,
) -> Result<()> {
    let scene = Scene::load(scene_path)?;
    check_pixel(&scene, pixel)?;
    let mut renderer = device.renderer()?;
    let request = TraceRequest {
        pixel,
        cpu_interpolants,
        profile,
        tier,
    };
    trace_scene(&mut std::io::stdout(), scene_path, scene, &request, &mut renderer)
}

/// Which pixel [`trace_scene`] follows, and how the scene is drawn.
pub(crate) struct TraceRequest<'a> {
    pub pixel: [u32; 2],
    pub cpu_interpolants: bool,
    pub profile: Option<&'a texstage_model::profile::Profile>,
    pub tier: texstage_shadergen::TierKind,
}

/// The trace of one pixel of `scene` (loaded from `scene_path`, at the
/// animation frame it was turned to), written to `w`.
pub(crate) fn trace_scene(
    w: &mut dyn Write,
    scene_path: &Path,
    scene: Scene,
    request: &TraceRequest<'_>,
    renderer: &mut texstage::Renderer,
) -> Result<()> {
    let TraceRequest {
        pixel,
        cpu_interpolants,
        profile,
        tier,
    } = *request;
    check_pixel(&scene, pixel)?;
    let [x, y] = pixel;
    let (scene, passes, card_lines) = crate::cmd::prepare_at(scene, profile, tier)?;
    for line in &card_lines {
        out!(w, "{line}");
    }
    let out = renderer.render_passes(&scene, &passes, 1)?;
    let i = ((y * out.width + x) * 4) as usize;
    let gpu = &out.rgba8[i..i + 4];
    out!(w, "{}: pixel ({x}, {y}), key {}", scene_path.display(), out.key);
    let pixel = y as usize * scene.size[0] as usize + x as usize;
    // Each pass as the reference draws it (texgen per vertex on the CPU:
    // the traced setup reads stage n's coordinate from set n when a stage
    // generates), with the CPU rasteriser's and the GPU's own interpolants
    // (texstage::capture) at this pixel alone: one pixel's work on the
    // CPU whatever the target's size.
    let refs = texstage::accuracy::pass_references(&scene, &passes)?;
    let cpu: Vec<_> = refs.iter().map(|r| r.cpu_sample_at(&scene, x, y)).collect();
    let captured = refs
        .iter()
        .map(|r| r.captured_sample_at(renderer, &scene, x, y))
        .collect::<Result<Vec<_>, _>>()?;
    let chosen = if cpu_interpolants { &cpu } else { &captured };
    let inputs: Vec<_> = refs.iter().map(|r| r.input(&[])).collect();
    // The same walk the accuracy comparison makes: blended over what the
    // target holds, stored in its format's bits.
    let walk = Frame::new(&inputs, scene.clear.to_unit(), scene.format)
        .with_dither(refs.first().and_then(|r| r.dither()), scene.size[0])
        .walk_samples(pixel, chosen)?;
    let source = if cpu_interpolants {
        "CPU rasteriser"
    } else {
        "GPU (captured)"
    };
    let mut near_edge = false;
    for (n, pass) in refs.iter().enumerate() {
        if passes.len() > 1 {
            out!(w, "pass {} of {}:", n + 1, passes.len());
        }
        let sets = pass.draw.sets_read();
        let (c, g) = (&cpu[n], &captured[n]);
        if let (Some(c), Some(g)) = (c, g) {
            let d = interpolant_difference(&c.inputs, &g.inputs, &sets);
            out!(
                w,
                "interpolants from the {source}; CPU rasteriser and GPU differ by at most {d:e}"
            );
        } else if c.is_some() != g.is_some() {
            out!(
                w,
                "coverage differs: CPU rasteriser {}, GPU {}",
                if c.is_some() { "covers" } else { "misses" },
                if g.is_some() { "covers" } else { "misses" }
            );
        }
        let Some(step) = &walk.steps[n] else {
            out!(
                w,
                "no triangle covers this pixel ({source}): the target keeps its value"
            );
            continue;
        };
        near_edge |= step.sample.is_near_edge();
        let inputs = &step.sample.inputs;
        out!(
            w,
            "interpolated: diffuse {:?} specular {:?}",
            inputs.diffuse,
            inputs.specular
        );
        for &set in &sets {
            out!(
                w,
                "  texcoord set {set}: {:?}",
                inputs.texcoords[usize::from(set)]
            );
        }
        out!(w, "{}", step.result.trace);
        if step.result.discarded {
            let by = if step.result.trace.color_keyed {
                "the source colour key"
            } else {
                "the alpha test"
            };
            out!(w, "{by} discarded the pixel: the target keeps its value");
        }
    }
    let want = walk.value.map(|v| (v.clamp(0.0, 1.0) * 255.0).round() as u8);
    let diff = (0..4)
        .map(|c| (i32::from(gpu[c]) - i32::from(want[c])).abs())
        .max()
        .unwrap_or(0);
    out!(w, "reference {want:?}  GPU {gpu:?}  max difference {diff}/255");
    if near_edge {
        out!(
            w,
            "(the pixel is within one pixel of a triangle edge; coverage may differ)"
        );
    }
    Ok(())
}

/// The pixel lies in the scene's render target.
fn check_pixel(scene: &Scene, [x, y]: [u32; 2]) -> Result<()> {
    if x >= scene.size[0] || y >= scene.size[1] {
        bail!(
            "--pixel {x},{y} is outside the {}x{} render target",
            scene.size[0],
            scene.size[1]
        );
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
