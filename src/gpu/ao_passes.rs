//! The AO passes on the GPU: the compute pipelines of the machinery, the images between passes,
//! the frame table, and the recording of a [`Plan`].

use crate::ao::plan::{Kernel, KernelSpec, Pass, PassImage, Plan, DEPTH_MIP_LEVELS};
/// The prefilters' level sizes, beside the dispatch grid that reads them (`Pass::dispatch_grid`).
pub use crate::ao::plan::{depth_mip_base, tap_depth_base};
use crate::ao::temporal::{ReprojectionBlock, Temporal};
use super::stamps::{FrameTimings, PassTiming, StampWriter};
use crate::ao::PassId;
use crate::error::{Error, Result};
use crate::shaders::{self, layout};
use crate::ao::technique::TapDepth;
use crate::vk::{Binding, Buffer, CommandBuffer, ComputePipeline, DescriptorSet, DescriptorSetLayout, Device, DeviceInfo, Image, ImageUse, PipelineLayout, TexelBuffer, TimestampPool};
use ash::vk;
use std::collections::HashMap;
use std::sync::Arc;
use std::time::{Duration, Instant};

const AO_FORMAT: vk::Format = vk::Format::R32_SFLOAT;

/// The AO kernels' workgroup (`SPEC_WORKGROUP_X/Y`). On a CPU device (lavapipe),
/// 32 × 32 invocations: every kernel is a loop over SIMD vectors per workgroup, and fewer,
/// larger workgroups cut the per-dispatch overhead (docs/shaders.md has the measurement).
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

/// The images between the AO passes, each at its binding of the AO set.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
enum AoImage {
    /// Pass 1's OCC_x, or its near occupancy (`BINDING_OCC_LINE`).
    OccLine,
    /// Pass 1's polar-weighted sums (`BINDING_LINE_SUMS`).
    LineSums,
    /// The unblurred AO (`BINDING_AO_RAW`).
    Raw,
    /// The blurred AO (`BINDING_AO`).
    Blurred,
    /// The accumulated AO (`BINDING_AO_TEMPORAL`).
    Temporal,
    /// The previous frame's (A, c) (`BINDING_HISTORY`): kept from frame to frame.
    History,
    /// This frame's (A, c) (`BINDING_HISTORY_OUT`), copied into `History` after the pass.
    HistoryOut,
    /// The previous frame's G-buffer (`BINDING_PREV_GBUFFER`): kept from frame to frame.
    PrevGbuffer,
    /// The separable blur's x pass (`BINDING_AO_BLUR_X`).
    BlurX,
    /// The half-size G-buffer (`BINDING_GBUFFER_HALF`, where the downsample writes it, and
    /// `BINDING_GBUFFER` in a plan at half resolution, where the frame's is otherwise bound).
    HalfGbuffer,
    /// The upsampled AO (`BINDING_AO_UPSAMPLED`).
    Upsampled,
    /// Pass 1's line bent normal (`BINDING_BENT_LINE`).
    BentLine,
    /// The unblurred bent normal (`BINDING_BENT_RAW`).
    BentRaw,
    /// The blurred bent normal (`BINDING_BENT`).
    Bent,
    /// The separable blur's x pass of the bent normal (`BINDING_BENT_BLUR_X`).
    BentBlurX,
}

impl AoImage {
    const ALL: [AoImage; 15] = [
        AoImage::OccLine,
        AoImage::LineSums,
        AoImage::Raw,
        AoImage::Blurred,
        AoImage::Temporal,
        AoImage::History,
        AoImage::HistoryOut,
        AoImage::PrevGbuffer,
        AoImage::BlurX,
        AoImage::HalfGbuffer,
        AoImage::Upsampled,
        AoImage::BentLine,
        AoImage::BentRaw,
        AoImage::Bent,
        AoImage::BentBlurX,
    ];

    fn binding(self) -> u32 {
        match self {
            AoImage::OccLine => layout::BINDING_OCC_LINE,
            AoImage::Raw => layout::BINDING_AO_RAW,
            AoImage::Blurred => layout::BINDING_AO,
            AoImage::LineSums => layout::BINDING_LINE_SUMS,
            AoImage::Temporal => layout::BINDING_AO_TEMPORAL,
            AoImage::History => layout::BINDING_HISTORY,
            AoImage::HistoryOut => layout::BINDING_HISTORY_OUT,
            AoImage::PrevGbuffer => layout::BINDING_PREV_GBUFFER,
            AoImage::BlurX => layout::BINDING_AO_BLUR_X,
            AoImage::HalfGbuffer => layout::BINDING_GBUFFER_HALF,
            AoImage::Upsampled => layout::BINDING_AO_UPSAMPLED,
            AoImage::BentLine => layout::BINDING_BENT_LINE,
            AoImage::BentRaw => layout::BINDING_BENT_RAW,
            AoImage::Bent => layout::BINDING_BENT,
            AoImage::BentBlurX => layout::BINDING_BENT_BLUR_X,
        }
    }

    fn format(self) -> vk::Format {
        match self {
            AoImage::LineSums | AoImage::History | AoImage::HistoryOut => vk::Format::R32G32_SFLOAT,
            AoImage::PrevGbuffer | AoImage::HalfGbuffer => super::gbuffer::GBUFFER_FORMAT,
            AoImage::BentLine => DEPTH_MIP_FORMAT,
            AoImage::BentRaw | AoImage::Bent | AoImage::BentBlurX => BENT_FORMAT,
            _ => AO_FORMAT,
        }
    }

    fn name(self) -> &'static str {
        match self {
            AoImage::OccLine => "ao occ_line (pass 1)",
            AoImage::LineSums => "ao line_sums (pass 1)",
            AoImage::Raw => "ao raw",
            AoImage::Blurred => "ao blurred",
            AoImage::Temporal => "ao accumulated",
            AoImage::History => "ao history (previous frame)",
            AoImage::HistoryOut => "ao history (this frame)",
            AoImage::PrevGbuffer => "gbuffer (previous frame)",
            AoImage::BlurX => "ao blurred along x",
            AoImage::HalfGbuffer => "gbuffer (half size)",
            AoImage::Upsampled => "ao upsampled",
            AoImage::BentLine => "bent normal of the line (pass 1)",
            AoImage::BentRaw => "bent normal raw",
            AoImage::Bent => "bent normal blurred",
            AoImage::BentBlurX => "bent normal blurred along x",
        }
    }

    /// Whether the image carries its contents from one frame to the next (the history).
    fn kept(self) -> bool {
        matches!(self, AoImage::History | AoImage::PrevGbuffer)
    }

    /// The plan's image this one holds: each is one, but the history, which the plan reads
    /// as the previous frame's and writes as this frame's, is two.
    fn holds(self) -> PassImage {
        match self {
            AoImage::OccLine => PassImage::OccLine,
            AoImage::LineSums => PassImage::LineSums,
            AoImage::Raw => PassImage::AoRaw,
            AoImage::Blurred => PassImage::Ao,
            AoImage::Temporal => PassImage::AoTemporal,
            AoImage::History | AoImage::HistoryOut => PassImage::History,
            AoImage::PrevGbuffer => PassImage::PrevGbuffer,
            AoImage::BlurX => PassImage::AoBlurX,
            AoImage::HalfGbuffer => PassImage::HalfGbuffer,
            AoImage::Upsampled => PassImage::AoUpsampled,
            AoImage::BentLine => PassImage::BentLine,
            AoImage::BentRaw => PassImage::BentRaw,
            AoImage::Bent => PassImage::Bent,
            AoImage::BentBlurX => PassImage::BentBlurX,
        }
    }

    fn used_by(self, plan: &Plan) -> bool {
        plan.images().contains(self.holds())
    }
}

const DEPTH_MIP_FORMAT: vk::Format = vk::Format::R32G32B32A32_SFLOAT;
/// The bent normal's images (a unit vector: half floats keep it within 2^-11 a component).
pub const BENT_FORMAT: vk::Format = vk::Format::R16G16B16A16_SFLOAT;

/// The formats of the AO set's images, one placeholder each (the compact chain's r32f is the
/// AO's, pass 1's bent vector the depth MIP's rgba32f).
const PLACEHOLDER_FORMATS: [vk::Format; 4] = [AO_FORMAT, vk::Format::R32G32_SFLOAT, DEPTH_MIP_FORMAT, BENT_FORMAT];

/// The compact taps' chain: level 0 and the depth MIP's levels, as storage views one a level.
const TAP_DEPTH_VIEWS: usize = DEPTH_MIP_LEVELS as usize + 1;

/// The format of a compact tap chain.
fn tap_depth_format(tap_depth: TapDepth) -> vk::Format {
    match tap_depth {
        TapDepth::R16f => vk::Format::R16_SFLOAT,
        _ => vk::Format::R32_SFLOAT,
    }
}

/// The placeholder of `format` (one of `PLACEHOLDER_FORMATS`, in that order).
fn placeholder_of(placeholders: &[Image; 4], format: vk::Format) -> &Image {
    let i = PLACEHOLDER_FORMATS.iter().position(|&f| f == format).expect("every AO image's format has a placeholder");
    &placeholders[i]
}

/// A compact tap chain by what it holds: its format, whether it holds the depth MIP's levels or
/// the pattern's layers, and its level 0's size (which the AO's size and, for layers, the pattern
/// decide).
type TapChainKey = (TapDepth, bool, bool, (u32, u32));

/// The chain `plan` reads, if any, and its key.
fn tap_chain_key(plan: &Plan) -> Option<TapChainKey> {
    let (format, levels) = plan.tap_chain()?;
    let layers = plan.tap_layers();
    let side = |n| if layers { crate::ao::plan::layers_side(n, plan.params.pattern) } else { tap_depth_base(n, levels) };
    let (w, h) = plan.ao_size();
    Some((format, levels, layers, (side(w), side(h))))
}

/// A plan made ready by [`AoPasses::prepare`]: the plan, and each pass's dispatches.
pub struct PreparedPlan {
    pub plan: Plan,
    passes: Vec<PreparedPass>,
}

/// A pass ready to record: whether it waits for the passes before it ([`Plan::barriers`]) and
/// its dispatches.
struct PreparedPass {
    id: PassId,
    barrier: bool,
    dispatches: Vec<Dispatch>,
}

/// One compute dispatch of a pass: its pipeline, push constants and grid of workgroups.
struct Dispatch {
    pipeline: vk::Pipeline,
    push: crate::ao::plan::AoPush,
    groups: [u32; 2],
}

pub struct AoPasses {
    /// Pipelines by their [`KernelSpec`].
    kernels: HashMap<KernelSpec, ComputePipeline>,
    /// SPIR-V that replaces a kernel's built-in words (`sepao shaders`' emitted kernels, which a
    /// test runs in place of the built-in ones).
    spirv_overrides: HashMap<Kernel, Vec<u32>>,
    /// The workgroup every kernel is built with, from [`workgroup_size`].
    workgroup: [u32; 2],
    set: DescriptorSet,
    layout: PipelineLayout,
    _set_layout: DescriptorSetLayout,
    frame_table: TexelBuffer,
    /// The images between the passes by what they are and their size (a plan at half
    /// resolution has its own), allocated the first time a plan uses them and bound by each
    /// plan prepared.
    images: HashMap<(AoImage, (u32, u32)), Image>,
    /// The accumulation's per-frame block (`BINDING_REPROJECTION`), host-visible.
    reprojection: std::cell::RefCell<Buffer>,
    /// The G-buffer the set reads (owned by the frame, which outlives every recording), copied
    /// into the previous G-buffer after the accumulation.
    gbuffer: vk::Image,
    /// Its view, bound at `BINDING_GBUFFER` again after a plan at half resolution bound its own.
    gbuffer_view: vk::ImageView,
    /// The depth MIPs by the AO's size, allocated the first time a plan uses one; the plan
    /// being prepared binds its own.
    depth_mip: HashMap<(u32, u32), Image>,
    /// The compact taps' chains by (format, with the MIP's levels, the AO's size), allocated the
    /// first time a plan uses one; the plan being prepared binds its own.
    tap_depth: HashMap<TapChainKey, Image>,
    /// 1×1 images of the three formats, bound where no plan recorded so far needed an image: a
    /// kernel's SPIR-V names every binding whatever its mode, so each must hold a valid
    /// descriptor, but none of these is ever read or written.
    placeholders: [Image; 4],
    size: (u32, u32),
    device: Arc<Device>,
}

impl AoPasses {
    /// The AO set over the G-buffer and the frame table; the images between the passes are
    /// allocated by the plans that use them ([`AoPasses::record`]).
    pub fn new(device: &Arc<Device>, gbuffer: &Image) -> Result<AoPasses> {
        let frame_table = TexelBuffer::new(device, "frame table", FRAME_TABLE_CAPACITY, vk::Format::R32G32_SINT)?;
        let mut bindings = vec![
            (layout::BINDING_GBUFFER, vk::DescriptorType::STORAGE_IMAGE, 1),
            (layout::BINDING_FRAMES, vk::DescriptorType::UNIFORM_TEXEL_BUFFER, 1),
            (layout::BINDING_GBUFFER_MIP, vk::DescriptorType::SAMPLED_IMAGE, 1),
            (layout::BINDING_GBUFFER_LEVELS, vk::DescriptorType::STORAGE_IMAGE, DEPTH_MIP_LEVELS),
        ];
        bindings.push((layout::BINDING_TAP_DEPTH, vk::DescriptorType::SAMPLED_IMAGE, 1));
        bindings.push((layout::BINDING_TAP_DEPTH_LEVELS, vk::DescriptorType::STORAGE_IMAGE, TAP_DEPTH_VIEWS as u32));
        bindings.extend(AoImage::ALL.map(|i| (i.binding(), vk::DescriptorType::STORAGE_IMAGE, 1)));
        bindings.push((layout::BINDING_GBUFFER_FULL, vk::DescriptorType::STORAGE_IMAGE, 1));
        bindings.push((layout::BINDING_REPROJECTION, vk::DescriptorType::UNIFORM_BUFFER, 1));
        let set_layout = DescriptorSetLayout::with_counts(device, "ao set layout", &bindings, vk::ShaderStageFlags::COMPUTE)?;
        let push = vk::PushConstantRange {
            stage_flags: vk::ShaderStageFlags::COMPUTE,
            offset: 0,
            size: std::mem::size_of::<crate::ao::plan::AoPush>() as u32,
        };
        let layout = PipelineLayout::new(device, "ao layout", &[&set_layout], Some(push))?;
        let set = DescriptorSet::new(device, "ao set", &set_layout)?;
        let no_history = ReprojectionBlock::new(glam::Mat4::IDENTITY, None, &Temporal::default(), 1.0);
        let reprojection = Buffer::with_data(device, "reprojection", vk::BufferUsageFlags::UNIFORM_BUFFER, std::slice::from_ref(&no_history))?;
        set.write(&[
            (layout::BINDING_GBUFFER, Binding::StorageImage(gbuffer)),
            (layout::BINDING_GBUFFER_FULL, Binding::StorageImage(gbuffer)),
            (layout::BINDING_FRAMES, Binding::UniformTexelBuffer(&frame_table)),
            (layout::BINDING_REPROJECTION, Binding::UniformBuffer(&reprojection)),
        ]);
        let placeholder = |format| {
            Image::new(device, "ao placeholder (never read)", 1, 1, format, vk::ImageUsageFlags::STORAGE | vk::ImageUsageFlags::SAMPLED)
        };
        let placeholders = PLACEHOLDER_FORMATS.map(placeholder);
        let [r32, rg32, rgba32, rgba16] = placeholders;
        let placeholders = [r32?, rg32?, rgba32?, rgba16?];
        for which in AoImage::ALL {
            set.write(&[(which.binding(), Binding::StorageImage(placeholder_of(&placeholders, which.format())))]);
        }
        let mip_placeholder = placeholder_of(&placeholders, DEPTH_MIP_FORMAT);
        let mip_views = [mip_placeholder.view(); DEPTH_MIP_LEVELS as usize];
        set.write(&[(layout::BINDING_GBUFFER_MIP, Binding::SampledImage(mip_placeholder)), (layout::BINDING_GBUFFER_LEVELS, Binding::StorageImageViews(&mip_views))]);
        let tap_placeholder = placeholder_of(&placeholders, AO_FORMAT);
        let tap_views = [tap_placeholder.view(); TAP_DEPTH_VIEWS];
        set.write(&[(layout::BINDING_TAP_DEPTH, Binding::SampledImage(tap_placeholder)), (layout::BINDING_TAP_DEPTH_LEVELS, Binding::StorageImageViews(&tap_views))]);
        Ok(AoPasses {
            kernels: HashMap::new(),
            spirv_overrides: HashMap::new(),
            workgroup: workgroup_size(&device.info),
            set,
            layout,
            _set_layout: set_layout,
            frame_table,
            images: HashMap::new(),
            reprojection: std::cell::RefCell::new(reprojection),
            gbuffer: gbuffer.raw,
            gbuffer_view: gbuffer.view(),
            depth_mip: HashMap::new(),
            tap_depth: HashMap::new(),
            placeholders,
            size: (gbuffer.width, gbuffer.height),
            device: device.clone(),
        })
    }

    /// Allocates and binds the images `plan` uses that are not there yet. Call only while no
    /// submission of an earlier recording is pending (it rewrites the set).
    fn ensure_images(&mut self, plan: &Plan) -> Result<()> {
        // TRANSFER_DST: the accumulation copies into the history, the previous G-buffer and (the
        // blur after it) the unblurred AO.
        let storage = vk::ImageUsageFlags::STORAGE | vk::ImageUsageFlags::TRANSFER_SRC | vk::ImageUsageFlags::TRANSFER_DST;
        let mut new_kept = Vec::new();
        for which in AoImage::ALL.into_iter().filter(|i| i.used_by(plan)) {
            let key = (which, plan.image_size(which.holds()));
            if !self.images.contains_key(&key) {
                let name = format!("{} {}×{}", which.name(), key.1 .0, key.1 .1);
                self.images.insert(key, Image::new(&self.device, &name, key.1 .0, key.1 .1, which.format(), storage)?);
                if which.kept() {
                    new_kept.push(which);
                }
            }
            // Rebound for every plan: a plan at another scale binds its own images.
            self.set.write(&[(which.binding(), Binding::StorageImage(&self.images[&key]))]);
        }
        // the G-buffer the AO passes read: the half-size one in a plan at half resolution
        match self.images.get(&(AoImage::HalfGbuffer, plan.ao_size())).filter(|_| AoImage::HalfGbuffer.used_by(plan)) {
            Some(half) => self.set.write(&[(layout::BINDING_GBUFFER, Binding::StorageImage(half))]),
            None => self.set.write(&[(layout::BINDING_GBUFFER, Binding::StorageImageViews(&[self.gbuffer_view]))]),
        }
        // The frame's recording never discards what carries over (the history), so its first
        // layout is set here, once; nothing reads it before a frame writes it (the block says
        // there is no history yet).
        if !new_kept.is_empty() {
            let cmd = self.device.command_buffer("history layout")?;
            cmd.begin()?;
            for which in new_kept {
                self.image(which, plan)?.discard(&cmd, ImageUse::ComputeAndTransferRead, ImageUse::ComputeStorage);
            }
            cmd.end()?;
            self.device.submit_and_wait(&cmd)?;
        }
        // The prefilters' images at the AO's size (a plan at half resolution has its own), rebound
        // for every plan: several may exist, and the set holds one of each.
        let ao_size = plan.ao_size();
        if plan.images().contains(PassImage::DepthMip) {
            if !self.depth_mip.contains_key(&ao_size) {
                let (w, h) = (depth_mip_base(ao_size.0), depth_mip_base(ao_size.1));
                let usage = vk::ImageUsageFlags::STORAGE | vk::ImageUsageFlags::SAMPLED;
                let name = format!("depth mip for {}×{}", ao_size.0, ao_size.1);
                self.depth_mip.insert(ao_size, Image::with_mips(&self.device, &name, w, h, DEPTH_MIP_FORMAT, usage, DEPTH_MIP_LEVELS)?);
            }
            let mip = &self.depth_mip[&ao_size];
            let views: Vec<vk::ImageView> = (0..DEPTH_MIP_LEVELS).map(|l| mip.level_view(l)).collect();
            self.set.write(&[(layout::BINDING_GBUFFER_MIP, Binding::SampledImage(mip)), (layout::BINDING_GBUFFER_LEVELS, Binding::StorageImageViews(&views))]);
        }
        if let Some(key @ (format, levels, layers, (w, h))) = tap_chain_key(plan) {
            if !self.tap_depth.contains_key(&key) {
                let usage = vk::ImageUsageFlags::STORAGE | vk::ImageUsageFlags::SAMPLED;
                let count = if levels { TAP_DEPTH_VIEWS as u32 } else { 1 };
                let name = format!("tap depth {format}{}{} for {}×{}", if levels { " with MIP levels" } else { "" }, if layers { " in layers" } else { "" }, ao_size.0, ao_size.1);
                let chain = Image::with_mips(&self.device, &name, w, h, tap_depth_format(format), usage, count)?;
                self.tap_depth.insert(key, chain);
            }
            let chain = &self.tap_depth[&key];
            let count = if levels { TAP_DEPTH_VIEWS as u32 } else { 1 };
            // the views past the chain's levels are never written (no dispatch for them)
            let views: Vec<vk::ImageView> = (0..TAP_DEPTH_VIEWS as u32).map(|l| chain.level_view(l.min(count - 1))).collect();
            self.set.write(&[(layout::BINDING_TAP_DEPTH, Binding::SampledImage(chain)), (layout::BINDING_TAP_DEPTH_LEVELS, Binding::StorageImageViews(&views))]);
        }
        Ok(())
    }

    /// `plan`'s image `which`, at the size the plan has it.
    fn image(&self, which: AoImage, plan: &Plan) -> Result<&Image> {
        self.images.get(&(which, plan.image_size(which.holds()))).ok_or_else(|| Error::Other(format!("{}: no plan that uses it was recorded", which.name())))
    }

    /// The pipeline of `spec`: its kernel's SPIR-V with the spec's constants (read as `KERNEL_*`
    /// in ao_common.glsl) and the workgroup (`SPEC_WORKGROUP_X/Y`).
    fn pipeline(&mut self, spec: KernelSpec) -> Result<vk::Pipeline> {
        if let Some(p) = self.kernels.get(&spec) {
            return Ok(p.raw);
        }
        let kernel = spec.kernel();
        let (name, words) = match self.spirv_overrides.get(&kernel) {
            Some(words) => (format!("{kernel:?} (replaced)").to_lowercase(), words.as_slice()),
            None => shaders::kernel(&spec)?,
        };
        let constants = spec.constants(self.workgroup);
        let named: Vec<String> = constants.iter().filter(|c| !c.name.starts_with("WORKGROUP")).map(|c| format!("{} {}", c.name.to_lowercase(), c.value)).collect();
        let label = format!("{name} {}", named.join(" "));
        let pairs: Vec<(u32, i32)> = constants.iter().map(|c| (c.id, c.value)).collect();
        let pipeline = ComputePipeline::specialised(&self.device, &label, &self.layout, words, &pairs)?;
        let raw = pipeline.raw;
        self.kernels.insert(spec, pipeline);
        Ok(raw)
    }

    /// Builds `kernel`'s pipelines from `words` from now on, for whatever technique a plan names
    /// and for floor twins too (the caller's SPIR-V must be what the plan needs), and destroys
    /// the pipelines of that kernel built so far: a plan prepared before must be prepared again
    /// before it is recorded (`Frame::replace_kernel_spirv` drops its plan for that reason).
    pub fn replace_spirv(&mut self, kernel: Kernel, words: Vec<u32>) {
        self.kernels.retain(|spec, _| spec.kernel() != kernel);
        self.spirv_overrides.insert(kernel, words);
    }

    /// The dispatches of a pass ([`Pass::dispatch_grid`]): one over the image for an AO pass;
    /// one a level for the prefilters, over that level.
    fn dispatches(&mut self, pass: &Pass) -> Result<Vec<Dispatch>> {
        pass.dispatch_grid(self.workgroup)
            .into_iter()
            .map(|(spec, groups)| Ok(Dispatch { pipeline: self.pipeline(spec)?, push: pass.push, groups }))
            .collect()
    }

    /// Makes a plan ready to record: allocates and binds its images, builds its pipelines,
    /// writes its frame table (so call only while no submission of an earlier recording is
    /// pending), and keeps each pass's dispatches for [`AoPasses::record`] and
    /// [`AoPasses::run_tiled`].
    pub fn prepare(&mut self, plan: Plan) -> Result<PreparedPlan> {
        self.ensure_images(&plan)?;
        let barriers = plan.barriers();
        let passes = plan
            .passes
            .iter()
            .zip(barriers)
            .map(|(p, barrier)| Ok(PreparedPass { id: p.id, barrier, dispatches: self.dispatches(p)? }))
            .collect::<Result<Vec<_>>>()?;
        self.frame_table.buffer.write(&plan.frames.dirs)?;
        Ok(PreparedPlan { plan, passes })
    }

    /// Every image bound in the set (the plan's, those an earlier plan allocated, and the
    /// placeholders), into GENERAL for the passes: a kernel's bindings are all bound, whichever
    /// its mode reads.
    fn record_layouts(&self, cmd: &CommandBuffer, plan: &Plan) -> Result<()> {
        for which in AoImage::ALL.into_iter().filter(|i| i.used_by(plan)) {
            self.image(which, plan)?;
        }
        // every image but the history, which carries over from frame to frame
        let used: Vec<&Image> = self.images.iter().filter(|((which, _), _)| !which.kept()).map(|(_, image)| image).collect();
        // every MIP and chain: the set binds the last one prepared, whether this plan reads it or not
        let (mip, taps) = (self.depth_mip.values(), self.tap_depth.values());
        for img in used.into_iter().chain(mip).chain(taps).chain(&self.placeholders) {
            // the previous frame's passes and readbacks may still read it
            img.discard(cmd, ImageUse::ComputeAndTransferRead, ImageUse::ComputeStorage);
        }
        Ok(())
    }

    /// Records one pass, within a label named after it: its dispatches (of an AO pass, only the
    /// workgroup rows `band`, where given), and after the accumulation its copies.
    fn record_pass(&self, cmd: &CommandBuffer, plan: &Plan, pass: &PreparedPass, band: Option<std::ops::Range<u32>>) -> Result<()> {
        cmd.begin_label(pass.id.name());
        for dispatch in &pass.dispatches {
            let rows = band.clone().filter(|_| pass.dispatches.len() == 1).unwrap_or(0..dispatch.groups[1]);
            cmd.dispatch_compute(dispatch.pipeline, &self.layout, &self.set, dispatch.push.as_bytes(), dispatch.groups[0], rows);
        }
        if pass.id == PassId::AoAccumulate {
            self.record_history_copies(cmd, plan)?;
        }
        cmd.end_label();
        Ok(())
    }

    /// Records the plan's passes after the G-buffer pass, a timestamp after each, a barrier
    /// before each that needs one. The plan must be the last one prepared (its frame table is the
    /// one in place).
    pub fn record(&self, cmd: &CommandBuffer, prepared: &PreparedPlan, stamps: &mut StampWriter) -> Result<()> {
        self.record_layouts(cmd, &prepared.plan)?;
        for pass in &prepared.passes {
            if pass.barrier {
                cmd.compute_to_compute();
            }
            self.record_pass(cmd, &prepared.plan, pass, None)?;
            stamps.stamp(cmd, pass.id)?;
        }
        Ok(())
    }

    /// After the accumulation: this frame's (A, c) into the history and its G-buffer into the
    /// previous G-buffer, for the next frame; and where the blur follows, the accumulated AO
    /// into the unblurred AO's image, which the blur reads.
    fn record_history_copies(&self, cmd: &CommandBuffer, plan: &Plan) -> Result<()> {
        use crate::vk::{copy_image, transition_raw};
        use ImageUse::{ComputeAndTransferRead, ComputeRead, ComputeStorage, TransferDst, TransferSrc, Written};
        let image = |which| self.image(which, plan);
        let (history_out, history, previous) = (image(AoImage::HistoryOut)?, image(AoImage::History)?, image(AoImage::PrevGbuffer)?);
        let blur_follows = plan.output() == PassImage::Ao;
        let (temporal, raw) = (image(AoImage::Temporal)?, image(AoImage::Raw)?);
        // The accumulation wrote these and read the history and the previous G-buffer, which the
        // copies overwrite whole.
        history_out.transition(cmd, Written, TransferSrc);
        history.discard(cmd, ComputeRead, TransferDst);
        transition_raw(&self.device, cmd, self.gbuffer, ComputeAndTransferRead, TransferSrc, false);
        previous.discard(cmd, ComputeRead, TransferDst);
        history_out.copy_to_image(cmd, history);
        copy_image(&self.device, cmd, (self.gbuffer, vk::ImageAspectFlags::COLOR), (previous.raw, vk::ImageAspectFlags::COLOR), self.size);
        if blur_follows {
            temporal.transition(cmd, Written, TransferSrc);
            raw.discard(cmd, ComputeStorage, TransferDst);
            temporal.copy_to_image(cmd, raw);
            temporal.transition(cmd, TransferSrc, Written);
            raw.transition(cmd, TransferDst, ComputeStorage);
        }
        // back to GENERAL, for the blur, the next frame and the readbacks
        history_out.transition(cmd, TransferSrc, Written);
        history.transition(cmd, TransferDst, ComputeRead);
        transition_raw(&self.device, cmd, self.gbuffer, TransferSrc, ComputeAndTransferRead, false);
        previous.transition(cmd, TransferDst, ComputeRead);
        Ok(())
    }

    /// Writes the accumulation's per-frame block. Call only while no submission is pending.
    pub fn set_reprojection(&self, block: &ReprojectionBlock) -> Result<()> {
        self.reprojection.borrow_mut().write(std::slice::from_ref(block))
    }

    /// Rewrites the frame table (another frame of the sequence) without touching the pipelines.
    /// Call only while no submission is pending.
    pub fn write_frame_table(&mut self, frames: &crate::ao::pattern::FrameTable) -> Result<()> {
        self.frame_table.buffer.write(&frames.dirs)
    }

    /// The accumulated (A, c) of the last run frame of `plan`.
    pub fn history(&self, plan: &Plan) -> Result<&Image> {
        self.image(AoImage::HistoryOut, plan)
    }

    /// Runs the plan's passes (after a G-buffer pass that has run) as submissions of their own,
    /// each AO pass split into bands of workgroup rows so that no submission runs much past
    /// `budget` on this device, as a GPU's watchdog requires: the first band is one row, and
    /// each next band as many rows as the budget allows at the rate the band before it ran.
    /// (The depth MIP's levels, small, run as one band.) `progress` hears (pass, rows done,
    /// rows) after every band. Returns each pass's GPU time, its bands' sum, where the device has
    /// timestamps. The images come out as [`AoPasses::record`]'s do; the plan must be the last
    /// one prepared.
    pub fn run_tiled(
        &self,
        cmd: &CommandBuffer,
        stamps: Option<&TimestampPool>,
        prepared: &PreparedPlan,
        budget: Duration,
        progress: &mut dyn FnMut(PassId, u32, u32),
    ) -> Result<Vec<PassTiming>> {
        if prepared.plan.accumulates() {
            return Err(Error::InvalidParameter("an accumulating plan runs whole (Frame::run), not in bands".into()));
        }
        let mut timings = Vec::new();
        let mut first_band = true;
        for pass in &prepared.passes {
            let banded = pass.dispatches.len() == 1;
            let rows = if banded { pass.dispatches[0].groups[1] } else { 1 };
            let (mut done, mut band_rows, mut gpu_ms) = (0, 1, stamps.map(|_| 0.0));
            while done < rows {
                let band = done..(done + band_rows).min(rows);
                cmd.begin()?;
                if first_band {
                    self.record_layouts(cmd, &prepared.plan)?;
                    first_band = false;
                }
                let mut stamp = StampWriter::begin(stamps, cmd);
                // the previous submissions' writes (the G-buffer, earlier passes and bands) → this band
                cmd.compute_to_compute();
                self.record_pass(cmd, &prepared.plan, pass, Some(band.clone()))?;
                stamp.stamp(cmd, pass.id)?;
                cmd.end()?;
                let start = Instant::now();
                let band_timing = FrameTimings::run(&self.device, cmd, stamps, &stamp.passes)?;
                let per_row = start.elapsed().as_secs_f64() / band.len() as f64;
                if let (Some(ms), Some(band_ms)) = (gpu_ms.as_mut(), band_timing.sum_ms(|_| true)) {
                    *ms += band_ms;
                }
                done = band.end;
                progress(pass.id, done, rows);
                band_rows = ((budget.as_secs_f64() / per_row.max(1e-9)) as u32).clamp(1, (rows - done).max(1));
            }
            timings.push(PassTiming { pass: pass.id, gpu_ms });
        }
        Ok(timings)
    }

    /// The plan's final AO image: blurred where it blurs, upsampled at half resolution.
    pub fn output(&self, plan: &Plan) -> Result<&Image> {
        let which = match plan.output() {
            PassImage::Ao => AoImage::Blurred,
            PassImage::AoTemporal => AoImage::Temporal,
            PassImage::AoUpsampled => AoImage::Upsampled,
            _ => AoImage::Raw,
        };
        self.image(which, plan)
    }

    /// The plan's final bent normal image (blurred where it blurs), when it computes one.
    pub fn bent(&self, plan: &Plan) -> Result<&Image> {
        let which = match plan.bent_output() {
            Some(PassImage::Bent) => AoImage::Bent,
            Some(_) => AoImage::BentRaw,
            None => return Err(Error::Other("the plan computes no bent normal (--bent-normals)".into())),
        };
        self.image(which, plan)
    }

    /// The half-size G-buffer of a plan at `--ao-scale 1/2` (ao_downsample.comp's).
    pub fn half_gbuffer(&self, plan: &Plan) -> Result<&Image> {
        self.image(AoImage::HalfGbuffer, plan)
    }

    /// The unblurred AO of `plan` (at the AO's size: half the G-buffer's at `--ao-scale 1/2`).
    pub fn raw(&self, plan: &Plan) -> Result<&Image> {
        self.image(AoImage::Raw, plan)
    }

    /// Device memory a plan's AO passes use: the images it reads and writes, and its frame table.
    pub fn plan_memory_bytes(&self, plan: &Plan) -> u64 {
        let table = (plan.frames.dirs.len() * 8) as u64;
        let images: u64 = AoImage::ALL.into_iter().filter(|i| i.used_by(plan)).filter_map(|i| self.image(i, plan).ok()).map(|i| i.memory_bytes).sum();
        let mip = self.depth_mip.get(&plan.ao_size()).filter(|_| plan.images().contains(PassImage::DepthMip)).map_or(0, |m| m.memory_bytes);
        let block = if plan.accumulates() { std::mem::size_of::<ReprojectionBlock>() as u64 } else { 0 };
        let taps = tap_chain_key(plan).and_then(|key| self.tap_depth.get(&key)).map_or(0, |t| t.memory_bytes);
        table + images + mip + block + taps
    }

    /// The part of [`AoPasses::plan_memory_bytes`] the accumulation adds: its output, the
    /// history read and written, the previous G-buffer and the per-frame block.
    pub fn temporal_memory_bytes(&self, plan: &Plan) -> u64 {
        if !plan.accumulates() {
            return 0;
        }
        let images: u64 = [AoImage::Temporal, AoImage::History, AoImage::HistoryOut, AoImage::PrevGbuffer].into_iter().filter_map(|i| self.image(i, plan).ok()).map(|i| i.memory_bytes).sum();
        images + std::mem::size_of::<ReprojectionBlock>() as u64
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
