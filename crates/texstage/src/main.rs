//! The `texstage` command line.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{bail, Context as _, Result};
use clap::{Parser, Subcommand};
use texstage::textures::write_png;
use texstage::Renderer;
use texstage_model::scene::Scene;
use texstage_vk::{ContextDesc, ValidationMode};

/// `println!` that returns an error instead of panicking when stdout is
/// closed (e.g. `texstage explain x | head`).
macro_rules! say {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        writeln!(std::io::stdout(), $($arg)*)?;
    }};
}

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

fn trace(scene_path: &Path, pixel: [u32; 2], device: &DeviceArgs) -> Result<()> {
    use texstage_model::MAX_STAGES;
    let scene = Scene::load(scene_path)?;
    let [x, y] = pixel;
    if x >= scene.size[0] || y >= scene.size[1] {
        bail!(
            "--pixel {x},{y} is outside the {}x{} render target",
            scene.size[0],
            scene.size[1]
        );
    }
    let prepared = texstage::prepare(&scene)?;
    let mut renderer = device.renderer()?;
    let out = renderer.render_scene(&scene, 1)?;
    let i = ((y * out.width + x) * 4) as usize;
    let gpu = &out.rgba8[i..i + 4];
    say!("{}: pixel ({x}, {y}), key {}", scene_path.display(), out.key);
    let (vertices, _) = texstage::geometry::build(&scene);
    let Some(sample) = texstage::raster::sample_at(&vertices, scene.size, x, y) else {
        say!("no triangle covers this pixel: GPU {gpu:?} (the clear colour)");
        return Ok(());
    };
    let inputs = &sample.inputs;
    say!(
        "interpolated: diffuse {:?} specular {:?}",
        inputs.diffuse,
        inputs.specular
    );
    for set in 0..MAX_STAGES {
        if prepared
            .setup
            .stages
            .iter()
            .take(prepared.setup.active_stage_count())
            .any(|s| s.texcoord_index as usize == set)
        {
            say!("  texcoord set {set}: {:?}", inputs.texcoords[set]);
        }
    }
    // The stages' mip chains and sampler states, as the GPU samples them.
    let chains: [Option<Vec<texstage_model::TextureImage>>; MAX_STAGES] = std::array::from_fn(|i| {
        let image = prepared.textures[i].as_ref()?;
        Some(texstage::samplers::reference_chain(&prepared.setup, i, image))
    });
    let textures: [Option<&[texstage_model::TextureImage]>; MAX_STAGES] =
        std::array::from_fn(|i| chains[i].as_deref());
    let samplers = texstage::samplers::reference_samplers(&prepared.setup);
    let result = texstage_reference::evaluate_pixel_lod::<texstage_reference::FloatArith>(
        &prepared.setup,
        &textures,
        &samplers,
        inputs,
        Some(&sample.texcoord_derivatives),
    )?;
    say!("{}", result.trace);
    // The target's value: blended over the stored clear colour (or the
    // clear colour itself when the alpha test discarded the pixel).
    let clear = scene
        .clear
        .to_unit()
        .map(|c| (c.clamp(0.0, 1.0) * 255.0).round() / 255.0);
    let stored = texstage_reference::framebuffer(&result, clear, &prepared.setup.render);
    if result.discarded {
        say!("the alpha test discarded the pixel: the target keeps the clear colour");
    }
    let want = stored.map(|v| (v.clamp(0.0, 1.0) * 255.0).round() as u8);
    let diff = (0..4)
        .map(|c| (i32::from(gpu[c]) - i32::from(want[c])).abs())
        .max()
        .unwrap_or(0);
    say!("reference {want:?}  GPU {gpu:?}  max difference {diff}/255");
    if sample.edge_distance < 1.0 {
        say!("(the pixel is within one pixel of a triangle edge; coverage may differ)");
    }
    Ok(())
}

fn keys(scenes: &[PathBuf]) -> Result<()> {
    use std::collections::{HashMap, HashSet};
    let mut written = HashSet::new();
    let mut by_key: HashMap<texstage_shadergen::ShaderKey, Vec<String>> = HashMap::new();
    let mut order = Vec::new();
    for path in scenes {
        let scene = Scene::load(path)?;
        let prepared = texstage::prepare(&scene)?;
        // "As written": the whole stage state the file produced, as a
        // generator without canonicalisation would key it.
        written.insert(format!(
            "{:?}|{:?}|{:?}",
            prepared.setup.stages,
            prepared.setup.render,
            prepared.bound()
        ));
        let key = texstage_shadergen::ShaderKey::new(&prepared.setup, &prepared.bound(), Default::default());
        if !by_key.contains_key(&key) {
            order.push(key.clone());
        }
        by_key.entry(key).or_default().push(path.display().to_string());
    }
    say!(
        "{} scenes: {} distinct setups as written, {} distinct canonical keys (= pipelines)",
        scenes.len(),
        written.len(),
        order.len()
    );
    // glslang's one-time process start-up, measured apart from the shaders.
    let init_ms =
        texstage_shadergen::compile(&Default::default(), &[false; 8], &Default::default())?.compile_ms;
    let mut keyed_ms = 0.0;
    for key in &order {
        let shader = texstage_shadergen::compile_key(key.clone())?;
        keyed_ms += shader.compile_ms;
        let count = texstage_shadergen::spirv_instruction_count(&shader.fragment_spirv).unwrap_or(0);
        say!(
            "  tier {}: fragment {count} instructions ({} words), glslang {:.1} ms: {}",
            key.tier.name(),
            shader.fragment_spirv.len(),
            shader.compile_ms,
            by_key[key].join(", ")
        );
    }
    let mut as_written_ms = 0.0;
    for key in &order {
        for _ in &by_key[key] {
            as_written_ms += texstage_shadergen::compile_key(key.clone())?.compile_ms;
        }
    }
    say!("first glslang compile in the process (start-up included): {init_ms:.1} ms");
    let dir = std::env::temp_dir().join(format!("texstage-keys-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let disk = texstage::cache::DiskCache::open(&dir)?;
    let (mut cold_ms, mut warm_ms) = (0.0, 0.0);
    for key in &order {
        let start = std::time::Instant::now();
        let glsl = texstage_shadergen::glsl::generate(key)?;
        let (_, _event) = disk.load_shader(key, &glsl);
        let shader = texstage_shadergen::compile_key(key.clone())?;
        disk.store_shader(key, &glsl, &shader.vertex_spirv, &shader.fragment_spirv)?;
        cold_ms += start.elapsed().as_secs_f64() * 1e3;
    }
    for key in &order {
        let start = std::time::Instant::now();
        let glsl = texstage_shadergen::glsl::generate(key)?;
        let (hit, event) = disk.load_shader(key, &glsl);
        if hit.is_none() {
            bail!("warm disk cache missed: {event}");
        }
        warm_ms += start.elapsed().as_secs_f64() * 1e3;
    }
    let _ = std::fs::remove_dir_all(&dir);
    say!("disk cache, {} shaders: cold (generate + glslang + store) {cold_ms:.1} ms, warm (generate + load) {warm_ms:.2} ms", order.len());
    say!(
        "glslang, keyed: {keyed_ms:.1} ms for {} shaders; one shader per setup as written: {as_written_ms:.1} ms for {}",
        order.len(),
        written.len()
    );
    Ok(())
}

fn median(values: &mut [f64]) -> f64 {
    values.sort_by(f64::total_cmp);
    values.get(values.len() / 2).copied().unwrap_or(0.0)
}

/// Runs the yardstick for `mode` at `size`; returns its median ms/frame.
fn run_yardstick(binary: &Path, mode: &str, size: [u32; 2]) -> Result<f64> {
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

fn bench(scenes: &[PathBuf], frames: u32, yardstick: Option<&Path>, device: &DeviceArgs) -> Result<()> {
    let mut renderer = device.renderer()?;
    say!(
        "device: {} ({})",
        renderer.device_info().name,
        renderer.device_info().driver_info
    );
    say!("| scene | size | tier | glslang ms | pipeline ms | first frame ms | ms/frame (median of {frames}) | Mpix/s | max err /255 | mean err /255 | > 1/255 | yardstick ms/frame | yardstick / texstage |");
    say!("|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    for path in scenes {
        let scene = Scene::load(path)?;
        let prepared = texstage::prepare(&scene)?;
        let out = renderer.render_scene(&scene, frames + 1)?;
        let first = out.frame_ms.first().copied().unwrap_or(0.0);
        let ms = median(&mut out.frame_ms[1..].to_vec());
        let mpix = f64::from(scene.size[0]) * f64::from(scene.size[1]) / (ms * 1e3);
        let e = texstage::accuracy::compare_with_reference(&scene, &prepared, &out.rgba8)?;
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

fn render(
    scene_path: &Path,
    output: &Path,
    size: Option<[u32; 2]>,
    force: bool,
    frames: u32,
    device: &DeviceArgs,
) -> Result<()> {
    if output.exists() && !force {
        bail!("{}: already exists; pass --force to replace it", output.display());
    }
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
    let mut renderer = device.renderer()?;
    let out = renderer.render_scene(&scene, frames)?;
    for w in renderer.take_cache_warnings() {
        eprintln!("warning: {w}");
    }
    for e in renderer.take_cache_events() {
        if matches!(e, texstage::cache::CacheEvent::Rejected { .. }) {
            eprintln!("warning: {e}");
        }
    }
    for w in texstage::prepare(&scene)?.setup.warnings {
        eprintln!("{w}");
    }
    if let Some(dir) = output.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir)
            .with_context(|| format!("{}: cannot create directory", dir.display()))?;
    }
    write_png(output, out.width, out.height, &out.rgba8)
        .with_context(|| format!("{}: cannot write PNG", output.display()))?;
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
        "{} -> {} ({}x{}, {} on {}, compile {:.1} ms, pipeline {:.1} ms, {timing})",
        scene_path.display(),
        output.display(),
        out.width,
        out.height,
        out.key.tier.name(),
        renderer.device_info().name,
        out.compile_ms,
        out.pipeline_ms,
    );
    if messages.iter().any(|m| m.starts_with("error")) {
        bail!("the Vulkan validation layer reported errors (above)");
    }
    Ok(())
}

fn info(device: &DeviceArgs) -> Result<()> {
    let devices = texstage_vk::enumerate_devices()?;
    let ctx = texstage_vk::Context::new(&device.desc())?;
    let chosen = ctx.device_info().index;
    for d in &devices {
        let mark = if d.index == chosen { "*" } else { " " };
        say!(
            "{mark} [{}] {} ({}), driver {} {}, Vulkan {}",
            d.index,
            d.name,
            d.device_type,
            d.driver_name,
            d.driver_info,
            d.api_version
        );
        let l = &d.limits;
        say!(
            "      maxImageDimension2D {}, maxPerStageDescriptorSamplers {}, maxBoundDescriptorSets {}",
            l.max_image_dimension_2d,
            l.max_per_stage_descriptor_samplers,
            l.max_bound_descriptor_sets
        );
        say!("      maxVertexInputAttributes {}, maxFragmentInputComponents {}, maxUniformBufferRange {}, maxSamplerAnisotropy {}", l.max_vertex_input_attributes, l.max_fragment_input_components, l.max_uniform_buffer_range, l.max_sampler_anisotropy);
    }
    say!(
        "validation layers: {}",
        if ctx.validation_enabled() { "on" } else { "off" }
    );
    Ok(())
}

fn explain(file: &Path, spirv: bool) -> Result<()> {
    let (setup, bound) = if file.extension().is_some_and(|e| e == "toml") {
        let scene = Scene::load(file)?;
        let prepared = texstage::prepare(&scene)?;
        let bound = prepared.bound();
        (prepared.setup, bound)
    } else {
        let setup = texstage_model::tss::load_tss(file)?;
        let bound = std::array::from_fn(|i| setup.textures[i].is_some());
        (setup, bound)
    };
    for w in &setup.warnings {
        eprintln!("{w}");
    }
    let shader = texstage_shadergen::compile(&setup, &bound, &Default::default())
        .with_context(|| format!("{}: cannot generate a shader", file.display()))?;
    let i = &shader.glsl.interface;
    say!("key: {}", shader.key);
    say!(
        "\nmodelled ({} of {} written stages active):",
        shader.key.stages.len(),
        setup.active_stage_count()
    );
    for line in texstage_shadergen::modelled_stages(&shader.key) {
        say!("  {line}");
    }
    say!("  vertex inputs: {:?}", i.vertex_inputs);
    say!("  uniforms: {:?}", i.uniforms);
    say!(
        "  samplers: {}",
        i.samplers
            .iter()
            .map(|s| format!("binding {} = stage {}", s.binding, s.stage))
            .collect::<Vec<_>>()
            .join(", ")
    );
    let dropped = texstage_shadergen::dropped_state(&setup, &shader.key);
    say!("\ndropped ({}):", dropped.len());
    for d in &dropped {
        say!("  {d}");
    }
    let count =
        |w: &[u32]| texstage_shadergen::spirv_instruction_count(w).map_or("?".to_string(), |n| n.to_string());
    say!(
        "\nSPIR-V: vertex {} words / {} instructions, fragment {} words / {} instructions; glslang {:.1} ms",
        shader.vertex_spirv.len(),
        count(&shader.vertex_spirv),
        shader.fragment_spirv.len(),
        count(&shader.fragment_spirv),
        shader.compile_ms
    );
    say!("\n--- fragment shader ---\n{}", shader.glsl.fragment);
    say!("--- vertex shader ---\n{}", shader.glsl.vertex);
    if spirv {
        say!(
            "--- fragment SPIR-V ---\n{}",
            disassemble(&shader.fragment_spirv)?
        );
    }
    Ok(())
}

fn disassemble(words: &[u32]) -> Result<String> {
    use std::io::Write as _;
    let mut child = std::process::Command::new("spirv-dis")
        .arg("-")
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .spawn()
        .context("--spirv needs spirv-dis: apt-get install spirv-tools")?;
    let bytes: Vec<u8> = words.iter().flat_map(|w| w.to_le_bytes()).collect();
    child.stdin.take().context("spirv-dis stdin")?.write_all(&bytes)?;
    let out = child.wait_with_output()?;
    if !out.status.success() {
        bail!("spirv-dis failed: {}", String::from_utf8_lossy(&out.stderr));
    }
    Ok(String::from_utf8_lossy(&out.stdout).into_owned())
}

fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Render {
            scene,
            output,
            size,
            force,
            frames,
            device,
        } => render(&scene, &output, size, force, frames, &device),
        Command::Info { device } => info(&device),
        Command::Keys { scenes } => keys(&scenes),
        Command::Bench {
            scenes,
            frames,
            yardstick,
            device,
        } => bench(&scenes, frames, yardstick.as_deref(), &device),
        Command::Trace { scene, pixel, device } => trace(&scene, pixel, &device),
        Command::Explain { file, tier: _, spirv } => explain(&file, spirv),
    }
}

/// The reader of stdout went away (`texstage explain x | head`): not an error.
fn is_broken_pipe(e: &anyhow::Error) -> bool {
    e.downcast_ref::<std::io::Error>()
        .is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
}

fn main() -> ExitCode {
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
