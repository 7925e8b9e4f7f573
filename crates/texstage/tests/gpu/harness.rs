//! Shared GPU-test plumbing: one renderer per test, validation canary,
//! comparisons against the CPU reference.

use std::sync::Mutex;

use texstage::cache::DiskCache;
use texstage::render::PreparedSetup;
use texstage::{DrawDesc, Renderer};
use texstage_model::scene::{Scene, TargetFormat};
use texstage_model::texture::TextureImage;
use texstage_model::{HostVertex, StageSetup, MAX_STAGES};
use texstage_reference::{evaluate_pixel, Derivatives, FloatArith, PixelInputs};
use texstage_vk::{ContextDesc, ValidationMode};

static GPU: Mutex<()> = Mutex::new(());

/// The general bound between a GPU image and the reference, in 1/255
/// steps, for a draw that does not blend: the GPU stores its float result
/// rounded to 8 bits (at most 0.5/255 off) from a value within float error
/// of the reference's. Measured on Mesa 22.3.6 lavapipe (float sampling
/// path) over every such comparison in this suite: at most 0.5003/255
/// (DOT3 × bricks magnified; 0.50 on every scene). The 0.1 margin is for
/// the shader's float evaluation order (fused multiply-adds, the filter's
/// weights) landing a little differently with another LLVM: ten times
/// the 0.0003 measured beyond the rounding, still far below one step.
pub const ROUNDING: f32 = 0.6;

/// Where the GPU writes a texel or a colour unchanged (POINT sampling
/// away from texel edges, SELECTARG1): measured 0.00/255. The margin is
/// the reference's f32 byte/255·255, within 1e-4 steps of the byte.
pub const EXACT: f32 = 0.001;

/// Puts llvmpipe's float-sampling request
/// (`texstage_vk::software_sampling::exact_sampling_env`) in the
/// environment before the first Vulkan loader of this test process opens,
/// as the `texstage` binary does at the start of `main`. Called by
/// [`with_gpu`] with the [`GPU`] lock held, so no test thread is in Vulkan
/// meanwhile: every renderer a test opens goes through it.
fn request_exact_sampling() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        if let Some((name, value)) = texstage_vk::software_sampling::exact_sampling_env() {
            std::env::set_var(name, value);
        }
    });
}

/// The GPU as a test holds it inside [`with_gpu`]: opens renderers with
/// the validation layer required.
pub struct Gpu {
    desc: ContextDesc,
}

impl Gpu {
    /// A fresh renderer, with `disk` as its disk cache when given.
    pub fn renderer(&self, disk: Option<DiskCache>) -> Renderer {
        self.renderer_with(Default::default(), disk)
    }

    /// A fresh renderer whose device memory is capped at `budget` bytes
    /// (`texstage_vk::ContextDesc::memory_budget`).
    pub fn renderer_with_budget(&self, budget: u64) -> Renderer {
        let desc = ContextDesc {
            memory_budget: Some(budget),
            ..self.desc.clone()
        };
        Renderer::with_disk_cache(&desc, Default::default(), None)
            .expect("open the Vulkan device with validation")
    }

    /// [`Gpu::renderer`] generating shaders with `options` (a shader kind).
    pub fn renderer_with(&self, options: texstage_shadergen::Options, disk: Option<DiskCache>) -> Renderer {
        let renderer = Renderer::with_disk_cache(&self.desc, options, disk)
            .expect("open the Vulkan device with validation");
        // The tolerances assume llvmpipe's float sampling path (see
        // texstage_vk::software_sampling), which with_gpu requests.
        if renderer.device_info().driver_name == "llvmpipe" {
            use texstage_vk::software_sampling::{software_sampling, SoftwareSampling};
            let mode = software_sampling();
            assert_eq!(
                mode,
                SoftwareSampling::Exact,
                "GPU tests need llvmpipe's float sampling; unset GALLIVM_PERF / TEXSTAGE_LAVAPIPE_FAST_SAMPLING"
            );
        }
        renderer
    }
}

/// Runs `f` holding the GPU (one test at a time), then asserts the
/// validation layer reported nothing for any renderer `f` opened. For
/// tests that open their own renderers (a disk cache, several in turn);
/// the others use [`with_renderer`].
pub fn with_gpu<T>(f: impl FnOnce(&Gpu) -> T) -> T {
    let (out, messages) = with_gpu_messages(f);
    assert!(
        messages.is_empty(),
        "validation layer reported:\n{}",
        messages.join("\n")
    );
    out
}

/// Runs `f` holding the GPU as [`with_gpu`] does, and returns what the
/// validation layer reported meanwhile instead of asserting it is empty.
pub fn with_gpu_messages<T>(f: impl FnOnce(&Gpu) -> T) -> (T, Vec<String>) {
    let _guard = GPU.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
    let _ = texstage_vk::take_validation_messages();
    request_exact_sampling();
    let gpu = Gpu {
        desc: ContextDesc {
            device_index: None,
            validation: ValidationMode::Required,
            ..ContextDesc::default()
        },
    };
    let out = f(&gpu);
    (out, texstage_vk::take_validation_messages())
}

/// Runs `f` with a fresh renderer (validation required), then asserts the
/// validation layer reported nothing.
pub fn with_renderer<T>(f: impl FnOnce(&mut Renderer) -> T) -> T {
    with_gpu(|gpu| {
        let mut renderer = gpu.renderer(None);
        let out = f(&mut renderer);
        // Dropped before the canary is read: destruction is validated too.
        drop(renderer);
        out
    })
}

/// A shipped scene (`scenes/NAME`) loaded and set to draw at `size`.
pub fn shipped_scene(name: &str, size: [u32; 2]) -> Scene {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenes")
        .join(name);
    let mut s = Scene::load(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    s.size = size;
    s
}

/// A scene written as `files` (name, contents) into a fresh temporary
/// directory and loaded from its `scene.toml`. The directory lives as long
/// as the returned guard: rendering reads the setup files and textures.
pub fn scene_in_dir(files: &[(&str, &[u8])]) -> (tempfile::TempDir, Scene) {
    let dir = tempfile::tempdir().expect("a temporary directory");
    for (name, contents) in files {
        std::fs::write(dir.path().join(name), contents).expect("write file");
    }
    let scene = Scene::load(&dir.path().join("scene.toml")).unwrap_or_else(|e| panic!("scene loads: {e}"));
    (dir, scene)
}

/// A full-screen quad (two triangles) in the host layout, constant diffuse
/// and specular, texture coordinates (0,0) top left to (1,1) bottom right
/// in every set.
pub fn fullscreen_quad(diffuse: [f32; 4], specular: [f32; 4]) -> Vec<HostVertex> {
    fullscreen_quad_uv(diffuse, specular, UNIT_UV)
}

/// A vertex of the fullscreen quad's plane at clip (x, y, z, 1) with
/// `texcoord` in every set. Its camera-space position and normal are as
/// `texstage::geometry` defines them: the quad one unit in front of the
/// eye, (x, y, 1, 1), facing it, normal (0, 0, −1, 0).
pub fn quad_vertex(
    x: f32,
    y: f32,
    z: f32,
    diffuse: [f32; 4],
    specular: [f32; 4],
    texcoord: [f32; 4],
) -> HostVertex {
    HostVertex {
        position: [x, y, z, 1.0],
        diffuse,
        specular,
        texcoords: [texcoord; 8],
        camera_position: [x, y, 1.0, 1.0],
        camera_normal: [0.0, 0.0, -1.0, 0.0],
    }
}

/// The two triangles of a quad with corners (top-left, top-right,
/// bottom-left, bottom-right).
pub fn quad_triangles(corners: [HostVertex; 4]) -> [HostVertex; 6] {
    [0, 2, 1, 1, 2, 3].map(|k| corners[k])
}

/// Texture coordinates of a quad's top-left and bottom-right corners.
pub type UvRange = ([f32; 2], [f32; 2]);

/// (0, 0) to (1, 1).
pub const UNIT_UV: UvRange = ([0.0, 0.0], [1.0, 1.0]);

/// [`fullscreen_quad`] with texture coordinates `uv.0` at the top-left
/// corner to `uv.1` at the bottom-right one (affine: no perspective).
pub fn fullscreen_quad_uv(diffuse: [f32; 4], specular: [f32; 4], uv: UvRange) -> Vec<HostVertex> {
    fullscreen_quad_sets(diffuse, specular, &[uv; MAX_STAGES])
}

/// [`fullscreen_quad_uv`] with each coordinate set's own range: set `k`
/// runs from `sets[k].0` to `sets[k].1`.
pub fn fullscreen_quad_sets(
    diffuse: [f32; 4],
    specular: [f32; 4],
    sets: &[UvRange; MAX_STAGES],
) -> Vec<HostVertex> {
    let corner = |x: f32, y: f32| -> HostVertex {
        let mut vertex = quad_vertex(2.0 * x - 1.0, 1.0 - 2.0 * y, 0.5, diffuse, specular, [0.0; 4]);
        for (texcoord, uv) in vertex.texcoords.iter_mut().zip(sets) {
            *texcoord = [
                uv.0[0] + x * (uv.1[0] - uv.0[0]),
                uv.0[1] + y * (uv.1[1] - uv.0[1]),
                0.0,
                1.0,
            ];
        }
        vertex
    };
    let corners = [
        corner(0.0, 0.0),
        corner(1.0, 0.0),
        corner(0.0, 1.0),
        corner(1.0, 1.0),
    ];
    quad_triangles(corners).to_vec()
}

/// The largest per-channel difference, in 1/255 steps, between the GPU
/// image and the CPU reference evaluated at each pixel centre of a
/// full-screen quad; with the first pixel that reaches it.
pub struct Comparison {
    pub max_error: f32,
    pub worst: (u32, u32, [u8; 4], [f32; 4]),
}

/// Renders `prepared` on a full-screen quad of `size` and compares every
/// pixel with the reference.
pub fn render_and_compare(
    renderer: &mut Renderer,
    prepared: &PreparedSetup,
    diffuse: [f32; 4],
    specular: [f32; 4],
    size: [u32; 2],
) -> Comparison {
    render_and_compare_uv(renderer, prepared, diffuse, specular, size, UNIT_UV)
}

/// [`render_and_compare`] over a quad with texture coordinates `uv`
/// ([`fullscreen_quad_uv`]); the reference gets the stages' sampler state,
/// mip chains and the quad's constant derivatives.
pub fn render_and_compare_uv(
    renderer: &mut Renderer,
    prepared: &PreparedSetup,
    diffuse: [f32; 4],
    specular: [f32; 4],
    size: [u32; 2],
    uv: UvRange,
) -> Comparison {
    render_and_compare_sets(renderer, prepared, diffuse, specular, size, &[uv; MAX_STAGES])
}

/// [`render_and_compare_uv`] with each coordinate set's own range
/// ([`fullscreen_quad_sets`]), each with its own derivatives.
pub fn render_and_compare_sets(
    renderer: &mut Renderer,
    prepared: &PreparedSetup,
    diffuse: [f32; 4],
    specular: [f32; 4],
    size: [u32; 2],
    sets: &[UvRange; MAX_STAGES],
) -> Comparison {
    let vertices = fullscreen_quad_sets(diffuse, specular, sets);
    let out = renderer
        .draw(&DrawDesc::new(prepared, "test setup", &vertices, size))
        .unwrap_or_else(|e| panic!("render failed: {e}"));
    let extent = |uv: &UvRange| (uv.1[0] - uv.0[0], uv.1[1] - uv.0[1]);
    let derivatives = sets.map(|uv| {
        let (du, dv) = extent(&uv);
        Derivatives {
            dx: [du / size[0] as f32, 0.0, 0.0, 0.0],
            dy: [0.0, dv / size[1] as f32, 0.0, 0.0],
        }
    });
    let mut cmp = Comparison {
        max_error: 0.0,
        worst: (0, 0, [0; 4], [0.0; 4]),
    };
    for y in 0..size[1] {
        for x in 0..size[0] {
            let tc = |uv: &UvRange| {
                let (du, dv) = extent(uv);
                [
                    uv.0[0] + du * (x as f32 + 0.5) / size[0] as f32,
                    uv.0[1] + dv * (y as f32 + 0.5) / size[1] as f32,
                    0.0,
                    1.0,
                ]
            };
            let inputs = PixelInputs {
                diffuse,
                specular,
                texcoords: sets.each_ref().map(tc),
                depth: 0.5, // the quad's z / w
            };
            let want = evaluate_pixel::<FloatArith>(
                &prepared.setup,
                &prepared.bindings,
                &inputs,
                Some(&derivatives),
            )
            .expect("reference evaluates")
            .color;
            let i = ((y * size[0] + x) * 4) as usize;
            let got: [u8; 4] = out.rgba8[i..i + 4].try_into().expect("four bytes");
            for c in 0..4 {
                let err = (f32::from(got[c]) - want[c].clamp(0.0, 1.0) * 255.0).abs();
                if err > cmp.max_error {
                    cmp.max_error = err;
                    cmp.worst = (x, y, got, want);
                }
            }
        }
    }
    cmp
}

/// Asserts the comparison is within `tolerance` 1/255 steps.
pub fn assert_within(cmp: &Comparison, tolerance: f32, what: &str) {
    let (x, y, got, want) = cmp.worst;
    assert!(
        cmp.max_error <= tolerance,
        "{what}: GPU and reference differ by {:.3}/255 at pixel ({x}, {y}): GPU {got:?}, reference {:?}",
        cmp.max_error,
        want.map(|v| v * 255.0)
    );
}

/// A setup with constant 1×1 textures on the first `n` stages.
pub fn with_solid_textures(setup: StageSetup, colours: &[[u8; 4]]) -> PreparedSetup {
    let mut textures: [Option<TextureImage>; MAX_STAGES] = Default::default();
    for (i, c) in colours.iter().enumerate() {
        textures[i] = Some(TextureImage::solid(1, 1, *c));
    }
    PreparedSetup::flat(setup, textures)
}

/// [`Comparison`] for whole-framebuffer checks, plus how many covered
/// pixels the reference discarded.
pub struct FramebufferComparison {
    pub cmp: Comparison,
    /// Pixels some triangle covers.
    pub covered: usize,
    /// Covered pixels the reference's alpha test discarded.
    pub discarded: usize,
}

/// Renders `vertices` over a target cleared to `clear` and compares every
/// pixel with the reference's framebuffer value: the inputs rasterised at
/// the pixel centre (depth included, [`texstage_reference::frame::raster`]), the
/// post-cascade, the alpha test (a discarded pixel must show the clear
/// colour), blending against the stored clear colour and the colour write
/// mask. Pixels nothing covers must keep the clear colour.
pub fn render_and_compare_framebuffer(
    renderer: &mut Renderer,
    prepared: &PreparedSetup,
    vertices: &[HostVertex],
    size: [u32; 2],
    clear: [f32; 4],
) -> FramebufferComparison {
    let out = renderer
        .draw(&DrawDesc {
            clear,
            ..DrawDesc::new(prepared, "test setup", vertices, size)
        })
        .unwrap_or_else(|e| panic!("render failed: {e}"));
    let mut fb = FramebufferComparison {
        cmp: Comparison {
            max_error: 0.0,
            worst: (0, 0, [0; 4], [0.0; 4]),
        },
        covered: 0,
        discarded: 0,
    };
    // Texgen per vertex on the CPU, rasterised like the GPU's output.
    let (vertices, setup) = texstage_reference::frame::reference_vertices(&prepared.setup, vertices);
    let samples = texstage_reference::frame::rasterize(&vertices, size);
    // The reference's frame walk over the RGBA8 target: one pass blended
    // into the stored clear colour.
    let pass = texstage_reference::frame::PassInput {
        setup: &setup,
        bindings: &prepared.bindings,
        samples: &samples,
        tier: prepared.reference_tier(),
    };
    let passes = [pass];
    let frame = texstage_reference::frame::Frame::new(&passes, clear, TargetFormat::A8R8G8B8);
    for y in 0..size[1] {
        for x in 0..size[0] {
            let walk = frame
                .walk_pixel((y * size[0] + x) as usize)
                .expect("reference evaluates");
            if let Some(step) = &walk.steps[0] {
                fb.covered += 1;
                fb.discarded += usize::from(step.result.discarded);
            }
            let want = walk.value;
            let i = ((y * size[0] + x) * 4) as usize;
            let got: [u8; 4] = out.rgba8[i..i + 4].try_into().expect("four bytes");
            for c in 0..4 {
                let err = (f32::from(got[c]) - want[c] * 255.0).abs();
                if err > fb.cmp.max_error {
                    fb.cmp.max_error = err;
                    fb.cmp.worst = (x, y, got, want);
                }
            }
        }
    }
    fb
}
