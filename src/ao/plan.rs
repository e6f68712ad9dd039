//! The passes of each variant, as data: which kernel runs with which push constants. The GPU
//! frame records this plan and the CPU reference executes the very same plan, so the two
//! cannot drift apart in anything but the kernels' arithmetic.

use super::pattern::FrameTable;
use super::technique::{AoParams, BlurKind, TapDepth, TapLayout, Technique, Variant};
use super::{Intrinsics, PassId};

/// The push constants of every AO kernel (`AoPush` in glsl/include/ao_common.glsl).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct AoPush {
    pub size: [i32; 2],
    pub principal: [f32; 2],
    pub inv_focal: f32,
    pub radius: f32,
    pub step_scale: f32,
    pub half_taps: i32,
    pub pattern: i32,
    pub dir_count: i32,
    pub mode: i32,
    pub weight_sigma: f32,
    /// [`TAP_LAYOUT_WORLD`] or [`TAP_LAYOUT_PIXEL`].
    pub tap_layout: i32,
    /// L: the depth MIP levels the taps may read ([`DEPTH_MIP_LEVELS`] with a MIP, else 0).
    pub mip_levels: i32,
    /// What the taps read: [`TAP_DEPTH_GBUFFER`], [`TAP_DEPTH_R32F`] or [`TAP_DEPTH_R16F`]
    /// (ao_common.glsl's `fetch_tap`; the `tap_depth` pass writes the chain in that format).
    pub tap_depth: i32,
}

// The kernels' modes: build.rs's `MODES` table, shared with the GLSL through ao_layout.glsl.
use super::layout::{
    ACCUMULATE_READS_BLURRED, BLUR_BILATERAL, BLUR_BOX, BLUR_X, BLUR_Y, CROSS_NAIVE, CROSS_POLAR, LINE_WRITES_AO, LINE_WRITES_NEAR, LINE_WRITES_SUMS,
    TAP_DEPTH_GBUFFER, TAP_DEPTH_R16F, TAP_DEPTH_R32F, TAP_LAYOUT_PIXEL, TAP_LAYOUT_WORLD, TRANSPORT_NAIVE, TRANSPORT_POLAR, TRANSPORT_SEPARABLE,
    TRANSPORT_WHOLE_LINES,
};

/// Levels of the depth MIP beyond the G-buffer: a tap at d ≥ 16 px reads level ⌊log2 d⌋ - 3, so
/// level 5 serves offsets from 256 px (build.rs's table).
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
            ("half_taps", offset_of!(AoPush, half_taps), "int", self.half_taps.to_string()),
            ("pattern", offset_of!(AoPush, pattern), "int", self.pattern.to_string()),
            ("dir_count", offset_of!(AoPush, dir_count), "int", self.dir_count.to_string()),
            ("mode", offset_of!(AoPush, mode), "int", self.mode.to_string()),
            ("weight_sigma", offset_of!(AoPush, weight_sigma), "float", format!("{:?}", self.weight_sigma)),
            ("tap_layout", offset_of!(AoPush, tap_layout), "int", self.tap_layout.to_string()),
            ("mip_levels", offset_of!(AoPush, mip_levels), "int", self.mip_levels.to_string()),
            ("tap_depth", offset_of!(AoPush, tap_depth), "int", self.tap_depth.to_string()),
        ]
    }
}

/// A compute kernel of the AO machinery.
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
    /// ao_blur.comp: the blurs (`mode`: whole window, x, y, or box).
    Blur,
    /// depth_mip.comp: the depth MIP's prefilter, a dispatch for each of the `mip_levels`
    /// levels (each with its level as `mode`).
    DepthMip,
    /// ao_accumulate.comp: this frame's AO into the reprojected history (src/ao/temporal.rs).
    Accumulate,
    /// tap_depth.comp: the compact taps' depth chain, a dispatch for level 0 and each of the
    /// `mip_levels` levels (each with its level as `mode`), r32f or r16f by `tap_depth`.
    TapDepth,
}

impl Kernel {
    /// The blur and the depth MIP's prefilter serve every technique: one SPIR-V each, and no
    /// floor twin.
    pub fn is_shared(self) -> bool {
        matches!(self, Kernel::Blur | Kernel::DepthMip | Kernel::Accumulate | Kernel::TapDepth)
    }

    /// The per-technique kernels, each built also as its floor twin (`FLOOR_KERNEL`).
    pub fn has_floor_twin(self) -> bool {
        !self.is_shared()
    }

    /// The specialisation constants the kernel reads, from a pass's push constants: (mode, half
    /// taps, directions per cell, pattern side, MIP levels, tap depth), as `SPEC_MODE` …
    /// `SPEC_TAP_DEPTH`. The shared kernels keep only theirs (the blur its mode and pattern, the
    /// prefilters their level in `mode`, the compact one its format) and zeros, so one pipeline
    /// of each serves every plan.
    pub fn spec_constants(self, push: &AoPush) -> [i32; 6] {
        match self {
            Kernel::Blur => [push.mode, 0, 0, push.pattern, 0, 0],
            Kernel::DepthMip | Kernel::Accumulate => [push.mode, 0, 0, 0, 0, 0],
            Kernel::TapDepth => [push.mode, 0, 0, 0, 0, push.tap_depth],
            Kernel::Full | Kernel::Line | Kernel::Transport | Kernel::Cross => {
                [push.mode, push.half_taps, push.dir_count, push.pattern, push.mip_levels, push.tap_depth]
            }
        }
    }
}

/// One pass of a plan.
#[derive(Clone, Copy, Debug)]
pub struct Pass {
    pub id: PassId,
    pub kernel: Kernel,
    pub push: AoPush,
}

/// An image a pass reads or writes, besides the G-buffer and the frame table that every AO pass
/// reads; named as its binding in build.rs's table.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PassImage {
    /// `OCC_LINE`: pass 1's OCC, or its near occupancy (r32f).
    OccLine,
    /// `LINE_SUMS`: pass 1's polar-weighted sums (rg32f).
    LineSums,
    /// `AO_RAW`: the unblurred AO.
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
}

impl PassImage {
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
        }
    }
}

impl Pass {
    /// The images this pass writes, from its kernel and mode.
    pub fn writes(&self) -> Vec<PassImage> {
        let mode = self.push.mode;
        match self.kernel {
            Kernel::Full | Kernel::Transport | Kernel::Cross => vec![PassImage::AoRaw],
            Kernel::Line if mode & LINE_WRITES_AO != 0 => vec![PassImage::AoRaw],
            Kernel::Line => {
                let mut images = Vec::new();
                // the near occupancy, or (with neither sums nor near) the line's OCC
                if mode & LINE_WRITES_NEAR != 0 || mode & LINE_WRITES_SUMS == 0 {
                    images.push(PassImage::OccLine);
                }
                if mode & LINE_WRITES_SUMS != 0 {
                    images.push(PassImage::LineSums);
                }
                images
            }
            Kernel::Blur if mode == BLUR_X => vec![PassImage::AoBlurX],
            Kernel::Blur => vec![PassImage::Ao],
            Kernel::DepthMip => vec![PassImage::DepthMip],
            Kernel::Accumulate => vec![PassImage::AoTemporal, PassImage::History],
            Kernel::TapDepth => vec![PassImage::TapDepth],
        }
    }

    /// The images this pass reads besides the G-buffer and the frame table, from its kernel,
    /// mode and `technique` (ao_transport.comp: the polar forms read pass 1's sums, the cell
    /// transport its near occupancy too, every other form pass 1's OCC).
    pub fn reads(&self, technique: Technique) -> Vec<PassImage> {
        let mut images = match self.kernel {
            Kernel::Transport => {
                let polar = technique.weighted_sums() && (self.push.mode == TRANSPORT_SEPARABLE || self.push.mode == TRANSPORT_POLAR);
                match (polar, self.push.mode == TRANSPORT_SEPARABLE) {
                    (true, true) => vec![PassImage::LineSums, PassImage::OccLine],
                    (true, false) => vec![PassImage::LineSums],
                    (false, _) => vec![PassImage::OccLine],
                }
            }
            Kernel::Blur if self.push.mode == BLUR_Y => vec![PassImage::AoBlurX],
            Kernel::Blur => vec![PassImage::AoRaw],
            Kernel::Accumulate => {
                let input = if self.push.mode & ACCUMULATE_READS_BLURRED != 0 { PassImage::Ao } else { PassImage::AoRaw };
                vec![input, PassImage::History, PassImage::PrevGbuffer]
            }
            Kernel::Full | Kernel::Line | Kernel::Cross | Kernel::DepthMip | Kernel::TapDepth => Vec::new(),
        };
        let taps_pass = matches!(self.kernel, Kernel::Full | Kernel::Line | Kernel::Transport | Kernel::Cross);
        // the compact chain holds the MIP's levels too
        if taps_pass && self.push.tap_depth != TAP_DEPTH_GBUFFER {
            images.push(PassImage::TapDepth);
        } else if taps_pass && self.push.mip_levels > 0 {
            images.push(PassImage::DepthMip);
        }
        images
    }
}

/// The images a plan reads and writes besides the G-buffer.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PlanImages {
    /// Pass 1's OCC, or its near occupancy (r32f).
    pub occ_line: bool,
    /// Pass 1's polar-weighted sums (rg32f).
    pub line_sums: bool,
    pub ao_raw: bool,
    pub ao_blurred: bool,
    /// The separable blur's x pass (r32f).
    pub ao_blur_x: bool,
    /// The depth MIP (its levels, rgba32f).
    pub depth_mip: bool,
    /// The accumulation's images: its output, the history (twice: read and written) and the
    /// previous G-buffer.
    pub temporal: bool,
    /// The compact taps' depth chain: its format ([`TapDepth::R32f`] or [`TapDepth::R16f`])
    /// and whether it holds the MIP's levels.
    pub tap_depth: Option<(TapDepth, bool)>,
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
}

impl Plan {
    pub fn new(params: &AoParams, intrinsics: Intrinsics, width: u32, height: u32) -> Plan {
        let frames = FrameTable::new(params);
        let push_for = |half_taps: u32, mode: i32| AoPush {
            size: [width as i32, height as i32],
            principal: intrinsics.principal,
            inv_focal: 1.0 / intrinsics.focal,
            radius: params.radius,
            step_scale: params.radius * intrinsics.focal / half_taps as f32,
            half_taps: half_taps as i32,
            pattern: params.pattern as i32,
            dir_count: frames.dir_count as i32,
            mode,
            weight_sigma: params.weight_sigma,
            tap_layout: match params.layout {
                TapLayout::World => TAP_LAYOUT_WORLD,
                TapLayout::Pixel => TAP_LAYOUT_PIXEL,
            },
            mip_levels: if params.depth_mip { DEPTH_MIP_LEVELS as i32 } else { 0 },
            tap_depth: match params.tap_depth {
                TapDepth::Gbuffer => TAP_DEPTH_GBUFFER,
                TapDepth::R32f => TAP_DEPTH_R32F,
                TapDepth::R16f => TAP_DEPTH_R16F,
            },
        };
        // Passes whose taps' normals are read (the transport's geometric weight) read the
        // G-buffer at their taps whatever the parameters say.
        let with_normals = |push: AoPush| AoPush { tap_depth: TAP_DEPTH_GBUFFER, ..push };
        let h = params.half_taps();
        let weighted = params.technique.weighted_sums();
        let line_x = |mode: i32| Pass { id: PassId::AoLineX, kernel: Kernel::Line, push: push_for(h, mode) };
        let pass_y = |id: PassId, mode: i32| {
            let push = push_for(h, mode);
            let push = if mode == TRANSPORT_SEPARABLE || mode == TRANSPORT_WHOLE_LINES { with_normals(push) } else { push };
            Pass { id, kernel: Kernel::Transport, push }
        };
        let cross = |mode: i32| Pass { id: PassId::AoCross, kernel: Kernel::Cross, push: push_for(h, mode) };
        let mut passes = match params.variant {
            Variant::Full => vec![Pass { id: PassId::AoFull, kernel: Kernel::Full, push: push_for(h, 0) }],
            // Weighted-sum estimators: pass 1 writes its polar sums and its near occupancy (the
            // cell transport); HBAO: its OCC (the adjacent lines' transport).
            Variant::Separable | Variant::SeparableGlobal => {
                let pass1 = if weighted { LINE_WRITES_SUMS | LINE_WRITES_NEAR } else { 0 };
                vec![line_x(pass1), pass_y(PassId::AoTransportY, TRANSPORT_SEPARABLE)]
            }
            Variant::SeparableNaive if params.two_pass_cross => vec![line_x(0), pass_y(PassId::AoNaiveY, TRANSPORT_NAIVE)],
            Variant::SeparablePolar if params.two_pass_cross => vec![line_x(LINE_WRITES_SUMS), pass_y(PassId::AoPolarY, TRANSPORT_POLAR)],
            Variant::SeparableNaive => vec![cross(CROSS_NAIVE)],
            Variant::SeparablePolar => vec![cross(CROSS_POLAR)],
            Variant::SeparableWholeLines => vec![line_x(0), pass_y(PassId::AoWholeLinesY, TRANSPORT_WHOLE_LINES)],
            Variant::SingleAxis => vec![Pass { id: PassId::AoLine, kernel: Kernel::Line, push: push_for(h, LINE_WRITES_AO) }],
            // Twice the taps over the same radius: h' = k steps per half-line.
            Variant::SingleAxis2k => {
                vec![Pass { id: PassId::AoLine2k, kernel: Kernel::Line, push: push_for(params.size, LINE_WRITES_AO) }]
            }
        };
        // The prefilters first: the compact chain (which carries the MIP's levels as depths) for
        // the passes whose taps read it, the depth MIP for those that read G-buffer taps through it.
        let reads = |image: PassImage| passes.iter().any(|p| p.reads(params.technique).contains(&image));
        let mut prefilters = Vec::new();
        if reads(PassImage::TapDepth) {
            prefilters.push(Pass { id: PassId::TapDepth, kernel: Kernel::TapDepth, push: push_for(h, 0) });
        }
        if reads(PassImage::DepthMip) {
            prefilters.push(Pass { id: PassId::DepthMip, kernel: Kernel::DepthMip, push: with_normals(push_for(h, 0)) });
        }
        passes.splice(0..0, prefilters);
        let blur = || {
            let blur = |id: PassId, mode: i32| Pass { id, kernel: Kernel::Blur, push: with_normals(push_for(h, mode)) };
            match params.blur_kind {
                BlurKind::Bilateral => vec![blur(PassId::AoBlur, BLUR_BILATERAL)],
                BlurKind::Separable => vec![blur(PassId::AoBlurX, BLUR_X), blur(PassId::AoBlurY, BLUR_Y)],
                BlurKind::Box => vec![blur(PassId::AoBlur, BLUR_BOX)],
            }
        };
        let accumulate = |blurred: bool, t: &super::temporal::Temporal| Pass { id: PassId::AoAccumulate, kernel: Kernel::Accumulate, push: push_for(h, t.mode(blurred)) };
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
        Plan { params: *params, passes, frames, floor: false }
    }

    /// The same passes with the AO kernels' floor twins.
    pub fn floor_twin(self) -> Plan {
        Plan { floor: true, ..self }
    }

    /// The images the plan's passes write ([`Pass::writes`]).
    pub fn images(&self) -> PlanImages {
        let written: Vec<PassImage> = self.passes.iter().flat_map(Pass::writes).collect();
        PlanImages {
            occ_line: written.contains(&PassImage::OccLine),
            line_sums: written.contains(&PassImage::LineSums),
            ao_raw: true,
            ao_blurred: written.contains(&PassImage::Ao),
            ao_blur_x: written.contains(&PassImage::AoBlurX),
            depth_mip: written.contains(&PassImage::DepthMip),
            temporal: written.contains(&PassImage::AoTemporal),
            tap_depth: written.contains(&PassImage::TapDepth).then_some((self.params.tap_depth, self.params.depth_mip)),
        }
    }

    /// The image that holds the plan's final AO: the image its last pass writes (the blur's, the
    /// accumulation's, or the unblurred AO). The accumulation followed by the blur hands the
    /// blur its output through the unblurred AO's image (`AoPasses`, `cpu::run_plan`).
    pub fn output(&self) -> PassImage {
        match self.passes.last().map(|p| p.kernel) {
            Some(Kernel::Blur) => PassImage::Ao,
            Some(Kernel::Accumulate) => PassImage::AoTemporal,
            _ => PassImage::AoRaw,
        }
    }

    /// Taps per pixel of the AO passes of `technique`'s `variant` at size k (the blur excluded):
    /// the depth samples a pixel's AO takes.
    pub fn ao_taps_per_pixel(technique: Technique, variant: Variant, size: u32) -> u64 {
        let params = AoParams { technique, variant, size, blur: false, ..AoParams::default() };
        let plan = Plan::new(&params, Intrinsics { focal: 1.0, principal: [0.5, 0.5] }, 1, 1);
        plan.passes.iter().map(|p| Plan::taps_per_pixel(p, technique)).sum()
    }

    /// Estimator taps per pixel of each pass (the blur's taps are its window). A pass-1 line
    /// that also writes its near occupancy walks three more taps (two without a centre tap);
    /// a polar line skips its centre (it weighs nothing).
    pub fn taps_per_pixel(pass: &Pass, technique: Technique) -> u64 {
        let (center_tap, star) = (technique.center_tap(), technique.full_is_star());
        let h = pass.push.half_taps as u64;
        let polar = match pass.kernel {
            Kernel::Line => pass.push.mode & LINE_WRITES_SUMS != 0,
            Kernel::Cross => pass.push.mode == CROSS_POLAR && technique.weighted_sums(),
            Kernel::Transport => pass.push.mode == TRANSPORT_POLAR || (pass.push.mode == TRANSPORT_SEPARABLE && technique.weighted_sums()),
            _ => false,
        };
        let line = 2 * h + u64::from(center_tap && !polar);
        let near = 2 + u64::from(center_tap);
        match pass.kernel {
            Kernel::Full if star => pass.push.dir_count as u64 * line,
            Kernel::Full => (2 * h + 1) * (2 * h + 1),
            Kernel::Line if pass.push.mode & LINE_WRITES_NEAR != 0 => line + near,
            Kernel::Line | Kernel::Transport => line,
            Kernel::Cross => 2 * line,
            // a copy, or the history, not an estimator: no taps
            Kernel::DepthMip | Kernel::TapDepth | Kernel::Accumulate => 0,
            Kernel::Blur => {
                let r = (pass.push.pattern / 2) as u64;
                if pass.push.mode == BLUR_X || pass.push.mode == BLUR_Y {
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
        assert_eq!(polar.passes[1].reads(Technique::Crytek), [LineSums]);
        let cell = plan(Technique::Vo, Variant::Separable);
        assert_eq!(cell.passes[0].writes(), [OccLine, LineSums]);
        assert_eq!(cell.passes[1].reads(Technique::Vo), [LineSums, OccLine]);
        let naive = two_pass(Technique::Hbao, Variant::SeparableNaive);
        assert_eq!(naive.passes[0].writes(), [OccLine]);
        assert_eq!(naive.passes[1].reads(Technique::Hbao), [OccLine]);
        assert_eq!((naive.passes[2].reads(Technique::Hbao), naive.passes[2].writes()), (vec![AoRaw], vec![Ao]));
        let line = plan(Technique::Gtao, Variant::SingleAxis);
        assert_eq!(line.passes[0].writes(), [AoRaw]);
        assert_eq!(
            line.images(),
            PlanImages { occ_line: false, line_sums: false, ao_raw: true, ao_blurred: true, ao_blur_x: false, depth_mip: false, temporal: false, tap_depth: None }
        );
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
            let images = one.images();
            assert!(!images.occ_line && !images.line_sums, "{images:?}");
            let taps = |p: &Plan| p.passes.iter().map(|pass| Plan::taps_per_pixel(pass, technique)).sum::<u64>();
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
        assert_eq!(polar.passes[1].reads(Technique::Crytek), [TapDepth]);
        assert_eq!(polar.passes[2].reads(Technique::Crytek), [AoRaw]);
        assert_eq!(polar.images().tap_depth, Some((super::TapDepth::R32f, false)));
        let cell = plan_of(AoParams { technique: Technique::Vo, tap_depth: super::TapDepth::R16f, depth_mip: true, ..one_pass_blur() });
        // the transport reads its taps' normals through the rgba32f MIP, so both prefilters run
        let ids = [PassId::TapDepth, PassId::DepthMip, PassId::AoLineX, PassId::AoTransportY, PassId::AoBlur];
        assert_eq!(cell.passes.iter().map(|p| p.id).collect::<Vec<_>>(), ids);
        assert_eq!(cell.passes[2].reads(Technique::Vo), [TapDepth]);
        assert_eq!(cell.passes[3].reads(Technique::Vo), [LineSums, OccLine, DepthMip]);
        assert_eq!(cell.images().tap_depth, Some((super::TapDepth::R16f, true)));
        assert!(cell.images().depth_mip);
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
        assert_eq!((sep.passes[n - 2].reads(Technique::Crytek), sep.passes[n - 2].writes()), (vec![AoRaw], vec![AoBlurX]));
        assert_eq!((sep.passes[n - 1].reads(Technique::Crytek), sep.passes[n - 1].writes()), (vec![AoBlurX], vec![Ao]));
        assert_eq!(Plan::taps_per_pixel(&sep.passes[n - 1], Technique::Crytek), 5);
        let boxed = plan_of(AoParams { blur_kind: BlurKind::Box, ..AoParams::default() });
        assert_eq!(boxed.passes.last().map(|p| (p.id, p.push.mode)), Some((PassId::AoBlur, BLUR_BOX)));
    }
}
