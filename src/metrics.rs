//! Image metrics for comparing AO images: RMSE, and a measure of axis-aligned structure.

use rustfft::{num_complex::Complex, FftPlanner};

/// Root-mean-square difference over the pixels where `mask` is true.
pub fn rmse(a: &[f32], b: &[f32], mask: &[bool]) -> f64 {
    let (sum, n) = a
        .iter()
        .zip(b)
        .zip(mask)
        .filter(|(_, &m)| m)
        .fold((0.0f64, 0usize), |(s, n), ((x, y), _)| (s + ((x - y) as f64).powi(2), n + 1));
    if n == 0 {
        0.0
    } else {
        (sum / n as f64).sqrt()
    }
}

/// How much of an image's energy lies along the screen axes, against other directions.
///
/// The image (an error image, say) is Hann-windowed (so that its borders add no cross to the
/// spectrum), Fourier transformed, and its power compared between frequencies within ±`5°` of
/// the horizontal or vertical frequency axis and all others, over 0.02 … 0.5 cycles per pixel:
///     A = mean P(f) over the axis wedges / mean P(f) elsewhere.
/// Isotropic noise gives A ≈ 1; structure aligned with the screen's x or y axis (streaks of a
/// global frame, Fig. 2) gives A > 1.
pub fn axis_anisotropy(image: &[f32], width: usize, height: usize) -> f64 {
    if width < 4 || height < 4 {
        return f64::NAN;
    }
    let mean = image.iter().map(|&v| v as f64).sum::<f64>() / image.len() as f64;
    let hann = |i: usize, n: usize| 0.5 - 0.5 * (2.0 * std::f64::consts::PI * i as f64 / (n - 1) as f64).cos();
    let mut data: Vec<Complex<f64>> = (0..height)
        .flat_map(|y| (0..width).map(move |x| (x, y)))
        .map(|(x, y)| Complex::new((image[y * width + x] as f64 - mean) * hann(x, width) * hann(y, height), 0.0))
        .collect();
    let mut planner = FftPlanner::<f64>::new();
    let row_fft = planner.plan_fft_forward(width);
    for row in data.chunks_exact_mut(width) {
        row_fft.process(row);
    }
    let col_fft = planner.plan_fft_forward(height);
    let mut column = vec![Complex::new(0.0, 0.0); height];
    for x in 0..width {
        for y in 0..height {
            column[y] = data[y * width + x];
        }
        col_fft.process(&mut column);
        for y in 0..height {
            data[y * width + x] = column[y];
        }
    }
    let signed = |i: usize, n: usize| if i <= n / 2 { i as f64 } else { i as f64 - n as f64 };
    let (mut axis, mut axis_n, mut other, mut other_n) = (0.0, 0usize, 0.0, 0usize);
    let wedge = 5f64.to_radians();
    for y in 0..height {
        for x in 0..width {
            let (fx, fy) = (signed(x, width) / width as f64, signed(y, height) / height as f64);
            let radius = (fx * fx + fy * fy).sqrt();
            if !(0.02..=0.5).contains(&radius) {
                continue;
            }
            let angle = fy.abs().atan2(fx.abs()); // 0 … π/2
            let power = data[y * width + x].norm_sqr();
            if angle < wedge || angle > std::f64::consts::FRAC_PI_2 - wedge {
                axis += power;
                axis_n += 1;
            } else {
                other += power;
                other_n += 1;
            }
        }
    }
    if axis_n == 0 || other_n == 0 || other == 0.0 {
        return f64::NAN;
    }
    (axis / axis_n as f64) / (other / other_n as f64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rmse_of_a_known_difference() {
        let a = [0.0, 0.0, 1.0, 1.0];
        let b = [0.0, 0.5, 1.0, 0.5];
        assert!((rmse(&a, &b, &[true; 4]) - (0.5f64 / 4.0).sqrt()).abs() < 1e-12);
        assert_eq!(rmse(&a, &b, &[true, false, true, false]), 0.0);
    }

    /// A deterministic pseudo-random value in [-1, 1].
    fn hash(i: usize) -> f32 {
        let mut x = (i as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15);
        x ^= x >> 31;
        x = x.wrapping_mul(0xBF58_476D_1CE4_E5B9);
        x ^= x >> 29;
        (x % 20001) as f32 / 10000.0 - 1.0
    }

    #[test]
    fn white_noise_is_isotropic_and_streaks_are_not() {
        let (w, h) = (96, 64);
        let noise: Vec<f32> = (0..w * h).map(hash).collect();
        let a = axis_anisotropy(&noise, w, h);
        assert!((0.7..1.3).contains(&a), "white noise: {a}");
        // Horizontal streaks: each row one random value.
        let streaks: Vec<f32> = (0..w * h).map(|i| hash(i / w)).collect();
        let s = axis_anisotropy(&streaks, w, h);
        assert!(s > 10.0, "streaks: {s}");
        // Diagonal streaks are structure too, but not along the axes.
        let diagonal: Vec<f32> = (0..w * h).map(|i| hash((i % w + i / w) % 97)).collect();
        let d = axis_anisotropy(&diagonal, w, h);
        assert!(d < 1.0, "diagonal streaks: {d}");
    }
}
