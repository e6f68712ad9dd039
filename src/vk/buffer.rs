//! Buffers with their memory, from gpu-allocator.

use super::Device;
use crate::error::{Error, Result, VkResultExt};
use ash::vk;
use gpu_allocator::vulkan::Allocation;
use gpu_allocator::MemoryLocation;
use std::sync::Arc;

pub struct Buffer {
    device: Arc<Device>,
    pub(crate) raw: vk::Buffer,
    allocation: Option<Allocation>,
    pub size: u64,
}

impl Buffer {
    pub fn new(device: &Arc<Device>, name: &str, size: u64, usage: vk::BufferUsageFlags, location: MemoryLocation) -> Result<Buffer> {
        let info = vk::BufferCreateInfo::default().size(size.max(4)).usage(usage).sharing_mode(vk::SharingMode::EXCLUSIVE);
        // SAFETY: valid device and create info.
        let raw = unsafe { device.raw.create_buffer(&info, None) }.call("vkCreateBuffer")?;
        let mut buffer = Buffer { device: device.clone(), raw, allocation: None, size };
        device.set_name(raw, name);
        // SAFETY: `raw` is a live buffer of this device.
        let requirements = unsafe { device.raw.get_buffer_memory_requirements(raw) };
        let allocation = device.allocate(name, requirements, location, true, || format!("buffer {name:?} ({size} bytes)"))?;
        // SAFETY: the allocation satisfies the buffer's requirements and is not bound elsewhere.
        unsafe { device.raw.bind_buffer_memory(raw, allocation.memory(), allocation.offset()) }.call("vkBindBufferMemory")?;
        buffer.allocation = Some(allocation);
        Ok(buffer)
    }

    /// A host-visible buffer filled with `data`.
    pub fn with_data<T: Copy>(device: &Arc<Device>, name: &str, usage: vk::BufferUsageFlags, data: &[T]) -> Result<Buffer> {
        let bytes = std::mem::size_of_val(data) as u64;
        let mut buffer = Buffer::new(device, name, bytes, usage, MemoryLocation::CpuToGpu)?;
        buffer.write(data)?;
        Ok(buffer)
    }

    /// A device-local buffer holding `data`, copied there from a host-visible staging buffer
    /// (freed on return), its write made visible to `dst_access` at `dst_stage` of every later
    /// submission: on a discrete GPU the draw then reads video memory, not memory across the bus.
    pub fn device_local_with_data<T: Copy>(
        device: &Arc<Device>,
        name: &str,
        usage: vk::BufferUsageFlags,
        data: &[T],
        dst_stage: vk::PipelineStageFlags,
        dst_access: vk::AccessFlags,
    ) -> Result<Buffer> {
        let bytes = std::mem::size_of_val(data) as u64;
        let staging = Buffer::with_data(device, &format!("{name} staging"), vk::BufferUsageFlags::TRANSFER_SRC, data)?;
        let buffer = Buffer::new(device, name, bytes, usage | vk::BufferUsageFlags::TRANSFER_DST, MemoryLocation::GpuOnly)?;
        let cmd = device.command_buffer(&format!("{name} upload"))?;
        cmd.begin()?;
        let region = [vk::BufferCopy { src_offset: 0, dst_offset: 0, size: bytes.max(4) }];
        // SAFETY: recording; both buffers are live and at least `bytes` (or 4) bytes long, and
        // the staging buffer outlives the submission, which is waited for below.
        unsafe { device.raw.cmd_copy_buffer(cmd.raw, staging.raw, buffer.raw, &region) };
        // The barrier's second scope covers the commands of later submissions too.
        cmd.memory_barrier(vk::PipelineStageFlags::TRANSFER, vk::AccessFlags::TRANSFER_WRITE, dst_stage, dst_access);
        cmd.end()?;
        device.submit_and_wait(&cmd)?;
        Ok(buffer)
    }

    /// Copies `data` into the start of a host-visible buffer.
    pub fn write<T: Copy>(&mut self, data: &[T]) -> Result<()> {
        let bytes = std::mem::size_of_val(data);
        let slice = self
            .allocation
            .as_mut()
            .and_then(|a| a.mapped_slice_mut())
            .ok_or_else(|| Error::Other("buffer is not host-visible".into()))?;
        if bytes as u64 > self.size {
            return Err(Error::Other(format!("write of {bytes} bytes into a buffer of {}", self.size)));
        }
        // SAFETY: `data` is `bytes` long and plain-old-data; `slice` (the allocation, at least
        // `size` bytes) has room for it.
        unsafe { std::ptr::copy_nonoverlapping(data.as_ptr().cast::<u8>(), slice.as_mut_ptr(), bytes) };
        Ok(())
    }

    /// Reads the buffer's start as `count` values of `T` (host-visible buffers only). The
    /// caller has made the device's writes available to the host (a TRANSFER → HOST barrier
    /// before the submission's fence, as `Image::read_back` records); this makes them
    /// visible, for memory that is not host-coherent (GpuToCpu may be cached, not coherent).
    pub fn read<T: Copy + Default>(&self, count: usize) -> Result<Vec<T>> {
        let allocation = self.allocation.as_ref().ok_or_else(|| Error::Other("buffer has no memory".into()))?;
        // SAFETY: the memory belongs to this device and is mapped whole by the allocator, so
        // the range from 0 to VK_WHOLE_SIZE lies in the mapped range.
        let range = vk::MappedMemoryRange::default().memory(unsafe { allocation.memory() }).offset(0).size(vk::WHOLE_SIZE);
        // SAFETY: as above; no other thread writes this memory.
        unsafe { self.device.raw.invalidate_mapped_memory_ranges(&[range]) }.call("vkInvalidateMappedMemoryRanges")?;
        let slice = allocation.mapped_slice().ok_or_else(|| Error::Other("buffer is not host-visible".into()))?;
        let bytes = count * std::mem::size_of::<T>();
        if bytes > slice.len() {
            return Err(Error::Other(format!("read of {bytes} bytes from a buffer of {}", slice.len())));
        }
        let mut out = vec![T::default(); count];
        // SAFETY: `out` has room for `bytes`; the GPU writes are visible (see above).
        unsafe { std::ptr::copy_nonoverlapping(slice.as_ptr(), out.as_mut_ptr().cast::<u8>(), bytes) };
        Ok(out)
    }

    pub fn raw(&self) -> vk::Buffer {
        self.raw
    }
}

impl Drop for Buffer {
    fn drop(&mut self) {
        // SAFETY: no submission using the buffer is pending (every submission is waited for).
        unsafe { self.device.raw.destroy_buffer(self.raw, None) };
        if let Some(allocation) = self.allocation.take() {
            self.device.free(allocation);
        }
    }
}

/// A buffer that shaders read through a typed view (`textureBuffer`, `itextureBuffer`, ...),
/// element by element with `texelFetch`. On lavapipe such a fetch costs less than a storage-buffer
/// load (see docs/shaders.md), which is why the AO frame table is one.
pub struct TexelBuffer {
    pub buffer: Buffer,
    pub(crate) view: vk::BufferView,
}

impl TexelBuffer {
    /// A host-visible buffer of `size` bytes viewed as elements of `format`.
    pub fn new(device: &Arc<Device>, name: &str, size: u64, format: vk::Format) -> Result<TexelBuffer> {
        let buffer = Buffer::new(device, name, size, vk::BufferUsageFlags::UNIFORM_TEXEL_BUFFER, MemoryLocation::CpuToGpu)?;
        let info = vk::BufferViewCreateInfo::default().buffer(buffer.raw).format(format).offset(0).range(vk::WHOLE_SIZE);
        // SAFETY: valid device; the buffer is live and was created for texel-buffer use.
        let view = unsafe { device.raw.create_buffer_view(&info, None) }.call("vkCreateBufferView")?;
        device.set_name(view, &format!("{name} view"));
        Ok(TexelBuffer { buffer, view })
    }
}

impl Drop for TexelBuffer {
    fn drop(&mut self) {
        // SAFETY: no pending submission uses the view; the buffer outlives it (fields drop after).
        unsafe { self.buffer.device.raw.destroy_buffer_view(self.view, None) };
    }
}
