//! `Renderer`: everything one scene at one resolution needs on the GPU, built once; a variant
//! is recorded into a command buffer once and can then be submitted any number of times.

use super::plan::{Kernel, Plan};
use crate::error::{Error, Result};
use crate::reference::GBuffer;
use crate::scene::{Camera, Intrinsics, Scene};
use crate::shaders;
use crate::technique::{AoParams, Technique};
use crate::vk::{
    Binding, Buffer, CommandBuffer, ComputePipeline, DescriptorSet, DescriptorSetLayout, Device, GraphicsPipeline, Image, PipelineLayout,
    TimestampPool,
};
use ash::vk;
use gpu_allocator::MemoryLocation;
use serde::Serialize;
use std::collections::HashMap;
use std::sync::Arc;

/// Upper bound on the passes of one frame (G-buffer + at most 3 AO passes); sizes the pool.
pub const MAX_PASSES: u32 = 8;
const GBUFFER_FORMAT: vk::Format = vk::Format::R32G32B32A32_SFLOAT;
const DEPTH_FORMAT: vk::Format = vk::Format::D32_SFLOAT;
const AO_FORMAT: vk::Format = vk::Format::R32_SFLOAT;
/// Frame table capacity: 8 × 8 cells × 63 directions.
const FRAME_TABLE_CAPACITY: u64 = 64 * 63 * 8;

#[derive(Clone, Debug, Serialize)]
pub struct PassTiming {
    pub name: String,
    /// GPU time from timestamps; `None` where the device has none.
    pub gpu_ms: Option<f64>,
}

#[derive(Clone, Debug, Serialize)]
pub struct FrameTimings {
    pub passes: Vec<PassTiming>,
}

impl FrameTimings {
    /// Sum of the passes whose names satisfy `keep`.
    pub fn sum_ms(&self, keep: impl Fn(&str) -> bool) -> Option<f64> {
        self.passes.iter().filter(|p| keep(&p.name)).map(|p| p.gpu_ms).sum()
    }
}

struct Recorded {
    pass_names: Vec<&'static str>,
    params: AoParams,
}

pub struct Renderer {
    // Drop order is irrelevant to correctness (every field holds its Arc<Device>), but the
    // command buffer goes first by convention.
    cmd: CommandBuffer,
    recorded: Option<Recorded>,
    timestamps: Option<TimestampPool>,
    kernels: HashMap<(Kernel, Option<Technique>), ComputePipeline>,
    set: DescriptorSet,
    ao_layout: PipelineLayout,
    _set_layout: DescriptorSetLayout,
    frame_table: Buffer,
    occ_line: Image,
    ao_raw: Image,
    ao: Image,
    gbuffer: Image,
    depth: Image,
    gb_pipeline: GraphicsPipeline,
    gb_layout: PipelineLayout,
    vertices: Buffer,
    indices: Buffer,
    index_count: u32,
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

impl Renderer {
    pub fn new(device: &Arc<Device>, scene: &Scene, width: u32, height: u32) -> Result<Renderer> {
        check_resolution(device, width, height)?;
        let mesh = &scene.mesh;
        if mesh.triangle_count() == 0 {
            return Err(Error::InvalidParameter(format!("scene {:?} has no triangles", scene.name)));
        }
        if mesh.positions.iter().any(|p| !p.is_finite()) {
            return Err(Error::InvalidParameter(format!("scene {:?} has a vertex that is not finite", scene.name)));
        }
        let vertices = Buffer::with_data(device, "mesh vertices", vk::BufferUsageFlags::VERTEX_BUFFER, &mesh.interleaved())?;
        let indices = Buffer::with_data(device, "mesh indices", vk::BufferUsageFlags::INDEX_BUFFER, &mesh.indices)?;

        let storage = vk::ImageUsageFlags::STORAGE | vk::ImageUsageFlags::TRANSFER_SRC;
        let gbuffer = Image::new(device, "gbuffer (normal, depth)", width, height, GBUFFER_FORMAT, storage | vk::ImageUsageFlags::COLOR_ATTACHMENT)?;
        let depth = Image::new(device, "gbuffer depth test", width, height, DEPTH_FORMAT, vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT)?;
        let occ_line = Image::new(device, "ao occ_line (pass 1)", width, height, AO_FORMAT, storage)?;
        let ao_raw = Image::new(device, "ao raw", width, height, AO_FORMAT, storage)?;
        let ao = Image::new(device, "ao blurred", width, height, AO_FORMAT, storage)?;
        let frame_table = Buffer::new(device, "frame table", FRAME_TABLE_CAPACITY, vk::BufferUsageFlags::STORAGE_BUFFER, MemoryLocation::CpuToGpu)?;
        let readback = Buffer::new(
            device,
            "readback",
            width as u64 * height as u64 * 16,
            vk::BufferUsageFlags::TRANSFER_DST,
            MemoryLocation::GpuToCpu,
        )?;

        let gb_push = vk::PushConstantRange { stage_flags: vk::ShaderStageFlags::VERTEX, offset: 0, size: 128 };
        let gb_layout = PipelineLayout::new(device, "gbuffer layout", &[], Some(gb_push))?;
        let gb_pipeline =
            GraphicsPipeline::new_gbuffer(device, "gbuffer", &gb_layout, shaders::GBUFFER_VERT, shaders::GBUFFER_FRAG, GBUFFER_FORMAT, DEPTH_FORMAT)?;

        let set_layout = DescriptorSetLayout::new(
            device,
            "ao set layout",
            &[
                (0, vk::DescriptorType::STORAGE_IMAGE),
                (1, vk::DescriptorType::STORAGE_BUFFER),
                (2, vk::DescriptorType::STORAGE_IMAGE),
                (3, vk::DescriptorType::STORAGE_IMAGE),
                (4, vk::DescriptorType::STORAGE_IMAGE),
            ],
            vk::ShaderStageFlags::COMPUTE,
        )?;
        let ao_push = vk::PushConstantRange {
            stage_flags: vk::ShaderStageFlags::COMPUTE,
            offset: 0,
            size: std::mem::size_of::<super::AoPush>() as u32,
        };
        let ao_layout = PipelineLayout::new(device, "ao layout", &[&set_layout], Some(ao_push))?;
        let set = DescriptorSet::new(device, "ao set", &set_layout)?;
        set.write(&[
            (0, Binding::StorageImage(&gbuffer)),
            (1, Binding::StorageBuffer(&frame_table)),
            (2, Binding::StorageImage(&occ_line)),
            (3, Binding::StorageImage(&ao_raw)),
            (4, Binding::StorageImage(&ao)),
        ]);
        let timestamps = TimestampPool::new(device, "pass timestamps", MAX_PASSES + 1)?;
        let cmd = device.command_buffer("frame")?;
        Ok(Renderer {
            cmd,
            recorded: None,
            timestamps,
            kernels: HashMap::new(),
            set,
            ao_layout,
            _set_layout: set_layout,
            frame_table,
            occ_line,
            ao_raw,
            ao,
            gbuffer,
            depth,
            gb_pipeline,
            gb_layout,
            vertices,
            indices,
            index_count: mesh.indices.len() as u32,
            readback,
            device: device.clone(),
            width,
            height,
            camera: scene.camera,
            intrinsics: scene.camera.intrinsics(width, height),
            triangle_count: mesh.triangle_count(),
        })
    }

    pub fn device(&self) -> &Arc<Device> {
        &self.device
    }

    fn kernel(&mut self, kernel: Kernel, technique: Technique) -> Result<vk::Pipeline> {
        let key = (kernel, (kernel != Kernel::Blur).then_some(technique));
        if let Some(p) = self.kernels.get(&key) {
            return Ok(p.raw);
        }
        let (name, words) = shaders::kernel(kernel, technique);
        let pipeline = ComputePipeline::new(&self.device, &name, &self.ao_layout, words)?;
        let raw = pipeline.raw;
        self.kernels.insert(key, pipeline);
        Ok(raw)
    }

    /// Builds every pipeline of a plan ahead of time (so the first timed frame does not).
    pub fn prepare(&mut self, params: &AoParams) -> Result<()> {
        let plan = Plan::new(params, self.intrinsics, self.width, self.height);
        for pass in &plan.passes {
            self.kernel(pass.kernel, params.technique)?;
        }
        Ok(())
    }

    /// Records a whole frame (G-buffer, then the variant's AO passes) with a timestamp after
    /// each pass. Returns the names of the passes, in order.
    pub fn record(&mut self, params: &AoParams) -> Result<Vec<&'static str>> {
        params.validate()?;
        let plan = Plan::new(params, self.intrinsics, self.width, self.height);
        let pipelines: Vec<vk::Pipeline> = plan.passes.iter().map(|p| self.kernel(p.kernel, params.technique)).collect::<Result<_>>()?;
        self.frame_table.write(&plan.frames.dirs)?;

        let d = self.device.raw().clone();
        let cmd = &self.cmd;
        cmd.begin()?;
        let stamps = self.timestamps.as_ref();
        if let Some(t) = stamps {
            t.reset(cmd, MAX_PASSES + 1);
            t.write(cmd, 0);
        }
        let mut names = vec!["gbuffer"];
        self.record_gbuffer(cmd);
        if let Some(t) = stamps {
            t.write(cmd, 1);
        }
        for img in [&self.occ_line, &self.ao_raw, &self.ao] {
            img.transition(
                cmd,
                vk::ImageLayout::UNDEFINED,
                vk::ImageLayout::GENERAL,
                vk::PipelineStageFlags::COMPUTE_SHADER | vk::PipelineStageFlags::TRANSFER,
                vk::AccessFlags::empty(),
                vk::PipelineStageFlags::COMPUTE_SHADER,
                vk::AccessFlags::SHADER_READ | vk::AccessFlags::SHADER_WRITE,
            );
        }
        let groups = [self.width.div_ceil(16), self.height.div_ceil(16)];
        for (i, (pass, pipeline)) in plan.passes.iter().zip(&pipelines).enumerate() {
            if i > 0 {
                cmd.compute_to_compute();
            }
            cmd.begin_label(pass.name);
            // SAFETY: recording; the pipeline, layout and set are owned by self and outlive
            // every submission of this command buffer (submissions are waited for).
            unsafe {
                d.cmd_bind_pipeline(cmd.raw(), vk::PipelineBindPoint::COMPUTE, *pipeline);
                d.cmd_bind_descriptor_sets(cmd.raw(), vk::PipelineBindPoint::COMPUTE, self.ao_layout.raw, 0, &[self.set.raw], &[]);
                d.cmd_push_constants(cmd.raw(), self.ao_layout.raw, vk::ShaderStageFlags::COMPUTE, 0, pass.push.as_bytes());
                d.cmd_dispatch(cmd.raw(), groups[0], groups[1], 1);
            }
            cmd.end_label();
            if let Some(t) = stamps {
                t.write(cmd, i as u32 + 2);
            }
            names.push(pass.name);
        }
        cmd.end()?;
        self.recorded = Some(Recorded { pass_names: names.clone(), params: *params });
        Ok(names)
    }

    fn record_gbuffer(&self, cmd: &CommandBuffer) {
        let d = self.device.raw();
        self.gbuffer.transition(
            cmd,
            vk::ImageLayout::UNDEFINED,
            vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL,
            vk::PipelineStageFlags::COMPUTE_SHADER | vk::PipelineStageFlags::TRANSFER,
            vk::AccessFlags::empty(),
            vk::PipelineStageFlags::COLOR_ATTACHMENT_OUTPUT,
            vk::AccessFlags::COLOR_ATTACHMENT_WRITE,
        );
        self.depth.transition(
            cmd,
            vk::ImageLayout::UNDEFINED,
            vk::ImageLayout::DEPTH_ATTACHMENT_OPTIMAL,
            vk::PipelineStageFlags::EARLY_FRAGMENT_TESTS | vk::PipelineStageFlags::LATE_FRAGMENT_TESTS,
            vk::AccessFlags::DEPTH_STENCIL_ATTACHMENT_WRITE,
            vk::PipelineStageFlags::EARLY_FRAGMENT_TESTS | vk::PipelineStageFlags::LATE_FRAGMENT_TESTS,
            vk::AccessFlags::DEPTH_STENCIL_ATTACHMENT_READ | vk::AccessFlags::DEPTH_STENCIL_ATTACHMENT_WRITE,
        );
        let color = [vk::RenderingAttachmentInfo::default()
            .image_view(self.gbuffer.view())
            .image_layout(vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL)
            .load_op(vk::AttachmentLoadOp::CLEAR)
            .store_op(vk::AttachmentStoreOp::STORE)
            .clear_value(vk::ClearValue { color: vk::ClearColorValue { float32: [0.0; 4] } })];
        let depth = vk::RenderingAttachmentInfo::default()
            .image_view(self.depth.view())
            .image_layout(vk::ImageLayout::DEPTH_ATTACHMENT_OPTIMAL)
            .load_op(vk::AttachmentLoadOp::CLEAR)
            .store_op(vk::AttachmentStoreOp::DONT_CARE)
            .clear_value(vk::ClearValue { depth_stencil: vk::ClearDepthStencilValue { depth: 1.0, stencil: 0 } });
        let area = vk::Rect2D { offset: vk::Offset2D { x: 0, y: 0 }, extent: vk::Extent2D { width: self.width, height: self.height } };
        let info = vk::RenderingInfo::default().render_area(area).layer_count(1).color_attachments(&color).depth_attachment(&depth);
        let view = self.camera.view();
        let proj = self.camera.projection(self.width as f32 / self.height as f32);
        let mut push = [0f32; 32];
        push[..16].copy_from_slice(&view.to_cols_array());
        push[16..].copy_from_slice(&proj.to_cols_array());
        let push_bytes: Vec<u8> = push.iter().flat_map(|f| f.to_ne_bytes()).collect();
        cmd.begin_label("gbuffer");
        // SAFETY: recording; every handle is owned by self and outlives the submissions.
        unsafe {
            d.cmd_begin_rendering(cmd.raw(), &info);
            d.cmd_bind_pipeline(cmd.raw(), vk::PipelineBindPoint::GRAPHICS, self.gb_pipeline.raw);
            let viewport = vk::Viewport { x: 0.0, y: 0.0, width: self.width as f32, height: self.height as f32, min_depth: 0.0, max_depth: 1.0 };
            d.cmd_set_viewport(cmd.raw(), 0, &[viewport]);
            d.cmd_set_scissor(cmd.raw(), 0, &[area]);
            d.cmd_push_constants(cmd.raw(), self.gb_layout.raw, vk::ShaderStageFlags::VERTEX, 0, &push_bytes);
            d.cmd_bind_vertex_buffers(cmd.raw(), 0, &[self.vertices.raw()], &[0]);
            d.cmd_bind_index_buffer(cmd.raw(), self.indices.raw(), 0, vk::IndexType::UINT32);
            d.cmd_draw_indexed(cmd.raw(), self.index_count, 1, 0, 0, 0);
            d.cmd_end_rendering(cmd.raw());
        }
        cmd.end_label();
        self.gbuffer.transition(
            cmd,
            vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL,
            vk::ImageLayout::GENERAL,
            vk::PipelineStageFlags::COLOR_ATTACHMENT_OUTPUT,
            vk::AccessFlags::COLOR_ATTACHMENT_WRITE,
            vk::PipelineStageFlags::COMPUTE_SHADER | vk::PipelineStageFlags::TRANSFER,
            vk::AccessFlags::SHADER_READ | vk::AccessFlags::TRANSFER_READ,
        );
    }

    /// Submits the recorded frame, waits, and reads its pass timings.
    pub fn run(&self) -> Result<FrameTimings> {
        let recorded = self.recorded.as_ref().ok_or_else(|| Error::Other("Renderer::run before record".into()))?;
        self.device.submit_and_wait(&self.cmd)?;
        let passes = match &self.timestamps {
            Some(t) => {
                let stamps = t.read_ns(recorded.pass_names.len() as u32 + 1)?;
                let ms = t.intervals_ms(&stamps);
                recorded.pass_names.iter().zip(ms).map(|(n, ms)| PassTiming { name: n.to_string(), gpu_ms: Some(ms) }).collect()
            }
            None => recorded.pass_names.iter().map(|n| PassTiming { name: n.to_string(), gpu_ms: None }).collect(),
        };
        Ok(FrameTimings { passes })
    }

    /// The parameters of the recorded frame.
    pub fn recorded_params(&self) -> Option<AoParams> {
        self.recorded.as_ref().map(|r| r.params)
    }

    fn read_image_f32(&self, image: &Image, channels: usize) -> Result<Vec<f32>> {
        let cmd = self.device.command_buffer("readback")?;
        cmd.begin()?;
        let to_transfer = |old, new, src_stage, src_access, dst_stage, dst_access| {
            image.transition(&cmd, old, new, src_stage, src_access, dst_stage, dst_access)
        };
        to_transfer(
            vk::ImageLayout::GENERAL,
            vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
            vk::PipelineStageFlags::COMPUTE_SHADER | vk::PipelineStageFlags::COLOR_ATTACHMENT_OUTPUT,
            vk::AccessFlags::SHADER_WRITE | vk::AccessFlags::COLOR_ATTACHMENT_WRITE,
            vk::PipelineStageFlags::TRANSFER,
            vk::AccessFlags::TRANSFER_READ,
        );
        image.copy_to_buffer(&cmd, vk::ImageLayout::TRANSFER_SRC_OPTIMAL, &self.readback);
        to_transfer(
            vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
            vk::ImageLayout::GENERAL,
            vk::PipelineStageFlags::TRANSFER,
            vk::AccessFlags::empty(),
            vk::PipelineStageFlags::COMPUTE_SHADER,
            vk::AccessFlags::SHADER_READ,
        );
        cmd.memory_barrier(vk::PipelineStageFlags::TRANSFER, vk::AccessFlags::TRANSFER_WRITE, vk::PipelineStageFlags::HOST, vk::AccessFlags::HOST_READ);
        cmd.end()?;
        self.device.submit_and_wait(&cmd)?;
        self.readback.read::<f32>(self.width as usize * self.height as usize * channels)
    }

    /// The G-buffer of the last run frame.
    pub fn read_gbuffer(&self) -> Result<GBuffer> {
        let raw = self.read_image_f32(&self.gbuffer, 4)?;
        Ok(GBuffer {
            width: self.width,
            height: self.height,
            intrinsics: self.intrinsics,
            texels: raw.chunks_exact(4).map(|c| [c[0], c[1], c[2], c[3]]).collect(),
        })
    }

    /// The final AO image of the last run frame (blurred where the blur ran), row-major.
    pub fn read_ao(&self) -> Result<Vec<f32>> {
        let blur = self.recorded.as_ref().is_some_and(|r| r.params.blur);
        self.read_image_f32(if blur { &self.ao } else { &self.ao_raw }, 1)
    }

    /// The unblurred AO of the last run frame.
    pub fn read_ao_raw(&self) -> Result<Vec<f32>> {
        self.read_image_f32(&self.ao_raw, 1)
    }

    /// Device memory the AO passes of `params` use: their images and the frame table.
    pub fn ao_memory_bytes(&self, params: &AoParams) -> u64 {
        let plan = Plan::new(params, self.intrinsics, self.width, self.height);
        let used = plan.images();
        let table = (plan.frames.dirs.len() * 8) as u64;
        table
            + u64::from(used.occ_line) * self.occ_line.memory_bytes
            + u64::from(used.ao_raw) * self.ao_raw.memory_bytes
            + u64::from(used.ao_blurred) * self.ao.memory_bytes
    }
}
