//! One offscreen draw: upload, record once, submit `frames` times, read back.
//!
//! Everything is created per draw and freed on return (simple and correct
//! beats fast here), except that the timed loop is only
//! `vkQueueSubmit` + `vkWaitForFences` of one pre-recorded command buffer,
//! so `frame_ms` measures drawing, not setup.
//!
//! Order of work:
//! 1. validate (`validate::draw_inputs`), before any Vulkan call;
//! 2. host-visible vertex/uniform buffers, written directly;
//! 3. textures: one staging buffer holding every mip level, one one-shot
//!    submit with UNDEFINED -> TRANSFER_DST -> SHADER_READ_ONLY_OPTIMAL
//!    barriers over all levels and one copy per level;
//! 4. target image + framebuffer + readback buffer + descriptor set;
//! 5. record: render pass (clear, draw; final layout TRANSFER_SRC),
//!    copy image -> buffer, TRANSFER_WRITE -> HOST_READ barrier;
//! 6. submit/wait `frames` times; map and copy the readback.

use std::sync::Arc;
use std::time::Instant;

use ash::vk;

use crate::buffer::Buffer;
use crate::command::{CommandPool, Fence};
use crate::context::Context;
use crate::descriptor::DescriptorPool;
use crate::device::DeviceShared;
use crate::error::{invalid, Result};
use crate::image::{color_layers, color_range, Framebuffer, Image, Sampler, COLOR_LAYERS};
use crate::pipeline::Pipeline;
use crate::types::{DrawInputs, RenderOutput, TextureData};
use crate::validate;

/// A texture uploaded for one draw.
struct Texture {
    binding: u32,
    image: Image,
    sampler: Sampler,
}

pub(crate) fn draw(ctx: &Context, pipeline: &Pipeline, inputs: &DrawInputs<'_>) -> Result<RenderOutput> {
    if !Arc::ptr_eq(&ctx.shared, &pipeline.shared) {
        return invalid(format!(
            "pipeline {:?} was created by another Context",
            pipeline.name()
        ));
    }
    let target_bytes = validate::draw_inputs(
        &pipeline.iface,
        inputs,
        &ctx.info.limits,
        ctx.shared.enabled.mirror_clamp_to_edge,
    )?;
    validate::texture_samplers(
        inputs.textures,
        &ctx.info.limits,
        ctx.shared.enabled.custom_border_color,
    )?;
    let shared = &ctx.shared;
    let pool = CommandPool::new(shared)?;

    // 2 + 3: uploads.
    let upload_start = Instant::now();
    let vertex_buffer = if pipeline.iface.vertex_stride > 0 {
        let floats = inputs.vertex_count as usize * (pipeline.iface.vertex_stride / 4) as usize;
        let bytes: Vec<u8> = inputs.vertex_data[..floats]
            .iter()
            .flat_map(|f| f.to_ne_bytes())
            .collect();
        let buffer = Buffer::host_visible(
            shared,
            bytes.len() as u64,
            vk::BufferUsageFlags::VERTEX_BUFFER,
            "vertices",
        )?;
        buffer.write(&bytes)?;
        Some(buffer)
    } else {
        None
    };
    let uniform = match (pipeline.iface.uniform_binding, inputs.uniform_data) {
        (Some(binding), Some(data)) => {
            let buffer = Buffer::host_visible(
                shared,
                data.len() as u64,
                vk::BufferUsageFlags::UNIFORM_BUFFER,
                "uniforms",
            )?;
            buffer.write(data)?;
            Some((binding, buffer))
        }
        _ => None,
    };
    let textures = upload_textures(shared, &pool, inputs.textures)?;
    let upload_ms = upload_start.elapsed().as_secs_f64() * 1e3;

    // 4: target, framebuffer, readback, descriptors.
    let (width, height) = (inputs.width, inputs.height);
    let target = Image::new_2d(
        shared,
        (width, height, 1),
        pipeline.target_format.vk(),
        vk::ImageUsageFlags::COLOR_ATTACHMENT
            | vk::ImageUsageFlags::TRANSFER_SRC
            | vk::ImageUsageFlags::TRANSFER_DST,
        "render target",
    )?;
    let render_pass = match inputs.initial_rgba8 {
        Some(_) => pipeline.load_render_pass,
        None => pipeline.render_pass,
    };
    let framebuffer = Framebuffer::new(shared, render_pass, &target)?;
    let initial = match inputs.initial_rgba8.map(|b| pipeline.target_format.pack(b)) {
        Some(bytes) => {
            let buffer = Buffer::host_visible(
                shared,
                bytes.len() as u64,
                vk::BufferUsageFlags::TRANSFER_SRC,
                "initial target contents",
            )?;
            buffer.write(&bytes)?;
            Some(buffer)
        }
        None => None,
    };
    // The attachment's own bytes (2 a pixel for 16-bit targets), expanded
    // to RGBA8 after the read.
    let readback_bytes = target_bytes / 4 * pipeline.target_format.bytes_per_pixel();
    let readback = Buffer::host_visible(
        shared,
        readback_bytes as u64,
        vk::BufferUsageFlags::TRANSFER_DST,
        "readback",
    )?;
    let descriptors = if uniform.is_some() || !textures.is_empty() {
        let pool = DescriptorPool::with_one_set(
            shared,
            pipeline.set_layout,
            uniform.is_some(),
            textures.len() as u32,
        )?;
        let images: Vec<_> = textures
            .iter()
            .map(|t| (t.binding, t.image.view, t.sampler.raw))
            .collect();
        pool.write(uniform.as_ref().map(|(b, buf)| (*b, buf.raw, buf.size)), &images);
        Some(pool)
    } else {
        None
    };

    // 5: record once.
    let dev = &shared.raw;
    let cb = pool.allocate(&format!("{} frame", pipeline.name()))?;
    pool.record(cb, vk::CommandBufferUsageFlags::empty(), |cb| {
        let clear = [vk::ClearValue {
            color: vk::ClearColorValue {
                float32: inputs.clear_color,
            },
        }];
        let area = vk::Rect2D {
            offset: vk::Offset2D { x: 0, y: 0 },
            extent: target.extent,
        };
        if let Some(initial) = &initial {
            let to_dst = vk::ImageMemoryBarrier::default()
                .old_layout(vk::ImageLayout::UNDEFINED)
                .new_layout(vk::ImageLayout::TRANSFER_DST_OPTIMAL)
                .src_access_mask(vk::AccessFlags::TRANSFER_READ)
                .dst_access_mask(vk::AccessFlags::TRANSFER_WRITE)
                .src_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
                .dst_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
                .image(target.raw)
                .subresource_range(color_range(1, 1));
            // SAFETY: outside a render pass; orders this frame's upload after
            // the previous frame's readback copy of the same image.
            unsafe {
                dev.cmd_pipeline_barrier(
                    cb,
                    vk::PipelineStageFlags::TRANSFER,
                    vk::PipelineStageFlags::TRANSFER,
                    vk::DependencyFlags::empty(),
                    &[],
                    &[],
                    &[to_dst],
                )
            };
            let region = whole_image(target.extent);
            // SAFETY: the target is in TRANSFER_DST_OPTIMAL (barrier above);
            // the buffer holds width * height * 4 bytes (validated).
            unsafe {
                dev.cmd_copy_buffer_to_image(
                    cb,
                    initial.raw,
                    target.raw,
                    vk::ImageLayout::TRANSFER_DST_OPTIMAL,
                    &[region],
                )
            };
        }
        let begin = vk::RenderPassBeginInfo::default()
            .render_pass(render_pass)
            .framebuffer(framebuffer.raw)
            .render_area(area)
            .clear_values(&clear);
        // SAFETY: `cb` is recording; framebuffer and render pass match.
        unsafe { dev.cmd_begin_render_pass(cb, &begin, vk::SubpassContents::INLINE) };
        // SAFETY: inside the render pass the pipeline was created for.
        unsafe { dev.cmd_bind_pipeline(cb, vk::PipelineBindPoint::GRAPHICS, pipeline.raw) };
        let viewport = vk::Viewport {
            x: inputs.viewport_offset[0],
            y: inputs.viewport_offset[1],
            width: width as f32,
            height: height as f32,
            min_depth: 0.0,
            max_depth: 1.0,
        };
        // SAFETY: the pipeline declares viewport and scissor dynamic, count 1.
        unsafe { dev.cmd_set_viewport(cb, 0, &[viewport]) };
        // SAFETY: as above.
        unsafe { dev.cmd_set_scissor(cb, 0, &[area]) };
        if let Some(vb) = &vertex_buffer {
            // SAFETY: binding 0 is the pipeline's only vertex binding.
            unsafe { dev.cmd_bind_vertex_buffers(cb, 0, &[vb.raw], &[0]) };
        }
        if let Some(d) = &descriptors {
            // SAFETY: the set was allocated with the pipeline's set layout
            // and every binding was written above.
            unsafe {
                dev.cmd_bind_descriptor_sets(
                    cb,
                    vk::PipelineBindPoint::GRAPHICS,
                    pipeline.layout,
                    0,
                    &[d.set],
                    &[],
                )
            };
        }
        // SAFETY: vertex data covers `vertex_count` vertices (validated).
        unsafe { dev.cmd_draw(cb, inputs.vertex_count, 1, 0, 0) };
        // SAFETY: matches the begin above; leaves the target in TRANSFER_SRC.
        unsafe { dev.cmd_end_render_pass(cb) };
        let region = whole_image(target.extent);
        // SAFETY: the target is in TRANSFER_SRC_OPTIMAL (render pass final
        // layout, ordered by its external dependency); the buffer holds
        // exactly width * height * bytes-per-pixel bytes.
        unsafe {
            dev.cmd_copy_image_to_buffer(
                cb,
                target.raw,
                vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
                readback.raw,
                &[region],
            )
        };
        let to_host = vk::BufferMemoryBarrier::default()
            .src_access_mask(vk::AccessFlags::TRANSFER_WRITE)
            .dst_access_mask(vk::AccessFlags::HOST_READ)
            .src_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
            .dst_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
            .buffer(readback.raw)
            .offset(0)
            .size(vk::WHOLE_SIZE);
        // SAFETY: outside a render pass; makes the copy visible to the host.
        unsafe {
            dev.cmd_pipeline_barrier(
                cb,
                vk::PipelineStageFlags::TRANSFER,
                vk::PipelineStageFlags::HOST,
                vk::DependencyFlags::empty(),
                &[],
                &[to_host],
                &[],
            )
        };
    })?;

    // 6: submit `frames` times.
    let fence = Fence::new(shared)?;
    let mut frame_ms = Vec::with_capacity(inputs.frames as usize);
    for i in 0..inputs.frames {
        if i > 0 {
            fence.reset()?;
        }
        frame_ms.push(pool.submit_recorded(cb, &fence)?);
    }
    let mut raw = vec![0u8; readback_bytes];
    readback.read_into(&mut raw)?;
    let rgba8 = pipeline.target_format.expand(&raw);
    Ok(RenderOutput {
        width,
        height,
        rgba8,
        frame_ms,
        upload_ms,
    })
}

/// A copy of the whole target (level 0, layer 0) to or from a tightly packed buffer.
fn whole_image(extent: vk::Extent2D) -> vk::BufferImageCopy {
    vk::BufferImageCopy {
        buffer_offset: 0,
        buffer_row_length: 0,
        buffer_image_height: 0,
        image_subresource: COLOR_LAYERS,
        image_offset: vk::Offset3D::default(),
        image_extent: extent.into(),
    }
}

/// Level 0 then the further mip levels of `t`.
fn levels<'a>(t: &TextureData<'a>) -> Vec<&'a [u8]> {
    std::iter::once(t.rgba8)
        .chain(t.mip_levels.iter().copied())
        .collect()
}

/// Creates an image + sampler per texture and uploads them all through one
/// staging buffer and one one-shot submit.
fn upload_textures(
    shared: &Arc<DeviceShared>,
    pool: &CommandPool,
    textures: &[TextureData<'_>],
) -> Result<Vec<Texture>> {
    if textures.is_empty() {
        return Ok(Vec::new());
    }
    // Each level padded to a multiple of 8 bytes (see the offsets below).
    let total: u64 = textures
        .iter()
        .flat_map(levels)
        .map(|l| (l.len() as u64).next_multiple_of(8))
        .sum();
    let staging = Buffer::host_visible(
        shared,
        total,
        vk::BufferUsageFlags::TRANSFER_SRC,
        "texture staging",
    )?;
    let mut packed = Vec::with_capacity(total as usize);
    let mut out = Vec::with_capacity(textures.len());
    let mut offsets: Vec<Vec<u64>> = Vec::with_capacity(textures.len());
    for t in textures {
        // Each level starts at a multiple of 8 bytes, so every offset is a
        // multiple of the format's texel size (4 or 8), as copies require.
        let mut level_offsets = Vec::new();
        for level in levels(t) {
            level_offsets.push(packed.len() as u64);
            packed.extend_from_slice(level);
            packed.resize(packed.len().next_multiple_of(8), 0);
        }
        offsets.push(level_offsets);
        let name = format!("texture b{}", t.binding);
        let image = Image::new(
            shared,
            (t.width, t.height, 1 + t.mip_levels.len() as u32),
            t.cube,
            crate::image::texel_format(t.format),
            vk::ImageUsageFlags::TRANSFER_DST | vk::ImageUsageFlags::SAMPLED,
            &name,
        )?;
        let sampler = Sampler::new(shared, t, &format!("{name} sampler"))?;
        out.push(Texture {
            binding: t.binding,
            image,
            sampler,
        });
    }
    staging.write(&packed)?;

    let dev = &shared.raw;
    pool.submit_and_wait("texture upload", |cb| {
        let barrier = |image: &Image,
                       from: vk::ImageLayout,
                       to: vk::ImageLayout,
                       src: vk::AccessFlags,
                       dst: vk::AccessFlags| {
            vk::ImageMemoryBarrier::default()
                .old_layout(from)
                .new_layout(to)
                .src_access_mask(src)
                .dst_access_mask(dst)
                .src_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
                .dst_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
                .image(image.raw)
                .subresource_range(color_range(image.levels, image.layers))
        };
        let to_dst: Vec<_> = out
            .iter()
            .map(|t| {
                barrier(
                    &t.image,
                    vk::ImageLayout::UNDEFINED,
                    vk::ImageLayout::TRANSFER_DST_OPTIMAL,
                    vk::AccessFlags::empty(),
                    vk::AccessFlags::TRANSFER_WRITE,
                )
            })
            .collect();
        // SAFETY: `cb` is recording; fresh images, whole subresource.
        unsafe {
            dev.cmd_pipeline_barrier(
                cb,
                vk::PipelineStageFlags::TOP_OF_PIPE,
                vk::PipelineStageFlags::TRANSFER,
                vk::DependencyFlags::empty(),
                &[],
                &[],
                &to_dst,
            )
        };
        for (t, level_offsets) in out.iter().zip(&offsets) {
            let extent = t.image.extent;
            let regions: Vec<vk::BufferImageCopy> = level_offsets
                .iter()
                .enumerate()
                .map(|(level, offset)| vk::BufferImageCopy {
                    buffer_offset: *offset,
                    buffer_row_length: 0,
                    buffer_image_height: 0,
                    // A cube's faces lie one after another at this level's
                    // offset: one region copies all six layers.
                    image_subresource: color_layers(level as u32, t.image.layers),
                    image_offset: vk::Offset3D::default(),
                    image_extent: vk::Extent3D {
                        width: (extent.width >> level).max(1),
                        height: (extent.height >> level).max(1),
                        depth: 1,
                    },
                })
                .collect();
            // SAFETY: image in TRANSFER_DST_OPTIMAL, all levels; each region
            // is one existing level and lies inside the staging buffer (its
            // level's w*h*4 bytes were validated and packed at its offset).
            unsafe {
                dev.cmd_copy_buffer_to_image(
                    cb,
                    staging.raw,
                    t.image.raw,
                    vk::ImageLayout::TRANSFER_DST_OPTIMAL,
                    &regions,
                )
            };
        }
        let to_read: Vec<_> = out
            .iter()
            .map(|t| {
                barrier(
                    &t.image,
                    vk::ImageLayout::TRANSFER_DST_OPTIMAL,
                    vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
                    vk::AccessFlags::TRANSFER_WRITE,
                    vk::AccessFlags::SHADER_READ,
                )
            })
            .collect();
        // SAFETY: `cb` is recording; orders the copies before any fragment
        // shader read in later submissions.
        unsafe {
            dev.cmd_pipeline_barrier(
                cb,
                vk::PipelineStageFlags::TRANSFER,
                vk::PipelineStageFlags::FRAGMENT_SHADER,
                vk::DependencyFlags::empty(),
                &[],
                &[],
                &to_read,
            )
        };
    })?;
    Ok(out)
}
