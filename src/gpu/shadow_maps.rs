//! The shadow maps: one depth pass from each light that casts shadows, fitted to the scene's
//! bounding sphere.

use super::gbuffer::DEPTH_FORMAT;
use super::mesh::{begin_rendering, MeshBuffers};
use super::stamps::StampWriter;
use crate::ao::PassId;
use crate::error::{Error, Result};
use crate::scene::{Camera, Light, LightKind, Scene};
use crate::shaders;
use crate::vk::{CommandBuffer, Device, GraphicsPipeline, Image, ImageUse, PipelineLayout};
use ash::vk;
use glam::{Mat4, Vec3, Vec4};
use std::sync::Arc;

/// build.rs's `SHADING_LIMITS`, which shading.comp's array is sized by.
pub const MAX_SHADOW_MAPS: usize = crate::ao::layout::MAX_SHADOW_MAPS as usize;
pub const SHADOW_MAP_SIZE: u32 = 2048;

/// A light's view-projection (world → the light's Vulkan clip space), fitted to the scene's
/// bounding sphere: orthographic along a directional light, a perspective cone from a point
/// light towards the scene (a point light's shadow covers that cone, not a full cube).
pub fn light_view_proj(light: &Light, scene: &Scene) -> Mat4 {
    let (lo, hi) = scene.mesh.bounds();
    let centre = (lo + hi) * 0.5;
    let radius = ((hi - lo).length() * 0.5).max(1e-4);
    let look = |eye: Vec3, target: Vec3| {
        let forward = (target - eye).normalize();
        let up = if forward.y.abs() > 0.99 { Vec3::Z } else { Vec3::Y };
        Camera { eye: eye.into(), target: target.into(), up: up.into(), fov_y_deg: 90.0, near: 1.0, far: 2.0 }.view()
    };
    match light.kind {
        LightKind::Directional { direction } => {
            let dir = Vec3::from(direction).normalize();
            let view = look(centre + dir * (2.0 * radius), centre);
            // Orthographic: x, y ∈ [-r, r], depth from r to 3r in front of the light.
            let (n, f) = (radius, 3.0 * radius);
            let proj = Mat4::from_cols(
                Vec4::new(1.0 / radius, 0.0, 0.0, 0.0),
                Vec4::new(0.0, -1.0 / radius, 0.0, 0.0),
                Vec4::new(0.0, 0.0, -1.0 / (f - n), 0.0),
                Vec4::new(0.0, 0.0, -n / (f - n), 1.0),
            );
            proj * view
        }
        LightKind::Point { position } => {
            let eye = Vec3::from(position);
            let distance = (centre - eye).length().max(1e-4);
            let half_angle = if distance > radius { (radius / distance).asin() } else { 60f32.to_radians() };
            let near = (distance - radius).max(distance * 1e-3);
            let cam = Camera {
                eye: eye.into(),
                target: centre.into(),
                up: if ((centre - eye) / distance).y.abs() > 0.99 { [0.0, 0.0, 1.0] } else { [0.0, 1.0, 0.0] },
                fov_y_deg: (2.0 * half_angle).to_degrees().min(150.0),
                near,
                far: distance + radius,
            };
            cam.projection(1.0) * cam.view()
        }
    }
}

/// The depth map of one light that casts shadows.
pub struct ShadowMap {
    /// The light's index in the scene's lights.
    pub light: usize,
    pub image: Image,
    /// World → the light's clip space.
    pub world_to_light_clip: Mat4,
}

/// One depth map per light with shadows, rendered from the light.
pub struct ShadowMaps {
    pipeline: GraphicsPipeline,
    layout: PipelineLayout,
    pub maps: Vec<ShadowMap>,
    device: Arc<Device>,
}

impl ShadowMaps {
    pub fn new(device: &Arc<Device>, scene: &Scene) -> Result<ShadowMaps> {
        let mut maps = Vec::new();
        for (i, light) in scene.lights.iter().enumerate().filter(|(_, l)| l.shadows) {
            if maps.len() == MAX_SHADOW_MAPS {
                return Err(Error::InvalidParameter(format!("at most {MAX_SHADOW_MAPS} lights may cast shadows")));
            }
            let image = Image::new(
                device,
                &format!("shadow map {i}"),
                SHADOW_MAP_SIZE,
                SHADOW_MAP_SIZE,
                DEPTH_FORMAT,
                vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT | vk::ImageUsageFlags::SAMPLED,
            )?;
            maps.push(ShadowMap { light: i, image, world_to_light_clip: light_view_proj(light, scene) });
        }
        let push = vk::PushConstantRange { stage_flags: vk::ShaderStageFlags::VERTEX, offset: 0, size: 64 };
        let layout = PipelineLayout::new(device, "shadow layout", &[], Some(push))?;
        let pipeline = GraphicsPipeline::new_raster(device, "shadow", &layout, shaders::SHADOW_VERT, None, &[], DEPTH_FORMAT, 1)?;
        Ok(ShadowMaps { pipeline, layout, maps, device: device.clone() })
    }

    /// Records one depth pass per map (each timed as `shadow_map`), leaving the maps ready to
    /// be sampled.
    pub fn record(&self, cmd: &CommandBuffer, mesh: &MeshBuffers, stamps: &mut StampWriter) -> Result<()> {
        let d = self.device.raw();
        for ShadowMap { image, world_to_light_clip: view_proj, .. } in &self.maps {
            // the previous frame's shading may still sample it
            image.discard(cmd, ImageUse::ComputeSampledDepth, ImageUse::DepthTarget);
            let depth = vk::RenderingAttachmentInfo::default()
                .image_view(image.view())
                .image_layout(vk::ImageLayout::DEPTH_ATTACHMENT_OPTIMAL)
                .load_op(vk::AttachmentLoadOp::CLEAR)
                .store_op(vk::AttachmentStoreOp::STORE)
                .clear_value(vk::ClearValue { depth_stencil: vk::ClearDepthStencilValue { depth: 1.0, stencil: 0 } });
            cmd.begin_label("shadow_map");
            begin_rendering(&self.device, cmd, image.width, image.height, &[], Some(&depth));
            let push: [u8; 64] = bytemuck::cast(view_proj.to_cols_array());
            // SAFETY: recording inside the rendering scope; pipeline and layout outlive it.
            unsafe {
                d.cmd_bind_pipeline(cmd.raw(), vk::PipelineBindPoint::GRAPHICS, self.pipeline.raw);
                d.cmd_push_constants(cmd.raw(), self.layout.raw, vk::ShaderStageFlags::VERTEX, 0, &push);
            }
            mesh.draw(&self.device, cmd);
            // SAFETY: ends the scope begun above.
            unsafe { d.cmd_end_rendering(cmd.raw()) };
            cmd.end_label();
            image.transition(cmd, ImageUse::DepthTarget, ImageUse::ComputeSampledDepth);
            stamps.stamp(cmd, PassId::ShadowMap)?;
        }
        Ok(())
    }
}
