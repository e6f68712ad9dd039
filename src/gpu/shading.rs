//! The final shading (the paper's Fig. 4, last row): direct light from the scene's lights
//! (Lambert + Blinn-Phong), shadowed where a light has a shadow map, ambient light scaled by
//! the AO, tone mapping, sRGB.

use super::gbuffer::GbufferPass;
use super::shadow_maps::{ShadowMaps, MAX_SHADOW_MAPS};
use super::stamps::StampWriter;
use crate::ao::PassId;
use crate::error::{Error, Result};
use crate::scene::{Intrinsics, Light, LightKind, Scene};
use crate::shaders::{self, layout};
use crate::vk::{Binding, Buffer, CommandBuffer, ComputePipeline, DescriptorSet, DescriptorSetLayout, Device, Image, ImageUse, PipelineLayout, Sampler};
use ash::vk;
use glam::{Mat4, Vec3};
use std::sync::Arc;

/// build.rs's `SHADING_LIMITS`, which shading.comp's `Lights` block is sized by.
pub const MAX_LIGHTS: usize = layout::MAX_LIGHTS as usize;
const FINAL_FORMAT: vk::Format = vk::Format::R8G8B8A8_UNORM;
/// Depth bias of the shadow test, in the light's normalised depth.
const SHADOW_BIAS: f32 = 0.002;

/// The `Lights` uniform block of shading.comp (std140).
#[repr(C)]
#[derive(Clone, Copy)]
struct LightsBlock {
    ambient: [f32; 4],
    sky: [f32; 4],
    specular: [f32; 4],
    counts: [i32; 4],
    /// xyz: the world's up in view space; w: the sky gradient g.
    up: [f32; 4],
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
    /// `SHADING_*` bits (build.rs's modes): [`AmbientLookup::mode`].
    mode: i32,
}

/// How the shading's ambient term is looked up (shading.comp's header; the CPU twin is
/// `cpu::shading`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct AmbientLookup {
    /// The sky's gradient (else the constant ambient of the paper's Fig. 4).
    pub sky_gradient: bool,
    /// Looked up along the bent normal (else along the shading normal): needs the bent normal.
    pub along_bent: bool,
    /// The AO through the multi-bounce fit with the albedo.
    pub multibounce: bool,
}

impl AmbientLookup {
    /// The shading's push-constant bits.
    pub fn mode(self) -> i32 {
        let bit = |on: bool, bit: i32| if on { bit } else { 0 };
        bit(self.sky_gradient, layout::SHADING_SKY_GRADIENT) | bit(self.along_bent, layout::SHADING_ALONG_BENT) | bit(self.multibounce, layout::SHADING_MULTIBOUNCE)
    }
}

/// What the `Lights` block is computed from, in world space.
struct LightSources {
    ambient: [f32; 3],
    sky: [f32; 3],
    lights: Vec<Light>,
    /// (light index, world → light clip) of each shadow map, in the maps' order.
    shadow_maps: Vec<(usize, Mat4)>,
}

impl LightSources {
    /// The block for a camera with view matrix `view`: lights in view space, and each shadow
    /// map's view → light clip.
    fn block(&self, view: Mat4) -> LightsBlock {
        let inverse_view = view.inverse();
        let mut block = LightsBlock {
            ambient: [self.ambient[0], self.ambient[1], self.ambient[2], 0.0],
            sky: [self.sky[0], self.sky[1], self.sky[2], 0.0],
            specular: [0.04, 0.04, 0.04, 32.0],
            counts: [self.lights.len() as i32, 0, 0, 0],
            up: (view * glam::Vec4::new(0.0, 1.0, 0.0, 0.0)).truncate().normalize_or_zero().extend(crate::cpu::shading::SKY_GRADIENT).to_array(),
            lights: [LightEntry::default(); MAX_LIGHTS],
        };
        for (i, light) in self.lights.iter().enumerate() {
            let radiance = Vec3::from(light.color) * light.intensity;
            let map = self.shadow_maps.iter().position(|&(l, _)| l == i);
            let position_or_direction = match light.kind {
                LightKind::Directional { direction } => (view * Vec3::from(direction).normalize().extend(0.0)).truncate().extend(0.0),
                LightKind::Point { position } => view.transform_point3(Vec3::from(position)).extend(1.0),
            };
            let shadow_view_proj = map.map_or(Mat4::IDENTITY, |m| self.shadow_maps[m].1 * inverse_view);
            block.lights[i] = LightEntry {
                position_or_direction: position_or_direction.into(),
                radiance: [radiance.x, radiance.y, radiance.z, map.map_or(-1.0, |m| m as f32)],
                shadow_view_proj: shadow_view_proj.to_cols_array(),
            };
        }
        block
    }
}

pub struct ShadingPass {
    pipeline: ComputePipeline,
    layout: PipelineLayout,
    set: DescriptorSet,
    _set_layout: DescriptorSetLayout,
    _sampler: Option<Sampler>,
    /// The `Lights` block, host-visible: rewritten when the camera moves.
    lights: Buffer,
    /// What the block is computed from, kept so a new view can rewrite it.
    light_sources: LightSources,
    pub output: Image,
    push: ShadingPush,
    /// The workgroup the pipeline was built with.
    workgroup: [u32; 2],
    /// Built to scale the ambient light by an AO image (`SHADING_BINDING_AO`).
    reads_ao: bool,
    /// Built to read the bent normal (`SHADING_BINDING_BENT`).
    reads_bent: bool,
}

impl ShadingPass {
    /// The shading of `scene`'s view with `lights` (the scene's, or none for ambient only).
    pub fn new(
        device: &Arc<Device>,
        scene: &Scene,
        lights: &[Light],
        gbuffer: &GbufferPass,
        ao: Option<&Image>,
        bent: Option<&Image>,
        shadows: Option<&ShadowMaps>,
    ) -> Result<ShadingPass> {
        if bent.is_some() && ao.is_none() {
            return Err(Error::Other("the shading reads a bent normal only beside the AO".into()));
        }
        let (width, height) = (gbuffer.gbuffer.width, gbuffer.gbuffer.height);
        let albedo = gbuffer.albedo.as_ref().ok_or_else(|| Error::Other("the shading needs the G-buffer's albedo".into()))?;
        if lights.len() > MAX_LIGHTS {
            return Err(Error::InvalidParameter(format!("{} lights: at most {MAX_LIGHTS} are supported", lights.len())));
        }
        let output = Image::new(device, "final shading", width, height, FINAL_FORMAT, vk::ImageUsageFlags::STORAGE | vk::ImageUsageFlags::TRANSFER_SRC)?;

        let light_sources = LightSources {
            ambient: scene.ambient,
            sky: scene.sky,
            lights: lights.to_vec(),
            shadow_maps: shadows.map(|s| s.maps.iter().map(|m| (m.light, m.world_to_light_clip)).collect()).unwrap_or_default(),
        };
        let block = light_sources.block(scene.camera.view());
        let lights = Buffer::with_data(device, "lights", vk::BufferUsageFlags::UNIFORM_BUFFER, std::slice::from_ref(&block))?;

        let mut bindings = vec![
            (layout::SHADING_BINDING_GBUFFER, vk::DescriptorType::STORAGE_IMAGE, 1),
            (layout::SHADING_BINDING_ALBEDO, vk::DescriptorType::STORAGE_IMAGE, 1),
            (layout::SHADING_BINDING_FINAL, vk::DescriptorType::STORAGE_IMAGE, 1),
            (layout::SHADING_BINDING_LIGHTS, vk::DescriptorType::UNIFORM_BUFFER, 1),
        ];
        if ao.is_some() {
            bindings.push((layout::SHADING_BINDING_AO, vk::DescriptorType::STORAGE_IMAGE, 1));
        }
        if bent.is_some() {
            bindings.push((layout::SHADING_BINDING_BENT, vk::DescriptorType::STORAGE_IMAGE, 1));
        }
        let with_shadows = shadows.is_some_and(|s| !s.maps.is_empty());
        if with_shadows {
            bindings.push((layout::SHADING_BINDING_SHADOW_MAPS, vk::DescriptorType::COMBINED_IMAGE_SAMPLER, MAX_SHADOW_MAPS as u32));
        }
        let set_layout = DescriptorSetLayout::with_counts(device, "shading set layout", &bindings, vk::ShaderStageFlags::COMPUTE)?;
        let push_range = vk::PushConstantRange { stage_flags: vk::ShaderStageFlags::COMPUTE, offset: 0, size: std::mem::size_of::<ShadingPush>() as u32 };
        let layout = PipelineLayout::new(device, "shading layout", &[&set_layout], Some(push_range))?;
        let words = match (ao.is_some(), bent.is_some(), with_shadows) {
            (false, _, false) => shaders::SHADING_COMP,
            (true, false, false) => shaders::SHADING_COMP_AO,
            (false, _, true) => shaders::SHADING_COMP_SHADOWS,
            (true, false, true) => shaders::SHADING_COMP_AO_SHADOWS,
            (true, true, false) => shaders::SHADING_COMP_AO_BENT,
            (true, true, true) => shaders::SHADING_COMP_AO_BENT_SHADOWS,
        };
        let workgroup = super::workgroup_size(&device.info);
        let constants = [(layout::SPEC_WORKGROUP_X, workgroup[0] as i32), (layout::SPEC_WORKGROUP_Y, workgroup[1] as i32)];
        let pipeline = ComputePipeline::specialised(device, "shading", &layout, words, &constants)?;
        let set = DescriptorSet::new(device, "shading set", &set_layout)?;
        let sampler = if with_shadows { Some(Sampler::shadow(device, "shadow sampler")?) } else { None };
        let maps: Vec<&Image> = match shadows {
            // Unused slots repeat the first map, so every descriptor is valid.
            Some(s) if with_shadows => (0..MAX_SHADOW_MAPS).map(|i| &s.maps[i.min(s.maps.len() - 1)].image).collect(),
            _ => Vec::new(),
        };
        let mut writes = vec![
            (layout::SHADING_BINDING_GBUFFER, Binding::StorageImage(&gbuffer.gbuffer)),
            (layout::SHADING_BINDING_ALBEDO, Binding::StorageImage(albedo)),
            (layout::SHADING_BINDING_FINAL, Binding::StorageImage(&output)),
            (layout::SHADING_BINDING_LIGHTS, Binding::UniformBuffer(&lights)),
        ];
        if let Some(ao) = ao {
            writes.push((layout::SHADING_BINDING_AO, Binding::StorageImage(ao)));
        }
        if let Some(bent) = bent {
            writes.push((layout::SHADING_BINDING_BENT, Binding::StorageImage(bent)));
        }
        if let Some(sampler) = &sampler {
            writes.push((layout::SHADING_BINDING_SHADOW_MAPS, Binding::ShadowMaps(&maps, sampler)));
        }
        set.write(&writes);
        let intrinsics = scene.camera.intrinsics(width, height);
        let push = ShadingPush {
            size: [width as i32, height as i32],
            principal: intrinsics.principal,
            inv_focal: 1.0 / intrinsics.focal,
            shadow_bias: SHADOW_BIAS,
            ao_power: scene.settings.ao_power(),
            // with the bent normal, the sky's gradient along it: what the bent normal is for
            mode: AmbientLookup { sky_gradient: bent.is_some(), along_bent: bent.is_some(), multibounce: false }.mode(),
        };
        Ok(ShadingPass {
            pipeline,
            layout,
            set,
            _set_layout: set_layout,
            _sampler: sampler,
            lights,
            light_sources,
            output,
            push,
            workgroup,
            reads_ao: ao.is_some(),
            reads_bent: bent.is_some(),
        })
    }

    /// Moves the camera the pass shades for: rewrites the `Lights` block (lights in view
    /// space) and the push constants' intrinsics, nothing else. Call only while no submission
    /// of an earlier recording is pending.
    pub fn set_view(&mut self, view: Mat4, intrinsics: Intrinsics) -> Result<()> {
        self.push.principal = intrinsics.principal;
        self.push.inv_focal = 1.0 / intrinsics.focal;
        let block = self.light_sources.block(view);
        self.lights.write(std::slice::from_ref(&block))
    }

    /// The AO's strength: ambient × AO^power.
    pub fn set_ao_power(&mut self, power: f32) {
        self.push.ao_power = power;
    }

    /// Whether the AO goes through the multi-bounce fit with the albedo.
    pub fn set_multibounce(&mut self, on: bool) {
        self.push.mode = (self.push.mode & !layout::SHADING_MULTIBOUNCE) | if on { layout::SHADING_MULTIBOUNCE } else { 0 };
    }

    /// How the ambient term is looked up; the bent normal only where the pass was built with one.
    pub fn set_ambient(&mut self, lookup: AmbientLookup) -> Result<()> {
        if lookup.along_bent && !self.reads_bent {
            return Err(Error::InvalidParameter("the ambient light along the bent normal, in a frame without the bent effect".into()));
        }
        self.push.mode = lookup.mode();
        Ok(())
    }

    /// Points the ambient term at another AO image and bent normal (the frame's AO was
    /// re-planned, and its final images may be others). Call only while no submission of an
    /// earlier recording is pending: it rewrites the set.
    pub fn bind_ao(&self, ao: &Image, bent: Option<&Image>) -> Result<()> {
        if !self.reads_ao {
            return Err(Error::Other("the shading was built without AO: it has no AO image to rebind".into()));
        }
        self.set.write(&[(layout::SHADING_BINDING_AO, Binding::StorageImage(ao))]);
        match (self.reads_bent, bent) {
            (true, Some(bent)) => self.set.write(&[(layout::SHADING_BINDING_BENT, Binding::StorageImage(bent))]),
            (true, None) => return Err(Error::InvalidParameter("a plan without the bent normal, for a shading that reads one (the bent effect)".into())),
            (false, _) => {}
        }
        Ok(())
    }

    pub fn record(&self, cmd: &CommandBuffer, stamps: &mut StampWriter) -> Result<()> {
        // the previous frame's shading may still write it, or its readback still copy it
        self.output.discard(cmd, ImageUse::ComputeAndTransferRead, ImageUse::ComputeStorage);
        cmd.begin_label("shading");
        let groups = [self.output.width.div_ceil(self.workgroup[0]), self.output.height.div_ceil(self.workgroup[1])];
        cmd.dispatch_compute(self.pipeline.raw, &self.layout, &self.set, bytemuck::bytes_of(&self.push), groups[0], 0..groups[1]);
        cmd.end_label();
        stamps.stamp(cmd, PassId::Shading)
    }
}

