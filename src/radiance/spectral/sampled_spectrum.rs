//! The spectral radiance variant: values at a sample's four hero wavelengths. The integrators run on it
//! unchanged through [`Radiance`]; scene colours enter through Jakob–Hanika upsampling and the film gets
//! linear Rec.709 through CIE XYZ.

use std::ops::{Add, AddAssign, Mul, MulAssign};

use super::cie::{WAVELENGTH_MAX_NM, WAVELENGTH_MIN_NM, xyz_to_rec709};
use super::rgb_upsampling::RgbSpectrum;
use super::scene_spectrum::{MeasuredSpectrum, Spectrum};
use super::wavelengths::{SampledWavelengths, WAVELENGTH_SAMPLES};
use crate::radiance::{Radiance, Rgb};

/// A spectral quantity (radiance, throughput, reflectance) at the [`SampledWavelengths`] of its sample.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SampledSpectrum {
    /// Value at each wavelength, in the order of the sample's wavelengths.
    pub values: [f32; WAVELENGTH_SAMPLES],
}

impl SampledSpectrum {
    /// A spectrum from its values.
    #[inline]
    #[must_use]
    pub const fn new(values: [f32; WAVELENGTH_SAMPLES]) -> Self {
        Self { values }
    }

    /// The values of `spectrum(λ)` at the sample's wavelengths.
    #[inline]
    #[must_use]
    pub fn from_fn(wavelengths: &SampledWavelengths, spectrum: impl Fn(f32) -> f32) -> Self {
        Self::new(wavelengths.wavelength_nm().map(spectrum))
    }

    /// Component-wise map.
    #[inline]
    #[must_use]
    pub fn map(self, f: impl Fn(f32) -> f32) -> Self {
        Self::new(self.values.map(f))
    }

    /// The sample's estimate of CIE XYZ, normalised so that a spectrum of constant 1 has Y = 1: the Monte
    /// Carlo estimate `(1/N) Σᵢ L(λᵢ) x̄ȳz̄(λᵢ) / p(λᵢ)`, divided by `∫ȳ` (pbrt-v4's `SampledSpectrum::ToXYZ`
    /// is the same estimator). Terminated wavelengths (density 0) contribute nothing.
    #[inline]
    #[must_use]
    pub fn to_xyz(self, wavelengths: &SampledWavelengths) -> [f32; 3] {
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

impl Add for SampledSpectrum {
    type Output = Self;
    #[inline]
    fn add(self, o: Self) -> Self {
        Self::new(std::array::from_fn(|i| self.values[i] + o.values[i]))
    }
}

impl AddAssign for SampledSpectrum {
    #[inline]
    fn add_assign(&mut self, o: Self) {
        *self = *self + o;
    }
}

impl Mul for SampledSpectrum {
    type Output = Self;
    #[inline]
    fn mul(self, o: Self) -> Self {
        Self::new(std::array::from_fn(|i| self.values[i] * o.values[i]))
    }
}

impl MulAssign for SampledSpectrum {
    #[inline]
    fn mul_assign(&mut self, o: Self) {
        *self = *self * o;
    }
}

impl Mul<f32> for SampledSpectrum {
    type Output = Self;
    #[inline]
    fn mul(self, s: f32) -> Self {
        self.map(|v| v * s)
    }
}

impl Radiance for SampledSpectrum {
    type Wavelengths = SampledWavelengths;
    const SAMPLES_WAVELENGTHS: bool = true;
    const WAVELENGTH_COUNT: usize = WAVELENGTH_SAMPLES;

    #[inline]
    fn sample_wavelengths(u: f32) -> SampledWavelengths {
        SampledWavelengths::sample_visible(u)
    }

    #[inline]
    fn from_rgb(rgb: Rgb, wavelengths: &SampledWavelengths) -> Self {
        // Greys are flat spectra: no table lookup on the common path.
        if rgb.r == rgb.g && rgb.g == rgb.b {
            return Self::splat(rgb.r.max(0.0));
        }
        let spectrum = RgbSpectrum::new(rgb);
        Self::new(
            wavelengths
                .normalised()
                .map(|t| spectrum.evaluate_normalised(t)),
        )
    }

    #[inline]
    fn from_rgb_illuminant(rgb: Rgb, wavelengths: &SampledWavelengths) -> Self {
        // The colour's spectrum times D65 of luminance 1, so (1, 1, 1) light is D65 and films as
        // (1, 1, 1) (pbrt-v4's RGBIlluminantSpectrum makes the same choice for sRGB).
        let white = Self::new(wavelengths.white_light());
        if rgb.r == rgb.g && rgb.g == rgb.b {
            return white * rgb.r.max(0.0);
        }
        let spectrum = RgbSpectrum::new(rgb);
        white
            * Self::new(
                wavelengths
                    .normalised()
                    .map(|t| spectrum.evaluate_normalised(t)),
            )
    }

    #[inline]
    fn from_emission<'a>(
        rgb: Rgb,
        measured: impl FnOnce() -> Option<&'a MeasuredSpectrum>,
        wavelengths: &SampledWavelengths,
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
        wavelengths: &SampledWavelengths,
    ) -> Self {
        let values = |s: &Spectrum| match s {
            Spectrum::Rgb(rgb) => Self::from_rgb(*rgb, wavelengths).values,
            Spectrum::Measured(m) => wavelengths.wavelength_nm().map(|w| m.curve.evaluate(w)),
        };
        let (a, b) = (values(a), values(b));
        Self::new(std::array::from_fn(|i| f(a[i], b[i])))
    }

    #[inline]
    fn from_measured(measured: &MeasuredSpectrum, wavelengths: &SampledWavelengths) -> Self {
        Self::from_fn(wavelengths, |w| measured.curve.evaluate(w))
    }

    #[inline]
    fn map_components(self, f: impl Fn(f32) -> f32) -> Self {
        self.map(f)
    }

    #[inline]
    fn to_rgb(self, wavelengths: &SampledWavelengths) -> Rgb {
        xyz_to_rec709(self.to_xyz(wavelengths))
    }

    #[inline]
    fn wavelength_nm(wavelengths: &SampledWavelengths, index: usize) -> Option<f32> {
        wavelengths.wavelength_nm().get(index).copied()
    }

    fn add_to_spectral_bins(self, wavelengths: &SampledWavelengths, bins: &mut [f64]) {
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
            bins[bin] += f64::from(value) / (WAVELENGTH_SAMPLES as f64 * f64::from(pdf) * width_nm);
        }
    }

    #[inline]
    fn single_wavelength(index: usize, value: f32) -> Self {
        let mut values = [0.0; WAVELENGTH_SAMPLES];
        if let Some(v) = values.get_mut(index) {
            *v = value;
        }
        Self::new(values)
    }

    #[inline]
    fn splat(value: f32) -> Self {
        Self::new([value; WAVELENGTH_SAMPLES])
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
}
