//! The passes of each variant, as data. A pass is one value: its kernel in a typed mode with the
//! specialisation constants it is built with ([`KernelSpec`], also the pipeline's key), its
//! per-dispatch push block ([`AoPush`]) and the images it reads and writes ([`Pass::reads`],
//! [`Pass::writes`]). The GPU frame records this plan and the CPU twin executes the very same
//! plan; image allocation, barriers, the twin's output routing and the taps per pixel all follow
//! from the passes' declarations, so the two cannot drift apart in anything but the kernels'
//! arithmetic.

use super::pattern::FrameTable;
use super::technique::{AoParams, AoScale, BlurKind, Downsample, EstimatorKind, TapDepth, TapLayout, Technique, Upsample, Variant};
use super::{Intrinsics, PassId};

/// The push constants of every AO kernel (`AoPush` in glsl/include/ao_common.glsl): what varies
/// from dispatch to dispatch of one pipeline. Everything a kernel's code paths or loop counts
/// depend on is a specialisation constant instead ([`KernelSpec`]).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct AoPush {
    pub size: [i32; 2],
    pub principal: [f32; 2],
    pub inv_focal: f32,
    pub radius: f32,
    pub step_scale: f32,
    pub weight_sigma: f32,
    /// [`TAP_LAYOUT_WORLD`] or [`TAP_LAYOUT_PIXEL`].
    pub tap_layout: i32,
    /// T: the slab thickness of the visibility-bitmask estimator (estimator_vb.glsl), in
    /// view-space units; the other estimators do not read it.
    pub thickness: f32,
}

// The kernels' mode values: build.rs's `MODES` table, shared with the GLSL through
// ao_layout.glsl. Only `Mode::value` and `TapDepth`'s value below read them.
use super::layout::{
    ACCUMULATE_ADAPTIVE, ACCUMULATE_CATMULL_ROM, ACCUMULATE_CLAMP, ACCUMULATE_FOOTPRINT, ACCUMULATE_READS_BLURRED, ACCUMULATE_VARIANCE_CLIP, BLUR_BILATERAL, BLUR_BOX, BLUR_X, BLUR_Y, CROSS_NAIVE, CROSS_POLAR, DOWNSAMPLE_CHECKER, DOWNSAMPLE_FARTHEST,
    DOWNSAMPLE_NEAREST, LINE_AO, LINE_OCC, LINE_SUMS, UPSAMPLE_JOINT, UPSAMPLE_READS_BLURRED,
    LINE_SUMS_AND_NEAR, TAP_DEPTH_GBUFFER, TAP_DEPTH_R16F, TAP_DEPTH_R32F, TAP_LAYOUT_PIXEL, TAP_LAYOUT_WORLD, TRANSPORT_NAIVE, TRANSPORT_POLAR,
    TRANSPORT_SEPARABLE, TRANSPORT_WHOLE_LINES,
};

/// Levels of the depth MIP beyond the G-buffer: a tap at d ≥ 2^(LOG_OFFSET + 1) px reads level
/// ⌊log2 d⌋ − LOG_OFFSET (build.rs's `DEPTH_MIP` table).
pub const DEPTH_MIP_LEVELS: u32 = super::layout::DEPTH_MIP_LEVELS;

impl AoPush {
    /// The push-constant bytes (`Pod` checks at compile time that the struct has no padding).
    pub fn as_bytes(&self) -> &[u8] {
        bytemuck::bytes_of(self)
    }

    /// Every field as (name, byte offset, GLSL type, value), in the block's order: what an
    /// engine must push (`sepao shaders` writes it into each kernel's header).
    pub fn fields(&self) -> Vec<(&'static str, usize, &'static str, String)> {
        use std::mem::offset_of;
        vec![
            ("size", offset_of!(AoPush, size), "ivec2", format!("({}, {})", self.size[0], self.size[1])),
            ("principal", offset_of!(AoPush, principal), "vec2", format!("({:?}, {:?})", self.principal[0], self.principal[1])),
            ("inv_focal", offset_of!(AoPush, inv_focal), "float", format!("{:?}", self.inv_focal)),
            ("radius", offset_of!(AoPush, radius), "float", format!("{:?}", self.radius)),
            ("step_scale", offset_of!(AoPush, step_scale), "float", format!("{:?}", self.step_scale)),
            ("weight_sigma", offset_of!(AoPush, weight_sigma), "float", format!("{:?}", self.weight_sigma)),
            ("tap_layout", offset_of!(AoPush, tap_layout), "int", self.tap_layout.to_string()),
            ("thickness", offset_of!(AoPush, thickness), "float", format!("{:?}", self.thickness)),
        ]
    }
}

/// A compute kernel of the AO machinery: which SPIR-V a pass runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Kernel {
    /// ao_full.comp: the k² reference.
    Full,
    /// ao_line.comp: one line of taps (pass 1, single-axis).
    Line,
    /// ao_transport.comp: pass 2, own y line plus neighbours' pass-1 results.
    Transport,
    /// ao_cross.comp: the pixel's own two lines in one pass (the cross forms).
    Cross,
    /// ao_blur.comp: the blurs (whole window, x, y, or box).
    Blur,
    /// depth_mip.comp: the depth MIP's prefilter, a dispatch for each level.
    DepthMip,
    /// ao_accumulate.comp: this frame's AO into the reprojected history (src/ao/temporal.rs).
    Accumulate,
    /// tap_depth.comp: the compact taps' depth chain, a dispatch for level 0 and each MIP level,
    /// r32f or r16f.
    TapDepth,
    /// ao_downsample.comp: the half-size G-buffer (`--ao-scale 1/2`).
    Downsample,
    /// ao_upsample.comp: the half-size AO to full size.
    Upsample,
}

impl Kernel {
    /// The blur, the prefilters and the accumulation serve every technique: one SPIR-V each,
    /// and no floor twin.
    pub fn is_shared(self) -> bool {
        matches!(self, Kernel::Blur | Kernel::DepthMip | Kernel::Accumulate | Kernel::TapDepth | Kernel::Downsample | Kernel::Upsample)
    }

    /// The per-technique kernels, each built also as its floor twin (`ESTIMATOR_FLOOR`).
    pub fn has_floor_twin(self) -> bool {
        !self.is_shared()
    }

    /// Whether the kernel walks the estimator's taps (and so reads the frame table and the tap
    /// depths).
    pub fn walks_taps(self) -> bool {
        matches!(self, Kernel::Full | Kernel::Line | Kernel::Transport | Kernel::Cross)
    }
}

/// What a pass-1 line writes (ao_line.comp).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum LineOutput {
    /// The line's AO (the single-axis forms), into `AO_RAW`.
    Ao,
    /// The line's OCC, which pass 2 reads at its neighbours, into `OCC_LINE`.
    Occ,
    /// The line's polar-weighted sums, into `LINE_SUMS`.
    Sums,
    /// The sums, and the occupancy of the line's three middle taps into `OCC_LINE` (the cell
    /// transport).
    SumsAndNear,
}

/// How pass 2 (ao_transport.comp) combines its own y line with pass 1's results.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum TransportMode {
    /// The paper's method as rebuilt: the cell transport (weighted sums), or two adjacent lines.
    Separable,
    /// The mean of the pixel's own two lines.
    Naive,
    /// The pixel's own two lines, polar-weighted, one ratio of sums.
    Polar,
    /// Each neighbour's whole line stands for a row of the window.
    WholeLines,
}

/// How ao_cross.comp combines the pixel's own two lines.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum CrossMode {
    /// The mean of the two lines' OCC.
    Naive,
    /// Polar-weighted, one ratio of sums (weighted-sum estimators).
    Polar,
}

/// One pass of a blur (ao_blur.comp).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum BlurStep {
    /// The geometry-aware blur over the whole window.
    Bilateral,
    /// The geometry-aware blur along x, into `AO_BLUR_X`.
    X,
    /// Along y, from `AO_BLUR_X`.
    Y,
    /// The window's box weights alone, background excluded.
    Box,
}

/// A kernel and its mode: which code path of which kernel a pass runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Mode {
    Full,
    Line(LineOutput),
    Transport(TransportMode),
    Cross(CrossMode),
    Blur(BlurStep),
    /// The depth MIP's level `level` (1 … L).
    DepthMip { level: u32 },
    /// The compact chain's level `level` (0 … L).
    TapDepth { level: u32 },
    /// The accumulation; it reads the blurred AO (the blur runs before it) or the unblurred, and
    /// reads, bounds, rejects and weighs the history as its accumulator chooses.
    Accumulate { blurred_input: bool, accumulator: super::temporal::Accumulator },
    /// The half-size G-buffer, by its rule.
    Downsample(Downsample),
    /// The half-size AO to full size: the blurred or the unblurred, by the joint weights or the
    /// bilinear alone.
    Upsample { blurred_input: bool, filter: Upsample },
}

impl Mode {
    pub fn kernel(self) -> Kernel {
        match self {
            Mode::Full => Kernel::Full,
            Mode::Line(_) => Kernel::Line,
            Mode::Transport(_) => Kernel::Transport,
            Mode::Cross(_) => Kernel::Cross,
            Mode::Blur(_) => Kernel::Blur,
            Mode::DepthMip { .. } => Kernel::DepthMip,
            Mode::TapDepth { .. } => Kernel::TapDepth,
            Mode::Accumulate { .. } => Kernel::Accumulate,
            Mode::Downsample(_) => Kernel::Downsample,
            Mode::Upsample { .. } => Kernel::Upsample,
        }
    }

    /// `SPEC_MODE`'s value, in the terms of build.rs's `MODES` table that each kernel's GLSL
    /// reads (`KERNEL_MODE`): the one place the typed modes become the kernels' integers.
    pub fn value(self) -> i32 {
        let bit = |on: bool, bit: i32| if on { bit } else { 0 };
        match self {
            Mode::Full => 0,
            Mode::Line(LineOutput::Ao) => LINE_AO,
            Mode::Line(LineOutput::Occ) => LINE_OCC,
            Mode::Line(LineOutput::Sums) => LINE_SUMS,
            Mode::Line(LineOutput::SumsAndNear) => LINE_SUMS_AND_NEAR,
            Mode::Transport(TransportMode::Separable) => TRANSPORT_SEPARABLE,
            Mode::Transport(TransportMode::Naive) => TRANSPORT_NAIVE,
            Mode::Transport(TransportMode::Polar) => TRANSPORT_POLAR,
            Mode::Transport(TransportMode::WholeLines) => TRANSPORT_WHOLE_LINES,
            Mode::Cross(CrossMode::Naive) => CROSS_NAIVE,
            Mode::Cross(CrossMode::Polar) => CROSS_POLAR,
            Mode::Blur(BlurStep::Bilateral) => BLUR_BILATERAL,
            Mode::Blur(BlurStep::X) => BLUR_X,
            Mode::Blur(BlurStep::Y) => BLUR_Y,
            Mode::Blur(BlurStep::Box) => BLUR_BOX,
            Mode::DepthMip { level } | Mode::TapDepth { level } => level as i32,
            Mode::Accumulate { blurred_input, accumulator: a } => {
                use super::temporal::{HistoryBlend, HistoryClip, HistoryFilter, Rejection};
                bit(blurred_input, ACCUMULATE_READS_BLURRED)
                    | bit(a.clip == HistoryClip::Minmax, ACCUMULATE_CLAMP)
                    | bit(a.clip == HistoryClip::Variance, ACCUMULATE_VARIANCE_CLIP)
                    | bit(a.filter == HistoryFilter::CatmullRom, ACCUMULATE_CATMULL_ROM)
                    | bit(a.rejection == Rejection::Footprint, ACCUMULATE_FOOTPRINT)
                    | bit(a.blend == HistoryBlend::Adaptive, ACCUMULATE_ADAPTIVE)
            }
            Mode::Downsample(Downsample::Nearest) => DOWNSAMPLE_NEAREST,
            Mode::Downsample(Downsample::Farthest) => DOWNSAMPLE_FARTHEST,
            Mode::Downsample(Downsample::Checker) => DOWNSAMPLE_CHECKER,
            Mode::Upsample { blurred_input, filter } => bit(blurred_input, UPSAMPLE_READS_BLURRED) | bit(filter == Upsample::Joint, UPSAMPLE_JOINT),
        }
    }
}

impl Mode {
    /// Whether the kernel's lines in this mode are polar: each tap weighted by its distance
    /// |t| from P (the polar area element), the centre tap left out (it weighs nothing), the
    /// lines summed as one ratio. The polar forms' passes of a weighted-sum estimator (Crytek,
    /// VO): pass 1 writing its sums, the polar cross, the cell transport and the two-pass polar
    /// cross's pass 2. The GLSL kernels decide the same from their `KERNEL_MODE`.
    pub fn walks_polar(self, kind: EstimatorKind) -> bool {
        kind.weighted_sums
            && matches!(
                self,
                Mode::Line(LineOutput::Sums | LineOutput::SumsAndNear) | Mode::Cross(CrossMode::Polar) | Mode::Transport(TransportMode::Separable | TransportMode::Polar)
            )
    }
}

impl TapDepth {
    /// `SPEC_TAP_DEPTH`'s value: `TAP_DEPTH_*` of build.rs's `MODES` table.
    pub fn value(self) -> i32 {
        match self {
            TapDepth::Gbuffer => TAP_DEPTH_GBUFFER,
            TapDepth::R32f => TAP_DEPTH_R32F,
            TapDepth::R16f => TAP_DEPTH_R16F,
        }
    }
}

/// One specialisation constant: its id (build.rs's `SPEC_IDS`), its name there, its value.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SpecConstant {
    pub id: u32,
    pub name: &'static str,
    pub value: i32,
}

/// What a pipeline is built from: the kernel in its mode, the estimator it is compiled with,
/// and the specialisation constants (ao_common.glsl's `KERNEL_*`), so that each configuration
/// compiles only its own code path, with known loop trip counts. The pipelines are keyed on it;
/// [`KernelSpec::keeping_what_its_kernel_reads`] sets the rest to its default, so one pipeline of
/// each shared kernel serves every plan.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct KernelSpec {
    pub mode: Mode,
    /// The estimator the kernel is compiled with (`ESTIMATOR_*`); `None` for a shared kernel.
    pub technique: Option<Technique>,
    /// The floor twin (`ESTIMATOR_FLOOR`); never for a shared kernel.
    pub floor: bool,
    /// h: steps per half-line.
    pub half_taps: u32,
    /// Directions per pattern cell in the frame table.
    pub dir_count: u32,
    /// m: the interleaved pattern is m × m pixels (the blur's window too).
    pub pattern: u32,
    /// L: the depth MIP levels the taps may read, 0 = none.
    pub mip_levels: u32,
    /// What the taps read (an AO kernel), or which chain the compact prefilter writes.
    pub tap_depth: TapDepth,
    /// The taps deinterleaved: each on its pixel's layer of the pattern, read from the compact
    /// chain's layers (`TAP_DEPTH_LAYERS`, ao_common.glsl); the prefilter writes the layers.
    pub deinterleave: bool,
    /// The AO kernels write the bent normal beside the AO and the blur filters it
    /// (`SPEC_BENT`, glsl/include/bent.glsl): only for an estimator with a bent normal.
    pub bent: bool,
}

impl KernelSpec {
    /// The spec with what its mode's kernel does not read set to its default: the blur keeps
    /// its mode and pattern, the depth MIP and the accumulation their mode, the compact
    /// prefilter its mode and format; the AO kernels everything (a spec is written with every
    /// field named, then trimmed by this).
    pub fn keeping_what_its_kernel_reads(self) -> KernelSpec {
        let shared = KernelSpec { mode: self.mode, technique: None, floor: false, half_taps: 0, dir_count: 0, pattern: 0, mip_levels: 0, tap_depth: TapDepth::Gbuffer, deinterleave: false, bent: false };
        match self.kernel() {
            Kernel::Full | Kernel::Line | Kernel::Transport | Kernel::Cross => self,
            Kernel::Blur => KernelSpec { pattern: self.pattern, bent: self.bent, ..shared },
            // the layers' tiles depend on the pattern
            Kernel::TapDepth if self.deinterleave => KernelSpec { tap_depth: self.tap_depth, deinterleave: true, pattern: self.pattern, ..shared },
            Kernel::TapDepth => KernelSpec { tap_depth: self.tap_depth, ..shared },
            Kernel::DepthMip | Kernel::Accumulate | Kernel::Downsample | Kernel::Upsample => shared,
        }
    }

    pub fn kernel(&self) -> Kernel {
        self.mode.kernel()
    }

    /// The same kernel at another level (a prefilter's dispatches).
    pub fn at_level(self, level: u32) -> KernelSpec {
        let mode = match self.mode {
            Mode::DepthMip { .. } => Mode::DepthMip { level },
            Mode::TapDepth { .. } => Mode::TapDepth { level },
            other => other,
        };
        KernelSpec { mode, ..self }
    }

    /// The specialisation constants, by name, with the device's workgroup: every `SPEC_*` id of
    /// build.rs's table, in id order.
    pub fn constants(&self, workgroup: [u32; 2]) -> Vec<SpecConstant> {
        use super::layout::*;
        let c = |id, name, value: u32| SpecConstant { id, name, value: value as i32 };
        let mut all = vec![
            SpecConstant { id: SPEC_MODE, name: "MODE", value: self.mode.value() },
            c(SPEC_HALF_TAPS, "HALF_TAPS", self.half_taps),
            c(SPEC_DIR_COUNT, "DIR_COUNT", self.dir_count),
            c(SPEC_PATTERN, "PATTERN", self.pattern),
            c(SPEC_WORKGROUP_X, "WORKGROUP_X", workgroup[0]),
            c(SPEC_WORKGROUP_Y, "WORKGROUP_Y", workgroup[1]),
            c(SPEC_MIP_LEVELS, "MIP_LEVELS", self.mip_levels),
            SpecConstant { id: SPEC_TAP_DEPTH, name: "TAP_DEPTH", value: self.tap_depth.value() | if self.deinterleave { TAP_DEPTH_LAYERS } else { 0 } },
            c(SPEC_BENT, "BENT", u32::from(self.bent)),
        ];
        all.sort_by_key(|s| s.id);
        all
    }

    /// The images a pass of this spec reads besides the G-buffer and the frame table, and those
    /// it writes: what the kernel's GLSL touches in this mode (ao_transport.comp: the polar forms
    /// read pass 1's sums, the cell transport its near occupancy too, every other form pass 1's
    /// OCC; a tap-walking kernel reads its taps from the compact chain, which holds the MIP's
    /// levels too, or through the depth MIP).
    fn images(&self) -> (Images, Images) {
        use PassImage::*;
        let weighted = self.technique.is_some_and(|t| t.weighted_sums());
        let (mut reads, writes) = match self.mode {
            Mode::Full | Mode::Cross(_) => (Images::of(&[]), Images::of(&[AoRaw])),
            Mode::Line(LineOutput::Ao) => (Images::of(&[]), Images::of(&[AoRaw])),
            Mode::Line(LineOutput::Occ) => (Images::of(&[]), Images::of(&[OccLine])),
            Mode::Line(LineOutput::Sums) => (Images::of(&[]), Images::of(&[LineSums])),
            Mode::Line(LineOutput::SumsAndNear) => (Images::of(&[]), Images::of(&[OccLine, LineSums])),
            Mode::Transport(TransportMode::Separable) if weighted => (Images::of(&[LineSums, OccLine]), Images::of(&[AoRaw])),
            Mode::Transport(TransportMode::Polar) if weighted => (Images::of(&[LineSums]), Images::of(&[AoRaw])),
            Mode::Transport(_) => (Images::of(&[OccLine]), Images::of(&[AoRaw])),
            Mode::Blur(BlurStep::X) => (Images::of(&[AoRaw]), Images::of(&[AoBlurX])),
            Mode::Blur(BlurStep::Y) => (Images::of(&[AoBlurX]), Images::of(&[Ao])),
            Mode::Blur(_) => (Images::of(&[AoRaw]), Images::of(&[Ao])),
            Mode::DepthMip { .. } => (Images::of(&[]), Images::of(&[DepthMip])),
            Mode::TapDepth { .. } => (Images::of(&[]), Images::of(&[TapDepth])),
            Mode::Accumulate { blurred_input, .. } => {
                (Images::of(&[if blurred_input { Ao } else { AoRaw }, History, PrevGbuffer]), Images::of(&[AoTemporal, History]))
            }
            Mode::Downsample(_) => (Images::of(&[]), Images::of(&[HalfGbuffer])),
            Mode::Upsample { blurred_input, .. } => (Images::of(&[if blurred_input { Ao } else { AoRaw }, HalfGbuffer]), Images::of(&[AoUpsampled])),
        };
        // the bent normal beside the AO (bent.glsl): pass 1's line vector where it writes its
        // OCC, the normalised one where a pass writes the AO, the blur's as the AO's
        let mut writes = writes;
        if self.bent {
            match self.mode {
                Mode::Line(LineOutput::Occ) => writes.push(BentLine),
                Mode::Full | Mode::Cross(_) | Mode::Line(LineOutput::Ao) => writes.push(BentRaw),
                Mode::Transport(_) => {
                    reads.push(BentLine);
                    writes.push(BentRaw);
                }
                Mode::Blur(BlurStep::X) => {
                    reads.push(BentRaw);
                    writes.push(BentBlurX);
                }
                Mode::Blur(BlurStep::Y) => {
                    reads.push(BentBlurX);
                    writes.push(Bent);
                }
                Mode::Blur(_) => {
                    reads.push(BentRaw);
                    writes.push(Bent);
                }
                _ => {}
            }
        }
        if self.kernel().walks_taps() && self.tap_depth != super::technique::TapDepth::Gbuffer {
            reads.push(TapDepth);
        } else if self.kernel().walks_taps() && self.mip_levels > 0 {
            reads.push(DepthMip);
        }
        (reads, writes)
    }
}

/// An image a pass reads or writes, besides the G-buffer and the frame table that every AO pass
/// reads; named as its binding in build.rs's table.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum PassImage {
    /// `OCC_LINE`: pass 1's OCC, or its near occupancy (r32f).
    OccLine,
    /// `LINE_SUMS`: pass 1's polar-weighted sums (rg32f).
    LineSums,
    /// `AO_RAW`: the unblurred AO.
    #[default]
    AoRaw,
    /// `AO`: the blurred AO.
    Ao,
    /// `AO_BLUR_X`: the separable blur's x pass.
    AoBlurX,
    /// `GBUFFER_MIP` / `GBUFFER_LEVELS`: the depth MIP.
    DepthMip,
    /// `AO_TEMPORAL`: the accumulated AO.
    AoTemporal,
    /// `HISTORY` / `HISTORY_OUT`: the accumulated AO and its frame count, (A, c) (rg32f); read
    /// as the previous frame's, written as this frame's.
    History,
    /// `PREV_GBUFFER`: the previous frame's G-buffer, which the history is checked against.
    PrevGbuffer,
    /// `TAP_DEPTH` / `TAP_DEPTH_LEVELS`: the compact taps' depth chain.
    TapDepth,
    /// `GBUFFER_HALF` / `GBUFFER` at `--ao-scale 1/2`: the half-size G-buffer the downsample
    /// writes, which every later AO pass reads where it reads its G-buffer.
    HalfGbuffer,
    /// `AO_UPSAMPLED`: the half-size AO brought to full size.
    AoUpsampled,
    /// `BENT_LINE`: pass 1's line's bent normal, unnormalised (rgba32f).
    BentLine,
    /// `BENT_RAW`: the unblurred bent normal, view space, unit (rgba16f).
    BentRaw,
    /// `BENT`: the blurred bent normal (rgba16f).
    Bent,
    /// `BENT_BLUR_X`: the separable blur's x pass of the bent normal (rgba16f).
    BentBlurX,
}

impl PassImage {
    pub const ALL: [PassImage; 16] = [
        PassImage::OccLine,
        PassImage::LineSums,
        PassImage::AoRaw,
        PassImage::Ao,
        PassImage::AoBlurX,
        PassImage::DepthMip,
        PassImage::AoTemporal,
        PassImage::History,
        PassImage::PrevGbuffer,
        PassImage::TapDepth,
        PassImage::HalfGbuffer,
        PassImage::AoUpsampled,
        PassImage::BentLine,
        PassImage::BentRaw,
        PassImage::Bent,
        PassImage::BentBlurX,
    ];

    /// The binding's name in build.rs's table, where the image is written or read (the depth
    /// MIP is written through its levels' storage views and read as one sampled image).
    pub fn binding_name(self, written: bool) -> &'static str {
        match self {
            PassImage::OccLine => "OCC_LINE",
            PassImage::LineSums => "LINE_SUMS",
            PassImage::AoRaw => "AO_RAW",
            PassImage::Ao => "AO",
            PassImage::AoBlurX => "AO_BLUR_X",
            PassImage::DepthMip if written => "GBUFFER_LEVELS",
            PassImage::DepthMip => "GBUFFER_MIP",
            PassImage::AoTemporal => "AO_TEMPORAL",
            PassImage::History if written => "HISTORY_OUT",
            PassImage::History => "HISTORY",
            PassImage::PrevGbuffer => "PREV_GBUFFER",
            PassImage::TapDepth if written => "TAP_DEPTH_LEVELS",
            PassImage::TapDepth => "TAP_DEPTH",
            PassImage::HalfGbuffer if written => "GBUFFER_HALF",
            PassImage::HalfGbuffer => "GBUFFER",
            PassImage::AoUpsampled => "AO_UPSAMPLED",
            PassImage::BentLine => "BENT_LINE",
            PassImage::BentRaw => "BENT_RAW",
            PassImage::Bent => "BENT",
            PassImage::BentBlurX => "BENT_BLUR_X",
        }
    }
}

/// A short list of images, in the order declared (a pass touches at most four).
#[derive(Clone, Copy, PartialEq, Eq)]
pub struct Images {
    list: [PassImage; 5],
    len: usize,
}

impl Images {
    fn of(images: &[PassImage]) -> Images {
        let mut list = Images { list: [PassImage::AoRaw; 5], len: 0 };
        for &image in images {
            list.push(image);
        }
        list
    }

    fn push(&mut self, image: PassImage) {
        self.list[self.len] = image;
        self.len += 1;
    }

    pub fn as_slice(&self) -> &[PassImage] {
        &self.list[..self.len]
    }

    pub fn contains(&self, image: PassImage) -> bool {
        self.as_slice().contains(&image)
    }
}

impl std::fmt::Debug for Images {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_list().entries(self.as_slice()).finish()
    }
}

/// One pass of a plan: what it runs, what it pushes, what it reads and writes.
#[derive(Clone, Copy, Debug)]
pub struct Pass {
    pub id: PassId,
    /// The kernel, its mode and its specialisation constants: the pipeline (for a prefilter, its
    /// first level's).
    pub spec: KernelSpec,
    pub push: AoPush,
    reads: Images,
    writes: Images,
    /// The prefilters' last level: one dispatch a level from the spec's level to it.
    last_level: u32,
}

impl Pass {
    /// A pass of `spec`, whose reads and writes are its kernel's in that mode.
    pub fn new(id: PassId, spec: KernelSpec, push: AoPush) -> Pass {
        let (reads, writes) = spec.images();
        let last_level = match spec.mode {
            Mode::DepthMip { level } | Mode::TapDepth { level } => level,
            _ => 0,
        };
        Pass { id, spec, push, reads, writes, last_level }
    }

    /// A prefilter pass over the levels `first..=last` (the spec keeps only what the kernel reads,
    /// so the levels are the pass's).
    fn prefilter(id: PassId, spec: KernelSpec, push: AoPush, last: u32) -> Pass {
        Pass { last_level: last, ..Pass::new(id, spec, push) }
    }

    pub fn kernel(&self) -> Kernel {
        self.spec.kernel()
    }

    /// The images this pass writes.
    pub fn writes(&self) -> &[PassImage] {
        self.writes.as_slice()
    }

    /// The images this pass reads besides the G-buffer and the frame table.
    pub fn reads(&self) -> &[PassImage] {
        self.reads.as_slice()
    }

    /// The pass at half resolution reads the half-size G-buffer where it reads its G-buffer: a
    /// read its kernel does not declare (every kernel reads a G-buffer), made explicit so the
    /// barrier after the downsample follows from the declarations.
    fn reading_the_half_gbuffer(mut self) -> Pass {
        if !self.reads.contains(PassImage::HalfGbuffer) {
            self.reads.push(PassImage::HalfGbuffer);
        }
        self
    }

    /// The pipelines of the pass's dispatches: one for an AO pass, one a level for a prefilter
    /// (the depth MIP's levels 1 … L, the compact chain's 0 … L), each its level as its mode.
    pub fn dispatch_specs(&self) -> Vec<KernelSpec> {
        match self.spec.mode {
            Mode::DepthMip { level } | Mode::TapDepth { level } => (level..=self.last_level).map(|l| self.spec.at_level(l)).collect(),
            _ => vec![self.spec],
        }
    }

    /// The MIP levels a prefilter writes beyond level 0 (L), 0 for the others.
    pub fn mip_levels(&self) -> u32 {
        self.last_level
    }

    /// Each dispatch of the pass ([`Pass::dispatch_specs`]) over the image it writes, of the
    /// push block's size (at `--ao-scale 1/2` the half size, but the upsample's), with its grid
    /// of `workgroup`-sized workgroups: an AO pass covers the image; a prefilter's level l covers
    /// that level (the depth MIP's [`depth_mip_base`] >> (l − 1), the compact chain's
    /// [`tap_depth_base`] >> l). What the GPU records and `sepao shaders` writes.
    pub fn dispatch_grid(&self, workgroup: [u32; 2]) -> Vec<(KernelSpec, [u32; 2])> {
        let (width, height) = (self.push.size[0] as u32, self.push.size[1] as u32);
        let levels = self.mip_levels() > 0;
        self.dispatch_specs()
            .into_iter()
            .map(|spec| {
                let side = |n: u32| match spec.mode {
                    _ if spec.deinterleave => layers_side(n, spec.pattern),
                    Mode::DepthMip { level } => depth_mip_base(n) >> (level - 1),
                    Mode::TapDepth { level } => tap_depth_base(n, levels) >> level,
                    _ => n,
                };
                (spec, [side(width).div_ceil(workgroup[0]), side(height).div_ceil(workgroup[1])])
            })
            .collect()
    }
}

/// The side of the depth MIP image's level 0 (G-buffer level 1) for an image side `n`: large
/// enough that each level l, of side base >> (l - 1), holds ⌈n / 2^l⌉ texels (ao_common.glsl).
pub fn depth_mip_base(n: u32) -> u32 {
    n.div_ceil(1 << DEPTH_MIP_LEVELS) << (DEPTH_MIP_LEVELS - 1)
}

/// The side of the compact chain's level 0 for an image side `n`: ⌈n / 32⌉ · 32, so that each
/// level l ≤ 5, of side base >> l, holds ⌈n / 2^l⌉ texels (a Vulkan mip chain rounds down).
/// Without levels, n itself.
pub fn tap_depth_base(n: u32, levels: bool) -> u32 {
    if levels {
        n.div_ceil(1 << DEPTH_MIP_LEVELS) << DEPTH_MIP_LEVELS
    } else {
        n
    }
}

/// Deinterleaved: the side of the layers' image (and of a deinterleaved pass's dispatch) for an
/// image side `n` and a pattern of side `m`: m tiles of ⌈n / m⌉.
pub fn layers_side(n: u32, m: u32) -> u32 {
    n.div_ceil(m) * m
}

/// A set of [`PassImage`]s: what [`Plan::images`] says a plan allocates.
#[derive(Clone, Copy, Default, PartialEq, Eq)]
pub struct ImageSet(u32);

impl ImageSet {
    pub fn of(images: &[PassImage]) -> ImageSet {
        ImageSet(images.iter().fold(0, |bits, &image| bits | ImageSet::bit(image)))
    }

    fn bit(image: PassImage) -> u32 {
        1 << image as u32
    }

    pub fn contains(self, image: PassImage) -> bool {
        self.0 & ImageSet::bit(image) != 0
    }
}

/// Where an image of a plan lies: at the AO's resolution, or at the G-buffer's.
impl PassImage {
    /// Whether the image is at the G-buffer's resolution whatever the AO's scale: the upsampled
    /// AO. Every other image of a plan is at the AO's ([`Plan::ao_size`]).
    pub fn is_full_size(self) -> bool {
        self == PassImage::AoUpsampled
    }
}

impl std::fmt::Debug for ImageSet {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_set().entries(PassImage::ALL.into_iter().filter(|&i| self.contains(i))).finish()
    }
}

/// A variant's passes, and its frame table.
#[derive(Clone, Debug)]
pub struct Plan {
    /// What the plan was made from; its technique's estimator is what the AO passes run.
    pub params: AoParams,
    pub passes: Vec<Pass>,
    pub frames: FrameTable,
    /// The AO passes run their floor twins (the benchmark's `--floors`): the same taps, without
    /// the estimator's maths (glsl/include/estimator_floor.glsl). The blur and the depth MIP's
    /// prefilter stay as they are.
    pub floor: bool,
    /// The G-buffer's size, which the plan's output has.
    pub size: (u32, u32),
}

impl Plan {
    pub fn new(params: &AoParams, full_intrinsics: Intrinsics, full_width: u32, full_height: u32) -> Plan {
        let frames = FrameTable::new(params);
        // At half resolution every pass but the upsample runs on the half-size G-buffer: its
        // pixels are the full-size ones' 2 × 2 blocks, so the focal length and the principal
        // point halve (pixel units) and R keeps its world size.
        let (width, height) = (params.ao_scale.side(full_width), params.ao_scale.side(full_height));
        let intrinsics = match params.ao_scale {
            AoScale::Full => full_intrinsics,
            AoScale::Half => Intrinsics { focal: full_intrinsics.focal * 0.5, principal: full_intrinsics.principal.map(|c| c * 0.5) },
        };
        let push_for = |half_taps: u32| AoPush {
            size: [width as i32, height as i32],
            principal: intrinsics.principal,
            inv_focal: 1.0 / intrinsics.focal,
            radius: params.radius,
            step_scale: params.radius * intrinsics.focal / half_taps as f32,
            weight_sigma: params.weight_sigma,
            tap_layout: match params.layout {
                TapLayout::World => TAP_LAYOUT_WORLD,
                TapLayout::Pixel => TAP_LAYOUT_PIXEL,
            },
            thickness: params.thickness,
        };
        let mip_levels = if params.depth_mip { DEPTH_MIP_LEVELS } else { 0 };
        let spec_for = |mode: Mode, half_taps: u32, tap_depth: TapDepth| {
            // the passes whose taps read the G-buffer (their normals) keep the interleaved taps
            let deinterleave = params.deinterleave && tap_depth != TapDepth::Gbuffer;
            // the bent normal in the AO kernels and the blur (validate refuses it elsewhere)
            let bent = params.bent_normals && matches!(mode.kernel(), Kernel::Full | Kernel::Line | Kernel::Transport | Kernel::Cross | Kernel::Blur);
            let spec = KernelSpec { mode, technique: Some(params.technique), floor: false, half_taps, dir_count: frames.dir_count, pattern: params.pattern, mip_levels, tap_depth, deinterleave, bent };
            spec.keeping_what_its_kernel_reads()
        };
        let h = params.half_taps();
        let pass = |id: PassId, mode: Mode| Pass::new(id, spec_for(mode, h, params.tap_depth), push_for(h));
        // Passes whose taps' normals are read (the transport's geometric weight) read the
        // G-buffer at their taps whatever the parameters say.
        let with_normals = |id: PassId, mode: Mode| Pass::new(id, spec_for(mode, h, TapDepth::Gbuffer), push_for(h));
        let weighted = params.technique.weighted_sums();
        let line_x = |output: LineOutput| pass(PassId::AoLineX, Mode::Line(output));
        let pass_y = |id: PassId, mode: TransportMode| match mode {
            TransportMode::Separable | TransportMode::WholeLines => with_normals(id, Mode::Transport(mode)),
            TransportMode::Naive | TransportMode::Polar => pass(id, Mode::Transport(mode)),
        };
        let cross = |mode: CrossMode| pass(PassId::AoCross, Mode::Cross(mode));
        let mut passes = match params.variant {
            Variant::Full => vec![pass(PassId::AoFull, Mode::Full)],
            // Weighted-sum estimators: pass 1 writes its polar sums and its near occupancy (the
            // cell transport); HBAO: its OCC (the adjacent lines' transport).
            Variant::Separable | Variant::SeparableGlobal => {
                let pass1 = if weighted { LineOutput::SumsAndNear } else { LineOutput::Occ };
                vec![line_x(pass1), pass_y(PassId::AoTransportY, TransportMode::Separable)]
            }
            Variant::SeparableNaive if params.two_pass_cross => vec![line_x(LineOutput::Occ), pass_y(PassId::AoNaiveY, TransportMode::Naive)],
            Variant::SeparablePolar if params.two_pass_cross => vec![line_x(LineOutput::Sums), pass_y(PassId::AoPolarY, TransportMode::Polar)],
            Variant::SeparableNaive => vec![cross(CrossMode::Naive)],
            Variant::SeparablePolar => vec![cross(CrossMode::Polar)],
            Variant::SeparableWholeLines => vec![line_x(LineOutput::Occ), pass_y(PassId::AoWholeLinesY, TransportMode::WholeLines)],
            Variant::SingleAxis => vec![pass(PassId::AoLine, Mode::Line(LineOutput::Ao))],
            // Twice the taps over the same radius: h' = k steps per half-line.
            Variant::SingleAxis2k => {
                vec![Pass::new(PassId::AoLine2k, spec_for(Mode::Line(LineOutput::Ao), params.size, params.tap_depth), push_for(params.size))]
            }
        };
        // The prefilters first: the compact chain (which carries the MIP's levels as depths) for
        // the passes whose taps read it, the depth MIP for those that read G-buffer taps through it.
        let reads = |image: PassImage| passes.iter().any(|p| p.reads().contains(&image));
        let mut prefilters = Vec::new();
        if reads(PassImage::TapDepth) {
            prefilters.push(Pass::prefilter(PassId::TapDepth, spec_for(Mode::TapDepth { level: 0 }, h, params.tap_depth), push_for(h), mip_levels));
        }
        if reads(PassImage::DepthMip) {
            prefilters.push(Pass::prefilter(PassId::DepthMip, spec_for(Mode::DepthMip { level: 1 }, h, TapDepth::Gbuffer), push_for(h), mip_levels));
        }
        passes.splice(0..0, prefilters);
        let blur = || {
            let blur = |id: PassId, step: BlurStep| with_normals(id, Mode::Blur(step));
            match params.blur_kind {
                BlurKind::Bilateral => vec![blur(PassId::AoBlur, BlurStep::Bilateral)],
                BlurKind::Separable => vec![blur(PassId::AoBlurX, BlurStep::X), blur(PassId::AoBlurY, BlurStep::Y)],
                BlurKind::Box => vec![blur(PassId::AoBlur, BlurStep::Box)],
            }
        };
        let accumulate = |blurred: bool, t: &super::temporal::Temporal| pass(PassId::AoAccumulate, t.mode(blurred));
        match (&params.temporal, params.blur) {
            (None, true) => passes.extend(blur()),
            (None, false) => {}
            (Some(t), false) => passes.push(accumulate(false, t)),
            (Some(t), true) if t.blur == super::temporal::BlurOrder::After => {
                passes.push(accumulate(false, t));
                passes.extend(blur());
            }
            (Some(t), true) => {
                passes.extend(blur());
                passes.push(accumulate(true, t));
            }
        }
        if params.ao_scale == AoScale::Half {
            let half = passes.len();
            passes = passes.into_iter().map(Pass::reading_the_half_gbuffer).collect();
            passes.insert(0, Pass::new(PassId::AoDownsample, spec_for(Mode::Downsample(params.downsample), h, TapDepth::Gbuffer), push_for(h)));
            let blurred_input = passes[half].writes().contains(&PassImage::Ao);
            let full = AoPush { size: [full_width as i32, full_height as i32], principal: full_intrinsics.principal, inv_focal: 1.0 / full_intrinsics.focal, ..push_for(h) };
            let upsample = Mode::Upsample { blurred_input, filter: params.upsample };
            passes.push(Pass::new(PassId::AoUpsample, spec_for(upsample, h, TapDepth::Gbuffer), full).reading_the_half_gbuffer());
        }
        Plan { params: *params, passes, frames, floor: false, size: (full_width, full_height) }
    }

    /// The size the AO passes and their images run at: the G-buffer's at `--ao-scale 1`, half
    /// of it (rounded up) at 1/2.
    pub fn ao_size(&self) -> (u32, u32) {
        (self.params.ao_scale.side(self.size.0), self.params.ao_scale.side(self.size.1))
    }

    /// The size of one of the plan's images ([`PassImage::is_full_size`]).
    pub fn image_size(&self, image: PassImage) -> (u32, u32) {
        if image.is_full_size() {
            self.size
        } else {
            self.ao_size()
        }
    }

    /// The same passes with the AO kernels' floor twins.
    pub fn floor_twin(mut self) -> Plan {
        for pass in &mut self.passes {
            pass.spec.floor = pass.kernel().has_floor_twin();
        }
        Plan { floor: true, ..self }
    }

    /// The images the plan's passes read or write ([`Pass::reads`], [`Pass::writes`]): what
    /// must be allocated. The unblurred AO always (what `read_ao_raw` reads back).
    pub fn images(&self) -> ImageSet {
        let mut all: Vec<PassImage> = self.passes.iter().flat_map(|p| p.reads().iter().chain(p.writes())).copied().collect();
        all.push(PassImage::AoRaw);
        ImageSet::of(&all)
    }

    /// The compact taps' depth chain the plan reads, if any: its format ([`TapDepth::R32f`] or
    /// [`TapDepth::R16f`]) and whether it holds the depth MIP's levels.
    pub fn tap_chain(&self) -> Option<(TapDepth, bool)> {
        self.images().contains(PassImage::TapDepth).then_some((self.params.tap_depth, self.params.depth_mip))
    }

    /// Whether the compact chain holds the pattern's layers (deinterleaved taps) instead.
    pub fn tap_layers(&self) -> bool {
        self.tap_chain().is_some() && self.params.deinterleave
    }

    /// The image that holds the plan's final bent normal, when it computes one: the blurred one
    /// where it blurs.
    pub fn bent_output(&self) -> Option<PassImage> {
        let images = self.images();
        [PassImage::Bent, PassImage::BentRaw].into_iter().find(|&i| images.contains(i))
    }

    /// Whether the plan accumulates over frames (its images carry a history).
    pub fn accumulates(&self) -> bool {
        self.images().contains(PassImage::AoTemporal)
    }

    /// For each pass, whether it must wait for the passes before it (one compute → compute
    /// barrier): it reads or writes an image that a pass since the last barrier wrote, or writes
    /// one that such a pass read. The first pass follows the G-buffer's own barrier.
    pub fn barriers(&self) -> Vec<bool> {
        let (mut written, mut read): (Vec<PassImage>, Vec<PassImage>) = (Vec::new(), Vec::new());
        self.passes
            .iter()
            .enumerate()
            .map(|(i, pass)| {
                let hazard = pass.reads().iter().chain(pass.writes()).any(|m| written.contains(m)) || pass.writes().iter().any(|m| read.contains(m));
                let barrier = i > 0 && hazard;
                if barrier {
                    written.clear();
                    read.clear();
                }
                written.extend_from_slice(pass.writes());
                read.extend_from_slice(pass.reads());
                barrier
            })
            .collect()
    }

    /// The image that holds the plan's final AO: the image its last pass writes (the blur's, the
    /// accumulation's, or the unblurred AO). The accumulation followed by the blur hands the
    /// blur its output through the unblurred AO's image (`AoPasses`, `cpu::run_plan`).
    pub fn output(&self) -> PassImage {
        self.passes.last().and_then(|p| p.writes().first().copied()).unwrap_or(PassImage::AoRaw)
    }

    /// Taps per full-size pixel of the AO passes of `params`' technique, variant and size (the
    /// blur and the upsample excluded): [`Plan::ao_taps_per_pixel`], and at `--ao-scale 1/2` a
    /// quarter of it (rounded to the nearest), the AO's pixels being a quarter of the image's.
    pub fn ao_taps_per_output_pixel(params: &AoParams) -> u64 {
        let taps = Plan::ao_taps_per_pixel(params.technique, params.variant, params.size);
        match params.ao_scale {
            AoScale::Full => taps,
            AoScale::Half => (taps + 2) / 4,
        }
    }

    /// Taps per pixel of the AO passes of `technique`'s `variant` at size k (the blur excluded):
    /// the depth samples a pixel's AO takes.
    pub fn ao_taps_per_pixel(technique: Technique, variant: Variant, size: u32) -> u64 {
        let params = AoParams { technique, variant, size, blur: false, ..AoParams::default() };
        let plan = Plan::new(&params, Intrinsics { focal: 1.0, principal: [0.5, 0.5] }, 1, 1);
        plan.passes.iter().map(Plan::taps_per_pixel).sum()
    }

    /// Estimator taps per pixel of a pass, from its spec (the blur's taps are its window). A
    /// pass-1 line that also writes its near occupancy walks three more taps (two without a
    /// centre tap); a polar line skips its centre (it weighs nothing).
    pub fn taps_per_pixel(pass: &Pass) -> u64 {
        let spec = &pass.spec;
        let kind = spec.technique.map(Technique::kind).unwrap_or_default();
        let h = u64::from(spec.half_taps);
        let polar = spec.mode.walks_polar(kind);
        let line = 2 * h + u64::from(kind.center_tap && !polar);
        let near = 2 + u64::from(kind.center_tap);
        match spec.mode {
            Mode::Full if kind.star_layout => u64::from(spec.dir_count) * line,
            Mode::Full => (2 * h + 1) * (2 * h + 1),
            Mode::Line(LineOutput::SumsAndNear) => line + near,
            Mode::Line(_) | Mode::Transport(_) => line,
            Mode::Cross(_) => 2 * line,
            // a copy, or the history, not an estimator: no taps
            Mode::DepthMip { .. } | Mode::TapDepth { .. } | Mode::Accumulate { .. } | Mode::Downsample(_) => 0,
            // the four half-size texels around the pixel, as the blur counts its window
            Mode::Upsample { .. } => 4,
            Mode::Blur(step) => {
                let r = u64::from(spec.pattern / 2);
                if matches!(step, BlurStep::X | BlurStep::Y) {
                    2 * r + 1
                } else {
                    (2 * r + 1) * (2 * r + 1)
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plan_of(params: AoParams) -> Plan {
        Plan::new(&params, Intrinsics { focal: 100.0, principal: [8.0, 8.0] }, 16, 16)
    }

    /// The defaults but for the blur: the bilateral one, a single pass, so the passes' indices
    /// below do not move with the default blur.
    fn one_pass_blur() -> AoParams {
        AoParams { blur_kind: BlurKind::Bilateral, ..AoParams::default() }
    }

    /// With the G-buffer taps: no prefilter before the estimator's passes.
    fn plan(technique: Technique, variant: Variant) -> Plan {
        plan_of(AoParams { technique, variant, tap_depth: super::TapDepth::Gbuffer, ..one_pass_blur() })
    }

    /// What each pass reads and writes, against ao_line.comp's and ao_transport.comp's modes:
    /// the two-pass polar cross hands pass 2 its sums alone, the cell transport its sums and near
    /// occupancy, the two-pass naive cross its OCC; the blur reads the raw AO and writes the AO.
    #[test]
    fn passes_read_and_write_what_their_modes_touch() {
        use PassImage::*;
        let two_pass = |technique, variant| plan_of(AoParams { technique, variant, two_pass_cross: true, tap_depth: super::TapDepth::Gbuffer, ..one_pass_blur() });
        let polar = two_pass(Technique::Crytek, Variant::SeparablePolar);
        assert_eq!(polar.passes[0].writes(), [LineSums]);
        assert_eq!(polar.passes[1].reads(), [LineSums]);
        let cell = plan(Technique::Vo, Variant::Separable);
        assert_eq!(cell.passes[0].writes(), [OccLine, LineSums]);
        assert_eq!(cell.passes[1].reads(), [LineSums, OccLine]);
        let naive = two_pass(Technique::Hbao, Variant::SeparableNaive);
        assert_eq!(naive.passes[0].writes(), [OccLine]);
        assert_eq!(naive.passes[1].reads(), [OccLine]);
        assert_eq!((naive.passes[2].reads().to_vec(), naive.passes[2].writes().to_vec()), (vec![AoRaw], vec![Ao]));
        let line = plan(Technique::Gtao, Variant::SingleAxis);
        assert_eq!(line.passes[0].writes(), [AoRaw]);
        assert_eq!(line.images(), ImageSet::of(&[AoRaw, Ao]));
    }

    /// The cross forms are one pass that writes the AO and needs no image between lines; the
    /// same taps a pixel as the two-pass form.
    #[test]
    fn the_cross_is_one_pass_with_the_two_pass_taps() {
        for (technique, variant) in [(Technique::Crytek, Variant::SeparablePolar), (Technique::Gtao, Variant::SeparableNaive)] {
            let one = plan_of(AoParams { technique, variant, blur: false, tap_depth: super::TapDepth::Gbuffer, ..AoParams::default() });
            let two = plan_of(AoParams { two_pass_cross: true, ..one.params });
            assert_eq!(one.passes.iter().map(|p| p.id).collect::<Vec<_>>(), [PassId::AoCross]);
            assert_eq!(one.passes[0].writes(), [PassImage::AoRaw]);
            assert_eq!(one.images(), ImageSet::of(&[PassImage::AoRaw]));
            let taps = |p: &Plan| p.passes.iter().map(|pass| Plan::taps_per_pixel(pass)).sum::<u64>();
            assert_eq!(taps(&one), taps(&two), "{technique} {variant}");
        }
    }

    /// Compact taps: a `tap_depth` pass first, which every tap-reading pass reads, except the
    /// transport's (its weight reads the taps' normals) and the blur's; with the MIP the chain
    /// holds the levels and no depth MIP pass runs.
    #[test]
    fn compact_taps_add_their_pass_and_keep_normals_where_read() {
        use PassImage::*;
        let polar = plan_of(AoParams { variant: Variant::SeparablePolar, tap_depth: super::TapDepth::R32f, ..one_pass_blur() });
        assert_eq!(polar.passes.iter().map(|p| p.id).collect::<Vec<_>>(), [PassId::TapDepth, PassId::AoCross, PassId::AoBlur]);
        assert_eq!(polar.passes[0].writes(), [TapDepth]);
        assert_eq!(polar.passes[1].reads(), [TapDepth]);
        assert_eq!(polar.passes[2].reads(), [AoRaw]);
        assert_eq!(polar.tap_chain(), Some((super::TapDepth::R32f, false)));
        let cell = plan_of(AoParams { technique: Technique::Vo, tap_depth: super::TapDepth::R16f, depth_mip: true, ..one_pass_blur() });
        // the transport reads its taps' normals through the rgba32f MIP, so both prefilters run
        let ids = [PassId::TapDepth, PassId::DepthMip, PassId::AoLineX, PassId::AoTransportY, PassId::AoBlur];
        assert_eq!(cell.passes.iter().map(|p| p.id).collect::<Vec<_>>(), ids);
        assert_eq!(cell.passes[2].reads(), [TapDepth]);
        assert_eq!(cell.passes[3].reads(), [LineSums, OccLine, DepthMip]);
        assert_eq!(cell.tap_chain(), Some((super::TapDepth::R16f, true)));
        assert!(cell.images().contains(DepthMip));
        let naive = plan_of(AoParams { variant: Variant::SeparableNaive, tap_depth: super::TapDepth::R32f, depth_mip: true, ..one_pass_blur() });
        assert_eq!(naive.passes.iter().map(|p| p.id).collect::<Vec<_>>(), [PassId::TapDepth, PassId::AoCross, PassId::AoBlur]);
    }

    /// The separable blur is two passes through its own image; the box one pass.
    #[test]
    fn blurs_run_their_passes() {
        use PassImage::*;
        let sep = plan_of(AoParams { blur_kind: BlurKind::Separable, ..AoParams::default() });
        let n = sep.passes.len();
        assert_eq!((sep.passes[n - 2].id, sep.passes[n - 1].id), (PassId::AoBlurX, PassId::AoBlurY));
        assert_eq!((sep.passes[n - 2].reads().to_vec(), sep.passes[n - 2].writes().to_vec()), (vec![AoRaw], vec![AoBlurX]));
        assert_eq!((sep.passes[n - 1].reads().to_vec(), sep.passes[n - 1].writes().to_vec()), (vec![AoBlurX], vec![Ao]));
        assert_eq!(Plan::taps_per_pixel(&sep.passes[n - 1]), 5);
        let boxed = plan_of(AoParams { blur_kind: BlurKind::Box, ..AoParams::default() });
        assert_eq!(boxed.passes.last().map(|p| (p.id, p.spec.mode)), Some((PassId::AoBlur, Mode::Blur(BlurStep::Box))));
    }

    /// A spec yields every `SPEC_*` id of build.rs's table once, each under its own name with the
    /// field of that name; the shared kernels keep only what they read, so one blur pipeline
    /// serves every technique and every k.
    #[test]
    fn a_kernel_spec_names_its_constants_and_keeps_only_what_its_kernel_reads() {
        use crate::ao::layout::*;
        let every = |mode, technique| {
            KernelSpec { mode, technique: Some(technique), floor: false, half_taps: 5, dir_count: 3, pattern: 4, mip_levels: 2, tap_depth: TapDepth::R16f, deinterleave: false, bent: false }.keeping_what_its_kernel_reads()
        };
        let spec = every(Mode::Line(LineOutput::SumsAndNear), Technique::Vo);
        let constants = spec.constants([32, 8]);
        let ids: Vec<u32> = constants.iter().map(|c| c.id).collect();
        let mut unique = ids.clone();
        unique.dedup();
        assert_eq!(ids, unique, "each id once, in id order");
        assert_eq!(ids.len(), 9);
        let by_name = |name: &str| constants.iter().find(|c| c.name == name).map(|c| (c.id, c.value));
        assert_eq!(by_name("MODE"), Some((SPEC_MODE, LINE_SUMS_AND_NEAR)));
        assert_eq!(by_name("HALF_TAPS"), Some((SPEC_HALF_TAPS, 5)));
        assert_eq!(by_name("DIR_COUNT"), Some((SPEC_DIR_COUNT, 3)));
        assert_eq!(by_name("PATTERN"), Some((SPEC_PATTERN, 4)));
        assert_eq!(by_name("MIP_LEVELS"), Some((SPEC_MIP_LEVELS, 2)));
        assert_eq!(by_name("TAP_DEPTH"), Some((SPEC_TAP_DEPTH, TAP_DEPTH_R16F)));
        assert_eq!(by_name("WORKGROUP_X"), Some((SPEC_WORKGROUP_X, 32)));
        assert_eq!(by_name("WORKGROUP_Y"), Some((SPEC_WORKGROUP_Y, 8)));
        assert_eq!(by_name("BENT"), Some((SPEC_BENT, 0)));
        let bent = KernelSpec { bent: true, ..every(Mode::Full, Technique::Gtao) };
        assert_eq!(bent.constants([1, 1]).iter().find(|c| c.name == "BENT").map(|c| c.value), Some(1));
        let blur = |technique, half_taps| KernelSpec { half_taps, ..every(Mode::Blur(BlurStep::X), technique) }.keeping_what_its_kernel_reads();
        assert_eq!(blur(Technique::Crytek, 3), blur(Technique::Gtao, 7), "one blur pipeline for every technique and k");
        let b = blur(Technique::Crytek, 3);
        assert_eq!((b.technique, b.half_taps, b.pattern, b.tap_depth), (None, 0, 4, TapDepth::Gbuffer));
        // the blur of a bent normal is its own pipeline, the accumulation has none
        let bent_blur = KernelSpec { bent: true, ..every(Mode::Blur(BlurStep::X), Technique::Gtao) }.keeping_what_its_kernel_reads();
        assert!(bent_blur.bent && bent_blur != b);
        use super::super::temporal::{Accumulator, HistoryClip};
        let accumulate = every(Mode::Accumulate { blurred_input: true, accumulator: Accumulator { clip: HistoryClip::Minmax, ..Accumulator::CLASSIC } }, Technique::Hbao);
        assert_eq!(accumulate.constants([1, 1])[0].value, ACCUMULATE_READS_BLURRED | ACCUMULATE_CLAMP);
        let engine = every(Mode::Accumulate { blurred_input: false, accumulator: Accumulator::ENGINE }, Technique::Hbao);
        assert_eq!(engine.constants([1, 1])[0].value, ACCUMULATE_VARIANCE_CLIP | ACCUMULATE_FOOTPRINT | ACCUMULATE_ADAPTIVE);
        let catmull_rom = every(Mode::Accumulate { blurred_input: true, accumulator: Accumulator { filter: super::super::temporal::HistoryFilter::CatmullRom, ..Accumulator::CLASSIC } }, Technique::Hbao);
        assert_eq!(catmull_rom.constants([1, 1])[0].value, ACCUMULATE_READS_BLURRED | ACCUMULATE_CATMULL_ROM);
        assert_eq!((accumulate.pattern, accumulate.mip_levels), (0, 0));
    }

    /// The bent normal travels beside the AO through the passes that make it, worked out from the
    /// kernels' GLSL: GTAO's separable form, pass 1 writing its line's occluded directions, pass 2
    /// reading them and writing the bent normal, the separable blur filtering it in its two
    /// passes; the star writes it at once. Without `bent_normals` none of it is there.
    #[test]
    fn the_bent_normal_goes_beside_the_ao_through_its_passes() {
        use PassImage::*;
        let params = AoParams { technique: Technique::Gtao, variant: Variant::Separable, blur_kind: BlurKind::Separable, tap_depth: super::TapDepth::Gbuffer, bent_normals: true, ..AoParams::default() };
        let plan = plan_of(params);
        let io: Vec<(&[PassImage], &[PassImage])> = plan.passes.iter().map(|p| (p.reads(), p.writes())).collect();
        let expected: Vec<(&[PassImage], &[PassImage])> = vec![
            (&[], &[OccLine, BentLine]),
            (&[OccLine, BentLine], &[AoRaw, BentRaw]),
            (&[AoRaw, BentRaw], &[AoBlurX, BentBlurX]),
            (&[AoBlurX, BentBlurX], &[Ao, Bent]),
        ];
        assert_eq!(io, expected);
        assert_eq!((plan.output(), plan.bent_output()), (Ao, Some(Bent)));
        assert_eq!(plan.barriers(), [false, true, true, true]);
        assert!(plan.passes.iter().all(|p| p.spec.bent));
        let full = plan_of(AoParams { variant: Variant::Full, blur: false, ..params });
        assert_eq!((full.passes[0].writes(), full.bent_output()), (&[AoRaw, BentRaw][..], Some(BentRaw)));
        let plain = plan_of(AoParams { bent_normals: false, ..params });
        assert!(plain.bent_output().is_none() && plain.passes.iter().all(|p| !p.spec.bent));
        assert!(![BentLine, BentRaw, Bent, BentBlurX].iter().any(|&i| plain.images().contains(i)));
    }

    /// A plan's images, the CPU's routing and the barriers all read the passes' declarations: a
    /// plan allocates what its passes read or write, and a pass waits only where it reads (or
    /// overwrites) what a pass since the last barrier touched: the two prefilters, which read
    /// only the G-buffer, run side by side. The answers below are worked out by hand from the
    /// kernels' GLSL (which images each mode binds), one named plan at a time.
    #[test]
    fn images_and_barriers_follow_the_declared_reads_and_writes() {
        use PassImage::*;
        // VO's cell transport from r16f taps with the MIP: the chain for pass 1's taps, the
        // rgba32f MIP for the transport's (it reads their normals), pass 1's OCC and sums, the
        // bilateral blur's output
        let cell = plan_of(AoParams { technique: Technique::Vo, tap_depth: super::TapDepth::R16f, depth_mip: true, ..one_pass_blur() });
        // tap depth, depth MIP, line x, transport y, blur
        assert_eq!(cell.barriers(), [false, false, true, true, true]);
        assert_eq!(cell.images(), ImageSet::of(&[TapDepth, DepthMip, OccLine, LineSums, AoRaw, Ao]));
        assert_eq!((cell.tap_chain(), cell.output()), (Some((super::TapDepth::R16f, true)), Ao));
        // HBAO's naive cross from G-buffer taps: one pass into the raw AO, then the blur
        let naive = plan(Technique::Hbao, Variant::SeparableNaive);
        assert_eq!((naive.images(), naive.tap_chain()), (ImageSet::of(&[AoRaw, Ao]), None));
        assert_eq!((naive.barriers(), naive.output()), (vec![false, true], Ao));
        // Crytek's full form, r32f taps, no blur: the chain and the raw AO, which is the output
        let bare = plan_of(AoParams { technique: Technique::Crytek, variant: Variant::Full, blur: false, tap_depth: super::TapDepth::R32f, ..AoParams::default() });
        assert_eq!((bare.images(), bare.tap_chain()), (ImageSet::of(&[TapDepth, AoRaw]), Some((super::TapDepth::R32f, false))));
        assert_eq!((bare.barriers(), bare.output()), (vec![false, true], AoRaw));
        // the separable blur: its x pass's own image between its two passes
        let sep = plan_of(AoParams { technique: Technique::Gtao, variant: Variant::SingleAxis, tap_depth: super::TapDepth::Gbuffer, blur_kind: BlurKind::Separable, ..AoParams::default() });
        assert_eq!(sep.images(), ImageSet::of(&[AoRaw, AoBlurX, Ao]));
        assert_eq!((sep.barriers(), sep.output()), (vec![false, true, true], Ao));
        // accumulation after the blur: the temporal images, and the accumulated AO is the output
        let temporal = super::super::temporal::Temporal { blur: super::super::temporal::BlurOrder::Before, ..Default::default() };
        let acc = plan_of(AoParams { variant: Variant::SeparablePolar, tap_depth: super::TapDepth::Gbuffer, temporal: Some(temporal), ..one_pass_blur() });
        assert_eq!(acc.images(), ImageSet::of(&[AoRaw, Ao, AoTemporal, History, PrevGbuffer]));
        assert_eq!((acc.output(), acc.accumulates()), (AoTemporal, true));
        // a prefilter's dispatches: the chain's levels 0 … L, the MIP's 1 … L, each its level as its mode
        let mip = plan_of(AoParams { tap_depth: super::TapDepth::R32f, depth_mip: true, variant: Variant::Separable, technique: Technique::Crytek, ..one_pass_blur() });
        let levels = |i: usize| mip.passes[i].dispatch_specs().iter().map(|s| s.mode).collect::<Vec<_>>();
        assert_eq!(levels(0), (0..=DEPTH_MIP_LEVELS).map(|level| Mode::TapDepth { level }).collect::<Vec<_>>());
        assert_eq!(levels(1), (1..=DEPTH_MIP_LEVELS).map(|level| Mode::DepthMip { level }).collect::<Vec<_>>());
    }

    /// The dispatch grid, worked out by hand for a 100 × 75 image in 8 × 8 workgroups: an AO
    /// pass ⌈100/8⌉ × ⌈75/8⌉; the depth MIP's level l over (64 × 48) >> (l − 1), 64 = ⌈100/32⌉ · 16;
    /// the compact chain's level l over (128 × 96) >> l with the MIP's levels, 100 × 75 without.
    #[test]
    fn the_dispatch_grid_covers_each_level_of_each_pass() {
        let at_100_by_75 = |params: AoParams| Plan::new(&params, Intrinsics { focal: 100.0, principal: [50.0, 37.5] }, 100, 75);
        let mip = at_100_by_75(AoParams { tap_depth: TapDepth::R32f, depth_mip: true, variant: Variant::Separable, technique: Technique::Crytek, ..one_pass_blur() });
        let grid = |plan: &Plan, id: PassId| {
            let pass = plan.passes.iter().find(|p| p.id == id).unwrap();
            pass.dispatch_grid([8, 8]).into_iter().map(|(spec, groups)| (spec.mode, groups)).collect::<Vec<_>>()
        };
        let tap_levels = [[16, 12], [8, 6], [4, 3], [2, 2], [1, 1], [1, 1]];
        assert_eq!(grid(&mip, PassId::TapDepth), tap_levels.iter().enumerate().map(|(l, &g)| (Mode::TapDepth { level: l as u32 }, g)).collect::<Vec<_>>());
        let mip_levels = [[8, 6], [4, 3], [2, 2], [1, 1], [1, 1]];
        assert_eq!(grid(&mip, PassId::DepthMip), mip_levels.iter().enumerate().map(|(l, &g)| (Mode::DepthMip { level: l as u32 + 1 }, g)).collect::<Vec<_>>());
        assert_eq!(grid(&mip, PassId::AoBlur), [(Mode::Blur(BlurStep::Bilateral), [13, 10])]);
        let flat = at_100_by_75(AoParams { tap_depth: TapDepth::R16f, variant: Variant::SeparablePolar, ..one_pass_blur() });
        assert_eq!(grid(&flat, PassId::TapDepth), [(Mode::TapDepth { level: 0 }, [13, 10])]);
        assert_eq!(grid(&flat, PassId::AoCross), [(Mode::Cross(CrossMode::Polar), [13, 10])]);
    }

    /// At half resolution the downsample comes first and the upsample last; every pass between
    /// runs over the half-size image (⌈100/2⌉ × ⌈75/2⌉ = 50 × 38, with f and the principal point
    /// halved) and reads the half-size G-buffer, so each waits for the downsample; the upsample
    /// reads the blurred AO (or the raw one without the blur) and writes the full-size output.
    /// Worked out by hand for two plans.
    #[test]
    fn a_half_resolution_plan_runs_between_its_downsample_and_upsample() {
        use PassImage::*;
        let full = Intrinsics { focal: 100.0, principal: [50.0, 37.5] };
        let half = |params: AoParams| Plan::new(&AoParams { ao_scale: AoScale::Half, ..params }, full, 100, 75);
        let cross = half(AoParams { variant: Variant::SeparablePolar, tap_depth: super::TapDepth::R32f, ..one_pass_blur() });
        let ids: Vec<PassId> = cross.passes.iter().map(|p| p.id).collect();
        assert_eq!(ids, [PassId::AoDownsample, PassId::TapDepth, PassId::AoCross, PassId::AoBlur, PassId::AoUpsample]);
        assert_eq!(cross.passes[0].writes(), [HalfGbuffer]);
        assert_eq!(cross.passes[1].reads(), [HalfGbuffer]);
        assert_eq!(cross.passes[2].reads(), [TapDepth, HalfGbuffer]);
        assert_eq!(cross.passes[3].reads(), [AoRaw, HalfGbuffer]);
        assert_eq!((cross.passes[4].reads().to_vec(), cross.passes[4].writes().to_vec()), (vec![Ao, HalfGbuffer], vec![AoUpsampled]));
        assert_eq!(cross.passes[4].spec.mode, Mode::Upsample { blurred_input: true, filter: Upsample::Joint });
        // downsample, tap depth (waits for the half G-buffer), cross, blur, upsample
        assert_eq!(cross.barriers(), [false, true, true, true, true]);
        assert_eq!((cross.output(), cross.ao_size(), cross.image_size(AoRaw), cross.image_size(AoUpsampled)), (AoUpsampled, (50, 38), (50, 38), (100, 75)));
        for pass in &cross.passes[..4] {
            assert_eq!((pass.push.size, pass.push.principal, pass.push.inv_focal), ([50, 38], [25.0, 18.75], 1.0 / 50.0), "{:?}", pass.id);
        }
        assert_eq!((cross.passes[4].push.size, cross.passes[4].push.principal, cross.passes[4].push.inv_focal), ([100, 75], [50.0, 37.5], 1.0 / 100.0));
        // R keeps its world size: the step scale R f / h halves with f
        let full_cross = plan_of(AoParams { variant: Variant::SeparablePolar, tap_depth: super::TapDepth::R32f, ..one_pass_blur() });
        assert_eq!(cross.passes[2].push.step_scale, 0.5 * full_cross.passes[1].push.step_scale);
        assert_eq!(cross.passes[4].dispatch_grid([8, 8]), [(cross.passes[4].spec, [13, 10])]);
        assert_eq!(cross.passes[2].dispatch_grid([8, 8]), [(cross.passes[2].spec, [7, 5])]);
        let bare = half(AoParams { technique: Technique::Gtao, variant: Variant::Full, blur: false, tap_depth: super::TapDepth::Gbuffer, downsample: Downsample::Farthest, upsample: Upsample::Bilinear, ..AoParams::default() });
        assert_eq!(bare.passes.iter().map(|p| p.id).collect::<Vec<_>>(), [PassId::AoDownsample, PassId::AoFull, PassId::AoUpsample]);
        assert_eq!(bare.passes[0].spec.mode, Mode::Downsample(Downsample::Farthest));
        assert_eq!(bare.passes[2].spec.mode, Mode::Upsample { blurred_input: false, filter: Upsample::Bilinear });
        assert_eq!(bare.images(), ImageSet::of(&[AoRaw, HalfGbuffer, AoUpsampled]));
        assert_eq!(bare.barriers(), [false, true, true]);
        // a quarter of the pixels take the taps: per full-size pixel a quarter of them, rounded
        let grid = AoParams { technique: Technique::Crytek, variant: Variant::Full, size: 11, ..AoParams::default() };
        assert_eq!(Plan::ao_taps_per_output_pixel(&grid), 121);
        assert_eq!(Plan::ao_taps_per_output_pixel(&AoParams { ao_scale: AoScale::Half, ..grid }), 30);
    }

    /// The taps per pixel come from the pass's spec and its technique's shape: the k × k grid,
    /// the star of k lines, a line with and without its centre tap.
    #[test]
    fn taps_per_pixel_follow_the_spec_and_the_estimators_shape() {
        let k = 7u64;
        assert_eq!(Plan::ao_taps_per_pixel(Technique::Crytek, Variant::Full, 7), k * k);
        // HBAO's star: dir_count = k lines of 2h taps, no centre
        assert_eq!(Plan::ao_taps_per_pixel(Technique::Hbao, Variant::Full, 7), k * (k - 1));
        assert_eq!(Plan::ao_taps_per_pixel(Technique::Vo, Variant::SingleAxis, 7), k);
        assert_eq!(Plan::ao_taps_per_pixel(Technique::Gtao, Variant::SingleAxis, 7), k - 1);
        // the cell transport: pass 1 a polar line (2h) and its three middle taps, pass 2 a polar line
        assert_eq!(Plan::ao_taps_per_pixel(Technique::Crytek, Variant::Separable, 7), (k - 1) + 3 + (k - 1));
    }
}
