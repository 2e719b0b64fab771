//! Reflection and refraction directions and the exact Fresnel equations, written to stay finite at
//! `cos θ = ±1, 0` and slightly outside `[−1, 1]` from rounding.

use glam::Vec3;

/// Mirror direction of incident direction `u` about unit normal `n`: `R = u − 2(u·n)n` (the lecture's formula).
#[inline]
#[must_use]
pub fn reflect(u: Vec3, n: Vec3) -> Vec3 {
    u - 2.0 * u.dot(n) * n
}

/// Result of the dielectric Fresnel equations at one interface.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DielectricFresnel {
    /// Unpolarised reflectance F ∈ [0, 1]; 1 under total internal reflection.
    pub reflectance: f32,
    /// Cosine of the transmitted angle, signed opposite to the incident cosine; 0 under total internal reflection.
    pub cos_theta_t: f32,
    /// Relative index `η_t/η_i` seen by the incident ray.
    pub eta_it: f32,
    /// Its reciprocal `η_i/η_t`, the ratio in Snell's law `sin θt = η_ti sin θi`.
    pub eta_ti: f32,
}

/// Exact unpolarised Fresnel reflectance at a dielectric interface with relative index `eta = η_inside/η_outside`.
/// `cos_theta_i` is the cosine between the direction toward the viewer and the outward normal: negative when
/// the ray arrives from inside. An index-matched interface (`eta = 1`) reflects nothing at any angle.
/// Follows Mitsuba 3's `fresnel()` (include/mitsuba/render/fresnel.h).
#[inline]
#[must_use]
pub fn fresnel_dielectric(cos_theta_i: f32, eta: f32) -> DielectricFresnel {
    let cos_theta_i = cos_theta_i.clamp(-1.0, 1.0);
    let outside = cos_theta_i >= 0.0;
    let eta_it = if outside { eta } else { 1.0 / eta };
    let eta_ti = 1.0 / eta_it;
    if eta == 1.0 {
        return DielectricFresnel {
            reflectance: 0.0,
            cos_theta_t: -cos_theta_i,
            eta_it,
            eta_ti,
        };
    }
    // Snell: cos²θt = 1 − η_ti²(1 − cos²θi).
    let cos_theta_t_squared = 1.0 - eta_ti * eta_ti * (1.0 - cos_theta_i * cos_theta_i).max(0.0);
    if cos_theta_t_squared <= 0.0 {
        return DielectricFresnel {
            reflectance: 1.0,
            cos_theta_t: 0.0,
            eta_it,
            eta_ti,
        };
    }
    let cos_i = cos_theta_i.abs();
    let cos_t = cos_theta_t_squared.sqrt();
    let a_s = (cos_i - eta_it * cos_t) / (cos_i + eta_it * cos_t);
    let a_p = (cos_t - eta_it * cos_i) / (cos_t + eta_it * cos_i);
    let reflectance = (0.5 * (a_s * a_s + a_p * a_p)).clamp(0.0, 1.0);
    DielectricFresnel {
        reflectance,
        cos_theta_t: if outside { -cos_t } else { cos_t },
        eta_it,
        eta_ti,
    }
}

/// Refraction of incident direction `u` (toward the surface) through unit normal `n` facing the incident side
/// (`u·n ≤ 0`), with `eta_ti = η_i/η_t`. `None` under total internal reflection.
#[inline]
#[must_use]
pub fn refract(u: Vec3, n: Vec3, eta_ti: f32) -> Option<Vec3> {
    let cos_i = (-u.dot(n)).clamp(0.0, 1.0);
    let sin_t_squared = eta_ti * eta_ti * (1.0 - cos_i * cos_i).max(0.0);
    if sin_t_squared >= 1.0 {
        return None;
    }
    let cos_t = (1.0 - sin_t_squared).sqrt();
    Some((eta_ti * u + (eta_ti * cos_i - cos_t) * n).normalize_or(u))
}

/// Fresnel reflectance of a conductor with complex index `eta + i·k` (per channel), at incidence cosine
/// `cos_theta_i ∈ [0, 1]`, from the exact complex form of the Fresnel equations (pbrt-v4 `FrComplex`).
#[inline]
#[must_use]
pub fn fresnel_conductor(cos_theta_i: f32, eta: f32, k: f32) -> f32 {
    let cos_i = cos_theta_i.clamp(0.0, 1.0);
    let sin2_i = 1.0 - cos_i * cos_i;
    // Complex arithmetic on (re, im) pairs: sin²θt = sin²θi / η², cosθt = sqrt(1 − sin²θt).
    let (er, ei) = (eta, k);
    let eta_sq = (er * er - ei * ei, 2.0 * er * ei);
    let denom = eta_sq.0 * eta_sq.0 + eta_sq.1 * eta_sq.1;
    let sin2_t = (sin2_i * eta_sq.0 / denom, -sin2_i * eta_sq.1 / denom);
    let cos_t = complex_sqrt((1.0 - sin2_t.0, -sin2_t.1));
    let mul = |a: (f32, f32), b: (f32, f32)| (a.0 * b.0 - a.1 * b.1, a.0 * b.1 + a.1 * b.0);
    let norm = |a: (f32, f32)| a.0 * a.0 + a.1 * a.1;
    let eta_cos_i = (er * cos_i, ei * cos_i);
    let eta_cos_t = mul((er, ei), cos_t);
    // r_parl = (η cosθi − cosθt)/(η cosθi + cosθt); r_perp = (cosθi − η cosθt)/(cosθi + η cosθt).
    let parallel = norm((eta_cos_i.0 - cos_t.0, eta_cos_i.1 - cos_t.1))
        / norm((eta_cos_i.0 + cos_t.0, eta_cos_i.1 + cos_t.1));
    let perpendicular =
        norm((cos_i - eta_cos_t.0, -eta_cos_t.1)) / norm((cos_i + eta_cos_t.0, eta_cos_t.1));
    let reflectance = 0.5 * (parallel + perpendicular);
    if reflectance.is_finite() {
        reflectance.clamp(0.0, 1.0)
    } else {
        1.0
    }
}

/// Hemispherically averaged Fresnel reflectance of a dielectric interface with relative index `eta` seen from
/// the side where `eta` is the index ratio (Mitsuba's `fresnel_diffuse_reflectance`, "Fdr"): the fraction of
/// uniform diffuse illumination reflected. Egan and Hilgeman's fit (1973) for `eta < 1`, d'Eon and Irving's
/// (2011) otherwise.
#[inline]
#[must_use]
pub fn fresnel_diffuse_reflectance(eta: f32) -> f32 {
    let inv_eta = 1.0 / eta;
    if eta < 1.0 {
        0.0636 * inv_eta + (eta * (eta * -1.4399 + 0.7099) + 0.6681)
    } else {
        0.919_317
            + inv_eta
                * (-3.4793
                    + inv_eta
                        * (6.75335
                            + inv_eta * (-7.80989 + inv_eta * (4.98554 + inv_eta * -1.36881))))
    }
}

fn complex_sqrt(z: (f32, f32)) -> (f32, f32) {
    let modulus = (z.0 * z.0 + z.1 * z.1).sqrt();
    if modulus == 0.0 {
        return (0.0, 0.0);
    }
    let re = (0.5 * (modulus + z.0)).max(0.0).sqrt();
    let im = (0.5 * (modulus - z.0)).max(0.0).sqrt();
    (re, if z.1 < 0.0 { -im } else { im })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normal_incidence_and_reverse() {
        let f = fresnel_dielectric(1.0, 1.5);
        assert!((f.reflectance - 0.04).abs() < 1e-6);
        assert!((f.cos_theta_t + 1.0).abs() < 1e-6);
        assert!((f.eta_ti - 1.0 / 1.5).abs() < 1e-7);
        let r = fresnel_dielectric(-1.0, 1.5);
        assert!((r.reflectance - 0.04).abs() < 1e-6);
        assert!((r.cos_theta_t - 1.0).abs() < 1e-6);
        assert!((r.eta_ti - 1.5).abs() < 1e-6);
    }

    #[test]
    #[allow(clippy::excessive_precision)] // Mitsuba's reference values, verbatim
    fn forty_five_degrees_matches_closed_form() {
        let f = fresnel_dielectric(std::f32::consts::FRAC_1_SQRT_2, 1.5);
        let expected = 0.5 * (0.092_013_36f32.powi(2) + 0.303_337_05f32.powi(2));
        assert!(
            (f.reflectance - expected).abs() < 1e-6,
            "{} vs {expected}",
            f.reflectance
        );
        let theta_t = (-f.cos_theta_t).acos().to_degrees();
        assert!((theta_t - 28.125_505_7).abs() < 1e-4);
    }

    #[test]
    fn grazing_tir_and_rounding_outside_the_unit_interval() {
        assert_eq!(fresnel_dielectric(0.0, 1.5).reflectance, 1.0);
        // Inside glass at 45°: beyond the critical angle 41.8°.
        let tir = fresnel_dielectric(-std::f32::consts::FRAC_1_SQRT_2, 1.5);
        assert_eq!(tir.reflectance, 1.0);
        assert_eq!(tir.cos_theta_t, 0.0);
        let over = fresnel_dielectric(1.000_000_1, 1.5);
        assert_eq!(over, fresnel_dielectric(1.0, 1.5));
        let under = fresnel_dielectric(-1.000_000_1, 1.5);
        assert_eq!(under, fresnel_dielectric(-1.0, 1.5));
        assert!(fresnel_conductor(1.000_000_1, 0.2, 3.0).is_finite());
    }

    #[test]
    fn index_matched_interface_is_invisible() {
        for k in 0..=20 {
            let cos = -1.0 + 0.1 * k as f32;
            let f = fresnel_dielectric(cos, 1.0);
            assert_eq!(f.reflectance, 0.0);
            assert_eq!(f.cos_theta_t, -cos);
        }
        let u = Vec3::new(0.3, -0.8, 0.1).normalize();
        let t = refract(u, Vec3::Y, 1.0).expect("no TIR at eta 1");
        assert!((t - u).length() < 1e-6);
    }

    #[test]
    fn snell_holds_and_tir_returns_none() {
        for k in 1..20 {
            let theta = (k as f32) * 4.5f32.to_radians();
            let u = Vec3::new(theta.sin(), -theta.cos(), 0.0);
            let t = refract(u, Vec3::Y, 1.0 / 1.5).expect("entering glass");
            assert!((theta.sin() - 1.5 * t.x).abs() < 1e-5);
            assert!(t.y < 0.0);
        }
        let inside = Vec3::new(0.8, -0.6, 0.0);
        assert!(refract(inside, Vec3::Y, 1.5).is_none());
        assert_eq!(
            reflect(Vec3::new(1.0, -1.0, 0.0), Vec3::Y),
            Vec3::new(1.0, 1.0, 0.0)
        );
    }

    #[test]
    fn diffuse_fresnel_reflectance_matches_the_hemispherical_average() {
        // Fdr = ∫ F(cos θ)·2 cos θ d(cos θ), integrated numerically, for both sides of glass and water.
        for eta in [1.5f32, 1.0 / 1.5, 1.33, 1.0 / 1.33] {
            let n = 20_000;
            let mut sum = 0.0f64;
            for i in 0..n {
                let cos = (i as f32 + 0.5) / n as f32;
                sum +=
                    f64::from(fresnel_dielectric(cos, eta).reflectance * 2.0 * cos) / f64::from(n);
            }
            let fit = f64::from(fresnel_diffuse_reflectance(eta));
            assert!(
                (fit - sum).abs() < 2e-3 * sum.max(0.05),
                "eta {eta}: {fit} vs {sum}"
            );
        }
        assert!(fresnel_diffuse_reflectance(1.0).abs() < 1e-3);
    }

    #[test]
    fn conductor_reduces_to_dielectric_for_zero_k() {
        for k in 0..10 {
            let cos = 0.1 + 0.1 * k as f32;
            let c = fresnel_conductor(cos, 1.5, 0.0);
            let d = fresnel_dielectric(cos, 1.5).reflectance;
            assert!((c - d).abs() < 1e-5, "{c} vs {d}");
        }
        // Gold-like index at normal incidence: ((n−1)² + k²)/((n+1)² + k²).
        let (n, k) = (0.2f32, 3.0f32);
        let expected = ((n - 1.0).powi(2) + k * k) / ((n + 1.0).powi(2) + k * k);
        assert!((fresnel_conductor(1.0, n, k) - expected).abs() < 1e-5);
    }
}
