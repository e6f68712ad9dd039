//! One way for an experiment to hand over its results: a report that knows its files. Every
//! experiment (`table1`, `tradeoff`, `ablation`) returns a report, and `write(dir)` writes its
//! Markdown, CSV, JSON and pictures there, so the command line only chooses the folder.

use crate::error::{Error, Result};
use std::path::{Path, PathBuf};

pub trait Report {
    /// Writes the report's files into `dir` (created if missing) and returns their paths.
    fn write(&self, dir: &Path) -> Result<Vec<PathBuf>>;
}

/// Writes `text` to `dir/name`, with the path in the error.
pub(crate) fn write_text(dir: &Path, name: &str, text: &str) -> Result<PathBuf> {
    let path = dir.join(name);
    std::fs::write(&path, text).map_err(|source| Error::Io { path: path.clone(), source })?;
    Ok(path)
}
