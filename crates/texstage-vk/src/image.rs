//! 2D and cube images with memory and a view, samplers and framebuffers (RAII).
//!
//! All images are OPTIMAL tiling, exclusive to the single queue family; a
//! 2D image has one layer, a cube six (`CUBE_COMPATIBLE`, viewed as
//! `VK_IMAGE_VIEW_TYPE_CUBE`, or as `VK_IMAGE_VIEW_TYPE_2D_ARRAY` for a
//! shader that reads the faces with `texelFetch`; layers +X −X +Y −Y +Z −Z); textures may have mip levels (uploaded by
//! the caller, never generated on the device). Layouts are managed by the
//! caller (`draw.rs`): textures go UNDEFINED -> TRANSFER_DST ->
//! SHADER_READ_ONLY_OPTIMAL, the render target is transitioned by the
//! render pass itself.

use std::sync::Arc;

use ash::vk;

use crate::conv::{custom_border_color, map_address_mode, map_border_color, map_filter, map_mipmap_mode};
use crate::device::DeviceShared;
use crate::error::{vk_err, Result};
use crate::types::TextureData;

/// The one colour format used for textures and targets.
pub(crate) const FORMAT: vk::Format = vk::Format::R8G8B8A8_UNORM;

/// The Vulkan format of a texture's texels.
pub(crate) fn texel_format(f: crate::types::TexelFormat) -> vk::Format {
    match f {
        crate::types::TexelFormat::Rgba8Unorm => FORMAT,
        crate::types::TexelFormat::Rgba16Float => vk::Format::R16G16B16A16_SFLOAT,
    }
}

/// A layout transition of level 0, layer 0 of `image`, with the access
/// masks on either side, on one queue family.
pub(crate) fn image_barrier(
    image: vk::Image,
    from: (vk::ImageLayout, vk::AccessFlags),
    to: (vk::ImageLayout, vk::AccessFlags),
) -> vk::ImageMemoryBarrier<'static> {
    range_barrier(image, color_range(1, 1), from, to)
}

/// [`image_barrier`] over the subresources `range` of `image`.
pub(crate) fn range_barrier(
    image: vk::Image,
    range: vk::ImageSubresourceRange,
    (from, src): (vk::ImageLayout, vk::AccessFlags),
    (to, dst): (vk::ImageLayout, vk::AccessFlags),
) -> vk::ImageMemoryBarrier<'static> {
    vk::ImageMemoryBarrier::default()
        .old_layout(from)
        .new_layout(to)
        .src_access_mask(src)
        .dst_access_mask(dst)
        .src_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
        .dst_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
        .image(image)
        .subresource_range(range)
}

/// Levels `0..levels` of layers `0..layers`.
pub(crate) const fn color_range(levels: u32, layers: u32) -> vk::ImageSubresourceRange {
    vk::ImageSubresourceRange {
        aspect_mask: vk::ImageAspectFlags::COLOR,
        base_mip_level: 0,
        level_count: levels,
        base_array_layer: 0,
        layer_count: layers,
    }
}

/// Mip level `level` of layers `0..layers`.
pub(crate) const fn color_layers(level: u32, layers: u32) -> vk::ImageSubresourceLayers {
    vk::ImageSubresourceLayers {
        aspect_mask: vk::ImageAspectFlags::COLOR,
        mip_level: level,
        base_array_layer: 0,
        layer_count: layers,
    }
}

pub(crate) const COLOR_LAYERS: vk::ImageSubresourceLayers = color_layers(0, 1);

/// An image's layers and how its view shows them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Layers {
    /// One layer, a 2D view.
    Flat,
    /// Six `CUBE_COMPATIBLE` layers, a cube view.
    Cube,
    /// Six `CUBE_COMPATIBLE` layers, a 2D-array view of them.
    CubeAsArray,
}

impl Layers {
    /// The layers of a texture: `cube` viewed as a cube, or with
    /// `as_array` as a 2D array.
    pub(crate) fn of_texture(cube: bool, as_array: bool) -> Self {
        match (cube, as_array) {
            (false, _) => Layers::Flat,
            (true, false) => Layers::Cube,
            (true, true) => Layers::CubeAsArray,
        }
    }
}

pub(crate) struct Image {
    shared: Arc<DeviceShared>,
    pub(crate) raw: vk::Image,
    memory: vk::DeviceMemory,
    /// Bytes allocated for `memory` (the requirements' size).
    allocated: u64,
    pub(crate) view: vk::ImageView,
    pub(crate) extent: vk::Extent2D,
    pub(crate) levels: u32,
    /// 1, or 6 for a cube.
    pub(crate) layers: u32,
}

impl Image {
    /// A device-local `format` image of `levels` mip levels with a view of
    /// all of them. Sizes and level counts are pre-validated.
    ///
    /// <https://registry.khronos.org/vulkan/specs/1.3-extensions/man/html/vkCreateImage.html>
    pub(crate) fn new_2d(
        shared: &Arc<DeviceShared>,
        dims: (u32, u32, u32),
        format: vk::Format,
        usage: vk::ImageUsageFlags,
        name: &str,
    ) -> Result<Self> {
        Self::new(shared, dims, Layers::Flat, format, usage, name)
    }

    /// [`Image::new_2d`], or with [`Layers::Cube`] a six-layer
    /// `CUBE_COMPATIBLE` image (square, pre-validated) with a `CUBE` view,
    /// with [`Layers::CubeAsArray`] the same image with a `2D_ARRAY` view.
    ///
    /// <https://registry.khronos.org/vulkan/specs/1.3-extensions/man/html/VkImageViewType.html>
    pub(crate) fn new(
        shared: &Arc<DeviceShared>,
        (width, height, levels): (u32, u32, u32),
        kind: Layers,
        format: vk::Format,
        usage: vk::ImageUsageFlags,
        name: &str,
    ) -> Result<Self> {
        let dev = &shared.raw;
        let extent = vk::Extent2D { width, height };
        let cube = kind != Layers::Flat;
        let layers = if cube { 6 } else { 1 };
        let flags = if cube {
            vk::ImageCreateFlags::CUBE_COMPATIBLE
        } else {
            vk::ImageCreateFlags::empty()
        };
        let info = vk::ImageCreateInfo::default()
            .flags(flags)
            .image_type(vk::ImageType::TYPE_2D)
            .format(format)
            .extent(extent.into())
            .mip_levels(levels)
            .array_layers(layers)
            .samples(vk::SampleCountFlags::TYPE_1)
            .tiling(vk::ImageTiling::OPTIMAL)
            .usage(usage)
            .sharing_mode(vk::SharingMode::EXCLUSIVE)
            .initial_layout(vk::ImageLayout::UNDEFINED);
        // SAFETY: valid create info; extent checked against
        // maxImageDimension2D (a cube: square) and `levels` against the full
        // chain by the caller.
        let raw = unsafe { dev.create_image(&info, None) }.map_err(vk_err("vkCreateImage"))?;
        let mut image = Image {
            shared: Arc::clone(shared),
            raw,
            memory: vk::DeviceMemory::null(),
            allocated: 0,
            view: vk::ImageView::null(),
            extent,
            levels,
            layers,
        };
        shared.name(raw, name);

        // SAFETY: `raw` is a live image of `dev`.
        let req = unsafe { dev.get_image_memory_requirements(raw) };
        let (type_index, _) = shared.memory_type(
            req.memory_type_bits,
            vk::MemoryPropertyFlags::empty(),
            vk::MemoryPropertyFlags::DEVICE_LOCAL,
        )?;
        image.memory = shared.allocate_memory(req.size, type_index)?;
        image.allocated = req.size;
        // SAFETY: fresh memory of an allowed type and sufficient size.
        unsafe { dev.bind_image_memory(raw, image.memory, 0) }.map_err(vk_err("vkBindImageMemory"))?;

        let view_info = vk::ImageViewCreateInfo::default()
            .image(raw)
            .view_type(match kind {
                Layers::Flat => vk::ImageViewType::TYPE_2D,
                Layers::Cube => vk::ImageViewType::CUBE,
                Layers::CubeAsArray => vk::ImageViewType::TYPE_2D_ARRAY,
            })
            .format(format)
            .subresource_range(color_range(levels, layers));
        // SAFETY: `raw` is bound to memory; format and range match it; a
        // 2D-array view of a CUBE_COMPATIBLE image's six layers is valid
        // (VkImageViewCreateInfo: any 2D image may have a 2D_ARRAY view).
        image.view =
            unsafe { dev.create_image_view(&view_info, None) }.map_err(vk_err("vkCreateImageView"))?;
        shared.name(image.view, &format!("{name} view"));
        Ok(image)
    }
}

impl Drop for Image {
    fn drop(&mut self) {
        let dev = &self.shared.raw;
        // SAFETY: all GPU work was fence-waited; null handles are ignored.
        unsafe { dev.destroy_image_view(self.view, None) };
        // SAFETY: as above; the view on it is gone.
        unsafe { dev.destroy_image(self.raw, None) };
        // The image bound to it is destroyed; freed exactly once.
        self.shared.free_memory(self.memory, self.allocated);
    }
}

pub(crate) struct Sampler {
    shared: Arc<DeviceShared>,
    pub(crate) raw: vk::Sampler,
}

impl Sampler {
    /// A sampler for `tex` (address modes, border colour, bias and
    /// `min_lod` pre-validated as supported and in range).
    ///
    /// <https://registry.khronos.org/vulkan/specs/1.3-extensions/man/html/vkCreateSampler.html>
    pub(crate) fn new(shared: &Arc<DeviceShared>, tex: &TextureData<'_>, name: &str) -> Result<Self> {
        let (mipmap_mode, min_lod, max_lod) = map_mipmap_mode(tex.mipmap_mode, tex.min_lod);
        let mut custom =
            vk::SamplerCustomBorderColorCreateInfoEXT::default().format(texel_format(tex.format));
        let mut info = vk::SamplerCreateInfo::default()
            .mag_filter(map_filter(tex.mag_filter))
            .min_filter(map_filter(tex.min_filter))
            .mipmap_mode(mipmap_mode)
            .address_mode_u(map_address_mode(tex.address_u))
            .address_mode_v(map_address_mode(tex.address_v))
            .address_mode_w(vk::SamplerAddressMode::CLAMP_TO_EDGE)
            .mip_lod_bias(tex.mip_lod_bias)
            .anisotropy_enable(false)
            .compare_enable(false)
            .min_lod(min_lod)
            .max_lod(max_lod)
            .border_color(map_border_color(tex.border))
            .unnormalized_coordinates(false);
        if let Some(float32) = custom_border_color(tex.border) {
            custom = custom.custom_border_color(vk::ClearColorValue { float32 });
            info = info.push_next(&mut custom);
        }
        // SAFETY: valid create info; MIRROR_CLAMP_TO_EDGE and a custom
        // border colour only reach here when their feature or extension is
        // enabled, and the bias is within maxSamplerLodBias (validate.rs).
        let raw = unsafe { shared.raw.create_sampler(&info, None) }.map_err(vk_err("vkCreateSampler"))?;
        shared.name(raw, name);
        Ok(Sampler {
            shared: Arc::clone(shared),
            raw,
        })
    }
}

impl Sampler {
    /// A NEAREST, CLAMP_TO_EDGE sampler of level 0: what a shader that only
    /// `texelFetch`es an integer image (the previous target) is bound with
    /// (integer formats cannot be filtered linearly).
    pub(crate) fn nearest(shared: &Arc<DeviceShared>, name: &str) -> Result<Self> {
        let info = vk::SamplerCreateInfo::default()
            .mag_filter(vk::Filter::NEAREST)
            .min_filter(vk::Filter::NEAREST)
            .mipmap_mode(vk::SamplerMipmapMode::NEAREST)
            .address_mode_u(vk::SamplerAddressMode::CLAMP_TO_EDGE)
            .address_mode_v(vk::SamplerAddressMode::CLAMP_TO_EDGE)
            .address_mode_w(vk::SamplerAddressMode::CLAMP_TO_EDGE)
            .min_lod(0.0)
            .max_lod(0.0)
            .border_color(vk::BorderColor::INT_TRANSPARENT_BLACK)
            .unnormalized_coordinates(false);
        // SAFETY: valid create info using core features only.
        let raw = unsafe { shared.raw.create_sampler(&info, None) }.map_err(vk_err("vkCreateSampler"))?;
        shared.name(raw, name);
        Ok(Sampler {
            shared: Arc::clone(shared),
            raw,
        })
    }
}

impl Drop for Sampler {
    fn drop(&mut self) {
        // SAFETY: all GPU work was fence-waited; destroyed exactly once.
        unsafe { self.shared.raw.destroy_sampler(self.raw, None) };
    }
}

pub(crate) struct Framebuffer {
    shared: Arc<DeviceShared>,
    pub(crate) raw: vk::Framebuffer,
}

impl Framebuffer {
    /// A framebuffer of `target` for a render pass with one colour attachment.
    pub(crate) fn new(
        shared: &Arc<DeviceShared>,
        render_pass: vk::RenderPass,
        target: &Image,
    ) -> Result<Self> {
        let attachments = [target.view];
        let info = vk::FramebufferCreateInfo::default()
            .render_pass(render_pass)
            .attachments(&attachments)
            .width(target.extent.width)
            .height(target.extent.height)
            .layers(1);
        // SAFETY: the view matches the render pass's single attachment
        // (same format, one sample); size within maxFramebufferWidth/Height.
        let raw =
            unsafe { shared.raw.create_framebuffer(&info, None) }.map_err(vk_err("vkCreateFramebuffer"))?;
        shared.name(raw, "draw framebuffer");
        Ok(Framebuffer {
            shared: Arc::clone(shared),
            raw,
        })
    }
}

impl Drop for Framebuffer {
    fn drop(&mut self) {
        // SAFETY: all GPU work was fence-waited; destroyed exactly once.
        unsafe { self.shared.raw.destroy_framebuffer(self.raw, None) };
    }
}
