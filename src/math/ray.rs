//! A ray with an origin and a direction, and the robust spawning of secondary rays.

use glam::Vec3;

use super::error_bounds::{gamma, offset_ray_origin};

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

    /// A ray leaving a surface point toward the exactly known point `target` (a point light), and the
    /// parameter where it must stop (pbrt-v4's `SpawnRayTo`): the origin is offset as by [`Ray::spawn`], the
    /// direction and length are measured from the offset origin — not from the surface point, which would
    /// carry the segment past the target by the offset — and the length is shortened by its own rounding
    /// error. A surface through the target (a point light lying on a plane) is then found at `t` within
    /// `(γ₃ + γ₅κ)·t` of the length, where γ₃ bounds the computed length, γ₅ the unit direction and
    /// κ = Σ|dᵢnᵢ|/|d·n| ≥ 1 the conditioning of the crossing; γ₁₆ covers κ up to 2.6 (crossings more than
    /// ~22° off grazing), so such a surface does not shadow the segment that ends on it.
    #[inline]
    #[must_use]
    pub fn spawn_to(point: Vec3, point_error: Vec3, normal: Vec3, target: Vec3) -> (Self, f32) {
        let origin = offset_ray_origin(point, point_error, normal, target - point);
        let to_target = target - origin;
        let length = to_target.length();
        if !(length > 0.0) || !length.is_finite() {
            return (Self::new(origin, normal), 0.0);
        }
        (
            Self::new(origin, to_target / length),
            length * (1.0 - gamma(16)),
        )
    }
}
