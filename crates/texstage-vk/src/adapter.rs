//! Physical devices: what [`enumerate_devices`] reports and how
//! [`crate::Context::new`] picks one (wgpu-hal's `adapter.rs`).
//!
//! Driver name/info come from `VkPhysicalDeviceDriverProperties`, which is
//! only chained when the device is 1.2+ or has `VK_KHR_driver_properties`
//! (chaining it otherwise is a validation error).
//! `MIRROR_CLAMP_TO_EDGE` is usable through `VK_KHR_sampler_mirror_clamp_to_edge`
//! or the 1.2 feature `samplerMirrorClampToEdge`; custom border colours
//! through `VK_EXT_custom_border_color` with its `customBorderColors`
//! feature (its features struct is only chained when the extension is listed).

use std::ffi::CStr;

use ash::vk;

use crate::conv::{device_type_name, device_type_rank, version_string};
use crate::error::{vk_err, Result, VkError};
use crate::instance::InstanceShared;
use crate::types::ValidationMode;

/// The device limits this crate checks inputs against (`VkPhysicalDeviceLimits`).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[allow(missing_docs)] // Each field is the Vulkan limit of the same name.
pub struct DeviceLimits {
    pub max_image_dimension_2d: u32,
    pub max_framebuffer_width: u32,
    pub max_framebuffer_height: u32,
    pub max_per_stage_descriptor_samplers: u32,
    pub max_per_stage_descriptor_sampled_images: u32,
    pub max_per_stage_descriptor_uniform_buffers: u32,
    pub max_bound_descriptor_sets: u32,
    pub max_vertex_input_attributes: u32,
    pub max_vertex_input_attribute_offset: u32,
    pub max_vertex_input_binding_stride: u32,
    pub max_vertex_output_components: u32,
    pub max_fragment_input_components: u32,
    pub max_uniform_buffer_range: u32,
    pub max_push_constants_size: u32,
    pub max_sampler_anisotropy: f32,
    pub max_sampler_lod_bias: f32,
    pub max_color_attachments: u32,
    pub max_memory_allocation_count: u32,
}

/// One physical device as [`enumerate_devices`] reports it.
#[derive(Debug, Clone, PartialEq)]
pub struct DeviceInfo {
    /// Position in [`enumerate_devices`]; valid for `ContextDesc::device_index`.
    pub index: usize,
    /// `deviceName`, e.g. `llvmpipe (LLVM 15.0.6, 256 bits)`.
    pub name: String,
    /// `"discrete-gpu"`, `"integrated-gpu"`, `"virtual-gpu"`, `"cpu"` or `"other"`.
    pub device_type: String,
    /// `driverName`, e.g. `llvmpipe`; empty when not reported.
    pub driver_name: String,
    /// `driverInfo`, e.g. `Mesa 22.3.6 (LLVM 15.0.6)`; empty when not reported.
    pub driver_info: String,
    /// The device's Vulkan version, e.g. `"1.3.230"`.
    pub api_version: String,
    /// Raw vendor-specific `driverVersion`.
    pub driver_version: u32,
    /// PCI vendor id (0x10005 for Mesa's software devices).
    pub vendor_id: u32,
    /// Vendor-specific device id.
    pub device_id: u32,
    /// `pipelineCacheUUID`: pipeline cache data is only valid on a device
    /// with the same vendor id, device id and this UUID.
    pub pipeline_cache_uuid: [u8; 16],
    /// Limits used for input validation.
    pub limits: DeviceLimits,
}

/// A physical device plus what `Context::new` needs to open it.
pub(crate) struct Adapter {
    pub(crate) raw: vk::PhysicalDevice,
    pub(crate) info: DeviceInfo,
    pub(crate) device_type: vk::PhysicalDeviceType,
    /// First queue family with GRAPHICS, if any.
    pub(crate) queue_family: Option<u32>,
    pub(crate) mirror_clamp_extension: bool,
    pub(crate) mirror_clamp_feature_12: bool,
    pub(crate) robust_buffer_access: bool,
    /// `VK_EXT_custom_border_color` is listed and `customBorderColors` is supported.
    pub(crate) custom_border_color: bool,
    /// `VK_KHR_swapchain` is listed.
    pub(crate) swapchain: bool,
}

/// Lists the physical devices, without validation or a debug messenger.
pub fn enumerate_devices() -> Result<Vec<DeviceInfo>> {
    let instance = InstanceShared::new(ValidationMode::Off, false, None)?;
    Ok(adapters(&instance)?.into_iter().map(|a| a.info).collect())
}

/// Queries every physical device of `instance`.
pub(crate) fn adapters(instance: &InstanceShared) -> Result<Vec<Adapter>> {
    // SAFETY: `instance.raw` is a live instance.
    let raws =
        unsafe { instance.raw.enumerate_physical_devices() }.map_err(vk_err("vkEnumeratePhysicalDevices"))?;
    raws.into_iter()
        .enumerate()
        .map(|(index, raw)| query(instance, index, raw))
        .collect()
}

fn has_extension(exts: &[vk::ExtensionProperties], name: &CStr) -> bool {
    exts.iter().any(|e| e.extension_name_as_c_str() == Ok(name))
}

fn query(instance: &InstanceShared, index: usize, raw: vk::PhysicalDevice) -> Result<Adapter> {
    let inst = &instance.raw;
    // SAFETY: `raw` came from this instance.
    let exts = unsafe { inst.enumerate_device_extension_properties(raw) }
        .map_err(vk_err("vkEnumerateDeviceExtensionProperties"))?;
    // SAFETY: `raw` came from this instance.
    let props = unsafe { inst.get_physical_device_properties(raw) };
    let api_version = props.api_version.min(instance.api_version);
    let is_12 = api_version >= vk::API_VERSION_1_2;

    let (driver_name, driver_info) = if is_12 || has_extension(&exts, ash::khr::driver_properties::NAME) {
        let mut driver = vk::PhysicalDeviceDriverProperties::default();
        let mut props2 = vk::PhysicalDeviceProperties2::default().push_next(&mut driver);
        // SAFETY: instance is 1.1+, `raw` is from it, and the chained struct
        // is supported (1.2 device or the extension is present).
        unsafe { inst.get_physical_device_properties2(raw, &mut props2) };
        let text = |r: std::result::Result<&CStr, _>| {
            r.map(|s: &CStr| s.to_string_lossy().into_owned())
                .unwrap_or_default()
        };
        (
            text(driver.driver_name_as_c_str()),
            text(driver.driver_info_as_c_str()),
        )
    } else {
        (String::new(), String::new())
    };

    let mut features12 = vk::PhysicalDeviceVulkan12Features::default();
    let mut custom_border = vk::PhysicalDeviceCustomBorderColorFeaturesEXT::default();
    let custom_border_listed = has_extension(&exts, ash::ext::custom_border_color::NAME);
    let mut features2 = vk::PhysicalDeviceFeatures2::default();
    if is_12 {
        features2 = features2.push_next(&mut features12);
    }
    if custom_border_listed {
        features2 = features2.push_next(&mut custom_border);
    }
    // SAFETY: instance is 1.1+, `raw` is from it; Vulkan12Features is only
    // chained for 1.2 devices, the custom-border features only when the
    // device lists the extension.
    unsafe { inst.get_physical_device_features2(raw, &mut features2) };
    let robust_buffer_access = features2.features.robust_buffer_access == vk::TRUE;
    let mirror_clamp_feature_12 = is_12 && features12.sampler_mirror_clamp_to_edge == vk::TRUE;
    let custom_border_color = custom_border_listed && custom_border.custom_border_colors == vk::TRUE;

    // SAFETY: `raw` came from this instance.
    let families = unsafe { inst.get_physical_device_queue_family_properties(raw) };
    let queue_family = families
        .iter()
        .position(|f| f.queue_flags.contains(vk::QueueFlags::GRAPHICS) && f.queue_count > 0)
        .map(|i| i as u32);

    let l = &props.limits;
    let limits = DeviceLimits {
        max_image_dimension_2d: l.max_image_dimension2_d,
        max_framebuffer_width: l.max_framebuffer_width,
        max_framebuffer_height: l.max_framebuffer_height,
        max_per_stage_descriptor_samplers: l.max_per_stage_descriptor_samplers,
        max_per_stage_descriptor_sampled_images: l.max_per_stage_descriptor_sampled_images,
        max_per_stage_descriptor_uniform_buffers: l.max_per_stage_descriptor_uniform_buffers,
        max_bound_descriptor_sets: l.max_bound_descriptor_sets,
        max_vertex_input_attributes: l.max_vertex_input_attributes,
        max_vertex_input_attribute_offset: l.max_vertex_input_attribute_offset,
        max_vertex_input_binding_stride: l.max_vertex_input_binding_stride,
        max_vertex_output_components: l.max_vertex_output_components,
        max_fragment_input_components: l.max_fragment_input_components,
        max_uniform_buffer_range: l.max_uniform_buffer_range,
        max_push_constants_size: l.max_push_constants_size,
        max_sampler_anisotropy: l.max_sampler_anisotropy,
        max_sampler_lod_bias: l.max_sampler_lod_bias,
        max_color_attachments: l.max_color_attachments,
        max_memory_allocation_count: l.max_memory_allocation_count,
    };
    let name = props
        .device_name_as_c_str()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    Ok(Adapter {
        raw,
        info: DeviceInfo {
            index,
            name,
            device_type: device_type_name(props.device_type).to_owned(),
            driver_name,
            driver_info,
            api_version: version_string(props.api_version),
            driver_version: props.driver_version,
            vendor_id: props.vendor_id,
            device_id: props.device_id,
            pipeline_cache_uuid: props.pipeline_cache_uuid,
            limits,
        },
        device_type: props.device_type,
        queue_family,
        mirror_clamp_extension: has_extension(&exts, ash::khr::sampler_mirror_clamp_to_edge::NAME),
        mirror_clamp_feature_12,
        robust_buffer_access,
        custom_border_color,
        swapchain: has_extension(&exts, ash::khr::swapchain::NAME),
    })
}

/// Picks the requested adapter, or the best-ranked one with a graphics queue.
pub(crate) fn select(mut adapters: Vec<Adapter>, index: Option<usize>) -> Result<Adapter> {
    match index {
        Some(i) if i >= adapters.len() => Err(VkError::DeviceIndex {
            index: i,
            count: adapters.len(),
            available: describe(&adapters),
        }),
        Some(i) => {
            let a = adapters.swap_remove(i);
            if a.queue_family.is_none() {
                return Err(VkError::InvalidInput(format!(
                    "device {i} ({}) has no graphics queue",
                    a.info.name
                )));
            }
            Ok(a)
        }
        None => {
            let best = adapters
                .iter()
                .enumerate()
                .filter(|(_, a)| a.queue_family.is_some())
                // `min_by_key` keeps the first of equals: enumeration order
                // breaks ties.
                .min_by_key(|(_, a)| device_type_rank(a.device_type))
                .map(|(i, _)| i)
                .ok_or(VkError::NoDevice)?;
            Ok(adapters.swap_remove(best))
        }
    }
}

fn describe(adapters: &[Adapter]) -> String {
    if adapters.is_empty() {
        return "  (none)".to_owned();
    }
    adapters
        .iter()
        .map(|a| {
            format!(
                "  {}: {} ({}, {} {})",
                a.info.index, a.info.name, a.info.device_type, a.info.driver_name, a.info.driver_info
            )
        })
        .collect::<Vec<_>>()
        .join("\n")
}
