//! The wavelengths one camera sample carries: four hero wavelengths (Wilkie et al. 2014, "Hero Wavelength
//! Spectral Sampling"), importance-sampled over the visible range with the density of Radziszewski, Boryczko
//! and Alda 2009, "An improved technique for full spectral rendering", as pbrt-v4 does.

use super::cie::{
    CIE_Y_INTEGRAL_NM, WAVELENGTH_MAX_NM, WAVELENGTH_MIN_NM, cie_xyz, d65_normalised,
};

/// Wavelengths per sample, and so components of a [`super::SampledSpectrum`].
pub const WAVELENGTH_SAMPLES: usize = 4;

/// Centre of the visible-range density, nm (Radziszewski et al.: `sech²(a(λ − 538 nm))`).
const VISIBLE_CENTRE_NM: f32 = 538.0;
/// Its inverse width, 1/nm.
const VISIBLE_RATE_PER_NM: f32 = 0.0072;

/// `tanh(a(λ_min − μ))` and `tanh(a(λ_max − μ))`: the density's CDF is linear in `tanh(a(λ − μ))`
/// between them. Written out (`tanh` is not `const`); a test checks them against the formula.
const VISIBLE_TANH_MIN: f32 = -0.856_910_6;
const VISIBLE_TANH_MAX: f32 = 0.970_591_35;

/// Density (per nm) of [`sample_visible_wavelength`]: `a·sech²(a(λ − μ)) / (tanh(a(λ_max − μ)) −
/// tanh(a(λ_min − μ)))` on 360–830 nm, zero outside. It follows the product of the colour-matching functions
/// with a typical illuminant, so the film's estimate of XYZ has low variance.
#[inline]
#[must_use]
pub fn visible_wavelength_pdf(wavelength_nm: f32) -> f32 {
    if !(WAVELENGTH_MIN_NM..=WAVELENGTH_MAX_NM).contains(&wavelength_nm) {
        return 0.0;
    }
    let tanh = (VISIBLE_RATE_PER_NM * (wavelength_nm - VISIBLE_CENTRE_NM)).tanh();
    pdf_from_tanh(tanh)
}

/// The density at the wavelength whose `tanh(a(λ − μ))` is `tanh`, using `sech² = 1 − tanh²`.
#[inline]
fn pdf_from_tanh(tanh: f32) -> f32 {
    VISIBLE_RATE_PER_NM * (1.0 - tanh * tanh) / (VISIBLE_TANH_MAX - VISIBLE_TANH_MIN)
}

/// `atanh(v) = ½ ln((1 + v)/(1 − v))`, one logarithm.
#[inline]
fn atanh(v: f32) -> f32 {
    0.5 * ((1.0 + v) / (1.0 - v)).ln()
}

/// A wavelength (nm) drawn from [`visible_wavelength_pdf`] by inverting its CDF at `u ∈ [0, 1)`:
/// `λ = μ + atanh(tanh(a(λ_min − μ)) + u·(tanh(a(λ_max − μ)) − tanh(a(λ_min − μ)))) / a`.
#[inline]
#[must_use]
pub fn sample_visible_wavelength(u: f32) -> f32 {
    sample_visible_with_pdf(u).0
}

/// [`sample_visible_wavelength`] and its density, the latter without another transcendental function.
#[inline]
fn sample_visible_with_pdf(u: f32) -> (f32, f32) {
    let tanh = VISIBLE_TANH_MIN + u * (VISIBLE_TANH_MAX - VISIBLE_TANH_MIN);
    let wavelength_nm = VISIBLE_CENTRE_NM + atanh(tanh) / VISIBLE_RATE_PER_NM;
    (
        wavelength_nm.clamp(WAVELENGTH_MIN_NM, WAVELENGTH_MAX_NM),
        pdf_from_tanh(tanh),
    )
}

/// The hero wavelengths of one sample and the density each was drawn with, plus what every spectral
/// evaluation of the sample needs at them, looked up once per sample rather than once per use.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SampledWavelengths {
    wavelength_nm: [f32; WAVELENGTH_SAMPLES],
    pdf_per_nm: [f32; WAVELENGTH_SAMPLES],
    /// `(λ − 360 nm)/(470 nm)`, the variable of the RGB-upsampling polynomials.
    normalised: [f32; WAVELENGTH_SAMPLES],
    /// D65 of luminance 1 at each wavelength (white light).
    white_light: [f32; WAVELENGTH_SAMPLES],
    /// `x̄ȳz̄(λᵢ) / (N p(λᵢ) ∫ȳ)`: the film's Monte Carlo weight of each wavelength's value.
    film_weight: [[f32; 3]; WAVELENGTH_SAMPLES],
}

impl SampledWavelengths {
    /// Four wavelengths from one uniform number: the `i`-th is drawn at `u + i/4` (wrapped into [0, 1)), so
    /// they are stratified over the visible density (Wilkie et al.'s rotation in primary sample space).
    #[must_use]
    pub fn sample_visible(u: f32) -> Self {
        let mut wavelength_nm = [0.0; WAVELENGTH_SAMPLES];
        let mut pdf_per_nm = [0.0; WAVELENGTH_SAMPLES];
        for i in 0..WAVELENGTH_SAMPLES {
            let mut shifted = u + i as f32 / WAVELENGTH_SAMPLES as f32;
            if shifted >= 1.0 {
                shifted -= 1.0;
            }
            (wavelength_nm[i], pdf_per_nm[i]) = sample_visible_with_pdf(shifted);
        }
        let mut wavelengths = Self {
            wavelength_nm,
            pdf_per_nm,
            normalised: wavelength_nm
                .map(|w| (w - WAVELENGTH_MIN_NM) / (WAVELENGTH_MAX_NM - WAVELENGTH_MIN_NM)),
            white_light: wavelength_nm.map(d65_normalised),
            film_weight: [[0.0; 3]; WAVELENGTH_SAMPLES],
        };
        wavelengths.update_film_weights();
        wavelengths
    }

    /// Recomputes [`Self::film_weight`] from the densities (a zero density weighs nothing).
    fn update_film_weights(&mut self) {
        for i in 0..WAVELENGTH_SAMPLES {
            let pdf = self.pdf_per_nm[i];
            self.film_weight[i] = if pdf > 0.0 {
                let scale = 1.0 / (WAVELENGTH_SAMPLES as f32 * pdf * CIE_Y_INTEGRAL_NM);
                cie_xyz(self.wavelength_nm[i]).map(|m| m * scale)
            } else {
                [0.0; 3]
            };
        }
    }

    /// Each wavelength as `(λ − 360 nm)/(470 nm)`.
    #[inline]
    #[must_use]
    pub fn normalised(&self) -> [f32; WAVELENGTH_SAMPLES] {
        self.normalised
    }

    /// White light, D65 of luminance 1, at each wavelength.
    #[inline]
    #[must_use]
    pub fn white_light(&self) -> [f32; WAVELENGTH_SAMPLES] {
        self.white_light
    }

    /// The film's weight of each wavelength's value: `x̄ȳz̄(λᵢ) / (N p(λᵢ) ∫ȳ)`, so that `Σᵢ Lᵢ wᵢ` is the
    /// sample's estimate of XYZ.
    #[inline]
    #[must_use]
    pub fn film_weight(&self) -> [[f32; 3]; WAVELENGTH_SAMPLES] {
        self.film_weight
    }

    /// The wavelengths, nm.
    #[inline]
    #[must_use]
    pub fn wavelength_nm(&self) -> [f32; WAVELENGTH_SAMPLES] {
        self.wavelength_nm
    }

    /// The density each wavelength was drawn with, per nm.
    #[inline]
    #[must_use]
    pub fn pdf_per_nm(&self) -> [f32; WAVELENGTH_SAMPLES] {
        self.pdf_per_nm
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_written_out_constants_are_the_formula() {
        let at = |w: f32| (VISIBLE_RATE_PER_NM * (w - VISIBLE_CENTRE_NM)).tanh();
        assert!((at(WAVELENGTH_MIN_NM) - VISIBLE_TANH_MIN).abs() < 1e-6);
        assert!((at(WAVELENGTH_MAX_NM) - VISIBLE_TANH_MAX).abs() < 1e-6);
        for u in [0.01, 0.3, 0.77, 0.99] {
            let (w, pdf) = sample_visible_with_pdf(u);
            assert!((pdf - visible_wavelength_pdf(w)).abs() < 1e-5 * pdf);
        }
    }

    #[test]
    fn the_visible_density_integrates_to_one() {
        let steps = 47_000;
        let step_nm = (WAVELENGTH_MAX_NM - WAVELENGTH_MIN_NM) / steps as f32;
        let total: f64 = (0..steps)
            .map(|i| {
                f64::from(visible_wavelength_pdf(
                    WAVELENGTH_MIN_NM + (i as f32 + 0.5) * step_nm,
                )) * f64::from(step_nm)
            })
            .sum();
        assert!((total - 1.0).abs() < 1e-4, "{total}");
    }

    #[test]
    fn sampling_inverts_the_cdf() {
        // The CDF at the sampled wavelength, integrated numerically, is the uniform number it came from.
        for u in [0.0, 0.1, 0.25, 0.5, 0.9, 0.999] {
            let wavelength_nm = sample_visible_wavelength(u);
            let steps = 20_000;
            let step_nm = (wavelength_nm - WAVELENGTH_MIN_NM) / steps as f32;
            let cdf: f64 = (0..steps)
                .map(|i| {
                    f64::from(visible_wavelength_pdf(
                        WAVELENGTH_MIN_NM + (i as f32 + 0.5) * step_nm,
                    )) * f64::from(step_nm)
                })
                .sum();
            assert!((cdf - f64::from(u)).abs() < 1e-4, "u {u}: cdf {cdf}");
        }
    }

    #[test]
    fn hero_wavelengths_are_stratified_and_in_range() {
        let w = SampledWavelengths::sample_visible(0.3);
        let expected = [0.3, 0.55, 0.8, 0.05].map(sample_visible_wavelength);
        for (a, b) in w.wavelength_nm().iter().zip(expected) {
            assert!((a - b).abs() < 1e-3);
            assert!((WAVELENGTH_MIN_NM..=WAVELENGTH_MAX_NM).contains(a));
        }
        assert!(w.pdf_per_nm().iter().all(|&p| p > 0.0));
    }
}
