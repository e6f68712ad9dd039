//! A thin Vulkan layer on `ash` 0.38 and `gpu-allocator`: just what the G-buffer pass and the
//! AO compute kernels need, one concept per file.
//!
//! # Ownership rule
//!
//! Every Vulkan object is owned by one Rust value that destroys it in `Drop`, and that value
//! holds an `Arc<Device>` (and a `Device` holds an `Arc<Instance>`). So nothing outlives what it
//! was made from: the instance outlives the device, the device outlives every buffer, image and
//! pipeline, and a value half-built when an error returns is cleaned up by the drops of the
//! parts it already holds. `Device::drop` waits for the device to go idle, drops the allocator,
//! then destroys the device; `Instance::drop` destroys the debug messenger and then the
//! instance, and the messenger chained at instance creation still reports what is leaked then.
//! Vulkan handles that need external synchronisation (the queue, the command pool) are used
//! from one thread at a time: `Device` is shared by reference, not across threads.
//!
//! `unsafe` blocks are small and each carries a `SAFETY:` line; the invariant they lean on is
//! nearly always this rule.

mod barrier;
mod buffer;
mod commands;
mod device;
mod image;
mod instance;
mod pipeline;
mod present;
mod timestamps;

pub use barrier::ImageUse;
pub use buffer::{Buffer, TexelBuffer};
pub use commands::CommandBuffer;
pub use device::{Device, DeviceInfo};
pub use image::Image;
pub use instance::{Instance, InstanceOptions, ValidationLog};
pub use pipeline::{Binding, ComputePipeline, DescriptorSet, DescriptorSetLayout, GraphicsPipeline, PipelineLayout, Sampler, VERTEX_STRIDE};
pub use device::list_devices;
pub use present::{Acquired, Semaphore, Surface, Swapchain, SwapchainRequest};
pub use timestamps::TimestampPool;
