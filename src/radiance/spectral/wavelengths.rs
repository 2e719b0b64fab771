//! The wavelengths one camera sample carries: `N` hero wavelengths (Wilkie et al. 2014, "Hero Wavelength
//! Spectral Sampling"; four by default, [`WavelengthCount`] lists the counts prism renders with),
//! importance-sampled over the visible range with the density of Radziszewski, Boryczko and Alda 2009, "An
//! improved technique for full spectral rendering", as pbrt-v4 does.

use super::cie::{CIE_Y_INTEGRAL_NM, WAVELENGTH_MAX_NM, WAVELENGTH_MIN_NM, cie_xyz_and_white};

/// Wavelengths per sample of the default spectral variant, and so components of a
/// [`super::SampledSpectrum`] (and of [`SampledWavelengths`]).
pub const WAVELENGTH_SAMPLES: usize = 4;

/// How many hero wavelengths each camera sample of a spectral render carries: one of the counts the
/// render entry is compiled for (each is a monomorphized instance of the integrators, so the set is kept
/// small). More wavelengths per sample cost more per sample and give less colour noise per sample.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum WavelengthCount {
    /// One wavelength per sample (pure importance sampling, no stratification).
    One,
    /// Two wavelengths, half the range apart in primary sample space.
    Two,
    /// Four wavelengths (the default: pbrt-v4's `NSpectrumSamples`).
    #[default]
    Four,
    /// Eight wavelengths.
    Eight,
}

impl WavelengthCount {
    /// Every count, smallest first.
    pub const ALL: [Self; 4] = [Self::One, Self::Two, Self::Four, Self::Eight];

    /// The number of wavelengths.
    #[must_use]
    pub const fn count(self) -> usize {
        match self {
            Self::One => 1,
            Self::Two => 2,
            Self::Four => 4,
            Self::Eight => 8,
        }
    }

    /// The variant for `count` wavelengths, if prism renders with that many.
    #[must_use]
    pub fn from_count(count: usize) -> Option<Self> {
        Self::ALL.into_iter().find(|c| c.count() == count)
    }

    /// The counts, comma-separated (`1, 2, 4, 8`), for error messages.
    #[must_use]
    pub fn list() -> String {
        Self::ALL.map(|c| c.count().to_string()).join(", ")
    }
}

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
    (1.0 - tanh * tanh) * PDF_PER_SECH_SQUARED
}

/// `a / (tanh(a(λ_max − μ)) − tanh(a(λ_min − μ)))`: the density per unit of `sech²(a(λ − μ))`.
const PDF_PER_SECH_SQUARED: f32 = VISIBLE_RATE_PER_NM / (VISIBLE_TANH_MAX - VISIBLE_TANH_MIN);

/// `1/a`, nm: the density's width (a product where the inverse CDF divided by `a`).
const VISIBLE_WIDTH_NM: f32 = 1.0 / VISIBLE_RATE_PER_NM;

/// `1/(λ_max − λ_min)`, per nm: the scale of the upsampling polynomials' normalised wavelength.
const INVERSE_RANGE_PER_NM: f32 = 1.0 / (WAVELENGTH_MAX_NM - WAVELENGTH_MIN_NM);

/// The film's weight `x̄ȳz̄(λ) / (N p(λ) ∫ȳ)` of a wavelength drawn with density `pdf` among `count`
/// (a zero density weighs nothing).
#[inline]
fn film_weight(matching: [f32; 3], pdf: f32, count: usize) -> [f32; 3] {
    if pdf > 0.0 {
        let scale = 1.0 / (count as f32 * pdf * CIE_Y_INTEGRAL_NM);
        [
            matching[0] * scale,
            matching[1] * scale,
            matching[2] * scale,
        ]
    } else {
        [0.0; 3]
    }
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
    let tanh = visible_tanh(u);
    (
        wavelength_from_atanh_ratio(atanh_ratio(tanh).ln()),
        pdf_from_tanh(tanh),
    )
}

/// `tanh(a(λ − μ))` of the wavelength drawn at `u`: the CDF is linear in it.
#[inline(always)]
fn visible_tanh(u: f32) -> f32 {
    VISIBLE_TANH_MIN + u * (VISIBLE_TANH_MAX - VISIBLE_TANH_MIN)
}

/// `(1 + v)/(1 − v)`, whose logarithm is `2 atanh(v)`.
#[inline(always)]
fn atanh_ratio(v: f32) -> f32 {
    (1.0 + v) / (1.0 - v)
}

/// The wavelength (nm, within the tables) whose `tanh(a(λ − μ))` has [`atanh_ratio`] of logarithm
/// `logarithm`: `λ = μ + atanh(v)/a`.
#[inline(always)]
fn wavelength_from_atanh_ratio(logarithm: f32) -> f32 {
    (VISIBLE_CENTRE_NM + 0.5 * logarithm * VISIBLE_WIDTH_NM)
        .clamp(WAVELENGTH_MIN_NM, WAVELENGTH_MAX_NM)
}

/// The `N` hero wavelengths of one sample and the density each was drawn with, plus what every spectral
/// evaluation of the sample needs at them, looked up once per sample rather than once per use.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HeroWavelengths<const N: usize> {
    wavelength_nm: [f32; N],
    pdf_per_nm: [f32; N],
    /// `(λ − 360 nm)/(470 nm)`, the variable of the RGB-upsampling polynomials.
    normalised: [f32; N],
    /// D65 of luminance 1 at each wavelength (white light).
    white_light: [f32; N],
    /// `x̄ȳz̄(λᵢ) / (N p(λᵢ) ∫ȳ)`: the film's Monte Carlo weight of each wavelength's value.
    film_weight: [[f32; 3]; N],
}

/// The wavelengths of the default spectral variant: [`WAVELENGTH_SAMPLES`] (four) per sample.
pub type SampledWavelengths = HeroWavelengths<WAVELENGTH_SAMPLES>;

impl<const N: usize> HeroWavelengths<N> {
    /// `N` wavelengths from one uniform number, as pbrt-v4's `SampledWavelengths::SampleVisible`: the first
    /// (the hero) is importance-sampled at `u`, the `i`-th at `u + i/N` (wrapped into [0, 1)), so they are
    /// stratified over the visible density (Wilkie et al.'s rotation in primary sample space). Each shifted
    /// number is uniform on its own, so each wavelength's density is [`visible_wavelength_pdf`] and the
    /// film's estimate `(1/N) Σᵢ L(λᵢ) x̄ȳz̄(λᵢ) / p(λᵢ)` is unbiased for every `N`.
    #[must_use]
    pub fn sample_visible(u: f32) -> Self {
        let mut wavelengths = Self {
            wavelength_nm: [0.0; N],
            pdf_per_nm: [0.0; N],
            normalised: [0.0; N],
            white_light: [0.0; N],
            film_weight: [[0.0; 3]; N],
        };
        // In phases, each an element-wise loop over the wavelengths that the compiler can vectorise (the
        // divisions above all), with the logarithm and the table lookup apart: the same operations on
        // each wavelength as `sample_visible_with_pdf` and `film_weight`, so the same values, bit for bit.
        // Two divisions a wavelength, with products by constants where the formulas divide.
        let tanh: [f32; N] = std::array::from_fn(|i| {
            let mut shifted = u + i as f32 / N as f32;
            if shifted >= 1.0 {
                shifted -= 1.0;
            }
            visible_tanh(shifted)
        });
        let logarithm = tanh.map(atanh_ratio).map(f32::ln);
        for i in 0..N {
            let wavelength_nm = wavelength_from_atanh_ratio(logarithm[i]);
            wavelengths.wavelength_nm[i] = wavelength_nm;
            wavelengths.pdf_per_nm[i] = pdf_from_tanh(tanh[i]);
            wavelengths.normalised[i] = (wavelength_nm - WAVELENGTH_MIN_NM) * INVERSE_RANGE_PER_NM;
        }
        for i in 0..N {
            let (matching, white_light) = cie_xyz_and_white(wavelengths.wavelength_nm[i]);
            wavelengths.white_light[i] = white_light;
            wavelengths.film_weight[i] = film_weight(matching, wavelengths.pdf_per_nm[i], N);
        }
        wavelengths
    }

    /// Each wavelength as `(λ − 360 nm)/(470 nm)`.
    #[inline]
    #[must_use]
    pub fn normalised(&self) -> [f32; N] {
        self.normalised
    }

    /// White light, D65 of luminance 1, at each wavelength.
    #[inline]
    #[must_use]
    pub fn white_light(&self) -> [f32; N] {
        self.white_light
    }

    /// The film's weight of each wavelength's value: `x̄ȳz̄(λᵢ) / (N p(λᵢ) ∫ȳ)`, so that `Σᵢ Lᵢ wᵢ` is the
    /// sample's estimate of XYZ.
    #[inline]
    #[must_use]
    pub fn film_weight(&self) -> [[f32; 3]; N] {
        self.film_weight
    }

    /// The wavelengths, nm.
    #[inline]
    #[must_use]
    pub fn wavelength_nm(&self) -> [f32; N] {
        self.wavelength_nm
    }

    /// The density each wavelength was drawn with, per nm.
    #[inline]
    #[must_use]
    pub fn pdf_per_nm(&self) -> [f32; N] {
        self.pdf_per_nm
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::radiance::spectral::cie::cie_xyz;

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

    fn check_phased<const N: usize>() {
        for k in 0..10_000 {
            let u = k as f32 / 10_000.0;
            let w = HeroWavelengths::<N>::sample_visible(u);
            for i in 0..N {
                let mut shifted = u + i as f32 / N as f32;
                if shifted >= 1.0 {
                    shifted -= 1.0;
                }
                let (wavelength_nm, pdf) = sample_visible_with_pdf(shifted);
                assert_eq!(
                    w.wavelength_nm()[i].to_bits(),
                    wavelength_nm.to_bits(),
                    "u {u}"
                );
                assert_eq!(w.pdf_per_nm()[i].to_bits(), pdf.to_bits(), "u {u}");
                let normalised = (wavelength_nm - WAVELENGTH_MIN_NM) * INVERSE_RANGE_PER_NM;
                assert_eq!(w.normalised()[i].to_bits(), normalised.to_bits(), "u {u}");
                let (matching, white_light) = cie_xyz_and_white(wavelength_nm);
                assert_eq!(w.white_light()[i].to_bits(), white_light.to_bits(), "u {u}");
                let film = film_weight(matching, pdf, N);
                assert_eq!(w.film_weight()[i].map(f32::to_bits), film.map(f32::to_bits));
            }
        }
    }

    #[test]
    fn the_phased_loop_gives_each_wavelength_of_the_single_formula_bit_for_bit() {
        check_phased::<1>();
        check_phased::<2>();
        check_phased::<4>();
        check_phased::<8>();
    }

    fn check_stratification<const N: usize>(u: f32) {
        let w = HeroWavelengths::<N>::sample_visible(u);
        for i in 0..N {
            let shifted = (u + i as f32 / N as f32).fract();
            let expected = sample_visible_wavelength(shifted);
            assert!(
                (w.wavelength_nm()[i] - expected).abs() < 1e-3,
                "N = {N}, i = {i}"
            );
            let pdf = visible_wavelength_pdf(w.wavelength_nm()[i]);
            assert!(
                (w.pdf_per_nm()[i] - pdf).abs() < 1e-5 * pdf,
                "N = {N}, i = {i}"
            );
            let scale = 1.0 / (N as f32 * pdf * CIE_Y_INTEGRAL_NM);
            let film = cie_xyz(w.wavelength_nm()[i]).map(|m| m * scale);
            for (a, b) in w.film_weight()[i].iter().zip(film) {
                assert!((a - b).abs() <= 1e-4 * b.abs() + 1e-9, "N = {N}, i = {i}");
            }
        }
    }

    #[test]
    fn every_count_stratifies_at_equal_offsets_with_its_own_weights() {
        for u in [0.0, 0.3, 0.77] {
            check_stratification::<1>(u);
            check_stratification::<2>(u);
            check_stratification::<4>(u);
            check_stratification::<8>(u);
        }
        assert_eq!(WavelengthCount::default().count(), WAVELENGTH_SAMPLES);
        for count in WavelengthCount::ALL {
            assert_eq!(WavelengthCount::from_count(count.count()), Some(count));
        }
        assert_eq!(WavelengthCount::from_count(3), None);
        assert_eq!(WavelengthCount::list(), "1, 2, 4, 8");
    }
}
