//! The compose pass (glsl/view_compose.comp): makes the picture the window shows from the
//! frames' images — one frame's, the split screen, the difference or the Yee map — at the
//! window's size.

use super::settings::{Compare, Picture, Settings};
use crate::error::Result;
use crate::gpu::Frame;
use crate::shaders::{self, layout};
use crate::vk::{Binding, CommandBuffer, ComputePipeline, DescriptorSet, DescriptorSetLayout, Device, Image, ImageUse, PipelineLayout};
use ash::vk;
use std::sync::Arc;

/// The format the picture is composed in for a swapchain that does (true) or does not encode
/// sRGB itself: linear 16-bit float for the one, the display's 8-bit values for the other
/// (view_compose.comp's header).
pub fn picture_format(linear: bool) -> vk::Format {
    if linear { vk::Format::R16G16B16A16_SFLOAT } else { vk::Format::R8G8B8A8_UNORM }
}
const WORKGROUP: u32 = 16;

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct ComposePush {
    out_size: [i32; 2],
    src_size: [i32; 2],
    mode: i32,
    show: i32,
    pad: i32,
    split_x: f32,
    gain: f32,
    ao_power: f32,
}

pub struct ComposePass {
    /// For an 8-bit picture, and for a linear one.
    pipeline: ComputePipeline,
    linear_pipeline: ComputePipeline,
    layout: PipelineLayout,
    set: DescriptorSet,
    _set_layout: DescriptorSetLayout,
    /// 1×1 stand-ins bound where a frame has no such image (no shading, no full form, no map).
    blank_rgba: Image,
    blank_grey: Image,
    blank_bent: Image,
    device: Arc<Device>,
}

/// What one dispatch reads: the frames and the Yee map.
pub struct Sources<'a> {
    pub variant: &'a Frame,
    pub full: Option<&'a Frame>,
    pub yee: Option<&'a Image>,
}

impl ComposePass {
    pub fn new(device: &Arc<Device>) -> Result<ComposePass> {
        let storage = vk::DescriptorType::STORAGE_IMAGE;
        let bindings: Vec<(u32, vk::DescriptorType, u32)> = [
            layout::VIEW_BINDING_FINAL_VARIANT,
            layout::VIEW_BINDING_AO_VARIANT,
            layout::VIEW_BINDING_FINAL_FULL,
            layout::VIEW_BINDING_AO_FULL,
            layout::VIEW_BINDING_YEE,
            layout::VIEW_BINDING_OUT,
            layout::VIEW_BINDING_BENT_VARIANT,
            layout::VIEW_BINDING_BENT_FULL,
        ]
        .into_iter()
        .map(|b| (b, storage, 1))
        .collect();
        let set_layout = DescriptorSetLayout::with_counts(device, "view compose set layout", &bindings, vk::ShaderStageFlags::COMPUTE)?;
        let push = vk::PushConstantRange { stage_flags: vk::ShaderStageFlags::COMPUTE, offset: 0, size: std::mem::size_of::<ComposePush>() as u32 };
        let layout = PipelineLayout::new(device, "view compose layout", &[&set_layout], Some(push))?;
        let pipeline = ComputePipeline::specialised(device, "view compose", &layout, shaders::VIEW_COMPOSE_COMP, &[])?;
        let linear_pipeline = ComputePipeline::specialised(device, "view compose (linear)", &layout, shaders::VIEW_COMPOSE_COMP_LINEAR, &[])?;
        let set = DescriptorSet::new(device, "view compose set", &set_layout)?;
        let blank_rgba = Image::new(device, "blank rgba", 1, 1, vk::Format::R8G8B8A8_UNORM, vk::ImageUsageFlags::STORAGE | vk::ImageUsageFlags::TRANSFER_DST)?;
        blank_rgba.upload(&[0u8; 4])?;
        let blank_grey = Image::new(device, "blank grey", 1, 1, vk::Format::R32_SFLOAT, vk::ImageUsageFlags::STORAGE | vk::ImageUsageFlags::TRANSFER_DST)?;
        blank_grey.upload(&[0f32])?;
        let blank_bent = Image::new(device, "blank bent normal", 1, 1, crate::gpu::BENT_FORMAT, vk::ImageUsageFlags::STORAGE | vk::ImageUsageFlags::TRANSFER_DST)?;
        blank_bent.upload(&[0u16; 4])?;
        Ok(ComposePass { pipeline, linear_pipeline, layout, set, _set_layout: set_layout, blank_rgba, blank_grey, blank_bent, device: device.clone() })
    }

    /// Records the picture of `settings` from `sources` into `out` (window-sized, in
    /// [`picture_format`]`(linear)`); leaves `out` ready to be blitted from. The frames' images
    /// were written by submissions before this one.
    pub fn record(&self, cmd: &CommandBuffer, sources: &Sources, settings: &Settings, out: &Image, linear: bool) -> Result<()> {
        let variant = sources.variant;
        // A map of another size (made before a resize) is never read: the picture reads the map
        // at the frame's pixels.
        let yee = sources.yee.filter(|m| (m.width, m.height) == (variant.width, variant.height));
        let (variant_final, variant_ao) = (variant.final_image().unwrap_or(&self.blank_rgba), variant.ao_image().unwrap_or(&self.blank_grey));
        let full_final = sources.full.and_then(Frame::final_image).unwrap_or(&self.blank_rgba);
        let full_ao = sources.full.and_then(Frame::ao_image).unwrap_or(&self.blank_grey);
        let variant_bent = variant.bent_image().unwrap_or(&self.blank_bent);
        let full_bent = sources.full.and_then(Frame::bent_image).unwrap_or(&self.blank_bent);
        self.set.write(&[
            (layout::VIEW_BINDING_FINAL_VARIANT, Binding::StorageImage(variant_final)),
            (layout::VIEW_BINDING_AO_VARIANT, Binding::StorageImage(variant_ao)),
            (layout::VIEW_BINDING_FINAL_FULL, Binding::StorageImage(full_final)),
            (layout::VIEW_BINDING_AO_FULL, Binding::StorageImage(full_ao)),
            (layout::VIEW_BINDING_YEE, Binding::StorageImage(yee.unwrap_or(&self.blank_grey))),
            (layout::VIEW_BINDING_OUT, Binding::StorageImage(out)),
            (layout::VIEW_BINDING_BENT_VARIANT, Binding::StorageImage(variant_bent)),
            (layout::VIEW_BINDING_BENT_FULL, Binding::StorageImage(full_bent)),
        ]);
        let mode = match (settings.compare, sources.full.is_some(), yee.is_some()) {
            (Compare::Split, true, _) => layout::VIEW_MODE_SPLIT,
            (Compare::Difference, true, _) => layout::VIEW_MODE_DIFFERENCE,
            (Compare::Yee, _, true) => layout::VIEW_MODE_YEE,
            _ => layout::VIEW_MODE_ONE,
        };
        let push = ComposePush {
            out_size: [out.width as i32, out.height as i32],
            src_size: [variant.width as i32, variant.height as i32],
            mode,
            show: match settings.picture {
                Picture::Final => 0,
                Picture::Ao => 1,
                Picture::Bent => 2,
            },
            pad: 0,
            split_x: settings.split * out.width as f32,
            gain: settings.gain,
            ao_power: settings.power,
        };
        // The frames' passes wrote their images in earlier submissions: make those writes
        // visible here, and let the picture's last blit finish before it is written again.
        cmd.memory_barrier(
            vk::PipelineStageFlags::COMPUTE_SHADER | vk::PipelineStageFlags::TRANSFER,
            vk::AccessFlags::SHADER_WRITE | vk::AccessFlags::TRANSFER_WRITE,
            vk::PipelineStageFlags::COMPUTE_SHADER,
            vk::AccessFlags::SHADER_READ,
        );
        out.discard(cmd, ImageUse::TransferSrc, ImageUse::ComputeStorage);
        cmd.begin_label("view compose");
        let d = self.device.raw();
        // SAFETY: recording; the set's images are alive until the submission is waited for.
        unsafe {
            let pipeline = if linear { &self.linear_pipeline } else { &self.pipeline };
            d.cmd_bind_pipeline(cmd.raw(), vk::PipelineBindPoint::COMPUTE, pipeline.raw);
            d.cmd_bind_descriptor_sets(cmd.raw(), vk::PipelineBindPoint::COMPUTE, self.layout.raw, 0, &[self.set.raw], &[]);
            d.cmd_push_constants(cmd.raw(), self.layout.raw, vk::ShaderStageFlags::COMPUTE, 0, bytemuck::bytes_of(&push));
            d.cmd_dispatch(cmd.raw(), out.width.div_ceil(WORKGROUP), out.height.div_ceil(WORKGROUP), 1);
        }
        cmd.end_label();
        out.transition(cmd, ImageUse::ComputeStorage, ImageUse::TransferSrc);
        Ok(())
    }
}
