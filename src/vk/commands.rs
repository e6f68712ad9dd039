//! Command buffers, and the barriers the passes need between them.

use super::{DescriptorSet, Device, PipelineLayout};
use crate::error::{Result, VkResultExt};
use ash::vk;
use std::sync::Arc;

pub struct CommandBuffer {
    device: Arc<Device>,
    pub(crate) raw: vk::CommandBuffer,
}

impl CommandBuffer {
    pub(crate) fn new(device: &Arc<Device>, name: &str) -> Result<CommandBuffer> {
        let raw = device.with_command_pool(|pool| {
            let info = vk::CommandBufferAllocateInfo::default().command_pool(pool).level(vk::CommandBufferLevel::PRIMARY).command_buffer_count(1);
            // SAFETY: the pool belongs to the device and its lock is held.
            unsafe { device.raw.allocate_command_buffers(&info) }
        })?
        .call("vkAllocateCommandBuffers")?[0];
        device.set_name(raw, name);
        Ok(CommandBuffer { device: device.clone(), raw })
    }

    pub fn raw(&self) -> vk::CommandBuffer {
        self.raw
    }

    /// Starts recording (implicitly resetting what was recorded before).
    pub fn begin(&self) -> Result<()> {
        let info = vk::CommandBufferBeginInfo::default();
        // SAFETY: the buffer is not pending: every submission is waited for.
        unsafe { self.device.raw.begin_command_buffer(self.raw, &info) }.call("vkBeginCommandBuffer")
    }

    pub fn end(&self) -> Result<()> {
        // SAFETY: recording was begun.
        unsafe { self.device.raw.end_command_buffer(self.raw) }.call("vkEndCommandBuffer")
    }

    /// A global memory barrier: `src` writes made visible to `dst` accesses.
    pub fn memory_barrier(
        &self,
        src_stage: vk::PipelineStageFlags,
        src_access: vk::AccessFlags,
        dst_stage: vk::PipelineStageFlags,
        dst_access: vk::AccessFlags,
    ) {
        let barrier = [vk::MemoryBarrier::default().src_access_mask(src_access).dst_access_mask(dst_access)];
        // SAFETY: recording; the barrier references no resources.
        unsafe {
            self.device.raw.cmd_pipeline_barrier(self.raw, src_stage, dst_stage, vk::DependencyFlags::empty(), &barrier, &[], &[])
        };
    }

    /// Compute writes → compute reads (between AO passes).
    pub fn compute_to_compute(&self) {
        self.memory_barrier(
            vk::PipelineStageFlags::COMPUTE_SHADER,
            vk::AccessFlags::SHADER_WRITE,
            vk::PipelineStageFlags::COMPUTE_SHADER,
            vk::AccessFlags::SHADER_READ | vk::AccessFlags::SHADER_WRITE,
        );
    }

    /// One compute dispatch: binds `pipeline` and `set` (set 0 of `layout`), pushes `push`, and
    /// dispatches `groups_x` × `rows.len()` workgroups from row `rows.start` (a band of a long
    /// pass; the compute pipelines are built with DISPATCH_BASE).
    pub fn dispatch_compute(&self, pipeline: vk::Pipeline, layout: &PipelineLayout, set: &DescriptorSet, push: &[u8], groups_x: u32, rows: std::ops::Range<u32>) {
        let d = &self.device.raw;
        // SAFETY: recording; the caller's pipeline, layout and set outlive every submission of
        // this buffer (submissions are waited for), and `push` fits the layout's range.
        unsafe {
            d.cmd_bind_pipeline(self.raw, vk::PipelineBindPoint::COMPUTE, pipeline);
            d.cmd_bind_descriptor_sets(self.raw, vk::PipelineBindPoint::COMPUTE, layout.raw, 0, &[set.raw], &[]);
            d.cmd_push_constants(self.raw, layout.raw, vk::ShaderStageFlags::COMPUTE, 0, push);
            d.cmd_dispatch_base(self.raw, 0, rows.start, 0, groups_x, rows.len() as u32, 1);
        }
    }

    /// A label around a pass, visible in debuggers.
    pub fn begin_label(&self, name: &str) {
        let Some(du) = &self.device.debug_utils else { return };
        let Ok(name) = std::ffi::CString::new(name) else { return };
        let label = vk::DebugUtilsLabelEXT::default().label_name(&name);
        // SAFETY: recording.
        unsafe { du.cmd_begin_debug_utils_label(self.raw, &label) };
    }

    pub fn end_label(&self) {
        let Some(du) = &self.device.debug_utils else { return };
        // SAFETY: recording, after a begin_label.
        unsafe { du.cmd_end_debug_utils_label(self.raw) };
    }
}

impl Drop for CommandBuffer {
    fn drop(&mut self) {
        // SAFETY: never pending (every submission is waited for); the pool outlives us and its
        // lock is held.
        let _ = self.device.with_command_pool(|pool| unsafe { self.device.raw.free_command_buffers(pool, &[self.raw]) });
    }
}
