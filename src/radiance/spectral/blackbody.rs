//! Blackbody emission with Mitsuba 3's semantics (its `blackbody` spectrum, src/spectra/blackbody.cpp):
//! Planck's law in absolute units, W·m⁻²·sr⁻¹·nm⁻¹, with no normalisation beyond the metre → nanometre
//! factor 1e-9, and zero outside a wavelength range (360–830 nm by default). A scene modelled in metres
//! thus gets physical radiance: a 6500 K blackbody has a luminance (Y, with the film's `∫ȳ`
//! normalisation) of about 4·10⁴.

use super::cie::{WAVELENGTH_MAX_NM, WAVELENGTH_MIN_NM};

/// Speed of light, m/s (the constants Mitsuba uses: CODATA 2014).
const SPEED_OF_LIGHT_M_PER_S: f64 = 2.997_924_58e8;
/// Planck's constant, J·s.
const PLANCK_J_S: f64 = 6.626_070_04e-34;
/// Boltzmann's constant, J/K.
const BOLTZMANN_J_PER_K: f64 = 1.380_648_52e-23;

/// Planck's law: spectral radiance of a blackbody at `temperature_k`, W·m⁻²·sr⁻¹·nm⁻¹,
/// `1e-9 · 2hc² / (λ⁵ (exp(hc/(λkT)) − 1))` with λ in metres. Computed in f64 (λ⁵ underflows f32).
#[must_use]
pub fn planck_radiance(wavelength_nm: f32, temperature_k: f32) -> f32 {
    let c0 = 2.0 * PLANCK_J_S * SPEED_OF_LIGHT_M_PER_S * SPEED_OF_LIGHT_M_PER_S;
    let c1 = PLANCK_J_S * SPEED_OF_LIGHT_M_PER_S / BOLTZMANN_J_PER_K;
    let lambda_m = f64::from(wavelength_nm) * 1e-9;
    let value =
        1e-9 * c0 / (lambda_m.powi(5) * ((c1 / (lambda_m * f64::from(temperature_k))).exp_m1()));
    value as f32
}

/// A blackbody emitter's spectrum.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Blackbody {
    /// Temperature, K.
    pub temperature_k: f32,
    /// Shortest wavelength emitted, nm.
    pub wavelength_min_nm: f32,
    /// Longest wavelength emitted, nm.
    pub wavelength_max_nm: f32,
}

impl Blackbody {
    /// A blackbody at `temperature_k` over the whole sampled range (Mitsuba's default 360–830 nm).
    #[must_use]
    pub fn new(temperature_k: f32) -> Self {
        Self {
            temperature_k,
            wavelength_min_nm: WAVELENGTH_MIN_NM,
            wavelength_max_nm: WAVELENGTH_MAX_NM,
        }
    }

    /// Spectral radiance at `wavelength_nm`, W·m⁻²·sr⁻¹·nm⁻¹; zero outside the range.
    #[must_use]
    pub fn evaluate(&self, wavelength_nm: f32) -> f32 {
        if (self.wavelength_min_nm..=self.wavelength_max_nm).contains(&wavelength_nm) {
            planck_radiance(wavelength_nm, self.temperature_k)
        } else {
            0.0
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::SampledSpectrum;
    use super::super::cie::{CIE_Y_INTEGRAL_NM, cie_xyz, d65_normalised, lab_of_chromaticity};
    use super::*;
    use crate::radiance::Radiance;

    /// Planck's law in f64 (the test's own, independent of the f32 path).
    fn planck_f64(wavelength_nm: f64, temperature_k: f64) -> f64 {
        let (h, c, k) = (6.626_070_04e-34, 2.997_924_58e8, 1.380_648_52e-23);
        let l = wavelength_nm * 1e-9;
        1e-9 * 2.0 * h * c * c / (l.powi(5) * ((h * c / (l * k * temperature_k)).exp() - 1.0))
    }

    /// XYZ of `spectrum` by the trapezoidal rule at 0.1 nm against the matching-function table, in f64.
    fn xyz_f64(spectrum: impl Fn(f64) -> f64) -> [f64; 3] {
        let steps = 4700;
        let mut xyz = [0.0f64; 3];
        for i in 0..=steps {
            let w = if i == 0 || i == steps { 0.5 } else { 1.0 };
            let lambda = 360.0 + f64::from(i) * 0.1;
            let m = cie_xyz(lambda as f32);
            for c in 0..3 {
                xyz[c] += w * 0.1 * spectrum(lambda) * f64::from(m[c]);
            }
        }
        xyz.map(|v| v / f64::from(CIE_Y_INTEGRAL_NM))
    }

    #[test]
    fn blackbody_chromaticity_is_on_the_planckian_locus() {
        let white = xyz_f64(|w| f64::from(d65_normalised(w as f32)));
        // Published Planckian-locus chromaticities (CIE 1931 2°), to about 1e-4.
        let published = [
            (2700.0, 0.4599, 0.4106),
            (4000.0, 0.3805, 0.3768),
            (6500.0, 0.3135, 0.3237),
        ];
        for (temperature_k, x_published, y_published) in published {
            let locus = xyz_f64(|w| planck_f64(w, temperature_k));
            // The renderer's estimate: hero-wavelength samples of the f32 blackbody through the film's
            // Monte Carlo XYZ estimator.
            let blackbody = Blackbody::new(temperature_k as f32);
            let n = 200_000;
            let mut sum = [0.0f64; 3];
            for i in 0..n {
                let wavelengths = SampledSpectrum::sample_wavelengths((i as f32 + 0.5) / n as f32);
                let xyz = SampledSpectrum::from_fn(&wavelengths, |w| blackbody.evaluate(w))
                    .to_xyz(&wavelengths);
                for c in 0..3 {
                    sum[c] += f64::from(xyz[c]) / f64::from(n);
                }
            }
            let (a, b) = (
                lab_of_chromaticity(sum, white),
                lab_of_chromaticity(locus, white),
            );
            let delta_e =
                ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt();
            let total: f64 = sum.iter().sum();
            let (x, y) = (sum[0] / total, sum[1] / total);
            eprintln!("{temperature_k} K: xy ({x:.5}, {y:.5}), ΔE*ab to the locus {delta_e:.2e}");
            assert!(delta_e < 0.5, "{temperature_k} K: ΔE {delta_e}");
            assert!(
                (x - x_published).abs() < 1e-3 && (y - y_published).abs() < 1e-3,
                "{x} {y}"
            );
        }
    }

    #[test]
    fn planck_matches_mitsubas_units() {
        // The f32 evaluation agrees with the f64 formula, in W·m⁻²·sr⁻¹·nm⁻¹.
        let expected = planck_f64(555.0, 6500.0);
        assert!((f64::from(planck_radiance(555.0, 6500.0)) / expected - 1.0).abs() < 1e-5);
        assert_eq!(Blackbody::new(6500.0).evaluate(900.0), 0.0);
        let limited = Blackbody {
            temperature_k: 3000.0,
            wavelength_min_nm: 400.0,
            wavelength_max_nm: 700.0,
        };
        assert_eq!(limited.evaluate(390.0), 0.0);
        assert!(limited.evaluate(550.0) > 0.0);
    }
}
