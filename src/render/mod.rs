//! The frame on the GPU: the G-buffer pass and the AO passes of a [`Plan`].

mod plan;
mod renderer;

pub use plan::{AoPush, Kernel, Pass, Plan, PlanImages, LINE_AXIS_Y, LINE_WRITES_AO, TRANSPORT_NAIVE, TRANSPORT_SEPARABLE};
pub use renderer::{FrameTimings, PassTiming, Renderer, MAX_PASSES};
