//! Light spectra given by their shape alone (a blackbody temperature, a CIE illuminant, a table) and
//! scaled to unit luminance, so that a scene's `intensity` means the same for every spectrum: a light
//! with spectrum `S` and intensity `I` is as bright (CIE Y) as the white light `(1, 1, 1) × I`. pbrt-v4
//! normalises light spectra to their photometric value the same way (`SpectrumToPhotometric`).
//!
//! The result is a [`MeasuredSpectrum`]: the normalised curve, tabulated at every nanometre over 360–830
//! nm, and its colour in linear Rec.709 (CIE 1931 XYZ of the curve, trapezoidal rule on the same 1 nm
//! grid as the matching functions), which RGB renders use.

use super::blackbody::Blackbody;
use super::cie::{
    CIE_Y_INTEGRAL_NM, WAVELENGTH_MAX_NM, WAVELENGTH_MIN_NM, cie_xyz, d65, illuminant_a,
    xyz_to_rec709,
};
use super::scene_spectrum::{MeasuredSpectrum, SpectralCurve};
use super::tabulated::TabulatedSpectrum;

/// A named CIE standard illuminant.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StandardIlluminant {
    /// D65, average daylight (the white point of Rec.709).
    D65,
    /// A, a 2856 K tungsten lamp.
    A,
}

impl StandardIlluminant {
    /// The illuminant named `name` (`"D65"`, `"A"`; case-insensitive).
    #[must_use]
    pub fn from_name(name: &str) -> Option<Self> {
        match name.to_ascii_uppercase().as_str() {
            "D65" => Some(Self::D65),
            "A" => Some(Self::A),
            _ => None,
        }
    }

    /// Its relative spectral power at `wavelength_nm` (100 at 560 nm).
    #[must_use]
    pub fn evaluate(self, wavelength_nm: f32) -> f32 {
        match self {
            Self::D65 => d65(wavelength_nm),
            Self::A => illuminant_a(wavelength_nm),
        }
    }
}

/// The light spectrum of shape `shape` (any positive scale) at unit luminance, with its Rec.709 colour;
/// `None` when the shape has no luminance (zero over the visible range) or is not finite.
#[must_use]
pub fn unit_luminance(shape: impl Fn(f32) -> f32) -> Option<MeasuredSpectrum> {
    let first = WAVELENGTH_MIN_NM as u32;
    let last = WAVELENGTH_MAX_NM as u32;
    let wavelengths: Vec<f32> = (first..=last).map(|nm| nm as f32).collect();
    let values: Vec<f64> = wavelengths.iter().map(|&nm| f64::from(shape(nm))).collect();
    if values.iter().any(|v| !v.is_finite() || *v < 0.0) {
        return None;
    }
    let mut xyz = [0.0f64; 3];
    for (i, (&nm, &value)) in wavelengths.iter().zip(&values).enumerate() {
        // Trapezoidal weights on the 1 nm grid.
        let weight = if i == 0 || i + 1 == wavelengths.len() {
            0.5
        } else {
            1.0
        };
        for (sum, matching) in xyz.iter_mut().zip(cie_xyz(nm)) {
            *sum += weight * value * f64::from(matching);
        }
    }
    let luminance = xyz[1] / f64::from(CIE_Y_INTEGRAL_NM);
    if !(luminance > 0.0) {
        return None;
    }
    let scale = 1.0 / luminance;
    let xyz = xyz.map(|c| (c * scale / f64::from(CIE_Y_INTEGRAL_NM)) as f32);
    let normalised: Vec<f32> = values.iter().map(|v| (v * scale) as f32).collect();
    let table = TabulatedSpectrum::new(&wavelengths, &normalised).ok()?;
    Some(MeasuredSpectrum {
        rgb: xyz_to_rec709(xyz),
        curve: SpectralCurve::Tabulated(table),
    })
}

/// A blackbody at `temperature_k` kelvin, at unit luminance.
#[must_use]
pub fn blackbody_light(temperature_k: f32) -> Option<MeasuredSpectrum> {
    let blackbody = Blackbody::new(temperature_k);
    unit_luminance(|nm| blackbody.evaluate(nm))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn d65_at_unit_luminance_is_rgb_white() {
        let d65 = unit_luminance(|nm| StandardIlluminant::D65.evaluate(nm)).expect("d65");
        for c in d65.rgb.to_array() {
            assert!((c - 1.0).abs() < 2e-3, "{:?}", d65.rgb);
        }
    }

    #[test]
    fn illuminant_a_and_a_warm_blackbody_are_warm_and_the_same_brightness() {
        let a = unit_luminance(|nm| StandardIlluminant::A.evaluate(nm)).expect("A");
        let warm = blackbody_light(2700.0).expect("2700 K");
        for light in [&a, &warm] {
            assert!(
                light.rgb.r > light.rgb.g && light.rgb.g > light.rgb.b,
                "{:?}",
                light.rgb
            );
            // Rec.709 luminance of the colour is 1.
            let y = 0.2126 * light.rgb.r + 0.7152 * light.rgb.g + 0.0722 * light.rgb.b;
            assert!((y - 1.0).abs() < 3e-3, "{y}");
        }
        // Illuminant A is a 2856 K Planckian radiator: its colour is that blackbody's.
        let planck = blackbody_light(2856.0).expect("2856 K");
        for (x, y) in a.rgb.to_array().into_iter().zip(planck.rgb.to_array()) {
            assert!((x - y).abs() < 5e-3, "{:?} vs {:?}", a.rgb, planck.rgb);
        }
        assert!(unit_luminance(|_| 0.0).is_none());
        assert_eq!(
            StandardIlluminant::from_name("d65"),
            Some(StandardIlluminant::D65)
        );
    }
}
