//! The CIE data spectral transport integrates against: the CIE 1931 2° colour-matching functions, the
//! standard illuminants D65 and A, and the XYZ → linear Rec.709 matrix, all from the generated
//! `super::cie_tables` (tools/make-spectral-tables records their sources). Each function interpolates
//! linearly between the 1 nm samples and is zero outside 360–830 nm.

use glam::Vec4;

use super::cie_tables::{
    CIE_A, CIE_D65, CIE_XYZ, CIE_Y_INTEGRAL, D65_Y_INTEGRAL, TABLE_WAVELENGTH_MAX_NM,
    TABLE_WAVELENGTH_MIN_NM, XYZ_TO_REC709,
};
use crate::radiance::Rgb;

/// Shortest wavelength spectral transport samples, nm.
pub const WAVELENGTH_MIN_NM: f32 = TABLE_WAVELENGTH_MIN_NM;
/// Longest wavelength spectral transport samples, nm.
pub const WAVELENGTH_MAX_NM: f32 = TABLE_WAVELENGTH_MAX_NM;

/// `∫ȳ(λ) dλ` over 360–830 nm: the film divides by it, so that a spectrum of constant 1 has luminance 1.
pub const CIE_Y_INTEGRAL_NM: f32 = CIE_Y_INTEGRAL;

/// The table interval holding `wavelength_nm` and the position inside it, or `None` outside the tables.
#[inline]
fn table_position(wavelength_nm: f32) -> Option<(usize, f32)> {
    if !(WAVELENGTH_MIN_NM..=WAVELENGTH_MAX_NM).contains(&wavelength_nm) {
        return None;
    }
    let offset = wavelength_nm - WAVELENGTH_MIN_NM;
    // `offset` is in [0, 470] here: through `i32` the conversion is one instruction and a clamp, where
    // `as usize` (no unsigned conversion on x86-64) costs about ten.
    let index = (offset as i32 as usize).min(CIE_XYZ.len() - 2);
    Some((index, offset - index as f32))
}

/// CIE 1931 2° `x̄, ȳ, z̄` at `wavelength_nm`.
#[inline]
#[must_use]
pub fn cie_xyz(wavelength_nm: f32) -> [f32; 3] {
    table_position(wavelength_nm).map_or([0.0; 3], |(i, t)| {
        let (a, b) = (CIE_XYZ[i], CIE_XYZ[i + 1]);
        [
            a[0] + (b[0] - a[0]) * t,
            a[1] + (b[1] - a[1]) * t,
            a[2] + (b[2] - a[2]) * t,
        ]
    })
}

/// `x̄, ȳ, z̄` and D65 side by side at each 1 nm sample (built at compile time from the generated
/// tables), so that a sampled wavelength needs one table lookup for both.
const CIE_XYZ_D65: [[f32; 4]; CIE_XYZ.len()] = {
    let mut table = [[0.0; 4]; CIE_XYZ.len()];
    let mut i = 0;
    while i < table.len() {
        table[i] = [CIE_XYZ[i][0], CIE_XYZ[i][1], CIE_XYZ[i][2], CIE_D65[i]];
        i += 1;
    }
    table
};

/// [`cie_xyz`] and [`d65_normalised`] at one wavelength (the same values), from one table lookup: what
/// each camera sample of a spectral render needs at each of its wavelengths.
#[inline]
#[must_use]
pub fn cie_xyz_and_white(wavelength_nm: f32) -> ([f32; 3], f32) {
    table_position(wavelength_nm).map_or(([0.0; 3], 0.0), |(i, t)| {
        // Four lanes side by side (one vector operation each), the same operations as `interpolate`'s.
        let (a, b) = (Vec4::from(CIE_XYZ_D65[i]), Vec4::from(CIE_XYZ_D65[i + 1]));
        let value = (a + (b - a) * t).to_array();
        (
            [value[0], value[1], value[2]],
            value[3] * (CIE_Y_INTEGRAL / D65_Y_INTEGRAL),
        )
    })
}

fn interpolate(table: &[f32], wavelength_nm: f32) -> f32 {
    table_position(wavelength_nm).map_or(0.0, |(i, t)| table[i] + (table[i + 1] - table[i]) * t)
}

/// CIE standard illuminant D65 at `wavelength_nm`, 100 at 560 nm.
#[inline]
#[must_use]
pub fn d65(wavelength_nm: f32) -> f32 {
    interpolate(&CIE_D65, wavelength_nm)
}

/// D65 scaled to luminance 1 (`∫ D65 ȳ = ∫ ȳ`): the spectrum of white light (1, 1, 1).
#[inline]
#[must_use]
pub fn d65_normalised(wavelength_nm: f32) -> f32 {
    d65(wavelength_nm) * (CIE_Y_INTEGRAL / D65_Y_INTEGRAL)
}

/// CIE standard illuminant A (a 2856 K tungsten lamp) at `wavelength_nm`, 100 at 560 nm.
#[inline]
#[must_use]
pub fn illuminant_a(wavelength_nm: f32) -> f32 {
    interpolate(&CIE_A, wavelength_nm)
}

/// CIE XYZ → linear Rec.709. White is the chromaticity of the tabulated D65, so that D65 light of
/// luminance 1 maps to exactly (1, 1, 1) (see tools/make-spectral-tables).
#[inline]
#[must_use]
pub fn xyz_to_rec709(xyz: [f32; 3]) -> Rgb {
    let row = |r: [f32; 3]| r[0] * xyz[0] + r[1] * xyz[1] + r[2] * xyz[2];
    Rgb::new(
        row(XYZ_TO_REC709[0]),
        row(XYZ_TO_REC709[1]),
        row(XYZ_TO_REC709[2]),
    )
}

/// CIE 1976 L*a*b* of the chromaticity of `xyz` (scaled to Y = 1) relative to the white `white_xyz`
/// (also Y = 1): colour differences at equal luminance, the ΔE*ab the spectral checks (a blackbody on the
/// Planckian locus) measure.
#[must_use]
pub fn lab_of_chromaticity(xyz: [f64; 3], white_xyz: [f64; 3]) -> [f64; 3] {
    let f = |t: f64| {
        let d: f64 = 6.0 / 29.0;
        if t > d.powi(3) {
            t.cbrt()
        } else {
            t / (3.0 * d * d) + 4.0 / 29.0
        }
    };
    let n = [xyz[0] / xyz[1], 1.0, xyz[2] / xyz[1]];
    let (fx, fy, fz) = (
        f(n[0] / white_xyz[0]),
        f(n[1] / white_xyz[1]),
        f(n[2] / white_xyz[2]),
    );
    [116.0 * fy - 16.0, 500.0 * (fx - fy), 200.0 * (fy - fz)]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_combined_lookup_gives_the_matching_functions_and_white_light_exactly() {
        // Every 1/8 nm over the range and beyond both ends, the nodes and the last interval included.
        for step in -80..=4 * 8 * 130 {
            let wavelength_nm = 350.0 + step as f32 / 8.0;
            let (matching, white) = cie_xyz_and_white(wavelength_nm);
            assert_eq!(matching, cie_xyz(wavelength_nm), "{wavelength_nm} nm");
            assert_eq!(
                white.to_bits(),
                d65_normalised(wavelength_nm).to_bits(),
                "{wavelength_nm} nm"
            );
        }
        assert_eq!(cie_xyz_and_white(f32::NAN), ([0.0; 3], 0.0));
    }

    /// `∫ f(λ) dλ` over 360–830 nm by the trapezoidal rule at 0.25 nm, in f64.
    fn integrate(f: impl Fn(f32) -> f64) -> f64 {
        let steps = 4 * 470;
        (0..=steps)
            .map(|i| {
                let w = if i == 0 || i == steps { 0.5 } else { 1.0 };
                w * f(WAVELENGTH_MIN_NM + i as f32 * 0.25)
            })
            .sum::<f64>()
            * 0.25
    }

    #[test]
    fn the_matching_functions_peak_where_the_cie_says() {
        // ȳ is 1 at 555 nm; x̄ peaks near 600 nm at about 1.06, z̄ near 445 nm at about 1.78.
        assert!((cie_xyz(555.0)[1] - 1.0).abs() < 1e-4);
        assert!((cie_xyz(600.0)[0] - 1.0622).abs() < 2e-3);
        assert!((cie_xyz(445.0)[2] - 1.7826).abs() < 5e-3);
        assert_eq!(cie_xyz(359.0), [0.0; 3]);
        assert_eq!(cie_xyz(831.0), [0.0; 3]);
    }

    #[test]
    fn the_y_integral_matches_the_table() {
        let y = integrate(|w| f64::from(cie_xyz(w)[1]));
        assert!((y - f64::from(CIE_Y_INTEGRAL_NM)).abs() < 1e-3, "{y}");
    }

    #[test]
    fn normalised_d65_is_rec709_white() {
        let xyz = [0, 1, 2].map(|c| {
            integrate(|w| f64::from(d65_normalised(w) * cie_xyz(w)[c]))
                / f64::from(CIE_Y_INTEGRAL_NM)
        });
        let rgb = xyz_to_rec709(xyz.map(|v| v as f32));
        for c in rgb.to_array() {
            assert!((c - 1.0).abs() < 1e-4, "{rgb:?}");
        }
    }

    #[test]
    fn illuminant_a_has_its_cie_chromaticity() {
        // CIE 15:2004: illuminant A is at x = 0.44757, y = 0.40745 (2° observer).
        let xyz = [0, 1, 2].map(|c| integrate(|w| f64::from(illuminant_a(w) * cie_xyz(w)[c])));
        let sum: f64 = xyz.iter().sum();
        assert!((xyz[0] / sum - 0.44757).abs() < 2e-4, "x {}", xyz[0] / sum);
        assert!((xyz[1] / sum - 0.40745).abs() < 2e-4, "y {}", xyz[1] / sum);
        assert!((illuminant_a(560.0) - 100.0).abs() < 1e-3);
    }
}
