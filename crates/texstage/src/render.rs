//! Ties the layers together. The data flow of one draw:
//!
//! 1. scene → [`prepare_passes`] ([`crate::prepare`](mod@crate::prepare)): each pass's setup
//!    loaded, its textures loaded and bound once
//!    (`texstage_model::binding::Bindings`);
//! 2. → key: [`texstage_shadergen::key_of`] (validate + `ShaderKey::new`
//!    over the bindings' kinds), in [`Renderer::draw`];
//! 3. → shader: [`ShaderCache::get`] (memory, disk, glslang);
//! 4. → pipeline: [`Renderer`]'s pipeline cache (`Renderer::ensure_pipeline`),
//!    keyed by the shader source, [`PipelineState`], topology and target format;
//! 5. → draw ([`DrawDesc`]): the [`HostVertex`] buffer (its attributes at
//!    the struct's own offsets, [`crate::host_data::vertex_attributes`]),
//!    the bindings mapped to Vulkan textures
//!    ([`crate::samplers::texture_data`]), the uniforms
//!    ([`crate::host_data::uniform_bytes`]) and `texstage_vk`'s draw →
//!    RGBA8 pixels.
//!
//! The interpolant capture ([`crate::capture`]) goes through the same
//! shader and pipeline caches.

use std::borrow::Cow;
use std::collections::HashMap;
use std::path::Path;
use std::sync::Arc;

use texstage_model::binding::StageBinding;
use texstage_model::render_target::{target_clear, target_render_state};
use texstage_model::scene::Scene;
use texstage_model::HostVertex;
use texstage_reference::frame::ReferenceDraw;
use texstage_shadergen::{
    GenError, KeyDither, Options, SamplerSlot, SamplerView, ShaderKey, ShaderSource, Tier,
};
use texstage_vk as vk;

use crate::cache::{CacheEvent, DiskCache};
use crate::pipeline_state::PipelineState;
use crate::shader_cache::{CachedShader, ShaderCache};

pub use crate::error::RenderError;
pub use crate::host_data::{uniform_bytes, vertex_attributes};
pub use crate::prepare::{
    pass_geometry, prepare, prepare_passes, resolve_period_states, resolve_setup_alone, scene_geometry,
    skip_texture_matrices, PreparedSetup,
};
pub use crate::target::{vk_target_format, DrawOptions};

/// One draw of a prepared setup.
#[derive(Debug, Clone, Copy)]
pub struct DrawDesc<'a> {
    /// The setup and its bindings.
    pub prepared: &'a PreparedSetup,
    /// The setup's file, for errors that cannot be located in it.
    pub setup_name: &'a str,
    /// The vertices, all of them drawn.
    pub vertices: &'a [HostVertex],
    /// The target's width and height.
    pub size: [u32; 2],
    /// The clear colour, unit RGBA (as the target format stores it,
    /// `texstage_model::render_target::target_clear`).
    pub clear: [f32; 4],
    /// How many times to draw the frame (at least once).
    pub frames: u32,
    /// Primitive, pixel centres, earlier contents and target format.
    pub options: DrawOptions<'a>,
}

impl<'a> DrawDesc<'a> {
    /// `vertices` drawn once with `prepared` into a
    /// `size` target cleared to transparent black: a triangle list with
    /// Vulkan pixel centres ([`DrawOptions::default`]).
    pub fn new(
        prepared: &'a PreparedSetup,
        setup_name: &'a str,
        vertices: &'a [HostVertex],
        size: [u32; 2],
    ) -> Self {
        Self {
            prepared,
            setup_name,
            vertices,
            size,
            clear: [0.0; 4],
            frames: 1,
            options: DrawOptions::default(),
        }
    }
}

/// What a pipeline is built from: its shader, blending and write mask,
/// topology and target format.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub(crate) struct PipelineKey {
    pub source: ShaderSource,
    pub state: PipelineState,
    pub topology: vk::Topology,
    pub format: vk::TargetFormat,
}

struct CachedPipeline {
    shader: Arc<CachedShader>,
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
    /// An exact-tier draw's target levels (RGBA, a byte a channel, rows
    /// top first), which `rgba8` shows as bytes
    /// ([`crate::exact::levels_to_rgba8`]); `None` at the other tiers.
    pub levels: Option<Vec<u8>>,
    /// The canonical key of the shader used.
    pub key: ShaderKey,
    /// glslang time for this shader (0 when it came from the cache).
    pub compile_ms: f64,
    /// Pipeline creation time (0 when it came from the cache).
    pub pipeline_ms: f64,
    /// Per-frame draw times.
    pub frame_ms: Vec<f64>,
}

/// A Vulkan context plus the shader cache ([`ShaderCache`]) and an
/// in-memory pipeline cache: pipelines keyed by (shader, [`PipelineState`],
/// topology, target format), so setups that differ only in blending or the
/// colour write mask share one shader.
///
/// With a [`DiskCache`], SPIR-V is looked up on disk before glslang runs and
/// stored after, and the Vulkan pipeline cache is loaded at creation and
/// saved on drop (or by [`Renderer::save_pipeline_cache`]).
pub struct Renderer {
    ctx: vk::Context,
    pipelines: HashMap<PipelineKey, CachedPipeline>,
    /// The generator's options; each draw's tier is its pass's own
    /// ([`PreparedSetup::tier`]), whatever `options.tier` says, and
    /// `options.kind` draws every pass with its specialised shader or its
    /// tier's ubershader (docs/shaders.md).
    options: Options,
    shaders: ShaderCache,
    /// The pipeline cache's load event (the shader cache keeps its own).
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
            shaders: ShaderCache::new(disk),
            cache_events,
            cache_warnings,
        })
    }

    /// Disk-cache hits, misses, stores and rejections since the last call
    /// (the pipeline cache's first, then the shaders').
    pub fn take_cache_events(&mut self) -> Vec<CacheEvent> {
        let mut events = std::mem::take(&mut self.cache_events);
        events.extend(self.shaders.take_events());
        events
    }

    /// Disk-cache problems that did not fail a render (unwritable
    /// directory, a pipeline cache from another driver) since the last call.
    pub fn take_cache_warnings(&mut self) -> Vec<String> {
        let mut warnings = std::mem::take(&mut self.cache_warnings);
        warnings.extend(self.shaders.take_warnings());
        warnings
    }

    /// Writes the Vulkan pipeline cache to the disk cache now (also done,
    /// best effort, on drop). Does nothing without a disk cache.
    pub fn save_pipeline_cache(&self) -> Result<(), String> {
        let Some(disk) = self.shaders.disk() else {
            return Ok(());
        };
        let data = self.ctx.pipeline_cache_data().map_err(|e| e.to_string())?;
        disk.store_pipeline_cache(&data)
            .map(drop)
            .map_err(|e| e.to_string())
    }

    /// True when the Vulkan validation layer is active.
    pub fn validation_enabled(&self) -> bool {
        self.ctx.validation_enabled()
    }

    /// The device in use.
    pub fn device_info(&self) -> &vk::DeviceInfo {
        self.ctx.device_info()
    }

    /// Bytes of device memory held now (cached targets, textures).
    pub fn memory_in_use(&self) -> u64 {
        self.ctx.memory_in_use()
    }

    /// Creates an object the renderer never destroys (see
    /// `texstage_vk::Context::debug_leak_buffer`), for the leak canary test.
    #[doc(hidden)]
    pub fn debug_leak_buffer(&self) -> bool {
        self.ctx.debug_leak_buffer()
    }

    /// The Vulkan context every draw goes through (`texstage view`
    /// presents to a window from it).
    pub fn context(&self) -> &vk::Context {
        &self.ctx
    }

    /// The number of distinct pipelines built so far (stage shaders and
    /// interpolant captures).
    pub fn pipeline_count(&self) -> usize {
        self.pipelines.len()
    }

    /// The number of distinct shader pairs compiled or loaded so far (the
    /// shader cache's size): one per key for the specialised kind, one per
    /// tier for the ubershader.
    pub fn shader_count(&self) -> usize {
        self.shaders.len()
    }

    /// Builds the pipeline for `key`, its shader from the shader cache,
    /// unless already cached; the glslang and pipeline-creation
    /// milliseconds this call cost. `located` turns a shader error into
    /// the caller's located error.
    pub(crate) fn ensure_pipeline(
        &mut self,
        key: &PipelineKey,
        located: impl Fn(GenError) -> RenderError,
    ) -> Result<[f64; 2], RenderError> {
        if self.pipelines.contains_key(key) {
            return Ok([0.0; 2]);
        }
        let fetched = self.shaders.get(&key.source).map_err(located)?;
        let compile_ms = fetched.compile_ms();
        let shader = fetched.shader;
        let interface = &shader.glsl.interface;
        let attributes = vertex_attributes(&interface.vertex_inputs);
        let samplers: Vec<u32> = interface.samplers.iter().map(|s| s.binding).collect();
        // An exact-tier shader that blends reads the previous pass's levels.
        let previous_target_binding = interface
            .reads_target
            .then_some(texstage_shadergen::interface::PREVIOUS_TARGET_BINDING);
        let name = format!("texstage {}", key.source);
        let pipeline = self.ctx.create_pipeline(&vk::PipelineDesc {
            name: &name,
            vertex_spirv: &shader.vertex_spirv,
            fragment_spirv: &shader.fragment_spirv,
            vertex_stride: HostVertex::STRIDE,
            attributes: &attributes,
            topology: key.topology,
            uniform_binding: key.source.uniform_binding(&shader.glsl),
            sampler_bindings: &samplers,
            previous_target_binding,
            blend: key.state.to_vk(),
            target_format: key.format,
        })?;
        let pipeline_ms = pipeline.create_ms();
        self.pipelines
            .insert(key.clone(), CachedPipeline { shader, pipeline });
        Ok([compile_ms, pipeline_ms])
    }

    /// The context, and the pipeline and shader [`Renderer::ensure_pipeline`]
    /// built for `key`.
    #[allow(clippy::unreachable)] // an invariant of the renderer, not of input
    pub(crate) fn built(&self, key: &PipelineKey) -> (&vk::Context, &vk::Pipeline, &CachedShader) {
        let Some(cached) = self.pipelines.get(key) else {
            unreachable!("ensure_pipeline runs first")
        };
        (&self.ctx, &cached.pipeline, &cached.shader)
    }

    /// Renders a scene file: its own setup into the cleared target, then
    /// each `[[passes]]` entry loading what the earlier passes drew. The
    /// result is the last pass's, with every pass's compile, pipeline and
    /// frame times added up.
    pub fn render_scene(&mut self, scene: &Scene, frames: u32) -> Result<Rendered, RenderError> {
        let passes = prepare_passes(scene)?;
        self.render_passes(scene, &passes, frames)
    }

    /// [`Renderer::render_scene`] with the passes already prepared
    /// ([`prepare_passes`]), for callers that also hand them to the
    /// reference or report their warnings.
    pub fn render_passes(
        &mut self,
        scene: &Scene,
        passes: &[PreparedSetup],
        frames: u32,
    ) -> Result<Rendered, RenderError> {
        let mut last: Option<Rendered> = None;
        let specs: Vec<_> = scene.passes().collect();
        for prepared in passes {
            // A pass split on a card draws the geometry of the pass it came from.
            let pass = &specs[prepared.pass.min(specs.len() - 1)];
            // Each pass draws its own geometry (or the scene's).
            let drawn = pass_geometry(scene, pass.geometry, &prepared.setup)?;
            let setup_name = pass.setup_path.display().to_string();
            let mut out = self.draw(&DrawDesc {
                clear: scene.clear.to_unit(),
                frames,
                options: DrawOptions {
                    primitive: drawn.primitive,
                    centre: scene.api.pixel_centre(),
                    initial_rgba8: last.as_ref().map(|r| &r.rgba8[..]),
                    initial_levels: last.as_ref().and_then(|r| r.levels.as_deref()),
                    format: scene.format,
                    dither: prepared.dither.as_ref(),
                },
                ..DrawDesc::new(prepared, &setup_name, &drawn.data, scene.size)
            })?;
            if let Some(prev) = &last {
                out.compile_ms += prev.compile_ms;
                out.pipeline_ms += prev.pipeline_ms;
                // A frame is every pass: frame n's time is the sum of each pass's n-th draw.
                for (ms, prev_ms) in out.frame_ms.iter_mut().zip(&prev.frame_ms) {
                    *ms += prev_ms;
                }
            }
            last = Some(out);
        }
        // `prepare_passes` gives at least the scene's own setup; an empty
        // list from a caller is its mistake, reported.
        last.ok_or(RenderError::NoPasses)
    }

    /// Draws a prepared setup as `desc` says. At the exact tier the GPU
    /// draws what the reference evaluates ([`ReferenceDraw`]: texgen done
    /// per vertex on the host, the setup reading the generated sets) into
    /// the target's levels ([`crate::exact`]).
    pub fn draw(&mut self, desc: &DrawDesc<'_>) -> Result<Rendered, RenderError> {
        let prepared = desc.prepared;
        let exact = matches!(prepared.tier, Tier::Exact(_));
        let format = desc.options.format;
        let reference_draw =
            exact.then(|| ReferenceDraw::new(&prepared.setup, desc.vertices, desc.options.primitive));
        let (setup, vertices) = match &reference_draw {
            Some(d) => (&d.setup, &d.vertices[..]),
            None => (&prepared.setup, desc.vertices),
        };
        let located = |error: GenError| {
            let at = error.state().and_then(|state| setup.origin(state));
            let file = at.map_or_else(|| desc.setup_name.to_string(), |loc| loc.to_string());
            RenderError::Shader { file, error }
        };
        let dither = KeyDither::new(setup.render.dither_enable, desc.options.dither, format);
        // The pass's own tier (fast unless a card asked for another).
        let mut options = self.options;
        options.tier = prepared.tier;
        let mut key = texstage_shadergen::key_of(setup, &prepared.bindings.kinds(), &options)
            .map_err(located)?
            .with_dither(dither);
        let render = target_render_state(&setup.render, format);
        let (state, vk_format) = if exact {
            key = key.with_framebuffer(Some(crate::exact::key_framebuffer(setup, format)));
            (
                PipelineState::write_mask_only(&render),
                vk::TargetFormat::Rgba8Uint,
            )
        } else {
            (PipelineState::new(&render), vk_target_format(format))
        };
        // The key's own shader, or its tier's ubershader (crate::uber_state).
        let source = crate::uber_state::shader_source(&key, self.options.kind).map_err(located)?;
        let uber = matches!(source, ShaderSource::Uber(_));
        let pipeline_key = PipelineKey {
            source,
            state,
            topology: desc.options.topology(),
            format: vk_format,
        };
        let [compile_ms, pipeline_ms] = self.ensure_pipeline(&pipeline_key, located)?;
        let (ctx, pipeline, shader) = self.built(&pipeline_key);
        let caps = crate::samplers::DeviceCaps::of(ctx);
        let interface = &shader.glsl.interface;
        let uniforms = if uber {
            crate::uber_state::state_bytes(&key, setup)
        } else {
            uniform_bytes(setup, &interface.uniforms)
        };
        // Each sampled stage's binding, at its descriptor slot; the
        // ubershader's bound slots are the key's (crate::uber_state), not
        // its interface's.
        let samplers = if uber { &[][..] } else { &interface.samplers[..] };
        let mut bound: Vec<(&SamplerSlot, usize, &StageBinding)> = samplers
            .iter()
            .map(|slot| {
                let stage = slot.stage as usize;
                let binding = prepared.bindings.get(stage);
                #[allow(clippy::unreachable)] // an invariant of the key, not of input
                let binding = binding
                    .unwrap_or_else(|| unreachable!("the key only binds samplers for stages with a texture"));
                (slot, stage, binding)
            })
            .collect();
        if uber {
            bound = crate::uber_state::bound_bindings(&key, &interface.samplers, |stage| {
                prepared.bindings.get(stage)
            });
        }
        let mips: Vec<Vec<&[u8]>> = bound
            .iter()
            .map(|(_, _, b)| crate::samplers::mip_bytes(b))
            .collect();
        let mut textures = Vec::with_capacity(bound.len());
        for (&(slot, stage, binding), mips) in bound.iter().zip(&mips) {
            if exact {
                let layers = slot.view == SamplerView::CubeLayers;
                textures.push(crate::samplers::fetched_texture_data(
                    binding,
                    slot.binding,
                    layers,
                ));
                continue;
            }
            let sampler_error = |error: crate::samplers::SamplerError| {
                let at = setup.origin(error.state);
                let file = at.map_or_else(|| desc.setup_name.to_string(), |loc| loc.to_string());
                RenderError::Sampler { file, error }
            };
            textures.push(
                crate::samplers::texture_data(stage, binding, slot.binding, mips, caps)
                    .map_err(sampler_error)?,
            );
        }
        if uber {
            let used: Vec<u32> = bound.iter().map(|b| b.0.binding).collect();
            textures.extend(crate::uber_state::dummy_textures(&interface.samplers, &used));
        }
        // What the target holds before the draw, in its own terms: levels
        // for an exact-tier draw, RGBA8 otherwise.
        let initial: Option<Cow<'_, [u8]>> =
            match (exact, desc.options.initial_levels, desc.options.initial_rgba8) {
                (true, Some(levels), _) => Some(Cow::Borrowed(levels)),
                (true, None, Some(rgba8)) => Some(Cow::Owned(crate::exact::rgba8_to_levels(rgba8, format))),
                (false, _, Some(rgba8)) => Some(Cow::Borrowed(rgba8)),
                (false, Some(levels), None) => {
                    Some(Cow::Owned(crate::exact::levels_to_rgba8(levels, format)))
                }
                (_, None, None) => None,
            };
        let clear_color = if exact {
            vk::ClearColor::Levels(crate::exact::clear_levels(desc.clear, format))
        } else {
            vk::ClearColor::Unit(target_clear(desc.clear, format))
        };
        let out = ctx.draw(
            pipeline,
            &vk::DrawInputs {
                width: desc.size[0],
                height: desc.size[1],
                vertex_data: &HostVertex::to_floats(vertices),
                vertex_count: vertices.len() as u32,
                uniform_data: (!uniforms.is_empty()).then_some(&uniforms[..]),
                textures: &textures,
                clear_color,
                frames: desc.frames.max(1),
                viewport_offset: desc.options.viewport_offset(),
                initial_rgba8: initial.as_deref(),
            },
        )?;
        let (rgba8, levels) = if exact {
            (crate::exact::levels_to_rgba8(&out.rgba8, format), Some(out.rgba8))
        } else {
            (out.rgba8, None)
        };
        Ok(Rendered {
            width: out.width,
            height: out.height,
            rgba8,
            levels,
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
