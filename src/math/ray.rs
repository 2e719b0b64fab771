//! A ray with an origin and a direction, and the robust spawning of secondary rays.

use glam::Vec3;

use super::error_bounds::{SpawnOrigins, gamma, offset_ray_origin};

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
    pub fn spawn_to_point(
        point: Vec3,
        point_error: Vec3,
        normal: Vec3,
        target: Vec3,
    ) -> (Self, f32) {
        let origin = offset_ray_origin(point, point_error, normal, target - point);
        Self::spawn_from_origin_to_point(origin, normal, target)
    }

    /// [`Ray::spawn_to_point`] from a surface point whose [`SpawnOrigins`] are at hand: the same ray and
    /// length, without computing the origin's offset again.
    #[inline]
    #[must_use]
    pub fn spawn_to_point_from(origins: &SpawnOrigins, target: Vec3) -> (Self, f32) {
        let origin = origins.toward(target - origins.point());
        Self::spawn_from_origin_to_point(origin, origins.normal(), target)
    }

    /// The ray from the already moved `origin` to `target` and its length (see [`Ray::spawn_to_point`]);
    /// along `normal` with length 0 when the two coincide.
    #[inline(always)]
    fn spawn_from_origin_to_point(origin: Vec3, normal: Vec3, target: Vec3) -> (Self, f32) {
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

    /// A shadow ray between two surface points, both ends moved off their surfaces toward each other by
    /// their error bounds (pbrt-v4's `SpawnRayTo` for two interactions): the unit-direction ray and the
    /// `t_max` that stops it `SHADOW_EPSILON` (relative) short of the moved target, so it can hit neither the
    /// surface it leaves nor the one it aims at. `None` when the moved points coincide.
    #[inline]
    #[must_use]
    pub fn spawn_to(from: SurfacePoint, to: SurfacePoint) -> Option<(Self, f32)> {
        let origin = offset_ray_origin(from.point, from.error, from.normal, to.point - from.point);
        Self::spawn_from_origin_to(origin, to)
    }

    /// [`Ray::spawn_to`] from a surface point whose [`SpawnOrigins`] are at hand (`from_point` is the
    /// unmoved point): the same ray and `t_max`, without computing the origin's offset again.
    #[inline]
    #[must_use]
    pub fn spawn_to_from(
        from_point: Vec3,
        origins: &SpawnOrigins,
        to: SurfacePoint,
    ) -> Option<(Self, f32)> {
        Self::spawn_from_origin_to(origins.toward(to.point - from_point), to)
    }

    /// The shadow ray from the already moved `origin` to the surface point `to` (see [`Ray::spawn_to`]).
    #[inline(always)]
    fn spawn_from_origin_to(origin: Vec3, to: SurfacePoint) -> Option<(Self, f32)> {
        let target = offset_ray_origin(to.point, to.error, to.normal, origin - to.point);
        let offset = target - origin;
        let length = offset.length();
        if !(length > 0.0) || !length.is_finite() {
            return None;
        }
        Some((
            Self::new(origin, offset / length),
            length * (1.0 - SHADOW_EPSILON),
        ))
    }
}

/// Relative shortening of shadow rays between two surface points (pbrt-v4's `ShadowEpsilon`).
pub const SHADOW_EPSILON: f32 = 1e-4;

/// A point on a surface with what robust ray spawning needs: its rounding-error bound and the surface normal
/// (either orientation).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfacePoint {
    /// The point, world space.
    pub point: Vec3,
    /// Per-component bound on the absolute rounding error of `point`.
    pub error: Vec3,
    /// Unit surface normal at `point`.
    pub normal: Vec3,
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The bits of a ray and its length, for exact comparison (NaN included).
    fn bits((ray, length): (Ray, f32)) -> [u32; 7] {
        let (o, d) = (ray.origin, ray.direction);
        [
            o.x.to_bits(),
            o.y.to_bits(),
            o.z.to_bits(),
            d.x.to_bits(),
            d.y.to_bits(),
            d.z.to_bits(),
            length.to_bits(),
        ]
    }

    #[test]
    fn spawn_to_point_from_origins_matches_spawn_to_point() {
        let cases = crate::math::error_bounds::SPAWN_TEST_SURFACES;
        let targets = [
            Vec3::new(-4.0, 6.0, 5.0),
            Vec3::new(5.0, -4.0, 3.0),
            Vec3::new(1.0, 2.0, 3.0),
            Vec3::new(0.5, 0.5, 0.5),
            Vec3::new(0.5, 0.5, 9.0),
            Vec3::splat(f32::INFINITY),
        ];
        for (point, error, normal) in cases {
            let origins = SpawnOrigins::new(point, error, normal);
            for target in targets {
                assert_eq!(
                    bits(Ray::spawn_to_point_from(&origins, target)),
                    bits(Ray::spawn_to_point(point, error, normal, target)),
                    "{point} to {target}"
                );
            }
        }
    }
}
