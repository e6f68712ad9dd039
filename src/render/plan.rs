//! The passes of each variant, as data: which kernel runs with which push constants. The GPU
//! renderer records this plan and the CPU reference executes the very same plan, so the two
//! cannot drift apart in anything but the kernels' arithmetic.

use crate::pattern::FrameTable;
use crate::scene::Intrinsics;
use crate::technique::{AoParams, Variant};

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
}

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
}

/// `ao_line.comp` mode bits.
pub const LINE_AXIS_Y: i32 = 1;
pub const LINE_WRITES_AO: i32 = 2;
/// `ao_transport.comp` modes.
pub const TRANSPORT_SEPARABLE: i32 = 0;
pub const TRANSPORT_NAIVE: i32 = 1;

/// One pass of a plan.
#[derive(Clone, Copy, Debug)]
pub struct Pass {
    pub name: &'static str,
    pub kernel: Kernel,
    pub push: AoPush,
}

/// The images a plan reads and writes besides the G-buffer.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PlanImages {
    pub occ_line: bool,
    pub ao_raw: bool,
    pub ao_blurred: bool,
}

/// A variant's passes, and its frame table.
#[derive(Clone, Debug)]
pub struct Plan {
    pub passes: Vec<Pass>,
    pub frames: FrameTable,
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
        };
        let h = params.half_taps();
        let mut passes = match params.variant {
            Variant::Full => vec![Pass { name: "ao_full", kernel: Kernel::Full, push: push_for(h, 0) }],
            Variant::Separable | Variant::SeparableGlobal => vec![
                Pass { name: "ao_line_x", kernel: Kernel::Line, push: push_for(h, 0) },
                Pass { name: "ao_transport_y", kernel: Kernel::Transport, push: push_for(h, TRANSPORT_SEPARABLE) },
            ],
            Variant::SeparableNaive => vec![
                Pass { name: "ao_line_x", kernel: Kernel::Line, push: push_for(h, 0) },
                Pass { name: "ao_naive_y", kernel: Kernel::Transport, push: push_for(h, TRANSPORT_NAIVE) },
            ],
            Variant::SingleAxis => vec![Pass { name: "ao_line", kernel: Kernel::Line, push: push_for(h, LINE_WRITES_AO) }],
            // Twice the taps over the same radius: h' = k steps per half-line.
            Variant::SingleAxis2k => {
                vec![Pass { name: "ao_line_2k", kernel: Kernel::Line, push: push_for(params.size, LINE_WRITES_AO) }]
            }
        };
        if params.blur {
            passes.push(Pass { name: "ao_blur", kernel: Kernel::Blur, push: push_for(h, 0) });
        }
        Plan { passes, frames }
    }

    pub fn images(&self) -> PlanImages {
        PlanImages {
            occ_line: self.passes.iter().any(|p| p.kernel == Kernel::Transport),
            ao_raw: true,
            ao_blurred: self.passes.iter().any(|p| p.kernel == Kernel::Blur),
        }
    }

    /// Taps per pixel of each pass (the estimator calls; the blur's taps are its window).
    pub fn taps_per_pixel(pass: &Pass, center_tap: bool, star: bool) -> u64 {
        let h = pass.push.half_taps as u64;
        let line = 2 * h + u64::from(center_tap);
        match pass.kernel {
            Kernel::Full if star => pass.push.dir_count as u64 * line,
            Kernel::Full => (2 * h + 1) * (2 * h + 1),
            Kernel::Line | Kernel::Transport => line,
            Kernel::Blur => {
                let r = (pass.push.pattern / 2) as u64;
                (2 * r + 1) * (2 * r + 1)
            }
        }
    }
}
