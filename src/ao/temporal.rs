//! Accumulation over frames (temporal AO): the settings of the accumulation pass, the
//! low-discrepancy rotation of the frame table from one frame to the next, and the reprojection
//! block the pass reads each frame. No GPU code: `gpu::Frame` uploads the block, the CPU twin
//! (`cpu::temporal`) reads the same one.
//!
//! The history is an exponential moving average whose weight starts as a running mean:
//!
//! ```text
//! A_n(p) = (1 − w) H(p') + w a_n(p),   w = max(1 / (c + 1), 1 / N_p),   c' = min(c + 1, N_p)
//! ```
//!
//! with a_n this frame's AO, H and c the history and its frame count reprojected to p' (where p
//! was in the previous frame), and N_p the pixel's history length. For a still camera the first
//! N frames are their exact running mean; after N, every frame weighs 1/N, so the history follows
//! a scene that changes, in one image of (A, c) instead of the N images a windowed mean would
//! keep. Where the history is rejected (p was not visible in the previous frame), c = 0 and the
//! pixel starts a new mean.
//!
//! A moving camera makes the history wrong in three ways (docs/findings.md, "Accumulation while
//! the camera moves"): it was seen from another view (lag), each reprojection resamples it
//! (resampling), and a history that should have been kept is thrown away or one that should not
//! is kept (rejection). [`Accumulator`] holds the answers engines use to each, every one a choice
//! against the first accumulator's ([`Accumulator::CLASSIC`]):
//!
//! - [`HistoryFilter`]: the history read with a Catmull-Rom filter (Karis 2014) instead of the
//!   bilinear one, whose blur compounds frame after frame;
//! - [`HistoryClip`]: the history clipped to this frame's 3 × 3 neighbourhood, its min–max or
//!   its mean ± γσ (Salvi 2016), where the pixel moved;
//! - [`Rejection`]: a history tap rejected beyond a distance from p's tangent plane relative to
//!   the pixel's footprint, not a fixed fraction of R;
//! - [`HistoryBlend`]: N_p short where the pixel moved and the count cut by the clip distance,
//!   so a still region keeps its long history while a changing one shortens it.
//!
//! On a still camera each of them but the min–max clamp leaves the running mean exactly as it
//! was: at a pixel centre the Catmull-Rom read is not made, and the variance clip and the
//! adaptive blend act only on a pixel that moved (its surface off its own centre in the
//! previous frame, by more than 1/1024 px on an axis): the history of a surface seen the same
//! way is not stale, and clipping it would only hold it inside one frame's noise. (The min–max
//! clamp bounds every pixel, still or not, as it always did.)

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

/// How the history is read at its reprojected place s.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, strum::IntoStaticStr, strum::EnumMessage, strum::VariantArray)]
#[strum(serialize_all = "kebab-case")]
pub enum HistoryFilter {
    /// The 2 × 2 texels around s, bilinear weights over the ones that saw p's surface.
    Bilinear,
    /// The 4 × 4 texels around s, Catmull-Rom weights (they reproduce a linear ramp exactly),
    /// held to the AO's range [0, 1]; where a texel of the 4 × 4 did not see p's surface, the
    /// bilinear read.
    CatmullRom,
}
super::technique::impl_name_traits!(HistoryFilter, "history filter");

/// What bounds the reprojected history by this frame's 3 × 3 neighbourhood (covered pixels).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, strum::IntoStaticStr, strum::EnumMessage, strum::VariantArray)]
#[strum(serialize_all = "lowercase")]
pub enum HistoryClip {
    /// Nothing: the history as reprojected.
    Off,
    /// The neighbourhood's min–max, on every pixel (still or moving).
    Minmax,
    /// The neighbourhood's mean ± γσ, on a pixel that moved (Salvi 2016).
    Variance,
}
super::technique::impl_name_traits!(HistoryClip, "history clip");

/// When a history texel counts as p's surface seen in the previous frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, strum::IntoStaticStr, strum::EnumMessage, strum::VariantArray)]
#[strum(serialize_all = "lowercase")]
pub enum Rejection {
    /// Within [`Temporal::depth_tolerance`] × R of p's tangent plane (and the normal test).
    Fixed,
    /// Within [`Temporal::footprint_tolerance`] pixel footprints of p's tangent plane (and the
    /// normal test): the footprint is the length one pixel covers on that plane at p's previous
    /// depth, z' / (f' max(|n' · v'|, 1/4)), so the bound follows the depth and the slope instead of
    /// the radius.
    Footprint,
}
super::technique::impl_name_traits!(Rejection, "rejection");

/// The weight this frame gets against the history.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, strum::IntoStaticStr, strum::EnumMessage, strum::VariantArray)]
#[strum(serialize_all = "lowercase")]
pub enum HistoryBlend {
    /// One N for the frame: w = max(1/(c+1), 1/N).
    Fixed,
    /// N_p = [`Temporal::moving_history`] where the pixel moved, N where it did not; and a
    /// history the clip moved by Δ keeps c β / (β + Δ) of its count (β: the clip box's half
    /// width, at least 1/1024), so a history far outside the neighbourhood restarts.
    Adaptive,
}
super::technique::impl_name_traits!(HistoryBlend, "history blend");

/// The accumulation's choices, as the kernel is specialised for them (`Mode::Accumulate`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Accumulator {
    pub filter: HistoryFilter,
    pub clip: HistoryClip,
    pub rejection: Rejection,
    pub blend: HistoryBlend,
}

impl Accumulator {
    /// The first accumulator (#21), which the stored runs of docs/findings.md before #34 used.
    pub const CLASSIC: Accumulator = Accumulator { filter: HistoryFilter::Bilinear, clip: HistoryClip::Off, rejection: Rejection::Fixed, blend: HistoryBlend::Fixed };
    /// The default: the combination that measured best on a moving camera, without the
    /// Catmull-Rom read, which the adaptive blend's short moving history leaves nothing to gain
    /// from at its cost (docs/findings.md, "Accumulation while the camera moves").
    pub const ENGINE: Accumulator = Accumulator { filter: HistoryFilter::Bilinear, clip: HistoryClip::Variance, rejection: Rejection::Footprint, blend: HistoryBlend::Adaptive };
}

/// The accumulation pass's settings; `sepao temporal` reads them as flags (`--classic` there
/// sets the four choices to [`Accumulator::CLASSIC`] unless given).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, serde::Deserialize, clap::Args)]
#[serde(from = "StoredTemporal")]
pub struct Temporal {
    /// N: a running mean for N frames, then an exponential history of weight 1/N.
    #[arg(long, default_value_t = Temporal::default().history)]
    pub history: u32,
    /// Where the blur runs: before the accumulation (on each frame) or after it.
    #[arg(long = "blur-order", id = "blur_order", value_name = "BLUR_ORDER", default_value_t = Temporal::default().blur)]
    pub blur: BlurOrder,
    /// How the history is read at its reprojected place: bilinear or catmull-rom.
    #[arg(long = "history-filter", value_name = "FILTER", default_value_t = Temporal::default().filter)]
    pub filter: HistoryFilter,
    /// What bounds the history by this frame's 3 × 3 neighbourhood: off, minmax (every pixel) or
    /// variance (mean ± γσ, where the pixel moved).
    #[arg(long, default_value_t = Temporal::default().clip, default_value_if("classic", clap::builder::ArgPredicate::Equals("true".into()), "off"))]
    pub clip: HistoryClip,
    /// γ of the variance clip: the box is the neighbourhood's mean ± γσ.
    #[arg(long, default_value_t = Temporal::default().gamma)]
    pub gamma: f32,
    /// When a history texel is p's surface: fixed (0.1 R from p's tangent plane) or footprint
    /// (two pixel footprints from it).
    #[arg(long, default_value_t = Temporal::default().rejection, default_value_if("classic", clap::builder::ArgPredicate::Equals("true".into()), "fixed"))]
    pub rejection: Rejection,
    /// This frame's weight: fixed (one N) or adaptive (the moving history where a pixel moved,
    /// the count cut by the clip distance).
    #[arg(long, default_value_t = Temporal::default().blend, default_value_if("classic", clap::builder::ArgPredicate::Equals("true".into()), "fixed"))]
    pub blend: HistoryBlend,
    /// The adaptive blend's N for a pixel that moved.
    #[arg(long = "moving-history", default_value_t = Temporal::default().moving_history)]
    pub moving_history: u32,
    /// Fixed rejection: a history tap whose surface lies farther than this from p's tangent
    /// plane, as a fraction of R.
    #[arg(skip = Temporal::default().depth_tolerance)]
    pub depth_tolerance: f32,
    /// Footprint rejection: the same distance in pixel footprints.
    #[arg(skip = Temporal::default().footprint_tolerance)]
    pub footprint_tolerance: f32,
    /// Reject a history tap whose normal makes a cosine below this with p's.
    #[arg(skip = Temporal::default().normal_cos)]
    pub normal_cos: f32,
}

impl Default for Temporal {
    fn default() -> Self {
        Temporal::with(Accumulator::ENGINE)
    }
}

/// A `Temporal` as JSON stores it: a report written before a field existed ran the first
/// accumulator's choice for it (its `clamp` was the min–max clip).
#[derive(serde::Deserialize)]
struct StoredTemporal {
    history: u32,
    blur: BlurOrder,
    #[serde(default)]
    clamp: bool,
    clip: Option<HistoryClip>,
    gamma: Option<f32>,
    filter: Option<HistoryFilter>,
    rejection: Option<Rejection>,
    blend: Option<HistoryBlend>,
    moving_history: Option<u32>,
    depth_tolerance: f32,
    footprint_tolerance: Option<f32>,
    normal_cos: f32,
}

impl From<StoredTemporal> for Temporal {
    fn from(s: StoredTemporal) -> Temporal {
        let classic = Temporal::with(Accumulator::CLASSIC);
        Temporal {
            history: s.history,
            blur: s.blur,
            filter: s.filter.unwrap_or(classic.filter),
            clip: s.clip.unwrap_or(if s.clamp { HistoryClip::Minmax } else { classic.clip }),
            gamma: s.gamma.unwrap_or(classic.gamma),
            rejection: s.rejection.unwrap_or(classic.rejection),
            blend: s.blend.unwrap_or(classic.blend),
            moving_history: s.moving_history.unwrap_or(classic.moving_history),
            depth_tolerance: s.depth_tolerance,
            footprint_tolerance: s.footprint_tolerance.unwrap_or(classic.footprint_tolerance),
            normal_cos: s.normal_cos,
        }
    }
}

/// The largest history N.
pub const MAX_HISTORY: u32 = 1 << 16;

impl Temporal {
    /// The settings with these choices and the default numbers.
    pub const fn with(choices: Accumulator) -> Temporal {
        Temporal {
            history: 64,
            blur: BlurOrder::Before,
            filter: choices.filter,
            clip: choices.clip,
            gamma: 1.0,
            rejection: choices.rejection,
            blend: choices.blend,
            moving_history: 2,
            depth_tolerance: 0.1,
            footprint_tolerance: 2.0,
            normal_cos: 0.9,
        }
    }

    /// The four choices.
    pub fn accumulator(&self) -> Accumulator {
        Accumulator { filter: self.filter, clip: self.clip, rejection: self.rejection, blend: self.blend }
    }

    /// These settings with other choices.
    pub fn choosing(self, choices: Accumulator) -> Temporal {
        Temporal { filter: choices.filter, clip: choices.clip, rejection: choices.rejection, blend: choices.blend, ..self }
    }

    /// The choices in words, as a report states them.
    pub fn describe(&self) -> String {
        let clip = match self.clip {
            HistoryClip::Off => "no clip".to_string(),
            HistoryClip::Minmax => "the history clamped to the 3 × 3 min–max".to_string(),
            HistoryClip::Variance => format!("the history clipped to the 3 × 3 mean ± {}σ where the pixel moved", self.gamma),
        };
        let rejection = match self.rejection {
            Rejection::Fixed => format!("{} R", self.depth_tolerance),
            Rejection::Footprint => format!("{} pixel footprints", self.footprint_tolerance),
        };
        let blend = match self.blend {
            HistoryBlend::Fixed => "one N for the frame".to_string(),
            HistoryBlend::Adaptive => format!("N = {} where the pixel moved and the count cut by the clip distance", self.moving_history.min(self.history)),
        };
        format!(
            "the history read {}, {clip}, rejected beyond {rejection} from the tangent plane or below a normal cosine of {}, {blend}{}",
            if self.filter == HistoryFilter::CatmullRom { "by Catmull-Rom" } else { "bilinearly" },
            self.normal_cos,
            if self.accumulator() == Accumulator::CLASSIC { " (the classic accumulator)" } else if self.accumulator() == Accumulator::ENGINE { " (the engine accumulator, the default)" } else { "" }
        )
    }

    pub fn validate(&self) -> Result<()> {
        if !(1..=MAX_HISTORY).contains(&self.history) {
            return Err(Error::InvalidParameter(format!("history {}: the accumulated frames must be between 1 and {MAX_HISTORY}", self.history)));
        }
        if !(1..=MAX_HISTORY).contains(&self.moving_history) {
            return Err(Error::InvalidParameter(format!("moving history {}: the frames a moving pixel keeps must be between 1 and {MAX_HISTORY}", self.moving_history)));
        }
        if !(self.gamma.is_finite() && self.gamma > 0.0) {
            return Err(Error::InvalidParameter(format!("gamma {}: the variance clip's box is the mean ± γσ, γ must be a positive number", self.gamma)));
        }
        if !(self.depth_tolerance.is_finite() && self.depth_tolerance > 0.0) {
            return Err(Error::InvalidParameter(format!("depth tolerance {}: must be a positive fraction of R", self.depth_tolerance)));
        }
        if !(self.footprint_tolerance.is_finite() && self.footprint_tolerance > 0.0) {
            return Err(Error::InvalidParameter(format!("footprint tolerance {}: must be a positive number of pixel footprints", self.footprint_tolerance)));
        }
        if !(self.normal_cos.is_finite() && (-1.0..=1.0).contains(&self.normal_cos)) {
            return Err(Error::InvalidParameter(format!("normal cosine {}: must lie in [-1, 1]", self.normal_cos)));
        }
        Ok(())
    }

    /// The mode the accumulation kernel runs in, reading the blurred AO or the unblurred.
    pub fn mode(&self, blurred_input: bool) -> super::plan::Mode {
        super::plan::Mode::Accumulate { blurred_input, accumulator: self.accumulator() }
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
    /// (γ, footprint tolerance, moving N, 0).
    pub adapt: [f32; 4],
}

impl ReprojectionBlock {
    /// The block for a frame seen through `view` whose history was made through
    /// `previous_view` with `previous_intrinsics` (None: no history, the frame starts one).
    pub fn new(view: Mat4, previous: Option<(Mat4, Intrinsics)>, temporal: &Temporal, radius: f32) -> ReprojectionBlock {
        let (to_previous, intrinsics, has) = match previous {
            // the same view: exactly the identity, not its product with its rounded inverse
            Some((previous_view, intrinsics)) if previous_view == view => (Mat4::IDENTITY, intrinsics, 1.0),
            Some((previous_view, intrinsics)) => (previous_view * view.inverse(), intrinsics, 1.0),
            None => (Mat4::IDENTITY, Intrinsics { focal: 1.0, principal: [0.0, 0.0] }, 0.0),
        };
        ReprojectionBlock {
            to_previous: to_previous.to_cols_array(),
            previous_intrinsics: [1.0 / intrinsics.focal, intrinsics.principal[0], intrinsics.principal[1], 0.0],
            history: [has, temporal.history as f32, temporal.depth_tolerance * radius, temporal.normal_cos],
            adapt: [temporal.gamma, temporal.footprint_tolerance, temporal.moving_history.min(temporal.history) as f32, 0.0],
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

#[cfg(test)]
mod tests {
    use super::*;

    /// A temporal.json written before #34 (its `temporal` block as docs/results/lavapipe/temporal
    /// stores it) reads as the classic accumulator, its `clamp` as the min–max clip; one written
    /// now reads back as written.
    #[test]
    fn a_stored_report_reads_as_the_accumulator_it_ran() {
        let old = r#"{"history": 64, "blur": "before", "clamp": true, "depth_tolerance": 0.1, "normal_cos": 0.9}"#;
        let t: Temporal = serde_json::from_str(old).unwrap();
        assert_eq!(t.accumulator(), Accumulator { clip: HistoryClip::Minmax, ..Accumulator::CLASSIC });
        assert_eq!((t.history, t.gamma, t.moving_history), (64, 1.0, Temporal::with(Accumulator::CLASSIC).moving_history));
        let unclamped: Temporal = serde_json::from_str(&old.replace("true", "false")).unwrap();
        assert_eq!(unclamped.accumulator(), Accumulator::CLASSIC);
        let now = Temporal { gamma: 0.75, moving_history: 5, ..Temporal::default() };
        let again: Temporal = serde_json::from_str(&serde_json::to_string(&now).unwrap()).unwrap();
        assert_eq!(again, now);
    }

    #[test]
    fn bad_settings_name_what_is_wrong() {
        for (t, expected) in [
            (Temporal { gamma: 0.0, ..Temporal::default() }, "gamma 0"),
            (Temporal { gamma: f32::NAN, ..Temporal::default() }, "gamma NaN"),
            (Temporal { moving_history: 0, ..Temporal::default() }, "moving history 0"),
            (Temporal { footprint_tolerance: -1.0, ..Temporal::default() }, "footprint tolerance -1"),
        ] {
            let message = t.validate().unwrap_err().to_string();
            assert!(message.contains(expected), "{message}");
        }
        Temporal::default().validate().unwrap();
        Temporal::with(Accumulator::CLASSIC).validate().unwrap();
    }
}
