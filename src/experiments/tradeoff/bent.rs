//! The bent normal in the trade-off (`tradeoff --bent-normals`, issue #33): how far each
//! configuration's bent normal is from the mesh truth's, and what it changes in the final image.
//!
//! - **Angular error**: the angle between the estimate's bent normal and the mesh truth's (the
//!   cosine-weighted mean of its rays' unoccluded directions), mean and 95th percentile over the
//!   covered pixels the truth calls occluded at all (its visibility below [`OCCLUDED_BELOW`]): in
//!   the open, every bent normal is the normal and the angle says nothing. Beside it, the same
//!   for the shading normal n itself, what using no bent normal costs.
//! - **The final image**: the ambient term of the final shading (`cpu::shading`, shading.comp's
//!   twin; direct light is the same in both images and left out), with the estimate's AO and bent
//!   normal against the same term with the mesh truth's visibility and bent normal, tone-mapped
//!   and sRGB-encoded as final.png is: RMSE over the covered pixels' channels and Yee's failing
//!   pixels. Four shadings, each against the truth shaded alike but for the last two:
//!   `constant` (the constant ambient × AO, what the shading was before the bent normal),
//!   `along n` (the sky's gradient along n × AO, against the truth's along its bent normal: the
//!   final image without a bent normal), `along bent` (the gradient along the bent normal × AO),
//!   `multibounce` (that, with the multi-bounce fit on both sides). The AO enters raw (power 1):
//!   the visibility the estimate claims, not the display's exaggeration. And the direction
//!   alone: the truth's AO looked up along n (`direction along n`) or along the estimate's bent
//!   normal (`direction along bent`), against the truth's image: what the bent normal does to
//!   the final image where the AO is right.
//!
//! The truth's own noise (its rays are finite) is a floor under every angle: the report gives it
//! as the angle between the truth and a second truth traced with other rays, over √2.

use crate::cpu::shading::{ambient_radiance, tone_map_srgb};
use crate::eval::metrics::{rmse, yee, RgbImage, YeeOptions};
use glam::Vec3;
use serde::{Deserialize, Serialize};

/// The truth's visibility below which a pixel's bent normal is measured.
pub const OCCLUDED_BELOW: f32 = 0.95;

/// An angular error over the measured pixels, in degrees.
#[derive(Clone, Copy, Debug, Serialize, Deserialize)]
pub struct AngularError {
    pub mean_deg: f64,
    pub p95_deg: f64,
}

/// The mean and 95th percentile of the angles between `a` and `b` over `mask`.
pub fn angular_error(a: &[Vec3], b: &[Vec3], mask: &[bool]) -> AngularError {
    let mut angles: Vec<f64> = a
        .iter()
        .zip(b)
        .zip(mask)
        .filter(|(_, &m)| m)
        .map(|((x, y), _)| (x.normalize_or_zero().dot(y.normalize_or_zero()) as f64).clamp(-1.0, 1.0).acos().to_degrees())
        .collect();
    if angles.is_empty() {
        return AngularError { mean_deg: f64::NAN, p95_deg: f64::NAN };
    }
    angles.sort_by(f64::total_cmp);
    let p95 = angles[((angles.len() - 1) as f64 * 0.95).round() as usize];
    AngularError { mean_deg: angles.iter().sum::<f64>() / angles.len() as f64, p95_deg: p95 }
}

/// A final image's error against the truth's: RMSE over the covered pixels' channels (sRGB-encoded,
/// 0 … 1) and Yee's failing pixels.
#[derive(Clone, Copy, Debug, Serialize, Deserialize)]
pub struct FinalImageError {
    pub rmse: f64,
    pub yee_failing_pixels: usize,
}

/// What one configuration's bent normal measures.
#[derive(Clone, Copy, Debug, Serialize, Deserialize)]
pub struct BentRow {
    pub angular: AngularError,
    pub constant: FinalImageError,
    pub along_normal: FinalImageError,
    pub along_bent: FinalImageError,
    pub multibounce: FinalImageError,
    /// The truth's AO with the sky along n, and along the estimate's bent normal: the direction's
    /// own error in the final image (none in the runs before it was measured).
    #[serde(default)]
    pub direction_along_normal: Option<FinalImageError>,
    #[serde(default)]
    pub direction_along_bent: Option<FinalImageError>,
}

/// What every configuration of a run shares: the pixels measured, the shading normal's error,
/// the truth's noise floor.
#[derive(Clone, Copy, Debug, Serialize, Deserialize)]
pub struct BentContext {
    /// Covered pixels whose truth visibility is below [`OCCLUDED_BELOW`].
    pub pixels: usize,
    /// The shading normal against the truth's bent normal.
    pub shading_normal: AngularError,
    /// The truth's noise: the angle between two truths of independent rays, over √2.
    pub truth_noise: AngularError,
}

/// The shading a run's final images are made with: the scene's ambient, the albedo, the world's
/// up in view space, the covered pixels.
pub struct Shading<'a> {
    pub width: u32,
    pub height: u32,
    pub ambient: Vec3,
    pub up: Vec3,
    pub albedo: &'a [Vec3],
    pub normals: &'a [Vec3],
    pub covered: &'a [bool],
}

/// How a final image looks its ambient light up.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Lookup {
    Constant,
    AlongNormal,
    AlongBent,
}

impl Shading<'_> {
    /// The ambient term, tone-mapped and encoded, at every pixel (background black).
    fn image(&self, ao: &[f32], bent: &[Vec3], lookup: Lookup, multibounce: bool) -> RgbImage {
        let pixels = (0..ao.len())
            .map(|i| {
                if !self.covered[i] {
                    return [0.0; 3];
                }
                let direction = match lookup {
                    Lookup::Constant => None,
                    Lookup::AlongNormal => Some(self.normals[i]),
                    Lookup::AlongBent => Some(bent[i]),
                };
                tone_map_srgb(ambient_radiance(self.albedo[i], self.ambient, self.up, direction, ao[i].clamp(0.0, 1.0), multibounce)).to_array()
            })
            .collect();
        RgbImage { width: self.width, height: self.height, pixels }
    }

    fn error(&self, estimate: &RgbImage, truth: &RgbImage) -> FinalImageError {
        let flat = |image: &RgbImage| image.pixels.iter().flatten().copied().collect::<Vec<f32>>();
        let mask: Vec<bool> = self.covered.iter().flat_map(|&c| [c; 3]).collect();
        FinalImageError { rmse: rmse(&flat(estimate), &flat(truth), &mask), yee_failing_pixels: yee(truth, estimate, &YeeOptions::default()).failing_pixels }
    }

    /// A configuration's row: its bent normal's angular error over `measured`, and its four
    /// final images against the truth's.
    pub fn row(&self, ao: &[f32], bent: &[Vec3], truth_ao: &[f32], truth_bent: &[Vec3], measured: &[bool]) -> BentRow {
        let truth = |lookup, multibounce| self.image(truth_ao, truth_bent, lookup, multibounce);
        let truth_bent_image = truth(Lookup::AlongBent, false);
        BentRow {
            angular: angular_error(bent, truth_bent, measured),
            constant: self.error(&self.image(ao, bent, Lookup::Constant, false), &truth(Lookup::Constant, false)),
            along_normal: self.error(&self.image(ao, bent, Lookup::AlongNormal, false), &truth_bent_image),
            along_bent: self.error(&self.image(ao, bent, Lookup::AlongBent, false), &truth_bent_image),
            multibounce: self.error(&self.image(ao, bent, Lookup::AlongBent, true), &truth(Lookup::AlongBent, true)),
            direction_along_normal: Some(self.error(&self.image(truth_ao, bent, Lookup::AlongNormal, false), &truth_bent_image)),
            direction_along_bent: Some(self.error(&self.image(truth_ao, bent, Lookup::AlongBent, false), &truth_bent_image)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Angles measured by hand: 0°, 90° and 60° apart, and the mask leaves a pixel out.
    #[test]
    fn the_angular_error_is_the_mean_and_95th_percentile_angle() {
        let a = [Vec3::Z, Vec3::Z, Vec3::Z, Vec3::Z];
        let b = [Vec3::Z, Vec3::X, Vec3::new(0.0, 3f32.sqrt() / 2.0, 0.5), -Vec3::Z];
        let e = angular_error(&a, &b, &[true, true, true, false]);
        assert!((e.mean_deg - 50.0).abs() < 1e-4, "{e:?}");
        assert!((e.p95_deg - 90.0).abs() < 1e-4, "{e:?}");
        assert!(angular_error(&a, &b, &[false; 4]).mean_deg.is_nan());
    }
}
