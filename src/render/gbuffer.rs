//! The G-buffer pass: rasterises the mesh into (view-space normal, linear depth), and, when the
//! final shading asks for it, the diffuse albedo.

use crate::error::{Error, Result};
use super::renderer::read_image;
use crate::ao::GBuffer;
use crate::scene::{Camera, Intrinsics, Scene};
use crate::shaders;
use crate::vk::{Buffer, CommandBuffer, Device, GraphicsPipeline, Image, ImageUse, PipelineLayout};
use ash::vk;
use std::sync::Arc;

pub const GBUFFER_FORMAT: vk::Format = vk::Format::R32G32B32A32_SFLOAT;
pub const ALBEDO_FORMAT: vk::Format = vk::Format::R8G8B8A8_UNORM;
pub const DEPTH_FORMAT: vk::Format = vk::Format::D32_SFLOAT;

/// The mesh on the GPU: interleaved position, normal, albedo (36 bytes a vertex), and indices.
pub struct MeshBuffers {
    pub vertices: Buffer,
    pub indices: Buffer,
    pub index_count: u32,
}

impl MeshBuffers {
    pub fn new(device: &Arc<Device>, scene: &Scene) -> Result<MeshBuffers> {
        let mesh = &scene.mesh;
        if mesh.triangle_count() == 0 {
            return Err(Error::InvalidParameter(format!("scene {:?} has no triangles", scene.name)));
        }
        if mesh.positions.iter().any(|p| !p.is_finite()) {
            return Err(Error::InvalidParameter(format!("scene {:?} has a vertex that is not finite", scene.name)));
        }
        Ok(MeshBuffers {
            vertices: Buffer::with_data(device, "mesh vertices", vk::BufferUsageFlags::VERTEX_BUFFER, &mesh.interleaved())?,
            indices: Buffer::with_data(device, "mesh indices", vk::BufferUsageFlags::INDEX_BUFFER, &mesh.indices)?,
            index_count: mesh.indices.len() as u32,
        })
    }

    /// Records the binding of the buffers and the indexed draw.
    pub fn draw(&self, device: &Device, cmd: &CommandBuffer) {
        // SAFETY: recording inside a rendering scope; the buffers outlive the submissions.
        unsafe {
            device.raw().cmd_bind_vertex_buffers(cmd.raw(), 0, &[self.vertices.raw()], &[0]);
            device.raw().cmd_bind_index_buffer(cmd.raw(), self.indices.raw(), 0, vk::IndexType::UINT32);
            device.raw().cmd_draw_indexed(cmd.raw(), self.index_count, 1, 0, 0, 0);
        }
    }
}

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
    pub fn read(&self, device: &Arc<Device>, readback: &Buffer, intrinsics: Intrinsics) -> Result<GBuffer> {
        let (width, height) = (self.gbuffer.width, self.gbuffer.height);
        let raw: Vec<f32> = read_image(device, &self.gbuffer, readback, width as usize * height as usize * 4)?;
        Ok(GBuffer { width, height, intrinsics, texels: raw.chunks_exact(4).map(|c| [c[0], c[1], c[2], c[3]]).collect() })
    }

    /// Device memory of the images this pass owns.
    pub fn memory_bytes(&self) -> u64 {
        self.gbuffer.memory_bytes + self.depth.memory_bytes + self.albedo.as_ref().map_or(0, |a| a.memory_bytes)
    }
}

/// Two column-major matrices as push-constant bytes.
pub fn matrices_push(a: [f32; 16], b: [f32; 16]) -> Vec<u8> {
    a.iter().chain(b.iter()).flat_map(|f| f.to_ne_bytes()).collect()
}

/// Begins dynamic rendering over the whole `width × height` target, with viewport and scissor.
pub fn begin_rendering(
    device: &Device,
    cmd: &CommandBuffer,
    width: u32,
    height: u32,
    colour: &[vk::RenderingAttachmentInfo],
    depth: Option<&vk::RenderingAttachmentInfo>,
) {
    let area = vk::Rect2D { offset: vk::Offset2D { x: 0, y: 0 }, extent: vk::Extent2D { width, height } };
    let mut info = vk::RenderingInfo::default().render_area(area).layer_count(1).color_attachments(colour);
    if let Some(d) = depth {
        info = info.depth_attachment(d);
    }
    let viewport = vk::Viewport { x: 0.0, y: 0.0, width: width as f32, height: height as f32, min_depth: 0.0, max_depth: 1.0 };
    // SAFETY: recording outside any rendering scope; the attachments are in the given layouts.
    unsafe {
        device.raw().cmd_begin_rendering(cmd.raw(), &info);
        device.raw().cmd_set_viewport(cmd.raw(), 0, &[viewport]);
        device.raw().cmd_set_scissor(cmd.raw(), 0, &[area]);
    }
}
