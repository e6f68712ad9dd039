//! A frame built from the effects a scene calls for: each pass declares what it reads and
//! writes, and only the passes that lead to a requested output are created, recorded, timed —
//! and only their images allocated.
//!
//! | effect | needs | passes it adds | writes |
//! |---|---|---|---|
//! | `ao` | – | the AO passes of the scene's variant | AO image (`ao.png`) |
//! | `blur` | `ao` | `ao_blur` | the blurred AO |
//! | `shading` | – | `shading` (and the G-buffer's albedo target) | `final.png` |
//! | `direct` | `shading` | (direct light inside `shading`) | – |
//! | `shadows` | `direct` | one `shadow_map` pass per light with `shadows = true` | shadow maps |
//!
//! The G-buffer pass runs whenever anything does. Ambient light in `shading` is scaled by the
//! AO when `ao` is requested, and unscaled otherwise.

use super::ao::AoPasses;
use super::gbuffer::{GbufferPass, MeshBuffers};
use crate::ao::plan::Plan;
use super::renderer::{check_resolution, read_image, FrameTimings};
use super::shading::{ShadingPass, ShadowMaps};
use super::{PassId, StampWriter, MAX_PASSES};
use crate::error::{Error, Result};
use crate::ao::GBuffer;
use crate::scene::{Effect, Scene};
use crate::ao::technique::AoParams;
use crate::vk::{Buffer, CommandBuffer, Device, TimestampPool};
use ash::vk;
use gpu_allocator::MemoryLocation;
use std::sync::Arc;

/// What a frame produced, read back.
pub struct FrameOutputs {
    pub gbuffer: GBuffer,
    /// The AO image (blurred where `blur` ran), when `ao` ran.
    pub ao: Option<Vec<f32>>,
    /// The final shading, RGBA8 sRGB, when `shading` ran.
    pub final_rgba: Option<Vec<u8>>,
}

pub struct EffectsFrame {
    cmd: CommandBuffer,
    timestamps: Option<TimestampPool>,
    shading: Option<ShadingPass>,
    shadows: Option<ShadowMaps>,
    ao: Option<(AoPasses, Plan, AoParams)>,
    gbuffer: GbufferPass,
    mesh: MeshBuffers,
    readback: Buffer,
    names: Vec<PassId>,
    device: Arc<Device>,
    scene_camera: crate::scene::Camera,
    pub effects: Vec<Effect>,
    pub width: u32,
    pub height: u32,
}

impl EffectsFrame {
    /// Builds the passes the effects lead to. `params` are the AO settings (its `blur` is
    /// replaced by whether `blur` is requested).
    pub fn new(device: &Arc<Device>, scene: &Scene, width: u32, height: u32, effects: &[Effect], params: &AoParams) -> Result<EffectsFrame> {
        if effects.is_empty() {
            return Err(Error::InvalidParameter("no effects: a frame needs at least one of ao, shading".into()));
        }
        if let Err((e, needed)) = Effect::check_set(effects) {
            return Err(Error::InvalidParameter(format!("effect {e:?} needs {needed:?}, which is not requested")));
        }
        check_resolution(device, width, height)?;
        let has = |e| effects.contains(&e);
        let mesh = MeshBuffers::new(device, scene)?;
        let gbuffer = GbufferPass::new(device, width, height, has(Effect::Shading))?;
        let ao = if has(Effect::Ao) {
            let params = AoParams { blur: has(Effect::Blur), ..*params };
            params.validate()?;
            let plan = Plan::new(&params, scene.camera.intrinsics(width, height), width, height);
            let mut passes = AoPasses::new(device, &gbuffer.gbuffer)?;
            passes.prepare(&plan, params.technique)?;
            Some((passes, plan, params))
        } else {
            None
        };
        let shadows = if has(Effect::Shadows) && scene.lights.iter().any(|l| l.shadows) { Some(ShadowMaps::new(device, scene)?) } else { None };
        let shading = if has(Effect::Shading) {
            // Without `direct`, the shading has no lights: ambient (× AO) alone.
            let lights: &[crate::scene::Light] = if has(Effect::Direct) { &scene.lights } else { &[] };
            let ao_image = ao.as_ref().map(|(passes, plan, _)| passes.output(plan)).transpose()?;
            Some(ShadingPass::new(device, scene, lights, &gbuffer, ao_image, shadows.as_ref())?)
        } else {
            None
        };
        let readback = Buffer::new(device, "readback", width as u64 * height as u64 * 16, vk::BufferUsageFlags::TRANSFER_DST, MemoryLocation::GpuToCpu)?;
        let timestamps = TimestampPool::new(device, "pass timestamps", MAX_PASSES + 1)?;
        let cmd = device.command_buffer("effects frame")?;
        Ok(EffectsFrame {
            cmd,
            timestamps,
            shading,
            shadows,
            ao,
            gbuffer,
            mesh,
            readback,
            names: Vec::new(),
            device: device.clone(),
            scene_camera: scene.camera,
            effects: effects.to_vec(),
            width,
            height,
        })
    }

    /// Changes the AO settings of a frame that runs AO (its effects, the blur among them, stay
    /// as they are): the next [`EffectsFrame::record`] records the new plan, with the pipelines
    /// and images already built kept, so one frame serves a series of variants (the figures).
    pub fn set_ao(&mut self, params: &AoParams) -> Result<()> {
        let has_blur = self.effects.contains(&Effect::Blur);
        let (passes, plan, current) = self.ao.as_mut().ok_or_else(|| Error::InvalidParameter("set_ao on a frame without the ao effect".into()))?;
        let params = AoParams { blur: has_blur, ..*params };
        params.validate()?;
        let next = Plan::new(&params, self.scene_camera.intrinsics(self.width, self.height), self.width, self.height);
        passes.prepare(&next, params.technique)?;
        (*plan, *current) = (next, params);
        self.names.clear();
        Ok(())
    }

    /// Records the frame: G-buffer, AO passes, shadow maps, shading — those that exist.
    pub fn record(&mut self) -> Result<Vec<PassId>> {
        let cmd = &self.cmd;
        cmd.begin()?;
        let mut stamps = StampWriter::begin(self.timestamps.as_ref(), cmd);
        self.gbuffer.record(&self.device, cmd, &self.mesh, &self.scene_camera);
        stamps.stamp(cmd, PassId::Gbuffer)?;
        if let Some((passes, plan, params)) = &mut self.ao {
            passes.record(cmd, plan, params.technique, &mut stamps)?;
        }
        if let Some(shadows) = &self.shadows {
            shadows.record(cmd, &self.mesh, &mut stamps)?;
        }
        if let Some(shading) = &self.shading {
            cmd.compute_to_compute();
            shading.record(cmd, &mut stamps)?;
        }
        cmd.end()?;
        self.names = stamps.passes;
        Ok(self.names.clone())
    }

    pub fn run(&self) -> Result<FrameTimings> {
        if self.names.is_empty() {
            return Err(Error::Other("EffectsFrame::run before record".into()));
        }
        FrameTimings::run(&self.device, &self.cmd, self.timestamps.as_ref(), &self.names)
    }

    /// Runs the frame as [`EffectsFrame::run`] does, but in several submissions: the G-buffer,
    /// then the AO passes split into bands of workgroup rows none of which runs much past
    /// `budget` ([`AoPasses::run_tiled`]), then the shadows and the shading. What a desktop
    /// GPU's watchdog asks (it resets a device whose submission runs for seconds); the images
    /// are the same. `progress` hears (pass, rows done, rows) after every band. Call
    /// [`EffectsFrame::record`] again before the next [`EffectsFrame::run`].
    pub fn run_tiled(&mut self, budget: std::time::Duration, progress: &mut dyn FnMut(PassId, u32, u32)) -> Result<FrameTimings> {
        self.names.clear();
        let EffectsFrame { cmd, timestamps, shading, shadows, ao, gbuffer, mesh, device, scene_camera, .. } = self;
        let stamps_pool = timestamps.as_ref();
        cmd.begin()?;
        let mut stamps = StampWriter::begin(stamps_pool, cmd);
        gbuffer.record(device, cmd, mesh, scene_camera);
        stamps.stamp(cmd, PassId::Gbuffer)?;
        cmd.end()?;
        let mut passes = FrameTimings::run(device, cmd, stamps_pool, &stamps.passes)?.passes;
        if let Some((ao_passes, plan, params)) = ao {
            passes.extend(ao_passes.run_tiled(cmd, stamps_pool, plan, params.technique, budget, progress)?);
        }
        if shadows.is_some() || shading.is_some() {
            cmd.begin()?;
            let mut stamps = StampWriter::begin(stamps_pool, cmd);
            if let Some(shadows) = shadows {
                shadows.record(cmd, mesh, &mut stamps)?;
            }
            if let Some(shading) = shading {
                cmd.compute_to_compute();
                shading.record(cmd, &mut stamps)?;
            }
            cmd.end()?;
            passes.extend(FrameTimings::run(device, cmd, stamps_pool, &stamps.passes)?.passes);
        }
        Ok(FrameTimings { passes })
    }

    /// Reads back what the last run frame produced.
    pub fn outputs(&self) -> Result<FrameOutputs> {
        let pixels = self.width as usize * self.height as usize;
        let gbuffer = self.gbuffer.read(&self.device, &self.readback, self.scene_camera.intrinsics(self.width, self.height))?;
        let ao = match &self.ao {
            Some((passes, plan, _)) => Some(read_image::<f32>(&self.device, passes.output(plan)?, &self.readback, pixels)?),
            None => None,
        };
        let final_rgba = match &self.shading {
            Some(s) => Some(read_image::<u8>(&self.device, &s.output, &self.readback, pixels * 4)?),
            None => None,
        };
        Ok(FrameOutputs { gbuffer, ao, final_rgba })
    }

    /// The AO parameters the frame runs with, when it runs AO.
    pub fn ao_params(&self) -> Option<AoParams> {
        self.ao.as_ref().map(|(_, _, p)| *p)
    }

    /// Device memory of the frame's images (what exists is what the effects asked for).
    pub fn image_memory_bytes(&self) -> u64 {
        let ao = self.ao.as_ref().map_or(0, |(p, plan, _)| p.plan_memory_bytes(plan));
        let shadows = self.shadows.as_ref().map_or(0, |s| s.maps.iter().map(|m| m.1.memory_bytes).sum());
        let shading = self.shading.as_ref().map_or(0, |s| s.output.memory_bytes);
        self.gbuffer.memory_bytes() + ao + shadows + shading
    }
}
