//! Two tangents completing a unit normal to an orthonormal basis, from Duff et al. 2017, "Building an
//! Orthonormal Basis, Revisited" (Mitsuba 3's `coordinate_system`): no branch on `|n.z|` and no precision
//! loss near `n = −z`.

use glam::Vec3;

/// `(s, t)` with `(s, t, n)` a right-handed orthonormal basis around the unit normal `n`; continuous in `n`
/// except across `n.z = 0`'s sign.
#[inline]
#[must_use]
pub fn orthonormal_basis(n: Vec3) -> (Vec3, Vec3) {
    // copysign(1, n.z): +1 for +0, −1 for −0, as the paper requires.
    let sign = 1.0f32.copysign(n.z);
    let a = -1.0 / (sign + n.z);
    let b = n.x * n.y * a;
    let s = Vec3::new(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x);
    let t = Vec3::new(b, sign + n.y * n.y * a, -n.y);
    (s, t)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_basis_is_orthonormal_and_right_handed() {
        for n in [
            Vec3::Z,
            -Vec3::Z,
            Vec3::X,
            Vec3::new(0.3, -0.4, 0.866_025_4).normalize(),
        ] {
            let (s, t) = orthonormal_basis(n);
            assert!((s.length() - 1.0).abs() < 1e-6 && (t.length() - 1.0).abs() < 1e-6);
            assert!(s.dot(t).abs() < 1e-6 && s.dot(n).abs() < 1e-6 && t.dot(n).abs() < 1e-6);
            assert!((s.cross(t) - n).length() < 1e-5, "{n}");
        }
    }
}
