//! Warps from the unit square used by the BSDF samplers, as Mitsuba 3 defines them
//! (`include/mitsuba/core/warp.h`), so the same random numbers give the same directions.

use std::hint::select_unpredictable;

use glam::{Vec2, Vec3};

/// Shirley–Chiu concentric map of `[0, 1)²` onto the unit disk, in Dave Cline's branch-reduced form (the
/// variant Mitsuba uses).
#[inline]
#[must_use]
pub fn square_to_uniform_disk_concentric(u: Vec2) -> Vec2 {
    let x = 2.0 * u.x - 1.0;
    let y = 2.0 * u.y - 1.0;
    if x == 0.0 && y == 0.0 {
        return Vec2::ZERO;
    }
    let quadrant_1_or_3 = x.abs() < y.abs();
    // The choices by quadrant as selects, not branches: which quadrant a sample falls in is a coin toss, and
    // a branch on it mispredicts half the time.
    let (r, rp) = select_unpredictable(quadrant_1_or_3, (y, x), (x, y));
    let phi = 0.25 * std::f32::consts::PI * rp / r;
    let phi = select_unpredictable(quadrant_1_or_3, 0.5 * std::f32::consts::PI - phi, phi);
    let (sin, cos) = phi.sin_cos();
    Vec2::new(r * cos, r * sin)
}

/// Cosine-weighted direction on the `+z` hemisphere (Malley's method on the concentric disk).
#[inline]
#[must_use]
pub fn square_to_cosine_hemisphere(u: Vec2) -> Vec3 {
    let p = square_to_uniform_disk_concentric(u);
    let z = (1.0 - p.length_squared()).max(0.0).sqrt();
    Vec3::new(p.x, p.y, z)
}

/// Solid-angle density of [`square_to_cosine_hemisphere`]: `cos θ / π` (not clamped, as in Mitsuba; callers
/// check the hemisphere).
#[inline]
#[must_use]
pub fn square_to_cosine_hemisphere_pdf(v: Vec3) -> f32 {
    std::f32::consts::FRAC_1_PI * v.z
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn concentric_map_covers_the_disk_and_keeps_quadrants() {
        assert_eq!(
            square_to_uniform_disk_concentric(Vec2::splat(0.5)),
            Vec2::ZERO
        );
        let corner = square_to_uniform_disk_concentric(Vec2::new(1.0, 0.5));
        assert!((corner - Vec2::X).length() < 1e-6);
        let top = square_to_uniform_disk_concentric(Vec2::new(0.5, 1.0));
        assert!((top - Vec2::Y).length() < 1e-6);
        for i in 0..32 {
            for j in 0..32 {
                let u = Vec2::new(i as f32 / 31.0, j as f32 / 31.0);
                let p = square_to_uniform_disk_concentric(u);
                assert!(p.length() <= 1.0 + 1e-6);
                assert_eq!(p.x >= 0.0, u.x >= 0.5, "{u} → {p}");
                let d = square_to_cosine_hemisphere(u);
                assert!((d.length() - 1.0).abs() < 1e-5 && d.z >= 0.0);
            }
        }
    }
}
