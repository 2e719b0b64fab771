//! Infinite planes, intersected in double precision.
//!
//! Mitsuba has no infinite plane; the parameterisation here is the plane's own coordinates along the tangent
//! pair `(s, t) = normal.any_orthonormal_pair()` from the point `offset·normal`: `uv = ((p − p₀)·s,
//! (p − p₀)·t)`, unbounded, with `∂p/∂u = s`.

use glam::{DVec3, Vec2, Vec3};

use super::{Candidate, Lane16, SurfaceHit};
use crate::math::error_bounds::f64_point_error;
use crate::math::{Ray, Transform};

/// The plane `{p : p·normal = offset}`, with `normal` the outward side.
#[derive(Clone, Debug, PartialEq)]
pub struct Plane {
    /// Unit normal, world space.
    pub normal: DVec3,
    /// Signed distance of the plane from the origin along `normal`.
    pub offset: f64,
}

impl Plane {
    /// The object-space plane `p·normal = offset` mapped to world space by `transform`.
    ///
    /// `normal` must be non-zero (the scene loader validates it).
    #[must_use]
    pub fn new(normal: DVec3, offset: f64, transform: &Transform) -> Self {
        let normal_object = normal.normalize();
        let point = transform.point_to_world(normal_object * offset);
        let normal = transform.normal_to_world(normal_object);
        Self {
            normal,
            offset: point.dot(normal),
        }
    }

    /// Nearest hit with `0 < t < t_max`.
    #[inline]
    #[must_use]
    pub fn intersect(&self, ray: &Ray, t_max: f32) -> Option<Candidate> {
        let denominator = ray.direction.as_dvec3().dot(self.normal);
        let numerator = self.offset - ray.origin.as_dvec3().dot(self.normal);
        // t = numerator/denominator must lie in (0, t_max): decide by signs and magnitudes before dividing.
        if denominator == 0.0 || numerator == 0.0 || (numerator > 0.0) != (denominator > 0.0) {
            return None;
        }
        if numerator.abs() >= f64::from(t_max) * denominator.abs() {
            return None;
        }
        let t = numerator / denominator;
        let t_rounded = t as f32;
        if !(t > 0.0) || t_rounded <= 0.0 {
            return None;
        }
        Some(Candidate {
            t: t_rounded,
            t_precise: t,
            payload: [0.0; 2],
        })
    }

    /// Surface geometry; the point is projected back onto the plane.
    #[must_use]
    pub fn surface(&self, ray: &Ray, candidate: &Candidate) -> SurfaceHit {
        self.surface_at(ray, candidate, true)
    }

    /// [`Plane::surface`] without `uv` and `dpdu` (left zero): the tangent pair they need costs a division,
    /// which shading that reads only the geometry does not need.
    #[must_use]
    pub fn surface_geometry(&self, ray: &Ray, candidate: &Candidate) -> SurfaceHit {
        self.surface_at(ray, candidate, false)
    }

    #[inline]
    fn surface_at(&self, ray: &Ray, candidate: &Candidate, parametric: bool) -> SurfaceHit {
        let origin = ray.origin.as_dvec3();
        let travelled = candidate.t_precise * ray.direction.as_dvec3();
        let mut point = origin + travelled;
        point -= self.normal * (point.dot(self.normal) - self.offset);
        let point_f32 = point.as_vec3();
        let normal = self.normal.as_vec3();
        // Terms of the f64 work: the origin, the path along the ray and the plane's own offset.
        let magnitude = origin.abs() + travelled.abs() + (self.normal * self.offset).abs();
        let (uv, dpdu) = if parametric {
            let (s, t) = self.normal.any_orthonormal_pair();
            let relative = point - self.normal * self.offset;
            (
                Vec2::new(relative.dot(s) as f32, relative.dot(t) as f32),
                s.as_vec3(),
            )
        } else {
            (Vec2::ZERO, Vec3::ZERO)
        };
        SurfaceHit {
            t: candidate.t,
            point: point_f32,
            point_error: f64_point_error(point_f32, magnitude).into(),
            geometric_normal: normal,
            shading_normal: normal.into(),
            uv,
            dpdu,
            _lane1: Lane16,
            _lane2: Lane16,
            _lane3: Lane16,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hit_from_above_and_parallel_miss() {
        let plane = Plane::new(DVec3::Y, 0.0, &Transform::IDENTITY);
        let ray = Ray::new(Vec3::new(0.0, 2.0, 0.0), -Vec3::Y);
        let c = plane.intersect(&ray, f32::INFINITY).expect("hit");
        assert_eq!(c.t, 2.0);
        let hit = plane.surface(&ray, &c);
        assert_eq!(hit.point.y, 0.0);
        assert!(
            plane
                .intersect(&Ray::new(Vec3::new(0.0, 2.0, 0.0), Vec3::X), f32::INFINITY)
                .is_none()
        );
    }

    #[test]
    fn grazing_shadow_rays_do_not_rehit_the_plane() {
        let plane = Plane::new(DVec3::Y, 0.0, &Transform::IDENTITY);
        for k in 0..200 {
            let x = 1000.0 * k as f32;
            let ray = Ray::new(
                Vec3::new(x, 10.0, 3.0),
                Vec3::new(0.3, -1.0, 0.2).normalize(),
            );
            let c = plane.intersect(&ray, f32::INFINITY).expect("hit");
            let hit = plane.surface(&ray, &c);
            let grazing = Vec3::new(1.0, 1e-4, 0.0).normalize();
            let spawned = Ray::spawn(
                hit.point,
                hit.point_error.into(),
                hit.geometric_normal,
                grazing,
            );
            assert!(plane.intersect(&spawned, f32::INFINITY).is_none());
        }
    }
}
