//! Spheres (and ellipsoids under non-uniform transforms), intersected in double precision.

use glam::{DVec3, Vec3};

use super::{Candidate, SurfaceHit};
use crate::math::error_bounds::f64_point_error;
use crate::math::{Bounds3, Ray, Transform};

/// A sphere of `radius` about `center`, optionally mapped by a general affine transform (then `center` and
/// `radius` are in object space).
#[derive(Clone, Debug, PartialEq)]
pub struct Sphere {
    /// Centre (world space, or object space when `transform` is set).
    pub center: DVec3,
    /// Radius, > 0.
    pub radius: f64,
    /// World-from-object map for spheres under a transform that is not a similarity.
    pub transform: Option<Box<Transform>>,
}

impl Sphere {
    /// A sphere under `transform`: similarity transforms are baked into centre and radius.
    #[must_use]
    pub fn new(center: DVec3, radius: f64, transform: &Transform) -> Self {
        if let Some(scale) = transform.uniform_scale() {
            Self {
                center: transform.point_to_world(center),
                radius: radius * scale,
                transform: None,
            }
        } else {
            Self {
                center,
                radius,
                transform: Some(Box::new(*transform)),
            }
        }
    }

    /// World-space bounds.
    #[must_use]
    pub fn bounds(&self) -> Bounds3 {
        let r = DVec3::splat(self.radius);
        match &self.transform {
            None => Bounds3::from_corners((self.center - r).as_vec3(), (self.center + r).as_vec3())
                .padded(),
            Some(transform) => {
                let mut bounds = Bounds3::EMPTY;
                for corner in 0..8 {
                    let pick =
                        |bit: i32, axis: usize| if corner & bit != 0 { r[axis] } else { -r[axis] };
                    let p = self.center + DVec3::new(pick(1, 0), pick(2, 1), pick(4, 2));
                    bounds = bounds.with_point(transform.point_to_world(p).as_vec3());
                }
                bounds.padded()
            }
        }
    }

    /// Ray in object space, relative to the centre, in double precision.
    #[inline]
    fn local_ray(&self, ray: &Ray) -> (DVec3, DVec3) {
        let origin = ray.origin.as_dvec3();
        let direction = ray.direction.as_dvec3();
        match &self.transform {
            None => (origin - self.center, direction),
            Some(t) => (
                t.point_to_object(origin) - self.center,
                t.vector_to_object(direction),
            ),
        }
    }

    /// Nearest hit with `0 < t < t_max`.
    ///
    /// The discriminant is formed as `a·(r + |v|)(r − |v|)` with `v` the ray's closest approach to the centre
    /// (Hearn & Baker; pbrt-v4 `Sphere::BasicIntersect`), avoiding the cancellation of `b² − 4ac` for small or
    /// distant spheres, and the roots as `q/a`, `c/q` (Numerical Recipes) so the near root keeps precision.
    #[inline]
    #[must_use]
    pub fn intersect(&self, ray: &Ray, t_max: f32) -> Option<Candidate> {
        let (origin, direction) = self.local_ray(ray);
        let r = self.radius;
        let a = direction.length_squared();
        let inverse_a = 1.0 / a;
        let half_b = origin.dot(direction);
        let c = origin.length_squared() - r * r;
        // Outside the sphere (c > 0) and moving away (half_b ≥ 0): both roots are negative.
        if c > 0.0 && half_b >= 0.0 {
            return None;
        }
        let closest = origin - (half_b * inverse_a) * direction;
        let distance = closest.length();
        let discriminant = a * (r + distance) * (r - distance);
        if discriminant < 0.0 || !discriminant.is_finite() {
            return None;
        }
        let root = discriminant.sqrt();
        // Roots are q/a and c/q with q = −(b′ + sign(b′)·√Δ). With b′ < 0, q > 0: c/q is the near root and
        // q/a the far one. With b′ ≥ 0 (so c ≤ 0 here), c/q is the only non-negative root.
        let t = if half_b < 0.0 {
            let q = root - half_b;
            if c > 0.0 { c / q } else { q * inverse_a }
        } else {
            let q = -root - half_b;
            if q == 0.0 {
                return None;
            }
            c / q
        };
        let t_rounded = t as f32;
        if !(t > 0.0) || t >= f64::from(t_max) || t_rounded <= 0.0 {
            return None;
        }
        Some(Candidate {
            t: t_rounded,
            t_precise: t,
            payload: [0.0; 2],
        })
    }

    /// Surface geometry at an accepted candidate; the point is re-projected onto the sphere.
    #[must_use]
    pub fn surface(&self, ray: &Ray, candidate: &Candidate) -> SurfaceHit {
        let (origin, direction) = self.local_ray(ray);
        let local = origin + candidate.t_precise * direction;
        let length = local.length();
        // Re-project onto the sphere; the unit normal comes with it.
        let object_normal = if length > 0.0 {
            local / length
        } else {
            DVec3::Z
        };
        let local = object_normal * self.radius;
        // The error bound covers the f64 sum `center + r·n` (and the next test's `origin − center`), not only
        // the rounding to f32: at the top of a ground sphere of radius 10⁶ the point is near 0 while the
        // terms are 10⁶.
        let magnitude = self.center.abs() + local.abs();
        let (point, point_error, normal) = match &self.transform {
            None => {
                let point = (self.center + local).as_vec3();
                (
                    point,
                    f64_point_error(point, magnitude),
                    object_normal.as_vec3(),
                )
            }
            Some(t) => {
                let (point, error) =
                    super::world_point_and_error(t, self.center + local, magnitude);
                let normal = t
                    .normal_to_world(object_normal)
                    .as_vec3()
                    .normalize_or(Vec3::Z);
                (point, error, normal)
            }
        };
        SurfaceHit {
            t: candidate.t,
            point,
            point_error,
            geometric_normal: normal,
            shading_normal: normal,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DAffine3;

    fn unit_sphere() -> Sphere {
        Sphere::new(DVec3::ZERO, 1.0, &Transform::IDENTITY)
    }

    #[test]
    fn silhouette_grid_hit_iff_inside_disk() {
        for radius in [1.0f64, 3.0] {
            let sphere = Sphere::new(DVec3::ZERO, radius, &Transform::IDENTITY);
            let n = 41;
            for i in 0..n {
                for j in 0..n {
                    let x = (i as f64 / (n - 1) as f64 * 2.0 - 1.0) * radius * 1.2;
                    let y = (j as f64 / (n - 1) as f64 * 2.0 - 1.0) * radius * 1.2;
                    let ray = Ray::new(Vec3::new(x as f32, y as f32, -10.0), Vec3::Z);
                    let rho2 = (x * x + y * y) / (radius * radius);
                    let hit = sphere.intersect(&ray, f32::INFINITY).is_some();
                    if (rho2 - 1.0).abs() > 1e-6 {
                        assert_eq!(hit, rho2 < 1.0, "ray at ({x}, {y}) for radius {radius}");
                    }
                }
            }
        }
    }

    #[test]
    fn tangent_and_inside_rays() {
        let sphere = unit_sphere();
        // Inside: hits the far side at distance 1.
        let inside = Ray::new(Vec3::ZERO, Vec3::X);
        let c = sphere
            .intersect(&inside, f32::INFINITY)
            .expect("inside ray hits");
        assert!((c.t - 1.0).abs() < 1e-6);
        // Tangent at the rim: touches at t = 10 or misses, never NaN.
        let tangent = Ray::new(Vec3::new(1.0, 0.0, -10.0), Vec3::Z);
        if let Some(c) = sphere.intersect(&tangent, f32::INFINITY) {
            assert!((c.t - 10.0).abs() < 1e-3);
        }
        // Pointing away from outside: no hit.
        let away = Ray::new(Vec3::new(0.0, 0.0, -3.0), -Vec3::Z);
        assert!(sphere.intersect(&away, f32::INFINITY).is_none());
        // t_max respected.
        let front = Ray::new(Vec3::new(0.0, 0.0, -3.0), Vec3::Z);
        assert!(sphere.intersect(&front, 1.5).is_none());
        assert!(sphere.intersect(&front, 2.5).is_some());
    }

    #[test]
    fn tiny_distant_sphere_hit_point_lies_on_surface() {
        let sphere = Sphere::new(DVec3::new(0.0, 0.0, 1e4), 1e-3, &Transform::IDENTITY);
        let ray = Ray::new(
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(0.5e-7, 0.0, 1.0).normalize(),
        );
        let candidate = sphere.intersect(&ray, f32::INFINITY).expect("hit");
        let hit = sphere.surface(&ray, &candidate);
        // At distance 1e4 an f32 coordinate cannot resolve better than ulp(1e4) ≈ 1e-3: the hit point must lie
        // on the sphere within its own error bound, and the bound must be that tight.
        let radial = (hit.point.as_dvec3() - sphere.center).length();
        let bound = f64::from(hit.point_error.length());
        assert!(
            (radial - 1e-3).abs() <= bound,
            "radial distance {radial}, bound {bound}"
        );
        assert!(bound < 5e-3);
    }

    #[test]
    fn reflected_rays_never_rehit_their_sphere() {
        use crate::math::sampling::Pcg32;
        let mut rng = Pcg32::new(1, 2);
        for exponent in [-4i32, -2, 0, 2, 4] {
            let scale = 10f64.powi(exponent);
            let sphere = Sphere::new(
                DVec3::new(3.0, -2.0, 5.0) * scale,
                scale,
                &Transform::IDENTITY,
            );
            for _ in 0..300 {
                let target = sphere.center.as_vec3()
                    + (Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) - 0.5)
                        * scale as f32;
                let origin = Vec3::new(0.0, 0.0, -10.0) * scale as f32;
                let ray = Ray::new(origin, (target - origin).normalize());
                let Some(c) = sphere.intersect(&ray, f32::INFINITY) else {
                    continue;
                };
                let hit = sphere.surface(&ray, &c);
                let reflected = ray.direction
                    - 2.0 * ray.direction.dot(hit.geometric_normal) * hit.geometric_normal;
                let spawned =
                    Ray::spawn(hit.point, hit.point_error, hit.geometric_normal, reflected);
                assert!(
                    sphere.intersect(&spawned, f32::INFINITY).is_none(),
                    "re-hit at scale {scale}"
                );
            }
        }
    }

    #[test]
    fn ellipsoid_under_non_uniform_scale() {
        let transform =
            Transform::from_world_from_object(DAffine3::from_scale(DVec3::new(2.0, 1.0, 1.0)))
                .expect("invertible");
        let ellipsoid = Sphere::new(DVec3::ZERO, 1.0, &transform);
        let ray = Ray::new(Vec3::new(-10.0, 0.0, 0.0), Vec3::X);
        let c = ellipsoid.intersect(&ray, f32::INFINITY).expect("hit");
        assert!((c.t - 8.0).abs() < 1e-5);
        let hit = ellipsoid.surface(&ray, &c);
        assert!((hit.geometric_normal - -Vec3::X).length() < 1e-6);
        let b = ellipsoid.bounds();
        assert!(b.min.x <= -2.0 && b.max.x >= 2.0);
    }
}
