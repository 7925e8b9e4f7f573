//! `texstage info`: devices, drivers, API versions and the limits that matter.

use anyhow::Result;

use crate::DeviceArgs;

pub(crate) fn info(device: &DeviceArgs) -> Result<()> {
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
        if d.driver_name == "llvmpipe" {
            say!(
                "      texture sampling: {}",
                texstage_vk::software_sampling::software_sampling()
            );
        }
        say!("      maxVertexInputAttributes {}, maxFragmentInputComponents {}, maxUniformBufferRange {}, maxSamplerAnisotropy {}", l.max_vertex_input_attributes, l.max_fragment_input_components, l.max_uniform_buffer_range, l.max_sampler_anisotropy);
    }
    say!(
        "validation layers: {}",
        if ctx.validation_enabled() { "on" } else { "off" }
    );
    Ok(())
}
