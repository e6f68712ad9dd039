//! The mesh on the GPU, and what the two raster passes (the G-buffer, the shadow maps) share:
//! the draw, the matrices they push, the dynamic-rendering scope.

use crate::error::{Error, Result};
use crate::scene::Scene;
use crate::vk::{Buffer, CommandBuffer, Device};
use ash::vk;
use std::sync::Arc;

/// The mesh on the GPU, in device-local memory: interleaved position, normal, albedo (36 bytes a
/// vertex), and indices.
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
        let input = vk::PipelineStageFlags::VERTEX_INPUT;
        Ok(MeshBuffers {
            vertices: Buffer::device_local_with_data(device, "mesh vertices", vk::BufferUsageFlags::VERTEX_BUFFER, &mesh.interleaved(), input, vk::AccessFlags::VERTEX_ATTRIBUTE_READ)?,
            indices: Buffer::device_local_with_data(device, "mesh indices", vk::BufferUsageFlags::INDEX_BUFFER, &mesh.indices, input, vk::AccessFlags::INDEX_READ)?,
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

/// Two column-major matrices as push-constant bytes.
pub fn matrices_push(a: [f32; 16], b: [f32; 16]) -> [u8; 128] {
    bytemuck::cast([a, b])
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
