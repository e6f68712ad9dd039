//! Judging images: the metrics (RMSE, PSNR, SSIM, FLIP, Yee 2004, axis-aligned structure) and
//! `sepao compare`, which runs them all on two image files.

pub mod compare;
pub mod metrics;
