//! Sine and cosine of an angle within a quarter turn of zero, by polynomials, for the warps that map a square
//! onto a disc: their angle always lies in `[−π/4, π/4]` (or is a quarter turn from it), so the range
//! reduction of a general `sin_cos`, and the call into the C library, are not needed.

/// `(sin θ, cos θ)` for `|θ| ≤ π/4`, within 1 ulp of the exact values (a unit test checks every 1/4096 of
/// the interval against double precision).
///
/// The polynomials are Cephes' single-precision kernels (S. L. Moshier, `sinf.c` and `cosf.c`: the ones
/// they use after reducing the argument to `[−π/4, π/4]`), which Dr.Jit, and so Mitsuba 3, evaluates too.
/// Outside the interval the error grows quickly; callers pass only angles inside it.
#[inline]
#[must_use]
pub fn sin_cos_within_quarter_pi(theta: f32) -> (f32, f32) {
    let z = theta * theta;
    let sin = ((-1.951_529_6e-4 * z + 8.332_161e-3) * z - 1.666_665_5e-1) * z * theta + theta;
    let cos = ((2.443_315_7e-5 * z - 1.388_731_6e-3) * z + 4.166_664_6e-2) * z * z - 0.5 * z + 1.0;
    (sin, cos)
}

#[cfg(test)]
mod tests {
    use std::f32::consts::FRAC_PI_4;

    use super::*;

    /// Distance in units in the last place between `value` and the correctly rounded `exact`.
    fn ulps(value: f32, exact: f64) -> f64 {
        let rounded = exact as f32;
        let ulp = f64::from(f32::from_bits(rounded.abs().to_bits() + 1) - rounded.abs());
        (f64::from(value) - exact).abs() / ulp
    }

    #[test]
    fn within_one_ulp_over_the_quarter_turn() {
        let steps = 4096;
        let (mut worst_sin, mut worst_cos) = (0.0f64, 0.0f64);
        for k in -steps..=steps {
            let theta = FRAC_PI_4 * k as f32 / steps as f32;
            let (sin, cos) = sin_cos_within_quarter_pi(theta);
            let exact = f64::from(theta);
            if theta != 0.0 {
                worst_sin = worst_sin.max(ulps(sin, exact.sin()));
            }
            worst_cos = worst_cos.max(ulps(cos, exact.cos()));
        }
        assert!(
            worst_sin <= 1.0 && worst_cos <= 1.0,
            "sin {worst_sin} ulps, cos {worst_cos} ulps"
        );
        assert_eq!(sin_cos_within_quarter_pi(0.0), (0.0, 1.0));
        // Odd and even.
        for theta in [0.1f32, 0.5, FRAC_PI_4] {
            let (s, c) = sin_cos_within_quarter_pi(theta);
            assert_eq!(sin_cos_within_quarter_pi(-theta), (-s, c));
        }
    }
}
