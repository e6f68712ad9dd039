//! How a long job reports its progress without knowing how it is shown: the library calls a
//! [`Progress`], the binary passes one that draws a bar (indicatif), tests and `--quiet` runs
//! pass [`Silent`]. So the library does not depend on a terminal crate.

/// Progress through a job made of stages, each a known number of steps. `Sync`: the ray-traced
/// truths report rows from several threads.
pub trait Progress: Sync {
    /// A stage of `len` steps starts, named `what`.
    fn stage(&self, _what: &str, _len: u64) {}
    /// What the current step is about (a configuration, say).
    fn message(&self, _message: &str) {}
    /// `steps` more steps are done.
    fn advance(&self, _steps: u64) {}
    /// The stage is over.
    fn finish(&self) {}
}

/// Reports nothing.
pub struct Silent;

impl Progress for Silent {}
