//! The frame on the GPU ([`Frame`]): the G-buffer pass, the AO passes of a plan, and, for
//! scenes that call for them, shadow maps and the final shading. One pass a file, each a struct
//! with `new` and `record`; the frame owns them with the command buffer, the timestamps and the
//! readback.

mod ao_passes;
mod frame;
mod gbuffer;
mod mesh;
mod shading;
mod shadow_maps;
mod stamps;

pub use ao_passes::{depth_mip_base, tap_depth_base, workgroup_size, BENT_FORMAT};
pub use frame::{Frame, FrameOutputs};
pub use shading::AmbientLookup;
pub use stamps::{FrameTimings, PassTiming};
