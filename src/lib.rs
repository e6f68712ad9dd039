//! # sepao — Separable Approximation of Ambient Occlusion, on Vulkan
//!
//! A reference implementation of Huang, Boubekeur, Ritschel, Holländer and Eisemann,
//! *Separable Approximation of Ambient Occlusion* (Eurographics 2011 short paper), for the
//! paper's three screen-space AO techniques (Crytek SSAO, volumetric obscurance, HBAO) and two
//! after it (GTAO, and the visibility bitmask with GTAO's weights, `vb`), each in full (≈k²
//! taps) and separable (≈2k taps) form, plus the paper's ablations.
//!
//! The layout follows the architecture; each module depends only on those below it in this
//! list (checked by `tests/module_graph.rs`):
//! - [`viewer`]: `sepao view`, the scene live in a window (winit, a swapchain, an egui panel),
//!   the variant beside the full form, every pass's GPU time;
//! - [`experiments`]: Table 1, one rendered frame, the ablation, the accuracy/time trade-off
//!   and the paper's figures, each Options → Report, with the timing and plotting they share;
//! - [`eval`]: the image metrics (RMSE, PSNR, SSIM, FLIP, Yee 2004) and `sepao compare`;
//! - [`gpu`]: one [`gpu::Frame`] that owns the passes (G-buffer, the AO passes of a plan,
//!   shadow maps, shading), the command buffer, timestamps and readback;
//! - [`cpu`]: the CPU twin of every kernel, which the tests check the GPU against, and the
//!   ray-traced truths;
//! - [`scene`]: meshes (OBJ through `tobj`, or built in), cameras, lights and effects;
//!   scene files are read by [`scene::load_scene_file`];
//! - [`output`], [`shaders`]: images in and out; the SPIR-V `build.rs` compiled;
//! - [`ao`]: what the AO is, with no GPU code: techniques, variants, parameters, the
//!   interleaved frames, the plan of passes, the bindings and modes both sides share;
//! - [`vk`]: the thin Vulkan layer on `ash` and `gpu-allocator` (ownership rule in its docs);
//! - [`progress`], [`error`]: progress reporting, errors;
//! - `glsl/`: the kernels themselves — the reference a reader copies (see docs/shaders.md).

#![warn(unsafe_op_in_unsafe_fn)]

pub mod ao;
pub mod cpu;
pub mod error;
pub mod eval;
pub mod experiments;
pub mod gpu;
pub mod output;
pub mod progress;
pub mod scene;
pub mod shaders;
pub mod viewer;
pub mod vk;

pub use error::{Error, Result};
pub use ao::technique::{AoParams, AoScale, BlurKind, Downsample, Preset, TapDepth, TapLayout, Technique, Upsample, Variant};

use std::sync::Arc;

/// Opens an instance and a device in one step: what every command and test starts with.
pub fn open_device(options: &vk::InstanceOptions, device: Option<&str>) -> Result<Arc<vk::Device>> {
    let instance = vk::Instance::new(options)?;
    vk::Device::new(instance, device)
}
