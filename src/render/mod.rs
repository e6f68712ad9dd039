//! The frame on the GPU: the G-buffer pass, the AO passes of a [`Plan`], and, for scenes that
//! call for them, shadow maps and the final shading ([`EffectsFrame`]).

mod ao;
mod effects;
mod gbuffer;
mod renderer;
mod shading;

pub use ao::{workgroup_size, AoPasses};
pub use crate::ao::PassId;
pub use crate::scene::Effect;
pub use effects::{EffectsFrame, FrameOutputs};
pub use gbuffer::{GbufferPass, MeshBuffers};
pub use crate::ao::plan::{
    AoPush, Kernel, Pass, Plan, PlanImages, DEPTH_MIP_LEVELS, LINE_AXIS_Y, LINE_WRITES_AO, LINE_WRITES_NEAR, LINE_WRITES_SUMS, TRANSPORT_NAIVE,
    TRANSPORT_POLAR, TRANSPORT_SEPARABLE, TRANSPORT_WHOLE_LINES,
};
pub use renderer::{check_resolution, read_image, FrameTimings, PassTiming, Renderer, MAX_PASSES};

use crate::error::{Error, Result};
use crate::vk::{CommandBuffer, TimestampPool};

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
