//! The logical device and everything resources share (wgpu-hal's
//! `DeviceShared`).
//!
//! `DeviceShared` sits behind an `Arc` held by the `Context`, by every
//! `Pipeline` and by every per-draw resource, so the device outlives all of
//! its children no matter the drop order. Its `Drop` waits idle, destroys
//! the pipeline cache, then the device, and then its `instance` field
//! drops, destroying the messenger and the instance: strict reverse
//! creation order (ash's `ExampleBase`).
//!
//! The one queue is behind a `Mutex` because `vkQueueSubmit` needs external
//! synchronisation and `Context` is `Sync`.

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Mutex, MutexGuard};

use ash::vk;

use crate::adapter::Adapter;
use crate::error::{vk_err, Result, VkError};
use crate::instance::InstanceShared;

/// Optional device capabilities that were enabled.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Enabled {
    pub(crate) mirror_clamp_to_edge: bool,
    pub(crate) robust_buffer_access: bool,
    /// `VK_EXT_custom_border_color` with `customBorderColors`.
    pub(crate) custom_border_color: bool,
}

pub(crate) struct DeviceShared {
    pub(crate) raw: ash::Device,
    /// The physical device it was opened on (surface queries need it).
    pub(crate) physical: vk::PhysicalDevice,
    /// `VK_KHR_swapchain` is enabled (the instance has a presentation).
    pub(crate) swapchain_enabled: bool,
    queue: Mutex<vk::Queue>,
    pub(crate) queue_family: u32,
    pub(crate) memory_properties: vk::PhysicalDeviceMemoryProperties,
    pub(crate) debug_utils: Option<ash::ext::debug_utils::Device>,
    pub(crate) enabled: Enabled,
    /// The context's pipeline cache, used by every pipeline; null until
    /// `Context::new` creates it, destroyed just before the device.
    pub(crate) pipeline_cache: vk::PipelineCache,
    /// The most device memory texstage may hold at once
    /// ([`crate::ContextDesc::memory_budget`]); `None` for the driver's limits only.
    pub(crate) memory_budget: Option<u64>,
    /// Bytes of device memory allocated and not yet freed.
    memory_in_use: AtomicU64,
    /// Dropped after `Drop::drop` has destroyed the device.
    pub(crate) instance: InstanceShared,
}

impl DeviceShared {
    /// Opens `adapter` (which must have a graphics queue family).
    pub(crate) fn new(instance: InstanceShared, adapter: &Adapter) -> Result<Self> {
        let queue_family = adapter.queue_family.ok_or(VkError::NoDevice)?;
        let priorities = [1.0_f32];
        let queue_info = [vk::DeviceQueueCreateInfo::default()
            .queue_family_index(queue_family)
            .queue_priorities(&priorities)];

        let mut extensions: Vec<*const std::ffi::c_char> = Vec::new();
        let mut enabled = Enabled::default();
        let mut features12 = vk::PhysicalDeviceVulkan12Features::default();
        // On 1.2+ use the core feature and leave the extension out
        // (VUID-VkDeviceCreateInfo-ppEnabledExtensionNames-02829 forbids the
        // extension beside a Vulkan12Features with the feature off).
        if adapter.mirror_clamp_feature_12 {
            features12 = features12.sampler_mirror_clamp_to_edge(true);
            enabled.mirror_clamp_to_edge = true;
        } else if adapter.mirror_clamp_extension {
            extensions.push(ash::khr::sampler_mirror_clamp_to_edge::NAME.as_ptr());
            enabled.mirror_clamp_to_edge = true;
        }
        // Robust buffer access makes a uniform block larger than the bound
        // range read zeros instead of being undefined behaviour; we cannot
        // reflect block sizes, so turn it on where it exists.
        enabled.robust_buffer_access = adapter.robust_buffer_access;
        let features =
            vk::PhysicalDeviceFeatures::default().robust_buffer_access(enabled.robust_buffer_access);
        // Arbitrary D3DSAMP_BORDERCOLORs; samplers give the format, so
        // customBorderColorWithoutFormat stays off.
        let mut custom_border =
            vk::PhysicalDeviceCustomBorderColorFeaturesEXT::default().custom_border_colors(true);
        if adapter.custom_border_color {
            extensions.push(ash::ext::custom_border_color::NAME.as_ptr());
            enabled.custom_border_color = true;
        }

        // A viewer's context presents: VK_KHR_swapchain, only then.
        let swapchain_enabled = instance.presentation;
        if swapchain_enabled {
            if !adapter.swapchain {
                return Err(VkError::Unsupported(format!(
                    "{} does not offer VK_KHR_swapchain: it cannot present to a window",
                    adapter.info.name
                )));
            }
            extensions.push(ash::khr::swapchain::NAME.as_ptr());
        }

        let mut create_info = vk::DeviceCreateInfo::default()
            .queue_create_infos(&queue_info)
            .enabled_extension_names(&extensions)
            .enabled_features(&features);
        if adapter.mirror_clamp_feature_12 {
            create_info = create_info.push_next(&mut features12);
        }
        if enabled.custom_border_color {
            create_info = create_info.push_next(&mut custom_border);
        }
        // SAFETY: `adapter.raw` belongs to `instance`; the create info and
        // every array it points to outlive the call; extensions/features
        // were checked as supported in `adapter::query`.
        let raw = unsafe { instance.raw.create_device(adapter.raw, &create_info, None) }
            .map_err(vk_err("vkCreateDevice"))?;
        // SAFETY: family `queue_family` was created with one queue.
        let queue = unsafe { raw.get_device_queue(queue_family, 0) };
        // SAFETY: `adapter.raw` belongs to `instance`.
        let memory_properties = unsafe { instance.raw.get_physical_device_memory_properties(adapter.raw) };
        let debug_utils = instance
            .debug_utils_enabled()
            .then(|| ash::ext::debug_utils::Device::new(&instance.raw, &raw));

        let shared = DeviceShared {
            raw,
            physical: adapter.raw,
            swapchain_enabled,
            queue: Mutex::new(queue),
            queue_family,
            memory_properties,
            debug_utils,
            enabled,
            pipeline_cache: vk::PipelineCache::null(),
            memory_budget: None,
            memory_in_use: AtomicU64::new(0),
            instance,
        };
        shared.name(queue, "texstage queue");
        Ok(shared)
    }

    /// Allocates `size` bytes of memory type `type_index`, refused with
    /// [`VkError::OutOfMemory`] before the call when it would take the
    /// memory in use past [`DeviceShared::memory_budget`]. Freed with
    /// [`DeviceShared::free_memory`] and the same size.
    pub(crate) fn allocate_memory(&self, size: u64, type_index: u32) -> Result<vk::DeviceMemory> {
        let before = self.memory_in_use.fetch_add(size, Ordering::SeqCst);
        if let Some(budget) = self.memory_budget {
            if before.saturating_add(size) > budget {
                self.memory_in_use.fetch_sub(size, Ordering::SeqCst);
                return Err(VkError::OutOfMemory {
                    call: "vkAllocateMemory",
                    result: format!(
                        "{size} more bytes would pass the memory budget of {budget} bytes \
                         ({before} in use; --max-device-memory / ContextDesc::memory_budget)"
                    ),
                });
            }
        }
        let alloc = vk::MemoryAllocateInfo::default()
            .allocation_size(size)
            .memory_type_index(type_index);
        // SAFETY: valid allocate info; the caller passes a type index from
        // `memory_type` of this device and the size its requirements gave.
        let memory = unsafe { self.raw.allocate_memory(&alloc, None) };
        memory.map_err(|e| {
            self.memory_in_use.fetch_sub(size, Ordering::SeqCst);
            vk_err("vkAllocateMemory")(e)
        })
    }

    /// Frees memory from [`DeviceShared::allocate_memory`] of `size` bytes;
    /// a null handle (nothing was allocated) is ignored.
    pub(crate) fn free_memory(&self, memory: vk::DeviceMemory, size: u64) {
        if memory == vk::DeviceMemory::null() {
            return;
        }
        // SAFETY: the caller destroyed what was bound to it and frees it once.
        unsafe { self.raw.free_memory(memory, None) };
        self.memory_in_use.fetch_sub(size, Ordering::SeqCst);
    }

    /// Bytes of device memory allocated and not yet freed.
    pub(crate) fn memory_in_use(&self) -> u64 {
        self.memory_in_use.load(Ordering::SeqCst)
    }

    /// Locks the queue for a submit or wait.
    pub(crate) fn queue(&self) -> MutexGuard<'_, vk::Queue> {
        self.queue.lock().unwrap_or_else(|p| p.into_inner())
    }

    /// Names an object of this device (no-op without debug utils).
    pub(crate) fn name<H: vk::Handle>(&self, handle: H, name: &str) {
        crate::debug::set_object_name(self.debug_utils.as_ref(), handle, name);
    }

    /// Index of a memory type allowed by `type_bits` with all of `required`,
    /// preferring one that also has `preferred`.
    pub(crate) fn memory_type(
        &self,
        type_bits: u32,
        required: vk::MemoryPropertyFlags,
        preferred: vk::MemoryPropertyFlags,
    ) -> Result<(u32, vk::MemoryPropertyFlags)> {
        find_memory_type(&self.memory_properties, type_bits, required, preferred).ok_or_else(|| {
            VkError::Unsupported(format!(
                "no memory type with {required:?} in type bits {type_bits:#x}"
            ))
        })
    }
}

impl Drop for DeviceShared {
    fn drop(&mut self) {
        // SAFETY: the last `Arc` is gone, so no other thread can use the
        // queue; waiting idle makes destroying safe even after an error path.
        let _ = unsafe { self.raw.device_wait_idle() };
        // SAFETY: every pipeline holds an `Arc<DeviceShared>`, so no
        // vkCreateGraphicsPipelines can be using the cache; null is ignored.
        unsafe { self.raw.destroy_pipeline_cache(self.pipeline_cache, None) };
        // SAFETY: every child object holds an `Arc<DeviceShared>`, so all of
        // them are already destroyed; the device is not used afterwards.
        unsafe { self.raw.destroy_device(None) };
        // `self.instance` drops next: messenger, then instance.
    }
}

/// Pure memory-type search (unit-tested).
pub(crate) fn find_memory_type(
    props: &vk::PhysicalDeviceMemoryProperties,
    type_bits: u32,
    required: vk::MemoryPropertyFlags,
    preferred: vk::MemoryPropertyFlags,
) -> Option<(u32, vk::MemoryPropertyFlags)> {
    let count = (props.memory_type_count as usize).min(props.memory_types.len());
    let candidates = || {
        props.memory_types[..count]
            .iter()
            .enumerate()
            .filter(move |(i, t)| type_bits & (1 << i) != 0 && t.property_flags.contains(required))
    };
    candidates()
        .find(|(_, t)| t.property_flags.contains(preferred))
        .or_else(|| candidates().next())
        .map(|(i, t)| (i as u32, t.property_flags))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn prefers_coherent_but_accepts_plain_host_visible() {
        let mut props = vk::PhysicalDeviceMemoryProperties {
            memory_type_count: 3,
            ..Default::default()
        };
        props.memory_types[0].property_flags = vk::MemoryPropertyFlags::DEVICE_LOCAL;
        props.memory_types[1].property_flags = vk::MemoryPropertyFlags::HOST_VISIBLE;
        props.memory_types[2].property_flags =
            vk::MemoryPropertyFlags::HOST_VISIBLE | vk::MemoryPropertyFlags::HOST_COHERENT;
        let hv = vk::MemoryPropertyFlags::HOST_VISIBLE;
        let hc = vk::MemoryPropertyFlags::HOST_COHERENT;
        assert_eq!(find_memory_type(&props, 0b111, hv, hc).map(|m| m.0), Some(2));
        assert_eq!(find_memory_type(&props, 0b011, hv, hc).map(|m| m.0), Some(1));
        assert_eq!(find_memory_type(&props, 0b001, hv, hc), None);
    }
}
