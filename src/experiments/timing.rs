//! Timing shared by the benchmark and the trade-off: GPU timestamps of recorded frames,
//! measured in interleaved rounds, and the statistics reported from them.
//!
//! These machines are noisy: one burst of load can slow every frame of whichever configuration
//! happens to be running. So [`measure_interleaved`] runs every configuration a few frames at a
//! time, round after round, and drift lands on all of them alike; a configuration's time is the
//! median over all its timed frames, and its spread is the median absolute deviation.

use crate::error::Result;
use crate::gpu::{Frame, FrameTimings};
use crate::ao::plan::Plan;
use serde::{Deserialize, Serialize};

/// Median, min and max of a sample, and its median absolute deviation.
#[derive(Clone, Copy, Debug, Serialize, Deserialize)]
pub struct Spread {
    pub median: f64,
    pub min: f64,
    pub max: f64,
    /// Median of |x − median|: a spread that one outlier does not move.
    pub mad: f64,
}

fn median_of_sorted(v: &[f64]) -> f64 {
    let n = v.len();
    if n == 0 {
        f64::NAN
    } else if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

impl Spread {
    pub fn of(values: &[f64]) -> Spread {
        let mut v = values.to_vec();
        v.sort_by(|a, b| a.total_cmp(b));
        let median = median_of_sorted(&v);
        let mut deviations: Vec<f64> = v.iter().map(|x| (x - median).abs()).collect();
        deviations.sort_by(|a, b| a.total_cmp(b));
        Spread { median, min: v.first().copied().unwrap_or(f64::NAN), max: v.last().copied().unwrap_or(f64::NAN), mad: median_of_sorted(&deviations) }
    }
}

/// How a set of configurations is timed: `rounds` rounds, in each of which every configuration
/// is recorded, runs `warmup` untimed frames and then `frames` timed ones.
#[derive(Clone, Copy, Debug, Serialize, Deserialize, clap::Args)]
pub struct Schedule {
    /// Interleaved timing rounds: every configuration runs once a round.
    #[arg(long, default_value_t = Schedule::default().rounds)]
    pub rounds: u32,
    /// Untimed frames per configuration and round, before its timed ones.
    #[arg(long, default_value_t = Schedule::default().warmup)]
    pub warmup: u32,
    /// Timed frames per configuration and round.
    #[arg(long, default_value_t = Schedule::default().frames)]
    pub frames: u32,
}

impl Default for Schedule {
    fn default() -> Self {
        Schedule { rounds: 5, warmup: 1, frames: 2 }
    }
}

impl Schedule {
    /// Timed frames per configuration.
    pub fn timed_frames(&self) -> u32 {
        self.rounds * self.frames
    }

    /// Frames run per configuration, timed or not.
    pub fn total_frames(&self) -> u64 {
        u64::from(self.rounds) * (u64::from(self.warmup) + u64::from(self.frames))
    }
}

/// Times every plan in interleaved rounds (GPU timestamps only: nothing the host does between
/// submissions is inside a timed interval). Recording builds a plan's pipelines the first time;
/// later rounds find them built. `tick` is called once per frame. Returns each plan's timed
/// frames, in round order.
pub fn measure_interleaved(frame: &mut Frame, plans: &[Plan], schedule: Schedule, tick: &dyn Fn(&Plan)) -> Result<Vec<Vec<FrameTimings>>> {
    for plan in plans {
        plan.params.validate()?;
    }
    let mut timed: Vec<Vec<FrameTimings>> = plans.iter().map(|_| Vec::with_capacity(schedule.timed_frames() as usize)).collect();
    for _ in 0..schedule.rounds {
        for (plan, frames) in plans.iter().zip(&mut timed) {
            frame.record_plan(plan.clone())?;
            for _ in 0..schedule.warmup {
                frame.run()?;
                tick(plan);
            }
            for _ in 0..schedule.frames {
                frames.push(frame.run()?);
                tick(plan);
            }
        }
    }
    Ok(timed)
}

#[cfg(test)]
mod tests {
    use super::Spread;

    #[test]
    fn spread_of_a_known_sample() {
        let s = Spread::of(&[3.0, 1.0, 2.0, 100.0, 2.5]);
        assert_eq!((s.median, s.min, s.max), (2.5, 1.0, 100.0));
        // deviations 0.5, 1.5, 0.5, 97.5, 0: median 0.5 — the outlier does not move it
        assert_eq!(s.mad, 0.5);
        assert!(Spread::of(&[]).median.is_nan());
    }
}
