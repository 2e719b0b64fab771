//! Spectra to linear Rec.709 RGB the way Mitsuba 3's RGB variants turn them into colours
//! (`Properties::get_texture_impl` in src/core/properties.cpp, `spectrum_list_to_srgb` in
//! src/core/spectrum.cpp):
//!
//! - a sampled spectrum (`λ:v` pairs) is integrated against the CIE 1931 matching functions at 1000
//!   evenly spaced wavelengths from 360 to 830 nm (zero outside the given range), times D65 for
//!   reflectances and other non-emissive values (so a constant 1 is white), times nothing for emitters;
//!   the sum is scaled by `(830 − 360)/1000 · MI_CIE_Y_NORMALIZATION` (1/106.75…: a unit spectrum has
//!   luminance 1) and converted with `xyz_to_srgb`. Bounded values (reflectances) are clamped to [0, 1],
//!   others to ≥ 0.
//! - a uniform spectrum is that value on every channel, except for emitters, where it becomes
//!   `v · xyz_to_srgb(1, 1, 1)` (equal energy is not white under D65: a slightly purple grey), so that the
//!   RGB variants match the spectral ones.
//! - a blackbody (`<spectrum type="blackbody">`, src/spectra/blackbody.cpp) is Planck's law in
//!   W·m⁻²·sr⁻¹·nm⁻¹ (`1e-9 · 2hc²/λ⁵ / (exp(hc/λkT) − 1)` with Mitsuba's constants) between
//!   `wavelength_min` and `wavelength_max` (default 360–830 nm). Mitsuba's RGB variants cannot evaluate it
//!   (`BlackBodySpectrum::eval` throws "Not implemented for non-spectral modes"); prism converts it like any
//!   emitter spectrum above, Planck's law evaluated exactly at the 1000 wavelengths: the colour a spectral
//!   Mitsuba render records for the emitter seen directly (its film integrates radiance against the same
//!   matching functions with the same normalisation; `super::tables::BLACKBODY_CHECKS` holds such renders).
//!   The result is in absolute units, e.g. a luminance of about 4.2·10⁴ for 6500 K (Planck's value at
//!   555 nm), so a scene modelled in metres gets physical radiance, as in Mitsuba.
//!
//! The matching functions, D65 and the XYZ → Rec.709 matrix are sampled from Mitsuba itself by
//! tools/make-mitsuba-tables ([`super::tables`]).

use glam::DVec3;

use super::tables::{CIE_D65, CIE_XYZ, XYZ_TO_SRGB};

const CIE_MIN: f64 = 360.0;
const CIE_MAX: f64 = 830.0;
const STEPS: usize = 1000;
/// `MI_CIE_Y_NORMALIZATION`.
const CIE_Y_NORMALIZATION: f64 = 1.0 / 106.750_259_399_414_06;

/// How Mitsuba uses a spectrum, which decides its RGB conversion.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Usage {
    /// A reflectance or transmittance in [0, 1] (`get_texture`): D65-weighted, clamped to [0, 1].
    Bounded,
    /// An unbounded non-emissive value such as eta or k (`get_unbounded_texture`): D65-weighted, clamped ≥ 0.
    Unbounded,
    /// Emitted radiance, intensity or irradiance (`get_emissive_texture`): not D65-weighted, clamped ≥ 0.
    Emitter,
}

fn interpolate(i0: usize, t: f64, table: impl Fn(usize) -> f64) -> f64 {
    table(i0) * (1.0 - t) + table(i0 + 1) * t
}

/// Mitsuba's linearly interpolated table lookup at `wavelength` (zero outside 360–830 nm).
fn table_at(wavelength: f64) -> Option<(usize, f64)> {
    if !(CIE_MIN..=CIE_MAX).contains(&wavelength) {
        return None;
    }
    let t = (wavelength - CIE_MIN) * ((CIE_XYZ.len() - 1) as f64 / (CIE_MAX - CIE_MIN));
    let i0 = (t as usize).min(CIE_XYZ.len() - 2);
    Some((i0, t - i0 as f64))
}

/// CIE 1931 x̄ȳz̄ at a wavelength (nm).
#[must_use]
pub fn cie1931_xyz(wavelength: f64) -> DVec3 {
    table_at(wavelength).map_or(DVec3::ZERO, |(i0, t)| {
        DVec3::new(
            interpolate(i0, t, |i| f64::from(CIE_XYZ[i][0])),
            interpolate(i0, t, |i| f64::from(CIE_XYZ[i][1])),
            interpolate(i0, t, |i| f64::from(CIE_XYZ[i][2])),
        )
    })
}

/// Mitsuba's normalised D65 at a wavelength (nm).
#[must_use]
pub fn cie_d65(wavelength: f64) -> f64 {
    table_at(wavelength).map_or(0.0, |(i0, t)| interpolate(i0, t, |i| f64::from(CIE_D65[i])))
}

/// Mitsuba's `xyz_to_srgb` (linear Rec.709, D65 white).
#[must_use]
pub fn xyz_to_srgb(xyz: DVec3) -> DVec3 {
    let row = |r: usize| {
        DVec3::new(
            f64::from(XYZ_TO_SRGB[r][0]),
            f64::from(XYZ_TO_SRGB[r][1]),
            f64::from(XYZ_TO_SRGB[r][2]),
        )
        .dot(xyz)
    };
    DVec3::new(row(0), row(1), row(2))
}

/// Integrates `value(λ)` (defined on `[lo, hi]`, zero elsewhere) the way `spectrum_list_to_srgb` does.
fn integrate(lo: f64, hi: f64, d65: bool, value: impl Fn(f64) -> f64) -> DVec3 {
    let mut xyz = DVec3::ZERO;
    for i in 0..STEPS {
        let w = CIE_MIN + (i as f64 / (STEPS - 1) as f64) * (CIE_MAX - CIE_MIN);
        if w < lo || w > hi {
            continue;
        }
        let weight = if d65 { cie_d65(w) } else { 1.0 };
        xyz += cie1931_xyz(w) * value(w) * weight;
    }
    xyz * ((CIE_MAX - CIE_MIN) * CIE_Y_NORMALIZATION / STEPS as f64)
}

fn clamp(rgb: DVec3, usage: Usage) -> DVec3 {
    match usage {
        Usage::Bounded => rgb.clamp(DVec3::ZERO, DVec3::ONE),
        Usage::Unbounded | Usage::Emitter => rgb.max(DVec3::ZERO),
    }
}

/// `spectrum_list_to_srgb(wavelengths, values, bounded, d65)`: linear interpolation between the samples,
/// zero outside them.
#[must_use]
pub fn sampled_to_rgb(wavelengths: &[f64], values: &[f64], usage: Usage) -> DVec3 {
    let (Some(&lo), Some(&hi)) = (wavelengths.first(), wavelengths.last()) else {
        return DVec3::ZERO;
    };
    let value = |w: f64| {
        // The interval [w_i, w_{i+1}] containing w (Mitsuba's find_interval).
        let i = wavelengths
            .partition_point(|&x| x <= w)
            .saturating_sub(1)
            .min(wavelengths.len().saturating_sub(2));
        let (w0, w1, v0, v1) = (wavelengths[i], wavelengths[i + 1], values[i], values[i + 1]);
        ((w - w1) * v0 + (w0 - w) * v1) / (w0 - w1)
    };
    let rgb = xyz_to_srgb(integrate(lo, hi, usage != Usage::Emitter, value));
    clamp(rgb, usage)
}

/// A uniform spectrum's RGB.
#[must_use]
pub fn uniform_to_rgb(value: f64, usage: Usage) -> DVec3 {
    match usage {
        Usage::Emitter => value * xyz_to_srgb(DVec3::ONE),
        Usage::Bounded | Usage::Unbounded => DVec3::splat(value),
    }
}

/// Planck's law as Mitsuba's `BlackBodySpectrum` evaluates it: W·m⁻²·sr⁻¹·nm⁻¹ at `wavelength` nm.
#[must_use]
pub fn planck(wavelength: f64, temperature: f64) -> f64 {
    const C: f64 = 2.997_924_58e8;
    const H: f64 = 6.626_070_04e-34;
    const K: f64 = 1.380_648_52e-23;
    let c0 = 2.0 * H * C * C;
    let c1 = H * C / K;
    let lambda = wavelength * 1e-9;
    1e-9 * c0 / (lambda.powi(5) * ((c1 / (lambda * temperature)).exp() - 1.0))
}

/// A blackbody emitter's RGB (see the module documentation).
#[must_use]
pub fn blackbody_to_rgb(temperature: f64, wavelength_min: f64, wavelength_max: f64) -> DVec3 {
    let xyz = integrate(wavelength_min, wavelength_max, false, |w| {
        planck(w, temperature)
    });
    clamp(xyz_to_srgb(xyz), Usage::Emitter)
}

#[cfg(test)]
mod tests {
    use super::super::tables::SPECTRUM_CHECKS;
    use super::*;

    #[test]
    fn sampled_spectra_match_mitsubas_own_conversion() {
        for (wavelengths, values, bounded, d65, expected) in SPECTRUM_CHECKS {
            let usage = match (bounded, d65) {
                (true, true) => Usage::Bounded,
                (false, false) => Usage::Emitter,
                _ => unreachable!("the tool writes these two combinations"),
            };
            let rgb = sampled_to_rgb(wavelengths, values, usage);
            for c in 0..3 {
                let e = f64::from(expected[c]);
                assert!(
                    (rgb[c] - e).abs() <= 2e-5 * e.abs().max(1.0),
                    "{wavelengths:?} {values:?} {usage:?}: {rgb} vs {expected:?}"
                );
            }
        }
    }

    #[test]
    fn a_unit_reflectance_is_white_and_a_unit_emitter_is_purple_grey() {
        let white = sampled_to_rgb(&[360.0, 830.0], &[1.0, 1.0], Usage::Unbounded);
        assert!((white - DVec3::ONE).abs().max_element() < 2e-3, "{white}");
        let emitter = uniform_to_rgb(2.0, Usage::Emitter);
        assert!(emitter.x > 2.0 && emitter.z < 2.0, "{emitter}");
        assert_eq!(uniform_to_rgb(0.3, Usage::Bounded), DVec3::splat(0.3));
    }

    #[test]
    fn blackbodies_match_mitsubas_spectral_renders() {
        for (temperature, rendered) in super::super::tables::BLACKBODY_CHECKS {
            let rgb = blackbody_to_rgb(*temperature, 360.0, 830.0);
            for c in 0..3 {
                let r = f64::from(rendered[c]);
                // The renders are Monte Carlo estimates over wavelengths (±0.5 %).
                assert!(
                    (rgb[c] - r).abs() <= 0.01 * r.abs().max(1e-3 * rgb.max_element()),
                    "{temperature} K: {rgb} vs {rendered:?}"
                );
            }
        }
    }

    #[test]
    fn blackbodies_get_redder_as_they_cool_and_keep_absolute_units() {
        let hot = blackbody_to_rgb(6500.0, 360.0, 830.0);
        let warm = blackbody_to_rgb(2700.0, 360.0, 830.0);
        assert!(hot.x / hot.z < 1.3 && hot.x / hot.z > 0.8, "{hot}");
        assert!(warm.x / warm.z > 3.0, "{warm}");
        // Planck at 555 nm, 6500 K is 4.25e4 W/(m² sr nm); ȳ-weighted, the luminance is close to it.
        let luminance = 0.2126 * hot.x + 0.7152 * hot.y + 0.0722 * hot.z;
        assert!((luminance - 4.2e4).abs() < 2e3, "{luminance}");
        assert!((planck(500.0, 5000.0) - 1.2105e4).abs() / 1.2105e4 < 1e-2);
    }
}
