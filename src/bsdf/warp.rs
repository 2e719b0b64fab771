//! Warps from the unit square used by the BSDF samplers, as Mitsuba 3 defines them
//! (`include/mitsuba/core/warp.h`), so the same random numbers give the same directions.

use glam::Vec3;

pub use crate::math::warp::{square_to_cosine_hemisphere, square_to_uniform_disk_concentric};

/// Solid-angle density of [`square_to_cosine_hemisphere`]: `cos θ / π` (not clamped, as in Mitsuba; callers
/// check the hemisphere).
#[inline]
#[must_use]
pub fn square_to_cosine_hemisphere_pdf(v: Vec3) -> f32 {
    std::f32::consts::FRAC_1_PI * v.z
}

#[cfg(test)]
mod tests {
    use glam::Vec2;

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
