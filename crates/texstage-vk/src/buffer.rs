//! Host-visible buffers with their own `VkDeviceMemory` (RAII).
//!
//! Every buffer here is host-visible: vertex and uniform data are written
//! directly, staging buffers feed image uploads, and the readback buffer
//! receives the rendered image. One allocation per buffer is plenty for a
//! handful of buffers per draw. Coherent memory is preferred; otherwise
//! writes are flushed and reads invalidated (whole range, offset 0, which
//! is always aligned to `nonCoherentAtomSize`).

use std::sync::Arc;

use ash::vk;

use crate::device::DeviceShared;
use crate::error::{vk_err, Result, VkError};

pub(crate) struct Buffer {
    shared: Arc<DeviceShared>,
    pub(crate) raw: vk::Buffer,
    memory: vk::DeviceMemory,
    /// Bytes allocated for `memory` (the requirements' size).
    allocated: u64,
    pub(crate) size: u64,
    coherent: bool,
}

impl Buffer {
    /// A host-visible buffer of `size` (> 0) bytes.
    ///
    /// <https://registry.khronos.org/vulkan/specs/1.3-extensions/man/html/vkCreateBuffer.html>
    pub(crate) fn host_visible(
        shared: &Arc<DeviceShared>,
        size: u64,
        usage: vk::BufferUsageFlags,
        name: &str,
    ) -> Result<Self> {
        if size == 0 {
            return Err(VkError::InvalidInput(format!("buffer {name:?} has size 0")));
        }
        let dev = &shared.raw;
        let info = vk::BufferCreateInfo::default()
            .size(size)
            .usage(usage)
            .sharing_mode(vk::SharingMode::EXCLUSIVE);
        // SAFETY: valid create info (size > 0, non-empty usage).
        let raw = unsafe { dev.create_buffer(&info, None) }.map_err(vk_err("vkCreateBuffer"))?;
        // From here on `Drop` cleans up whatever has been created.
        let mut buffer = Buffer {
            shared: Arc::clone(shared),
            raw,
            memory: vk::DeviceMemory::null(),
            allocated: 0,
            size,
            coherent: false,
        };
        shared.name(raw, name);

        // SAFETY: `raw` is a live buffer of `dev`.
        let req = unsafe { dev.get_buffer_memory_requirements(raw) };
        let (type_index, flags) = shared.memory_type(
            req.memory_type_bits,
            vk::MemoryPropertyFlags::HOST_VISIBLE,
            vk::MemoryPropertyFlags::HOST_COHERENT,
        )?;
        buffer.memory = shared.allocate_memory(req.size, type_index)?;
        buffer.allocated = req.size;
        buffer.coherent = flags.contains(vk::MemoryPropertyFlags::HOST_COHERENT);
        // SAFETY: the memory is fresh, large enough (`req.size`) and of an
        // allowed type; offset 0 satisfies any alignment.
        unsafe { dev.bind_buffer_memory(raw, buffer.memory, 0) }.map_err(vk_err("vkBindBufferMemory"))?;
        Ok(buffer)
    }

    /// Maps the whole buffer and hands the bytes to `f`.
    fn with_mapped<R>(&self, f: impl FnOnce(&mut [u8]) -> R) -> Result<R> {
        let dev = &self.shared.raw;
        // SAFETY: host-visible memory, not currently mapped (every mapping
        // is scoped to this function), range within the allocation.
        let ptr = unsafe { dev.map_memory(self.memory, 0, self.size, vk::MemoryMapFlags::empty()) }
            .map_err(vk_err("vkMapMemory"))?;
        // SAFETY: the mapping covers `self.size` bytes, is exclusively ours
        // until `unmap_memory` below, and no GPU work touches the buffer
        // while it is mapped (every submit is fence-waited).
        let bytes = unsafe { std::slice::from_raw_parts_mut(ptr.cast::<u8>(), self.size as usize) };
        let range = [vk::MappedMemoryRange::default()
            .memory(self.memory)
            .offset(0)
            .size(vk::WHOLE_SIZE)];
        if !self.coherent {
            // SAFETY: the range lies in the currently mapped memory.
            unsafe { dev.invalidate_mapped_memory_ranges(&range) }
                .map_err(vk_err("vkInvalidateMappedMemoryRanges"))?;
        }
        let result = f(bytes);
        if !self.coherent {
            // SAFETY: the range lies in the currently mapped memory.
            unsafe { dev.flush_mapped_memory_ranges(&range) }.map_err(vk_err("vkFlushMappedMemoryRanges"))?;
        }
        // SAFETY: mapped above; `bytes` is not used after this.
        unsafe { dev.unmap_memory(self.memory) };
        Ok(result)
    }

    /// Copies `data` to the start of the buffer.
    pub(crate) fn write(&self, data: &[u8]) -> Result<()> {
        if data.len() as u64 > self.size {
            return Err(VkError::InvalidInput(format!(
                "{} bytes do not fit a {}-byte buffer",
                data.len(),
                self.size
            )));
        }
        self.with_mapped(|bytes| bytes[..data.len()].copy_from_slice(data))
    }

    /// Reads the first `out.len()` bytes of the buffer.
    pub(crate) fn read_into(&self, out: &mut [u8]) -> Result<()> {
        if out.len() as u64 > self.size {
            return Err(VkError::InvalidInput("readback larger than buffer".into()));
        }
        self.with_mapped(|bytes| out.copy_from_slice(&bytes[..out.len()]))
    }
}

impl Drop for Buffer {
    fn drop(&mut self) {
        // SAFETY: every submit using this buffer was fence-waited, so the
        // GPU is done with it; null handles are ignored by Vulkan.
        unsafe { self.shared.raw.destroy_buffer(self.raw, None) };
        // The buffer bound to it is destroyed; freed exactly once.
        self.shared.free_memory(self.memory, self.allocated);
    }
}

/// The barrier that makes a transfer's writes to all of `buffer` visible
/// to host reads (after a copy into a readback buffer).
pub(crate) fn host_read_barrier(buffer: vk::Buffer) -> vk::BufferMemoryBarrier<'static> {
    vk::BufferMemoryBarrier::default()
        .src_access_mask(vk::AccessFlags::TRANSFER_WRITE)
        .dst_access_mask(vk::AccessFlags::HOST_READ)
        .src_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
        .dst_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
        .buffer(buffer)
        .offset(0)
        .size(vk::WHOLE_SIZE)
}
