//! Image metrics: RMSE and PSNR, SSIM, FLIP (through `nv-flip`), the Yee 2004 perceptual
//! metric, and a measure of axis-aligned structure. Images are display-encoded values in
//! [0, 1] (an AO image's grey value is its display value), row-major.

use rustfft::{num_complex::Complex, FftPlanner};

/// A display-referred RGB image, values in [0, 1].
#[derive(Clone, Debug, PartialEq)]
pub struct RgbImage {
    pub width: u32,
    pub height: u32,
    pub pixels: Vec<[f32; 3]>,
}

impl RgbImage {
    pub fn from_grey(width: u32, height: u32, grey: &[f32]) -> RgbImage {
        RgbImage { width, height, pixels: grey.iter().map(|&v| [v, v, v]).collect() }
    }

    pub fn from_rgba8(width: u32, height: u32, rgba: &[u8]) -> RgbImage {
        RgbImage { width, height, pixels: rgba.chunks_exact(4).map(|p| [p[0] as f32 / 255.0, p[1] as f32 / 255.0, p[2] as f32 / 255.0]).collect() }
    }

    fn to_rgb8(&self) -> Vec<u8> {
        self.pixels.iter().flat_map(|p| p.map(|c| (c.clamp(0.0, 1.0) * 255.0).round() as u8)).collect()
    }

    /// Luma-like grey (the mean of the channels), for metrics defined on one channel.
    pub fn grey(&self) -> Vec<f32> {
        self.pixels.iter().map(|p| (p[0] + p[1] + p[2]) / 3.0).collect()
    }
}

/// Peak signal-to-noise ratio for a peak of 1, in dB, over the masked pixels (∞ if equal).
pub fn psnr(a: &[f32], b: &[f32], mask: &[bool]) -> f64 {
    let e = rmse(a, b, mask);
    if e == 0.0 { f64::INFINITY } else { -20.0 * e.log10() }
}

/// Mean SSIM (Wang, Bovik, Sheikh, Simoncelli 2004) of two grey images with values in [0, 1]:
/// an 11 × 11 Gaussian window of σ = 1.5 (clipped and renormalised at the borders),
/// K1 = 0.01, K2 = 0.03, dynamic range L = 1:
///     SSIM = (2 μx μy + C1)(2 σxy + C2) / ((μx² + μy² + C1)(σx² + σy² + C2)),
///     C1 = (K1 L)², C2 = (K2 L)².
pub fn ssim(a: &[f32], b: &[f32], width: usize, height: usize) -> f64 {
    let (c1, c2) = (0.01f64.powi(2), 0.03f64.powi(2));
    let radius = 5i64;
    let kernel: Vec<f64> = (-radius..=radius).map(|i| (-(i * i) as f64 / (2.0 * 1.5 * 1.5)).exp()).collect();
    let at = |img: &[f32], x: i64, y: i64| img[(y as usize) * width + x as usize] as f64;
    let mut total = 0.0;
    for y in 0..height as i64 {
        for x in 0..width as i64 {
            let (mut w_sum, mut ma, mut mb, mut aa, mut bb, mut ab) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
            for dy in -radius..=radius {
                for dx in -radius..=radius {
                    let (qx, qy) = (x + dx, y + dy);
                    if qx < 0 || qy < 0 || qx >= width as i64 || qy >= height as i64 {
                        continue;
                    }
                    let w = kernel[(dx + radius) as usize] * kernel[(dy + radius) as usize];
                    let (va, vb) = (at(a, qx, qy), at(b, qx, qy));
                    w_sum += w;
                    ma += w * va;
                    mb += w * vb;
                    aa += w * va * va;
                    bb += w * vb * vb;
                    ab += w * va * vb;
                }
            }
            let (ma, mb) = (ma / w_sum, mb / w_sum);
            let (va, vb, cov) = ((aa / w_sum - ma * ma).max(0.0), (bb / w_sum - mb * mb).max(0.0), ab / w_sum - ma * mb);
            total += ((2.0 * ma * mb + c1) * (2.0 * cov + c2)) / ((ma * ma + mb * mb + c1) * (va + vb + c2));
        }
    }
    total / (width * height) as f64
}

/// Mean LDR-FLIP error (Andersson et al. 2020) of a test image against a reference, both
/// display-encoded, at the metric's default viewing condition (67 pixels per degree).
pub fn flip(reference: &RgbImage, test: &RgbImage) -> f64 {
    let r = nv_flip::FlipImageRgb8::with_data(reference.width, reference.height, &reference.to_rgb8());
    let t = nv_flip::FlipImageRgb8::with_data(test.width, test.height, &test.to_rgb8());
    let error = nv_flip::flip(r, t, nv_flip::DEFAULT_PIXELS_PER_DEGREE);
    nv_flip::FlipPool::from_image(&error).mean() as f64
}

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

/// The viewing conditions and threshold of the Yee metric; the defaults are the paper's.
#[derive(Clone, Copy, Debug)]
pub struct YeeOptions {
    /// Horizontal field of view of the image, in degrees.
    pub field_of_view_deg: f64,
    /// Display gamma: linear = value^gamma.
    pub gamma: f64,
    /// Display white luminance, cd/m².
    pub luminance: f64,
    /// Weight of the colour test (0 disables it).
    pub color_factor: f64,
    /// The images count as different when more pixels than this fail.
    pub pass_threshold_pixels: usize,
}

impl Default for YeeOptions {
    fn default() -> Self {
        YeeOptions { field_of_view_deg: 45.0, gamma: 2.2, luminance: 100.0, color_factor: 1.0, pass_threshold_pixels: 100 }
    }
}

/// What the Yee metric found.
#[derive(Clone, Debug)]
pub struct YeeResult {
    pub failing_pixels: usize,
    pub total_pixels: usize,
    /// Whether the failing pixels exceed the pass threshold (the images differ visibly).
    pub visible: bool,
    /// Per pixel: true where the difference is visible. As a picture: white = no difference,
    /// black = visible (the paper's Fig. 4, third row).
    pub failed: Vec<bool>,
}

impl YeeResult {
    pub fn failing_fraction(&self) -> f64 {
        self.failing_pixels as f64 / self.total_pixels.max(1) as f64
    }
}

/// The contrast sensitivity function (Daly's, as in Yee 2004) at `cpd` cycles per degree and
/// adaptation luminance `lum` cd/m².
fn csf(cpd: f64, lum: f64) -> f64 {
    let a = 440.0 * (1.0 + 0.7 / lum).powf(-0.2);
    let b = 0.3 * (1.0 + 100.0 / lum).powf(0.15);
    a * cpd * (-b * cpd).exp() * (1.0 + 0.06 * (b * cpd).exp()).sqrt()
}

/// Daly's visual masking: the threshold elevation for a (CSF-weighted) contrast `c`.
fn masking(c: f64) -> f64 {
    let a = (392.498 * c).powf(0.7);
    (1.0 + (0.0153 * a).powi(4)).powf(0.25)
}

/// Threshold-versus-intensity (Ward Larson, Rushmeier, Piatko 1997): the just noticeable
/// luminance difference at adaptation luminance `l` cd/m².
fn tvi(l: f64) -> f64 {
    let x = l.max(1e-10).log10();
    let r = if x < -3.94 {
        -2.86
    } else if x < -1.44 {
        (0.405 * x + 1.6).powf(2.18) - 2.86
    } else if x < -0.0184 {
        x - 0.395
    } else if x < 1.9 {
        (0.249 * x + 0.65).powf(2.7) - 0.72
    } else {
        x - 1.255
    };
    10f64.powf(r)
}

/// Levels of the luminance stack (the contrast is formed from three consecutive levels, so six
/// bands are tested).
const YEE_LEVELS: usize = 8;

/// The luminance "pyramid" of Yee 2004 as the metric's reference implementation (perceptualdiff)
/// forms it: level 0 is the luminance, and level i + 1 is level i filtered once more with the
/// 5-tap Burt–Adelson kernel, at full resolution, neither subsampled nor dilated. So the levels
/// are a Gaussian stack of slowly growing width (variance 0.9 i px²), not octaves; the metric
/// still assigns level i the octave frequency 0.5 · ppd / 2^i. Borders are clamped.
///
/// This is the choice that makes the metric agree with the reference on the calibration set
/// (tests/yee_calibration.rs). An octave pyramid (the kernel dilated by 2^i, which this crate
/// used before) weights a smooth, large-area difference by the contrast sensitivity at very low
/// frequencies, where it is small, so the masking factor reaches its cap of 10 and a block
/// darkened by 20 % scored 0 failing pixels against the reference's 3837 (docs/metrics.md).
fn luminance_stack(image: &[f64], width: usize, height: usize) -> Vec<Vec<f64>> {
    const K: [f64; 5] = [0.05, 0.25, 0.4, 0.25, 0.05];
    let clamp = |v: i64, n: usize| v.clamp(0, n as i64 - 1) as usize;
    let mut levels = vec![image.to_vec()];
    for i in 0..YEE_LEVELS - 1 {
        let prev = &levels[i];
        let mut tmp = vec![0.0; prev.len()];
        for y in 0..height {
            for x in 0..width {
                tmp[y * width + x] = (0..5).map(|k| K[k] * prev[y * width + clamp(x as i64 + k as i64 - 2, width)]).sum();
            }
        }
        let mut next = vec![0.0; prev.len()];
        for y in 0..height {
            for x in 0..width {
                next[y * width + x] = (0..5).map(|k| K[k] * tmp[clamp(y as i64 + k as i64 - 2, height) * width + x]).sum();
            }
        }
        levels.push(next);
    }
    levels
}

/// Linear sRGB/Rec. 709 → CIE XYZ (D65).
fn rgb_to_xyz(r: f64, g: f64, b: f64) -> [f64; 3] {
    [0.4124 * r + 0.3576 * g + 0.1805 * b, 0.2126 * r + 0.7152 * g + 0.0722 * b, 0.0193 * r + 0.1192 * g + 0.9505 * b]
}

/// CIE XYZ → L*a*b* relative to `white`.
fn xyz_to_lab(xyz: [f64; 3], white: [f64; 3]) -> [f64; 3] {
    let f = |t: f64| if t > 0.008856 { t.cbrt() } else { 7.787 * t + 16.0 / 116.0 };
    let (fx, fy, fz) = (f(xyz[0] / white[0]), f(xyz[1] / white[1]), f(xyz[2] / white[2]));
    [116.0 * fy - 16.0, 500.0 * (fx - fy), 200.0 * (fy - fz)]
}

/// The perceptual metric of Yee 2004 ("A perceptual metric for production testing", JGT 9(4)),
/// written from the paper: per pixel, a luminance test against a threshold that the
/// threshold-versus-intensity function sets at the local adaptation luminance and that
/// contrast masking raises (a contrast-weighted mean, over the bands of a luminance stack, of
/// the inverse contrast sensitivity times Daly's masking), then a colour test in L*a*b*,
/// weakened at low adaptation luminance.
///
/// Three details are not fixed by the paper; each is set as the reference implementation
/// (perceptualdiff, by the paper's author) sets it, which makes the failing-pixel counts agree
/// with the reference's on every calibration pair (tests/yee_calibration.rs; how each was found
/// is in docs/metrics.md):
/// - the levels are a full-resolution Gaussian stack (`luminance_stack`), labelled with
///   octave frequencies 0.5 · ppd / 2^i;
/// - the adaptation luminance is read at the first level i with 2^i greater than
///   2 tan(fov / 2) · 180 / π (47.5 for the default 45°: level 6), whatever the image width;
/// - the colour test compares the squared chroma distance (Δa² + Δb²) · s², with
///   s = min(1, L_adapt / 10) × colour factor, with the masking factor.
pub fn yee(a: &RgbImage, b: &RgbImage, options: &YeeOptions) -> YeeResult {
    let (w, h) = (a.width as usize, a.height as usize);
    let n = w * h;
    let linear = |c: f32| (c.clamp(0.0, 1.0) as f64).powf(options.gamma);
    let white = rgb_to_xyz(1.0, 1.0, 1.0);
    let convert = |img: &RgbImage| -> (Vec<f64>, Vec<[f64; 3]>) {
        let mut lum = Vec::with_capacity(n);
        let mut lab = Vec::with_capacity(n);
        for p in &img.pixels {
            let xyz = rgb_to_xyz(linear(p[0]), linear(p[1]), linear(p[2]));
            lum.push(xyz[1] * options.luminance);
            lab.push(xyz_to_lab(xyz, white));
        }
        (lum, lab)
    };
    let (lum_a, lab_a) = convert(a);
    let (lum_b, lab_b) = convert(b);
    let pyr_a = luminance_stack(&lum_a, w, h);
    let pyr_b = luminance_stack(&lum_b, w, h);

    // Pixels per degree of visual angle at the image centre, and the cycles per degree each
    // level carries.
    let one_degree_pixels = w as f64 / (2.0 * (options.field_of_view_deg.to_radians() * 0.5).tan()) * (std::f64::consts::PI / 180.0);
    let cpd: Vec<f64> = (0..YEE_LEVELS).map(|i| 0.5 * one_degree_pixels / (1u64 << i) as f64).collect();
    let csf_max = csf(3.248, 100.0);
    let freq_factor: Vec<f64> = cpd.iter().map(|&c| csf_max / csf(c, 100.0)).collect();
    let fov_extent = 2.0 * (options.field_of_view_deg.to_radians() * 0.5).tan() * (180.0 / std::f64::consts::PI);
    let adaptation_level = (0..YEE_LEVELS).find(|&i| (1u64 << i) as f64 > fov_extent).unwrap_or(YEE_LEVELS - 1);

    let mut failed = vec![false; n];
    for i in 0..n {
        let adapt = (0.5 * (pyr_a[adaptation_level][i] + pyr_b[adaptation_level][i])).max(1e-5);
        let (mut sum_contrast, mut weighted) = (0.0, 0.0);
        for l in 0..YEE_LEVELS - 2 {
            let numerator = (pyr_a[l][i] - pyr_a[l + 1][i]).abs().max((pyr_b[l][i] - pyr_b[l + 1][i]).abs());
            let denominator = pyr_a[l + 2][i].abs().max(pyr_b[l + 2][i].abs()).max(1e-5);
            let contrast = numerator / denominator;
            sum_contrast += contrast;
            weighted += contrast * freq_factor[l] * masking(contrast * csf(cpd[l], adapt));
        }
        let factor = (weighted / sum_contrast.max(1e-5)).clamp(1.0, 10.0);
        let luminance_fails = (lum_a[i] - lum_b[i]).abs() > factor * tvi(adapt);
        let colour_fails = options.color_factor > 0.0 && {
            let scale = (adapt / 10.0).min(1.0) * options.color_factor;
            let (da, db) = (lab_a[i][1] - lab_b[i][1], lab_a[i][2] - lab_b[i][2]);
            (da * da + db * db) * scale * scale > factor
        };
        failed[i] = luminance_fails || colour_fails;
    }
    let failing_pixels = failed.iter().filter(|&&f| f).count();
    YeeResult { failing_pixels, total_pixels: n, visible: failing_pixels > options.pass_threshold_pixels, failed }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn flat(w: u32, h: u32, v: f32) -> RgbImage {
        RgbImage::from_grey(w, h, &vec![v; (w * h) as usize])
    }

    #[test]
    fn psnr_of_a_known_error() {
        let a = [0.5f32; 4];
        let b = [0.6f32; 4];
        assert!((psnr(&a, &b, &[true; 4]) - 20.0).abs() < 1e-4, "{}", psnr(&a, &b, &[true; 4]));
        assert!(psnr(&a, &a, &[true; 4]).is_infinite());
    }

    #[test]
    fn ssim_known_answers() {
        let (w, h) = (16, 12);
        let x = vec![0.5f32; w * h];
        let y = vec![0.6f32; w * h];
        assert!((ssim(&x, &x, w, h) - 1.0).abs() < 1e-12);
        // Flat images: σ = 0, so SSIM = (2 μx μy + C1) / (μx² + μy² + C1).
        let c1 = 1e-4;
        let expected = (2.0 * 0.5 * 0.6 + c1) / (0.25 + 0.36 + c1);
        assert!((ssim(&x, &y, w, h) - expected).abs() < 1e-6);
        // Inverting a pattern is maximally dissimilar in structure.
        let p: Vec<f32> = (0..w * h).map(|i| if (i % w + i / w) % 2 == 0 { 0.0 } else { 1.0 }).collect();
        let q: Vec<f32> = p.iter().map(|v| 1.0 - v).collect();
        assert!(ssim(&p, &q, w, h) < 0.0);
    }

    #[test]
    fn flip_is_zero_for_equal_images_and_grows_with_the_difference() {
        let a = flat(32, 32, 0.5);
        assert!(flip(&a, &a) < 1e-6);
        let small = flip(&a, &flat(32, 32, 0.55));
        let large = flip(&a, &flat(32, 32, 0.9));
        assert!(small > 0.0 && large > small, "{small} {large}");
    }

    #[test]
    fn yee_known_answers() {
        let o = YeeOptions::default();
        let (w, h) = (48, 32);
        let grey = flat(w, h, 0.5);
        // Identical: nothing fails.
        assert_eq!(yee(&grey, &grey, &o).failing_pixels, 0);
        // One code value on mid grey is far below the TVI threshold (≈ 0.4 against ≈ 1.7 cd/m²).
        assert_eq!(yee(&grey, &flat(w, h, 0.5 + 1.0 / 255.0), &o).failing_pixels, 0);
        // Black against white: every pixel fails, and the images differ.
        let r = yee(&flat(w, h, 0.0), &flat(w, h, 1.0), &o);
        assert_eq!(r.failing_pixels, (w * h) as usize);
        assert!(r.visible);
        // 0.5 → 0.56 is about 3 cd/m² at 100 cd/m² white: visible on a flat field …
        let shifted = flat(w, h, 0.56);
        assert_eq!(yee(&grey, &shifted, &o).failing_pixels, (w * h) as usize);
        // … but masked on a high-contrast checkerboard.
        let checker = |offset: f32| {
            RgbImage::from_grey(w, h, &(0..w * h).map(|i| if (i % w + i / w) % 2 == 0 { 0.2 + offset } else { 0.8 + offset }).collect::<Vec<_>>())
        };
        let masked = yee(&checker(0.0), &checker(0.01), &o);
        assert!(masked.failing_pixels < (w * h / 10) as usize, "masking should hide most of it: {}", masked.failing_pixels);
        // A pure colour difference at equal luminance fails the colour test only.
        let red = RgbImage { width: w, height: h, pixels: vec![[0.6, 0.4, 0.4]; (w * h) as usize] };
        let green_y = (0.6f64.powf(2.2) * 0.2126 + 0.4f64.powf(2.2) * 0.7152 + 0.4f64.powf(2.2) * 0.0722 - 0.4f64.powf(2.2) * (0.2126 + 0.0722)) / 0.7152;
        let g = green_y.powf(1.0 / 2.2) as f32;
        let green = RgbImage { width: w, height: h, pixels: vec![[0.4, g, 0.4]; (w * h) as usize] };
        assert_eq!(yee(&red, &green, &o).failing_pixels, (w * h) as usize);
        assert_eq!(yee(&red, &green, &YeeOptions { color_factor: 0.0, ..o }).failing_pixels, 0);
    }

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
