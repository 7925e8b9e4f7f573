//! `texstage compare`: one scene rendered on several hardware profiles, as
//! a labelled contact sheet (card, technique, passes) with a difference
//! heat map of each against the first, and optionally an HTML report with
//! the validate answers and the caps that differ.

use std::path::{Path, PathBuf};

use anyhow::{bail, Context as _, Result};
use texstage::output::{write_png, Replace};
use texstage::sheet::{
    self, contact_sheet, difference, html_report, CardReport, DifferenceSummary, HtmlReport, Panel,
};
use texstage::textures::PngChannels;
use texstage_model::profile::Profile;
use texstage_model::scene::Scene;

use crate::cmd::validate::{answer_at, draws_text};
use crate::DeviceArgs;

/// Where one scene's sheet and report go.
struct Outputs {
    sheet: PathBuf,
    html: Option<PathBuf>,
}

#[allow(clippy::too_many_arguments)]
pub(crate) fn compare(
    scenes: &[PathBuf],
    profiles: &[Profile],
    output: &Path,
    html: Option<&Path>,
    size: Option<[u32; 2]>,
    force: bool,
    tier: texstage_shadergen::TierKind,
    device: &DeviceArgs,
) -> Result<()> {
    let outputs: Vec<Outputs> = if scenes.len() == 1 {
        vec![Outputs {
            sheet: output.to_path_buf(),
            html: html.map(Path::to_path_buf),
        }]
    } else {
        // Several scenes: OUTPUT (and HTML) are directories.
        scenes
            .iter()
            .map(|s| {
                let stem = s.file_stem().map_or_else(|| "scene".into(), |n| n.to_os_string());
                Outputs {
                    sheet: output.join(&stem).with_extension("png"),
                    html: html.map(|h| h.join(&stem).with_extension("html")),
                }
            })
            .collect()
    };
    for o in &outputs {
        texstage::output::check_png_output(&o.sheet, Replace::from_force(force))?;
        for path in std::iter::once(&o.sheet).chain(&o.html) {
            if path.exists() && !force {
                bail!("{}: already exists; pass --force to replace it", path.display());
            }
        }
    }
    let mut renderer = device.renderer()?;
    let bar = sheet::progress((scenes.len() * profiles.len()) as u64);
    for (scene_path, out) in scenes.iter().zip(&outputs) {
        let mut scene = Scene::load(scene_path)?;
        scene.size = size.unwrap_or([256, 256]);
        let mut panels = Vec::new();
        let mut cards = Vec::new();
        let mut techniques = texstage::card::Techniques::new(&scene);
        for profile in profiles {
            bar.set_message(format!("{} on {}", scene_path.display(), profile.name));
            let a = answer_at(&mut techniques, profile, tier)?;
            let validate = match &a.device {
                Ok(n) => format!("D3D_OK, {n} pass{}", if *n == 1 { "" } else { "es" }),
                Err(r) => format!(
                    "{} at {}",
                    r.error.name(),
                    r.state.map_or("-".to_string(), |s| s.to_string())
                ),
            };
            let (w, h) = (scene.size[0], scene.size[1]);
            let mut lines = vec![format!("[{}] {}", profile.name, validate)];
            match &a.draws {
                Ok(draw) => {
                    lines.push(format!("draws {}", draws_text(draw)));
                    if draw.scene.format != scene.format {
                        lines.push(format!("framebuffer {:?}", draw.scene.format));
                    }
                    let out_img = renderer.render_passes(&draw.scene, &draw.passes, 1)?;
                    cards.push(CardReport {
                        name: profile.card.clone(),
                        technique: draw.technique.clone(),
                        passes: Some(draw.pass_count() as u32),
                        validate,
                        difference: None,
                    });
                    panels.push(Panel::rendered(
                        profile.card.clone(),
                        lines,
                        out_img.width,
                        out_img.height,
                        out_img.rgba8,
                    ));
                }
                Err(why) => {
                    lines.push(format!("refused: {why}"));
                    cards.push(CardReport {
                        name: profile.card.clone(),
                        technique: "-".to_string(),
                        passes: None,
                        validate,
                        difference: None,
                    });
                    panels.push(Panel::refused(profile.card.clone(), lines, w, h));
                }
            }
            bar.inc(1);
        }
        // Each card against the first profile's image.
        for (card, panel) in cards.iter_mut().zip(&panels).skip(1) {
            if panels[0].rgba8.is_some() && panel.rgba8.is_some() {
                let d = difference(&panels[0], panel)?;
                card.difference = Some(DifferenceSummary::from(&d));
            }
        }
        let image = contact_sheet(&panels)?;
        write_png(
            &out.sheet,
            image.width,
            image.height,
            &image.rgba8,
            PngChannels::Rgb,
            Replace::from_force(force),
        )?;
        bar.suspend(|| {
            println!(
                "{} -> {} ({} cards, {} tier)",
                scene_path.display(),
                out.sheet.display(),
                profiles.len(),
                tier.name()
            )
        });
        for (card, p) in cards.iter().zip(profiles) {
            let diff = card.difference.as_ref().map_or(String::new(), |d| {
                format!(
                    ", vs {}: mean {:.2} max {} (1/255)",
                    profiles[0].name, d.mean, d.max
                )
            });
            let passes = card.passes.map_or("refused".to_string(), |n| {
                format!("{n} pass{}", if n == 1 { "" } else { "es" })
            });
            bar.suspend(|| println!("  {:<13} {} ({passes}){diff}", p.name, card.technique));
        }
        if let Some(html_path) = &out.html {
            let sheet_rel = relative_to(&out.sheet, html_path.parent().unwrap_or(Path::new("")));
            let page = html_report(&HtmlReport {
                scene: scene_path.display().to_string(),
                sheet_image: sheet_rel,
                cards,
                differing_caps: differing_caps(profiles),
            })?;
            if let Some(dir) = html_path.parent().filter(|d| !d.as_os_str().is_empty()) {
                std::fs::create_dir_all(dir)?;
            }
            std::fs::write(html_path, page)
                .with_context(|| format!("{}: cannot write", html_path.display()))?;
        }
    }
    bar.finish_and_clear();
    let messages = texstage_vk::take_validation_messages();
    for m in &messages {
        eprintln!("validation: {m}");
    }
    if messages.iter().any(|m| m.starts_with("error")) {
        bail!("the Vulkan validation layer reported errors (above)");
    }
    Ok(())
}

/// `path` as the HTML page in `dir` links it: relative when it is under
/// `dir`, else absolute.
fn relative_to(path: &Path, dir: &Path) -> String {
    path.strip_prefix(dir)
        .map(|p| p.display().to_string())
        .unwrap_or_else(|_| {
            std::fs::canonicalize(path)
                .unwrap_or_else(|_| path.to_path_buf())
                .display()
                .to_string()
        })
}

/// The profile fields whose values are not the same on every card.
fn differing_caps(profiles: &[Profile]) -> Vec<(String, Vec<String>)> {
    let fields: Vec<_> = profiles.iter().map(|p| p.fields()).collect();
    let Some(first) = fields.first() else {
        return Vec::new();
    };
    let mut names: Vec<String> = first.iter().map(|f| f.name.clone()).collect();
    for fs in &fields {
        for f in fs {
            if !names.contains(&f.name) {
                names.push(f.name.clone());
            }
        }
    }
    names
        .into_iter()
        .filter_map(|name| {
            let values: Vec<String> = fields
                .iter()
                .map(|fs| {
                    fs.iter()
                        .find(|f| f.name == name)
                        .map_or("-".to_string(), |f| f.value.clone())
                })
                .collect();
            (values.iter().any(|v| *v != values[0])).then_some((name, values))
        })
        .collect()
}
