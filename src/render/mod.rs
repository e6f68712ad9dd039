//! The frame on the GPU: the G-buffer pass, the AO passes of a [`Plan`], and, for scenes that
//! call for them, shadow maps and the final shading ([`EffectsFrame`]).

mod ao;
mod effects;
mod gbuffer;
mod plan;
mod renderer;
mod shading;

pub use ao::{workgroup_size, AoPasses};
pub use effects::{Effect, EffectsFrame, FrameOutputs};
pub use gbuffer::{GbufferPass, MeshBuffers};
pub use plan::{
    AoPush, Kernel, Pass, Plan, PlanImages, DEPTH_MIP_LEVELS, LINE_AXIS_Y, LINE_WRITES_AO, LINE_WRITES_NEAR, LINE_WRITES_SUMS, TAP_LAYOUT_PIXEL, TAP_LAYOUT_WORLD, TRANSPORT_NAIVE,
    TRANSPORT_POLAR, TRANSPORT_SEPARABLE, TRANSPORT_WHOLE_LINES,
};
pub use renderer::{check_resolution, read_image, FrameTimings, PassTiming, Renderer, MAX_PASSES};

use crate::error::{Error, Result};
use crate::vk::{CommandBuffer, TimestampPool};
use serde::Serialize;

/// Which pass a timestamp closes: what timings, reports and tests look a pass up by (its
/// `name` is what reports print and JSON carries).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
pub enum PassId {
    #[serde(rename = "gbuffer")]
    Gbuffer,
    #[serde(rename = "depth_mip")]
    DepthMip,
    #[serde(rename = "ao_full")]
    AoFull,
    #[serde(rename = "ao_line")]
    AoLine,
    #[serde(rename = "ao_line_2k")]
    AoLine2k,
    #[serde(rename = "ao_line_x")]
    AoLineX,
    #[serde(rename = "ao_transport_y")]
    AoTransportY,
    #[serde(rename = "ao_naive_y")]
    AoNaiveY,
    #[serde(rename = "ao_polar_y")]
    AoPolarY,
    #[serde(rename = "ao_whole_lines_y")]
    AoWholeLinesY,
    #[serde(rename = "ao_blur")]
    AoBlur,
    #[serde(rename = "shadow_map")]
    ShadowMap,
    #[serde(rename = "shading")]
    Shading,
}

impl PassId {
    pub fn name(self) -> &'static str {
        match self {
            PassId::Gbuffer => "gbuffer",
            PassId::DepthMip => "depth_mip",
            PassId::AoFull => "ao_full",
            PassId::AoLine => "ao_line",
            PassId::AoLine2k => "ao_line_2k",
            PassId::AoLineX => "ao_line_x",
            PassId::AoTransportY => "ao_transport_y",
            PassId::AoNaiveY => "ao_naive_y",
            PassId::AoPolarY => "ao_polar_y",
            PassId::AoWholeLinesY => "ao_whole_lines_y",
            PassId::AoBlur => "ao_blur",
            PassId::ShadowMap => "shadow_map",
            PassId::Shading => "shading",
        }
    }

    /// The AO passes proper, what Table 1 times: the estimator's passes and the depth MIP's
    /// prefilter; not the G-buffer, the blur, the shadow maps or the shading.
    pub fn is_ao(self) -> bool {
        !matches!(self, PassId::Gbuffer | PassId::AoBlur | PassId::ShadowMap | PassId::Shading)
    }
}

impl std::fmt::Display for PassId {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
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
