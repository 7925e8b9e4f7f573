//! Graphics pipelines: shader modules, set layout, pipeline layout, render
//! pass and the pipeline itself, owned together by [`Pipeline`].
//!
//! The render pass has one attachment of the target format: loadOp CLEAR,
//! initial layout UNDEFINED, final layout TRANSFER_SRC_OPTIMAL, so the
//! draw's command buffer can copy it out right after `vkCmdEndRenderPass`.
//! Its two external dependencies order (a) the previous frame's copy
//! (a read) before this frame's attachment writes, and (b) the attachment
//! writes before the copy. Viewport and scissor are dynamic, set to the
//! target size at record time, so one pipeline serves any target size.

use std::sync::Arc;
use std::time::Instant;

use ash::vk;

use crate::conv::{map_blend_factor, map_blend_op, map_float_format, map_topology};
use crate::device::DeviceShared;
use crate::error::{vk_err, Result};
use crate::types::PipelineDesc;
use crate::validate::Interface;

/// A compiled graphics pipeline and everything it owns. Created by
/// [`crate::Context::create_pipeline`]; usable only with that context.
pub struct Pipeline {
    pub(crate) shared: Arc<DeviceShared>,
    pub(crate) iface: Interface,
    modules: [vk::ShaderModule; 2],
    pub(crate) set_layout: vk::DescriptorSetLayout,
    pub(crate) layout: vk::PipelineLayout,
    pub(crate) render_pass: vk::RenderPass,
    /// The same pass loading the target instead of clearing it (compatible
    /// with `render_pass`: load ops do not affect compatibility), for draws
    /// with [`crate::DrawInputs::initial_rgba8`].
    pub(crate) load_render_pass: vk::RenderPass,
    pub(crate) raw: vk::Pipeline,
    /// The colour attachment's format.
    pub(crate) target_format: crate::types::TargetFormat,
    create_ms: f64,
}

impl std::fmt::Debug for Pipeline {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Pipeline")
            .field("name", &self.iface.name)
            .field("create_ms", &self.create_ms)
            .finish_non_exhaustive()
    }
}

impl Pipeline {
    /// Milliseconds spent in `vkCreateShaderModule` (both) and
    /// `vkCreateGraphicsPipelines`.
    pub fn create_ms(&self) -> f64 {
        self.create_ms
    }

    /// The debug name given in [`PipelineDesc::name`].
    pub fn name(&self) -> &str {
        &self.iface.name
    }

    /// Builds the pipeline; `desc` was validated into `iface`.
    pub(crate) fn new(shared: &Arc<DeviceShared>, desc: &PipelineDesc<'_>, iface: Interface) -> Result<Self> {
        let dev = &shared.raw;
        let name = desc.name;
        let mut p = Pipeline {
            shared: Arc::clone(shared),
            iface,
            modules: [vk::ShaderModule::null(); 2],
            set_layout: vk::DescriptorSetLayout::null(),
            layout: vk::PipelineLayout::null(),
            render_pass: vk::RenderPass::null(),
            load_render_pass: vk::RenderPass::null(),
            raw: vk::Pipeline::null(),
            target_format: desc.target_format,
            create_ms: 0.0,
        };

        // The previous target is one more combined image sampler.
        let samplers: Vec<u32> = desc
            .sampler_bindings
            .iter()
            .copied()
            .chain(desc.previous_target_binding)
            .collect();
        p.set_layout = crate::descriptor::create_set_layout(
            shared,
            desc.uniform_binding,
            crate::descriptor::buffer_type(p.iface.uniform_is_storage),
            &samplers,
        )?;
        shared.name(p.set_layout, &format!("{name} set layout"));
        let set_layouts = [p.set_layout];
        let layout_info = vk::PipelineLayoutCreateInfo::default().set_layouts(&set_layouts);
        // SAFETY: one live set layout, no push constants.
        p.layout = unsafe { dev.create_pipeline_layout(&layout_info, None) }
            .map_err(vk_err("vkCreatePipelineLayout"))?;
        shared.name(p.layout, &format!("{name} layout"));

        let blending = desc.blend.is_some_and(|b| !b.is_replace());
        let format = desc.target_format.vk();
        p.render_pass = create_render_pass(shared, false, format)?;
        shared.name(p.render_pass, &format!("{name} render pass"));
        p.load_render_pass = create_render_pass(shared, true, format)?;
        shared.name(p.load_render_pass, &format!("{name} load render pass"));

        let start = Instant::now();
        for (slot, (code, stage)) in [(desc.vertex_spirv, "vs"), (desc.fragment_spirv, "fs")]
            .into_iter()
            .enumerate()
        {
            let info = vk::ShaderModuleCreateInfo::default().code(code);
            // SAFETY: `code` starts with the SPIR-V magic and parses into
            // whole instructions (checked by spirv::reflect); deeper
            // validity is the validation layer's job.
            p.modules[slot] =
                unsafe { dev.create_shader_module(&info, None) }.map_err(vk_err("vkCreateShaderModule"))?;
            shared.name(p.modules[slot], &format!("{name} {stage}"));
        }

        let stages = [
            vk::PipelineShaderStageCreateInfo::default()
                .stage(vk::ShaderStageFlags::VERTEX)
                .module(p.modules[0])
                .name(c"main"),
            vk::PipelineShaderStageCreateInfo::default()
                .stage(vk::ShaderStageFlags::FRAGMENT)
                .module(p.modules[1])
                .name(c"main"),
        ];
        let bindings = [vk::VertexInputBindingDescription {
            binding: 0,
            stride: desc.vertex_stride,
            input_rate: vk::VertexInputRate::VERTEX,
        }];
        let attributes: Vec<vk::VertexInputAttributeDescription> = desc
            .attributes
            .iter()
            .map(|a| vk::VertexInputAttributeDescription {
                location: a.location,
                binding: 0,
                format: map_float_format(a.components),
                offset: a.offset,
            })
            .collect();
        let mut vertex_input = vk::PipelineVertexInputStateCreateInfo::default();
        if !attributes.is_empty() {
            vertex_input = vertex_input
                .vertex_binding_descriptions(&bindings)
                .vertex_attribute_descriptions(&attributes);
        }
        let input_assembly =
            vk::PipelineInputAssemblyStateCreateInfo::default().topology(map_topology(desc.topology));
        let viewport = vk::PipelineViewportStateCreateInfo::default()
            .viewport_count(1)
            .scissor_count(1);
        let raster = vk::PipelineRasterizationStateCreateInfo::default()
            .polygon_mode(vk::PolygonMode::FILL)
            .cull_mode(vk::CullModeFlags::NONE)
            .front_face(vk::FrontFace::COUNTER_CLOCKWISE)
            .line_width(1.0);
        let multisample = vk::PipelineMultisampleStateCreateInfo::default()
            .rasterization_samples(vk::SampleCountFlags::TYPE_1);
        let mut attachment =
            vk::PipelineColorBlendAttachmentState::default().color_write_mask(vk::ColorComponentFlags::RGBA);
        let mut constants = [0.0; 4];
        if let Some(b) = desc.blend {
            attachment =
                attachment.color_write_mask(vk::ColorComponentFlags::from_raw(u32::from(b.write_mask & 0xf)));
        }
        if let Some(b) = desc.blend.filter(|_| blending) {
            attachment = attachment
                .blend_enable(true)
                .src_color_blend_factor(map_blend_factor(b.src_color))
                .dst_color_blend_factor(map_blend_factor(b.dst_color))
                .color_blend_op(map_blend_op(b.color_op))
                .src_alpha_blend_factor(map_blend_factor(b.src_alpha))
                .dst_alpha_blend_factor(map_blend_factor(b.dst_alpha))
                .alpha_blend_op(map_blend_op(b.alpha_op));
            constants = b.constant;
        }
        let attachments = [attachment];
        let blend = vk::PipelineColorBlendStateCreateInfo::default()
            .attachments(&attachments)
            .blend_constants(constants);
        let dynamic_states = [vk::DynamicState::VIEWPORT, vk::DynamicState::SCISSOR];
        let dynamic = vk::PipelineDynamicStateCreateInfo::default().dynamic_states(&dynamic_states);
        let info = [vk::GraphicsPipelineCreateInfo::default()
            .stages(&stages)
            .vertex_input_state(&vertex_input)
            .input_assembly_state(&input_assembly)
            .viewport_state(&viewport)
            .rasterization_state(&raster)
            .multisample_state(&multisample)
            .color_blend_state(&blend)
            .dynamic_state(&dynamic)
            .layout(p.layout)
            .render_pass(p.render_pass)
            .subpass(0)];
        // SAFETY: every state struct and array outlives the call; the
        // layout matches the shaders' declared resources and the vertex
        // input covers every shader input (validate::pipeline_desc); the
        // cache is internally synchronised and outlives this call.
        let raw = unsafe { dev.create_graphics_pipelines(shared.pipeline_cache, &info, None) }
            .map_err(|(_, e)| vk_err("vkCreateGraphicsPipelines")(e))?;
        p.raw = raw[0];
        p.create_ms = start.elapsed().as_secs_f64() * 1e3;
        shared.name(p.raw, name);
        Ok(p)
    }
}

/// The draw's render pass: clearing the target, or (`load`) keeping the
/// contents a transfer wrote (initial layout TRANSFER_DST_OPTIMAL). Both
/// have the same dependencies (transfer writes before colour-attachment
/// reads and writes), which render-pass compatibility requires.
fn create_render_pass(shared: &DeviceShared, load: bool, format: vk::Format) -> Result<vk::RenderPass> {
    let (load_op, initial_layout) = if load {
        (vk::AttachmentLoadOp::LOAD, vk::ImageLayout::TRANSFER_DST_OPTIMAL)
    } else {
        (vk::AttachmentLoadOp::CLEAR, vk::ImageLayout::UNDEFINED)
    };
    let attachment = [vk::AttachmentDescription::default()
        .format(format)
        .samples(vk::SampleCountFlags::TYPE_1)
        .load_op(load_op)
        .store_op(vk::AttachmentStoreOp::STORE)
        .stencil_load_op(vk::AttachmentLoadOp::DONT_CARE)
        .stencil_store_op(vk::AttachmentStoreOp::DONT_CARE)
        .initial_layout(initial_layout)
        .final_layout(vk::ImageLayout::TRANSFER_SRC_OPTIMAL)];
    let color_ref = [vk::AttachmentReference {
        attachment: 0,
        layout: vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL,
    }];
    let subpass = [vk::SubpassDescription::default()
        .pipeline_bind_point(vk::PipelineBindPoint::GRAPHICS)
        .color_attachments(&color_ref)];
    let attachment_access = vk::AccessFlags::COLOR_ATTACHMENT_WRITE | vk::AccessFlags::COLOR_ATTACHMENT_READ;
    let dependencies = [
        vk::SubpassDependency::default()
            .src_subpass(vk::SUBPASS_EXTERNAL)
            .dst_subpass(0)
            .src_stage_mask(
                vk::PipelineStageFlags::TRANSFER | vk::PipelineStageFlags::COLOR_ATTACHMENT_OUTPUT,
            )
            .src_access_mask(vk::AccessFlags::TRANSFER_WRITE)
            .dst_stage_mask(vk::PipelineStageFlags::COLOR_ATTACHMENT_OUTPUT)
            .dst_access_mask(attachment_access),
        vk::SubpassDependency::default()
            .src_subpass(0)
            .dst_subpass(vk::SUBPASS_EXTERNAL)
            .src_stage_mask(vk::PipelineStageFlags::COLOR_ATTACHMENT_OUTPUT)
            .src_access_mask(vk::AccessFlags::COLOR_ATTACHMENT_WRITE)
            .dst_stage_mask(vk::PipelineStageFlags::TRANSFER)
            .dst_access_mask(vk::AccessFlags::TRANSFER_READ),
    ];
    let info = vk::RenderPassCreateInfo::default()
        .attachments(&attachment)
        .subpasses(&subpass)
        .dependencies(&dependencies);
    // SAFETY: one attachment, one subpass, dependencies within range;
    // every array outlives the call.
    unsafe { shared.raw.create_render_pass(&info, None) }.map_err(vk_err("vkCreateRenderPass"))
}

impl Drop for Pipeline {
    fn drop(&mut self) {
        let dev = &self.shared.raw;
        // SAFETY (this and the five calls below): every draw with this pipeline was
        // fence-waited, so nothing pending uses these objects; each is
        // destroyed once, in reverse creation order; null handles (from a
        // failed `new`) are ignored by Vulkan.
        unsafe { dev.destroy_pipeline(self.raw, None) };
        // SAFETY: see above.
        unsafe { dev.destroy_shader_module(self.modules[1], None) };
        // SAFETY: see above.
        unsafe { dev.destroy_shader_module(self.modules[0], None) };
        // SAFETY: see above.
        unsafe { dev.destroy_render_pass(self.load_render_pass, None) };
        // SAFETY: see above.
        unsafe { dev.destroy_render_pass(self.render_pass, None) };
        // SAFETY: see above.
        unsafe { dev.destroy_pipeline_layout(self.layout, None) };
        // SAFETY: see above.
        unsafe { dev.destroy_descriptor_set_layout(self.set_layout, None) };
    }
}
