//! The G-buffer pass: rasterises the mesh into (view-space normal, linear depth), and, when the
//! final shading asks for it, the diffuse albedo.

use crate::error::Result;
use crate::ao::GBuffer;
use crate::scene::{Camera, Intrinsics};
use crate::shaders;
use super::mesh::{begin_rendering, matrices_push, MeshBuffers};
use crate::vk::{Buffer, CommandBuffer, Device, GraphicsPipeline, Image, ImageUse, PipelineLayout};
use ash::vk;
use std::sync::Arc;

pub const GBUFFER_FORMAT: vk::Format = vk::Format::R32G32B32A32_SFLOAT;
pub const ALBEDO_FORMAT: vk::Format = vk::Format::R8G8B8A8_UNORM;
pub const DEPTH_FORMAT: vk::Format = vk::Format::D32_SFLOAT;

pub struct GbufferPass {
    pipeline: GraphicsPipeline,
    layout: PipelineLayout,
    pub gbuffer: Image,
    pub depth: Image,
    /// The diffuse albedo, only when the final shading needs it.
    pub albedo: Option<Image>,
}

impl GbufferPass {
    pub fn new(device: &Arc<Device>, width: u32, height: u32, with_albedo: bool) -> Result<GbufferPass> {
        let storage = vk::ImageUsageFlags::STORAGE | vk::ImageUsageFlags::TRANSFER_SRC;
        let gbuffer = Image::new(device, "gbuffer (normal, depth)", width, height, GBUFFER_FORMAT, storage | vk::ImageUsageFlags::COLOR_ATTACHMENT)?;
        let depth = Image::new(device, "gbuffer depth test", width, height, DEPTH_FORMAT, vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT)?;
        let albedo = if with_albedo {
            Some(Image::new(device, "gbuffer albedo", width, height, ALBEDO_FORMAT, storage | vk::ImageUsageFlags::COLOR_ATTACHMENT)?)
        } else {
            None
        };
        let push = vk::PushConstantRange { stage_flags: vk::ShaderStageFlags::VERTEX, offset: 0, size: 128 };
        let layout = PipelineLayout::new(device, "gbuffer layout", &[], Some(push))?;
        let (vertex, fragment, colours): (&[u32], &[u32], &[vk::Format]) = if with_albedo {
            (shaders::GBUFFER_VERT_ALBEDO, shaders::GBUFFER_FRAG_ALBEDO, &[GBUFFER_FORMAT, ALBEDO_FORMAT])
        } else {
            (shaders::GBUFFER_VERT, shaders::GBUFFER_FRAG, &[GBUFFER_FORMAT])
        };
        let pipeline = GraphicsPipeline::new_raster(device, "gbuffer", &layout, vertex, Some(fragment), colours, DEPTH_FORMAT, if with_albedo { 3 } else { 2 })?;
        Ok(GbufferPass { pipeline, layout, gbuffer, depth, albedo })
    }

    /// Records the pass; leaves the G-buffer (and albedo) in GENERAL for compute and transfer.
    pub fn record(&self, device: &Device, cmd: &CommandBuffer, mesh: &MeshBuffers, camera: &Camera) {
        let (width, height) = (self.gbuffer.width, self.gbuffer.height);
        let targets: Vec<&Image> = std::iter::once(&self.gbuffer).chain(self.albedo.as_ref()).collect();
        for image in &targets {
            // the previous frame's passes and readback may still read it
            image.discard(cmd, ImageUse::ComputeAndTransferRead, ImageUse::ColourTarget);
        }
        self.depth.discard(cmd, ImageUse::DepthTarget, ImageUse::DepthTarget);
        let colour: Vec<vk::RenderingAttachmentInfo> = targets
            .iter()
            .map(|image| {
                vk::RenderingAttachmentInfo::default()
                    .image_view(image.view())
                    .image_layout(vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL)
                    .load_op(vk::AttachmentLoadOp::CLEAR)
                    .store_op(vk::AttachmentStoreOp::STORE)
                    .clear_value(vk::ClearValue { color: vk::ClearColorValue { float32: [0.0; 4] } })
            })
            .collect();
        let depth = vk::RenderingAttachmentInfo::default()
            .image_view(self.depth.view())
            .image_layout(vk::ImageLayout::DEPTH_ATTACHMENT_OPTIMAL)
            .load_op(vk::AttachmentLoadOp::CLEAR)
            .store_op(vk::AttachmentStoreOp::DONT_CARE)
            .clear_value(vk::ClearValue { depth_stencil: vk::ClearDepthStencilValue { depth: 1.0, stencil: 0 } });
        let push = matrices_push(camera.view().to_cols_array(), camera.projection(width as f32 / height as f32).to_cols_array());
        cmd.begin_label("gbuffer");
        begin_rendering(device, cmd, width, height, &colour, Some(&depth));
        // SAFETY: recording inside the rendering scope; pipeline and layout outlive submissions.
        unsafe {
            device.raw().cmd_bind_pipeline(cmd.raw(), vk::PipelineBindPoint::GRAPHICS, self.pipeline.raw);
            device.raw().cmd_push_constants(cmd.raw(), self.layout.raw, vk::ShaderStageFlags::VERTEX, 0, &push);
        }
        mesh.draw(device, cmd);
        // SAFETY: ends the scope begun above.
        unsafe { device.raw().cmd_end_rendering(cmd.raw()) };
        cmd.end_label();
        for image in &targets {
            image.transition(cmd, ImageUse::ColourTarget, ImageUse::ComputeAndTransferRead);
        }
    }

    /// Reads the G-buffer of the last run frame back through `readback` (at least 16 bytes a
    /// pixel), as the CPU reference takes it.
    pub fn read(&self, readback: &Buffer, intrinsics: Intrinsics) -> Result<GBuffer> {
        let (width, height) = (self.gbuffer.width, self.gbuffer.height);
        let raw: Vec<f32> = self.gbuffer.read_back(readback, width as usize * height as usize * 4)?;
        Ok(GBuffer { width, height, intrinsics, texels: raw.chunks_exact(4).map(|c| [c[0], c[1], c[2], c[3]]).collect() })
    }

    /// Device memory of the images this pass owns.
    pub fn memory_bytes(&self) -> u64 {
        self.gbuffer.memory_bytes + self.depth.memory_bytes + self.albedo.as_ref().map_or(0, |a| a.memory_bytes)
    }
}
