//! The `texstage` command line.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Result;
use clap::{Parser, Subcommand};
use texstage::Renderer;
use texstage_vk::{ContextDesc, ValidationMode};

/// `println!` that returns an error instead of panicking when stdout is
/// closed (e.g. `texstage explain x | head`).
macro_rules! say {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        writeln!(std::io::stdout(), $($arg)*)?;
    }};
}

mod cmd;

/// Direct3D 7–9 texture stages, compiled to SPIR-V and drawn through Vulkan.
#[derive(Parser)]
#[command(name = "texstage", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(clap::Args)]
struct DeviceArgs {
    /// Vulkan device index (see `texstage info`); default: a GPU if present, else lavapipe.
    #[arg(long)]
    device: Option<usize>,
    /// Vulkan validation layers: off, if-present, required (default: required in debug builds, off in release).
    #[arg(long, value_parser = ["off", "if-present", "required"])]
    validation: Option<String>,
    /// Keep compiled SPIR-V and the Vulkan pipeline cache in DIR across runs
    /// (also TEXSTAGE_CACHE_DIR). Corrupt or stale entries are reported and rebuilt.
    #[arg(long, value_name = "DIR", env = "TEXSTAGE_CACHE_DIR")]
    cache_dir: Option<PathBuf>,
}

impl DeviceArgs {
    fn renderer(&self) -> Result<Renderer> {
        let disk = match &self.cache_dir {
            Some(dir) => Some(texstage::cache::DiskCache::open(dir)?),
            None => None,
        };
        Ok(Renderer::with_disk_cache(&self.desc(), Default::default(), disk)?)
    }

    fn desc(&self) -> ContextDesc {
        let validation = match self.validation.as_deref() {
            Some("off") => ValidationMode::Off,
            Some("if-present") => ValidationMode::IfPresent,
            Some("required") => ValidationMode::Required,
            _ if cfg!(debug_assertions) => ValidationMode::IfPresent,
            _ => ValidationMode::Off,
        };
        ContextDesc {
            device_index: self.device,
            validation,
            ..ContextDesc::default()
        }
    }
}

#[derive(Subcommand)]
enum Command {
    /// Render a scene file to a PNG.
    Render {
        /// The scene file (.toml).
        scene: PathBuf,
        /// Output PNG; refuses to replace an existing file unless --force.
        #[arg(short, long)]
        output: PathBuf,
        /// Render-target size WxH, overriding the scene's.
        #[arg(long, value_parser = parse_size)]
        size: Option<[u32; 2]>,
        /// Replace the output file if it exists.
        #[arg(long)]
        force: bool,
        /// Keep the framebuffer's alpha in the PNG. By default the PNG holds
        /// what the screen showed (RGB): a monitor never showed alpha.
        #[arg(long)]
        alpha: bool,
        /// Draw the frame N times and report the median ms/frame (the first
        /// frame, which includes lavapipe's shader JIT, is reported apart).
        #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=10000))]
        frames: u32,
        #[command(flatten)]
        device: DeviceArgs,
    },
    /// Print the Vulkan devices, drivers, API versions and the limits that matter.
    Info {
        #[command(flatten)]
        device: DeviceArgs,
    },
    /// Trace one pixel: each stage's inputs, arguments, op and result on the CPU reference, next to the GPU's pixel.
    Trace {
        /// The scene file (.toml).
        scene: PathBuf,
        /// The pixel, X,Y from the top left.
        #[arg(long, value_parser = parse_pixel)]
        pixel: [u32; 2],
        /// Feed the reference texstage's CPU rasteriser instead of the GPU's
        /// captured interpolants (the default).
        #[arg(long)]
        cpu_interpolants: bool,
        #[command(flatten)]
        device: DeviceArgs,
    },
    /// Measure the canonical key over a set of scenes: distinct pipelines against
    /// one shader per setup as written, glslang time and shader size per tier.
    Keys {
        /// Scene files (.toml).
        #[arg(required = true)]
        scenes: Vec<PathBuf>,
    },
    /// Measure cost (compile ms, ms/frame) against error (vs the CPU reference) per
    /// scene, optionally beside a yardstick (`vkceil`) run in the same process tree.
    Bench {
        /// Scene files (.toml).
        #[arg(required = true)]
        scenes: Vec<PathBuf>,
        /// Timed frames per scene (after the first, which includes the shader JIT).
        #[arg(long, default_value_t = 100, value_parser = clap::value_parser!(u32).range(2..=100000))]
        frames: u32,
        /// A built `vkceil` yardstick binary: scenes named like one of its modes
        /// (const, tex1, dot3, emboss, emboss3) are run beside it at the same size.
        #[arg(long, value_name = "PATH")]
        yardstick: Option<PathBuf>,
        /// On llvmpipe, also run the scenes in a child process with its 8-bit
        /// AoS sampling shortcut allowed, and print both tables: what the
        /// float sampling path texstage asks for costs.
        #[arg(long)]
        both_sampling_paths: bool,
        #[command(flatten)]
        device: DeviceArgs,
    },
    /// Print the canonical shader key and generated GLSL of a scene or setup.
    Explain {
        /// A scene (.toml) or stage-setup (.tss) file.
        file: PathBuf,
        /// Precision tier.
        #[arg(long, default_value = "fast", value_parser = ["fast"])]
        tier: String,
        /// Also print the SPIR-V disassembly (needs `spirv-dis` from spirv-tools).
        #[arg(long)]
        spirv: bool,
    },
}

fn parse_pixel(s: &str) -> Result<[u32; 2], String> {
    let (x, y) = s
        .split_once(',')
        .ok_or_else(|| format!("pixel {s:?} must be X,Y, e.g. 128,64"))?;
    let parse = |v: &str| {
        v.trim()
            .parse::<u32>()
            .map_err(|_| format!("pixel {s:?} must be X,Y with whole numbers"))
    };
    Ok([parse(x)?, parse(y)?])
}

fn parse_size(s: &str) -> Result<[u32; 2], String> {
    let (w, h) = s
        .split_once(['x', 'X'])
        .ok_or_else(|| format!("size {s:?} must be WxH, e.g. 512x512"))?;
    let parse = |v: &str| {
        v.trim()
            .parse::<u32>()
            .map_err(|_| format!("size {s:?} must be WxH with whole numbers"))
    };
    Ok([parse(w)?, parse(h)?])
}

fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Render {
            scene,
            output,
            size,
            force,
            alpha,
            frames,
            device,
        } => {
            let channels = if alpha {
                texstage::textures::PngChannels::Rgba
            } else {
                texstage::textures::PngChannels::Rgb
            };
            cmd::render::render(&scene, &output, size, force, frames, channels, &device)
        }
        Command::Info { device } => cmd::info::info(&device),
        Command::Keys { scenes } => cmd::keys::keys(&scenes),
        Command::Bench {
            scenes,
            frames,
            yardstick,
            both_sampling_paths,
            device,
        } => {
            cmd::bench::bench(&scenes, frames, yardstick.as_deref(), &device)?;
            if both_sampling_paths {
                cmd::bench::bench_fast_sampling_child()?;
            }
            Ok(())
        }
        Command::Trace {
            scene,
            pixel,
            cpu_interpolants,
            device,
        } => cmd::trace::trace(&scene, pixel, cpu_interpolants, &device),
        Command::Explain { file, tier: _, spirv } => cmd::explain::explain(&file, spirv),
    }
}

/// The reader of stdout went away (`texstage explain x | head`): not an error.
fn is_broken_pipe(e: &anyhow::Error) -> bool {
    e.downcast_ref::<std::io::Error>()
        .is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
}

fn main() -> ExitCode {
    // llvmpipe's float sampling path, asked for before any thread or Vulkan
    // loader exists (texstage_vk::software_sampling says why and when not).
    if let Some((name, value)) = texstage_vk::software_sampling::exact_sampling_env() {
        std::env::set_var(name, value);
    }
    match run(Cli::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) if is_broken_pipe(&e) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("texstage: {e}");
            for cause in e.chain().skip(1) {
                eprintln!("  caused by: {cause}");
            }
            ExitCode::FAILURE
        }
    }
}
