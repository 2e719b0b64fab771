//! The spectral radiance variants: values at a sample's `N` hero wavelengths ([`HeroSpectrum`]; four in
//! the default [`SampledSpectrum`]). The integrators run on each unchanged through [`Radiance`],
//! monomorphized per `N`; scene colours enter through Jakob–Hanika upsampling and the film gets linear
//! Rec.709 through CIE XYZ.

use std::ops::{Add, AddAssign, Mul, MulAssign};

use super::cie::{WAVELENGTH_MAX_NM, WAVELENGTH_MIN_NM, xyz_to_rec709};
use super::rgb_upsampling::RgbSpectrum;
use super::scene_spectrum::{MeasuredSpectrum, Spectrum};
use super::wavelengths::{HeroWavelengths, WAVELENGTH_SAMPLES};
use crate::radiance::{Radiance, Rgb};

/// A spectral quantity (radiance, throughput, reflectance) at the `N` [`HeroWavelengths`] of its sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HeroSpectrum<const N: usize> {
    /// Value at each wavelength, in the order of the sample's wavelengths.
    pub values: [f32; N],
}

/// The default spectral variant: [`WAVELENGTH_SAMPLES`] (four) hero wavelengths per sample.
pub type SampledSpectrum = HeroSpectrum<WAVELENGTH_SAMPLES>;

impl<const N: usize> Default for HeroSpectrum<N> {
    #[inline]
    fn default() -> Self {
        Self::new([0.0; N])
    }
}

impl<const N: usize> HeroSpectrum<N> {
    /// [`Radiance::from_rgb_illuminant`] of a colour that is not grey: its spectrum times white light.
    #[inline(never)]
    fn coloured_illuminant(rgb: Rgb, wavelengths: &HeroWavelengths<N>) -> Self {
        let spectrum = RgbSpectrum::new(rgb);
        Self::new(wavelengths.white_light())
            * Self::new(spectrum.evaluate_normalised_at(&wavelengths.normalised()))
    }

    /// A spectrum from its values.
    #[inline]
    #[must_use]
    pub const fn new(values: [f32; N]) -> Self {
        Self { values }
    }

    /// The values of `spectrum(λ)` at the sample's wavelengths.
    #[inline]
    #[must_use]
    pub fn from_fn(wavelengths: &HeroWavelengths<N>, spectrum: impl Fn(f32) -> f32) -> Self {
        let wavelength_nm = wavelengths.wavelength_nm();
        Self::new(std::array::from_fn(|i| spectrum(wavelength_nm[i])))
    }

    /// Component-wise map.
    // `std::array::from_fn` rather than `<[f32; N]>::map`, which the compiler kept out of line (as
    // `try_map`, 3 % of a spectral render) where this is used for `spectrum * scalar`.
    #[inline]
    #[must_use]
    pub fn map(self, f: impl Fn(f32) -> f32) -> Self {
        Self::new(std::array::from_fn(|i| f(self.values[i])))
    }

    /// The sample's estimate of CIE XYZ, normalised so that a spectrum of constant 1 has Y = 1: the Monte
    /// Carlo estimate `(1/N) Σᵢ L(λᵢ) x̄ȳz̄(λᵢ) / p(λᵢ)`, divided by `∫ȳ` (pbrt-v4's `SampledSpectrum::ToXYZ`
    /// is the same estimator). Terminated wavelengths (density 0) contribute nothing.
    #[inline]
    #[must_use]
    pub fn to_xyz(self, wavelengths: &HeroWavelengths<N>) -> [f32; 3] {
        let weights = wavelengths.film_weight();
        let mut xyz = [0.0f32; 3];
        for (value, weight) in self.values.iter().zip(weights) {
            for c in 0..3 {
                xyz[c] += value * weight[c];
            }
        }
        xyz
    }
}

impl<const N: usize> Add for HeroSpectrum<N> {
    type Output = Self;
    #[inline]
    fn add(self, o: Self) -> Self {
        Self::new(std::array::from_fn(|i| self.values[i] + o.values[i]))
    }
}

impl<const N: usize> AddAssign for HeroSpectrum<N> {
    #[inline]
    fn add_assign(&mut self, o: Self) {
        *self = *self + o;
    }
}

impl<const N: usize> Mul for HeroSpectrum<N> {
    type Output = Self;
    #[inline]
    fn mul(self, o: Self) -> Self {
        Self::new(std::array::from_fn(|i| self.values[i] * o.values[i]))
    }
}

impl<const N: usize> MulAssign for HeroSpectrum<N> {
    #[inline]
    fn mul_assign(&mut self, o: Self) {
        *self = *self * o;
    }
}

impl<const N: usize> Mul<f32> for HeroSpectrum<N> {
    type Output = Self;
    #[inline]
    fn mul(self, s: f32) -> Self {
        self.map(|v| v * s)
    }
}

impl<const N: usize> Radiance for HeroSpectrum<N> {
    type Wavelengths = HeroWavelengths<N>;
    const SAMPLES_WAVELENGTHS: bool = true;
    const WAVELENGTH_COUNT: usize = N;

    #[inline]
    fn sample_wavelengths(u: f32) -> HeroWavelengths<N> {
        HeroWavelengths::sample_visible(u)
    }

    #[inline]
    fn from_rgb(rgb: Rgb, wavelengths: &HeroWavelengths<N>) -> Self {
        // Greys are flat spectra: no table lookup on the common path.
        if rgb.r == rgb.g && rgb.g == rgb.b {
            return Self::splat(rgb.r.max(0.0));
        }
        let spectrum = RgbSpectrum::new(rgb);
        Self::new(spectrum.evaluate_normalised_at(&wavelengths.normalised()))
    }

    #[inline(always)]
    fn from_rgb_illuminant(rgb: Rgb, wavelengths: &HeroWavelengths<N>) -> Self {
        // The colour's spectrum times D65 of luminance 1, so (1, 1, 1) light is D65 and films as
        // (1, 1, 1) (pbrt-v4's RGBIlluminantSpectrum makes the same choice for sRGB). Greys (white light,
        // most lights) are a product in line; a colour is upsampled out of line.
        if rgb.r == rgb.g && rgb.g == rgb.b {
            return Self::new(wavelengths.white_light()) * rgb.r.max(0.0);
        }
        Self::coloured_illuminant(rgb, wavelengths)
    }

    #[inline]
    fn from_emission<'a>(
        rgb: Rgb,
        measured: impl FnOnce() -> Option<&'a MeasuredSpectrum>,
        wavelengths: &HeroWavelengths<N>,
    ) -> Self {
        match measured() {
            Some(m) => Self::from_fn(wavelengths, |w| m.curve.evaluate(w)) * m.scale_of(rgb),
            None => Self::from_rgb_illuminant(rgb, wavelengths),
        }
    }

    #[inline]
    fn from_spectrum_pair(
        a: &Spectrum,
        b: &Spectrum,
        f: impl Fn(f32, f32) -> f32,
        wavelengths: &HeroWavelengths<N>,
    ) -> Self {
        let values = |s: &Spectrum| match s {
            Spectrum::Rgb(rgb) => Self::from_rgb(*rgb, wavelengths).values,
            Spectrum::Measured(m) => wavelengths.wavelength_nm().map(|w| m.curve.evaluate(w)),
        };
        let (a, b) = (values(a), values(b));
        Self::new(std::array::from_fn(|i| f(a[i], b[i])))
    }

    #[inline]
    fn from_measured(measured: &MeasuredSpectrum, wavelengths: &HeroWavelengths<N>) -> Self {
        Self::from_fn(wavelengths, |w| measured.curve.evaluate(w))
    }

    #[inline]
    fn map_components(self, f: impl Fn(f32) -> f32) -> Self {
        self.map(f)
    }

    #[inline]
    fn to_rgb(self, wavelengths: &HeroWavelengths<N>) -> Rgb {
        xyz_to_rec709(self.to_xyz(wavelengths))
    }

    #[inline]
    fn wavelength_nm(wavelengths: &HeroWavelengths<N>, index: usize) -> Option<f32> {
        wavelengths.wavelength_nm().get(index).copied()
    }

    fn add_to_spectral_bins(self, wavelengths: &HeroWavelengths<N>, bins: &mut [f64]) {
        if bins.is_empty() {
            return;
        }
        let width_nm = f64::from(WAVELENGTH_MAX_NM - WAVELENGTH_MIN_NM) / bins.len() as f64;
        for ((&value, &wavelength_nm), &pdf) in self
            .values
            .iter()
            .zip(&wavelengths.wavelength_nm())
            .zip(&wavelengths.pdf_per_nm())
        {
            if !(pdf > 0.0) {
                continue;
            }
            let offset = f64::from(wavelength_nm - WAVELENGTH_MIN_NM) / width_nm;
            let bin = (offset.max(0.0) as usize).min(bins.len() - 1);
            bins[bin] += f64::from(value) / (N as f64 * f64::from(pdf) * width_nm);
        }
    }

    #[inline]
    fn single_wavelength(index: usize, value: f32) -> Self {
        let mut values = [0.0; N];
        if let Some(v) = values.get_mut(index) {
            *v = value;
        }
        Self::new(values)
    }

    #[inline]
    fn splat(value: f32) -> Self {
        Self::new([value; N])
    }

    #[inline]
    fn max_component(self) -> f32 {
        self.values.into_iter().fold(f32::NEG_INFINITY, f32::max)
    }

    #[inline]
    fn is_finite(self) -> bool {
        self.values.iter().all(|v| v.is_finite())
    }

    #[inline]
    fn is_black(self) -> bool {
        self.values.iter().all(|&v| v == 0.0)
    }

    #[inline]
    fn exp(self) -> Self {
        self.map(f32::exp)
    }

    #[inline]
    fn powf(self, exponent: f32) -> Self {
        self.map(|v| v.powf(exponent))
    }

    #[inline]
    fn clamp_non_negative(self) -> Self {
        self.map(|v| v.max(0.0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The film's value for a reflectance `albedo` lit by light `light`, averaged over `n` stratified
    /// wavelength samples (the render loop's estimate after `n` camera samples).
    fn converged(albedo: Rgb, light: Rgb, n: u32) -> Rgb {
        let mut sum = [0.0f64; 3];
        for i in 0..n {
            let wavelengths = SampledSpectrum::sample_wavelengths((i as f32 + 0.5) / n as f32);
            let value = SampledSpectrum::from_rgb(albedo, &wavelengths)
                * SampledSpectrum::from_rgb_illuminant(light, &wavelengths);
            let rgb = value.to_rgb(&wavelengths).to_array();
            for c in 0..3 {
                sum[c] += f64::from(rgb[c]);
            }
        }
        let rgb = sum.map(|s| (s / f64::from(n)) as f32);
        Rgb::from_array(rgb)
    }

    #[test]
    fn white_reflectance_under_white_light_is_neutral() {
        let rgb = converged(Rgb::WHITE, Rgb::WHITE, 100_000);
        let spread = rgb.r.max(rgb.g).max(rgb.b) - rgb.r.min(rgb.g).min(rgb.b);
        eprintln!("white under white: {rgb:?}, spread {spread:e}");
        assert!(spread < 1e-3, "{rgb:?}");
        for c in rgb.to_array() {
            assert!((c - 1.0).abs() < 1e-3, "{rgb:?}");
        }
    }

    #[test]
    fn saturated_colours_round_trip_through_upsampling() {
        let colours = [
            Rgb::new(0.8, 0.1, 0.1),
            Rgb::new(0.1, 0.7, 0.1),
            Rgb::new(0.1, 0.1, 0.8),
            Rgb::new(0.75, 0.08, 0.06),
            Rgb::new(0.15, 0.35, 0.9),
            Rgb::new(0.9, 0.8, 0.05),
            Rgb::new(0.05, 0.6, 0.7),
        ];
        let mut worst = 0.0f32;
        for colour in colours {
            let rgb = converged(colour, Rgb::WHITE, 100_000);
            let error = (rgb - colour).to_array().map(f32::abs);
            let error = error[0].max(error[1]).max(error[2]);
            worst = worst.max(error);
            assert!(error < 0.01, "{colour:?} → {rgb:?}");
        }
        eprintln!("round trip worst |Δrgb| = {worst:e}");
    }

    #[test]
    fn coloured_light_on_white_keeps_its_colour() {
        let light = Rgb::new(1.0, 0.5, 0.25);
        let rgb = converged(Rgb::WHITE, light * 3.0, 100_000);
        for (a, b) in rgb.to_array().into_iter().zip((light * 3.0).to_array()) {
            assert!((a - b).abs() < 0.02 * b, "{rgb:?}");
        }
    }

    #[test]
    fn the_hero_wavelength_alone_still_estimates_the_same_colour() {
        // What the path tracer does at a dispersive interface: the hero goes on, weighted by the number of
        // wavelengths, the others are dropped.
        let n = 100_000;
        let mut sum = [0.0f64; 3];
        for i in 0..n {
            let wavelengths = SampledSpectrum::sample_wavelengths((i as f32 + 0.5) / n as f32);
            let value = SampledSpectrum::from_rgb_illuminant(Rgb::WHITE, &wavelengths)
                * SampledSpectrum::single_wavelength(0, SampledSpectrum::WAVELENGTH_COUNT as f32);
            for (s, c) in sum.iter_mut().zip(value.to_rgb(&wavelengths).to_array()) {
                *s += f64::from(c);
            }
        }
        for s in sum {
            assert!((s / f64::from(n) - 1.0).abs() < 1e-3, "{sum:?}");
        }
    }

    /// The film's XYZ of `spectrum` (a radiance per wavelength) estimated with `N` hero wavelengths per
    /// sample and averaged over `n` samples whose uniform numbers cover [0, 1) evenly: the expectation
    /// of the one-sample estimator over its random number, to the grid's precision.
    fn expected_xyz<const N: usize>(spectrum: impl Fn(f32) -> f32, n: u32) -> [f64; 3] {
        let mut sum = [0.0f64; 3];
        for i in 0..n {
            let wavelengths = HeroSpectrum::<N>::sample_wavelengths((i as f32 + 0.5) / n as f32);
            let xyz = HeroSpectrum::<N>::from_fn(&wavelengths, &spectrum).to_xyz(&wavelengths);
            for (s, c) in sum.iter_mut().zip(xyz) {
                *s += f64::from(c);
            }
        }
        sum.map(|s| s / f64::from(n))
    }

    #[test]
    fn the_xyz_estimate_is_unbiased_for_every_wavelength_count() {
        use crate::radiance::spectral::cie::{CIE_Y_INTEGRAL_NM, cie_xyz};
        // A spectrum with structure everywhere in the range (a ramp times a ripple), so that a wrong
        // density or a wrong 1/N would show.
        let spectrum = |w: f32| (0.3 + (w - 360.0) / 470.0) * (1.2 + (w / 23.0).sin());
        let steps = 47_000;
        let step_nm = f64::from(WAVELENGTH_MAX_NM - WAVELENGTH_MIN_NM) / f64::from(steps);
        let mut exact = [0.0f64; 3];
        for i in 0..steps {
            let w = (f64::from(WAVELENGTH_MIN_NM) + (f64::from(i) + 0.5) * step_nm) as f32;
            for (e, m) in exact.iter_mut().zip(cie_xyz(w)) {
                *e += f64::from(spectrum(w)) * f64::from(m) * step_nm;
            }
        }
        let exact = exact.map(|e| e / f64::from(CIE_Y_INTEGRAL_NM));
        let estimates = [
            expected_xyz::<1>(spectrum, 200_000),
            expected_xyz::<2>(spectrum, 200_000),
            expected_xyz::<4>(spectrum, 200_000),
            expected_xyz::<8>(spectrum, 200_000),
        ];
        for (estimate, count) in estimates.iter().zip([1, 2, 4, 8]) {
            for c in 0..3 {
                assert!(
                    (estimate[c] - exact[c]).abs() < 2e-3 * exact[c],
                    "{count} wavelengths: {estimate:?} against {exact:?}"
                );
            }
        }
    }

    #[test]
    fn more_wavelengths_per_sample_give_less_colour_noise() {
        // The variance of one sample's film Y for a saturated red under white light falls as the sample
        // carries more (stratified) wavelengths.
        fn variance<const N: usize>() -> f64 {
            let n = 20_000;
            let (mut sum, mut squares) = (0.0f64, 0.0f64);
            for i in 0..n {
                let wavelengths =
                    HeroSpectrum::<N>::sample_wavelengths((i as f32 * 0.618_034).fract());
                let value = HeroSpectrum::<N>::from_rgb(Rgb::new(0.8, 0.05, 0.05), &wavelengths)
                    * HeroSpectrum::<N>::from_rgb_illuminant(Rgb::WHITE, &wavelengths);
                let y = f64::from(value.to_xyz(&wavelengths)[1]);
                sum += y;
                squares += y * y;
            }
            let mean = sum / f64::from(n);
            squares / f64::from(n) - mean * mean
        }
        let variances = [
            variance::<1>(),
            variance::<2>(),
            variance::<4>(),
            variance::<8>(),
        ];
        eprintln!("variance of Y per sample, 1/2/4/8 wavelengths: {variances:?}");
        for pair in variances.windows(2) {
            assert!(pair[0] > 1.9 * pair[1], "{variances:?}");
        }
    }
}
