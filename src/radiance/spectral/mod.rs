//! Spectral transport: the [`HeroSpectrum`] radiance variants, which carry values at `N` hero wavelengths
//! per camera sample ([`SampledSpectrum`]: four, the default; [`WavelengthCount`]: the counts a render can
//! choose), and the spectral data they need.
//!
//! - [`wavelengths`]: the hero wavelengths and their importance sampling over the visible range.
//! - [`sampled_spectrum`]: the variants themselves ([`crate::radiance::Radiance`]), their film conversion
//!   through CIE XYZ.
//! - [`rgb_upsampling`]: scene colours as smooth spectra (Jakob & Hanika 2019); illuminants are that
//!   spectrum times D65.
//! - [`blackbody`]: Planck's law as Mitsuba 3 evaluates it.
//! - [`tabulated`]: piecewise-linear measured spectra (Mitsuba's `irregular`/`regular`).
//! - [`reflectance_spectrum`]: tabulated reflectances and absorption coefficients with their RGB
//!   stand-in (the colour under D65).
//! - [`scene_spectrum`]: [`Spectrum`], a scene value that is an RGB colour or a measured curve with its
//!   RGB stand-in.
//! - [`cie`]: colour-matching functions, standard illuminants D65 and A, XYZ → Rec.709; their data in
//!   the generated `cie_tables` (tools/make-spectral-tables).

pub mod blackbody;
pub mod cie;
mod cie_tables;
pub mod light_spectrum;
pub mod reflectance_spectrum;
pub mod rgb_upsampling;
pub mod sampled_spectrum;
pub mod scene_spectrum;
pub mod tabulated;
pub mod wavelengths;

pub use sampled_spectrum::{HeroSpectrum, SampledSpectrum};
pub use scene_spectrum::{MeasuredSpectrum, SpectralCurve, Spectrum};
pub use tabulated::TabulatedSpectrum;
pub use wavelengths::{HeroWavelengths, SampledWavelengths, WAVELENGTH_SAMPLES, WavelengthCount};
