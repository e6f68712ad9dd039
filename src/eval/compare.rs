//! `sepao compare`: every metric for two image files, the way a user checks two renders.

use crate::error::{Error, Result};
use crate::eval::metrics::{flip, psnr, rmse, ssim, yee, RgbImage, YeeOptions};
use serde::Serialize;
use std::path::Path;

#[derive(Clone, Debug, Serialize)]
pub struct CompareReport {
    pub a: String,
    pub b: String,
    pub width: u32,
    pub height: u32,
    pub rmse: f64,
    pub psnr_db: f64,
    pub ssim: f64,
    pub flip: f64,
    pub yee_failing_pixels: usize,
    pub yee_failing_pct: f64,
    /// Whether the Yee metric calls the images visibly different (over 100 failing pixels).
    pub yee_visible: bool,
}

impl CompareReport {
    pub fn text(&self) -> String {
        format!(
            "{} vs {} ({}×{})\n  RMSE  {:.5}\n  PSNR  {:.2} dB\n  SSIM  {:.5}\n  FLIP  {:.5}\n  Yee   {} pixels fail ({:.3} %): {}\n",
            self.a,
            self.b,
            self.width,
            self.height,
            self.rmse,
            self.psnr_db,
            self.ssim,
            self.flip,
            self.yee_failing_pixels,
            self.yee_failing_pct,
            if self.yee_visible { "visibly different" } else { "no visible difference" }
        )
    }
}

/// Loads a PNG (8 or 16 bit, grey or colour) or an EXR as display values in [0, 1].
pub fn load_image(path: &Path) -> Result<RgbImage> {
    let img = image::open(path).map_err(|source| Error::ImageRead { path: path.to_path_buf(), source })?;
    let rgb = img.to_rgb32f();
    let (width, height) = rgb.dimensions();
    if width == 0 || height == 0 {
        return Err(Error::Other(format!("{}: the image is empty", path.display())));
    }
    Ok(RgbImage { width, height, pixels: rgb.pixels().map(|p| p.0).collect() })
}

pub fn compare_files(a: &Path, b: &Path, diff: Option<&Path>) -> Result<CompareReport> {
    let (ia, ib) = (load_image(a)?, load_image(b)?);
    if (ia.width, ia.height) != (ib.width, ib.height) {
        return Err(Error::Other(format!(
            "{} is {}×{} but {} is {}×{}: images must be the same size",
            a.display(),
            ia.width,
            ia.height,
            b.display(),
            ib.width,
            ib.height
        )));
    }
    let (ga, gb) = (ia.grey(), ib.grey());
    let mask = vec![true; ga.len()];
    let y = yee(&ia, &ib, &YeeOptions::default());
    if let Some(path) = diff {
        let pixels: Vec<u8> = y.failed.iter().map(|&f| if f { 0 } else { 255 }).collect();
        let img = image::GrayImage::from_raw(ia.width, ia.height, pixels).ok_or_else(|| Error::Other("diff size".into()))?;
        img.save(path).map_err(|source| Error::ImageWrite { path: path.to_path_buf(), source })?;
    }
    Ok(CompareReport {
        a: a.display().to_string(),
        b: b.display().to_string(),
        width: ia.width,
        height: ia.height,
        rmse: rmse(&ga, &gb, &mask),
        psnr_db: psnr(&ga, &gb, &mask),
        ssim: ssim(&ga, &gb, ia.width as usize, ia.height as usize),
        flip: flip(&ia, &ib),
        yee_failing_pixels: y.failing_pixels,
        yee_failing_pct: 100.0 * y.failing_fraction(),
        yee_visible: y.visible,
    })
}
