//! Timing a frame: a GPU timestamp after every pass, read back as each pass's milliseconds.

use crate::ao::PassId;
use crate::error::{Error, Result};
use crate::vk::{CommandBuffer, Device, TimestampPool};
use serde::Serialize;

/// Upper bound on the timed passes of one frame; sizes the timestamp pool.
pub const MAX_PASSES: u32 = 16;

#[derive(Clone, Debug, Serialize)]
pub struct PassTiming {
    #[serde(rename = "name")]
    pub pass: PassId,
    /// GPU time from timestamps; `None` where the device has none.
    pub gpu_ms: Option<f64>,
}

#[derive(Clone, Debug, Serialize)]
pub struct FrameTimings {
    pub passes: Vec<PassTiming>,
}

impl FrameTimings {
    /// Sum of the passes that satisfy `keep`.
    pub fn sum_ms(&self, keep: impl Fn(PassId) -> bool) -> Option<f64> {
        self.passes.iter().filter(|p| keep(p.pass)).map(|p| p.gpu_ms).sum()
    }

    /// Submits `cmd`, waits, and reads the timestamps of the passes `names`.
    pub fn run(device: &Device, cmd: &CommandBuffer, stamps: Option<&TimestampPool>, names: &[PassId]) -> Result<FrameTimings> {
        device.submit_and_wait(cmd)?;
        let passes = match stamps {
            Some(t) => {
                let ns = t.read_ns(names.len() as u32 + 1)?;
                names.iter().zip(t.intervals_ms(&ns)).map(|(&pass, ms)| PassTiming { pass, gpu_ms: Some(ms) }).collect()
            }
            None => names.iter().map(|&pass| PassTiming { pass, gpu_ms: None }).collect(),
        };
        Ok(FrameTimings { passes })
    }
}

/// Writes a timestamp after each pass and remembers the passes, in order.
pub struct StampWriter<'a> {
    pool: Option<&'a TimestampPool>,
    pub passes: Vec<PassId>,
}

impl<'a> StampWriter<'a> {
    /// Resets the pool and writes the first stamp (the frame's start).
    pub fn begin(pool: Option<&'a TimestampPool>, cmd: &CommandBuffer) -> StampWriter<'a> {
        if let Some(p) = pool {
            p.reset(cmd, MAX_PASSES + 1);
            p.write(cmd, 0);
        }
        StampWriter { pool, passes: Vec::new() }
    }

    /// Marks the end of the pass `pass`. A frame has room for `MAX_PASSES` stamps after its
    /// start; one more is an error, not a write past the query pool.
    pub fn stamp(&mut self, cmd: &CommandBuffer, pass: PassId) -> Result<()> {
        if self.passes.len() as u32 >= MAX_PASSES {
            return Err(Error::Other(format!("more than {MAX_PASSES} timed passes in one frame (at {pass})")));
        }
        self.passes.push(pass);
        if let Some(p) = self.pool {
            p.write(cmd, self.passes.len() as u32);
        }
        Ok(())
    }
}
