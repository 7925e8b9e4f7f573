//! Command pools, command buffers, fences, semaphores and blocking submits.
//!
//! Every submit in this crate is followed by a fence wait before anything
//! it used is touched or dropped; that is what makes the RAII wrappers
//! (which destroy in `Drop`) safe. [`CommandPool::submit_and_wait`] is the
//! one-shot helper (ash's `record_submit_commandbuffer`, kajiya's
//! `with_setup_cb`); [`CommandPool::submit_recorded`] re-submits a buffer
//! recorded once, for the timed frame loop.

use std::sync::Arc;
use std::time::Instant;

use ash::vk;

use crate::device::DeviceShared;
use crate::error::{vk_err, Result};

/// A fence, created unsignalled.
pub(crate) struct Fence {
    shared: Arc<DeviceShared>,
    pub(crate) raw: vk::Fence,
}

impl Fence {
    pub(crate) fn new(shared: &Arc<DeviceShared>) -> Result<Self> {
        let info = vk::FenceCreateInfo::default();
        // SAFETY: valid create info.
        let raw = unsafe { shared.raw.create_fence(&info, None) }.map_err(vk_err("vkCreateFence"))?;
        Ok(Fence {
            shared: Arc::clone(shared),
            raw,
        })
    }

    /// Waits without a timeout (lavapipe can take seconds on big targets).
    pub(crate) fn wait(&self) -> Result<()> {
        // SAFETY: the fence is live and was submitted.
        unsafe { self.shared.raw.wait_for_fences(&[self.raw], true, u64::MAX) }
            .map_err(vk_err("vkWaitForFences"))
    }

    pub(crate) fn reset(&self) -> Result<()> {
        // SAFETY: the fence is not pending (it was waited on or never submitted).
        unsafe { self.shared.raw.reset_fences(&[self.raw]) }.map_err(vk_err("vkResetFences"))
    }
}

impl Drop for Fence {
    fn drop(&mut self) {
        // SAFETY: not pending: every submit with it is waited before return,
        // and on error paths `DeviceShared`/the caller waited idle.
        unsafe { self.shared.raw.destroy_fence(self.raw, None) };
    }
}

/// A binary semaphore (swapchain acquire and present ordering).
pub(crate) struct Semaphore {
    shared: Arc<DeviceShared>,
    pub(crate) raw: vk::Semaphore,
}

impl Semaphore {
    pub(crate) fn new(shared: &Arc<DeviceShared>, name: &str) -> Result<Self> {
        let info = vk::SemaphoreCreateInfo::default();
        // SAFETY: valid create info.
        let raw = unsafe { shared.raw.create_semaphore(&info, None) }.map_err(vk_err("vkCreateSemaphore"))?;
        shared.name(raw, name);
        Ok(Semaphore {
            shared: Arc::clone(shared),
            raw,
        })
    }
}

impl Drop for Semaphore {
    fn drop(&mut self) {
        // SAFETY: the owner waited for the device to go idle, so no
        // submit or present still waits on or signals it.
        unsafe { self.shared.raw.destroy_semaphore(self.raw, None) };
    }
}

/// A command pool for the graphics queue family. Not shared between
/// threads: each draw makes its own.
pub(crate) struct CommandPool {
    shared: Arc<DeviceShared>,
    raw: vk::CommandPool,
}

impl CommandPool {
    pub(crate) fn new(shared: &Arc<DeviceShared>) -> Result<Self> {
        let info = vk::CommandPoolCreateInfo::default()
            .queue_family_index(shared.queue_family)
            .flags(vk::CommandPoolCreateFlags::TRANSIENT);
        // SAFETY: valid create info for the device's queue family.
        let raw =
            unsafe { shared.raw.create_command_pool(&info, None) }.map_err(vk_err("vkCreateCommandPool"))?;
        Ok(CommandPool {
            shared: Arc::clone(shared),
            raw,
        })
    }

    /// Allocates one primary command buffer (freed with the pool).
    pub(crate) fn allocate(&self, name: &str) -> Result<vk::CommandBuffer> {
        let info = vk::CommandBufferAllocateInfo::default()
            .command_pool(self.raw)
            .level(vk::CommandBufferLevel::PRIMARY)
            .command_buffer_count(1);
        // SAFETY: the pool is live and used by this thread only.
        let cbs = unsafe { self.shared.raw.allocate_command_buffers(&info) }
            .map_err(vk_err("vkAllocateCommandBuffers"))?;
        let cb = cbs[0];
        self.shared.name(cb, name);
        Ok(cb)
    }

    /// Returns every buffer of the pool to the initial state, for
    /// re-recording (a window's per-frame buffer). None may be pending.
    pub(crate) fn reset(&self) -> Result<()> {
        // SAFETY: no buffer from the pool is pending (the caller
        // fence-waited its last submit); the pool is used by this thread only.
        unsafe {
            self.shared
                .raw
                .reset_command_pool(self.raw, vk::CommandPoolResetFlags::empty())
        }
        .map_err(vk_err("vkResetCommandPool"))
    }

    /// Records `cb` with `record` between begin and end.
    pub(crate) fn record(
        &self,
        cb: vk::CommandBuffer,
        flags: vk::CommandBufferUsageFlags,
        record: impl FnOnce(vk::CommandBuffer),
    ) -> Result<()> {
        let dev = &self.shared.raw;
        let begin = vk::CommandBufferBeginInfo::default().flags(flags);
        // SAFETY: `cb` is from this pool and in the initial state.
        unsafe { dev.begin_command_buffer(cb, &begin) }.map_err(vk_err("vkBeginCommandBuffer"))?;
        record(cb);
        // SAFETY: `cb` is recording.
        unsafe { dev.end_command_buffer(cb) }.map_err(vk_err("vkEndCommandBuffer"))
    }

    /// Submits an executable `cb`, waits on `fence`, returns milliseconds
    /// from submit to signalled. `fence` must be unsignalled.
    pub(crate) fn submit_recorded(&self, cb: vk::CommandBuffer, fence: &Fence) -> Result<f64> {
        let cbs = [cb];
        let submit = [vk::SubmitInfo::default().command_buffers(&cbs)];
        let start = Instant::now();
        {
            let queue = self.shared.queue();
            // SAFETY: `cb` is executable and not pending (the previous
            // submit was fence-waited); the queue is locked; the fence is
            // unsignalled and not pending.
            unsafe { self.shared.raw.queue_submit(*queue, &submit, fence.raw) }
                .map_err(vk_err("vkQueueSubmit"))?;
        }
        if let Err(e) = fence.wait() {
            // Never let RAII free objects a pending submit may still use.
            let _queue = self.shared.queue();
            // SAFETY: the queue lock is held (external synchronisation).
            let _ = unsafe { self.shared.raw.device_wait_idle() };
            return Err(e);
        }
        Ok(start.elapsed().as_secs_f64() * 1e3)
    }

    /// Submits an executable `cb` (recorded with SIMULTANEOUS_USE) `count`
    /// times back to back, one `vkQueueSubmit` each, with `fence` on the
    /// last only, and waits: a fenced batch of frames, as the yardsticks
    /// time them. Returns the milliseconds from the first submit to the
    /// fence. Submissions to one queue start in order, and every frame
    /// rewrites the same target from its load op, so the batch ends with
    /// the image one submit would leave. `fence` must be unsignalled.
    pub(crate) fn submit_batch(&self, cb: vk::CommandBuffer, count: u32, fence: &Fence) -> Result<f64> {
        let cbs = [cb];
        let submit = [vk::SubmitInfo::default().command_buffers(&cbs)];
        let start = Instant::now();
        for i in 0..count.max(1) {
            let last = i + 1 == count.max(1);
            let queue = self.shared.queue();
            let signal = if last { fence.raw } else { vk::Fence::null() };
            // SAFETY: `cb` is executable and recorded with SIMULTANEOUS_USE,
            // so it may be pending; the queue is locked; the fence is
            // unsignalled and not pending, and given to one submit only.
            let submitted = unsafe { self.shared.raw.queue_submit(*queue, &submit, signal) };
            if let Err(e) = submitted {
                // SAFETY: the queue lock is held (external synchronisation);
                // earlier submits of this batch must finish before RAII frees.
                let _ = unsafe { self.shared.raw.device_wait_idle() };
                return Err(vk_err("vkQueueSubmit")(e));
            }
        }
        if let Err(e) = fence.wait() {
            let _queue = self.shared.queue();
            // SAFETY: the queue lock is held (external synchronisation).
            let _ = unsafe { self.shared.raw.device_wait_idle() };
            return Err(e);
        }
        Ok(start.elapsed().as_secs_f64() * 1e3)
    }

    /// One-shot: allocate, record `record`, submit, wait. Returns the
    /// milliseconds from submit to fence signalled.
    pub(crate) fn submit_and_wait(&self, name: &str, record: impl FnOnce(vk::CommandBuffer)) -> Result<f64> {
        let cb = self.allocate(name)?;
        self.record(cb, vk::CommandBufferUsageFlags::ONE_TIME_SUBMIT, record)?;
        let fence = Fence::new(&self.shared)?;
        self.submit_recorded(cb, &fence)
    }
}

impl Drop for CommandPool {
    fn drop(&mut self) {
        // SAFETY: no buffer from the pool is pending (every submit is
        // fence-waited); destroying the pool frees its buffers.
        unsafe { self.shared.raw.destroy_command_pool(self.raw, None) };
    }
}

/// Records one `vkCmdPipelineBarrier` into `cb` from `stages.0` to
/// `stages.1` with these buffer and image barriers (no global memory
/// barrier, no dependency flags): every barrier this crate records.
/// `cb` must be recording, outside a render pass, and the barriers must
/// name live objects of `dev`.
pub(crate) fn pipeline_barrier(
    dev: &ash::Device,
    cb: vk::CommandBuffer,
    stages: (vk::PipelineStageFlags, vk::PipelineStageFlags),
    buffers: &[vk::BufferMemoryBarrier<'_>],
    images: &[vk::ImageMemoryBarrier<'_>],
) {
    // SAFETY: the caller records `cb` outside a render pass, and the
    // barriers name live objects of this device (see above).
    unsafe {
        dev.cmd_pipeline_barrier(
            cb,
            stages.0,
            stages.1,
            vk::DependencyFlags::empty(),
            &[],
            buffers,
            images,
        )
    };
}
