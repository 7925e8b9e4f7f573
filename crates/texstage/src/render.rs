//! Ties the layers together: scene + setup → key → shader (cached) →
//! pipeline (cached) → draw on the Vulkan device → RGBA8 pixels.

use std::collections::HashMap;
use std::path::Path;

use texstage_model::scene::Scene;
use texstage_model::texture::TextureImage;
use texstage_model::tss::{load_tss, TssError};
use texstage_model::{color, StageSetup, MAX_STAGES};
use texstage_shadergen::{
    CompiledShader, GenError, Options, ShaderKey, UniformSlot, VertexInput, VERTEX_VEC4S,
};
use texstage_vk as vk;

use crate::cache::{CacheEvent, DiskCache};
use crate::geometry;
use crate::pipeline_state::PipelineState;
use crate::textures::{load_texture, TextureError};

/// Why a render failed.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// The scene file.
    #[error(transparent)]
    Scene(#[from] texstage_model::scene::SceneError),
    /// The stage-setup file.
    #[error(transparent)]
    Setup(#[from] TssError),
    /// A texture.
    #[error(transparent)]
    Texture(#[from] TextureError),
    /// Shader generation; `file` is `path:line:col` where the setup wrote the state.
    #[error("{file}: error: {error}")]
    Shader {
        /// The setup file, with the location of the offending state when known.
        file: String,
        /// The generator's error.
        error: GenError,
    },
    /// A stage's sampler state the device cannot honour; `file` is
    /// `path:line:col` where the setup wrote the state, when it did.
    #[error("{file}: error: {error}\n  help: {}", error.help)]
    Sampler {
        /// The setup file, with the location of the offending state when known.
        file: String,
        /// What the device lacks.
        error: crate::samplers::SamplerError,
    },
    /// The scene's vertices and the setup's `SetFVF` disagree; `file` is
    /// `path:line:col` of the `SetFVF` call when the setup made one.
    #[error("{file}: error: {error}\n  help: {}", error.help)]
    Geometry {
        /// The setup (or scene) file, located where it can be.
        file: String,
        /// What disagrees.
        error: crate::vertices::FormatMismatch,
    },
    /// The Vulkan layer.
    #[error(transparent)]
    Vulkan(#[from] vk::VkError),
    /// The CPU reference could not evaluate a pixel.
    #[error(transparent)]
    Reference(#[from] texstage_reference::ReferenceError),
}

/// How a draw assembles and samples its vertices, and what the target
/// holds before it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct DrawOptions<'a> {
    /// Triangle list or strip.
    pub primitive: texstage_model::vertices::Primitive,
    /// Pixel-centre convention: the default, Vulkan's half-integer
    /// centres, is what the fullscreen-quad tests sample texel centres
    /// with; scenes use their `api`'s (Direct3D 9: integer centres).
    pub centre: texstage_model::scene::PixelCentre,
    /// The target's RGBA8 contents before the draw (a later pass); `None`
    /// clears to the clear colour.
    pub initial_rgba8: Option<&'a [u8]>,
    /// The render target's format.
    pub format: texstage_model::scene::TargetFormat,
}

/// The Vulkan attachment format of a Direct3D target format: the X
/// formats share their A format's attachment, with alpha never written.
pub fn vk_target_format(format: texstage_model::scene::TargetFormat) -> vk::TargetFormat {
    use texstage_model::scene::TargetFormat as F;
    match format {
        F::A8R8G8B8 | F::X8R8G8B8 => vk::TargetFormat::Rgba8Unorm,
        F::R5G6B5 => vk::TargetFormat::R5G6B5Unorm,
        F::A1R5G5B5 | F::X1R5G5B5 => vk::TargetFormat::A1R5G5B5Unorm,
    }
}

/// `render` as a target of `format` applies it: a format without alpha
/// (X8R8G8B8, X1R5G5B5, R5G6B5) drops written alpha, so its write mask
/// loses ALPHA; with the clear alpha of 1 ([`target_clear`]) the
/// destination alpha blending reads is 1, as Direct3D reads an X channel.
pub fn target_render_state(
    render: &texstage_model::RenderState,
    format: texstage_model::scene::TargetFormat,
) -> texstage_model::RenderState {
    let mut r = *render;
    if format.lacks_alpha() {
        r.color_write_enable &= 0x7;
    }
    r
}

/// The clear colour a target of `format` stores: alpha 1 without alpha bits.
pub fn target_clear(clear: [f32; 4], format: texstage_model::scene::TargetFormat) -> [f32; 4] {
    if format.lacks_alpha() {
        [clear[0], clear[1], clear[2], 1.0]
    } else {
        clear
    }
}

impl DrawOptions<'_> {
    /// The viewport shift that gives `centre` on Vulkan: half a pixel
    /// towards +x, +y for Direct3D 9's integer centres, as DXVK corrects
    /// its D3D9 viewports (doitsujin/dxvk#1864, `d3d9_device.cpp`
    /// viewport "cf" offset; SPIRV-Cross#2291 recommends the same fix-up).
    pub fn viewport_offset(&self) -> [f32; 2] {
        match self.centre {
            texstage_model::scene::PixelCentre::HalfIntegers => [0.0, 0.0],
            texstage_model::scene::PixelCentre::Integers => [0.5, 0.5],
        }
    }

    /// The Vulkan topology of `primitive`.
    pub fn topology(&self) -> vk::Topology {
        match self.primitive {
            texstage_model::vertices::Primitive::TriangleList => vk::Topology::TriangleList,
            texstage_model::vertices::Primitive::TriangleStrip => vk::Topology::TriangleStrip,
        }
    }
}

/// Makes every stage's texture matrix the identity, as Direct3D treats
/// them for pre-transformed vertices (see [`prepare`]).
pub fn skip_texture_matrices(setup: &mut StageSetup) {
    for stage in &mut setup.stages {
        stage.transform.matrix = texstage_model::stage::IDENTITY;
    }
}

/// What `scene` draws under `setup`'s vertex format, located on error.
pub fn scene_geometry(
    scene: &Scene,
    setup: &StageSetup,
) -> Result<crate::vertices::DrawGeometry, RenderError> {
    pass_geometry(scene, &scene.geometry, setup)
}

/// What a pass of `scene` drawing `geometry` (its own or the scene's,
/// [`texstage_model::scene::PassSpec::geometry`]) draws under `setup`'s
/// vertex format, located on error.
pub fn pass_geometry(
    scene: &Scene,
    geometry: &texstage_model::scene::Geometry,
    setup: &StageSetup,
) -> Result<crate::vertices::DrawGeometry, RenderError> {
    crate::vertices::build_for(scene, geometry, setup.vertex_format.as_ref()).map_err(|error| {
        let at = setup.origin(texstage_model::setup::StateRef::render("FVF"));
        let file = at.map_or_else(|| scene.file.display().to_string(), |loc| loc.to_string());
        RenderError::Geometry { file, error }
    })
}

/// A stage setup with its textures loaded: everything a draw needs besides geometry.
#[derive(Debug, Clone)]
pub struct PreparedSetup {
    /// The setup.
    pub setup: StageSetup,
    /// The texture of each stage; a cube's six faces stacked
    /// (`texstage_model::cube::CubeTexture::stacked`).
    pub textures: [Option<TextureImage>; MAX_STAGES],
    /// Which stages' textures are cube maps.
    pub cubes: [bool; MAX_STAGES],
}

impl PreparedSetup {
    /// A setup with 2D textures only.
    pub fn flat(setup: StageSetup, textures: [Option<TextureImage>; MAX_STAGES]) -> Self {
        Self {
            setup,
            textures,
            cubes: [false; MAX_STAGES],
        }
    }

    /// Which stages have a texture.
    pub fn bound(&self) -> [bool; MAX_STAGES] {
        std::array::from_fn(|i| self.textures[i].is_some())
    }

    /// Stage `stage`'s levels as the GPU uploads them and the reference
    /// samples them: a 2D texture's chain ([`crate::samplers::reference_chain`]),
    /// or a cube's chain of stacked faces ([`crate::samplers::cube_chain`]).
    pub fn chain(&self, stage: usize) -> Option<Vec<TextureImage>> {
        let image = self.textures[stage].as_ref()?;
        Some(if self.cubes[stage] {
            crate::samplers::cube_chain(&self.setup, stage, image)
        } else {
            crate::samplers::reference_chain(&self.setup, stage, image)
        })
    }
}

/// Loads the scene's setup file and textures, and applies the scene's
/// overrides (texture bindings, light in TEXTUREFACTOR). For
/// pre-transformed vertices the texture matrices become the identity:
/// Direct3D does not apply them to XYZRHW vertices (the TEXTURETRANSFORMFLAGS
/// count and projection still apply; peers-fixed-function.md d.14, DXVK PR #4015).
pub fn prepare(scene: &Scene) -> Result<PreparedSetup, RenderError> {
    prepare_pass(scene, &scene.first_pass())
}

/// Every pass of `scene` prepared ([`Scene::passes`]), the scene's own
/// setup first, then its `[[passes]]` in order: each with the scene's
/// light override, the texture matrices of its own geometry when that is
/// pre-transformed, and its own texture overrides, loaded as the scene's
/// own are.
pub fn prepare_passes(scene: &Scene) -> Result<Vec<PreparedSetup>, RenderError> {
    scene.passes().map(|pass| prepare_pass(scene, &pass)).collect()
}

fn prepare_pass(
    scene: &Scene,
    pass: &texstage_model::scene::PassSpec<'_>,
) -> Result<PreparedSetup, RenderError> {
    let setup_path = pass.setup_path.clone();
    let sources = pass.texture_sources;
    let mut setup = load_tss(&setup_path)?;
    if scene.light.tfactor {
        setup.render.texture_factor = geometry::light_tfactor(scene, pass.geometry);
    }
    if pass_geometry(scene, pass.geometry, &setup)?.pretransformed {
        skip_texture_matrices(&mut setup);
    }
    let mut textures: [Option<TextureImage>; MAX_STAGES] = Default::default();
    let setup_name = setup_path.display().to_string();
    for (stage, binding) in setup.textures.iter().enumerate() {
        if let Some(b) = binding {
            textures[stage] = Some(load_texture(&b.path, stage, &setup_name)?);
        }
    }
    let mut cubes = [false; MAX_STAGES];
    for (stage, source) in sources {
        let image = crate::textures::load_scene_texture(scene, *stage, source)?;
        textures[*stage] = Some(crate::samplers::bump_view(&setup, *stage, source, image));
        // A cube's faces are stacked in the image (`load_cube`).
        cubes[*stage] = matches!(source, texstage_model::scene_texture::TextureSource::Cube(_));
    }
    Ok(PreparedSetup {
        setup,
        textures,
        cubes,
    })
}

/// The Vulkan attributes of `inputs`: one `vec4` each, at its slot of the host vertex.
pub fn vertex_attributes(inputs: &[VertexInput]) -> Vec<vk::VertexAttribute> {
    inputs
        .iter()
        .map(|v| vk::VertexAttribute {
            location: v.location(),
            offset: 16 * v.location(),
            components: 4,
        })
        .collect()
}

/// The uniform block contents for `slots`, one `vec4` each.
pub fn uniform_bytes(setup: &StageSetup, slots: &[UniformSlot]) -> Vec<u8> {
    let mut out = Vec::with_capacity(slots.len() * 16);
    for slot in slots {
        let v: [f32; 4] = match *slot {
            UniformSlot::TFactor => color::d3dcolor_to_unit(setup.render.texture_factor),
            UniformSlot::Constant(n) => color::d3dcolor_to_unit(setup.stages[n as usize].constant),
            UniformSlot::BumpEnvMat(n) => setup.stages[n as usize].bump_env_mat,
            UniformSlot::BumpEnvLuminance(n) => {
                let s = &setup.stages[n as usize];
                [s.bump_env_lscale, s.bump_env_loffset, 0.0, 0.0]
            }
            UniformSlot::TexMatrix(n, r) => {
                let m = &setup.stages[n as usize].transform.matrix;
                let r = usize::from(r) * 4;
                [m[r], m[r + 1], m[r + 2], m[r + 3]]
            }
            UniformSlot::AlphaRef => [setup.render.alpha_ref8() as f32, 0.0, 0.0, 0.0],
            UniformSlot::FogColor => color::d3dcolor_to_unit(setup.render.fog_color),
            UniformSlot::FogParams => {
                let r = &setup.render;
                [
                    r.fog_start,
                    r.fog_end,
                    1.0 / (r.fog_end - r.fog_start),
                    r.fog_density,
                ]
            }
        };
        for f in v {
            out.extend_from_slice(&f.to_le_bytes());
        }
    }
    out
}

struct CachedPipeline {
    shader: CompiledShader,
    pipeline: vk::Pipeline,
}

/// A rendered image with what it took.
#[derive(Debug, Clone)]
pub struct Rendered {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// RGBA8 rows, top first.
    pub rgba8: Vec<u8>,
    /// The canonical key of the shader used.
    pub key: ShaderKey,
    /// glslang time for this shader (0 when it came from the cache).
    pub compile_ms: f64,
    /// Pipeline creation time (0 when it came from the cache).
    pub pipeline_ms: f64,
    /// Per-frame draw times.
    pub frame_ms: Vec<f64>,
}

/// A Vulkan context plus in-memory shader and pipeline caches: pipelines
/// keyed by ([`ShaderKey`], [`PipelineState`]), so setups that differ only
/// in blending or the colour write mask share one shader.
///
/// With a [`DiskCache`], SPIR-V is looked up on disk before glslang runs and
/// stored after, and the Vulkan pipeline cache is loaded at creation and
/// saved on drop (or by [`Renderer::save_pipeline_cache`]).
pub struct Renderer {
    ctx: vk::Context,
    /// Keyed by the shader, the blend / write-mask state and the topology.
    pipelines: HashMap<(ShaderKey, PipelineState, vk::Topology, vk::TargetFormat), CachedPipeline>,
    options: Options,
    disk: Option<DiskCache>,
    cache_events: Vec<CacheEvent>,
    cache_warnings: Vec<String>,
}

impl Renderer {
    /// Opens the device, without a disk cache.
    pub fn new(desc: &vk::ContextDesc, options: Options) -> Result<Self, RenderError> {
        Self::with_disk_cache(desc, options, None)
    }

    /// Opens the device; with `disk`, seeds the pipeline cache from it
    /// (unless `desc` already carries data) and caches SPIR-V there.
    pub fn with_disk_cache(
        desc: &vk::ContextDesc,
        options: Options,
        disk: Option<DiskCache>,
    ) -> Result<Self, RenderError> {
        let mut cache_events = Vec::new();
        let mut desc = desc.clone();
        if let (Some(disk), None) = (&disk, &desc.pipeline_cache) {
            let (data, event) = disk.load_pipeline_cache();
            desc.pipeline_cache = data;
            cache_events.push(event);
        }
        let ctx = vk::Context::new(&desc)?;
        let mut cache_warnings = Vec::new();
        if let vk::PipelineCacheStatus::Rejected { reason } = ctx.pipeline_cache_status() {
            cache_warnings.push(format!("stored Vulkan pipeline cache not used: {reason}"));
        }
        Ok(Self {
            ctx,
            pipelines: HashMap::new(),
            options,
            disk,
            cache_events,
            cache_warnings,
        })
    }

    /// Disk-cache hits, misses, stores and rejections since the last call.
    pub fn take_cache_events(&mut self) -> Vec<CacheEvent> {
        std::mem::take(&mut self.cache_events)
    }

    /// Disk-cache problems that did not fail a render (unwritable
    /// directory, a pipeline cache from another driver) since the last call.
    pub fn take_cache_warnings(&mut self) -> Vec<String> {
        std::mem::take(&mut self.cache_warnings)
    }

    /// Writes the Vulkan pipeline cache to the disk cache now (also done,
    /// best effort, on drop). Does nothing without a disk cache.
    pub fn save_pipeline_cache(&self) -> Result<(), String> {
        let Some(disk) = &self.disk else { return Ok(()) };
        let data = self.ctx.pipeline_cache_data().map_err(|e| e.to_string())?;
        disk.store_pipeline_cache(&data)
            .map(drop)
            .map_err(|e| e.to_string())
    }

    /// The shader for `key`: from the disk cache when it holds a valid
    /// entry, else compiled (and stored).
    fn shader(&mut self, key: &ShaderKey) -> Result<CompiledShader, GenError> {
        let Some(disk) = &self.disk else {
            return texstage_shadergen::compile_key(key.clone());
        };
        // Cheap (no glslang), and the interface is needed on a hit too.
        let glsl = texstage_shadergen::glsl::generate(key)?;
        let (hit, event) = disk.load_shader(key, &glsl);
        self.cache_events.push(event);
        if let Some(spirv) = hit {
            return Ok(CompiledShader {
                key: key.clone(),
                glsl,
                vertex_spirv: spirv.vertex,
                fragment_spirv: spirv.fragment,
                compile_ms: 0.0,
            });
        }
        let shader = texstage_shadergen::compile_key(key.clone())?;
        match disk.store_shader(key, &shader.glsl, &shader.vertex_spirv, &shader.fragment_spirv) {
            Ok(event) => self.cache_events.push(event),
            Err(e) => self.cache_warnings.push(e.to_string()),
        }
        Ok(shader)
    }

    /// The Vulkan context (for draws outside the stage pipeline, such as
    /// [`crate::capture`]).
    pub(crate) fn context(&self) -> &vk::Context {
        &self.ctx
    }

    /// The device in use.
    pub fn device_info(&self) -> &vk::DeviceInfo {
        self.ctx.device_info()
    }

    /// The number of distinct pipelines built so far.
    pub fn pipeline_count(&self) -> usize {
        self.pipelines.len()
    }

    /// Renders a scene file: its own setup into the cleared target, then
    /// each `[[passes]]` entry loading what the earlier passes drew. The
    /// result is the last pass's, with every pass's compile and pipeline
    /// times added up.
    pub fn render_scene(&mut self, scene: &Scene, frames: u32) -> Result<Rendered, RenderError> {
        let passes = prepare_passes(scene)?;
        self.render_passes(scene, &passes, frames)
    }

    /// [`Renderer::render_scene`] with the passes already prepared
    /// ([`prepare_passes`]), for callers that also hand them to the reference.
    pub fn render_passes(
        &mut self,
        scene: &Scene,
        passes: &[PreparedSetup],
        frames: u32,
    ) -> Result<Rendered, RenderError> {
        let mut last: Option<Rendered> = None;
        for (n, prepared) in passes.iter().enumerate() {
            // Each pass draws its own geometry (or the scene's).
            let drawn = pass_geometry(scene, scene.pass_geometry(n), &prepared.setup)?;
            let setup_name = scene
                .passes()
                .nth(n)
                .map_or_else(|| scene.setup_path(), |p| p.setup_path)
                .display()
                .to_string();
            let options = DrawOptions {
                primitive: drawn.primitive,
                centre: scene.api.pixel_centre(),
                initial_rgba8: last.as_ref().map(|r| &r.rgba8[..]),
                format: scene.format,
            };
            let mut out = self.draw_with(
                prepared,
                &setup_name,
                &drawn.data,
                drawn.count,
                scene.size,
                scene.clear.to_unit(),
                frames,
                options,
            )?;
            if let Some(prev) = &last {
                out.compile_ms += prev.compile_ms;
                out.pipeline_ms += prev.pipeline_ms;
            }
            last = Some(out);
        }
        let Some(out) = last else {
            unreachable!("a scene has at least its own setup")
        };
        Ok(out)
    }

    /// Draws a prepared setup over the given triangle list, Vulkan pixel
    /// centres ([`DrawOptions::default`]).
    #[allow(clippy::too_many_arguments)]
    pub fn draw(
        &mut self,
        prepared: &PreparedSetup,
        setup_name: &str,
        vertices: &[f32],
        vertex_count: u32,
        size: [u32; 2],
        clear: [f32; 4],
        frames: u32,
    ) -> Result<Rendered, RenderError> {
        let options = DrawOptions::default();
        self.draw_with(
            prepared,
            setup_name,
            vertices,
            vertex_count,
            size,
            clear,
            frames,
            options,
        )
    }

    /// Draws a prepared setup over the given vertices, assembled and
    /// sampled as `options` says.
    #[allow(clippy::too_many_arguments)]
    pub fn draw_with(
        &mut self,
        prepared: &PreparedSetup,
        setup_name: &str,
        vertices: &[f32],
        vertex_count: u32,
        size: [u32; 2],
        clear: [f32; 4],
        frames: u32,
        options: DrawOptions<'_>,
    ) -> Result<Rendered, RenderError> {
        let located = |error: GenError| {
            let at = error.state().and_then(|state| prepared.setup.origin(state));
            let file = at.map_or_else(|| setup_name.to_string(), |loc| loc.to_string());
            RenderError::Shader { file, error }
        };
        texstage_shadergen::validate(&prepared.setup).map_err(located)?;
        let key = ShaderKey::with_cubes(
            &prepared.setup,
            &prepared.bound(),
            &prepared.cubes,
            self.options.tier,
        );
        let state = PipelineState::new(&target_render_state(&prepared.setup.render, options.format));
        let topology = options.topology();
        let target_format = vk_target_format(options.format);
        let pipeline_key = (key.clone(), state, topology, target_format);
        let (mut compile_ms, mut pipeline_ms) = (0.0, 0.0);
        if !self.pipelines.contains_key(&pipeline_key) {
            // Another blend state may already have compiled this shader.
            let built = self.pipelines.iter().find(|((k, ..), _)| *k == key);
            let shader = match built.map(|(_, c)| c.shader.clone()) {
                Some(shader) => shader,
                None => {
                    let shader = self.shader(&key).map_err(located)?;
                    compile_ms = shader.compile_ms;
                    shader
                }
            };
            let attributes = vertex_attributes(&shader.glsl.interface.vertex_inputs);
            let samplers: Vec<u32> = shader.glsl.interface.samplers.iter().map(|s| s.binding).collect();
            let name = format!("texstage {key}");
            let pipeline = self.ctx.create_pipeline(&vk::PipelineDesc {
                name: &name,
                vertex_spirv: &shader.vertex_spirv,
                fragment_spirv: &shader.fragment_spirv,
                vertex_stride: (VERTEX_VEC4S * 16) as u32,
                attributes: &attributes,
                topology,
                uniform_binding: (!shader.glsl.interface.uniforms.is_empty())
                    .then_some(texstage_shadergen::interface::UNIFORM_BINDING),
                sampler_bindings: &samplers,
                blend: state.to_vk(),
                target_format,
            })?;
            pipeline_ms = pipeline.create_ms();
            self.pipelines
                .insert(pipeline_key.clone(), CachedPipeline { shader, pipeline });
        }
        let cached = &self.pipelines[&pipeline_key];
        let interface = &cached.shader.glsl.interface;
        let uniforms = uniform_bytes(&prepared.setup, &interface.uniforms);
        // Each bound stage's image, its mip levels (when it mipmaps) and sampler.
        let bound: Vec<(u32, usize)> = interface
            .samplers
            .iter()
            .map(|slot| (slot.binding, slot.stage as usize))
            .collect();
        // Level 0 is the stage image (a bump texture decoded to signed f16).
        let chains: Vec<Vec<TextureImage>> = bound
            .iter()
            .map(|&(_, stage)| {
                prepared
                    .chain(stage)
                    .unwrap_or_else(|| unreachable!("the key only binds samplers for stages with a texture"))
            })
            .collect();
        let level_bytes: Vec<Vec<&[u8]>> = chains
            .iter()
            .map(|c| c.iter().skip(1).map(TextureImage::bytes).collect())
            .collect();
        let caps = crate::samplers::DeviceCaps::of(&self.ctx);
        let mut textures = Vec::with_capacity(bound.len());
        for ((&(binding, stage), chain), levels) in bound.iter().zip(&chains).zip(&level_bytes) {
            let tex = &chain[0];
            let sampler_error = |error: crate::samplers::SamplerError| {
                let at = prepared.setup.origin(error.state);
                let file = at.map_or_else(|| setup_name.to_string(), |loc| loc.to_string());
                RenderError::Sampler { file, error }
            };
            let mut data = crate::samplers::texture_data(&prepared.setup, stage, binding, tex, levels, caps)
                .map_err(sampler_error)?;
            if prepared.cubes[stage] {
                // Six stacked square faces: one face's size, six layers.
                data.cube = true;
                data.height = data.width;
            }
            textures.push(data);
        }
        let out = self.ctx.draw(
            &cached.pipeline,
            &vk::DrawInputs {
                width: size[0],
                height: size[1],
                vertex_data: vertices,
                vertex_count,
                uniform_data: (!uniforms.is_empty()).then_some(&uniforms[..]),
                textures: &textures,
                clear_color: target_clear(clear, options.format),
                frames: frames.max(1),
                viewport_offset: options.viewport_offset(),
                initial_rgba8: options.initial_rgba8,
            },
        )?;
        Ok(Rendered {
            width: out.width,
            height: out.height,
            rgba8: out.rgba8,
            key,
            compile_ms,
            pipeline_ms,
            frame_ms: out.frame_ms,
        })
    }
}

/// Loads and renders a scene file in one call.
pub fn render_scene_file(renderer: &mut Renderer, path: &Path, frames: u32) -> Result<Rendered, RenderError> {
    let scene = Scene::load(path)?;
    renderer.render_scene(&scene, frames)
}

impl Drop for Renderer {
    fn drop(&mut self) {
        if !self.pipelines.is_empty() {
            let _ = self.save_pipeline_cache();
        }
    }
}
