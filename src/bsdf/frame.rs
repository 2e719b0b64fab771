//! The local shading frame: an orthonormal basis `(s, t, n)` in which every BSDF is written, with the
//! shading normal on `+z` (Mitsuba's `Frame3f`).

use glam::Vec3;

/// An orthonormal, right-handed basis `(s, t, n)` (`s × t = n`) around a shading normal `n`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShadingFrame {
    /// First tangent (local `+x`).
    pub s: Vec3,
    /// Second tangent (local `+y`), `n × s`.
    pub t: Vec3,
    /// Shading normal (local `+z`).
    pub n: Vec3,
}

impl ShadingFrame {
    /// A frame around unit normal `n` with an arbitrary but continuous tangent, from Duff et al. 2017,
    /// "Building an Orthonormal Basis, Revisited" (Mitsuba's `coordinate_system`): no branch on `|n.z|` and
    /// no precision loss near `n = −z`.
    #[inline]
    #[must_use]
    pub fn from_normal(n: Vec3) -> Self {
        let (s, t) = crate::math::orthonormal_basis(n);
        Self { s, t, n }
    }

    /// A frame around unit normal `n` whose first tangent follows `dpdu` (the surface's `∂p/∂u`), projected
    /// onto the tangent plane (Gram–Schmidt), so anisotropic roughness `alpha_u` runs along `u`. Falls back
    /// to [`ShadingFrame::from_normal`] when `dpdu` is zero, non-finite or parallel to `n` (its tangential
    /// part below 10⁻⁶ of its length, where Mitsuba tests for exactly zero and would normalise rounding noise).
    // Out of line: only anisotropic BSDFs need it, and inlined into the path tracer's loop it grew the
    // isotropic path's code.
    #[inline(never)]
    #[must_use]
    pub fn from_normal_and_tangent(n: Vec3, dpdu: Vec3) -> Self {
        let s = dpdu - n * n.dot(dpdu);
        let squared_norm = s.length_squared();
        if squared_norm > 1e-12 * dpdu.length_squared() && squared_norm.is_finite() {
            let s = s / squared_norm.sqrt();
            Self {
                s,
                t: n.cross(s),
                n,
            }
        } else {
            Self::from_normal(n)
        }
    }

    /// A world-space vector in local coordinates `(v·s, v·t, v·n)`.
    #[inline]
    #[must_use]
    pub fn to_local(&self, v: Vec3) -> Vec3 {
        Vec3::new(v.dot(self.s), v.dot(self.t), v.dot(self.n))
    }

    /// A local vector back in world space.
    #[inline]
    #[must_use]
    pub fn to_world(&self, v: Vec3) -> Vec3 {
        self.s * v.x + self.t * v.y + self.n * v.z
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn assert_orthonormal(frame: &ShadingFrame) {
        let ShadingFrame { s, t, n } = *frame;
        for (a, b) in [(s, t), (t, n), (n, s)] {
            assert!(a.dot(b).abs() < 1e-5, "{frame:?}");
        }
        for v in [s, t, n] {
            assert!((v.length() - 1.0).abs() < 1e-5, "{frame:?}");
        }
        assert!((s.cross(t) - n).length() < 1e-5, "left-handed: {frame:?}");
    }

    #[test]
    fn duff_basis_is_orthonormal_everywhere_including_the_poles() {
        let mut normals = vec![Vec3::Z, -Vec3::Z, Vec3::X, -Vec3::Y];
        normals.push(Vec3::new(0.0, 0.0, -0.0));
        normals.push(Vec3::new(1e-4, -2e-4, -1.0).normalize());
        normals.push(Vec3::new(-1e-7, 1e-7, -1.0).normalize());
        for i in 0..200 {
            let z = -1.0 + 2.0 * (i as f32 + 0.5) / 200.0;
            let phi = i as f32 * 2.399_963;
            let r = (1.0 - z * z).sqrt();
            normals.push(Vec3::new(r * phi.cos(), r * phi.sin(), z));
        }
        for n in normals {
            let n = if n.length_squared() == 0.0 {
                -Vec3::Z
            } else {
                n
            };
            let frame = ShadingFrame::from_normal(n);
            assert_orthonormal(&frame);
            let v = Vec3::new(0.3, -0.5, 0.8).normalize();
            assert!((frame.to_world(frame.to_local(v)) - v).length() < 1e-5);
            assert!((frame.to_local(n) - Vec3::Z).length() < 1e-5);
        }
        // The +z frame is the identity, as in Mitsuba.
        let identity = ShadingFrame::from_normal(Vec3::Z);
        assert_eq!((identity.s, identity.t), (Vec3::X, Vec3::Y));
    }

    #[test]
    fn tangent_frame_follows_dpdu_and_falls_back_when_degenerate() {
        let n = Vec3::new(0.0, 0.6, 0.8);
        let frame = ShadingFrame::from_normal_and_tangent(n, Vec3::new(2.0, 1.0, 0.0));
        assert_orthonormal(&frame);
        assert!(frame.s.x > 0.9);
        let parallel = ShadingFrame::from_normal_and_tangent(n, n * 3.0);
        assert_eq!(parallel, ShadingFrame::from_normal(n));
        let nan = ShadingFrame::from_normal_and_tangent(n, Vec3::NAN);
        assert_eq!(nan, ShadingFrame::from_normal(n));
    }
}
