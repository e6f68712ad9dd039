//! Accumulation over frames (temporal AO): the settings of the accumulation pass, the
//! low-discrepancy rotation of the frame table from one frame to the next, and the reprojection
//! block the pass reads each frame. No GPU code: `gpu::Frame` uploads the block, the CPU twin
//! (`cpu::temporal`) reads the same one.
//!
//! The history is an exponential moving average whose weight starts as a running mean:
//!
//! ```text
//! A_n(p) = (1 − w) H(p') + w a_n(p),   w = max(1 / (c + 1), 1 / N),   c' = min(c + 1, N)
//! ```
//!
//! with a_n this frame's AO, H and c the history and its frame count reprojected to p' (where p
//! was in the previous frame), and N [`Temporal::history`]. For a still camera the first N frames
//! are their exact running mean; after N, every frame weighs 1/N, so the history follows a scene
//! that changes, in one image of (A, c) instead of the N images a windowed mean would keep. Where
//! the history is rejected (p was not visible in the previous frame), c = 0 and the pixel starts
//! a new mean.

use super::Intrinsics;
use crate::error::{Error, Result};
use glam::{Mat4, Vec3, Vec4};
use serde::Serialize;

/// Frames of the rotation sequence: the rotation of frame n is that of n mod this period.
/// F₁₉, a Fibonacci number: with [`FRAME_SEQUENCE_STEP`] = F₁₈ the sequence
/// u_n = (n F₁₈ mod F₁₉) / F₁₉ is the golden-ratio (Kronecker) sequence made exactly periodic,
/// its F₁₉ values all distinct, and any run of consecutive ones as evenly spread as the golden
/// ratio's.
pub const FRAME_SEQUENCE_PERIOD: u32 = 4181;
/// F₁₈: F₁₈ / F₁₉ = 0.618034… ≈ 1/φ.
pub const FRAME_SEQUENCE_STEP: u32 = 2584;

/// u_n ∈ [0, 1): the fraction of its layout's symmetry period by which frame `index` rotates
/// every frame of the table. u_0 = 0, so frame 0 is the pattern of a single frame.
pub fn frame_rotation(index: u32) -> f64 {
    ((index as u64 * FRAME_SEQUENCE_STEP as u64) % FRAME_SEQUENCE_PERIOD as u64) as f64 / FRAME_SEQUENCE_PERIOD as f64
}

/// Checks a frame index against the sequence.
pub fn check_frame_index(index: u32) -> Result<()> {
    if index >= FRAME_SEQUENCE_PERIOD {
        return Err(Error::InvalidParameter(format!(
            "frame index {index}: the rotation sequence has {FRAME_SEQUENCE_PERIOD} frames (0 … {}); take the index modulo {FRAME_SEQUENCE_PERIOD} to run on",
            FRAME_SEQUENCE_PERIOD - 1
        )));
    }
    Ok(())
}

/// Where the geometry-aware blur runs, when the plan blurs: on each frame before it is
/// accumulated, or on the accumulated AO.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, strum::IntoStaticStr, strum::EnumMessage, strum::VariantArray)]
#[strum(serialize_all = "lowercase")]
pub enum BlurOrder {
    /// blur → accumulate: the history holds blurred AO (the default; docs/findings.md).
    Before,
    /// accumulate → blur: the history holds raw AO, and the blur runs on the accumulated image.
    After,
}

impl BlurOrder {
    pub const ALL: [BlurOrder; 2] = [BlurOrder::Before, BlurOrder::After];

}

super::technique::impl_name_traits!(BlurOrder, "blur order");

/// The accumulation pass's settings; `sepao temporal` reads the first three as flags.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, serde::Deserialize, clap::Args)]
pub struct Temporal {
    /// N: a running mean for N frames, then an exponential history of weight 1/N.
    #[arg(long, default_value_t = Temporal::default().history)]
    pub history: u32,
    /// Where the blur runs: before the accumulation (on each frame) or after it.
    #[arg(long = "blur-order", id = "blur_order", value_name = "BLUR_ORDER", default_value_t = Temporal::default().blur)]
    pub blur: BlurOrder,
    /// Clamp the reprojected history to the min–max of this frame's 3 × 3 neighbourhood.
    #[arg(long)]
    pub clamp: bool,
    /// Reject a history tap whose surface lies farther than this from p's tangent plane, as a
    /// fraction of R.
    #[arg(skip = Temporal::default().depth_tolerance)]
    pub depth_tolerance: f32,
    /// Reject a history tap whose normal makes a cosine below this with p's.
    #[arg(skip = Temporal::default().normal_cos)]
    pub normal_cos: f32,
}

impl Default for Temporal {
    fn default() -> Self {
        Temporal { history: 64, blur: BlurOrder::Before, clamp: false, depth_tolerance: 0.1, normal_cos: 0.9 }
    }
}

/// The largest history N.
pub const MAX_HISTORY: u32 = 1 << 16;

impl Temporal {
    pub fn validate(&self) -> Result<()> {
        if !(1..=MAX_HISTORY).contains(&self.history) {
            return Err(Error::InvalidParameter(format!("history {}: the accumulated frames must be between 1 and {MAX_HISTORY}", self.history)));
        }
        if !(self.depth_tolerance.is_finite() && self.depth_tolerance > 0.0) {
            return Err(Error::InvalidParameter(format!("depth tolerance {}: must be a positive fraction of R", self.depth_tolerance)));
        }
        if !(self.normal_cos.is_finite() && (-1.0..=1.0).contains(&self.normal_cos)) {
            return Err(Error::InvalidParameter(format!("normal cosine {}: must lie in [-1, 1]", self.normal_cos)));
        }
        Ok(())
    }

    /// The mode the accumulation kernel runs in, reading the blurred AO or the unblurred.
    pub fn mode(&self, blurred_input: bool) -> super::plan::Mode {
        super::plan::Mode::Accumulate { blurred_input, clamp: self.clamp }
    }
}

/// The accumulation pass's per-frame block (`Reprojection` in ao_accumulate.comp, std140): this
/// frame's view space → the previous frame's view space, the previous frame's intrinsics, the
/// history's weight and whether there is a history at all.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct ReprojectionBlock {
    /// Column-major 4 × 4: a point of this frame's view space in the previous frame's.
    pub to_previous: [f32; 16],
    /// (1 / f, cx, cy, 0) of the previous frame.
    pub previous_intrinsics: [f32; 4],
    /// (has history: 1 or 0, N, depth tolerance × R, normal cosine).
    pub history: [f32; 4],
}

impl ReprojectionBlock {
    /// The block for a frame seen through `view` whose history was made through
    /// `previous_view` with `previous_intrinsics` (None: no history, the frame starts one).
    pub fn new(view: Mat4, previous: Option<(Mat4, Intrinsics)>, temporal: &Temporal, radius: f32) -> ReprojectionBlock {
        let (to_previous, intrinsics, has) = match previous {
            Some((previous_view, intrinsics)) => (previous_view * view.inverse(), intrinsics, 1.0),
            None => (Mat4::IDENTITY, Intrinsics { focal: 1.0, principal: [0.0, 0.0] }, 0.0),
        };
        ReprojectionBlock {
            to_previous: to_previous.to_cols_array(),
            previous_intrinsics: [1.0 / intrinsics.focal, intrinsics.principal[0], intrinsics.principal[1], 0.0],
            history: [has, temporal.history as f32, temporal.depth_tolerance * radius, temporal.normal_cos],
        }
    }

    pub fn has_history(&self) -> bool {
        self.history[0] > 0.0
    }

    /// `to_previous` applied to a point.
    pub fn point_to_previous(&self, p: Vec3) -> Vec3 {
        (Mat4::from_cols_array(&self.to_previous) * Vec4::new(p.x, p.y, p.z, 1.0)).truncate()
    }

    /// `to_previous` applied to a direction.
    pub fn direction_to_previous(&self, d: Vec3) -> Vec3 {
        (Mat4::from_cols_array(&self.to_previous) * Vec4::new(d.x, d.y, d.z, 0.0)).truncate()
    }
}
