//! `texstage bench`: cost (compile ms, ms/frame) against error (vs the CPU reference), beside a yardstick.

use std::path::{Path, PathBuf};

use anyhow::{Context as _, Result};
use texstage_model::scene::Scene;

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

pub(crate) fn bench(
    scenes: &[PathBuf],
    frames: u32,
    yardstick: Option<&Path>,
    profile: Option<&texstage_model::profile::Profile>,
    device: &DeviceArgs,
) -> Result<()> {
    let mut renderer = device.renderer()?;
    say!(
        "device: {} ({})",
        renderer.device_info().name,
        renderer.device_info().driver_info
    );
    if renderer.device_info().driver_name == "llvmpipe" {
        say!(
            "texture sampling: {}",
            texstage_vk::software_sampling::software_sampling()
        );
    }
    say!("| scene | size | tier | glslang ms | pipeline ms | first frame ms | ms/frame (median of {frames}) | Mpix/s | max err /255 | mean err /255 | > 1/255 | yardstick ms/frame | yardstick / texstage |");
    say!("|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    for path in scenes {
        let (scene, passes, card_lines) = crate::cmd::prepare_on(Scene::load(path)?, profile)?;
        for line in &card_lines {
            eprintln!("{line}");
        }
        let out = renderer.render_passes(&scene, &passes, frames + 1)?;
        let first = out.frame_ms.first().copied().unwrap_or(0.0);
        let ms = median(&mut out.frame_ms[1..].to_vec());
        let mpix = f64::from(scene.size[0]) * f64::from(scene.size[1]) / (ms * 1e3);
        let e = texstage::accuracy::compare_passes_with_reference(&scene, &passes, &out.rgba8)?;
        let stem = path.file_stem().and_then(|s| s.to_str()).unwrap_or_default();
        let (yard, ratio) = match yardstick {
            Some(bin) if ["const", "tex1", "dot3", "emboss", "emboss3"].contains(&stem) => {
                let y = run_yardstick(bin, stem, scene.size)?;
                (
                    format!("{y:.2} (vkceil -m {stem})"),
                    format!("{:.0} %", 100.0 * y / ms),
                )
            }
            _ => ("-".to_string(), "-".to_string()),
        };
        say!(
            "| {} | {}x{} | {} | {:.1} | {:.2} | {first:.1} | {ms:.2} | {mpix:.0} | {:.2} | {:.3} | {:.2} % | {yard} | {ratio} |",
            path.display(),
            scene.size[0],
            scene.size[1],
            out.key.tier.name(),
            out.compile_ms,
            out.pipeline_ms,
            e.max,
            e.mean,
            100.0 * e.share_over_one()
        );
    }
    Ok(())
}

/// Re-runs this `bench` command line in a child process with llvmpipe's
/// 8-bit AoS sampling shortcut allowed (`GALLIVM_PERF` removed,
/// `TEXSTAGE_LAVAPIPE_FAST_SAMPLING=1`); its table follows ours.
pub(crate) fn bench_fast_sampling_child() -> Result<()> {
    use texstage_vk::software_sampling::{GALLIVM_PERF, KEEP_FAST_ENV};
    let exe = std::env::current_exe().context("cannot find the texstage binary to re-run")?;
    let args: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| a != "--both-sampling-paths")
        .collect();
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
