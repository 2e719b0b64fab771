//! A ray with an origin and a direction, and the robust spawning of secondary rays.

use glam::Vec3;

use super::error_bounds::offset_ray_origin;

/// A half-line `origin + t · direction`, `t ≥ 0`. Directions of camera and secondary rays are unit length.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ray {
    /// Start point, world space.
    pub origin: Vec3,
    /// Direction of travel, world space; unit length for every ray the integrators spawn.
    pub direction: Vec3,
}

impl Ray {
    /// A ray from `origin` along `direction`.
    #[inline]
    #[must_use]
    pub fn new(origin: Vec3, direction: Vec3) -> Self {
        Self { origin, direction }
    }

    /// The point at parameter `t`.
    #[inline]
    #[must_use]
    pub fn at(&self, t: f32) -> Vec3 {
        self.origin + t * self.direction
    }

    /// A ray leaving a surface point along `direction`, its origin moved off the surface by the point's rounding
    /// error bound so that it cannot re-intersect the surface it starts on (pbrt-v4's `SpawnRay`).
    #[inline(always)]
    #[must_use]
    pub fn spawn(point: Vec3, point_error: Vec3, normal: Vec3, direction: Vec3) -> Self {
        Self::new(
            offset_ray_origin(point, point_error, normal, direction),
            direction,
        )
    }
}
