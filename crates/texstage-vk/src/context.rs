//! [`Context`]: the public entry point (instance + device), as ash's
//! `ExampleBase` but with shared ownership.
//!
//! The context holds an `Arc<DeviceShared>`; so does every [`Pipeline`].
//! The device's one `VkPipelineCache` (see `pipeline_cache.rs`) is created
//! right after the device and serves every pipeline of the context.
//! Dropping the context waits for the device to go idle; the device, the
//! debug messenger and the instance are destroyed, in that order, when the
//! last `Arc` goes (so a pipeline may outlive its context).

use std::sync::Arc;

use ash::vk;

use crate::adapter::{self, DeviceInfo};
use crate::device::DeviceShared;
use crate::error::{Result, VkError};
use crate::instance::InstanceShared;
use crate::pipeline::Pipeline;
use crate::pipeline_cache::{self, PipelineCacheStatus};
use crate::types::{ContextDesc, DrawInputs, PipelineDesc, RenderOutput};
use crate::{spirv, validate};

/// A Vulkan instance and device ready to create pipelines and draw.
///
/// `Context` is `Send + Sync`; draws from several threads are serialised
/// only at queue submission.
pub struct Context {
    pub(crate) shared: Arc<DeviceShared>,
    pub(crate) info: DeviceInfo,
    cache_status: PipelineCacheStatus,
}

impl std::fmt::Debug for Context {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Context")
            .field("device", &self.info.name)
            .field("validation", &self.validation_enabled())
            .field("pipeline_cache", &self.cache_status)
            .finish_non_exhaustive()
    }
}

impl Context {
    /// Creates the instance (with validation per `desc.validation`), picks a
    /// device and opens it.
    pub fn new(desc: &ContextDesc) -> Result<Context> {
        let instance = InstanceShared::new(desc.validation, true, desc.presentation.as_ref())?;
        let adapters = adapter::adapters(&instance)?;
        if adapters.is_empty() && desc.device_index.is_none() {
            return Err(VkError::NoDevice);
        }
        let chosen = adapter::select(adapters, desc.device_index)?;
        let mut shared = DeviceShared::new(instance, &chosen)?;
        shared.memory_budget = desc.memory_budget;
        // On error `shared` drops and destroys the device.
        let (cache, cache_status) =
            pipeline_cache::create(&shared.raw, &chosen.info, desc.pipeline_cache.as_deref())?;
        shared.pipeline_cache = cache;
        shared.name(cache, "texstage pipeline cache");
        Ok(Context {
            shared: Arc::new(shared),
            info: chosen.info,
            cache_status,
        })
    }

    /// Whether [`ContextDesc::pipeline_cache`] was used, and if not, why.
    pub fn pipeline_cache_status(&self) -> &PipelineCacheStatus {
        &self.cache_status
    }

    /// The pipeline cache's current contents (every pipeline created so
    /// far, plus the initial data when it was loaded), for
    /// [`ContextDesc::pipeline_cache`] of a later context on this device.
    pub fn pipeline_cache_data(&self) -> Result<Vec<u8>> {
        pipeline_cache::data(&self.shared.raw, self.shared.pipeline_cache)
    }

    /// Bytes of device memory the context holds now (buffers, images,
    /// cached targets); compare [`ContextDesc::memory_budget`].
    pub fn memory_in_use(&self) -> u64 {
        self.shared.memory_in_use()
    }

    /// The opened device.
    pub fn device_info(&self) -> &DeviceInfo {
        &self.info
    }

    /// Whether `VK_LAYER_KHRONOS_validation` is active.
    pub fn validation_enabled(&self) -> bool {
        self.shared.instance.validation
    }

    /// Whether [`crate::AddressMode::MirrorClampToEdge`] may be used.
    pub fn supports_mirror_clamp_to_edge(&self) -> bool {
        self.shared.enabled.mirror_clamp_to_edge
    }

    /// Whether [`crate::BorderColor::Custom`] may be used
    /// (`VK_EXT_custom_border_color` with `customBorderColors`).
    pub fn supports_custom_border_color(&self) -> bool {
        self.shared.enabled.custom_border_color
    }

    /// Validates `desc` (SPIR-V interface against the layout, attributes
    /// against the limits) and builds the pipeline.
    pub fn create_pipeline(&self, desc: &PipelineDesc<'_>) -> Result<Pipeline> {
        let reflect = |words: &[u32], which: &str| {
            spirv::reflect(words)
                .map_err(|e| VkError::InvalidInput(format!("pipeline {:?}: {which}: {e}", desc.name)))
        };
        let vs = reflect(desc.vertex_spirv, "vertex_spirv")?;
        let fs = reflect(desc.fragment_spirv, "fragment_spirv")?;
        let iface = validate::pipeline_desc(desc, &self.info.limits, &vs, &fs)?;
        Pipeline::new(&self.shared, desc, iface)
    }

    /// Renders `inputs` with `pipeline` into a fresh target and reads it back.
    pub fn draw(&self, pipeline: &Pipeline, inputs: &DrawInputs<'_>) -> Result<RenderOutput> {
        crate::draw::draw(self, pipeline, inputs)
    }

    /// Makes one deliberately invalid call (a sampler with `maxLod < minLod`,
    /// VUID-VkSamplerCreateInfo-maxLod-01973) so tests can prove the
    /// validation canary fires. Does nothing and returns `false` unless
    /// validation is enabled (the layer then intercepts the call).
    #[doc(hidden)]
    pub fn debug_trigger_validation_error(&self) -> bool {
        if !self.validation_enabled() {
            return false;
        }
        let info = vk::SamplerCreateInfo::default().min_lod(1.0).max_lod(0.0);
        // SAFETY: the validation layer is active and reports (and skips)
        // this call; were it forwarded, a sampler with an inverted LOD
        // clamp is still harmless to the driver and is destroyed below.
        let result = unsafe { self.shared.raw.create_sampler(&info, None) };
        if let Ok(sampler) = result {
            // SAFETY: just created, never used.
            unsafe { self.shared.raw.destroy_sampler(sampler, None) };
        }
        true
    }

    /// Creates one small buffer and never destroys it, so tests can prove
    /// the validation layer reports an object left alive at device
    /// destruction (VUID-vkDestroyDevice-device-05137). Does nothing and
    /// returns `false` unless validation is enabled.
    #[doc(hidden)]
    pub fn debug_leak_buffer(&self) -> bool {
        if !self.validation_enabled() {
            return false;
        }
        let info = vk::BufferCreateInfo::default()
            .size(16)
            .usage(vk::BufferUsageFlags::UNIFORM_BUFFER)
            .sharing_mode(vk::SharingMode::EXCLUSIVE);
        // SAFETY: valid create info; the buffer is never bound or used, and
        // is deliberately left for the layer to report at vkDestroyDevice.
        let created = unsafe { self.shared.raw.create_buffer(&info, None) };
        created.is_ok()
    }
}

impl Drop for Context {
    fn drop(&mut self) {
        let _queue = self.shared.queue();
        // SAFETY: the queue lock is held (external synchronisation of the
        // device's only queue). Every draw already waits on its fences;
        // this is the belt to those braces before the device may go.
        let _ = unsafe { self.shared.raw.device_wait_idle() };
    }
}
