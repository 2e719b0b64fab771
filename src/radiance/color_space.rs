//! Output colour spaces: linear RGB with given primaries and white point, and the 3×3 matrices between
//! them. prism's film holds linear Rec.709 (the scene's colours are Rec.709, and spectral transport films
//! through CIE XYZ into Rec.709); `--color-space` converts at the output, and the EXR's `chromaticities`
//! attribute says which primaries the pixels use. Reading an EXR converts its pixels from the file's
//! chromaticities back to Rec.709.
//!
//! The matrices follow the standard construction (SMPTE RP 177): the RGB → XYZ matrix of a space has the
//! XYZ of its primaries as columns, scaled so that RGB (1, 1, 1) is its white point at Y = 1. Between
//! spaces with different white points, XYZ is adapted with the Bradford transform (Lam 1985, as
//! ACES and most colour-managed tools do), so white stays white: ACEScg's white is the ACES white
//! (x, y) = (0.32168, 0.33767), close to D60.

use glam::{DMat3, DVec3, Mat3};

/// A named linear output colour space.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum ColorSpace {
    /// ITU-R BT.709 / sRGB primaries, D65 white (the film's own).
    #[default]
    Rec709,
    /// ITU-R BT.2020 primaries, D65 white.
    Rec2020,
    /// ACEScg (ACES AP1 primaries, the ACES white), the working space of ACES pipelines.
    AcesCg,
}

/// The CIE 1931 xy chromaticities of a space's primaries and white point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Chromaticities {
    /// Red primary (x, y).
    pub red: [f64; 2],
    /// Green primary.
    pub green: [f64; 2],
    /// Blue primary.
    pub blue: [f64; 2],
    /// White point.
    pub white: [f64; 2],
}

impl ColorSpace {
    /// Every named space.
    pub const ALL: [Self; 3] = [Self::Rec709, Self::Rec2020, Self::AcesCg];

    /// The name used by `--color-space` and recorded in the EXR's `prismColorSpace`.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Rec709 => "rec709",
            Self::Rec2020 => "rec2020",
            Self::AcesCg => "acescg",
        }
    }

    /// The space with this name.
    #[must_use]
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|s| s.name() == name)
    }

    /// Its primaries and white point (BT.709, BT.2020, and ACES S-2014-004 for AP1).
    #[must_use]
    pub fn chromaticities(self) -> Chromaticities {
        const D65: [f64; 2] = [0.3127, 0.3290];
        match self {
            Self::Rec709 => Chromaticities {
                red: [0.64, 0.33],
                green: [0.30, 0.60],
                blue: [0.15, 0.06],
                white: D65,
            },
            Self::Rec2020 => Chromaticities {
                red: [0.708, 0.292],
                green: [0.170, 0.797],
                blue: [0.131, 0.046],
                white: D65,
            },
            Self::AcesCg => Chromaticities {
                red: [0.713, 0.293],
                green: [0.165, 0.830],
                blue: [0.128, 0.044],
                white: [0.32168, 0.33767],
            },
        }
    }

    /// The matrix taking linear Rec.709 to this space (column-vector convention, `M · rgb`).
    #[must_use]
    pub fn from_rec709(self) -> Mat3 {
        conversion(&Self::Rec709.chromaticities(), &self.chromaticities())
    }
}

/// XYZ of chromaticity (x, y) at luminance 1.
fn xyz_of(xy: [f64; 2]) -> DVec3 {
    let [x, y] = xy;
    DVec3::new(x / y, 1.0, (1.0 - x - y) / y)
}

/// The RGB → XYZ matrix of a space (white → its white point at Y = 1).
fn rgb_to_xyz(c: &Chromaticities) -> DMat3 {
    let primaries = DMat3::from_cols(xyz_of(c.red), xyz_of(c.green), xyz_of(c.blue));
    let scale = primaries.inverse() * xyz_of(c.white);
    DMat3::from_cols(
        primaries.x_axis * scale.x,
        primaries.y_axis * scale.y,
        primaries.z_axis * scale.z,
    )
}

/// Bradford chromatic adaptation from white point `from` to `to` (XYZ → XYZ).
fn bradford(from: [f64; 2], to: [f64; 2]) -> DMat3 {
    // The Bradford cone-response matrix (rows), written column by column for glam.
    let cone = DMat3::from_cols(
        DVec3::new(0.8951, -0.7502, 0.0389),
        DVec3::new(0.2664, 1.7135, -0.0685),
        DVec3::new(-0.1614, 0.0367, 1.0296),
    );
    let source = cone * xyz_of(from);
    let target = cone * xyz_of(to);
    cone.inverse() * DMat3::from_diagonal(target / source) * cone
}

/// The matrix taking linear RGB with chromaticities `from` to linear RGB with chromaticities `to`,
/// adapting the white point with Bradford when the two differ (computed in f64).
#[must_use]
pub fn conversion(from: &Chromaticities, to: &Chromaticities) -> Mat3 {
    let adapt = if from.white == to.white {
        DMat3::IDENTITY
    } else {
        bradford(from.white, to.white)
    };
    (rgb_to_xyz(to).inverse() * adapt * rgb_to_xyz(from)).as_mat3()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn white_stays_white_in_every_space() {
        for space in ColorSpace::ALL {
            let white = space.from_rec709() * glam::Vec3::ONE;
            assert!(
                (white - glam::Vec3::ONE).abs().max_element() < 1e-6,
                "{space:?}: {white}"
            );
        }
    }

    #[test]
    fn rec709_to_rec2020_is_the_bt2087_matrix() {
        // ITU-R BT.2087-0, the linear BT.709 → BT.2020 matrix, to its four published decimals.
        let m = ColorSpace::Rec2020.from_rec709();
        let expected = [
            [0.6274, 0.3293, 0.0433],
            [0.0691, 0.9195, 0.0114],
            [0.0164, 0.0880, 0.8956],
        ];
        for (row, values) in expected.iter().enumerate() {
            for (column, value) in values.iter().enumerate() {
                let actual = m.col(column)[row];
                assert!(
                    (actual - value).abs() < 1e-4,
                    "[{row}][{column}] {actual} vs {value}"
                );
            }
        }
    }

    #[test]
    fn rec709_to_acescg_matches_the_aces_reference() {
        // The ACES reference sRGB/Rec.709 → ACEScg matrix (Bradford-adapted D65 → ACES white), to the
        // three decimals it is usually quoted with.
        let m = ColorSpace::AcesCg.from_rec709();
        let expected = [
            [0.613, 0.340, 0.047],
            [0.070, 0.916, 0.013],
            [0.021, 0.110, 0.870],
        ];
        for (row, values) in expected.iter().enumerate() {
            for (column, value) in values.iter().enumerate() {
                let actual = m.col(column)[row];
                assert!(
                    (actual - value).abs() < 1.5e-3,
                    "[{row}][{column}] {actual} vs {value}"
                );
            }
        }
    }

    #[test]
    fn a_round_trip_is_the_identity() {
        for space in ColorSpace::ALL {
            let there = space.from_rec709();
            let back = conversion(
                &space.chromaticities(),
                &ColorSpace::Rec709.chromaticities(),
            );
            let product = back * there;
            assert!(
                (product - Mat3::IDENTITY)
                    .to_cols_array()
                    .iter()
                    .all(|v| v.abs() < 1e-6),
                "{space:?}"
            );
            assert_eq!(ColorSpace::from_name(space.name()), Some(space));
        }
    }
}
