//! The frame on the GPU ([`Frame`]): the G-buffer pass, the AO passes of a [`Plan`], and, for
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

pub use crate::ao::plan::Plan;
pub use crate::ao::PassId;
pub use crate::scene::Effect;
pub use ao_passes::{depth_mip_base, workgroup_size, AoPasses};
pub use frame::{check_resolution, Frame, FrameOutputs};
pub use gbuffer::GbufferPass;
pub use mesh::MeshBuffers;
pub use shading::ShadingPass;
pub use shadow_maps::{light_view_proj, ShadowMaps};
pub use stamps::{FrameTimings, PassTiming, StampWriter, MAX_PASSES};
