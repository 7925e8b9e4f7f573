//! `texstage check`: every entry of a render-check manifest drawn on one
//! renderer in one process (glslang started once, one shader and pipeline
//! cache, one device) and compared with its golden by its tier's metric
//! (`texstage::check`); `--bless` writes the goldens of the entries that
//! differ and nothing else. On failure the actual, golden and difference
//! PNGs, an HTML report and the trace of the worst pixel go to the output
//! folder, and the exit is non-zero.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{bail, Context as _, Result};
use texstage::check::golden::{image_hash, paths};
use texstage::check::metric::{compare, difference_image};
use texstage::check::report::{CheckRow, CheckRun, Status};
use texstage::check::{CheckEntry, Golden, GoldenError, GoldenTags, Manifest};
use texstage::output::{write_png, Replace};
use texstage::textures::PngChannels;
use texstage_model::scene::Scene;
use texstage_reference::frame::Frame;
use texstage_shadergen::TierKind;

use crate::DeviceArgs;

/// What `check` was asked for.
pub(crate) struct CheckRequest<'a> {
    pub manifest: &'a Path,
    /// The golden folder (default: `golden/` beside the manifest).
    pub golden: Option<&'a Path>,
    /// Where failure images and the HTML report go.
    pub output: &'a Path,
    /// `Some(filter)`: bless the entries whose name contains the filter (empty: all) that differ.
    pub bless: Option<&'a str>,
    pub junit: Option<&'a Path>,
    pub json: Option<&'a Path>,
    /// `(i, n)`: run shard i of n (1-based).
    pub shard: Option<(usize, usize)>,
}

/// `I/N` with 1 ≤ I ≤ N.
pub(crate) fn parse_shard(s: &str) -> Result<(usize, usize), String> {
    let (i, n) = s.split_once('/').ok_or("expected I/N, e.g. 2/4")?;
    let (i, n): (usize, usize) = (
        i.trim().parse().map_err(|_| format!("{i}: not a number"))?,
        n.trim().parse().map_err(|_| format!("{n}: not a number"))?,
    );
    if n == 0 || i == 0 || i > n {
        return Err(format!("{i}/{n}: use 1 <= I <= N"));
    }
    Ok((i, n))
}

pub(crate) fn check(request: &CheckRequest<'_>, device: &DeviceArgs) -> Result<()> {
    let start = Instant::now();
    let manifest = Manifest::load(request.manifest)?;
    let entries = match request.shard {
        Some((i, n)) => manifest.shard(i, n),
        None => manifest.entries.clone(),
    };
    if entries.is_empty() {
        bail!(
            "{}: the manifest (or this shard) has no entries",
            request.manifest.display()
        );
    }
    let golden_dir = request
        .golden
        .map(Path::to_path_buf)
        .unwrap_or_else(|| request.manifest.parent().unwrap_or(Path::new(".")).join("golden"));
    if let Some(filter) = request.bless.filter(|f| !f.is_empty()) {
        if !entries.iter().any(|e| e.name().contains(filter)) {
            bail!(
                "--bless {filter}: no entry's name contains it (names look like dot3/geforce256-fast-specialised-64x64; \
                 put the manifest before --bless: `texstage check MANIFEST --bless FILTER`)"
            );
        }
    }
    // One renderer per shader kind the manifest uses, made when first needed.
    let mut renderers: Vec<(texstage_shadergen::ShaderKind, texstage::Renderer)> = Vec::new();
    let info = {
        let kind = entries[0].shaders;
        renderers.push((kind, renderer_for(device, kind)?));
        renderers[0].1.device_info().clone()
    };
    let device_line = format!("{} ({} {})", info.name, info.driver_name, info.driver_info);
    let bar = texstage::sheet::progress(entries.len() as u64);
    let mut rows = Vec::with_capacity(entries.len());
    // The scenes' warnings (tangent-frame fallbacks), each once however
    // many entries draw its scene.
    let mut warnings: Vec<String> = Vec::new();
    for entry in &entries {
        bar.set_message(entry.name());
        let t = Instant::now();
        let i = match renderers.iter().position(|(k, _)| *k == entry.shaders) {
            Some(i) => i,
            None => {
                renderers.push((entry.shaders, renderer_for(device, entry.shaders)?));
                renderers.len() - 1
            }
        };
        let mut row = run_entry(
            entry,
            &golden_dir,
            request,
            &mut renderers[i].1,
            &info,
            &mut warnings,
        );
        row.ms = t.elapsed().as_secs_f64() * 1e3;
        rows.push(row);
        bar.inc(1);
    }
    bar.finish_and_clear();
    let messages = texstage_vk::take_validation_messages();
    let run = CheckRun {
        manifest: request.manifest.display().to_string(),
        device: device_line,
        rows,
        seconds: start.elapsed().as_secs_f64(),
    };
    say!("{}", run.table());
    for w in &warnings {
        eprintln!("{w}");
    }
    if let Some(path) = request.json {
        write_file(path, &serde_json::to_string_pretty(&run)?)?;
    }
    if let Some(path) = request.junit {
        write_file(path, &run.junit())?;
    }
    if !run.ok() {
        let html = request.output.join("report.html");
        write_file(&html, &run.html())?;
        say!("report: {}", html.display());
    }
    for m in &messages {
        eprintln!("validation: {m}");
    }
    if messages.iter().any(|m| m.starts_with("error")) {
        bail!("the Vulkan validation layer reported errors (above)");
    }
    if !run.ok() {
        bail!(
            "{} of {} render checks failed (details above and in {})",
            run.count(Status::Failed) + run.count(Status::Error),
            run.rows.len(),
            request.output.join("report.html").display()
        );
    }
    Ok(())
}

fn renderer_for(device: &DeviceArgs, kind: texstage_shadergen::ShaderKind) -> Result<texstage::Renderer> {
    device.renderer_with(texstage_shadergen::Options {
        kind,
        ..Default::default()
    })
}

fn write_file(path: &Path, text: &str) -> Result<()> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir)
            .with_context(|| format!("{}: cannot create directory", dir.display()))?;
    }
    std::fs::write(path, text).with_context(|| format!("{}: cannot write", path.display()))
}

/// A row for `entry` with `status` and `message`, nothing else filled in.
fn row(entry: &CheckEntry, status: Status, message: String) -> CheckRow {
    CheckRow {
        name: entry.name(),
        scene: entry.scene.display().to_string(),
        profile: entry.profile.clone().unwrap_or_else(|| "none".into()),
        tier: entry.tier.name().into(),
        shaders: entry.shaders.name().into(),
        metric: entry.metric.describe(),
        status,
        message,
        outcome: None,
        ms: 0.0,
        golden_made_with: None,
        images: None,
        trace: None,
    }
}

/// A drawn entry: the scene as drawn, its passes and the image.
struct Drawn {
    scene: Scene,
    passes: Vec<texstage::PreparedSetup>,
    rgba8: Vec<u8>,
}

/// Draws `entry`; `Ok(None)` when the card refuses the scene. The drawn
/// scene's tangent-frame warnings not yet in `warnings` are added to it.
fn draw(
    entry: &CheckEntry,
    renderer: &mut texstage::Renderer,
    warnings: &mut Vec<String>,
) -> Result<Result<Drawn, String>> {
    let mut scene = Scene::load(&entry.scene)?;
    scene.size = entry.size;
    let profile = entry
        .profile
        .as_deref()
        .map(texstage_model::profile::find)
        .transpose()?;
    let prepared = crate::cmd::prepare_at(scene, profile.as_ref(), entry.tier);
    let (scene, passes, _) = match prepared {
        Ok(p) => p,
        Err(e) => match e.downcast_ref::<texstage::card::CardError>() {
            Some(refused @ texstage::card::CardError::Refused { .. }) => {
                return Ok(Err(refused
                    .to_string()
                    .lines()
                    .next()
                    .unwrap_or_default()
                    .to_string()))
            }
            _ => return Err(e),
        },
    };
    for w in texstage::mesh::fallback_warning::tangent_frame_warnings(&scene) {
        let w = w.to_string();
        if !warnings.contains(&w) {
            warnings.push(w);
        }
    }
    let out = renderer.render_passes(&scene, &passes, 1)?;
    Ok(Ok(Drawn {
        scene,
        passes,
        rgba8: out.rgba8,
    }))
}

fn run_entry(
    entry: &CheckEntry,
    golden_dir: &Path,
    request: &CheckRequest<'_>,
    renderer: &mut texstage::Renderer,
    info: &texstage_vk::DeviceInfo,
    warnings: &mut Vec<String>,
) -> CheckRow {
    let name = entry.name();
    let drawn = match draw(entry, renderer, warnings) {
        Ok(Ok(d)) => d,
        Ok(Err(refusal)) => return row(entry, Status::Skipped, refusal),
        Err(e) => return row(entry, Status::Error, format!("{e:#}").replace('\n', " ")),
    };
    let [w, h] = entry.size;
    let hash = image_hash(w, h, &drawn.rgba8);
    let blessing = request.bless.is_some_and(|f| name.contains(f));
    let tags = match Golden::read_tags(golden_dir, &name) {
        Ok(t) => t,
        Err(e) => return row(entry, Status::Error, e.to_string()),
    };
    let made_with = tags.as_ref().map(made_with);
    // Hash first: an identical image needs no decoding.
    if tags
        .as_ref()
        .is_some_and(|t| t.hash == hash && t.width == w && t.height == h)
    {
        let mut r = row(entry, Status::Passed, "identical".into());
        r.golden_made_with = made_with;
        return r;
    }
    let golden = match tags {
        None => None,
        Some(_) => match Golden::read(golden_dir, &name, entry.size) {
            Ok(g) => Some(g),
            Err(e) if blessing => {
                // A golden of the wrong size or a corrupt one is replaced when blessed.
                let _ = e;
                None
            }
            Err(e) => return row(entry, Status::Error, e.to_string()),
        },
    };
    let outcome = golden
        .as_ref()
        .map(|g| compare(&entry.metric, &drawn.rgba8, &g.rgba8, w, h));
    if blessing && outcome.as_ref().is_none_or(|o| !o.identical) {
        let before = outcome
            .as_ref()
            .map_or_else(|| "no golden".to_string(), |o| o.summary(&entry.metric));
        let new_tags = tags_for(entry, info, hash);
        return match Golden::write(golden_dir, &name, &new_tags, &drawn.rgba8) {
            Ok(()) => {
                let mut r = row(
                    entry,
                    Status::Blessed,
                    format!("before: {before}; after: identical"),
                );
                r.outcome = outcome;
                r.golden_made_with = Some(made_with_tags(&new_tags));
                r
            }
            Err(e) => row(entry, Status::Error, e.to_string()),
        };
    }
    let (Some(golden), Some(outcome)) = (golden, outcome) else {
        let (png, _) = paths(golden_dir, &name);
        let e = GoldenError::Missing { path: png, name };
        let mut r = row(entry, Status::Failed, e.to_string());
        r.images = write_failure_images(request.output, &entry.name(), &drawn.rgba8, None, entry.size).ok();
        return r;
    };
    let status = if outcome.passed {
        Status::Passed
    } else {
        Status::Failed
    };
    let mut r = row(entry, status, outcome.summary(&entry.metric));
    r.golden_made_with = made_with;
    if !outcome.passed {
        r.images = write_failure_images(
            request.output,
            &entry.name(),
            &drawn.rgba8,
            Some(&golden.rgba8),
            entry.size,
        )
        .ok();
        r.trace = outcome
            .worst
            .and_then(|p| worst_pixel_trace(&drawn, p, &golden.rgba8).ok());
    }
    r.outcome = Some(outcome);
    r
}

/// The golden tags for `entry` drawn on `info`: no device for the exact tier.
fn tags_for(entry: &CheckEntry, info: &texstage_vk::DeviceInfo, hash: String) -> GoldenTags {
    let exact = entry.tier == TierKind::Exact;
    GoldenTags {
        hash,
        width: entry.size[0],
        height: entry.size[1],
        tier: entry.tier.name().into(),
        driver_independent: exact,
        device: (!exact).then(|| info.name.clone()),
        driver: (!exact).then(|| {
            format!("{} {}", info.driver_name, info.driver_info)
                .trim()
                .to_string()
        }),
        api_version: (!exact).then(|| info.api_version.clone()),
    }
}

fn made_with(t: &GoldenTags) -> String {
    made_with_tags(t)
}

fn made_with_tags(t: &GoldenTags) -> String {
    if t.driver_independent {
        return "any conformant driver (exact tier)".into();
    }
    format!(
        "{} ({})",
        t.device.as_deref().unwrap_or("unknown device"),
        t.driver.as_deref().unwrap_or("unknown driver")
    )
}

/// Writes NAME-actual.png, NAME-golden.png and NAME-diff.png under
/// `output` (names relative to the report, which lives there too).
fn write_failure_images(
    output: &Path,
    name: &str,
    actual: &[u8],
    golden: Option<&[u8]>,
    [w, h]: [u32; 2],
) -> Result<[String; 3]> {
    let flat = name.replace('/', "__");
    let file = |suffix: &str| format!("{flat}-{suffix}.png");
    std::fs::create_dir_all(output)
        .with_context(|| format!("{}: cannot create directory", output.display()))?;
    let blank = vec![0u8; actual.len()];
    let golden = golden.unwrap_or(&blank);
    let images: [(&str, Vec<u8>); 3] = [
        ("actual", actual.to_vec()),
        ("golden", golden.to_vec()),
        ("diff", difference_image(actual, golden)),
    ];
    for (suffix, px) in &images {
        let path: PathBuf = output.join(file(suffix));
        write_png(&path, w, h, px, PngChannels::Rgba, Replace::Allowed)?;
    }
    Ok([file("actual"), file("golden"), file("diff")])
}

/// The CPU reference's trace of pixel `[x, y]` (CPU-rasterised
/// interpolants), with the render's and the golden's bytes there.
fn worst_pixel_trace(drawn: &Drawn, [x, y]: [u32; 2], golden: &[u8]) -> Result<String> {
    let scene = &drawn.scene;
    let refs = texstage::accuracy::pass_references(scene, &drawn.passes)?;
    let cpu: Vec<_> = refs.iter().map(|r| r.cpu_sample_at(scene, x, y)).collect();
    let inputs: Vec<_> = refs.iter().map(|r| r.input(&[])).collect();
    let pixel = y as usize * scene.size[0] as usize + x as usize;
    let walk = Frame::new(&inputs, scene.clear.to_unit(), scene.format)
        .with_dither(refs.first().and_then(|r| r.dither()), scene.size[0])
        .walk_samples(pixel, &cpu)?;
    let i = pixel * 4;
    let mut s = format!(
        "worst pixel ({x}, {y}): render {:?}, golden {:?}\n",
        &drawn.rgba8[i..i + 4],
        &golden[i..i + 4]
    );
    for (n, step) in walk.steps.iter().enumerate() {
        match step {
            Some(step) => s.push_str(&format!("pass {}:\n{}\n", n + 1, step.result.trace)),
            None => s.push_str(&format!("pass {}: does not cover the pixel\n", n + 1)),
        }
    }
    let want = walk.value.map(|v| (v.clamp(0.0, 1.0) * 255.0).round() as u8);
    s.push_str(&format!("CPU reference: {want:?}"));
    Ok(s)
}
