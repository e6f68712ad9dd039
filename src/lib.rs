//! # sepao — Separable Approximation of Ambient Occlusion, on Vulkan
//!
//! A reference implementation of Huang, Boubekeur, Ritschel, Holländer and Eisemann,
//! *Separable Approximation of Ambient Occlusion* (Eurographics 2011 short paper), for three
//! screen-space AO techniques (Crytek SSAO, volumetric obscurance, HBAO), each in full (≈k²
//! taps) and separable (≈2k taps) form, plus the paper's ablations.
//!
//! The layout follows the architecture:
//! - [`vk`]: the thin Vulkan layer on `ash` and `gpu-allocator` (ownership rule in its docs);
//! - [`scene`]: meshes (OBJ through `tobj`, or built in) and cameras;
//! - [`render`]: the G-buffer pass and the AO passes of each variant's [`render::Plan`];
//! - `glsl/`: the kernels themselves — the reference a reader copies (see docs/shaders.md);
//! - [`reference`]: the CPU twin of every kernel, which the tests check the GPU against;
//! - [`pattern`]: the interleaved frames shared by both;
//! - [`output`], [`bench`] and [`plot`]: images, reports, the Table 1 benchmark and its plot;
//! - [`metrics`], [`ablation`], [`truth`], [`tradeoff`], [`compare`], [`figures`]: RMSE, PSNR,
//!   SSIM, FLIP and Yee 2004; the variants against `full`; the ray-traced ground truth; the
//!   accuracy/time trade-off; image comparison; the paper's Figs. 2–4.
//!
//! Frames that do more than AO (shadow maps, the final shading) are built from a scene's
//! effects by [`render::Frame`]; scene files are read by [`scene::load_scene_file`].

#![warn(unsafe_op_in_unsafe_fn)]

pub mod ablation;
pub mod ao;
pub mod bench;
pub mod compare;
pub mod error;
pub mod figures;
pub mod metrics;
pub mod output;
pub mod plot;
pub mod progress;
pub mod reference;
pub mod report;
pub mod gpu;
pub mod scene;
pub mod shaders;
pub mod still;
pub mod timing;
pub mod tradeoff;
pub mod truth;
pub mod vk;

pub use error::{Error, Result};
pub use ao::technique::{AoParams, Preset, TapLayout, Technique, Variant};

use std::sync::Arc;

/// Opens an instance and a device in one step: what every command and test starts with.
pub fn open_device(options: &vk::InstanceOptions, device: Option<&str>) -> Result<Arc<vk::Device>> {
    let instance = vk::Instance::new(options)?;
    vk::Device::new(instance, device)
}
