//! Radiance types. The integrators are generic over [`Radiance`] and monomorphized once per variant:
//! [`Rgb`], and [`HeroSpectrum<N>`] (spectral transport at `N` hero wavelengths, [`spectral`]; the default
//! [`SampledSpectrum`] has four), which reuses every integrator unchanged.

pub mod color_space;
pub mod rgb;
pub mod spectral;

use std::fmt::Debug;
use std::ops::{Add, AddAssign, Mul, MulAssign};

pub use rgb::Rgb;
pub use spectral::{
    HeroSpectrum, HeroWavelengths, MeasuredSpectrum, SampledSpectrum, SampledWavelengths, Spectrum,
    WavelengthCount,
};

/// A quantity carried along rays: radiance, throughput or reflectance, in one colour representation.
pub trait Radiance:
    Copy
    + Send
    + Sync
    + Debug
    + Default
    + PartialEq
    + Add<Output = Self>
    + AddAssign
    + Mul<Output = Self>
    + MulAssign
    + Mul<f32, Output = Self>
{
    /// The wavelengths a sample carries; `()` for RGB.
    type Wavelengths: Copy + Send + Sync + Debug;

    /// Whether [`Radiance::sample_wavelengths`] uses its random number (the render loop skips drawing one
    /// for variants that do not).
    const SAMPLES_WAVELENGTHS: bool;

    /// How many wavelengths a value carries that can follow paths of their own (dispersion): 0 for RGB,
    /// which cannot disperse, `N` for [`HeroSpectrum<N>`] (4 for [`SampledSpectrum`]).
    const WAVELENGTH_COUNT: usize;

    /// Wavelengths for one camera sample, from a uniform number.
    fn sample_wavelengths(u: f32) -> Self::Wavelengths;

    /// The value of scene colour `rgb` (linear Rec.709) at the sample's wavelengths, as a reflectance,
    /// transmittance or other factor: white (1, 1, 1) is 1 at every wavelength.
    fn from_rgb(rgb: Rgb, wavelengths: &Self::Wavelengths) -> Self;

    /// The value of emitted colour `rgb` (radiance, light intensity, background) at the sample's
    /// wavelengths: white (1, 1, 1) is D65 light that the film records as (1, 1, 1).
    fn from_rgb_illuminant(rgb: Rgb, wavelengths: &Self::Wavelengths) -> Self;

    /// Emitted light whose colour is `rgb`, from an emitter that may hold a measured spectrum (returned by
    /// `measured`, which only variants that evaluate spectra call): RGB mode is `rgb` itself; spectral
    /// mode is the measured curve at the sample's wavelengths times [`MeasuredSpectrum::scale_of`]`(rgb)`,
    /// or [`Radiance::from_rgb_illuminant`] when there is none.
    fn from_emission<'a>(
        rgb: Rgb,
        measured: impl FnOnce() -> Option<&'a MeasuredSpectrum>,
        wavelengths: &Self::Wavelengths,
    ) -> Self;

    /// `f(a, b)` of two scene spectra (a conductor's `eta` and `k`): per channel of their colours in RGB
    /// mode, per wavelength in spectral mode, where a measured spectrum is its curve and an RGB one its
    /// upsampled spectrum ([`Radiance::from_rgb`]).
    fn from_spectrum_pair(
        a: &Spectrum,
        b: &Spectrum,
        f: impl Fn(f32, f32) -> f32,
        wavelengths: &Self::Wavelengths,
    ) -> Self;

    /// A reflectance, transmittance or other factor given by a measured spectrum: its RGB stand-in
    /// ([`MeasuredSpectrum::rgb`]) in RGB mode, the curve at the sample's wavelengths in spectral mode.
    fn from_measured(measured: &MeasuredSpectrum, wavelengths: &Self::Wavelengths) -> Self;

    /// A factor given as a scene spectrum: [`Radiance::from_rgb`] of a colour, [`Radiance::from_measured`]
    /// of a measured spectrum (so RGB mode always sees [`Spectrum::rgb`]).
    #[inline]
    fn from_spectrum(spectrum: &Spectrum, wavelengths: &Self::Wavelengths) -> Self {
        match spectrum {
            Spectrum::Rgb(rgb) => Self::from_rgb(*rgb, wavelengths),
            Spectrum::Measured(measured) => Self::from_measured(measured, wavelengths),
        }
    }

    /// `f` applied to every component (per channel in RGB, per wavelength in spectral mode), for factors
    /// that are not linear in a reflectance (plastic's internal scattering).
    fn map_components(self, f: impl Fn(f32) -> f32) -> Self;

    /// The sample's contribution to the film, in linear Rec.709.
    fn to_rgb(self, wavelengths: &Self::Wavelengths) -> Rgb;

    /// The `index`-th wavelength of the sample, nm (`index < WAVELENGTH_COUNT`; `None` for RGB).
    fn wavelength_nm(wavelengths: &Self::Wavelengths, index: usize) -> Option<f32>;

    /// `value` at the `index`-th wavelength and 0 at the others: the factor that makes a branch or path
    /// carry one wavelength alone after a dispersive refraction (`index < WAVELENGTH_COUNT`; RGB, which
    /// never disperses, returns `value` in every channel).
    fn single_wavelength(index: usize, value: f32) -> Self;

    /// Adds the sample's estimate of the mean spectral radiance in each of `bins.len()` equal bins over
    /// 360–830 nm: `Σᵢ L(λᵢ)·[λᵢ in bin k] / (N p(λᵢ) Δλ)` (unbiased for the bin average; nothing for RGB,
    /// which has no wavelengths).
    fn add_to_spectral_bins(self, _wavelengths: &Self::Wavelengths, _bins: &mut [f64]) {}

    /// The same value in every component.
    fn splat(value: f32) -> Self;

    /// Largest component: the weight compared against the contribution cutoff.
    fn max_component(self) -> f32;

    /// Whether every component is finite.
    fn is_finite(self) -> bool;

    /// Whether every component is exactly zero.
    fn is_black(self) -> bool;

    /// Component-wise `exp`, for Beer–Lambert attenuation.
    fn exp(self) -> Self;

    /// Component-wise power.
    fn powf(self, exponent: f32) -> Self;

    /// Negative components replaced by 0.
    fn clamp_non_negative(self) -> Self;
}
