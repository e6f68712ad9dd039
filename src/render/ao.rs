//! The AO passes on the GPU: the compute pipelines of the machinery, the images between passes,
//! the frame table, and the recording of a [`Plan`].

use super::plan::{Kernel, Pass, Plan};
use super::StampWriter;
use crate::error::Result;
use crate::shaders;
use crate::technique::Technique;
use crate::vk::{Binding, CommandBuffer, ComputePipeline, DescriptorSet, DescriptorSetLayout, Device, DeviceInfo, Image, PipelineLayout, TexelBuffer};
use ash::vk;
use std::collections::HashMap;
use std::sync::Arc;

const AO_FORMAT: vk::Format = vk::Format::R32_SFLOAT;

/// The AO kernels' workgroup (specialisation constants 4 and 5). On a CPU device (lavapipe),
/// 32 × 32 invocations: every kernel is a loop over SIMD vectors per workgroup, and fewer,
/// larger workgroups cut the per-dispatch overhead (measured: the separable HBAO pair at k = 21,
/// 1024 × 768, 76.9 → 71.7 ms, the full form unchanged; 64 × 16 the same, 128 × 8 slower).
/// Elsewhere 16 × 16, the usual shape for a GPU, within the limits Vulkan guarantees (128
/// invocations at least: 8 × 8 where a device offers fewer than 256).
pub fn workgroup_size(info: &DeviceInfo) -> [u32; 2] {
    let fits = |w: u32, h: u32| {
        w * h <= info.max_compute_workgroup_invocations && w <= info.max_compute_workgroup_size[0] && h <= info.max_compute_workgroup_size[1]
    };
    let preferred = if info.is_cpu { [32, 32] } else { [16, 16] };
    [preferred, [16, 16], [8, 8]].into_iter().find(|&[w, h]| fits(w, h)).unwrap_or([8, 8])
}

/// Frame table capacity: 8 × 8 cells × 63 directions.
const FRAME_TABLE_CAPACITY: u64 = 64 * 63 * 8;

pub struct AoPasses {
    /// Pipelines by kernel, technique (none for the shared blur) and specialisation constants.
    kernels: HashMap<(Kernel, Option<Technique>, [i32; 4]), ComputePipeline>,
    /// The workgroup every kernel is built with, from [`workgroup_size`].
    workgroup: [u32; 2],
    set: DescriptorSet,
    layout: PipelineLayout,
    _set_layout: DescriptorSetLayout,
    frame_table: TexelBuffer,
    /// Pass 1's OCC_x, or its near occupancy (binding 2).
    pub occ_line: Image,
    /// Pass 1's polar-weighted sums (binding 5).
    pub line_sums: Image,
    /// The unblurred AO (binding 3).
    pub ao_raw: Image,
    /// The blurred AO (binding 4).
    pub ao: Image,
    device: Arc<Device>,
}

impl AoPasses {
    /// Allocates the AO images at the G-buffer's size and binds them with the G-buffer.
    pub fn new(device: &Arc<Device>, gbuffer: &Image) -> Result<AoPasses> {
        let (width, height) = (gbuffer.width, gbuffer.height);
        let storage = vk::ImageUsageFlags::STORAGE | vk::ImageUsageFlags::TRANSFER_SRC;
        let occ_line = Image::new(device, "ao occ_line (pass 1)", width, height, AO_FORMAT, storage)?;
        let line_sums = Image::new(device, "ao line_sums (pass 1)", width, height, vk::Format::R32G32_SFLOAT, storage)?;
        let ao_raw = Image::new(device, "ao raw", width, height, AO_FORMAT, storage)?;
        let ao = Image::new(device, "ao blurred", width, height, AO_FORMAT, storage)?;
        let frame_table = TexelBuffer::new(device, "frame table", FRAME_TABLE_CAPACITY, vk::Format::R32G32_SINT)?;
        let set_layout = DescriptorSetLayout::new(
            device,
            "ao set layout",
            &[
                (0, vk::DescriptorType::STORAGE_IMAGE),
                (1, vk::DescriptorType::UNIFORM_TEXEL_BUFFER),
                (2, vk::DescriptorType::STORAGE_IMAGE),
                (3, vk::DescriptorType::STORAGE_IMAGE),
                (4, vk::DescriptorType::STORAGE_IMAGE),
                (5, vk::DescriptorType::STORAGE_IMAGE),
            ],
            vk::ShaderStageFlags::COMPUTE,
        )?;
        let push = vk::PushConstantRange {
            stage_flags: vk::ShaderStageFlags::COMPUTE,
            offset: 0,
            size: std::mem::size_of::<super::AoPush>() as u32,
        };
        let layout = PipelineLayout::new(device, "ao layout", &[&set_layout], Some(push))?;
        let set = DescriptorSet::new(device, "ao set", &set_layout)?;
        set.write(&[
            (0, Binding::StorageImage(gbuffer)),
            (1, Binding::UniformTexelBuffer(&frame_table)),
            (2, Binding::StorageImage(&occ_line)),
            (3, Binding::StorageImage(&ao_raw)),
            (4, Binding::StorageImage(&ao)),
            (5, Binding::StorageImage(&line_sums)),
        ]);
        Ok(AoPasses { kernels: HashMap::new(), workgroup: workgroup_size(&device.info), set, layout, _set_layout: set_layout, frame_table, occ_line, line_sums, ao_raw, ao, device: device.clone() })
    }

    /// The pipeline of a pass: its mode, half taps, directions per cell and pattern side are
    /// specialisation constants 0–3 (`KERNEL_*` in ao_common.glsl), so each configuration
    /// compiles only its own code path, with known loop trip counts; 4 and 5 are the workgroup.
    fn kernel(&mut self, pass: &Pass, technique: Technique) -> Result<vk::Pipeline> {
        let push = &pass.push;
        let constants = [push.mode, push.half_taps, push.dir_count, push.pattern];
        let key = (pass.kernel, (pass.kernel != Kernel::Blur).then_some(technique), constants);
        if let Some(p) = self.kernels.get(&key) {
            return Ok(p.raw);
        }
        let (name, words) = shaders::kernel(pass.kernel, technique);
        let label = format!("{name} mode {} h {} dirs {} m {}", constants[0], constants[1], constants[2], constants[3]);
        let [wx, wy] = self.workgroup.map(|n| n as i32);
        let all = [constants[0], constants[1], constants[2], constants[3], wx, wy];
        let pipeline = ComputePipeline::specialised(&self.device, &label, &self.layout, words, &all)?;
        let raw = pipeline.raw;
        self.kernels.insert(key, pipeline);
        Ok(raw)
    }

    /// Builds every pipeline of a plan ahead of time.
    pub fn prepare(&mut self, plan: &Plan, technique: Technique) -> Result<()> {
        for pass in &plan.passes {
            self.kernel(pass, technique)?;
        }
        Ok(())
    }

    /// Records the plan's passes after the G-buffer pass, a timestamp after each. Writes the
    /// plan's frame table now: call only while no submission of an earlier recording is pending.
    pub fn record(&mut self, cmd: &CommandBuffer, plan: &Plan, technique: Technique, stamps: &mut StampWriter) -> Result<()> {
        let pipelines: Vec<vk::Pipeline> = plan.passes.iter().map(|p| self.kernel(p, technique)).collect::<Result<_>>()?;
        self.frame_table.buffer.write(&plan.frames.dirs)?;
        let d = self.device.raw();
        for img in [&self.occ_line, &self.line_sums, &self.ao_raw, &self.ao] {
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
        let (width, height) = (self.ao.width, self.ao.height);
        let groups = [width.div_ceil(self.workgroup[0]), height.div_ceil(self.workgroup[1])];
        for (i, (pass, pipeline)) in plan.passes.iter().zip(&pipelines).enumerate() {
            if i > 0 {
                cmd.compute_to_compute();
            }
            cmd.begin_label(pass.name);
            // SAFETY: recording; the pipeline, layout and set are owned by self and outlive
            // every submission of this command buffer (submissions are waited for).
            unsafe {
                d.cmd_bind_pipeline(cmd.raw(), vk::PipelineBindPoint::COMPUTE, *pipeline);
                d.cmd_bind_descriptor_sets(cmd.raw(), vk::PipelineBindPoint::COMPUTE, self.layout.raw, 0, &[self.set.raw], &[]);
                d.cmd_push_constants(cmd.raw(), self.layout.raw, vk::ShaderStageFlags::COMPUTE, 0, pass.push.as_bytes());
                d.cmd_dispatch(cmd.raw(), groups[0], groups[1], 1);
            }
            cmd.end_label();
            stamps.stamp(cmd, pass.name)?;
        }
        Ok(())
    }

    /// The plan's final AO image: blurred where it blurs.
    pub fn output(&self, plan: &Plan) -> &Image {
        if plan.images().ao_blurred { &self.ao } else { &self.ao_raw }
    }

    /// Device memory the plan's AO passes use: their images and the frame table.
    pub fn memory_bytes(&self, plan: &Plan) -> u64 {
        let used = plan.images();
        let table = (plan.frames.dirs.len() * 8) as u64;
        table
            + u64::from(used.occ_line) * self.occ_line.memory_bytes
            + u64::from(used.line_sums) * self.line_sums.memory_bytes
            + u64::from(used.ao_raw) * self.ao_raw.memory_bytes
            + u64::from(used.ao_blurred) * self.ao.memory_bytes
    }
}

#[cfg(test)]
mod tests {
    use super::workgroup_size;
    use crate::vk::DeviceInfo;

    fn device(is_cpu: bool, invocations: u32, size: [u32; 3]) -> DeviceInfo {
        DeviceInfo {
            index: 0,
            name: "test".into(),
            kind: if is_cpu { "CPU" } else { "discrete GPU" }.into(),
            api_version: "1.3.0".into(),
            driver_version: "0".into(),
            timestamp_period_ns: 1.0,
            timestamp_valid_bits: 64,
            max_image_dimension_2d: 16384,
            is_cpu,
            max_compute_workgroup_invocations: invocations,
            max_compute_workgroup_size: size,
        }
    }

    #[test]
    fn workgroup_is_32x32_on_a_cpu_16x16_on_a_gpu() {
        assert_eq!(workgroup_size(&device(true, 1024, [1024, 1024, 1024])), [32, 32]);
        assert_eq!(workgroup_size(&device(false, 1024, [1024, 1024, 64])), [16, 16]);
    }

    #[test]
    fn workgroup_stays_within_the_device_limits() {
        // a CPU device that cannot take 1024 invocations falls back to 16 × 16
        assert_eq!(workgroup_size(&device(true, 512, [1024, 1024, 1024])), [16, 16]);
        // nor 32 along y
        assert_eq!(workgroup_size(&device(true, 1024, [1024, 16, 64])), [16, 16]);
        // Vulkan's minimum limits (128 invocations, 128 × 128 × 64) allow only 8 × 8
        assert_eq!(workgroup_size(&device(false, 128, [128, 128, 64])), [8, 8]);
    }
}
