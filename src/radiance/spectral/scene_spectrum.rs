//! Spectra as scene data, independent of any scene format: an RGB colour (the common case), or a measured
//! spectrum — tabulated or blackbody — that keeps the RGB colour the front-end computed for it (what
//! Mitsuba 3's RGB variants use: [`crate::scene::mitsuba`]'s `spectra` module makes it).
//!
//! Each radiance variant reads a [`Spectrum`] the cheap way for it (see [`crate::radiance::Radiance`]'s
//! `from_emission` and `from_spectrum_pair`): RGB mode takes the precomputed colour, so RGB renders are
//! the same as when front-ends turned every spectrum into RGB; spectral mode evaluates the curve at the
//! sample's four wavelengths.

use std::sync::Arc;

use super::blackbody::Blackbody;
use super::tabulated::TabulatedSpectrum;
use crate::radiance::Rgb;

/// A spectral curve a scene may hold, dispatched by `match`.
#[derive(Clone, Debug, PartialEq)]
pub enum SpectralCurve {
    /// Values at wavelengths, linear between them.
    Tabulated(TabulatedSpectrum),
    /// Planck's law in Mitsuba's units.
    Blackbody(Blackbody),
}

impl SpectralCurve {
    /// The value at `wavelength_nm`.
    #[inline]
    #[must_use]
    pub fn evaluate(&self, wavelength_nm: f32) -> f32 {
        match self {
            Self::Tabulated(t) => t.evaluate(wavelength_nm),
            Self::Blackbody(b) => b.evaluate(wavelength_nm),
        }
    }

    /// Short kind name for reports ("tabulated", "blackbody").
    #[must_use]
    pub fn kind_name(&self) -> &'static str {
        match self {
            Self::Tabulated(_) => "tabulated",
            Self::Blackbody(_) => "blackbody",
        }
    }
}

/// A measured spectrum with the linear Rec.709 colour that stands for it in RGB mode.
#[derive(Clone, Debug, PartialEq)]
pub struct MeasuredSpectrum {
    /// The colour RGB mode uses (the front-end's conversion of `curve`).
    pub rgb: Rgb,
    /// The curve spectral mode evaluates.
    pub curve: SpectralCurve,
}

impl MeasuredSpectrum {
    /// An upper bound of the spectrum in either mode: the larger of its RGB stand-in's largest channel
    /// and the curve's largest value (unbounded for a blackbody), for error bounds that must hold in RGB
    /// and spectral mode alike.
    #[must_use]
    pub fn largest_value(&self) -> f32 {
        let curve = match &self.curve {
            SpectralCurve::Tabulated(table) => {
                table.values().iter().copied().fold(0.0f32, f32::max)
            }
            SpectralCurve::Blackbody(_) => f32::INFINITY,
        };
        self.rgb.max_value().max(curve)
    }

    /// The factor `s` with which a light's returned value `value` is `s × rgb` (every light that can hold
    /// a measured spectrum returns its colour times a scalar: an attenuation, or 1, or 0 behind an area
    /// light), so that spectral mode can return `s × curve`: the ratio of the channel sums, 0 when the
    /// colour is black.
    #[inline]
    #[must_use]
    pub fn scale_of(&self, value: Rgb) -> f32 {
        let sum = self.rgb.r + self.rgb.g + self.rgb.b;
        if sum > 0.0 {
            (value.r + value.g + value.b) / sum
        } else {
            0.0
        }
    }
}

/// A scene spectrum: a colour, or a measured spectrum (shared: cloning is cheap).
#[derive(Clone, Debug, PartialEq)]
pub enum Spectrum {
    /// A linear Rec.709 colour; spectral mode upsamples it.
    Rgb(Rgb),
    /// Measured data, evaluated per wavelength in spectral mode.
    Measured(Arc<MeasuredSpectrum>),
}

impl Spectrum {
    /// A measured spectrum with its RGB colour.
    #[must_use]
    pub fn measured(rgb: Rgb, curve: SpectralCurve) -> Self {
        Self::Measured(Arc::new(MeasuredSpectrum { rgb, curve }))
    }

    /// The colour RGB mode uses.
    #[inline]
    #[must_use]
    pub fn rgb(&self) -> Rgb {
        match self {
            Self::Rgb(rgb) => *rgb,
            Self::Measured(m) => m.rgb,
        }
    }

    /// The measured data, if any.
    #[inline]
    #[must_use]
    pub fn as_measured(&self) -> Option<&MeasuredSpectrum> {
        match self {
            Self::Rgb(_) => None,
            Self::Measured(m) => Some(m),
        }
    }
}

impl From<Rgb> for Spectrum {
    fn from(rgb: Rgb) -> Self {
        Self::Rgb(rgb)
    }
}

impl Default for Spectrum {
    fn default() -> Self {
        Self::Rgb(Rgb::BLACK)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rgb_mode_sees_the_precomputed_colour_and_scale_recovers_the_factor() {
        let curve = SpectralCurve::Blackbody(Blackbody::new(3000.0));
        let s = Spectrum::measured(Rgb::new(4.0, 2.0, 1.0), curve.clone());
        assert_eq!(s.rgb(), Rgb::new(4.0, 2.0, 1.0));
        let m = s.as_measured().expect("measured");
        assert_eq!(m.curve, curve);
        assert!((m.scale_of(Rgb::new(4.0, 2.0, 1.0) * 0.25) - 0.25).abs() < 1e-7);
        assert_eq!(m.scale_of(Rgb::BLACK), 0.0);
        assert_eq!(Spectrum::from(Rgb::WHITE).as_measured(), None);
    }

    #[test]
    fn emission_is_the_colour_in_rgb_and_the_scaled_curve_in_spectral_mode() {
        use crate::radiance::{Radiance, SampledSpectrum};
        let blackbody = Blackbody::new(2700.0);
        let m = MeasuredSpectrum {
            rgb: Rgb::new(300.0, 150.0, 40.0),
            curve: SpectralCurve::Blackbody(blackbody),
        };
        let value = m.rgb * 0.5;
        assert_eq!(Rgb::from_emission(value, || Some(&m), &()), value);
        let wavelengths = SampledSpectrum::sample_wavelengths(0.61);
        let spectral = SampledSpectrum::from_emission(value, || Some(&m), &wavelengths);
        for (v, w) in spectral.values.iter().zip(wavelengths.wavelength_nm()) {
            let expected = 0.5 * blackbody.evaluate(w);
            assert!(
                (v - expected).abs() <= 1e-5 * expected,
                "{w} nm: {v} vs {expected}"
            );
        }
        // Without a measured spectrum, the colour is an RGB illuminant.
        assert_eq!(
            SampledSpectrum::from_emission(Rgb::WHITE, || None, &wavelengths),
            SampledSpectrum::from_rgb_illuminant(Rgb::WHITE, &wavelengths)
        );
        // A tabulated spectrum evaluates per wavelength too.
        let table = TabulatedSpectrum::new(&[400.0, 700.0], &[1.0, 4.0]).expect("valid");
        let t = MeasuredSpectrum {
            rgb: Rgb::new(2.0, 2.0, 2.0),
            curve: SpectralCurve::Tabulated(table),
        };
        let spectral = SampledSpectrum::from_emission(t.rgb, || Some(&t), &wavelengths);
        for (v, w) in spectral.values.iter().zip(wavelengths.wavelength_nm()) {
            let expected = t.curve.evaluate(w);
            assert!((v - expected).abs() < 1e-5, "{w} nm: {v} vs {expected}");
        }
    }
}
