//! Writing what a render produced: AO as 16-bit PNG and 32-bit EXR, the G-buffer as pictures,
//! and a JSON report.

use crate::ao::is_covered;
use crate::error::{Error, Result};
use crate::ao::GBuffer;
use image::{ImageBuffer, Luma, Rgb};
use std::path::Path;

fn write_err(path: &Path) -> impl FnOnce(image::ImageError) -> Error + '_ {
    move |source| Error::ImageWrite { path: path.to_path_buf(), source }
}

/// Refuses to write an image that holds a NaN or an infinity: that is a bug, not a picture.
pub fn check_finite(what: &str, values: &[f32], width: u32) -> Result<()> {
    if let Some(i) = values.iter().position(|v| !v.is_finite()) {
        return Err(Error::Other(format!(
            "{what}: pixel ({}, {}) is {} — refusing to write a garbage image",
            i as u32 % width,
            i as u32 / width,
            values[i]
        )));
    }
    Ok(())
}

/// AO (1 = unoccluded) as a 16-bit grey PNG, raised to `power` for display (1: as estimated).
pub fn write_ao_png(path: &Path, ao: &[f32], width: u32, height: u32, power: f32) -> Result<()> {
    check_finite("ao", ao, width)?;
    let pixels: Vec<u16> = ao.iter().map(|v| (v.clamp(0.0, 1.0).powf(power) * 65535.0).round() as u16).collect();
    let img: ImageBuffer<Luma<u16>, _> = ImageBuffer::from_raw(width, height, pixels).ok_or_else(|| Error::Other("ao size".into()))?;
    img.save(path).map_err(write_err(path))
}

/// AO as a 32-bit float EXR (grey in all three channels).
pub fn write_ao_exr(path: &Path, ao: &[f32], width: u32, height: u32) -> Result<()> {
    check_finite("ao", ao, width)?;
    let pixels: Vec<f32> = ao.iter().flat_map(|&v| [v, v, v]).collect();
    let img: ImageBuffer<Rgb<f32>, _> = ImageBuffer::from_raw(width, height, pixels).ok_or_else(|| Error::Other("ao size".into()))?;
    img.save(path).map_err(write_err(path))
}

/// Reads a single-channel float image back from an EXR written by [`write_ao_exr`].
pub fn read_ao_exr(path: &Path) -> Result<(Vec<f32>, u32, u32)> {
    let img = image::open(path).map_err(|source| Error::ImageRead { path: path.to_path_buf(), source })?.into_rgb32f();
    let (w, h) = img.dimensions();
    Ok((img.pixels().map(|p| p.0[0]).collect(), w, h))
}

/// An RGB8 image as a PNG (a plot, a figure).
pub fn write_rgb_png(path: &Path, rgb: Vec<u8>, width: u32, height: u32) -> Result<()> {
    let img: ImageBuffer<Rgb<u8>, _> = ImageBuffer::from_raw(width, height, rgb).ok_or_else(|| Error::Other(format!("{}: buffer size", path.display())))?;
    img.save(path).map_err(write_err(path))
}

/// An RGBA8 image (already sRGB-encoded) as a PNG.
pub fn write_rgba_png(path: &Path, rgba: &[u8], width: u32, height: u32) -> Result<()> {
    let img: ImageBuffer<image::Rgba<u8>, _> =
        ImageBuffer::from_raw(width, height, rgba.to_vec()).ok_or_else(|| Error::Other("final image size".into()))?;
    img.save(path).map_err(write_err(path))
}

/// View-space normals as an 8-bit RGB PNG (n · 0.5 + 0.5; background black).
pub fn write_normals_png(path: &Path, g: &GBuffer) -> Result<()> {
    let pixels: Vec<u8> = g
        .texels
        .iter()
        .flat_map(|t| {
            if is_covered(t) {
                [0, 1, 2].map(|i| ((t[i] * 0.5 + 0.5).clamp(0.0, 1.0) * 255.0).round() as u8)
            } else {
                [0, 0, 0]
            }
        })
        .collect();
    let img: ImageBuffer<Rgb<u8>, _> = ImageBuffer::from_raw(g.width, g.height, pixels).ok_or_else(|| Error::Other("normals size".into()))?;
    img.save(path).map_err(write_err(path))
}

/// The bent normal in `normals.png`'s encoding (view space, b · 0.5 + 0.5 per channel, 8 bits;
/// background, where b is 0, black), so the two compare pixel for pixel.
pub fn write_bent_png(path: &Path, bent: &[glam::Vec3], width: u32, height: u32) -> Result<()> {
    let pixels: Vec<u8> = bent
        .iter()
        .flat_map(|b| if *b == glam::Vec3::ZERO { [0, 0, 0] } else { b.to_array().map(|c| ((c * 0.5 + 0.5).clamp(0.0, 1.0) * 255.0).round() as u8) })
        .collect();
    let img: ImageBuffer<Rgb<u8>, _> = ImageBuffer::from_raw(width, height, pixels).ok_or_else(|| Error::Other("bent normal size".into()))?;
    img.save(path).map_err(write_err(path))
}

/// The bent normal's raw view-space vectors as a float RGB EXR (x, y, z; background 0).
pub fn write_bent_exr(path: &Path, bent: &[glam::Vec3], width: u32, height: u32) -> Result<()> {
    let flat: Vec<f32> = bent.iter().flat_map(|b| b.to_array()).collect();
    check_finite("bent normal", &flat, width * 3)?;
    let img: ImageBuffer<Rgb<f32>, _> = ImageBuffer::from_raw(width, height, flat).ok_or_else(|| Error::Other("bent normal size".into()))?;
    img.save(path).map_err(write_err(path))
}

/// Linear depth as a 16-bit grey PNG: near white, far dark, background black.
pub fn write_depth_png(path: &Path, g: &GBuffer) -> Result<()> {
    let (lo, hi) = g.texels.iter().filter(|t| is_covered(t)).fold((f32::INFINITY, 0.0f32), |(lo, hi), t| (lo.min(t[3]), hi.max(t[3])));
    let span = (hi - lo).max(f32::MIN_POSITIVE);
    let pixels: Vec<u16> = g
        .texels
        .iter()
        .map(|t| if is_covered(t) { ((1.0 - (t[3] - lo) / span) * 60000.0 + 5535.0).round() as u16 } else { 0 })
        .collect();
    let img: ImageBuffer<Luma<u16>, _> = ImageBuffer::from_raw(g.width, g.height, pixels).ok_or_else(|| Error::Other("depth size".into()))?;
    img.save(path).map_err(write_err(path))
}

/// Writes pretty JSON.
pub fn write_json<T: serde::Serialize>(path: &Path, value: &T) -> Result<()> {
    let text = serde_json::to_string_pretty(value).map_err(|e| Error::Other(format!("{}: {e}", path.display())))?;
    std::fs::write(path, text + "\n").map_err(|source| Error::Io { path: path.to_path_buf(), source })
}

pub fn create_dir(path: &Path) -> Result<()> {
    std::fs::create_dir_all(path).map_err(|source| Error::Io { path: path.to_path_buf(), source })
}
