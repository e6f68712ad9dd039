//! `Renderer`: the G-buffer and the AO passes of one scene at one resolution, built once; a
//! variant is recorded into a command buffer once and can then be submitted any number of
//! times. Each AO image is allocated at the first recording of a plan that uses it.

use super::ao::AoPasses;
use super::gbuffer::{GbufferPass, MeshBuffers};
use crate::ao::plan::Plan;
use super::{PassId, StampWriter};
use crate::error::{Error, Result};
use crate::ao::GBuffer;
use crate::scene::{Camera, Intrinsics, Scene};
use crate::ao::technique::{AoParams, Technique};
use crate::vk::{Buffer, CommandBuffer, Device, Image, ImageUse, TimestampPool};
use ash::vk;
use gpu_allocator::MemoryLocation;
use serde::Serialize;
use std::sync::Arc;

/// Upper bound on the timed passes of one frame; sizes the timestamp pool.
pub const MAX_PASSES: u32 = 16;

#[derive(Clone, Debug, Serialize)]
pub struct PassTiming {
    #[serde(rename = "name")]
    pub pass: PassId,
    /// GPU time from timestamps; `None` where the device has none.
    pub gpu_ms: Option<f64>,
}

#[derive(Clone, Debug, Serialize)]
pub struct FrameTimings {
    pub passes: Vec<PassTiming>,
}

impl FrameTimings {
    /// Sum of the passes that satisfy `keep`.
    pub fn sum_ms(&self, keep: impl Fn(PassId) -> bool) -> Option<f64> {
        self.passes.iter().filter(|p| keep(p.pass)).map(|p| p.gpu_ms).sum()
    }

    /// Submits `cmd`, waits, and reads the timestamps of the passes `names`.
    pub fn run(device: &Device, cmd: &CommandBuffer, stamps: Option<&TimestampPool>, names: &[PassId]) -> Result<FrameTimings> {
        device.submit_and_wait(cmd)?;
        let passes = match stamps {
            Some(t) => {
                let ns = t.read_ns(names.len() as u32 + 1)?;
                names.iter().zip(t.intervals_ms(&ns)).map(|(&pass, ms)| PassTiming { pass, gpu_ms: Some(ms) }).collect()
            }
            None => names.iter().map(|&pass| PassTiming { pass, gpu_ms: None }).collect(),
        };
        Ok(FrameTimings { passes })
    }
}

struct Recorded {
    pass_names: Vec<PassId>,
    plan: Plan,
}

pub struct Renderer {
    cmd: CommandBuffer,
    recorded: Option<Recorded>,
    timestamps: Option<TimestampPool>,
    ao: Option<AoPasses>,
    gbuffer: GbufferPass,
    mesh: MeshBuffers,
    readback: Buffer,
    device: Arc<Device>,
    pub width: u32,
    pub height: u32,
    pub camera: Camera,
    pub intrinsics: Intrinsics,
    pub triangle_count: usize,
}

/// Checks a resolution against the device's limits.
pub fn check_resolution(device: &Device, width: u32, height: u32) -> Result<()> {
    let limit = device.info.max_image_dimension_2d;
    if width == 0 || height == 0 {
        return Err(Error::InvalidParameter(format!("resolution {width}×{height}: width and height must be at least 1")));
    }
    if width > limit || height > limit {
        return Err(Error::InvalidParameter(format!(
            "resolution {width}×{height}: exceeds the device limit maxImageDimension2D = {limit} of {:?}",
            device.info.name
        )));
    }
    // The readback buffer holds the G-buffer: 16 bytes a pixel.
    if (width as u64) * (height as u64) * 16 > (1u64 << 32) {
        return Err(Error::InvalidParameter(format!("resolution {width}×{height}: over 4 GiB of G-buffer")));
    }
    Ok(())
}

/// Copies a whole image (in GENERAL layout) into `readback` and returns its first `count`
/// values of `T`, after the GPU's writes.
pub fn read_image<T: Copy + Default>(device: &Arc<Device>, image: &Image, readback: &Buffer, count: usize) -> Result<Vec<T>> {
    let cmd = device.command_buffer("readback")?;
    cmd.begin()?;
    image.transition(&cmd, ImageUse::Written, ImageUse::TransferSrc);
    image.copy_to_buffer(&cmd, ImageUse::TransferSrc.layout(), readback);
    image.transition(&cmd, ImageUse::TransferSrc, ImageUse::ComputeRead);
    cmd.memory_barrier(vk::PipelineStageFlags::TRANSFER, vk::AccessFlags::TRANSFER_WRITE, vk::PipelineStageFlags::HOST, vk::AccessFlags::HOST_READ);
    cmd.end()?;
    device.submit_and_wait(&cmd)?;
    readback.read::<T>(count)
}

/// The AO passes, created (and their images allocated) the first time a plan needs them.
fn ensure_ao<'a>(slot: &'a mut Option<AoPasses>, device: &Arc<Device>, gbuffer: &GbufferPass) -> Result<&'a mut AoPasses> {
    let passes = match slot.take() {
        Some(passes) => passes,
        None => AoPasses::new(device, &gbuffer.gbuffer)?,
    };
    Ok(slot.insert(passes))
}

impl Renderer {
    pub fn new(device: &Arc<Device>, scene: &Scene, width: u32, height: u32) -> Result<Renderer> {
        check_resolution(device, width, height)?;
        let mesh = MeshBuffers::new(device, scene)?;
        let gbuffer = GbufferPass::new(device, width, height, false)?;
        let readback = Buffer::new(device, "readback", width as u64 * height as u64 * 16, vk::BufferUsageFlags::TRANSFER_DST, MemoryLocation::GpuToCpu)?;
        let timestamps = TimestampPool::new(device, "pass timestamps", MAX_PASSES + 1)?;
        let cmd = device.command_buffer("frame")?;
        Ok(Renderer {
            cmd,
            recorded: None,
            timestamps,
            ao: None,
            gbuffer,
            mesh,
            readback,
            device: device.clone(),
            width,
            height,
            camera: scene.camera,
            intrinsics: scene.camera.intrinsics(width, height),
            triangle_count: scene.mesh.triangle_count(),
        })
    }

    /// Records a whole frame (G-buffer, then the variant's AO passes) with a timestamp after
    /// each pass. Returns the passes, in order.
    pub fn record(&mut self, params: &AoParams) -> Result<Vec<PassId>> {
        params.validate()?;
        let plan = Plan::new(params, self.intrinsics, self.width, self.height);
        self.record_plan(plan, params.technique)
    }

    /// Records a frame of a plan as it is: one from [`Plan::new`], or its floor twin
    /// ([`Plan::floor_twin`]).
    pub fn record_plan(&mut self, plan: Plan, technique: Technique) -> Result<Vec<PassId>> {
        let Renderer { cmd, timestamps, ao, gbuffer, mesh, device, camera, .. } = self;
        let ao = ensure_ao(ao, device, gbuffer)?;
        cmd.begin()?;
        let mut stamps = StampWriter::begin(timestamps.as_ref(), cmd);
        gbuffer.record(device, cmd, mesh, camera);
        stamps.stamp(cmd, PassId::Gbuffer)?;
        ao.record(cmd, &plan, technique, &mut stamps)?;
        cmd.end()?;
        let names = stamps.passes;
        self.recorded = Some(Recorded { pass_names: names.clone(), plan });
        Ok(names)
    }

    /// Submits the recorded frame, waits, and reads its pass timings.
    pub fn run(&self) -> Result<FrameTimings> {
        let recorded = self.recorded.as_ref().ok_or_else(|| Error::Other("Renderer::run before record".into()))?;
        FrameTimings::run(&self.device, &self.cmd, self.timestamps.as_ref(), &recorded.pass_names)
    }

    fn pixels(&self) -> usize {
        self.width as usize * self.height as usize
    }

    /// The G-buffer of the last run frame.
    pub fn read_gbuffer(&self) -> Result<GBuffer> {
        self.gbuffer.read(&self.device, &self.readback, self.intrinsics)
    }

    fn recorded_ao(&self) -> Result<(&AoPasses, &Plan)> {
        match (&self.ao, &self.recorded) {
            (Some(ao), Some(r)) => Ok((ao, &r.plan)),
            _ => Err(Error::Other("no AO frame was recorded".into())),
        }
    }

    /// The final AO image of the last run frame (blurred where the blur ran), row-major.
    pub fn read_ao(&self) -> Result<Vec<f32>> {
        let (ao, plan) = self.recorded_ao()?;
        read_image(&self.device, ao.output(plan)?, &self.readback, self.pixels())
    }

    /// The unblurred AO of the last run frame.
    pub fn read_ao_raw(&self) -> Result<Vec<f32>> {
        let (ao, _) = self.recorded_ao()?;
        read_image(&self.device, ao.raw()?, &self.readback, self.pixels())
    }

    /// Device memory the AO passes of `params` use (their images and the frame table), once a
    /// frame of `params` has been recorded.
    pub fn ao_memory_bytes(&self, params: &AoParams) -> Result<u64> {
        let plan = Plan::new(params, self.intrinsics, self.width, self.height);
        let ao = self.ao.as_ref().ok_or_else(|| Error::Other("ao_memory_bytes before any AO frame was recorded".into()))?;
        Ok(ao.plan_memory_bytes(&plan))
    }
}
