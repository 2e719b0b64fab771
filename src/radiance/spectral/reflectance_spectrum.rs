//! Non-emissive spectra given as tables — reflectances and absorption coefficients — with the colour that
//! stands for them in RGB mode: the curve seen under D65, CIE 1931 XYZ of `s(λ)·D65(λ)` over `∫D65·ȳ`
//! (trapezoidal rule on the matching functions' 1 nm grid, 360–830 nm), converted to linear Rec.709. A
//! constant `s` is the grey `(s, s, s)` (the Rec.709 white is D65's chromaticity), which is what Mitsuba 3's
//! RGB variants make of a reflectance spectrum too (`spectra` of [`crate::scene::mitsuba`], D65-weighted).
//! Spectral mode evaluates the table itself at each wavelength.

use super::cie::{WAVELENGTH_MAX_NM, WAVELENGTH_MIN_NM, cie_xyz, d65, xyz_to_rec709};
use super::scene_spectrum::{MeasuredSpectrum, SpectralCurve};
use super::tabulated::TabulatedSpectrum;
use crate::radiance::Rgb;

/// The linear Rec.709 colour of `curve` as a reflectance under D65 (not clamped).
#[must_use]
pub fn colour_under_d65(curve: impl Fn(f32) -> f32) -> Rgb {
    let first = WAVELENGTH_MIN_NM as u32;
    let last = WAVELENGTH_MAX_NM as u32;
    let mut xyz = [0.0f64; 3];
    let mut white_y = 0.0f64;
    for nm in first..=last {
        let weight = if nm == first || nm == last { 0.5 } else { 1.0 };
        let wavelength = nm as f32;
        let light = f64::from(d65(wavelength)) * weight;
        let matching = cie_xyz(wavelength);
        let value = f64::from(curve(wavelength));
        for (sum, m) in xyz.iter_mut().zip(matching) {
            *sum += light * value * f64::from(m);
        }
        white_y += light * f64::from(matching[1]);
    }
    xyz_to_rec709(xyz.map(|c| (c / white_y) as f32))
}

/// A tabulated reflectance (values in [0, 1]) with its colour under D65, clamped to [0, 1] as a
/// reflectance's colour must be.
#[must_use]
pub fn measured_reflectance(table: TabulatedSpectrum) -> MeasuredSpectrum {
    let rgb = colour_under_d65(|nm| table.evaluate(nm)).map(|c| c.clamp(0.0, 1.0));
    MeasuredSpectrum {
        rgb,
        curve: SpectralCurve::Tabulated(table),
    }
}

/// A tabulated non-negative coefficient (an absorption coefficient per unit length) with its colour under
/// D65, clamped at 0: the RGB coefficient RGB mode uses.
#[must_use]
pub fn measured_coefficient(table: TabulatedSpectrum) -> MeasuredSpectrum {
    let rgb = colour_under_d65(|nm| table.evaluate(nm)).map(|c| c.max(0.0));
    MeasuredSpectrum {
        rgb,
        curve: SpectralCurve::Tabulated(table),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_flat_table_is_its_grey_and_a_long_pass_table_is_warm() {
        let flat = TabulatedSpectrum::new(&[360.0, 830.0], &[0.5, 0.5]).expect("valid");
        let grey = measured_reflectance(flat).rgb;
        for c in grey.to_array() {
            assert!((c - 0.5).abs() < 2e-3, "{grey:?}");
        }
        let long_pass =
            TabulatedSpectrum::new(&[360.0, 549.0, 551.0, 830.0], &[0.0, 0.0, 1.0, 1.0])
                .expect("valid");
        let warm = measured_reflectance(long_pass).rgb;
        assert!(warm.r > 0.9 && warm.g > 0.2 && warm.b < 0.05, "{warm:?}");
        assert!(warm.r > warm.g && warm.g > warm.b, "{warm:?}");
        let sigma = TabulatedSpectrum::new(&[360.0, 830.0], &[2.0, 2.0]).expect("valid");
        let coefficient = measured_coefficient(sigma).rgb;
        for c in coefficient.to_array() {
            assert!((c - 2.0).abs() < 4e-3, "{coefficient:?}");
        }
    }
}
