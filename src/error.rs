//! The library's error type. Every failure a user's input or a driver can cause is one of these;
//! the messages say what went wrong and where, and how to fix it where there is a known fix.
//! A variant that wraps a cause names it as its `source` and leaves it out of its own message,
//! so that a chain printed whole (`{:#}` with anyhow, as `sepao` does) says each part once.

use ash::vk;
use std::path::PathBuf;

pub type Result<T, E = Error> = std::result::Result<T, E>;

#[derive(Debug, thiserror::Error)]
pub enum Error {
    #[error(
        "no Vulkan loader could be opened ({0}).\n  Install one, with a CPU driver if the machine has no GPU:\n    apt-get install -y libvulkan1 mesa-vulkan-drivers"
    )]
    NoLoader(String),

    #[error(
        "no Vulkan device found.\n  On a machine without a GPU, install Mesa's CPU driver (lavapipe):\n    apt-get install -y mesa-vulkan-drivers libvulkan1\n  and check with `vulkaninfo --summary` (package vulkan-tools)"
    )]
    NoDevice,

    #[error("no Vulkan device matches --device {wanted:?}; the devices are:\n{available}")]
    DeviceNotFound { wanted: String, available: String },

    #[error("device {0:?} has no queue family with graphics and compute")]
    NoSuitableQueue(String),

    #[error(
        "the Khronos validation layer was asked for but is not installed.\n  Install it with:\n    apt-get install -y vulkan-validationlayers"
    )]
    NoValidationLayer,

    #[error("Vulkan call {call} failed")]
    Vulkan {
        call: &'static str,
        #[source]
        result: vk::Result,
    },

    #[error("GPU memory allocation for {what} failed")]
    Allocation {
        what: String,
        #[source]
        source: gpu_allocator::AllocationError,
    },

    #[error("invalid parameter: {0}")]
    InvalidParameter(String),

    #[error("{path}: {message}")]
    Mesh { path: PathBuf, message: String },

    #[error("{path}")]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },

    #[error("{path}: cannot read image")]
    ImageRead {
        path: PathBuf,
        #[source]
        source: image::ImageError,
    },

    #[error("{path}: cannot write image")]
    ImageWrite {
        path: PathBuf,
        #[source]
        source: image::ImageError,
    },

    /// A window or its presentation: no display, a surface the device cannot present to.
    #[error("{0}")]
    Presentation(String),

    #[error("{0}")]
    Other(String),
}

/// Maps a `vk::Result` to [`Error::Vulkan`], naming the call.
pub(crate) trait VkResultExt<T> {
    fn call(self, call: &'static str) -> Result<T>;
}

impl<T> VkResultExt<T> for std::result::Result<T, vk::Result> {
    fn call(self, call: &'static str) -> Result<T> {
        self.map_err(|result| Error::Vulkan { call, result })
    }
}
