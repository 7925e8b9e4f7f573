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
    /// Vulkan validation layers: off, if-present, required (default: if-present in debug builds, off in
    /// release; if-present says so on stderr when the layer is missing).
    #[arg(long, value_parser = ["off", "if-present", "required"])]
    validation: Option<String>,
    /// Keep compiled SPIR-V and the Vulkan pipeline cache in DIR across runs
    /// (also TEXSTAGE_CACHE_DIR). Corrupt or stale entries are reported and rebuilt.
    #[arg(long, value_name = "DIR", env = "TEXSTAGE_CACHE_DIR")]
    cache_dir: Option<PathBuf>,
    /// Cap the device memory texstage holds at once, in MiB (also
    /// TEXSTAGE_MAX_DEVICE_MEMORY); past it a draw fails with an
    /// out-of-memory error and releases what it took. Default: the driver's limits.
    #[arg(long, value_name = "MIB", env = "TEXSTAGE_MAX_DEVICE_MEMORY",
          value_parser = clap::value_parser!(u64).range(1..=1 << 20))]
    max_device_memory: Option<u64>,
}

impl DeviceArgs {
    fn renderer(&self) -> Result<Renderer> {
        self.renderer_with(Default::default())
    }

    /// [`DeviceArgs::renderer`] generating shaders with `options` (a tier).
    fn renderer_with(&self, options: texstage_shadergen::Options) -> Result<Renderer> {
        self.renderer_from(self.desc(), options)
    }

    /// [`DeviceArgs::renderer`] whose context can also present to windows
    /// of `presentation`'s window system (`texstage view`).
    fn renderer_presenting(&self, presentation: texstage_vk::Presentation) -> Result<Renderer> {
        let desc = ContextDesc {
            presentation: Some(presentation),
            ..self.desc()
        };
        self.renderer_from(desc, Default::default())
    }

    fn renderer_from(&self, desc: ContextDesc, options: texstage_shadergen::Options) -> Result<Renderer> {
        let disk = match &self.cache_dir {
            Some(dir) => Some(texstage::cache::DiskCache::open(dir)?),
            None => None,
        };
        let renderer = Renderer::with_disk_cache(&desc, options, disk)?;
        if desc.validation == ValidationMode::IfPresent && !renderer.validation_enabled() {
            // Not silent: a run meant to be checked should know it was not.
            eprintln!(
                "warning: VK_LAYER_KHRONOS_validation is not available; running without validation \
                 (install vulkan-validationlayers, or pass --validation off to silence this)"
            );
        }
        Ok(renderer)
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
            memory_budget: self.max_device_memory.map(|mib| mib << 20),
            ..ContextDesc::default()
        }
    }
}

#[derive(clap::Args)]
struct ProfileArgs {
    /// Draw as this hardware profile would (`texstage profiles` lists them):
    /// its ValidateDevice answer, fallback techniques, passes, texture
    /// formats and limits, framebuffer.
    #[arg(long, value_name = "NAME")]
    profile: Option<String>,
    /// A hardware profile file of your own (the format of
    /// `crates/texstage-model/profiles/*.toml`, docs/profiles.md).
    #[arg(long, value_name = "PATH", conflicts_with = "profile")]
    profile_file: Option<PathBuf>,
}

impl ProfileArgs {
    fn load(&self) -> Result<Option<texstage_model::profile::Profile>> {
        Ok(match (&self.profile, &self.profile_file) {
            (Some(name), _) => Some(texstage_model::profile::find(name)?),
            (None, Some(path)) => Some(texstage_model::profile::Profile::load(path)?),
            (None, None) => None,
        })
    }
}

#[derive(clap::Args)]
struct TierArgs {
    /// Precision tier (docs/tiers.md): `fast` (float), `quantized` (every
    /// stage rounded to the card's combiner precision and clamped to its
    /// range; without --profile, the `reference` profile's float
    /// precision), or `exact` (the card's integer arithmetic, texture
    /// filtering and framebuffer blending, bit for bit the CPU reference's;
    /// without --profile, an 8-bit [0, 1] card).
    #[arg(long, default_value = "fast", value_parser = ["fast", "quantized", "exact"])]
    tier: String,
}

impl TierArgs {
    fn kind(&self) -> texstage_shadergen::TierKind {
        texstage_shadergen::TierKind::from_name(&self.tier)
            .unwrap_or_else(|| unreachable!("clap admits only tier names"))
    }
}

#[derive(clap::Args)]
struct ShaderArgs {
    /// Shader kind (docs/shaders.md): `specialised` (one shader per
    /// canonical key, compiled on first use) or `uber` (one ubershader per
    /// tier reading the stage state from a uniform block: a new setup
    /// compiles nothing, every stage's textures are bound).
    #[arg(long, default_value = "specialised", value_parser = ["specialised", "uber"])]
    shaders: String,
}

impl ShaderArgs {
    fn kind(&self) -> texstage_shadergen::ShaderKind {
        texstage_shadergen::ShaderKind::from_name(&self.shaders)
            .unwrap_or_else(|| unreachable!("clap admits only shader kinds"))
    }
}

/// `--profiles A,B,C` or `all`.
fn parse_profile_list(s: &str) -> Result<Vec<texstage_model::profile::Profile>> {
    if s.trim().eq_ignore_ascii_case("all") {
        return Ok(texstage_model::profile::builtin());
    }
    s.split(',')
        .map(|n| Ok(texstage_model::profile::find(n.trim())?))
        .collect()
}

#[derive(Subcommand)]
enum ProfilesCommand {
    /// Print one profile, every field with its source or why it is assumed.
    Show {
        /// The profile's name.
        name: String,
    },
    /// Print the fields where two profiles differ.
    Diff {
        /// The first profile.
        a: String,
        /// The second profile.
        b: String,
    },
}

#[derive(Subcommand)]
enum Command {
    /// List the hardware profiles (virtual period cards) as a table.
    Profiles {
        #[command(subcommand)]
        command: Option<ProfilesCommand>,
    },
    /// Answer as IDirect3DDevice7/9::ValidateDevice would for a scene's setup on a
    /// profile: D3D_OK with the passes, or the Direct3D error naming stage, state,
    /// missing cap and what would work. Exits 0 only when it validates.
    Validate {
        /// The scene file (.toml).
        scene: PathBuf,
        #[command(flatten)]
        profile: ProfileArgs,
        /// Every built-in profile, as a matrix (exits 0 only when all validate).
        #[arg(long, conflicts_with_all = ["profile", "profile_file"])]
        all_profiles: bool,
        /// JSON for tools.
        #[arg(long)]
        json: bool,
    },
    /// Render scenes on several profiles into a labelled contact sheet with
    /// difference heat maps against the first profile.
    Compare {
        /// Scene files (.toml); with more than one, -o and --html are directories.
        #[arg(required = true)]
        scenes: Vec<PathBuf>,
        /// Profiles, comma-separated, or `all` (the first is the one the others are compared with).
        #[arg(long, default_value = "all")]
        profiles: String,
        /// The contact sheet PNG (a directory for several scenes).
        #[arg(short, long)]
        output: PathBuf,
        /// Also write an HTML report (a directory for several scenes).
        #[arg(long, value_name = "PATH")]
        html: Option<PathBuf>,
        /// The size each card renders at, WxH (default 256x256).
        #[arg(long, value_parser = parse_size)]
        size: Option<[u32; 2]>,
        /// Replace existing output files.
        #[arg(long)]
        force: bool,
        #[command(flatten)]
        tier: TierArgs,
        #[command(flatten)]
        device: DeviceArgs,
    },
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
        /// The animation frame to draw (a `[light] orbit` turns the light,
        /// `[animation]` the object and the bump matrix, by their angle this
        /// many times).
        #[arg(long, default_value_t = 0)]
        frame: u32,
        /// Draw this many animation frames from --frame on, side by side
        /// left to right in one PNG (a frame strip).
        #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=64))]
        strip: u32,
        /// Also write the --strip frames as an animated PNG (APNG) at PATH.
        #[arg(long, value_name = "PATH")]
        apng: Option<PathBuf>,
        /// How long the APNG shows each frame, in milliseconds.
        #[arg(long, default_value_t = 100, value_parser = clap::value_parser!(u16).range(10..))]
        frame_delay_ms: u16,
        #[command(flatten)]
        tier: TierArgs,
        #[command(flatten)]
        shaders: ShaderArgs,
        #[command(flatten)]
        profile: ProfileArgs,
        #[command(flatten)]
        device: DeviceArgs,
    },
    /// Open a scene in a window: drawn as `render` draws it, re-read when
    /// its scene, setup or texture files change, with keys to switch card
    /// and tier, step the animation, show the difference from the
    /// reference profile, save a screenshot, and a click to trace a pixel
    /// (docs/viewer.md lists the keys and script commands).
    View {
        /// The scene file (.toml).
        scene: PathBuf,
        /// Render-target size WxH, overriding the scene's.
        #[arg(long, value_parser = parse_size)]
        size: Option<[u32; 2]>,
        #[command(flatten)]
        tier: TierArgs,
        #[command(flatten)]
        profile: ProfileArgs,
        /// Start at this animation frame.
        #[arg(long, default_value_t = 0)]
        frame: u32,
        /// Start with the animation paused.
        #[arg(long)]
        paused: bool,
        /// Also take commands from FILE (`-`: standard input), one a line:
        /// key NAME, profile NAME|none, tier T, frame K, click X Y,
        /// screenshot PATH, wait-reload, title, quit.
        #[arg(long, value_name = "FILE")]
        script: Option<PathBuf>,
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
        tier: TierArgs,
        #[command(flatten)]
        profile: ProfileArgs,
        #[command(flatten)]
        device: DeviceArgs,
    },
    /// Draw the numerical extremes (issue 13: divisions by zero, huge
    /// coordinates, degenerate cube directions, 16-bit framebuffers over
    /// passes, combiner chains past their range) at every tier on the
    /// profiles each concerns, and write the report with a plot per case.
    Sweep {
        /// The report (its plots go to extremes/ beside it); default
        /// docs/extremes.md, the whole sweep's report.
        #[arg(short, long)]
        output: Option<PathBuf>,
        /// Only these cases, by name (comma-separated; `--list` names them):
        /// a partial report, so -o is required.
        #[arg(long, value_delimiter = ',')]
        only: Vec<String>,
        /// List the cases (name and title) and exit.
        #[arg(long)]
        list: bool,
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
    /// Render checks: every entry of a manifest (scene × profile × tier ×
    /// shader kind × size) compared with its golden image by its tier's
    /// metric (exact: bit-identical; quantized: a per-channel threshold;
    /// fast: FLIP), in one process. Non-zero exit when any fails.
    Check {
        /// The manifest.
        #[arg(default_value = "ci/checks.toml")]
        manifest: PathBuf,
        /// The golden folder (default: golden/ beside the manifest).
        #[arg(long, value_name = "DIR")]
        golden: Option<PathBuf>,
        /// Where failure images (actual, golden, difference) and report.html go.
        #[arg(short, long, default_value = "out/check")]
        output: PathBuf,
        /// Write or replace the goldens of the entries that differ (only those
        /// whose name contains FILTER, when given), listing each with its
        /// metric before and after.
        #[arg(long, value_name = "FILTER", num_args = 0..=1, default_missing_value = "")]
        bless: Option<String>,
        /// Also write JUnit XML.
        #[arg(long, value_name = "PATH")]
        junit: Option<PathBuf>,
        /// Also write the results as JSON.
        #[arg(long, value_name = "PATH")]
        json: Option<PathBuf>,
        /// Run shard I of N (1-based), for a CI matrix.
        #[arg(long, value_name = "I/N", value_parser = cmd::check::parse_shard)]
        shard: Option<(usize, usize)>,
        #[command(flatten)]
        device: DeviceArgs,
    },
    /// Measure cost (a new setup's first frame, ms/frame, Mpix/s) against error (vs the
    /// CPU reference at the same tier and vs the ideal) per scene × profile × tier × shader kind, as a
    /// table, JSON, a plot and heat maps, optionally beside a yardstick (`vkceil`).
    Bench {
        /// Scene files (.toml).
        #[arg(required = true)]
        scenes: Vec<PathBuf>,
        /// Timed frames per row (after the first, which includes the shader JIT).
        #[arg(long, default_value_t = 100, value_parser = clap::value_parser!(u32).range(2..=100000))]
        frames: u32,
        /// Profiles, comma-separated (`none`: the scene as written), or `all`;
        /// default: the scene as written (or --profile).
        #[arg(long, conflicts_with_all = ["profile", "profile_file"])]
        profiles: Option<String>,
        /// Precision tiers, comma-separated, or `all`.
        #[arg(long, default_value = "fast")]
        tiers: String,
        /// Shader kinds, comma-separated (`specialised`, `uber`), or `all`
        /// (docs/shaders.md): each row's new setup to first frame is then
        /// the kind's (uber: a warm ubershader, compiling nothing).
        #[arg(long, default_value = "specialised")]
        shaders: String,
        /// Render-target size WxH, overriding each scene's.
        #[arg(long, value_parser = parse_size)]
        size: Option<[u32; 2]>,
        /// Also write the rows as JSON (one object per row) to PATH.
        #[arg(long, value_name = "PATH")]
        json: Option<PathBuf>,
        /// Also draw ms/frame against mean error vs the ideal as a PNG plot.
        #[arg(long, value_name = "PATH")]
        plot: Option<PathBuf>,
        /// Also write two error heat maps per row (vs reference, vs ideal) into DIR.
        #[arg(long, value_name = "DIR")]
        heatmaps: Option<PathBuf>,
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
        profile: ProfileArgs,
        #[command(flatten)]
        device: DeviceArgs,
    },
    /// Print the numbers behind the lecture's claims, computed from the CPU
    /// reference and the geometry: the light vector in the diffuse colour
    /// against a normalisation cube map (length and angle error per pixel on
    /// the shipped meshes), the cube's worst angle error by face size, and
    /// emboss ADD in two passes against ADDSIGNED in one.
    Numbers {
        /// The folder holding the shipped scenes.
        #[arg(long, default_value = "scenes")]
        scenes: PathBuf,
        /// Render-target size WxH for the per-pixel measurements, overriding each scene's.
        #[arg(long, value_parser = parse_size)]
        size: Option<[u32; 2]>,
    },
    /// Draw the lecture's contrast sheets: each pair of shipped scenes side by
    /// side with the light marker, the heat map of their difference and the
    /// contrast's own measurement, into OUT/NAME.png.
    Sheet {
        /// The folder holding the shipped scenes.
        #[arg(long, default_value = "scenes")]
        scenes: PathBuf,
        /// The folder the sheets go in.
        #[arg(short, long)]
        output: PathBuf,
        /// The size each picture is drawn at, WxH.
        #[arg(long, value_parser = parse_size, default_value = "256x256")]
        size: [u32; 2],
        /// Only the sheets whose name contains this.
        #[arg(long, value_name = "FILTER")]
        only: Option<String>,
        /// Replace existing sheets.
        #[arg(long)]
        force: bool,
        #[command(flatten)]
        device: DeviceArgs,
    },
    /// Print the canonical shader key and generated GLSL of a scene or setup.
    Explain {
        /// A scene (.toml) or stage-setup (.tss) file.
        file: PathBuf,
        #[command(flatten)]
        tier: TierArgs,
        /// Also print the SPIR-V disassembly (needs `spirv-dis` from spirv-tools).
        #[arg(long)]
        spirv: bool,
        #[command(flatten)]
        profile: ProfileArgs,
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
            frame,
            strip,
            apng,
            frame_delay_ms,
            tier,
            shaders,
            profile,
            device,
        } => {
            let channels = if alpha {
                texstage::textures::PngChannels::Rgba
            } else {
                texstage::textures::PngChannels::Rgb
            };
            let profile = profile.load()?;
            let request = cmd::render::RenderRequest {
                output: &output,
                size,
                force,
                frames,
                animation: frame..frame.saturating_add(strip),
                channels,
                profile: profile.as_ref(),
                tier: tier.kind(),
                shaders: shaders.kind(),
                apng: apng.as_deref(),
                frame_delay_ms,
            };
            cmd::render::render(&scene, &request, &device)
        }
        Command::Profiles { command } => match command {
            None => cmd::profiles::list(),
            Some(ProfilesCommand::Show { name }) => {
                cmd::profiles::show(&texstage_model::profile::find(&name)?)
            }
            Some(ProfilesCommand::Diff { a, b }) => cmd::profiles::diff(
                &texstage_model::profile::find(&a)?,
                &texstage_model::profile::find(&b)?,
            ),
        },
        Command::Validate {
            scene,
            profile,
            all_profiles,
            json,
        } => {
            let profiles = if all_profiles {
                texstage_model::profile::builtin()
            } else {
                match profile.load()? {
                    Some(p) => vec![p],
                    None => {
                        anyhow::bail!("validate needs --profile NAME, --profile-file PATH or --all-profiles")
                    }
                }
            };
            cmd::validate::validate(&scene, &profiles, json)
        }
        Command::Compare {
            scenes,
            profiles,
            output,
            html,
            size,
            force,
            tier,
            device,
        } => {
            let profiles = parse_profile_list(&profiles)?;
            cmd::compare::compare(
                &scenes,
                &profiles,
                &output,
                html.as_deref(),
                size,
                force,
                tier.kind(),
                &device,
            )
        }
        Command::View {
            scene,
            size,
            tier,
            profile,
            frame,
            paused,
            script,
            device,
        } => cmd::view::view(
            cmd::view::ViewRequest {
                scene: &scene,
                size,
                profile: profile.load()?,
                tier: tier.kind(),
                frame,
                paused,
                script: script.as_deref(),
            },
            &device,
        ),
        Command::Numbers { scenes, size } => cmd::numbers::numbers(&scenes, size),
        Command::Sheet {
            scenes,
            output,
            size,
            only,
            force,
            device,
        } => cmd::sheet::sheet(
            &cmd::sheet::SheetRequest {
                scenes: &scenes,
                output: &output,
                size,
                force,
                only: only.as_deref(),
            },
            &device,
        ),
        Command::Info { device } => cmd::info::info(&device),
        Command::Keys { scenes } => cmd::keys::keys(&scenes),
        Command::Sweep {
            output,
            only,
            list,
            device,
        } => cmd::sweep::sweep(output.as_deref(), &only, list, &device),
        Command::Check {
            manifest,
            golden,
            output,
            bless,
            junit,
            json,
            shard,
            device,
        } => cmd::check::check(
            &cmd::check::CheckRequest {
                manifest: &manifest,
                golden: golden.as_deref(),
                output: &output,
                bless: bless.as_deref(),
                junit: junit.as_deref(),
                json: json.as_deref(),
                shard,
            },
            &device,
        ),
        Command::Bench {
            scenes,
            frames,
            profiles,
            tiers,
            shaders,
            size,
            json,
            plot,
            heatmaps,
            yardstick,
            both_sampling_paths,
            profile,
            device,
        } => {
            let profiles = match profiles {
                Some(list) => cmd::bench::parse_profiles(&list)?,
                None => vec![profile.load()?],
            };
            let request = cmd::bench::BenchRequest {
                scenes: &scenes,
                profiles,
                tiers: cmd::bench::parse_tiers(&tiers)?,
                shaders: cmd::bench_shaders::parse_shader_kinds(&shaders)?,
                size,
                frames,
                yardstick: yardstick.as_deref(),
                json: json.as_deref(),
                plot: plot.as_deref(),
                heatmaps: heatmaps.as_deref(),
            };
            cmd::bench::bench(&request, &device)?;
            if both_sampling_paths {
                cmd::bench::bench_fast_sampling_child()?;
            }
            Ok(())
        }
        Command::Trace {
            scene,
            pixel,
            cpu_interpolants,
            tier,
            profile,
            device,
        } => cmd::trace::trace(
            &scene,
            pixel,
            cpu_interpolants,
            profile.load()?.as_ref(),
            tier.kind(),
            &device,
        ),
        Command::Explain {
            file,
            tier,
            spirv,
            profile,
        } => cmd::explain::explain(&file, spirv, profile.load()?.as_ref(), tier.kind()),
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
            // A cause whose text the message above already shows (most of
            // texstage's errors print their source) is not repeated.
            let mut shown = e.to_string();
            for cause in e.chain().skip(1) {
                let text = cause.to_string();
                if !shown.contains(&text) {
                    eprintln!("  caused by: {text}");
                    shown.push_str(&text);
                }
            }
            ExitCode::FAILURE
        }
    }
}
