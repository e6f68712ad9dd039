//! The experiments, each Options → run → Report, the report writing its own Markdown, CSV, JSON
//! and pictures ([`report::Report::write`]): the paper's Table 1 ([`table1`]), one rendered
//! frame ([`render`]), the variants against `full` ([`ablation`]), accuracy against time
//! ([`tradeoff`]) and the paper's figures ([`figures`]). What they share: timing in interleaved
//! rounds ([`timing`]) and plotting series ([`plot`]).

pub mod ablation;
pub mod figures;
pub mod plot;
pub mod render;
pub mod report;
pub mod shader_export;
pub mod table1;
pub mod timing;
pub mod temporal;
pub mod tradeoff;

/// Where the experiments that need the CPU references (`tradeoff`, `temporal`) cache them,
/// unless `--cache` says otherwise.
pub const DEFAULT_CACHE: &str = "target/truth-cache";
