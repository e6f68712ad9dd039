//! 2D images with their memory and a view.

use super::barrier::{image_barrier, ImageUse};
use super::{Buffer, CommandBuffer, Device};
use crate::error::{Result, VkResultExt};
use ash::vk;
use gpu_allocator::vulkan::Allocation;
use gpu_allocator::MemoryLocation;
use std::sync::Arc;

pub struct Image {
    device: Arc<Device>,
    pub(crate) raw: vk::Image,
    pub(crate) view: vk::ImageView,
    allocation: Option<Allocation>,
    pub format: vk::Format,
    pub width: u32,
    pub height: u32,
    /// Mip levels; `view` covers them all, `level_views[l]` level l alone.
    pub mip_levels: u32,
    level_views: Vec<vk::ImageView>,
    /// Bytes of device memory bound to the image.
    pub memory_bytes: u64,
}

impl Image {
    pub fn new(
        device: &Arc<Device>,
        name: &str,
        width: u32,
        height: u32,
        format: vk::Format,
        usage: vk::ImageUsageFlags,
    ) -> Result<Image> {
        Image::with_mips(device, name, width, height, format, usage, 1)
    }

    /// An image of `mip_levels` levels (level l is max(1, ⌊size / 2^l⌋)), with a view of each
    /// level beside the view of all of them.
    pub fn with_mips(
        device: &Arc<Device>,
        name: &str,
        width: u32,
        height: u32,
        format: vk::Format,
        usage: vk::ImageUsageFlags,
        mip_levels: u32,
    ) -> Result<Image> {
        let aspect = aspect_of(format);
        let info = vk::ImageCreateInfo::default()
            .image_type(vk::ImageType::TYPE_2D)
            .format(format)
            .extent(vk::Extent3D { width, height, depth: 1 })
            .mip_levels(mip_levels)
            .array_layers(1)
            .samples(vk::SampleCountFlags::TYPE_1)
            .tiling(vk::ImageTiling::OPTIMAL)
            .usage(usage)
            .sharing_mode(vk::SharingMode::EXCLUSIVE)
            .initial_layout(vk::ImageLayout::UNDEFINED);
        // SAFETY: valid device and create info.
        let raw = unsafe { device.raw.create_image(&info, None) }.call("vkCreateImage")?;
        let mut image = Image {
            device: device.clone(),
            raw,
            view: vk::ImageView::null(),
            allocation: None,
            format,
            width,
            height,
            mip_levels,
            level_views: Vec::new(),
            memory_bytes: 0,
        };
        device.set_name(raw, name);
        // SAFETY: `raw` is a live image of this device.
        let requirements = unsafe { device.raw.get_image_memory_requirements(raw) };
        let allocation = device.allocate(name, requirements, MemoryLocation::GpuOnly, false, || format!("image {name:?} ({width}×{height})"))?;
        image.memory_bytes = requirements.size;
        // SAFETY: the allocation satisfies the image's requirements.
        unsafe { device.raw.bind_image_memory(raw, allocation.memory(), allocation.offset()) }.call("vkBindImageMemory")?;
        image.allocation = Some(allocation);
        let view_of = |range: vk::ImageSubresourceRange, label: &str| -> Result<vk::ImageView> {
            let view_info = vk::ImageViewCreateInfo::default().image(raw).view_type(vk::ImageViewType::TYPE_2D).format(format).subresource_range(range);
            // SAFETY: the image is bound to memory.
            let view = unsafe { device.raw.create_image_view(&view_info, None) }.call("vkCreateImageView")?;
            device.set_name(view, label);
            Ok(view)
        };
        image.view = view_of(subresource_levels(aspect, 0, mip_levels), &format!("{name} view"))?;
        if mip_levels > 1 {
            for level in 0..mip_levels {
                let view = view_of(subresource_levels(aspect, level, 1), &format!("{name} level {level} view"))?;
                image.level_views.push(view);
            }
        }
        Ok(image)
    }

    /// The view of mip level `level` alone (of a single-level image, its view).
    pub fn level_view(&self, level: u32) -> vk::ImageView {
        if self.mip_levels == 1 { self.view } else { self.level_views[level as usize] }
    }

    pub fn aspect(&self) -> vk::ImageAspectFlags {
        aspect_of(self.format)
    }

    /// Records the barrier from one use of the image to the next, keeping its contents.
    pub fn transition(&self, cmd: &CommandBuffer, before: ImageUse, after: ImageUse) {
        self.barrier(cmd, before, after, false);
    }

    /// Records the barrier into `after`, discarding the contents: the next use overwrites the
    /// image. `before` is how it was last used (its stages are waited for: no write overtakes
    /// an earlier read).
    pub fn discard(&self, cmd: &CommandBuffer, before: ImageUse, after: ImageUse) {
        self.barrier(cmd, before, after, true);
    }

    fn barrier(&self, cmd: &CommandBuffer, before: ImageUse, after: ImageUse, discard: bool) {
        let barrier = [image_barrier(self.raw, subresource_levels(self.aspect(), 0, self.mip_levels), before, after, discard)];
        // SAFETY: recording; the image is alive for as long as the command buffer is used
        // (owners keep images beside the command buffers that use them).
        unsafe {
            self.device.raw.cmd_pipeline_barrier(cmd.raw, before.stages(), after.stages(), vk::DependencyFlags::empty(), &[], &[], &barrier)
        };
    }

    /// Records a copy of the whole image (in `layout`) into `buffer`, tightly packed.
    pub fn copy_to_buffer(&self, cmd: &CommandBuffer, layout: vk::ImageLayout, buffer: &Buffer) {
        let region = [vk::BufferImageCopy::default()
            .image_subresource(vk::ImageSubresourceLayers {
                aspect_mask: self.aspect(),
                mip_level: 0,
                base_array_layer: 0,
                layer_count: 1,
            })
            .image_extent(vk::Extent3D { width: self.width, height: self.height, depth: 1 })];
        // SAFETY: recording; the buffer is large enough (callers size it from the image).
        unsafe { self.device.raw.cmd_copy_image_to_buffer(cmd.raw, self.raw, layout, buffer.raw, &region) };
    }

    pub fn view(&self) -> vk::ImageView {
        self.view
    }

    /// Copies the whole image, written by compute and left in GENERAL, into `readback` (at
    /// least `count` values of `T`), waits, and returns those first `count` values. The image
    /// is left ready for compute to read.
    pub fn read_back<T: Copy + Default>(&self, readback: &Buffer, count: usize) -> Result<Vec<T>> {
        let cmd = self.device.command_buffer("readback")?;
        cmd.begin()?;
        self.transition(&cmd, ImageUse::Written, ImageUse::TransferSrc);
        self.copy_to_buffer(&cmd, ImageUse::TransferSrc.layout(), readback);
        self.transition(&cmd, ImageUse::TransferSrc, ImageUse::ComputeRead);
        cmd.memory_barrier(vk::PipelineStageFlags::TRANSFER, vk::AccessFlags::TRANSFER_WRITE, vk::PipelineStageFlags::HOST, vk::AccessFlags::HOST_READ);
        cmd.end()?;
        self.device.submit_and_wait(&cmd)?;
        readback.read::<T>(count)
    }
}

impl Image {
    /// Fills level 0 of the image from `data` (tightly packed texels) through a staging
    /// buffer, waits, and leaves the image in GENERAL for compute to read.
    pub fn upload<T: Copy>(&self, data: &[T]) -> Result<()> {
        let staging = Buffer::with_data(&self.device, "image upload", vk::BufferUsageFlags::TRANSFER_SRC, data)?;
        let cmd = self.device.command_buffer("image upload")?;
        cmd.begin()?;
        self.discard(&cmd, ImageUse::ComputeRead, ImageUse::TransferDst);
        let region = [vk::BufferImageCopy::default()
            .image_subresource(vk::ImageSubresourceLayers { aspect_mask: self.aspect(), mip_level: 0, base_array_layer: 0, layer_count: 1 })
            .image_extent(vk::Extent3D { width: self.width, height: self.height, depth: 1 })];
        // SAFETY: recording; the staging buffer holds the whole level (callers size `data` from the image).
        unsafe { self.device.raw.cmd_copy_buffer_to_image(cmd.raw, staging.raw, self.raw, ImageUse::TransferDst.layout(), &region) };
        self.transition(&cmd, ImageUse::TransferDst, ImageUse::ComputeRead);
        cmd.end()?;
        self.device.submit_and_wait(&cmd)
    }
}

fn subresource_levels(aspect: vk::ImageAspectFlags, base: u32, count: u32) -> vk::ImageSubresourceRange {
    vk::ImageSubresourceRange { aspect_mask: aspect, base_mip_level: base, level_count: count, base_array_layer: 0, layer_count: 1 }
}

impl Drop for Image {
    fn drop(&mut self) {
        // SAFETY: no pending submission uses the image (every submission is waited for).
        unsafe {
            for &view in &self.level_views {
                self.device.raw.destroy_image_view(view, None);
            }
            if self.view != vk::ImageView::null() {
                self.device.raw.destroy_image_view(self.view, None);
            }
            self.device.raw.destroy_image(self.raw, None);
        }
        if let Some(allocation) = self.allocation.take() {
            self.device.free(allocation);
        }
    }
}

/// The aspect of an image of `format`: depth for the one depth format this crate uses.
fn aspect_of(format: vk::Format) -> vk::ImageAspectFlags {
    if format == vk::Format::D32_SFLOAT { vk::ImageAspectFlags::DEPTH } else { vk::ImageAspectFlags::COLOR }
}
