//! One offscreen draw: upload, record once, submit `frames` times, read back.
//!
//! Everything is created per draw and freed on return (simple and correct
//! beats fast here), except that the timed loop is only
//! `vkQueueSubmit` + `vkWaitForFences` of one pre-recorded command buffer,
//! so `frame_ms` measures drawing, not setup.
//!
//! Order of work, one function each:
//! 1. [`check_inputs`]: validate (`validate::draw_inputs`), before any Vulkan call;
//! 2. [`upload_buffers`]: host-visible vertex/uniform buffers, written directly;
//! 3. [`upload_textures`]: one staging buffer holding every mip level, one
//!    one-shot submit with UNDEFINED -> TRANSFER_DST -> SHADER_READ_ONLY_OPTIMAL
//!    barriers over all levels and one copy per level;
//! 4. [`create_target`] (target image + framebuffer + readback buffer, and
//!    the previous-target image for a pipeline that reads it) and
//!    [`write_descriptors`];
//! 5. record: [`record_previous_target`] for a pipeline that reads the
//!    target (clear or load it by transfer, then copy it into the sampled
//!    previous-target image), else [`record_initial_load`] for a later pass;
//!    [`record_pass`] (render pass: clear or load, draw; final layout
//!    TRANSFER_SRC), [`record_readback`] (copy image -> buffer,
//!    TRANSFER_WRITE -> HOST_READ barrier);
//! 6. [`submit_frames`]: submit `frames` times (fenced batches); map and copy the readback.

use std::sync::Arc;
use std::time::Instant;

use ash::vk;

use crate::buffer::{host_read_barrier, Buffer};
use crate::command::{pipeline_barrier, CommandPool, Fence};
use crate::context::Context;
use crate::descriptor::DescriptorPool;
use crate::device::DeviceShared;
use crate::error::{invalid, Result};
use crate::image::{
    color_layers, color_range, image_barrier, range_barrier, Framebuffer, Image, Layers, Sampler,
    COLOR_LAYERS,
};
use crate::pipeline::Pipeline;
use crate::types::{ClearColor, DrawInputs, RenderOutput, TextureData};
use crate::validate;

/// A texture uploaded for one draw.
struct Texture {
    binding: u32,
    image: Image,
    sampler: Sampler,
}

/// The host-written buffers of one draw: vertices and the uniform block.
struct HostBuffers {
    vertices: Option<Buffer>,
    /// The uniform block with its binding.
    uniform: Option<(u32, Buffer)>,
}

/// The render target of one draw and what goes in and out of it. Fields
/// drop in order: the framebuffer before the image it views.
struct Target {
    framebuffer: Framebuffer,
    image: Image,
    /// The pipeline's clearing or loading render pass.
    render_pass: vk::RenderPass,
    /// The contents to load before the draw (a later pass).
    initial: Option<Buffer>,
    /// The target as it was before the draw, sampled by the shader at the
    /// pipeline's previous-target binding.
    previous: Option<PreviousTarget>,
    readback: Buffer,
    /// The attachment's own bytes (2 a pixel for 16-bit targets).
    readback_bytes: usize,
}

/// The sampled copy of the target a pipeline with a previous-target
/// binding reads (`R8G8B8A8_UINT`, like the target).
struct PreviousTarget {
    binding: u32,
    image: Image,
    sampler: Sampler,
}

pub(crate) fn draw(ctx: &Context, pipeline: &Pipeline, inputs: &DrawInputs<'_>) -> Result<RenderOutput> {
    let target_bytes = check_inputs(ctx, pipeline, inputs)?;
    let shared = &ctx.shared;
    let pool = CommandPool::new(shared)?;

    // 2 + 3: uploads.
    let upload_start = Instant::now();
    let buffers = upload_buffers(shared, pipeline, inputs)?;
    let textures = upload_textures(shared, &pool, inputs.textures)?;
    let upload_ms = upload_start.elapsed().as_secs_f64() * 1e3;

    // 4: target, framebuffer, readback, descriptors.
    let target = create_target(shared, pipeline, inputs, target_bytes)?;
    let descriptors = write_descriptors(shared, pipeline, &buffers, &textures, target.previous.as_ref())?;

    // 5: record once.
    let dev = &shared.raw;
    let cb = pool.allocate(&format!("{} frame", pipeline.name()))?;
    // SIMULTANEOUS_USE: a batch of frames submits it while still pending.
    pool.record(cb, vk::CommandBufferUsageFlags::SIMULTANEOUS_USE, |cb| {
        if let Some(previous) = &target.previous {
            record_previous_target(dev, cb, &target, previous, inputs.clear_color);
        } else if let Some(initial) = &target.initial {
            record_initial_load(dev, cb, &target.image, initial);
        }
        record_pass(dev, cb, pipeline, inputs, &target, &buffers, descriptors.as_ref());
        record_readback(dev, cb, &target);
    })?;

    // 6: submit `frames` times, then read the target back.
    let frame_ms = submit_frames(shared, &pool, cb, inputs.frames)?;
    let mut raw = vec![0u8; target.readback_bytes];
    target.readback.read_into(&mut raw)?;
    Ok(RenderOutput {
        width: inputs.width,
        height: inputs.height,
        rgba8: pipeline.target_format.expand(&raw),
        frame_ms,
        upload_ms,
    })
}

/// Step 1: everything Vulkan would otherwise find out the hard way, before
/// any Vulkan call; returns the target's RGBA8 size in bytes.
fn check_inputs(ctx: &Context, pipeline: &Pipeline, inputs: &DrawInputs<'_>) -> Result<usize> {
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
    Ok(target_bytes)
}

/// Step 2: the host-visible vertex and uniform buffers, written directly.
fn upload_buffers(
    shared: &Arc<DeviceShared>,
    pipeline: &Pipeline,
    inputs: &DrawInputs<'_>,
) -> Result<HostBuffers> {
    let vertices = if pipeline.iface.vertex_stride > 0 {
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
            let usage = if pipeline.iface.uniform_is_storage {
                vk::BufferUsageFlags::STORAGE_BUFFER
            } else {
                vk::BufferUsageFlags::UNIFORM_BUFFER
            };
            let buffer = Buffer::host_visible(shared, data.len() as u64, usage, "uniforms")?;
            buffer.write(data)?;
            Some((binding, buffer))
        }
        _ => None,
    };
    Ok(HostBuffers { vertices, uniform })
}

/// Step 4: the target image and framebuffer, the initial contents to load
/// (a later pass) and the readback buffer.
fn create_target(
    shared: &Arc<DeviceShared>,
    pipeline: &Pipeline,
    inputs: &DrawInputs<'_>,
    target_bytes: usize,
) -> Result<Target> {
    let image = Image::new_2d(
        shared,
        (inputs.width, inputs.height, 1),
        pipeline.target_format.vk(),
        vk::ImageUsageFlags::COLOR_ATTACHMENT
            | vk::ImageUsageFlags::TRANSFER_SRC
            | vk::ImageUsageFlags::TRANSFER_DST,
        "render target",
    )?;
    let previous = match pipeline.iface.previous_target_binding {
        Some(binding) => Some(PreviousTarget {
            binding,
            image: Image::new_2d(
                shared,
                (inputs.width, inputs.height, 1),
                pipeline.target_format.vk(),
                vk::ImageUsageFlags::TRANSFER_DST | vk::ImageUsageFlags::SAMPLED,
                "previous target",
            )?,
            sampler: Sampler::nearest(shared, "previous target sampler")?,
        }),
        None => None,
    };
    // A target the shader reads is cleared or loaded by transfer before
    // the render pass (`record_previous_target`), which then loads it.
    let render_pass = match (inputs.initial_rgba8, &previous) {
        (Some(_), _) | (None, Some(_)) => pipeline.load_render_pass,
        (None, None) => pipeline.render_pass,
    };
    let framebuffer = Framebuffer::new(shared, render_pass, &image)?;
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
    Ok(Target {
        framebuffer,
        image,
        render_pass,
        initial,
        previous,
        readback,
        readback_bytes,
    })
}

/// Step 4: the descriptor set for the uniform block, the textures and the
/// previous target, when the pipeline has any.
fn write_descriptors(
    shared: &Arc<DeviceShared>,
    pipeline: &Pipeline,
    buffers: &HostBuffers,
    textures: &[Texture],
    previous: Option<&PreviousTarget>,
) -> Result<Option<DescriptorPool>> {
    if buffers.uniform.is_none() && textures.is_empty() && previous.is_none() {
        return Ok(None);
    }
    let pool = DescriptorPool::with_one_set(
        shared,
        pipeline.set_layout,
        buffers
            .uniform
            .is_some()
            .then(|| crate::descriptor::buffer_type(pipeline.iface.uniform_is_storage)),
        (textures.len() + usize::from(previous.is_some())) as u32,
    )?;
    let images: Vec<_> = textures
        .iter()
        .map(|t| (t.binding, t.image.view, t.sampler.raw))
        .chain(previous.map(|p| (p.binding, p.image.view, p.sampler.raw)))
        .collect();
    let uniform = buffers.uniform.as_ref().map(|(b, buf)| (*b, buf.raw, buf.size));
    pool.write(uniform, &images);
    Ok(Some(pool))
}

/// Step 5, for a later pass: copies the initial contents into the target.
fn record_initial_load(dev: &ash::Device, cb: vk::CommandBuffer, target: &Image, initial: &Buffer) {
    let to_dst = image_barrier(
        target.raw,
        (vk::ImageLayout::UNDEFINED, vk::AccessFlags::TRANSFER_READ),
        (
            vk::ImageLayout::TRANSFER_DST_OPTIMAL,
            vk::AccessFlags::TRANSFER_WRITE,
        ),
    );
    // Orders this frame's upload after the previous frame's readback copy of
    // the same image.
    pipeline_barrier(
        dev,
        cb,
        (vk::PipelineStageFlags::TRANSFER, vk::PipelineStageFlags::TRANSFER),
        &[],
        &[to_dst],
    );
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

/// An image barrier over level 0, layer 0 of `image`.
fn layout_barrier(
    image: &Image,
    (from, src): (vk::ImageLayout, vk::AccessFlags),
    (to, dst): (vk::ImageLayout, vk::AccessFlags),
) -> vk::ImageMemoryBarrier<'static> {
    image_barrier(image.raw, (from, src), (to, dst))
}

/// Step 5, for a pipeline that reads the target: the target cleared to
/// `clear` (`vkCmdClearColorImage`) or loaded with the initial contents,
/// then copied (`vkCmdCopyImage`) into the previous-target image, which
/// the fragment shader then samples; the target is left in
/// TRANSFER_DST_OPTIMAL for the loading render pass.
///
/// Layouts: target UNDEFINED → TRANSFER_DST (clear or load) →
/// TRANSFER_SRC (copy) → TRANSFER_DST; previous UNDEFINED → TRANSFER_DST
/// (copy) → SHADER_READ_ONLY_OPTIMAL (Vulkan specification, "Image
/// Layouts" and "Copying Data Between Images").
fn record_previous_target(
    dev: &ash::Device,
    cb: vk::CommandBuffer,
    target: &Target,
    previous: &PreviousTarget,
    clear: ClearColor,
) {
    use vk::AccessFlags as A;
    use vk::ImageLayout as L;
    use vk::PipelineStageFlags as S;
    let to_dst = layout_barrier(
        &target.image,
        (L::UNDEFINED, A::empty()),
        (L::TRANSFER_DST_OPTIMAL, A::TRANSFER_WRITE),
    );
    // Orders this frame's writes after the previous frame's readback copy of
    // the same image.
    pipeline_barrier(dev, cb, (S::TRANSFER, S::TRANSFER), &[], &[to_dst]);
    match &target.initial {
        Some(initial) => {
            let region = whole_image(target.image.extent);
            // SAFETY: the target is in TRANSFER_DST_OPTIMAL (barrier
            // above); the buffer holds width * height * 4 bytes (validated).
            unsafe {
                dev.cmd_copy_buffer_to_image(
                    cb,
                    initial.raw,
                    target.image.raw,
                    L::TRANSFER_DST_OPTIMAL,
                    &[region],
                )
            };
        }
        None => {
            let value = match clear {
                ClearColor::Unit(float32) => vk::ClearColorValue { float32 },
                ClearColor::Levels(uint32) => vk::ClearColorValue { uint32 },
            };
            // SAFETY: the target is in TRANSFER_DST_OPTIMAL with
            // TRANSFER_DST usage; the clear value's type matches its format
            // (validated: Levels for the integer target).
            unsafe {
                dev.cmd_clear_color_image(
                    cb,
                    target.image.raw,
                    L::TRANSFER_DST_OPTIMAL,
                    &value,
                    &[color_range(1, 1)],
                )
            };
        }
    }
    let before_copy = [
        layout_barrier(
            &target.image,
            (L::TRANSFER_DST_OPTIMAL, A::TRANSFER_WRITE),
            (L::TRANSFER_SRC_OPTIMAL, A::TRANSFER_READ),
        ),
        layout_barrier(
            &previous.image,
            (L::UNDEFINED, A::empty()),
            (L::TRANSFER_DST_OPTIMAL, A::TRANSFER_WRITE),
        ),
    ];
    // The clear or load before the copy's read, the previous frame's shader
    // reads of `previous` before the copy's write.
    pipeline_barrier(
        dev,
        cb,
        (S::TRANSFER | S::FRAGMENT_SHADER, S::TRANSFER),
        &[],
        &before_copy,
    );
    let region = vk::ImageCopy {
        src_subresource: COLOR_LAYERS,
        src_offset: vk::Offset3D::default(),
        dst_subresource: COLOR_LAYERS,
        dst_offset: vk::Offset3D::default(),
        extent: target.image.extent.into(),
    };
    // SAFETY: both images are width × height R8G8B8A8_UINT, in the layouts
    // named (barrier above), with TRANSFER_SRC / TRANSFER_DST usage.
    unsafe {
        dev.cmd_copy_image(
            cb,
            target.image.raw,
            L::TRANSFER_SRC_OPTIMAL,
            previous.image.raw,
            L::TRANSFER_DST_OPTIMAL,
            &[region],
        )
    };
    let after_copy = [
        layout_barrier(
            &previous.image,
            (L::TRANSFER_DST_OPTIMAL, A::TRANSFER_WRITE),
            (L::SHADER_READ_ONLY_OPTIMAL, A::SHADER_READ),
        ),
        layout_barrier(
            &target.image,
            (L::TRANSFER_SRC_OPTIMAL, A::empty()),
            (
                L::TRANSFER_DST_OPTIMAL,
                A::COLOR_ATTACHMENT_READ | A::COLOR_ATTACHMENT_WRITE,
            ),
        ),
    ];
    // The copy before the fragment shader's reads of `previous` and before
    // the render pass's attachment access.
    pipeline_barrier(
        dev,
        cb,
        (S::TRANSFER, S::FRAGMENT_SHADER | S::COLOR_ATTACHMENT_OUTPUT),
        &[],
        &after_copy,
    );
}

/// Step 5: the render pass (clear or load, then the draw; final layout
/// TRANSFER_SRC).
fn record_pass(
    dev: &ash::Device,
    cb: vk::CommandBuffer,
    pipeline: &Pipeline,
    inputs: &DrawInputs<'_>,
    target: &Target,
    buffers: &HostBuffers,
    descriptors: Option<&DescriptorPool>,
) {
    let color = match inputs.clear_color {
        ClearColor::Unit(float32) => vk::ClearColorValue { float32 },
        ClearColor::Levels(uint32) => vk::ClearColorValue { uint32 },
    };
    let clear = [vk::ClearValue { color }];
    let area = vk::Rect2D {
        offset: vk::Offset2D { x: 0, y: 0 },
        extent: target.image.extent,
    };
    let begin = vk::RenderPassBeginInfo::default()
        .render_pass(target.render_pass)
        .framebuffer(target.framebuffer.raw)
        .render_area(area)
        .clear_values(&clear);
    // SAFETY: `cb` is recording; framebuffer and render pass match.
    unsafe { dev.cmd_begin_render_pass(cb, &begin, vk::SubpassContents::INLINE) };
    // SAFETY: inside the render pass the pipeline was created for.
    unsafe { dev.cmd_bind_pipeline(cb, vk::PipelineBindPoint::GRAPHICS, pipeline.raw) };
    let viewport = vk::Viewport {
        x: inputs.viewport_offset[0],
        y: inputs.viewport_offset[1],
        width: inputs.width as f32,
        height: inputs.height as f32,
        min_depth: 0.0,
        max_depth: 1.0,
    };
    // SAFETY: the pipeline declares viewport and scissor dynamic, count 1.
    unsafe { dev.cmd_set_viewport(cb, 0, &[viewport]) };
    // SAFETY: as above.
    unsafe { dev.cmd_set_scissor(cb, 0, &[area]) };
    if let Some(vb) = &buffers.vertices {
        // SAFETY: binding 0 is the pipeline's only vertex binding.
        unsafe { dev.cmd_bind_vertex_buffers(cb, 0, &[vb.raw], &[0]) };
    }
    if let Some(d) = descriptors {
        // SAFETY: the set was allocated with the pipeline's set layout
        // and every binding was written (`write_descriptors`).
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
}

/// Step 5: copies the target to the readback buffer and makes the copy
/// visible to the host.
fn record_readback(dev: &ash::Device, cb: vk::CommandBuffer, target: &Target) {
    let region = whole_image(target.image.extent);
    // SAFETY: the target is in TRANSFER_SRC_OPTIMAL (render pass final
    // layout, ordered by its external dependency); the buffer holds
    // exactly width * height * bytes-per-pixel bytes.
    unsafe {
        dev.cmd_copy_image_to_buffer(
            cb,
            target.image.raw,
            vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
            target.readback.raw,
            &[region],
        )
    };
    // Makes the copy visible to the host.
    pipeline_barrier(
        dev,
        cb,
        (vk::PipelineStageFlags::TRANSFER, vk::PipelineStageFlags::HOST),
        &[host_read_barrier(target.readback.raw)],
        &[],
    );
}

/// Frames per fenced batch when more than one frame is drawn: the
/// yardsticks (Mesa's GL pipeline, the hand-written Vulkan shader) wait
/// once per batch of 40, texstage once per 10, so a frame's time is the
/// GPU's, not a fence round trip's, and a batch still ends often enough
/// for a median over a 50-frame run.
pub const FRAMES_PER_BATCH: u32 = 10;

/// Step 6: submits the recorded frame `frames` times: one frame alone,
/// fenced (a single draw's time); more in fenced batches of
/// [`FRAMES_PER_BATCH`] submits. Each frame's entry is its batch's time
/// divided by the batch's frames.
fn submit_frames(
    shared: &Arc<DeviceShared>,
    pool: &CommandPool,
    cb: vk::CommandBuffer,
    frames: u32,
) -> Result<Vec<f64>> {
    let fence = Fence::new(shared)?;
    let mut frame_ms = Vec::with_capacity(frames as usize);
    if frames <= 1 {
        frame_ms.push(pool.submit_recorded(cb, &fence)?);
        return Ok(frame_ms);
    }
    let mut left = frames;
    let mut first = true;
    while left > 0 {
        let n = left.min(FRAMES_PER_BATCH);
        if !first {
            fence.reset()?;
        }
        first = false;
        let ms = pool.submit_batch(cb, n, &fence)?;
        frame_ms.extend(std::iter::repeat_n(ms / f64::from(n), n as usize));
        left -= n;
    }
    Ok(frame_ms)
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
            Layers::of_texture(t.cube, t.cube_as_layers),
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
        // Every level and layer of each texture.
        let barrier = |image: &Image,
                       from: vk::ImageLayout,
                       to: vk::ImageLayout,
                       src: vk::AccessFlags,
                       dst: vk::AccessFlags| {
            range_barrier(
                image.raw,
                color_range(image.levels, image.layers),
                (from, src),
                (to, dst),
            )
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
        // The fresh images, every level and layer, to TRANSFER_DST before
        // the uploads.
        pipeline_barrier(
            dev,
            cb,
            (
                vk::PipelineStageFlags::TOP_OF_PIPE,
                vk::PipelineStageFlags::TRANSFER,
            ),
            &[],
            &to_dst,
        );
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
        // Orders the copies before any fragment shader read in later
        // submissions.
        pipeline_barrier(
            dev,
            cb,
            (
                vk::PipelineStageFlags::TRANSFER,
                vk::PipelineStageFlags::FRAGMENT_SHADER,
            ),
            &[],
            &to_read,
        );
    })?;
    Ok(out)
}
