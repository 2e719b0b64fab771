//! Warps from the unit square to the domains lights and shapes sample, each with its density (Mitsuba 3's
//! `include/mitsuba/core/warp.h` names and mappings; pbrt-v4 `util/sampling.h` for the cone).
//!
//! Every warp maps `[0, 1)²` onto its domain; the `_pdf` function beside it is the density of the mapped
//! points with respect to the domain's own measure (area on the disc and the triangle, solid angle on the
//! sphere, hemisphere and cone).

use std::f32::consts::{FRAC_1_PI, FRAC_PI_4, PI};
use std::hint::select_unpredictable;

use glam::{Vec2, Vec3};

use super::sin_cos::sin_cos_within_quarter_pi;

/// `1/(4π)`.
pub const INV_FOUR_PI: f32 = 0.25 * FRAC_1_PI;

/// A uniformly distributed unit vector (Mitsuba `square_to_uniform_sphere`: `z = 1 − 2u₀`, `φ = 2πu₁`).
#[inline]
#[must_use]
pub fn square_to_uniform_sphere(sample: Vec2) -> Vec3 {
    let z = 1.0 - 2.0 * sample.x;
    let r = (1.0 - z * z).max(0.0).sqrt();
    let (sin_phi, cos_phi) = (2.0 * PI * sample.y).sin_cos();
    Vec3::new(r * cos_phi, r * sin_phi, z)
}

/// Density of [`square_to_uniform_sphere`] per unit solid angle: `1/(4π)`.
#[inline]
#[must_use]
pub fn uniform_sphere_pdf() -> f32 {
    INV_FOUR_PI
}

/// A uniformly distributed point of the unit disc by Shirley and Chiu's concentric map (Mitsuba
/// `square_to_uniform_disk_concentric`, in Dave Cline's branch-reduced form, which Mitsuba uses), which keeps
/// strata compact.
#[inline]
#[must_use]
pub fn square_to_uniform_disk_concentric(sample: Vec2) -> Vec2 {
    let x = 2.0 * sample.x - 1.0;
    let y = 2.0 * sample.y - 1.0;
    if x == 0.0 && y == 0.0 {
        return Vec2::ZERO;
    }
    let quadrant_1_or_3 = x.abs() < y.abs();
    // The choices by quadrant as selects, not branches: which quadrant a sample falls in is a coin toss, and
    // a branch on it mispredicts half the time.
    let (r, rp) = select_unpredictable(quadrant_1_or_3, (y, x), (x, y));
    // The angle is θ = π/4·rp/r, within a quarter turn of zero, in quadrants 0 and 2, and π/2 − θ in 1
    // and 3, whose sine is cos θ and cosine sin θ.
    let (sin, cos) = sin_cos_within_quarter_pi(FRAC_PI_4 * (rp / r));
    let (sin_phi, cos_phi) = select_unpredictable(quadrant_1_or_3, (cos, sin), (sin, cos));
    Vec2::new(r * cos_phi, r * sin_phi)
}

/// Density of the uniform unit disc per unit area: `1/π`.
#[inline]
#[must_use]
pub fn uniform_disk_pdf() -> f32 {
    FRAC_1_PI
}

/// Uniformly distributed barycentrics `(b₁, b₂)` of a triangle (Mitsuba `square_to_uniform_triangle`:
/// `t = √(1 − u₀)`, `(1 − t, t·u₁)`); the point is `(1 − b₁ − b₂)·p₀ + b₁·p₁ + b₂·p₂`.
#[inline]
#[must_use]
pub fn square_to_uniform_triangle(sample: Vec2) -> Vec2 {
    let t = (1.0 - sample.x).max(0.0).sqrt();
    Vec2::new(1.0 - t, t * sample.y)
}

/// A cosine-weighted direction of the hemisphere about +z (Malley's method on the concentric disc, Mitsuba
/// `square_to_cosine_hemisphere`).
#[inline]
#[must_use]
pub fn square_to_cosine_hemisphere(sample: Vec2) -> Vec3 {
    let p = square_to_uniform_disk_concentric(sample);
    let z = (1.0 - p.length_squared()).max(0.0).sqrt();
    Vec3::new(p.x, p.y, z)
}

/// Density of [`square_to_cosine_hemisphere`] per unit solid angle: `cos θ/π` (0 below the horizon).
#[inline]
#[must_use]
pub fn cosine_hemisphere_pdf(direction: Vec3) -> f32 {
    direction.z.max(0.0) * FRAC_1_PI
}

/// A uniformly distributed direction of the cone `cos θ ≥ cos_theta_max` about +z (Mitsuba
/// `square_to_uniform_cone`).
#[inline]
#[must_use]
pub fn square_to_uniform_cone(sample: Vec2, cos_theta_max: f32) -> Vec3 {
    let cos_theta = (1.0 - sample.x) + sample.x * cos_theta_max;
    let sin_theta = (1.0 - cos_theta * cos_theta).max(0.0).sqrt();
    let (sin_phi, cos_phi) = (2.0 * PI * sample.y).sin_cos();
    Vec3::new(sin_theta * cos_phi, sin_theta * sin_phi, cos_theta)
}

/// Density of [`square_to_uniform_cone`] per unit solid angle: `1/(2π(1 − cos θ_max))`.
#[inline]
#[must_use]
pub fn uniform_cone_pdf(cos_theta_max: f32) -> f32 {
    1.0 / (2.0 * PI * (1.0 - cos_theta_max))
}

/// The frame `(s, t, n)` about a unit `normal` (Duff et al. 2017, as `glam::Vec3::any_orthonormal_pair`): a
/// local direction `(x, y, z)` maps to `x·s + y·t + z·n`.
#[inline]
#[must_use]
pub fn to_world(normal: Vec3, local: Vec3) -> Vec3 {
    let (s, t) = normal.any_orthonormal_pair();
    local.x * s + local.y * t + local.z * normal
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::sampling::Pcg32;

    #[test]
    fn warps_land_in_their_domains() {
        let mut rng = Pcg32::new(11, 1);
        for _ in 0..10_000 {
            let u = rng.next_2d();
            assert!((square_to_uniform_sphere(u).length() - 1.0).abs() < 1e-5);
            assert!(square_to_uniform_disk_concentric(u).length() <= 1.0 + 1e-6);
            let b = square_to_uniform_triangle(u);
            assert!(b.x >= 0.0 && b.y >= 0.0 && b.x + b.y <= 1.0 + 1e-6);
            let h = square_to_cosine_hemisphere(u);
            assert!(h.z >= 0.0 && (h.length() - 1.0).abs() < 1e-5);
            let c = square_to_uniform_cone(u, 0.8);
            assert!(c.z >= 0.8 - 1e-6 && (c.length() - 1.0).abs() < 1e-5);
        }
    }

    #[test]
    fn concentric_disc_is_uniform_by_quadrant_and_ring() {
        // Equal-area rings r² ∈ [k/4, (k+1)/4) and quadrants each get a quarter of the points.
        let mut rng = Pcg32::new(12, 1);
        let n = 40_000;
        let (mut rings, mut quadrants) = ([0u32; 4], [0u32; 4]);
        for _ in 0..n {
            let p = square_to_uniform_disk_concentric(rng.next_2d());
            rings[((p.length_squared() * 4.0) as usize).min(3)] += 1;
            quadrants[usize::from(p.x < 0.0) + 2 * usize::from(p.y < 0.0)] += 1;
        }
        for count in rings.into_iter().chain(quadrants) {
            assert!(
                (f64::from(count) / f64::from(n) - 0.25).abs() < 0.015,
                "{count}"
            );
        }
    }
}
