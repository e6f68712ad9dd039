//! `Frame`: one scene at one resolution on the GPU, built once from the effects it is asked
//! for, with its command buffer, timestamps and readback. A frame records its passes once and
//! can then be submitted any number of times; it re-records for another AO plan
//! ([`Frame::set_ao`]) with the pipelines and images it already built kept, so one frame
//! serves a whole series of variants (Table 1, the trade-off, the figures).
//!
//! Only the passes that lead to a requested output are created, recorded and timed, and only
//! their images allocated:
//!
//! | effect | needs | passes it adds | writes |
//! |---|---|---|---|
//! | `ao` | – | the AO passes of the plan | AO image (`ao.png`) |
//! | `blur` | `ao` | `ao_blur`, in plans that blur | the blurred AO |
//! | `shading` | – | `shading` (and the G-buffer's albedo target) | `final.png` |
//! | `direct` | `shading` | (direct light inside `shading`) | – |
//! | `shadows` | `direct` | one `shadow_map` pass per light with `shadows = true` | shadow maps |
//!
//! The G-buffer pass runs whenever anything does. Ambient light in `shading` is scaled by the
//! AO when `ao` is requested, and unscaled otherwise.

use super::ao_passes::{AoPasses, PreparedPlan};
use super::gbuffer::GbufferPass;
use super::mesh::MeshBuffers;
use super::shading::ShadingPass;
use super::shadow_maps::ShadowMaps;
use super::stamps::{FrameTimings, StampWriter, MAX_PASSES};
use crate::ao::plan::{PassImage, Plan};
use crate::ao::technique::AoParams;
use crate::ao::{GBuffer, PassId};
use crate::error::{Error, Result};
use crate::scene::{Camera, Effect, Intrinsics, Light, Scene};
use crate::vk::{Buffer, CommandBuffer, Device, Image, TimestampPool};
use ash::vk;
use gpu_allocator::MemoryLocation;
use std::cell::Cell;
use std::sync::Arc;
use std::time::Duration;

/// What a frame produced, read back.
pub struct FrameOutputs {
    pub gbuffer: GBuffer,
    /// The AO image (blurred where the plan blurs), when `ao` ran.
    pub ao: Option<Vec<f32>>,
    /// The final shading, RGBA8 sRGB, when `shading` ran.
    pub final_rgba: Option<Vec<u8>>,
    /// The bent normal (view space, unit, 0 on background), when `bent` ran.
    pub bent: Option<Vec<glam::Vec3>>,
}

pub struct Frame {
    cmd: CommandBuffer,
    timestamps: Option<TimestampPool>,
    readback: Buffer,
    mesh: MeshBuffers,
    gbuffer: GbufferPass,
    /// The AO passes, when the effects include `ao`.
    ao: Option<AoPasses>,
    /// The plan the AO passes record, once one is set.
    plan: Option<PreparedPlan>,
    shadows: Option<ShadowMaps>,
    shading: Option<ShadingPass>,
    /// The passes of the current recording, in order; empty until [`Frame::record`].
    recorded: Vec<PassId>,
    /// A frame of the current plan has run: its images hold what the reads return.
    ran: Cell<bool>,
    /// The camera (and intrinsics) the accumulated history was made through, once a frame of an
    /// accumulating plan has run; `None`: the next frame starts the history.
    history: Cell<Option<(Camera, Intrinsics)>>,
    effects: Vec<Effect>,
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

impl Frame {
    /// The frame of `effects`, its AO (when `ao` is among them) planned from `params` with the
    /// blur where `blur` is requested.
    pub fn new(device: &Arc<Device>, scene: &Scene, width: u32, height: u32, effects: &[Effect], params: &AoParams) -> Result<Frame> {
        if effects.is_empty() {
            return Err(Error::InvalidParameter("no effects: a frame needs at least one of ao, shading".into()));
        }
        if let Err((e, needed)) = Effect::check_set(effects) {
            return Err(Error::InvalidParameter(format!("effect {e:?} needs {needed:?}, which is not requested")));
        }
        let has = |e| effects.contains(&e);
        let mut frame = Frame::build(device, scene, width, height, effects)?;
        if has(Effect::Ao) {
            frame.set_ao(&AoParams { blur: has(Effect::Blur), bent_normals: has(Effect::Bent), ..*params })?;
        }
        if has(Effect::Shading) {
            // Without `direct`, the shading has no lights: ambient (× AO) alone.
            let lights: &[Light] = if has(Effect::Direct) { &scene.lights } else { &[] };
            let (ao_image, bent_image) = match (&frame.ao, &frame.plan) {
                (Some(passes), Some(prepared)) => (Some(passes.output(&prepared.plan)?), passes.bent(&prepared.plan).ok()),
                _ => (None, None),
            };
            let shading = ShadingPass::new(device, scene, lights, &frame.gbuffer, ao_image, bent_image, frame.shadows.as_ref())?;
            frame.shading = Some(shading);
        }
        Ok(frame)
    }

    /// The G-buffer and the AO passes alone, the blur available: what the experiments time
    /// and compare. No plan is set: record one with [`Frame::record_ao`] or
    /// [`Frame::record_plan`].
    pub fn ao_only(device: &Arc<Device>, scene: &Scene, width: u32, height: u32) -> Result<Frame> {
        Frame::build(device, scene, width, height, &[Effect::Ao, Effect::Blur])
    }

    /// Everything but the shading, which binds the AO image of the frame's first plan.
    fn build(device: &Arc<Device>, scene: &Scene, width: u32, height: u32, effects: &[Effect]) -> Result<Frame> {
        check_resolution(device, width, height)?;
        let has = |e| effects.contains(&e);
        let mesh = MeshBuffers::new(device, scene)?;
        let gbuffer = GbufferPass::new(device, width, height, has(Effect::Shading))?;
        let ao = if has(Effect::Ao) { Some(AoPasses::new(device, &gbuffer.gbuffer)?) } else { None };
        let shadows = if has(Effect::Shadows) && scene.lights.iter().any(|l| l.shadows) { Some(ShadowMaps::new(device, scene)?) } else { None };
        let readback = Buffer::new(device, "readback", width as u64 * height as u64 * 16, vk::BufferUsageFlags::TRANSFER_DST, MemoryLocation::GpuToCpu)?;
        Ok(Frame {
            cmd: device.command_buffer("frame")?,
            timestamps: TimestampPool::new(device, "pass timestamps", MAX_PASSES + 1)?,
            readback,
            mesh,
            gbuffer,
            ao,
            plan: None,
            shadows,
            shading: None,
            recorded: Vec::new(),
            ran: Cell::new(false),
            history: Cell::new(None),
            effects: effects.to_vec(),
            device: device.clone(),
            width,
            height,
            camera: scene.camera,
            intrinsics: scene.camera.intrinsics(width, height),
            triangle_count: scene.mesh.triangle_count(),
        })
    }

    /// Builds `kernel`'s pipelines from `words` instead of the built-in SPIR-V, from the next
    /// `set_ao` / `set_plan` on. A frame without AO passes
    /// refuses.
    pub fn replace_kernel_spirv(&mut self, kernel: crate::ao::plan::Kernel, words: Vec<u32>) -> Result<()> {
        let ao = self.ao.as_mut().ok_or_else(|| Error::InvalidParameter("this frame has no AO passes to replace a kernel of".into()))?;
        ao.replace_spirv(kernel, words);
        // The pipelines of the plan prepared (and recorded) before are gone: nothing may run
        // until the next plan is set.
        self.plan = None;
        self.recorded.clear();
        self.ran.set(false);
        Ok(())
    }

    /// Moves the camera: the next [`Frame::record`] draws from `camera`. Nothing is rebuilt:
    /// the G-buffer pass takes the camera as push constants at record time and the shading
    /// rewrites its lights' uniform block. A camera with another field of view changes the
    /// intrinsics the AO plan was made for, so the plan is made again from the same parameters
    /// (which keeps every pipeline and image). Call only while no submission is pending.
    pub fn set_camera(&mut self, camera: Camera) -> Result<()> {
        let finite = camera.eye.iter().chain(&camera.target).chain(&camera.up).all(|v| v.is_finite());
        if !finite || !(camera.fov_y_deg > 0.0 && camera.fov_y_deg < 180.0) || !(camera.near > 0.0 && camera.far > camera.near) {
            return Err(Error::InvalidParameter(format!("camera {camera:?}: eye, target and up must be finite, fov in (0°, 180°), 0 < near < far")));
        }
        let intrinsics = camera.intrinsics(self.width, self.height);
        self.recorded.clear();
        self.ran.set(false);
        self.camera = camera;
        if let Some(shading) = &mut self.shading {
            shading.set_view(camera.view(), intrinsics)?;
        }
        if intrinsics != self.intrinsics {
            self.intrinsics = intrinsics;
            if let Some(params) = self.ao_params() {
                // the history stays: it is reprojected through the camera it was made with
                let history = self.history.get();
                self.set_ao(&params)?;
                self.history.set(history);
            }
        }
        Ok(())
    }

    /// Selects frame `index` of the rotation sequence (`ao::temporal::frame_rotation`; 0 is
    /// the pattern of a single frame, and the index must be below
    /// [`FRAME_SEQUENCE_PERIOD`](crate::ao::temporal::FRAME_SEQUENCE_PERIOD)): rewrites the frame
    /// table, nothing else, so the recording stands and the next [`Frame::run`] uses it. Call
    /// only while no submission is pending.
    pub fn set_frame_index(&mut self, index: u32) -> Result<()> {
        crate::ao::temporal::check_frame_index(index)?;
        let (Some(ao), Some(prepared)) = (self.ao.as_mut(), self.plan.as_mut()) else {
            return Err(Error::InvalidParameter("a frame index for a frame with no AO plan".into()));
        };
        prepared.plan.params.frame_index = index;
        prepared.plan.frames = crate::ao::pattern::FrameTable::new(&prepared.plan.params);
        ao.write_frame_table(&prepared.plan.frames)
    }

    /// Turns accumulation over frames on (with these settings) or off: the AO is planned again
    /// from the current parameters with `temporal`, and the history starts afresh. The next
    /// [`Frame::record`] records it.
    pub fn set_accumulation(&mut self, temporal: Option<crate::ao::temporal::Temporal>) -> Result<()> {
        let params = self.ao_params().ok_or_else(|| Error::InvalidParameter("accumulation for a frame with no AO plan".into()))?;
        self.set_ao(&AoParams { temporal, ..params })
    }

    /// Sets the accumulation's history N (a running mean for N frames, then weight 1/N) and
    /// keeps the history: N is per-frame data (the reprojection block), so a live view can
    /// shorten it while the camera moves and lengthen it when it stands still. (The clamp and the
    /// blur order are in the recording: changing them is [`Frame::set_accumulation`], which
    /// starts a new history.)
    pub fn set_history_length(&mut self, frames: u32) -> Result<()> {
        let temporal = self.plan.as_mut().and_then(|p| p.plan.params.temporal.as_mut()).ok_or_else(|| Error::InvalidParameter("a history length for a frame that does not accumulate".into()))?;
        let changed = crate::ao::temporal::Temporal { history: frames, ..*temporal };
        changed.validate()?;
        *temporal = changed;
        Ok(())
    }

    /// Forgets the accumulated history: the next frame starts it again (after a cut, or when the
    /// scene changed under the camera).
    pub fn reset_history(&self) {
        self.history.set(None);
    }

    /// The accumulated AO and the frames the history holds at each pixel, (A, c), of the last
    /// run frame, row-major (c = 0 on background; below the frames run where a disocclusion
    /// restarted the pixel).
    pub fn read_history(&self) -> Result<Vec<[f32; 2]>> {
        let (ao, plan) = self.ran_ao()?;
        if !plan.accumulates() {
            return Err(Error::Other("read_history: the plan does not accumulate".into()));
        }
        ao.history(plan)?.read_back(&self.readback, self.pixels())
    }

    /// The accumulation's per-frame block for the next frame: from the history's camera to the
    /// current one (no history yet: the frame starts one). `None` when the plan does not
    /// accumulate.
    pub fn reprojection(&self) -> Option<crate::ao::temporal::ReprojectionBlock> {
        let plan = &self.plan.as_ref()?.plan;
        let temporal = plan.params.temporal?;
        let previous = self.history.get().map(|(camera, intrinsics)| (camera.view(), intrinsics));
        Some(crate::ao::temporal::ReprojectionBlock::new(self.camera.view(), previous, &temporal, plan.params.radius))
    }

    /// Plans the AO from `params` (its `blur` as given: a frame built without the `blur`
    /// effect takes only plans that do not blur). The next [`Frame::record`] records it.
    pub fn set_ao(&mut self, params: &AoParams) -> Result<()> {
        params.validate()?;
        self.set_plan(Plan::new(params, self.intrinsics, self.width, self.height))
    }

    /// Sets the plan the AO passes record as it is: one from [`Plan::new`], or its floor twin
    /// ([`Plan::floor_twin`]). Builds the plan's pipelines and allocates its images now; call
    /// only while no submission of an earlier recording is pending.
    pub fn set_plan(&mut self, plan: Plan) -> Result<()> {
        let passes = self.ao.as_mut().ok_or_else(|| Error::InvalidParameter("an AO plan for a frame built without the ao effect".into()))?;
        if plan.accumulates() && plan.params.ao_scale != crate::ao::technique::AoScale::Full {
            return Err(Error::InvalidParameter(format!("--ao-scale {}: accumulation over frames runs at full resolution only", plan.params.ao_scale)));
        }
        if plan.bent_output().is_some() && plan.params.ao_scale != crate::ao::technique::AoScale::Full {
            return Err(Error::InvalidParameter(format!("--ao-scale {}: the bent normal runs at full resolution only (it is not upsampled)", plan.params.ao_scale)));
        }
        if plan.images().contains(PassImage::Ao) && !self.effects.contains(&Effect::Blur) {
            return Err(Error::InvalidParameter("a plan that blurs, for a frame built without the blur effect".into()));
        }
        // Until the new plan is in place the frame has none: preparing overwrites the frame
        // table, so a failure half-way must not leave the old plan to record.
        self.plan = None;
        self.recorded.clear();
        self.ran.set(false);
        self.history.set(None);
        let prepared = passes.prepare(plan)?;
        if let Some(shading) = &self.shading {
            shading.bind_ao(passes.output(&prepared.plan)?, passes.bent(&prepared.plan).ok())?;
        }
        self.plan = Some(prepared);
        Ok(())
    }

    /// [`Frame::set_ao`], then [`Frame::record`].
    pub fn record_ao(&mut self, params: &AoParams) -> Result<Vec<PassId>> {
        self.set_ao(params)?;
        self.record()
    }

    /// [`Frame::set_plan`], then [`Frame::record`].
    pub fn record_plan(&mut self, plan: Plan) -> Result<Vec<PassId>> {
        self.set_plan(plan)?;
        self.record()
    }

    /// Records the frame, a timestamp after each pass: the G-buffer, the AO passes of the
    /// plan, the shadow maps, the shading — those that exist. Returns the passes, in order.
    pub fn record(&mut self) -> Result<Vec<PassId>> {
        self.check_plan()?;
        // a recording that fails half-way leaves nothing to run
        self.recorded.clear();
        self.cmd.begin()?;
        let mut stamps = StampWriter::begin(self.timestamps.as_ref(), &self.cmd);
        self.record_gbuffer(&mut stamps)?;
        if let (Some(passes), Some(prepared)) = (&self.ao, &self.plan) {
            passes.record(&self.cmd, prepared, &mut stamps)?;
        }
        self.record_lighting(&mut stamps)?;
        self.cmd.end()?;
        self.recorded = stamps.passes;
        Ok(self.recorded.clone())
    }

    /// A frame with AO records only once it has a plan.
    fn check_plan(&self) -> Result<()> {
        match (&self.ao, &self.plan) {
            (Some(_), None) => Err(Error::Other("a frame with AO recorded before any AO plan was set".into())),
            _ => Ok(()),
        }
    }

    /// The G-buffer pass, stamped.
    fn record_gbuffer(&self, stamps: &mut StampWriter) -> Result<()> {
        self.gbuffer.record(&self.device, &self.cmd, &self.mesh, &self.camera);
        stamps.stamp(&self.cmd, PassId::Gbuffer)
    }

    /// What follows the AO: the shadow maps and the shading, where they exist.
    fn record_lighting(&self, stamps: &mut StampWriter) -> Result<()> {
        if let Some(shadows) = &self.shadows {
            shadows.record(&self.cmd, &self.mesh, stamps)?;
        }
        if let Some(shading) = &self.shading {
            self.cmd.compute_to_compute();
            shading.record(&self.cmd, stamps)?;
        }
        Ok(())
    }

    /// Submits the recorded frame, waits, and reads its pass timings.
    pub fn run(&self) -> Result<FrameTimings> {
        if self.recorded.is_empty() {
            return Err(Error::Other("Frame::run before Frame::record".into()));
        }
        let block = self.reprojection();
        if let (Some(ao), Some(block)) = (&self.ao, &block) {
            ao.set_reprojection(block)?;
        }
        let timings = FrameTimings::run(&self.device, &self.cmd, self.timestamps.as_ref(), &self.recorded)?;
        self.ran.set(true);
        if block.is_some() {
            self.history.set(Some((self.camera, self.intrinsics)));
        }
        Ok(timings)
    }

    /// Runs the frame as [`Frame::run`] does, but in several submissions: the G-buffer, then
    /// the AO passes split into bands of workgroup rows none of which runs much past `budget`
    /// ([`AoPasses::run_tiled`]), then the shadows and the shading. What a desktop GPU's
    /// watchdog asks (it resets a device whose submission runs for seconds); the images are
    /// the same. `progress` hears (pass, rows done, rows) after every band. Call
    /// [`Frame::record`] again before the next [`Frame::run`].
    pub fn run_tiled(&mut self, budget: Duration, progress: &mut dyn FnMut(PassId, u32, u32)) -> Result<FrameTimings> {
        self.check_plan()?;
        self.recorded.clear();
        let mut passes = self.submit_stage(Frame::record_gbuffer)?.passes;
        if let (Some(ao), Some(prepared)) = (&self.ao, &self.plan) {
            passes.extend(ao.run_tiled(&self.cmd, self.timestamps.as_ref(), prepared, budget, progress)?);
        }
        if self.shadows.is_some() || self.shading.is_some() {
            passes.extend(self.submit_stage(Frame::record_lighting)?.passes);
        }
        self.ran.set(true);
        Ok(FrameTimings { passes })
    }

    /// Runs the G-buffer pass alone and waits: the scene's geometry, for what must be known
    /// before a plan is chosen (a radius from the median depth, the references' G-buffer).
    /// Call [`Frame::record`] again before the next [`Frame::run`].
    pub fn run_gbuffer(&mut self) -> Result<FrameTimings> {
        self.recorded.clear();
        self.submit_stage(Frame::record_gbuffer)
    }

    /// Records `stage` alone into the command buffer, submits it, waits, and reads its timings.
    fn submit_stage(&self, stage: fn(&Frame, &mut StampWriter) -> Result<()>) -> Result<FrameTimings> {
        self.cmd.begin()?;
        let mut stamps = StampWriter::begin(self.timestamps.as_ref(), &self.cmd);
        stage(self, &mut stamps)?;
        self.cmd.end()?;
        FrameTimings::run(&self.device, &self.cmd, self.timestamps.as_ref(), &stamps.passes)
    }

    fn pixels(&self) -> usize {
        self.width as usize * self.height as usize
    }

    /// The G-buffer of the last run frame.
    pub fn read_gbuffer(&self) -> Result<GBuffer> {
        self.gbuffer.read(&self.readback, self.intrinsics)
    }

    /// The G-buffer the AO of the last run frame ran on: the frame's, or at `--ao-scale 1/2` the
    /// half-size one the downsample wrote (with the half-size intrinsics).
    pub fn read_ao_gbuffer(&self) -> Result<GBuffer> {
        let (ao, plan) = self.ran_ao()?;
        if plan.params.ao_scale == crate::ao::technique::AoScale::Full {
            return self.read_gbuffer();
        }
        let (width, height) = plan.ao_size();
        let raw: Vec<f32> = ao.half_gbuffer(plan)?.read_back(&self.readback, width as usize * height as usize * 4)?;
        let intrinsics = Intrinsics { focal: self.intrinsics.focal * 0.5, principal: self.intrinsics.principal.map(|c| c * 0.5) };
        Ok(GBuffer { width, height, intrinsics, texels: raw.chunks_exact(4).map(|c| [c[0], c[1], c[2], c[3]]).collect() })
    }

    /// The AO passes and the plan of the last run frame.
    fn ran_ao(&self) -> Result<(&AoPasses, &Plan)> {
        match (&self.ao, &self.plan) {
            (Some(ao), Some(prepared)) if self.ran.get() => Ok((ao, &prepared.plan)),
            (Some(_), Some(_)) => Err(Error::Other("the AO read back before a frame of its plan ran".into())),
            _ => Err(Error::Other("no AO plan was set".into())),
        }
    }

    /// The final AO image of the last run frame (blurred where the plan blurs), row-major.
    pub fn read_ao(&self) -> Result<Vec<f32>> {
        let (ao, plan) = self.ran_ao()?;
        ao.output(plan)?.read_back(&self.readback, self.pixels())
    }

    /// The unblurred AO of the last run frame, at the AO's size ([`Plan::ao_size`]: half the
    /// frame's, rounded up, at `--ao-scale 1/2`).
    pub fn read_ao_raw(&self) -> Result<Vec<f32>> {
        let (ao, plan) = self.ran_ao()?;
        let (w, h) = plan.ao_size();
        ao.raw(plan)?.read_back(&self.readback, w as usize * h as usize)
    }

    /// The bent normal of the last run frame (blurred where the plan blurs), view space, unit
    /// (0 on background), row-major: the plan must compute one (`AoParams::bent_normals`).
    pub fn read_bent(&self) -> Result<Vec<glam::Vec3>> {
        let (ao, plan) = self.ran_ao()?;
        let halves: Vec<half::f16> = ao.bent(plan)?.read_back(&self.readback, self.pixels() * 4)?;
        Ok(halves.chunks_exact(4).map(|c| glam::Vec3::new(c[0].to_f32(), c[1].to_f32(), c[2].to_f32())).collect())
    }

    /// The final shading of the last run frame, RGBA8 sRGB, row-major.
    pub fn read_final(&self) -> Result<Vec<u8>> {
        let shading = self.shading.as_ref().ok_or_else(|| Error::Other("no final shading: the frame was built without the shading effect".into()))?;
        shading.output.read_back(&self.readback, self.pixels() * 4)
    }

    /// Reads back everything the last run frame produced.
    pub fn outputs(&self) -> Result<FrameOutputs> {
        let gbuffer = self.read_gbuffer()?;
        let ao = if self.ao.is_some() { Some(self.read_ao()?) } else { None };
        let final_rgba = if self.shading.is_some() { Some(self.read_final()?) } else { None };
        let bent_planned = self.plan.as_ref().is_some_and(|p| p.plan.bent_output().is_some());
        let bent = if bent_planned { Some(self.read_bent()?) } else { None };
        Ok(FrameOutputs { gbuffer, ao, final_rgba, bent })
    }

    /// The final shading's image (RGBA8, sRGB-encoded), when the frame shades: for a pass
    /// that reads it after a run (the viewer's picture), in GENERAL.
    pub fn final_image(&self) -> Option<&Image> {
        self.shading.as_ref().map(|s| &s.output)
    }

    /// The current plan's AO image (blurred where the plan blurs), when the frame runs AO.
    pub fn ao_image(&self) -> Option<&Image> {
        match (&self.ao, &self.plan) {
            (Some(ao), Some(prepared)) => ao.output(&prepared.plan).ok(),
            _ => None,
        }
    }

    /// Whether the shading passes the AO through the multi-bounce fit with the albedo
    /// (`--multibounce`), from the next recording on.
    pub fn set_multibounce(&mut self, on: bool) {
        if let Some(shading) = &mut self.shading {
            shading.set_multibounce(on);
            self.recorded.clear();
        }
    }

    /// How the shading looks its ambient light up, from the next recording on (the bent normal
    /// only in a frame with the `bent` effect).
    pub fn set_ambient(&mut self, lookup: super::shading::AmbientLookup) -> Result<()> {
        let shading = self.shading.as_mut().ok_or_else(|| Error::InvalidParameter("an ambient lookup for a frame without the shading effect".into()))?;
        shading.set_ambient(lookup)?;
        self.recorded.clear();
        Ok(())
    }

    /// The G-buffer's albedo of the last run frame (RGBA8, linear), row-major: a frame with the
    /// shading effect.
    pub fn read_albedo(&self) -> Result<Vec<[u8; 4]>> {
        let albedo = self.gbuffer.albedo.as_ref().ok_or_else(|| Error::Other("no albedo: the frame was built without the shading effect".into()))?;
        albedo.read_back(&self.readback, self.pixels())
    }

    /// The current plan's bent normal image (blurred where the plan blurs), when it computes one.
    pub fn bent_image(&self) -> Option<&Image> {
        match (&self.ao, &self.plan) {
            (Some(ao), Some(prepared)) => ao.bent(&prepared.plan).ok(),
            _ => None,
        }
    }

    /// The strength of the AO in the shading (ambient × AO^power), from the next recording on.
    pub fn set_ao_power(&mut self, power: f32) -> Result<()> {
        if !(power.is_finite() && power > 0.0) {
            return Err(Error::InvalidParameter(format!("AO power {power}: must be a positive number")));
        }
        if let Some(shading) = &mut self.shading {
            shading.set_ao_power(power);
            self.recorded.clear();
        }
        Ok(())
    }

    /// The AO parameters of the current plan, when the frame runs AO.
    pub fn ao_params(&self) -> Option<AoParams> {
        self.plan.as_ref().map(|p| p.plan.params)
    }

    /// Device memory of the accumulation's images (its output, the history twice and the
    /// previous G-buffer) and block, included in [`Frame::ao_memory_bytes`]; 0 for a plan that
    /// does not accumulate.
    pub fn temporal_memory_bytes(&self, plan: &Plan) -> Result<u64> {
        let ao = self.ao.as_ref().ok_or_else(|| Error::Other("temporal_memory_bytes of a frame without the ao effect".into()))?;
        Ok(ao.temporal_memory_bytes(plan))
    }

    /// Device memory the AO passes of `plan` use (their images and the frame table), once it
    /// has been set.
    pub fn ao_memory_bytes(&self, plan: &Plan) -> Result<u64> {
        let ao = self.ao.as_ref().ok_or_else(|| Error::Other("ao_memory_bytes of a frame without the ao effect".into()))?;
        Ok(ao.plan_memory_bytes(plan))
    }

    /// Device memory of the images the current recording uses: the G-buffer's, the plan's,
    /// the shadow maps' and the shading's (what exists is what the effects asked for).
    pub fn image_memory_bytes(&self) -> u64 {
        let ao = match (&self.ao, &self.plan) {
            (Some(passes), Some(prepared)) => passes.plan_memory_bytes(&prepared.plan),
            _ => 0,
        };
        let shadows = self.shadows.as_ref().map_or(0, |s| s.maps.iter().map(|m| m.image.memory_bytes).sum());
        let shading = self.shading.as_ref().map_or(0, |s| s.output.memory_bytes);
        self.gbuffer.memory_bytes() + ao + shadows + shading
    }
}
