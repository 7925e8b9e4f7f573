//! `texstage sheet`: the lecture's contrast sheets
//! ([`texstage::lecture::contrasts::CONTRASTS`]), each two shipped scenes
//! drawn on the GPU side by side with the light marker on them, the heat
//! map of their difference, and the contrast's own measurement, into
//! `OUT/NAME.png`.

use std::path::Path;

use anyhow::{Context, Result};
use texstage::lecture::contrast::{contrast_sheet, difference_figure, value_heat_map, zoomed, Figure};
use texstage::lecture::contrasts::{Contrast, Measure, CONTRASTS};
use texstage::lecture::marker::marked;
use texstage::lecture::numbers::{image_difference, light_vector_error};
use texstage::output::{check_png_output, write_png, Replace};
use texstage::sheet::SheetImage;
use texstage::textures::PngChannels;
use texstage_model::scene::Scene;
use texstage_shadergen::TierKind;

use crate::DeviceArgs;

/// What `sheet` was asked for.
pub(crate) struct SheetRequest<'a> {
    pub scenes: &'a Path,
    pub output: &'a Path,
    pub size: [u32; 2],
    pub force: bool,
    pub only: Option<&'a str>,
}

fn load(dir: &Path, name: &str, size: [u32; 2]) -> Result<Scene> {
    let mut scene = Scene::load(&dir.join(format!("{name}.toml")))
        .with_context(|| format!("texstage sheet reads the shipped scenes from {}", dir.display()))?;
    scene.size = size;
    Ok(scene)
}

pub(crate) fn sheet(request: &SheetRequest<'_>, device: &DeviceArgs) -> Result<()> {
    std::fs::create_dir_all(request.output)
        .with_context(|| format!("cannot create {}", request.output.display()))?;
    let chosen: Vec<&Contrast> = CONTRASTS
        .iter()
        .filter(|c| request.only.is_none_or(|f| c.name.contains(f)))
        .collect();
    for c in &chosen {
        check_png_output(
            &request.output.join(format!("{}.png", c.name)),
            Replace::from_force(request.force),
        )?;
    }
    let mut renderer = device.renderer()?;
    for c in chosen {
        let path = request.output.join(format!("{}.png", c.name));
        let image = contrast(c, request, &mut renderer)?;
        write_png(
            &path,
            image.width,
            image.height,
            &image.rgba8,
            PngChannels::Rgb,
            Replace::from_force(request.force),
        )?;
        say!(
            "{} -> {} ({}x{})",
            c.title,
            path.display(),
            image.width,
            image.height
        );
    }
    let messages = texstage_vk::take_validation_messages();
    for m in &messages {
        eprintln!("validation: {m}");
    }
    if messages.iter().any(|m| m.starts_with("error")) {
        anyhow::bail!("the Vulkan validation layer reported errors (above)");
    }
    Ok(())
}

/// One contrast's sheet.
fn contrast(
    c: &Contrast,
    request: &SheetRequest<'_>,
    renderer: &mut texstage::Renderer,
) -> Result<SheetImage> {
    let size = request.size;
    let mut raw = Vec::new();
    let mut figures = Vec::new();
    let mut scenes = Vec::new();
    for side in &c.sides {
        let scene = load(request.scenes, side.scene, size)?.at_frame(side.frame);
        let (drawn, passes, _) = crate::cmd::prepare_at(scene.clone(), None, TierKind::Fast)?;
        let out = renderer.render_passes(&drawn, &passes, 1)?;
        let plain = SheetImage {
            width: out.width,
            height: out.height,
            rgba8: out.rgba8.clone(),
        };
        let passes_text = match passes.len() {
            1 => "1 pass".to_owned(),
            n => format!("{n} passes"),
        };
        figures.push(Figure {
            title: side.label.to_owned(),
            notes: vec![format!("scenes/{}.toml, {passes_text}", side.scene)],
            image: marked(&scene, [out.width, out.height], &out.rgba8),
        });
        raw.push(Figure {
            title: side.label.to_owned(),
            notes: Vec::new(),
            image: plain,
        });
        scenes.push(scene);
    }
    figures.push(difference_figure(&raw[0], &raw[1])?);
    if let Some((part, factor)) = c.zoom {
        for (side, r) in c.sides.iter().zip(&raw) {
            figures.push(Figure {
                title: format!("{}, {factor}x", side.label),
                notes: vec!["the middle of the picture, magnified".into()],
                image: zoomed(&r.image, part, factor),
            });
        }
    }
    let mut notes: Vec<String> = c.notes.iter().map(|s| (*s).to_owned()).collect();
    match c.measure {
        Measure::Nothing => {}
        Measure::LightLength => {
            let e = light_vector_error(&scenes[0], 32);
            figures.push(Figure {
                title: "|L| in the diffuse colour".into(),
                notes: vec![format!(
                    "shortest {:.3}, mean {:.3}",
                    1.0 - e.diffuse_length.max,
                    1.0 - e.diffuse_length.mean
                )],
                image: value_heat_map(&e.diffuse_lengths, size[0], size[1], 0.7, 1.0),
            });
            figures.push(Figure {
                title: "|L| from the cube map".into(),
                notes: vec![format!("within {:.3} of 1 everywhere", e.cube_length.max)],
                image: value_heat_map(&e.cube_lengths, size[0], size[1], 0.7, 1.0),
            });
        }
        Measure::ReferenceDifference => {
            let d = image_difference(&scenes[0], &scenes[1])?;
            notes.push(format!(
                "CPU reference, the two against each other: max {:.2} step(s) of 1/255, mean {:.3}, {:.1} % of \
                 pixels differ after rounding to 8 bits.",
                d.max,
                d.mean,
                100.0 * d.differing as f64 / d.pixels.max(1) as f64
            ));
        }
    }
    Ok(contrast_sheet(c.title, &figures, &notes)?)
}
