//! Shadow maps and the final shading (the paper's Fig. 4, last row): direct light from the
//! scene's lights (Lambert + Blinn-Phong), shadow maps for the lights that ask for them,
//! ambient light scaled by the AO, tone mapping, sRGB.

use super::gbuffer::{begin_rendering, GbufferPass, MeshBuffers, DEPTH_FORMAT};
use super::{PassId, StampWriter};
use crate::error::{Error, Result};
use crate::scene::{Camera, Light, LightKind, Scene};
use crate::shaders;
use crate::vk::{Binding, Buffer, CommandBuffer, ComputePipeline, DescriptorSet, DescriptorSetLayout, Device, GraphicsPipeline, Image, ImageUse, PipelineLayout, Sampler};
use ash::vk;
use glam::{Mat4, Vec3, Vec4};
use std::sync::Arc;

pub const MAX_LIGHTS: usize = 8;
pub const MAX_SHADOW_MAPS: usize = 4;
pub const SHADOW_MAP_SIZE: u32 = 2048;
const FINAL_FORMAT: vk::Format = vk::Format::R8G8B8A8_UNORM;
/// Depth bias of the shadow test, in the light's normalised depth.
const SHADOW_BIAS: f32 = 0.002;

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

/// One depth map per light with shadows, rendered from the light.
pub struct ShadowMaps {
    pipeline: GraphicsPipeline,
    layout: PipelineLayout,
    /// (index of the light in the scene, its map, its world → clip matrix)
    pub maps: Vec<(usize, Image, Mat4)>,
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
            maps.push((i, image, light_view_proj(light, scene)));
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
        for (_, image, view_proj) in &self.maps {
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
            let push: Vec<u8> = view_proj.to_cols_array().iter().flat_map(|f| f.to_ne_bytes()).collect();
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

/// The `Lights` uniform block of shading.comp (std140).
#[repr(C)]
#[derive(Clone, Copy)]
struct LightsBlock {
    ambient: [f32; 4],
    sky: [f32; 4],
    specular: [f32; 4],
    counts: [i32; 4],
    lights: [LightEntry; MAX_LIGHTS],
}

#[repr(C)]
#[derive(Clone, Copy, Default)]
struct LightEntry {
    position_or_direction: [f32; 4],
    radiance: [f32; 4],
    shadow_view_proj: [f32; 16],
}

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct ShadingPush {
    size: [i32; 2],
    principal: [f32; 2],
    inv_focal: f32,
    shadow_bias: f32,
    ao_power: f32,
}

pub struct ShadingPass {
    pipeline: ComputePipeline,
    layout: PipelineLayout,
    set: DescriptorSet,
    _set_layout: DescriptorSetLayout,
    _sampler: Option<Sampler>,
    _lights: Buffer,
    pub output: Image,
    push: ShadingPush,
    /// The workgroup the pipeline was built with.
    workgroup: [u32; 2],
    device: Arc<Device>,
}

impl ShadingPass {
    /// The shading of `scene`'s view with `lights` (the scene's, or none for ambient only).
    pub fn new(
        device: &Arc<Device>,
        scene: &Scene,
        lights: &[Light],
        gbuffer: &GbufferPass,
        ao: Option<&Image>,
        shadows: Option<&ShadowMaps>,
    ) -> Result<ShadingPass> {
        let (width, height) = (gbuffer.gbuffer.width, gbuffer.gbuffer.height);
        let albedo = gbuffer.albedo.as_ref().ok_or_else(|| Error::Other("the shading needs the G-buffer's albedo".into()))?;
        if lights.len() > MAX_LIGHTS {
            return Err(Error::InvalidParameter(format!("{} lights: at most {MAX_LIGHTS} are supported", lights.len())));
        }
        let output = Image::new(device, "final shading", width, height, FINAL_FORMAT, vk::ImageUsageFlags::STORAGE | vk::ImageUsageFlags::TRANSFER_SRC)?;

        // Lights, in view space.
        let view = scene.camera.view();
        let inverse_view = view.inverse();
        let mut block = LightsBlock {
            ambient: [scene.ambient[0], scene.ambient[1], scene.ambient[2], 0.0],
            sky: [scene.sky[0], scene.sky[1], scene.sky[2], 0.0],
            specular: [0.04, 0.04, 0.04, 32.0],
            counts: [lights.len() as i32, 0, 0, 0],
            lights: [LightEntry::default(); MAX_LIGHTS],
        };
        for (i, light) in lights.iter().enumerate() {
            let radiance = Vec3::from(light.color) * light.intensity;
            let map = shadows.and_then(|s| s.maps.iter().position(|(li, _, _)| *li == i));
            let position_or_direction = match light.kind {
                LightKind::Directional { direction } => (view * Vec3::from(direction).normalize().extend(0.0)).truncate().extend(0.0),
                LightKind::Point { position } => view.transform_point3(Vec3::from(position)).extend(1.0),
            };
            let shadow_view_proj = match map {
                Some(m) => shadows.map(|s| s.maps[m].2 * inverse_view).unwrap_or(Mat4::IDENTITY),
                None => Mat4::IDENTITY,
            };
            block.lights[i] = LightEntry {
                position_or_direction: position_or_direction.into(),
                radiance: [radiance.x, radiance.y, radiance.z, map.map_or(-1.0, |m| m as f32)],
                shadow_view_proj: shadow_view_proj.to_cols_array(),
            };
        }
        let lights = Buffer::with_data(device, "lights", vk::BufferUsageFlags::UNIFORM_BUFFER, std::slice::from_ref(&block))?;

        let mut bindings = vec![
            (0, vk::DescriptorType::STORAGE_IMAGE, 1),
            (1, vk::DescriptorType::STORAGE_IMAGE, 1),
            (2, vk::DescriptorType::STORAGE_IMAGE, 1),
            (3, vk::DescriptorType::UNIFORM_BUFFER, 1),
        ];
        if ao.is_some() {
            bindings.push((4, vk::DescriptorType::STORAGE_IMAGE, 1));
        }
        let with_shadows = shadows.is_some_and(|s| !s.maps.is_empty());
        if with_shadows {
            bindings.push((5, vk::DescriptorType::COMBINED_IMAGE_SAMPLER, MAX_SHADOW_MAPS as u32));
        }
        let set_layout = DescriptorSetLayout::with_counts(device, "shading set layout", &bindings, vk::ShaderStageFlags::COMPUTE)?;
        let push_range = vk::PushConstantRange { stage_flags: vk::ShaderStageFlags::COMPUTE, offset: 0, size: std::mem::size_of::<ShadingPush>() as u32 };
        let layout = PipelineLayout::new(device, "shading layout", &[&set_layout], Some(push_range))?;
        let words = match (ao.is_some(), with_shadows) {
            (false, false) => shaders::SHADING_COMP,
            (true, false) => shaders::SHADING_COMP_AO,
            (false, true) => shaders::SHADING_COMP_SHADOWS,
            (true, true) => shaders::SHADING_COMP_AO_SHADOWS,
        };
        let workgroup = super::workgroup_size(&device.info);
        let constants = [(shaders::layout::SPEC_WORKGROUP_X, workgroup[0] as i32), (shaders::layout::SPEC_WORKGROUP_Y, workgroup[1] as i32)];
        let pipeline = ComputePipeline::specialised(device, "shading", &layout, words, &constants)?;
        let set = DescriptorSet::new(device, "shading set", &set_layout)?;
        let sampler = if with_shadows { Some(Sampler::shadow(device, "shadow sampler")?) } else { None };
        let maps: Vec<&Image> = match shadows {
            // Unused slots repeat the first map, so every descriptor is valid.
            Some(s) if with_shadows => (0..MAX_SHADOW_MAPS).map(|i| &s.maps[i.min(s.maps.len() - 1)].1).collect(),
            _ => Vec::new(),
        };
        let mut writes = vec![
            (0, Binding::StorageImage(&gbuffer.gbuffer)),
            (1, Binding::StorageImage(albedo)),
            (2, Binding::StorageImage(&output)),
            (3, Binding::UniformBuffer(&lights)),
        ];
        if let Some(ao) = ao {
            writes.push((4, Binding::StorageImage(ao)));
        }
        if let Some(sampler) = &sampler {
            writes.push((5, Binding::ShadowMaps(&maps, sampler)));
        }
        set.write(&writes);
        let intrinsics = scene.camera.intrinsics(width, height);
        let push = ShadingPush {
            size: [width as i32, height as i32],
            principal: intrinsics.principal,
            inv_focal: 1.0 / intrinsics.focal,
            shadow_bias: SHADOW_BIAS,
            ao_power: scene.settings.ao_power(),
        };
        Ok(ShadingPass { pipeline, layout, set, _set_layout: set_layout, _sampler: sampler, _lights: lights, output, push, workgroup, device: device.clone() })
    }

    pub fn record(&self, cmd: &CommandBuffer, stamps: &mut StampWriter) -> Result<()> {
        let d = self.device.raw();
        // the previous frame's readback may still copy it
        self.output.discard(cmd, ImageUse::TransferSrc, ImageUse::ComputeStorage);
        cmd.begin_label("shading");
        let push = bytemuck::bytes_of(&self.push);
        // SAFETY: recording; everything bound is owned by self or by the frame that owns self.
        unsafe {
            d.cmd_bind_pipeline(cmd.raw(), vk::PipelineBindPoint::COMPUTE, self.pipeline.raw);
            d.cmd_bind_descriptor_sets(cmd.raw(), vk::PipelineBindPoint::COMPUTE, self.layout.raw, 0, &[self.set.raw], &[]);
            d.cmd_push_constants(cmd.raw(), self.layout.raw, vk::ShaderStageFlags::COMPUTE, 0, push);
            d.cmd_dispatch(cmd.raw(), self.output.width.div_ceil(self.workgroup[0]), self.output.height.div_ceil(self.workgroup[1]), 1);
        }
        cmd.end_label();
        stamps.stamp(cmd, PassId::Shading)
    }
}

