//! The CPU twin of shading.comp's ambient term (its header has the maths): the sky gradient's
//! irradiance, the multi-bounce fit, the tone mapping and the sRGB encoding. The trade-off's
//! final-image comparison (`sepao bent`) shades estimates and truths with it alike.

use glam::Vec3;

/// g, the sky gradient: the sky's radiance is ambient · (1 + g ω·up), twice as bright at the
/// zenith as at the horizon and a third at the nadir: a plain outdoor ambient's spread (the
/// one number the shading block carries in `up.w`).
pub const SKY_GRADIENT: f32 = 0.5;

/// E(d) = ambient · (1 + (2/3) g d·up): the sky's irradiance on a surface facing `d`.
pub fn sky_irradiance(ambient: Vec3, up: Vec3, d: Vec3) -> Vec3 {
    ambient * (1.0 + (2.0 / 3.0) * SKY_GRADIENT * d.dot(up))
}

/// G(V), the multi-bounce fit of [JWPJ16] per channel with the albedo:
/// max(V, ((a V + b) V + c) V), a = 2.0404 ρ - 0.3324, b = -4.7951 ρ + 0.6417, c = 2.7552 ρ + 0.6903.
pub fn multibounce(v: f32, albedo: Vec3) -> Vec3 {
    let a = 2.0404 * albedo - Vec3::splat(0.3324);
    let b = -4.7951 * albedo + Vec3::splat(0.6417);
    let c = 2.7552 * albedo + Vec3::splat(0.6903);
    Vec3::splat(v).max(((a * v + b) * v + c) * v)
}

/// The ambient radiance albedo · E_amb · G(V) of one pixel: `visibility` the AO raised to the
/// display power, `lookup` the direction the sky is looked up along (the bent normal or n),
/// `None` for the constant ambient.
pub fn ambient_radiance(albedo: Vec3, ambient: Vec3, up: Vec3, lookup: Option<Vec3>, visibility: f32, multibounce_on: bool) -> Vec3 {
    let irradiance = lookup.map_or(ambient, |d| sky_irradiance(ambient, up, d));
    let g = if multibounce_on { multibounce(visibility, albedo) } else { Vec3::splat(visibility) };
    albedo * irradiance * g
}

/// Reinhard per channel, then the sRGB transfer function, as floats in [0, 1] (before the 8-bit
/// rounding of the final image).
pub fn tone_map_srgb(radiance: Vec3) -> Vec3 {
    let mapped = radiance / (Vec3::ONE + radiance);
    mapped.to_array().map(|x| if x <= 0.0031308 { x * 12.92 } else { 1.055 * x.powf(1.0 / 2.4) - 0.055 }).into()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The cubic at points worked by hand from its coefficients: ρ = 1, V = 0.3:
    /// a = 1.708, b = -4.1534, c = 3.4455: ((0.5124 - 4.1534) 0.3 + 3.4455) 0.3 = 0.705960;
    /// ρ = 0.5, V = 0.5: a = 0.6878, b = -1.75585, c = 2.0679: ((0.3439 - 1.75585) 0.5 + 2.0679) 0.5
    /// = 0.680963; at V = 1 the fit is 1 within its published rounding (a + b + c = 1.0000 at
    /// ρ = 1, 0.9996 at ρ = 0, where max keeps V).
    #[test]
    fn the_multibounce_fit_at_points_worked_by_hand() {
        let at = |v: f32, rho: f32| multibounce(v, Vec3::splat(rho)).x;
        assert!((at(0.3, 1.0) - 0.705960).abs() < 1e-5, "{}", at(0.3, 1.0));
        assert!((at(0.5, 0.5) - 0.680963).abs() < 1e-5, "{}", at(0.5, 0.5));
        assert!((at(1.0, 1.0) - 1.0).abs() < 1e-4, "{}", at(1.0, 1.0));
        // albedo 0: the cubic lies below V on (0, 1], so G is the AO itself
        for i in 0..=100 {
            let v = i as f32 / 100.0;
            assert_eq!(at(v, 0.0), v, "V = {v}");
        }
        // it never darkens, and brightens with the albedo
        for i in 1..100 {
            let v = i as f32 / 100.0;
            assert!(at(v, 0.2) >= v && at(v, 0.8) >= at(v, 0.2), "V = {v}");
        }
    }

    /// The sky's irradiance: the cosine-weighted mean of its linear radiance over the hemisphere
    /// around d, against a numerical integral (10^6 directions on a grid): facing up, sideways,
    /// down and between.
    #[test]
    fn the_sky_irradiance_is_the_hemisphere_mean_of_its_radiance() {
        let up = Vec3::Y;
        for d in [Vec3::Y, Vec3::X, -Vec3::Y, Vec3::new(0.3, 0.8, -0.52).normalize()] {
            let (t, b) = d.any_orthonormal_pair();
            let (n, mut sum, mut weight) = (1000, 0.0f64, 0.0f64);
            for i in 0..n {
                for j in 0..n {
                    // uniform in (cos θ, φ): the cosine weight is cos θ
                    let cos_t = (i as f64 + 0.5) / n as f64;
                    let phi = std::f64::consts::TAU * (j as f64 + 0.5) / n as f64;
                    let sin_t = (1.0 - cos_t * cos_t).sqrt();
                    let w = d.as_dvec3() * cos_t + t.as_dvec3() * (sin_t * phi.cos()) + b.as_dvec3() * (sin_t * phi.sin());
                    sum += cos_t * (1.0 + SKY_GRADIENT as f64 * w.dot(up.as_dvec3()));
                    weight += cos_t;
                }
            }
            let expected = sum / weight;
            let got = sky_irradiance(Vec3::ONE, up, d).x as f64;
            assert!((got - expected).abs() < 1e-5, "d = {d}: {got} against {expected}");
        }
    }
}
