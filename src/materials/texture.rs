//! Surface colours with POV-Ray-style filter and transmit, as solid colours or patterns evaluated in object
//! space (so an object's transform carries its texture along).

use glam::Vec3;

use crate::math::Transform;
use crate::radiance::Rgb;

/// A colour with its transparency: `filter` lets light through tinted by `rgb`, `transmit` lets it through
/// untinted (POV-Ray's `rgbft`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfaceColor {
    /// Linear colour.
    pub rgb: Rgb,
    /// Fraction of light passing through filtered by `rgb`.
    pub filter: f32,
    /// Fraction of light passing through unchanged.
    pub transmit: f32,
}

impl SurfaceColor {
    /// An opaque colour.
    #[must_use]
    pub const fn opaque(rgb: Rgb) -> Self {
        Self {
            rgb,
            filter: 0.0,
            transmit: 0.0,
        }
    }

    /// Whether any light passes through.
    #[must_use]
    pub fn is_transparent(&self) -> bool {
        self.filter > 0.0 || self.transmit > 0.0
    }

    /// The colour light keeps when it passes through the surface: `filter·rgb + transmit`.
    #[must_use]
    pub fn transmitted(&self) -> Rgb {
        self.rgb * self.filter + Rgb::new(self.transmit, self.transmit, self.transmit)
    }
}

/// Where a surface colour comes from.
#[derive(Clone, Debug, PartialEq)]
pub enum Texture {
    /// One colour everywhere.
    Solid(SurfaceColor),
    /// Unit cubes alternating between two colours: `even` where `⌊x⌋ + ⌊y⌋ + ⌊z⌋` is even, in the pattern's
    /// space (`pattern_from_object` applied to the object-space point; `None` when the pattern is not
    /// transformed, so the hot path does no matrix product).
    Checker {
        /// Colour of the cells with an even coordinate sum (the one containing the origin's positive octant).
        even: SurfaceColor,
        /// Colour of the other cells.
        odd: SurfaceColor,
        /// Map from object space to pattern space (the inverse of the pattern's own transforms).
        pattern_from_object: Option<Box<Transform>>,
    },
}

/// Tolerance added before flooring, so surfaces lying exactly on cell boundaries (a plane through the origin)
/// fall consistently into one cell despite rounding (POV-Ray's checker uses the same idea).
const CELL_EPSILON: f64 = 1e-10;

/// Whether the checker cell whose floored coordinates sum to `sum` (an integer) is even. `sum − 2⌊sum/2⌋` is
/// `sum.rem_euclid(2.0)` exactly (each step is exact for integers; ±∞ and NaN give NaN, odd, either way)
/// without the software `fmod` that `rem_euclid` calls (~1 % of scenes/whitted.toml's instructions).
#[inline]
fn is_even_cell(sum: f64) -> bool {
    sum - 2.0 * (sum * 0.5).floor() < 0.5
}

impl Texture {
    /// The colour at an object-space point.
    #[inline]
    #[must_use]
    pub fn evaluate(&self, object_point: Vec3) -> SurfaceColor {
        match self {
            Self::Solid(color) => *color,
            Self::Checker {
                even,
                odd,
                pattern_from_object,
            } => {
                let p = object_point.as_dvec3();
                let p = pattern_from_object
                    .as_ref()
                    .map_or(p, |t| t.point_to_world(p));
                let sum = (p.x + CELL_EPSILON).floor()
                    + (p.y + CELL_EPSILON).floor()
                    + (p.z + CELL_EPSILON).floor();
                if is_even_cell(sum) { *even } else { *odd }
            }
        }
    }

    /// Whether any point of the texture lets light through.
    #[must_use]
    pub fn may_be_transparent(&self) -> bool {
        match self {
            Self::Solid(color) => color.is_transparent(),
            Self::Checker { even, odd, .. } => even.is_transparent() || odd.is_transparent(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cell_parity_is_that_of_rem_euclid() {
        let mut sums: Vec<f64> = (-1000..=1000).map(f64::from).collect();
        for power in [30, 52, 53, 54, 80, 1000] {
            let big = 2f64.powi(power);
            sums.extend([big - 1.0, big, big + 2.0, -big, -big + 1.0, -big - 2.0]);
        }
        sums.extend([
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            f64::MAX,
            -f64::MAX,
            -0.0,
        ]);
        for sum in sums {
            assert_eq!(is_even_cell(sum), sum.rem_euclid(2.0) < 0.5, "{sum}");
        }
    }

    #[test]
    fn checker_alternates_and_is_stable_on_boundaries() {
        let black = SurfaceColor::opaque(Rgb::BLACK);
        let white = SurfaceColor::opaque(Rgb::WHITE);
        let checker = Texture::Checker {
            even: white,
            odd: black,
            pattern_from_object: None,
        };
        assert_eq!(checker.evaluate(Vec3::new(0.5, 0.0, 0.5)), white);
        assert_eq!(checker.evaluate(Vec3::new(1.5, 0.0, 0.5)), black);
        assert_eq!(checker.evaluate(Vec3::new(-0.5, 0.0, 0.5)), black);
        // Within POV-Ray's 1e-10 of a boundary, points fall into the upper cell.
        assert_eq!(checker.evaluate(Vec3::new(-0.5, -1e-11, -0.5)), white);
        assert_eq!(checker.evaluate(Vec3::new(-0.5, -1e-9, -0.5)), black);
    }

    #[test]
    fn transmitted_colour() {
        let c = SurfaceColor {
            rgb: Rgb::new(1.0, 0.5, 0.0),
            filter: 0.5,
            transmit: 0.25,
        };
        assert_eq!(c.transmitted(), Rgb::new(0.75, 0.5, 0.25));
        assert!(c.is_transparent());
    }
}
