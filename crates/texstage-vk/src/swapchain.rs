//! [`WindowTarget`]: a window's surface and swapchain, showing frames that
//! were rendered offscreen and read back (the same pixels `render` writes
//! to a PNG) and reading a shown frame back from the swapchain image.
//!
//! Each [`WindowTarget::present`]: acquire an image (`acquired`
//! semaphore), copy the frame from a host-visible staging buffer into it
//! (UNDEFINED → TRANSFER_DST_OPTIMAL, clear to the background, copy the
//! frame to the top-left corner), optionally copy that region back out
//! (→ TRANSFER_SRC_OPTIMAL) into a readback buffer, then → PRESENT_SRC_KHR;
//! one submit that waits on `acquired` at the transfer stage and signals
//! the image's own `rendered` semaphore, fence-waited before returning,
//! then `vkQueuePresentKHR` waiting on `rendered` (Vulkan specification,
//! "WSI Swapchain"; ash's `examples/src/lib.rs` `ExampleBase`). One
//! present semaphore per swapchain image, because a present's wait has no
//! fence of its own: the image's next acquire is what says it is done.
//!
//! The swapchain's format is `B8G8R8A8_UNORM` or `R8G8B8A8_UNORM` (UNORM:
//! the bytes are shown as stored, as an image viewer shows a PNG); RGBA
//! rows are swizzled on the CPU into and out of a BGRA image. Its usage is
//! TRANSFER_DST (the copy in) and TRANSFER_SRC (the read back).
//!
//! `ERROR_OUT_OF_DATE_KHR` or `SUBOPTIMAL_KHR` (a resized window) rebuild
//! the swapchain at the next present; a zero-sized (minimised) window
//! presents nothing. Teardown (`Drop`): wait idle, destroy the swapchain,
//! then the semaphores, fence, pool and buffers, then the surface, then
//! release the window, as ash's example does.

use std::sync::Arc;

use ash::vk;

use crate::buffer::{host_read_barrier, Buffer};
use crate::command::{pipeline_barrier, CommandPool, Fence, Semaphore};
use crate::context::Context;
use crate::device::DeviceShared;
use crate::error::{vk_err, Result, VkError};
use crate::image::{color_range, image_barrier, COLOR_LAYERS};
use crate::surface::{Surface, WindowHandles};

/// One frame for [`WindowTarget::present`].
#[derive(Debug, Clone, Copy)]
pub struct PresentFrame<'a> {
    /// RGBA8 rows, top first, `width * height * 4` bytes.
    pub rgba8: &'a [u8],
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// RGBA8 of the window outside the frame.
    pub background: [u8; 4],
    /// Copy the frame back out of the swapchain image.
    pub read_back: bool,
}

/// What [`WindowTarget::present`] did.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Presented {
    /// The frame was shown; with the frame's pixels as read back from the
    /// swapchain image (RGBA8 rows, top first) when asked and the window
    /// holds the whole frame.
    Shown {
        /// The read-back pixels.
        read_back: Option<Vec<u8>>,
    },
    /// The window has no area (minimised): nothing was presented.
    Hidden,
}

/// A window's surface and swapchain (see the module notes).
pub struct WindowTarget {
    shared: Arc<DeviceShared>,
    loader: ash::khr::swapchain::Device,
    swapchain: vk::SwapchainKHR,
    images: Vec<vk::Image>,
    format: vk::Format,
    extent: vk::Extent2D,
    /// The window's size in pixels as last given, for surfaces that leave
    /// the extent to the swapchain (`currentExtent` 0xFFFFFFFF).
    window_size: [u32; 2],
    rebuild: bool,
    acquired: Semaphore,
    /// One per swapchain image, signalled by the copy, waited by the present.
    rendered: Vec<Semaphore>,
    fence: Fence,
    pool: CommandPool,
    cb: vk::CommandBuffer,
    staging: Option<Buffer>,
    readback: Option<Buffer>,
    /// Destroyed after the swapchain (`Drop` runs before the fields drop).
    surface: Surface,
}

impl std::fmt::Debug for WindowTarget {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("WindowTarget")
            .field("format", &self.format)
            .field("extent", &self.extent)
            .field("images", &self.images.len())
            .finish_non_exhaustive()
    }
}

impl WindowTarget {
    /// The surface and swapchain of `window`, `size` its inner size in
    /// pixels. `ctx` must have been created with a
    /// [`crate::ContextDesc::presentation`] for the window's display.
    pub fn new(ctx: &Context, window: Arc<dyn WindowHandles>, size: [u32; 2]) -> Result<WindowTarget> {
        let shared = &ctx.shared;
        let surface = Surface::new(shared, window)?;
        let loader = ash::khr::swapchain::Device::new(&shared.instance.raw, &shared.raw);
        let pool = CommandPool::new(shared)?;
        let cb = pool.allocate("texstage window copy")?;
        let mut target = WindowTarget {
            shared: Arc::clone(shared),
            loader,
            swapchain: vk::SwapchainKHR::null(),
            images: Vec::new(),
            format: vk::Format::UNDEFINED,
            extent: vk::Extent2D::default(),
            window_size: size,
            rebuild: true,
            acquired: Semaphore::new(shared, "texstage swapchain acquired")?,
            rendered: Vec::new(),
            fence: Fence::new(shared)?,
            pool,
            cb,
            staging: None,
            readback: None,
            surface,
        };
        target.build()?;
        Ok(target)
    }

    /// The window's new inner size: the swapchain is rebuilt at the next present.
    pub fn resize(&mut self, size: [u32; 2]) {
        self.window_size = size;
        self.rebuild = true;
    }

    /// The swapchain's size in pixels.
    pub fn extent(&self) -> [u32; 2] {
        [self.extent.width, self.extent.height]
    }

    /// The swapchain image format, e.g. `B8G8R8A8_UNORM`.
    pub fn format_name(&self) -> String {
        format!("{:?}", self.format)
    }

    /// (Re)creates the swapchain for the surface's current extent.
    fn build(&mut self) -> Result<()> {
        let caps = self.surface.capabilities()?;
        let extent = if caps.current_extent.width == u32::MAX {
            vk::Extent2D {
                width: self.window_size[0].clamp(caps.min_image_extent.width, caps.max_image_extent.width),
                height: self.window_size[1].clamp(caps.min_image_extent.height, caps.max_image_extent.height),
            }
        } else {
            caps.current_extent
        };
        self.extent = extent;
        self.rebuild = false;
        if extent.width == 0 || extent.height == 0 {
            // Minimised: keep the old swapchain (if any) until there is area again.
            self.rebuild = true;
            return Ok(());
        }
        let usage = vk::ImageUsageFlags::TRANSFER_DST | vk::ImageUsageFlags::TRANSFER_SRC;
        if !caps.supported_usage_flags.contains(usage) {
            return Err(VkError::Unsupported(format!(
                "the window's swapchain images cannot be copied to and from (usage {:?})",
                caps.supported_usage_flags
            )));
        }
        let formats = self.surface.formats()?;
        let chosen = [vk::Format::B8G8R8A8_UNORM, vk::Format::R8G8B8A8_UNORM]
            .into_iter()
            .find_map(|want| formats.iter().find(|f| f.format == want).copied())
            .ok_or_else(|| {
                VkError::Unsupported(format!(
                    "the window offers no B8G8R8A8_UNORM or R8G8B8A8_UNORM swapchain format (it offers {:?})",
                    formats.iter().map(|f| f.format).collect::<Vec<_>>()
                ))
            })?;
        let mut count = caps.min_image_count + 1;
        if caps.max_image_count > 0 {
            count = count.min(caps.max_image_count);
        }
        let composite = [
            vk::CompositeAlphaFlagsKHR::OPAQUE,
            vk::CompositeAlphaFlagsKHR::INHERIT,
            vk::CompositeAlphaFlagsKHR::PRE_MULTIPLIED,
            vk::CompositeAlphaFlagsKHR::POST_MULTIPLIED,
        ]
        .into_iter()
        .find(|&c| caps.supported_composite_alpha.contains(c))
        .unwrap_or(vk::CompositeAlphaFlagsKHR::OPAQUE);
        let old = self.swapchain;
        let info = vk::SwapchainCreateInfoKHR::default()
            .surface(self.surface.raw)
            .min_image_count(count)
            .image_format(chosen.format)
            .image_color_space(chosen.color_space)
            .image_extent(extent)
            .image_array_layers(1)
            .image_usage(usage)
            .image_sharing_mode(vk::SharingMode::EXCLUSIVE)
            .pre_transform(caps.current_transform)
            .composite_alpha(composite)
            // FIFO is the one mode every implementation supports.
            .present_mode(vk::PresentModeKHR::FIFO)
            .clipped(true)
            .old_swapchain(old);
        // SAFETY: the surface is live and presentable from the device's
        // queue (checked in `Surface::new`); format, usage, extent, count
        // and composite alpha come from its reported support.
        let swapchain =
            unsafe { self.loader.create_swapchain(&info, None) }.map_err(vk_err("vkCreateSwapchainKHR"))?;
        if old != vk::SwapchainKHR::null() {
            self.wait_idle();
            // SAFETY: retired by the create above; the device is idle, so
            // no present or copy still uses its images.
            unsafe { self.loader.destroy_swapchain(old, None) };
        }
        self.swapchain = swapchain;
        self.format = chosen.format;
        // SAFETY: the swapchain was just created from this device.
        self.images = unsafe { self.loader.get_swapchain_images(swapchain) }
            .map_err(vk_err("vkGetSwapchainImagesKHR"))?;
        for (i, &image) in self.images.iter().enumerate() {
            self.shared.name(image, &format!("texstage swapchain image {i}"));
        }
        // Old present semaphores may be waited by presents of the retired
        // swapchain: the device is idle now (or nothing was presented).
        self.rendered = (0..self.images.len())
            .map(|i| Semaphore::new(&self.shared, &format!("texstage swapchain rendered {i}")))
            .collect::<Result<_>>()?;
        Ok(())
    }

    fn wait_idle(&self) {
        let _queue = self.shared.queue();
        // SAFETY: the queue lock is held (external synchronisation).
        let _ = unsafe { self.shared.raw.device_wait_idle() };
    }

    /// Shows `frame` in the window's top-left corner (see the module notes).
    pub fn present(&mut self, frame: &PresentFrame<'_>) -> Result<Presented> {
        let bytes = frame.width as usize * frame.height as usize * 4;
        if frame.rgba8.len() != bytes || bytes == 0 {
            return Err(VkError::InvalidInput(format!(
                "a {}x{} frame needs {bytes} RGBA8 bytes, got {}",
                frame.width,
                frame.height,
                frame.rgba8.len()
            )));
        }
        if self.rebuild {
            self.build()?;
        }
        if self.extent.width == 0 || self.extent.height == 0 || self.swapchain == vk::SwapchainKHR::null() {
            return Ok(Presented::Hidden);
        }
        let index = match self.acquire()? {
            Some(i) => i,
            None => {
                self.build()?;
                if self.extent.width == 0 || self.extent.height == 0 {
                    return Ok(Presented::Hidden);
                }
                match self.acquire()? {
                    Some(i) => i,
                    None => return Ok(Presented::Hidden),
                }
            }
        };
        let swizzle = self.format == vk::Format::B8G8R8A8_UNORM;
        let staging = ensure_buffer(
            &self.shared,
            &mut self.staging,
            bytes as u64,
            vk::BufferUsageFlags::TRANSFER_SRC,
            "texstage window staging",
        )?;
        if swizzle {
            staging.write(&swap_red_blue(frame.rgba8))?;
        } else {
            staging.write(frame.rgba8)?;
        }
        let region = vk::Extent2D {
            width: frame.width.min(self.extent.width),
            height: frame.height.min(self.extent.height),
        };
        let whole = region.width == frame.width && region.height == frame.height;
        let read_back = frame.read_back && whole;
        if read_back {
            ensure_buffer(
                &self.shared,
                &mut self.readback,
                bytes as u64,
                vk::BufferUsageFlags::TRANSFER_DST,
                "texstage window readback",
            )?;
        }
        let staging_raw = self.staging.as_ref().map_or(vk::Buffer::null(), |b| b.raw);
        let readback_raw = if read_back {
            self.readback.as_ref().map_or(vk::Buffer::null(), |b| b.raw)
        } else {
            vk::Buffer::null()
        };
        let image = self.images[index as usize];
        let background = frame.background.map(|c| f32::from(c) / 255.0);
        let background = if swizzle {
            [background[2], background[1], background[0], background[3]]
        } else {
            background
        };
        let copy = CopyIn {
            image,
            staging: staging_raw,
            readback: readback_raw,
            row_length: frame.width,
            region,
            background,
        };
        self.pool.reset()?;
        let dev = &self.shared.raw;
        self.pool
            .record(self.cb, vk::CommandBufferUsageFlags::ONE_TIME_SUBMIT, |cb| {
                record_copy_in(dev, cb, &copy);
            })?;
        self.submit(index)?;
        let read_back = if read_back {
            let mut out = vec![0u8; bytes];
            if let Some(b) = &self.readback {
                b.read_into(&mut out)?;
            }
            Some(if swizzle { swap_red_blue(&out) } else { out })
        } else {
            None
        };
        self.present_image(index)?;
        Ok(Presented::Shown { read_back })
    }

    /// The next image's index; `None` when the swapchain is out of date.
    fn acquire(&mut self) -> Result<Option<u32>> {
        // SAFETY: the swapchain is live; `acquired` is unsignalled with no
        // pending operation (the submit that waited on it was fence-waited).
        let result = unsafe {
            self.loader
                .acquire_next_image(self.swapchain, u64::MAX, self.acquired.raw, vk::Fence::null())
        };
        match result {
            Ok((index, suboptimal)) => {
                self.rebuild |= suboptimal;
                Ok(Some(index))
            }
            Err(vk::Result::ERROR_OUT_OF_DATE_KHR) => Ok(None),
            Err(e) => Err(vk_err("vkAcquireNextImageKHR")(e)),
        }
    }

    /// Submits the recorded copy (waiting on `acquired`, signalling the
    /// image's `rendered`) and waits for it.
    fn submit(&mut self, index: u32) -> Result<()> {
        let waits = [self.acquired.raw];
        let stages = [vk::PipelineStageFlags::TRANSFER];
        let signals = [self.rendered[index as usize].raw];
        let cbs = [self.cb];
        let submit = [vk::SubmitInfo::default()
            .wait_semaphores(&waits)
            .wait_dst_stage_mask(&stages)
            .command_buffers(&cbs)
            .signal_semaphores(&signals)];
        {
            let queue = self.shared.queue();
            // SAFETY: the buffer is executable and not pending; the queue
            // is locked; the fence is unsignalled and not pending;
            // `acquired` has a pending signal from the acquire above.
            unsafe { self.shared.raw.queue_submit(*queue, &submit, self.fence.raw) }
                .map_err(vk_err("vkQueueSubmit"))?;
        }
        let waited = self.fence.wait();
        if waited.is_err() {
            self.wait_idle();
        }
        waited?;
        self.fence.reset()
    }

    fn present_image(&mut self, index: u32) -> Result<()> {
        let waits = [self.rendered[index as usize].raw];
        let swapchains = [self.swapchain];
        let indices = [index];
        let info = vk::PresentInfoKHR::default()
            .wait_semaphores(&waits)
            .swapchains(&swapchains)
            .image_indices(&indices);
        let result = {
            let queue = self.shared.queue();
            // SAFETY: the image was acquired and left in PRESENT_SRC_KHR by
            // the submit that signals `rendered[index]`; the queue is locked.
            unsafe { self.loader.queue_present(*queue, &info) }
        };
        match result {
            Ok(suboptimal) => {
                self.rebuild |= suboptimal;
                Ok(())
            }
            Err(vk::Result::ERROR_OUT_OF_DATE_KHR) => {
                self.rebuild = true;
                Ok(())
            }
            Err(e) => Err(vk_err("vkQueuePresentKHR")(e)),
        }
    }
}

impl Drop for WindowTarget {
    fn drop(&mut self) {
        self.wait_idle();
        if self.swapchain != vk::SwapchainKHR::null() {
            // SAFETY: the device is idle: no copy or present uses its
            // images; destroyed before its surface (a field, dropped after).
            unsafe { self.loader.destroy_swapchain(self.swapchain, None) };
        }
    }
}

/// A host-visible buffer of at least `size` bytes in `slot`.
fn ensure_buffer<'a>(
    shared: &Arc<DeviceShared>,
    slot: &'a mut Option<Buffer>,
    size: u64,
    usage: vk::BufferUsageFlags,
    name: &str,
) -> Result<&'a Buffer> {
    if slot.as_ref().is_none_or(|b| b.size < size) {
        *slot = Some(Buffer::host_visible(shared, size, usage, name)?);
    }
    slot.as_ref()
        .ok_or_else(|| VkError::InvalidInput(format!("buffer {name:?} was not created")))
}

/// RGBA ↔ BGRA (the same swap both ways).
fn swap_red_blue(pixels: &[u8]) -> Vec<u8> {
    pixels
        .chunks_exact(4)
        .flat_map(|p| [p[2], p[1], p[0], p[3]])
        .collect()
}

/// What one present's command buffer copies.
struct CopyIn {
    image: vk::Image,
    staging: vk::Buffer,
    /// Null: no read back.
    readback: vk::Buffer,
    row_length: u32,
    region: vk::Extent2D,
    background: [f32; 4],
}

/// Records the copy into the acquired image (see the module notes).
fn record_copy_in(dev: &ash::Device, cb: vk::CommandBuffer, copy: &CopyIn) {
    use vk::AccessFlags as A;
    use vk::ImageLayout as L;
    use vk::PipelineStageFlags as S;
    let image = copy.image;
    // The acquire semaphore's wait is at the transfer stage: the layout
    // change happens after the presentation engine has let the image go.
    pipeline_barrier(
        dev,
        cb,
        (S::TRANSFER, S::TRANSFER),
        &[],
        &[image_barrier(
            image,
            (L::UNDEFINED, A::empty()),
            (L::TRANSFER_DST_OPTIMAL, A::TRANSFER_WRITE),
        )],
    );
    let clear = vk::ClearColorValue {
        float32: copy.background,
    };
    // SAFETY: the image is in TRANSFER_DST_OPTIMAL (barrier above).
    unsafe { dev.cmd_clear_color_image(cb, image, L::TRANSFER_DST_OPTIMAL, &clear, &[color_range(1, 1)]) };
    // The clear's writes before the copy's (write after write).
    pipeline_barrier(
        dev,
        cb,
        (S::TRANSFER, S::TRANSFER),
        &[],
        &[image_barrier(
            image,
            (L::TRANSFER_DST_OPTIMAL, A::TRANSFER_WRITE),
            (L::TRANSFER_DST_OPTIMAL, A::TRANSFER_WRITE),
        )],
    );
    let region = vk::BufferImageCopy {
        buffer_offset: 0,
        buffer_row_length: copy.row_length,
        buffer_image_height: 0,
        image_subresource: COLOR_LAYERS,
        image_offset: vk::Offset3D::default(),
        image_extent: copy.region.into(),
    };
    // SAFETY: the image is in TRANSFER_DST_OPTIMAL; the region lies in
    // both the image (clipped to its extent) and the staging buffer
    // (rows of `row_length` pixels, at least `region` of them).
    unsafe { dev.cmd_copy_buffer_to_image(cb, copy.staging, image, L::TRANSFER_DST_OPTIMAL, &[region]) };
    let to_present = if copy.readback != vk::Buffer::null() {
        pipeline_barrier(
            dev,
            cb,
            (S::TRANSFER, S::TRANSFER),
            &[],
            &[image_barrier(
                image,
                (L::TRANSFER_DST_OPTIMAL, A::TRANSFER_WRITE),
                (L::TRANSFER_SRC_OPTIMAL, A::TRANSFER_READ),
            )],
        );
        // SAFETY: the image is in TRANSFER_SRC_OPTIMAL; the readback
        // buffer holds the whole frame (the region is the whole frame).
        unsafe { dev.cmd_copy_image_to_buffer(cb, image, L::TRANSFER_SRC_OPTIMAL, copy.readback, &[region]) };
        pipeline_barrier(
            dev,
            cb,
            (S::TRANSFER, S::HOST),
            &[host_read_barrier(copy.readback)],
            &[],
        );
        image_barrier(
            image,
            (L::TRANSFER_SRC_OPTIMAL, A::TRANSFER_READ),
            (L::PRESENT_SRC_KHR, A::empty()),
        )
    } else {
        image_barrier(
            image,
            (L::TRANSFER_DST_OPTIMAL, A::TRANSFER_WRITE),
            (L::PRESENT_SRC_KHR, A::empty()),
        )
    };
    // Presentation needs no access mask: the semaphore the present waits
    // on makes the writes visible to it ("WSI Swapchain", vkQueuePresentKHR).
    pipeline_barrier(dev, cb, (S::TRANSFER, S::BOTTOM_OF_PIPE), &[], &[to_present]);
}

#[cfg(test)]
mod tests {
    #[test]
    fn red_and_blue_swap_both_ways() {
        let rgba = [1, 2, 3, 4, 5, 6, 7, 8];
        let bgra = super::swap_red_blue(&rgba);
        assert_eq!(bgra, [3, 2, 1, 4, 7, 6, 5, 8]);
        assert_eq!(super::swap_red_blue(&bgra), rgba);
    }
}
