//! The passes of each variant, as data: which kernel runs with which push constants. The GPU
//! frame records this plan and the CPU reference executes the very same plan, so the two
//! cannot drift apart in anything but the kernels' arithmetic.

use super::pattern::FrameTable;
use super::technique::{AoParams, TapLayout, Technique, Variant};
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
}

// The kernels' modes: build.rs's `MODES` table, shared with the GLSL through ao_layout.glsl.
use super::layout::{
    LINE_WRITES_AO, LINE_WRITES_NEAR, LINE_WRITES_SUMS, TAP_LAYOUT_PIXEL, TAP_LAYOUT_WORLD, TRANSPORT_NAIVE, TRANSPORT_POLAR, TRANSPORT_SEPARABLE,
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
    /// ao_blur.comp: the geometry-aware blur.
    Blur,
    /// depth_mip.comp: the depth MIP's prefilter, a dispatch for each of the `mip_levels`
    /// levels (each with its level as `mode`).
    DepthMip,
}

impl Kernel {
    /// The blur and the depth MIP's prefilter serve every technique: one SPIR-V each, and no
    /// floor twin.
    pub fn is_shared(self) -> bool {
        matches!(self, Kernel::Blur | Kernel::DepthMip)
    }

    /// The per-technique kernels, each built also as its floor twin (`FLOOR_KERNEL`).
    pub fn has_floor_twin(self) -> bool {
        !self.is_shared()
    }

    /// The specialisation constants the kernel reads, from a pass's push constants: (mode, half
    /// taps, directions per cell, pattern side, MIP levels), as `SPEC_MODE` … `SPEC_MIP_LEVELS`.
    /// The shared kernels keep only theirs (the blur its pattern, the prefilter its level in
    /// `mode`) and zeros, so one pipeline of each serves every plan.
    pub fn spec_constants(self, push: &AoPush) -> [i32; 5] {
        match self {
            Kernel::Blur => [0, 0, 0, push.pattern, 0],
            Kernel::DepthMip => [push.mode, 0, 0, 0, 0],
            Kernel::Full | Kernel::Line | Kernel::Transport => [push.mode, push.half_taps, push.dir_count, push.pattern, push.mip_levels],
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

/// The images a plan reads and writes besides the G-buffer.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PlanImages {
    /// Pass 1's OCC, or its near occupancy (r32f).
    pub occ_line: bool,
    /// Pass 1's polar-weighted sums (rg32f).
    pub line_sums: bool,
    pub ao_raw: bool,
    pub ao_blurred: bool,
    /// The depth MIP (its levels, rgba32f).
    pub depth_mip: bool,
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
        };
        let h = params.half_taps();
        let weighted = params.technique.weighted_sums();
        let line_x = |mode: i32| Pass { id: PassId::AoLineX, kernel: Kernel::Line, push: push_for(h, mode) };
        let pass_y = |id: PassId, mode: i32| Pass { id, kernel: Kernel::Transport, push: push_for(h, mode) };
        let mut passes = Vec::new();
        if params.depth_mip {
            passes.push(Pass { id: PassId::DepthMip, kernel: Kernel::DepthMip, push: push_for(h, 0) });
        }
        passes.extend(match params.variant {
            Variant::Full => vec![Pass { id: PassId::AoFull, kernel: Kernel::Full, push: push_for(h, 0) }],
            // Weighted-sum estimators: pass 1 writes its polar sums and its near occupancy (the
            // cell transport); HBAO: its OCC (the adjacent lines' transport).
            Variant::Separable | Variant::SeparableGlobal => {
                let pass1 = if weighted { LINE_WRITES_SUMS | LINE_WRITES_NEAR } else { 0 };
                vec![line_x(pass1), pass_y(PassId::AoTransportY, TRANSPORT_SEPARABLE)]
            }
            Variant::SeparableNaive => vec![line_x(0), pass_y(PassId::AoNaiveY, TRANSPORT_NAIVE)],
            Variant::SeparablePolar => vec![line_x(LINE_WRITES_SUMS), pass_y(PassId::AoPolarY, TRANSPORT_POLAR)],
            Variant::SeparableWholeLines => vec![line_x(0), pass_y(PassId::AoWholeLinesY, TRANSPORT_WHOLE_LINES)],
            Variant::SingleAxis => vec![Pass { id: PassId::AoLine, kernel: Kernel::Line, push: push_for(h, LINE_WRITES_AO) }],
            // Twice the taps over the same radius: h' = k steps per half-line.
            Variant::SingleAxis2k => {
                vec![Pass { id: PassId::AoLine2k, kernel: Kernel::Line, push: push_for(params.size, LINE_WRITES_AO) }]
            }
        });
        if params.blur {
            passes.push(Pass { id: PassId::AoBlur, kernel: Kernel::Blur, push: push_for(h, 0) });
        }
        Plan { params: *params, passes, frames, floor: false }
    }

    /// The same passes with the AO kernels' floor twins.
    pub fn floor_twin(self) -> Plan {
        Plan { floor: true, ..self }
    }

    pub fn images(&self) -> PlanImages {
        let line_modes: Vec<i32> = self.passes.iter().filter(|p| p.kernel == Kernel::Line).map(|p| p.push.mode).collect();
        PlanImages {
            occ_line: line_modes.iter().any(|m| m & LINE_WRITES_AO == 0 && (m & LINE_WRITES_NEAR != 0 || m & LINE_WRITES_SUMS == 0)),
            line_sums: line_modes.iter().any(|m| m & LINE_WRITES_SUMS != 0),
            ao_raw: true,
            ao_blurred: self.passes.iter().any(|p| p.kernel == Kernel::Blur),
            depth_mip: self.passes.iter().any(|p| p.kernel == Kernel::DepthMip),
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
            // a copy, not an estimator: no taps
            Kernel::DepthMip => 0,
            Kernel::Blur => {
                let r = (pass.push.pattern / 2) as u64;
                (2 * r + 1) * (2 * r + 1)
            }
        }
    }
}
