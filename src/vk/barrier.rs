//! Image barriers named by how the image is used, in the manner of wgpu-hal's conversion table
//! and kajiya's access types: a use is a layout, the stages that touch the image, and how they
//! touch it. A barrier from one use to another waits for the stages of the first, makes its
//! writes visible, and moves the image into the layout of the second. Only writes go in the
//! source access mask (a read leaves nothing to make available); the source stages are kept
//! even for reads, so a later write waits for earlier reads.

use ash::vk;

/// How a pass uses an image.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ImageUse {
    /// Read and written by compute shaders as a storage image (the AO images, the shading's
    /// output).
    ComputeStorage,
    /// Read by compute shaders (GENERAL).
    ComputeRead,
    /// Sampled by compute shaders as a depth texture (a shadow map).
    ComputeSampledDepth,
    /// Read by compute shaders and copied from by a readback, in GENERAL (the G-buffer once
    /// rendered).
    ComputeAndTransferRead,
    /// In GENERAL after a compute pass or a render pass wrote it: what a readback waits for.
    Written,
    /// Rendered to as a colour attachment.
    ColourTarget,
    /// Tested and written as a depth attachment.
    DepthTarget,
    /// Copied from (a readback).
    TransferSrc,
    /// Copied or blitted to.
    TransferDst,
    /// Rendered to as a colour attachment with blending (read and written).
    ColourTargetBlended,
    /// A swapchain image just acquired: its contents are undefined, and the acquire semaphore
    /// was waited for at the transfer stage, which the first barrier waits on.
    Acquired,
    /// Handed to the presentation engine.
    Present,
}

impl ImageUse {
    pub fn layout(self) -> vk::ImageLayout {
        match self {
            ImageUse::ComputeStorage | ImageUse::ComputeRead | ImageUse::ComputeAndTransferRead | ImageUse::Written => vk::ImageLayout::GENERAL,
            ImageUse::ComputeSampledDepth => vk::ImageLayout::DEPTH_STENCIL_READ_ONLY_OPTIMAL,
            ImageUse::ColourTarget => vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL,
            ImageUse::DepthTarget => vk::ImageLayout::DEPTH_ATTACHMENT_OPTIMAL,
            ImageUse::TransferSrc => vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
            ImageUse::TransferDst => vk::ImageLayout::TRANSFER_DST_OPTIMAL,
            ImageUse::ColourTargetBlended => vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL,
            ImageUse::Acquired => vk::ImageLayout::UNDEFINED,
            ImageUse::Present => vk::ImageLayout::PRESENT_SRC_KHR,
        }
    }

    pub fn stages(self) -> vk::PipelineStageFlags {
        type S = vk::PipelineStageFlags;
        match self {
            ImageUse::ComputeStorage | ImageUse::ComputeRead | ImageUse::ComputeSampledDepth => S::COMPUTE_SHADER,
            ImageUse::ComputeAndTransferRead => S::COMPUTE_SHADER | S::TRANSFER,
            ImageUse::Written => S::COMPUTE_SHADER | S::COLOR_ATTACHMENT_OUTPUT,
            ImageUse::ColourTarget => S::COLOR_ATTACHMENT_OUTPUT,
            ImageUse::DepthTarget => S::EARLY_FRAGMENT_TESTS | S::LATE_FRAGMENT_TESTS,
            ImageUse::TransferSrc | ImageUse::TransferDst | ImageUse::Acquired => S::TRANSFER,
            ImageUse::ColourTargetBlended => S::COLOR_ATTACHMENT_OUTPUT,
            ImageUse::Present => S::BOTTOM_OF_PIPE,
        }
    }

    pub fn access(self) -> vk::AccessFlags {
        type A = vk::AccessFlags;
        match self {
            ImageUse::ComputeStorage => A::SHADER_READ | A::SHADER_WRITE,
            ImageUse::ComputeRead | ImageUse::ComputeSampledDepth => A::SHADER_READ,
            ImageUse::ComputeAndTransferRead => A::SHADER_READ | A::TRANSFER_READ,
            ImageUse::Written => A::SHADER_WRITE | A::COLOR_ATTACHMENT_WRITE,
            ImageUse::ColourTarget => A::COLOR_ATTACHMENT_WRITE,
            ImageUse::DepthTarget => A::DEPTH_STENCIL_ATTACHMENT_READ | A::DEPTH_STENCIL_ATTACHMENT_WRITE,
            ImageUse::TransferSrc => A::TRANSFER_READ,
            ImageUse::TransferDst => A::TRANSFER_WRITE,
            ImageUse::ColourTargetBlended => A::COLOR_ATTACHMENT_READ | A::COLOR_ATTACHMENT_WRITE,
            ImageUse::Acquired | ImageUse::Present => A::empty(),
        }
    }

    /// The writes among [`ImageUse::access`]: what a barrier after this use makes available.
    pub fn writes(self) -> vk::AccessFlags {
        let writes = vk::AccessFlags::SHADER_WRITE
            | vk::AccessFlags::COLOR_ATTACHMENT_WRITE
            | vk::AccessFlags::DEPTH_STENCIL_ATTACHMENT_WRITE
            | vk::AccessFlags::TRANSFER_WRITE;
        self.access() & writes
    }
}

/// The barrier from `before` to `after`, over `range`; with `discard`, the old contents are not
/// kept (the old layout is UNDEFINED), which lets a driver skip the layout conversion.
pub(crate) fn image_barrier(image: vk::Image, range: vk::ImageSubresourceRange, before: ImageUse, after: ImageUse, discard: bool) -> vk::ImageMemoryBarrier<'static> {
    vk::ImageMemoryBarrier::default()
        .old_layout(if discard { vk::ImageLayout::UNDEFINED } else { before.layout() })
        .new_layout(after.layout())
        .src_access_mask(before.writes())
        .dst_access_mask(after.access())
        .src_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
        .dst_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
        .image(image)
        .subresource_range(range)
}

#[cfg(test)]
mod tests {
    use super::ImageUse;
    use ash::vk;

    #[test]
    fn only_writes_are_made_available() {
        assert_eq!(ImageUse::ComputeRead.writes(), vk::AccessFlags::empty());
        assert_eq!(ImageUse::TransferSrc.writes(), vk::AccessFlags::empty());
        assert_eq!(ImageUse::ComputeStorage.writes(), vk::AccessFlags::SHADER_WRITE);
        assert_eq!(ImageUse::DepthTarget.writes(), vk::AccessFlags::DEPTH_STENCIL_ATTACHMENT_WRITE);
    }
}
