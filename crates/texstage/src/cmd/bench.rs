//! `texstage bench`: for each scene × profile × precision tier × shader
//! kind, the cost
//! (a new setup's first frame, steady ms/frame, Mpix/s) against the error
//! (against the CPU reference at the same tier and against the ideal),
//! optionally beside a yardstick; a markdown table, JSON, a plot and heat
//! maps ([`super::bench_report`]).
//!
//! Cost. "New setup to first frame" is the wall time of a row's first
//! `Renderer::render_passes` call with one frame: key derivation, GLSL
//! generation, glslang, pipeline creation (lavapipe's JIT), texture upload,
//! the draw and its readback, every pass. It is measured in a warm process
//! (glslang started and lavapipe's JIT run once on a throwaway renderer
//! before the first row) with the row's own keys, fresh unless an earlier
//! row drew the same keys (then the table says "cached key", and the time
//! is what a cached key costs). With the ubershader (`--shaders uber`,
//! [`super::bench_shaders`]) the renderer has already compiled it and
//! built its pipeline on a setup no row draws, so a row's first frame is
//! a warm process's first frame of a setup it never drew: no glslang, and
//! a pipeline only for a new blend state, topology or target format.
//! Steady ms/frame is the median over `--frames` fenced frames of a
//! second call, each frame every pass.
//!
//! Error. "vs reference" is the CPU reference of the same draw at the same
//! tier (`texstage_reference`'s `FloatArith` for `fast`: the comparison of
//! [`texstage::accuracy::compare_passes_with_reference`]); "vs ideal" is
//! the CPU float reference of the scene as written, with no card (its own
//! technique and textures) into an 8-bit target with no dither. There is no
//! f64 reference: the float (f32) reference is the ideal today.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{bail, Context as _, Result};
use texstage::measure::{ImageError, ReferenceImage};
use texstage::output::{write_png, Replace};
use texstage::render::PreparedSetup;
use texstage::textures::PngChannels;
use texstage::{Rendered, Renderer};
use texstage_model::profile::Profile;
use texstage_model::scene::{Scene, TargetFormat};
use texstage_shadergen::{Options, ShaderKind, TierKind};

use super::bench_report::{self, BenchRow, ErrorSummary, Measured, RefusedRow, RunInfo};
use crate::DeviceArgs;

pub(crate) fn median(values: &mut [f64]) -> f64 {
    values.sort_by(f64::total_cmp);
    values.get(values.len() / 2).copied().unwrap_or(0.0)
}

/// Runs the yardstick for `mode` at `size`; returns its median ms/frame.
pub(crate) fn run_yardstick(binary: &Path, mode: &str, size: [u32; 2]) -> Result<f64> {
    let out = std::process::Command::new(binary)
        .args([
            "-m",
            mode,
            "-w",
            &size[0].to_string(),
            "-h",
            &size[1].to_string(),
            "-n",
            "200",
            "-b",
            "5",
        ])
        .output()
        .with_context(|| format!("{}: cannot run the yardstick", binary.display()))?;
    let text = String::from_utf8_lossy(&out.stdout);
    let line = text.lines().find(|l| l.starts_with("RESULT")).with_context(|| {
        format!(
            "{}: no RESULT line in its output: {}",
            binary.display(),
            String::from_utf8_lossy(&out.stderr)
        )
    })?;
    line.split_whitespace()
        .find_map(|f| f.strip_prefix("ms_med="))
        .and_then(|v| v.parse().ok())
        .with_context(|| format!("{}: RESULT line without ms_med: {line}", binary.display()))
}

/// Every precision tier `bench` measures, in `--tiers all` order (a new
/// [`TierKind`] joins through [`TierKind::ALL`]; [`draw_at_tier`] puts the
/// passes at it).
pub(crate) const TIERS: &[TierKind] = &TierKind::ALL;

/// The tiers `--tiers` names, comma-separated, or `all`.
pub(crate) fn parse_tiers(s: &str) -> Result<Vec<TierKind>> {
    if s.trim().eq_ignore_ascii_case("all") {
        return Ok(TIERS.to_vec());
    }
    let names: Vec<&str> = TIERS.iter().map(|t| t.name()).collect();
    let mut tiers = Vec::new();
    for name in s.split(',').map(str::trim) {
        let Some(&tier) = TIERS.iter().find(|t| t.name().eq_ignore_ascii_case(name)) else {
            bail!(
                "unknown tier {name:?} in --tiers {s:?}\n  help: the tiers are {} (or all)",
                names.join(", ")
            );
        };
        if !tiers.contains(&tier) {
            tiers.push(tier);
        }
    }
    Ok(tiers)
}

/// `--profiles A,B` (`none` is the scene as written) or `all`.
pub(crate) fn parse_profiles(s: &str) -> Result<Vec<Option<Profile>>> {
    if s.trim().eq_ignore_ascii_case("all") {
        return Ok(texstage_model::profile::builtin().into_iter().map(Some).collect());
    }
    s.split(',')
        .map(str::trim)
        .map(|n| match n {
            "none" | "as_written" => Ok(None),
            n => Ok(Some(texstage_model::profile::find(n)?)),
        })
        .collect()
}

/// One Vulkan renderer per tier and shader kind, made when first asked
/// for, so each tier's first frames start from empty shader and pipeline
/// caches (the tier itself travels with each pass, `PreparedSetup::tier`);
/// an ubershader renderer is warmed on `warm_scene` first
/// ([`super::bench_shaders::warm_ubershader`]).
pub(crate) struct TierRenderers<'d> {
    device: &'d DeviceArgs,
    warm_scene: Option<PathBuf>,
    made: Vec<((TierKind, ShaderKind), Renderer)>,
}

impl<'d> TierRenderers<'d> {
    pub(crate) fn new(device: &'d DeviceArgs, warm_scene: Option<&Path>) -> Self {
        Self {
            device,
            warm_scene: warm_scene.map(Path::to_path_buf),
            made: Vec::new(),
        }
    }

    /// The renderer whose shaders are generated at `tier`, of `kind`.
    pub(crate) fn get(&mut self, tier: TierKind, kind: ShaderKind) -> Result<&mut Renderer> {
        let i = match self.made.iter().position(|(t, _)| *t == (tier, kind)) {
            Some(i) => i,
            None => {
                let mut renderer = self.device.renderer_with(Options {
                    kind,
                    ..Options::default()
                })?;
                if let (ShaderKind::Uber, Some(scene)) = (kind, &self.warm_scene) {
                    super::bench_shaders::warm_ubershader(&mut renderer, tier, scene)?;
                }
                self.made.push(((tier, kind), renderer));
                self.made.len() - 1
            }
        };
        Ok(&mut self.made[i].1)
    }
}

/// What one tier drew: the timed first call, the steady frames, and the
/// CPU reference at the same tier.
pub(crate) struct TierDraw {
    /// Wall time of the first call (one frame).
    pub first_frame_ms: f64,
    /// The first call's result (its glslang and pipeline times).
    pub first: Rendered,
    /// The steady frames' result; its image is the one measured.
    pub steady: Rendered,
    /// The CPU reference of the same passes at the same tier.
    pub reference: ReferenceImage,
}

/// The one place a precision tier turns into a draw and its CPU reference:
/// `passes` of `scene` put at `tier` on the card `profile`
/// (`PreparedSetup::at_tier`), drawn on the renderer for `tier` and `kind`
/// (a first call of one frame, timed, then `frames` steady frames), and
/// the reference's image of the same passes, which evaluates each at its
/// tier.
pub(crate) fn draw_at_tier(
    renderers: &mut TierRenderers<'_>,
    (tier, kind): (TierKind, ShaderKind),
    profile: &Profile,
    scene: &Scene,
    passes: &[PreparedSetup],
    frames: u32,
) -> Result<TierDraw> {
    let passes: Vec<PreparedSetup> = passes.iter().cloned().map(|p| p.at_tier(tier, profile)).collect();
    let passes = &passes[..];
    let reference = ReferenceImage::float_reference(scene, passes)?;
    let renderer = renderers.get(tier, kind)?;
    let start = Instant::now();
    let first = renderer.render_passes(scene, passes, 1)?;
    let first_frame_ms = start.elapsed().as_secs_f64() * 1e3;
    let steady = renderer.render_passes(scene, passes, frames)?;
    Ok(TierDraw {
        first_frame_ms,
        first,
        steady,
        reference,
    })
}

/// The ideal image of `scene` (at its bench size): the float reference of
/// the scene as written into an 8-bit target (X8R8G8B8 for a target
/// without alpha), with no card dither.
fn ideal_image(scene: &Scene, passes: &[PreparedSetup]) -> Result<ReferenceImage> {
    let mut ideal = scene.clone();
    if ideal.format.bits()[0] < 8 {
        ideal.format = if ideal.format.bits()[3] == 0 {
            TargetFormat::X8R8G8B8
        } else {
            TargetFormat::A8R8G8B8
        };
    }
    Ok(ReferenceImage::float_reference(&ideal, passes)?)
}

/// What `texstage bench` was asked to do.
pub(crate) struct BenchRequest<'a> {
    pub scenes: &'a [PathBuf],
    /// `None`: the scene as written.
    pub profiles: Vec<Option<Profile>>,
    pub tiers: Vec<TierKind>,
    pub shaders: Vec<ShaderKind>,
    pub size: Option<[u32; 2]>,
    pub frames: u32,
    pub yardstick: Option<&'a Path>,
    pub json: Option<&'a Path>,
    pub plot: Option<&'a Path>,
    pub heatmaps: Option<&'a Path>,
}

fn write_image(path: &Path, image: &texstage::sheet::SheetImage) -> Result<()> {
    // bench's outputs are its own results, rewritten on every run.
    Ok(write_png(
        path,
        image.width,
        image.height,
        &image.rgba8,
        PngChannels::Rgb,
        Replace::Allowed,
    )?)
}

/// glslang's one-time start-up and lavapipe's first JIT, on a throwaway
/// renderer (its pipelines are not the rows'), so the first row's cost is
/// a warm process's.
fn warm_up(device: &DeviceArgs, first_scene: &Path) -> Result<()> {
    let mut scene = Scene::load(first_scene)?;
    scene.size = [8, 8];
    let passes = texstage::render::prepare_passes(&scene)?;
    device
        .renderer_with(Options::default())?
        .render_passes(&scene, &passes, 1)?;
    Ok(())
}

pub(crate) fn bench(request: &BenchRequest<'_>, device: &DeviceArgs) -> Result<()> {
    let first_tier = request.tiers.first().copied().unwrap_or_default();
    let mut renderers = TierRenderers::new(device, request.scenes.first().map(PathBuf::as_path));
    let info = renderers
        .get(first_tier, ShaderKind::Specialised)?
        .device_info()
        .clone();
    let sampling = (info.driver_name == "llvmpipe")
        .then(|| texstage_vk::software_sampling::software_sampling().to_string());
    say!("device: {} ({})", info.name, info.driver_info);
    if let Some(s) = &sampling {
        say!("texture sampling: {s}");
    }
    if let Some(first) = request.scenes.first() {
        warm_up(device, first)?;
    }
    let reference_profile = texstage_model::profile::find("reference")?;
    let axes: Vec<(TierKind, ShaderKind)> = request
        .tiers
        .iter()
        .flat_map(|&t| request.shaders.iter().map(move |&k| (t, k)))
        .collect();
    let total = request.scenes.len() * request.profiles.len() * axes.len();
    let bar = texstage::sheet::progress(total as u64);
    let mut rows = Vec::with_capacity(total);
    for path in request.scenes {
        let mut scene = Scene::load(path)?;
        if let Some(size) = request.size {
            scene.size = size;
        }
        // Each technique is prepared once for every profile and the ideal.
        let mut techniques = texstage::card::Techniques::new(&scene);
        let ideal = ideal_image(&scene, techniques.own_passes()?)?;
        let stem = path
            .file_stem()
            .and_then(|s| s.to_str())
            .unwrap_or("scene")
            .to_string();
        let mut yardstick: Option<Option<(String, f64)>> = None;
        for profile in &request.profiles {
            let name = profile.as_ref().map(|p| p.name.clone());
            let drawn = match profile {
                None => techniques
                    .own_passes()
                    .map(|passes| ("as written".to_string(), scene.clone(), passes.to_vec()))
                    .map_err(anyhow::Error::from),
                Some(p) => match techniques.plan_at(p, TierKind::Fast) {
                    Ok(draw) => Ok((draw.technique.clone(), draw.scene, draw.passes)),
                    Err(ref e @ texstage::card::CardError::Refused { ref refused, .. }) => {
                        let short = refused
                            .iter()
                            .map(|(technique, r)| format!("{technique}: {} ({})", r.error.name(), r.missing))
                            .collect::<Vec<_>>()
                            .join("; ");
                        for (tier, kind) in &axes {
                            rows.push(BenchRow {
                                scene: path.clone(),
                                profile: name.clone(),
                                tier: tier.name(),
                                shaders: kind.name(),
                                outcome: Err(RefusedRow {
                                    short: short.clone(),
                                    full: e.to_string(),
                                }),
                            });
                            bar.inc(1);
                        }
                        continue;
                    }
                    Err(e) => Err(e.into()),
                },
            };
            let (technique, drawn_scene, passes) = drawn?;
            for &(tier, kind) in &axes {
                bar.set_message(format!(
                    "{} on {}, {}, {}",
                    path.display(),
                    name.as_deref().unwrap_or("as written"),
                    tier.name(),
                    kind.name()
                ));
                // The card's combiners; as written, the reference profile's (float).
                let card = profile.as_ref().unwrap_or(&reference_profile);
                // What the exact tier refuses is a refused row of its own.
                if tier == TierKind::Exact {
                    if let Err(r) = texstage::exact::check_passes(&path.display().to_string(), &passes) {
                        rows.push(BenchRow {
                            scene: path.clone(),
                            profile: name.clone(),
                            tier: tier.name(),
                            shaders: kind.name(),
                            outcome: Err(RefusedRow {
                                short: format!("exact tier: {}", r.state),
                                full: r.to_string(),
                            }),
                        });
                        bar.inc(1);
                        continue;
                    }
                }
                let d = draw_at_tier(
                    &mut renderers,
                    (tier, kind),
                    card,
                    &drawn_scene,
                    &passes,
                    request.frames,
                )?;
                let vs_reference = ImageError::of(&d.reference, &d.steady.rgba8);
                let vs_ideal = ImageError::of(&ideal, &d.steady.rgba8);
                let ms = median(&mut d.steady.frame_ms.clone());
                let size = drawn_scene.size;
                if yardstick.is_none() {
                    yardstick = Some(match request.yardstick {
                        Some(bin)
                            if ["const", "tex1", "dot3", "emboss", "emboss3"].contains(&stem.as_str()) =>
                        {
                            Some((format!("vkceil -m {stem}"), run_yardstick(bin, &stem, size)?))
                        }
                        _ => None,
                    });
                }
                // The specialised kind keeps the names it had before there were two.
                let kind_suffix = match kind {
                    ShaderKind::Specialised => String::new(),
                    other => format!("-{}", other.name()),
                };
                let row_name = format!(
                    "{stem}-{}-{}{kind_suffix}",
                    name.as_deref().unwrap_or("as_written"),
                    tier.name()
                );
                if let Some(dir) = request.heatmaps {
                    write_image(
                        &dir.join(format!("{row_name}-vs-reference.png")),
                        &vs_reference.difference().heat_map(),
                    )?;
                    write_image(
                        &dir.join(format!("{row_name}-vs-ideal.png")),
                        &vs_ideal.difference().heat_map(),
                    )?;
                }
                rows.push(BenchRow {
                    scene: path.clone(),
                    profile: name.clone(),
                    tier: tier.name(),
                    shaders: kind.name(),
                    outcome: Ok(Measured {
                        technique: technique.clone(),
                        passes: passes.len(),
                        size,
                        first_frame_ms: d.first_frame_ms,
                        fresh_key: d.first.compile_ms > 0.0 || d.first.pipeline_ms > 0.0,
                        compile_ms: d.first.compile_ms,
                        pipeline_ms: d.first.pipeline_ms,
                        ms_per_frame: ms,
                        mpix_per_s: f64::from(size[0]) * f64::from(size[1]) / (ms * 1e3),
                        vs_reference: ErrorSummary::from(&vs_reference),
                        vs_ideal: ErrorSummary::from(&vs_ideal),
                        yardstick: yardstick.clone().flatten(),
                    }),
                });
                bar.inc(1);
            }
        }
    }
    bar.finish_and_clear();
    // The kind is a column once the run measures more than the default kind.
    let with_shaders = request.shaders != [ShaderKind::Specialised];
    for line in bench_report::table(&rows, request.frames, request.yardstick.is_some(), with_shaders) {
        say!("{line}");
    }
    say!("ideal: {}", bench_report::IDEAL_NOTE);
    if let Some(path) = request.json {
        let run = RunInfo {
            device: &info.name,
            driver: &info.driver_info,
            sampling: sampling.as_deref(),
            frames: request.frames,
        };
        std::fs::write(path, bench_report::json(&run, &rows))
            .with_context(|| format!("{}: cannot write JSON", path.display()))?;
    }
    if let Some(path) = request.plot {
        let title = format!("texstage bench: cost against error ({})", info.name);
        let image = texstage::sheet::plot::draw(&bench_report::plot(&rows, request.frames, title));
        write_image(path, &image)?;
    }
    Ok(())
}

/// The flags whose value names an output file: the child of
/// [`bench_fast_sampling_child`] leaves them out, so it does not overwrite
/// what the parent wrote.
const OUTPUT_FLAGS: [&str; 3] = ["--json", "--plot", "--heatmaps"];

/// `args` without `--both-sampling-paths` and the output flags with their values.
fn child_args(args: impl IntoIterator<Item = String>) -> Vec<String> {
    let mut out = Vec::new();
    let mut skip_value = false;
    for a in args {
        if std::mem::take(&mut skip_value) {
            continue;
        }
        if a == "--both-sampling-paths" || OUTPUT_FLAGS.iter().any(|f| a.starts_with(&format!("{f}="))) {
            continue;
        }
        if OUTPUT_FLAGS.contains(&a.as_str()) {
            skip_value = true;
            continue;
        }
        out.push(a);
    }
    out
}

/// Re-runs this `bench` command line in a child process with llvmpipe's
/// 8-bit AoS sampling shortcut allowed (`GALLIVM_PERF` removed,
/// `TEXSTAGE_LAVAPIPE_FAST_SAMPLING=1`); its table follows ours.
pub(crate) fn bench_fast_sampling_child() -> Result<()> {
    use texstage_vk::software_sampling::{GALLIVM_PERF, KEEP_FAST_ENV};
    let exe = std::env::current_exe().context("cannot find the texstage binary to re-run")?;
    let args = child_args(std::env::args().skip(1));
    say!("");
    let out = std::process::Command::new(exe)
        .args(&args)
        .env_remove(GALLIVM_PERF)
        .env(KEEP_FAST_ENV, "1")
        .output()
        .context("cannot run the fast-sampling bench child")?;
    say!("{}", String::from_utf8_lossy(&out.stdout).trim_end());
    if !out.status.success() {
        anyhow::bail!(
            "the fast-sampling bench child failed: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tiers_parse_by_name_and_unknown_ones_list_the_tiers() {
        assert_eq!(parse_tiers("fast").unwrap(), vec![TierKind::Fast]);
        assert_eq!(parse_tiers("all").unwrap(), TIERS.to_vec());
        assert_eq!(parse_tiers(" fast , fast").unwrap(), vec![TierKind::Fast]);
        assert_eq!(
            parse_tiers("fast,exact").unwrap(),
            vec![TierKind::Fast, TierKind::Exact]
        );
        let e = parse_tiers("fast,ideal").unwrap_err().to_string();
        assert!(
            e.contains("unknown tier \"ideal\"") && e.contains("the tiers are fast, quantized, exact"),
            "{e}"
        );
    }

    #[test]
    fn the_child_drops_output_flags_and_their_values() {
        let args = [
            "a.toml",
            "--json",
            "j.json",
            "--plot=p.png",
            "--both-sampling-paths",
            "--heatmaps",
            "h",
            "--frames",
            "3",
        ];
        assert_eq!(
            child_args(args.map(String::from)),
            ["a.toml", "--frames", "3"].map(String::from).to_vec()
        );
    }

    #[test]
    fn profiles_parse_none_names_and_all() {
        let p = parse_profiles("none,geforce256").unwrap();
        assert!(p[0].is_none());
        assert_eq!(p[1].as_ref().map(|p| p.name.as_str()), Some("geforce256"));
        assert_eq!(
            parse_profiles("all").unwrap().len(),
            texstage_model::profile::builtin().len()
        );
        assert!(parse_profiles("nope").is_err());
    }
}
