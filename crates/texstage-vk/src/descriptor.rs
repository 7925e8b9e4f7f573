//! Descriptor-set layouts (owned by `Pipeline`) and per-draw descriptor
//! pools holding the draw's single set.
//!
//! Set 0 holds at most one buffer (vertex + fragment: a uniform block, or
//! a read-only storage buffer where the shaders declare one) and any
//! number of combined image samplers (fragment), each with count 1.

use std::sync::Arc;

use ash::vk;

use crate::device::DeviceShared;
use crate::error::{vk_err, Result};

/// <https://registry.khronos.org/vulkan/specs/1.3-extensions/man/html/vkCreateDescriptorSetLayout.html>
/// The descriptor type of the pipeline's buffer: a uniform block, or a
/// storage buffer (`storage`).
pub(crate) fn buffer_type(storage: bool) -> vk::DescriptorType {
    if storage {
        vk::DescriptorType::STORAGE_BUFFER
    } else {
        vk::DescriptorType::UNIFORM_BUFFER
    }
}

pub(crate) fn create_set_layout(
    shared: &DeviceShared,
    uniform_binding: Option<u32>,
    uniform_type: vk::DescriptorType,
    sampler_bindings: &[u32],
) -> Result<vk::DescriptorSetLayout> {
    let mut bindings: Vec<vk::DescriptorSetLayoutBinding<'_>> = Vec::new();
    if let Some(b) = uniform_binding {
        bindings.push(
            vk::DescriptorSetLayoutBinding::default()
                .binding(b)
                .descriptor_type(uniform_type)
                .descriptor_count(1)
                .stage_flags(vk::ShaderStageFlags::VERTEX | vk::ShaderStageFlags::FRAGMENT),
        );
    }
    for &b in sampler_bindings {
        bindings.push(
            vk::DescriptorSetLayoutBinding::default()
                .binding(b)
                .descriptor_type(vk::DescriptorType::COMBINED_IMAGE_SAMPLER)
                .descriptor_count(1)
                .stage_flags(vk::ShaderStageFlags::FRAGMENT),
        );
    }
    let info = vk::DescriptorSetLayoutCreateInfo::default().bindings(&bindings);
    // SAFETY: binding numbers are unique (validated by the caller) and
    // `bindings` outlives the call.
    unsafe { shared.raw.create_descriptor_set_layout(&info, None) }
        .map_err(vk_err("vkCreateDescriptorSetLayout"))
}

/// A pool sized for exactly one set of a given layout, plus that set.
pub(crate) struct DescriptorPool {
    shared: Arc<DeviceShared>,
    raw: vk::DescriptorPool,
    pub(crate) set: vk::DescriptorSet,
    /// The type of the set's buffer binding.
    buffer_type: vk::DescriptorType,
}

impl DescriptorPool {
    /// Creates the pool and allocates one set of `layout`, whose buffer
    /// binding (if `buffer`) has that type.
    /// Needs at least one descriptor (`buffer.is_some() || samplers > 0`).
    pub(crate) fn with_one_set(
        shared: &Arc<DeviceShared>,
        layout: vk::DescriptorSetLayout,
        buffer: Option<vk::DescriptorType>,
        samplers: u32,
    ) -> Result<Self> {
        let mut sizes = Vec::new();
        if let Some(ty) = buffer {
            sizes.push(vk::DescriptorPoolSize {
                ty,
                descriptor_count: 1,
            });
        }
        if samplers > 0 {
            sizes.push(vk::DescriptorPoolSize {
                ty: vk::DescriptorType::COMBINED_IMAGE_SAMPLER,
                descriptor_count: samplers,
            });
        }
        let info = vk::DescriptorPoolCreateInfo::default()
            .max_sets(1)
            .pool_sizes(&sizes);
        // SAFETY: valid create info with non-zero counts.
        let raw = unsafe { shared.raw.create_descriptor_pool(&info, None) }
            .map_err(vk_err("vkCreateDescriptorPool"))?;
        let mut pool = DescriptorPool {
            shared: Arc::clone(shared),
            raw,
            set: vk::DescriptorSet::null(),
            buffer_type: buffer.unwrap_or(vk::DescriptorType::UNIFORM_BUFFER),
        };
        let layouts = [layout];
        let alloc = vk::DescriptorSetAllocateInfo::default()
            .descriptor_pool(raw)
            .set_layouts(&layouts);
        // SAFETY: the pool was sized for exactly this layout.
        let sets = unsafe { shared.raw.allocate_descriptor_sets(&alloc) }
            .map_err(vk_err("vkAllocateDescriptorSets"))?;
        pool.set = sets[0];
        Ok(pool)
    }

    /// Points the set's bindings at `uniform` (buffer, bytes) and at
    /// `(binding, view, sampler)` images in SHADER_READ_ONLY_OPTIMAL.
    pub(crate) fn write(
        &self,
        uniform: Option<(u32, vk::Buffer, u64)>,
        images: &[(u32, vk::ImageView, vk::Sampler)],
    ) {
        let buffer_infos: Vec<[vk::DescriptorBufferInfo; 1]> = uniform
            .iter()
            .map(|&(_, buffer, range)| {
                [vk::DescriptorBufferInfo {
                    buffer,
                    offset: 0,
                    range,
                }]
            })
            .collect();
        let image_infos: Vec<[vk::DescriptorImageInfo; 1]> = images
            .iter()
            .map(|&(_, image_view, sampler)| {
                [vk::DescriptorImageInfo {
                    sampler,
                    image_view,
                    image_layout: vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
                }]
            })
            .collect();
        let mut writes = Vec::new();
        for (info, &(binding, _, _)) in buffer_infos.iter().zip(uniform.iter()) {
            writes.push(
                vk::WriteDescriptorSet::default()
                    .dst_set(self.set)
                    .dst_binding(binding)
                    .descriptor_type(self.buffer_type)
                    .buffer_info(info),
            );
        }
        for (info, &(binding, _, _)) in image_infos.iter().zip(images) {
            writes.push(
                vk::WriteDescriptorSet::default()
                    .dst_set(self.set)
                    .dst_binding(binding)
                    .descriptor_type(vk::DescriptorType::COMBINED_IMAGE_SAMPLER)
                    .image_info(info),
            );
        }
        // SAFETY: the set is not in use by a pending command buffer, and the
        // bindings, types and handles match its layout (validated inputs).
        unsafe { self.shared.raw.update_descriptor_sets(&writes, &[]) };
    }
}

impl Drop for DescriptorPool {
    fn drop(&mut self) {
        // SAFETY: the set is not used by pending work (fence-waited);
        // destroying the pool frees it.
        unsafe { self.shared.raw.destroy_descriptor_pool(self.raw, None) };
    }
}
