//! Rolling medians of the last N frames: each pass's GPU time (from the frame's timestamps)
//! and the frame's wall-clock time, for the panel and the script's `timings` step.

use crate::ao::PassId;
use crate::gpu::FrameTimings;
use serde::Serialize;
use std::collections::VecDeque;

/// The last `capacity` values of one quantity.
#[derive(Clone, Debug)]
pub struct Window {
    values: VecDeque<f64>,
    capacity: usize,
}

impl Window {
    pub fn new(capacity: usize) -> Window {
        Window { values: VecDeque::with_capacity(capacity), capacity: capacity.max(1) }
    }

    pub fn push(&mut self, value: f64) {
        if self.values.len() == self.capacity {
            self.values.pop_front();
        }
        self.values.push_back(value);
    }

    /// The median of what the window holds (the mean of the middle two for an even count).
    pub fn median(&self) -> Option<f64> {
        let mut sorted: Vec<f64> = self.values.iter().copied().collect();
        if sorted.is_empty() {
            return None;
        }
        sorted.sort_by(f64::total_cmp);
        let n = sorted.len();
        Some(if n % 2 == 1 { sorted[n / 2] } else { 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]) })
    }

    pub fn len(&self) -> usize {
        self.values.len()
    }

    pub fn capacity(&self) -> usize {
        self.capacity
    }

    pub fn is_empty(&self) -> bool {
        self.values.is_empty()
    }
}

/// The GPU times of one frame's passes, rolling.
#[derive(Clone, Debug)]
pub struct PassMedians {
    passes: Vec<(PassId, Window)>,
    capacity: usize,
}

impl PassMedians {
    pub fn new(capacity: usize) -> PassMedians {
        PassMedians { passes: Vec::new(), capacity }
    }

    /// Adds a frame's timings. A frame whose passes differ from the last one's (another plan)
    /// starts the windows again: medians of different passes do not mix.
    pub fn push(&mut self, timings: &FrameTimings) {
        let same = timings.passes.len() == self.passes.len() && timings.passes.iter().zip(&self.passes).all(|(t, (p, _))| t.pass == *p);
        if !same {
            self.passes = timings.passes.iter().map(|t| (t.pass, Window::new(self.capacity))).collect();
        }
        for (t, (_, window)) in timings.passes.iter().zip(&mut self.passes) {
            if let Some(ms) = t.gpu_ms {
                window.push(ms);
            }
        }
    }

    pub fn clear(&mut self) {
        self.passes.clear();
    }

    /// (pass, median ms) of each pass timed so far, in frame order.
    pub fn medians(&self) -> Vec<(PassId, f64)> {
        self.passes.iter().filter_map(|(p, w)| w.median().map(|m| (*p, m))).collect()
    }

    /// The sum of the passes' medians, or of the AO passes' alone (everything after the
    /// G-buffer and before the shadows and shading): what the split screen's speed-up compares.
    pub fn total(&self, ao_only: bool) -> Option<f64> {
        let medians = self.medians();
        if medians.is_empty() {
            return None;
        }
        let counts = |p: PassId| !ao_only || !matches!(p, PassId::Gbuffer | PassId::ShadowMap | PassId::Shading);
        Some(medians.iter().filter(|(p, _)| counts(*p)).map(|(_, m)| m).sum())
    }

    /// Frames in the windows (the shortest of them).
    pub fn frames(&self) -> usize {
        self.passes.iter().map(|(_, w)| w.len()).min().unwrap_or(0)
    }
}

/// What the script's `timings` step writes.
#[derive(Clone, Debug, Serialize)]
pub struct TimingsReport {
    pub window: [u32; 2],
    pub render: [u32; 2],
    pub scale: String,
    /// The swapchain's present mode (FIFO, MAILBOX, IMMEDIATE).
    pub present_mode: String,
    pub technique: String,
    pub variant: String,
    pub size: u32,
    /// Frames the medians are over.
    pub frames: usize,
    pub frame_ms: Option<f64>,
    pub frames_per_second: Option<f64>,
    pub variant_passes: Vec<PassTime>,
    pub full_passes: Vec<PassTime>,
    /// Full's AO passes over the variant's, when both ran.
    pub ao_speedup: Option<f64>,
}

#[derive(Clone, Debug, Serialize)]
pub struct PassTime {
    pub pass: String,
    pub gpu_ms: f64,
}

impl PassTime {
    pub fn list(medians: &PassMedians) -> Vec<PassTime> {
        medians.medians().into_iter().map(|(p, ms)| PassTime { pass: p.name().to_string(), gpu_ms: ms }).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_window_keeps_the_last_values_and_their_median() {
        let mut w = Window::new(3);
        assert_eq!(w.median(), None);
        for v in [5.0, 1.0, 3.0] {
            w.push(v);
        }
        assert_eq!(w.median(), Some(3.0));
        w.push(10.0); // 5 leaves: 1, 3, 10
        assert_eq!(w.median(), Some(3.0));
        w.push(20.0); // 1 leaves: 3, 10, 20
        assert_eq!(w.median(), Some(10.0));
        let mut even = Window::new(4);
        for v in [4.0, 1.0, 3.0, 2.0] {
            even.push(v);
        }
        assert_eq!(even.median(), Some(2.5));
    }
}
