//! Flat discs with an optional concentric hole, POV-Ray 3.7's `disc { center, normal, radius [, hole_radius] }`:
//! the points of the plane through `center` perpendicular to `normal` whose distance `ρ` from the centre
//! satisfies `hole_radius ≤ ρ ≤ radius` (both ends included, as POV-Ray's `Disc::Intersect` tests). Two-sided;
//! the geometric normal is the given normal whichever side a ray arrives from.
//!
//! The parameterisation is Mitsuba 3's `disk` (`src/shapes/disk.cpp`, `compute_surface_interaction`):
//! `uv = (ρ/radius, φ/2π)` with `φ ∈ [0, 2π)` measured in the canonical frame and `∂p/∂u` the radial
//! direction times the radius. The canonical frame's x axis is the first vector of
//! `normal.any_orthonormal_pair()`, which for the normal +z (Mitsuba's disk) is +x, as in Mitsuba. Sampling is
//! uniform by area under any affine transform (concentric map for a full disc, as Mitsuba's
//! `sample_position`; `ρ² ` uniform in `[hole², radius²]` with a hole).

use std::f64::consts::{PI, TAU};

use glam::{DVec3, Vec2, Vec3};

use super::axial::{
    azimuth, canonical_transform, disc_bounds, local_ray, world_normal, world_point,
};
use super::{AreaSample, Candidate, Lane16, SurfaceHit};
use crate::math::warp::square_to_uniform_disk_concentric;
use crate::math::{Bounds3, Ray, Transform};

/// A disc in its canonical frame (centre at the origin, normal along +z), mapped to world space.
#[derive(Clone, Debug, PartialEq)]
pub struct Disc {
    /// Outer radius (object units), > 0.
    pub radius: f64,
    /// Radius of the hole (object units), `0 ≤ hole_radius < radius`.
    pub hole_radius: f64,
    /// World from canonical: the object's transform after the frame that puts the centre at 0 and the normal
    /// on +z (boxed: large and read only by this shape).
    pub transform: Box<Transform>,
}

impl Disc {
    /// The object-space disc about `center` facing `normal` (non-zero, not necessarily unit) under
    /// `transform`. The scene loader has checked the values (`ShapeDescription::problem` in the scene layer).
    #[must_use]
    pub fn new(
        center: DVec3,
        normal: DVec3,
        radius: f64,
        hole_radius: f64,
        transform: &Transform,
    ) -> Self {
        Self {
            radius,
            hole_radius,
            transform: canonical_transform(center, normal.normalize(), transform),
        }
    }

    /// World-space bounds: the exact box of the transformed disc (an ellipse), padded.
    #[must_use]
    pub fn bounds(&self) -> Bounds3 {
        let (min, max) = disc_bounds(&self.transform, 0.0, self.radius);
        Bounds3::from_corners(min.as_vec3(), max.as_vec3()).padded()
    }

    /// Nearest hit with `0 < t < t_max`.
    #[inline]
    #[must_use]
    pub fn intersect(&self, ray: &Ray, t_max: f32) -> Option<Candidate> {
        let (origin, direction) = local_ray(&self.transform, ray);
        // Parallel to the plane, or starting on it: no crossing ahead.
        if direction.z == 0.0 || origin.z == 0.0 || (origin.z > 0.0) == (direction.z > 0.0) {
            return None;
        }
        let t = -origin.z / direction.z;
        let t_rounded = t as f32;
        if !(t > 0.0 && t < f64::from(t_max)) || t_rounded <= 0.0 {
            return None;
        }
        let x = origin.x + t * direction.x;
        let y = origin.y + t * direction.y;
        let rho_squared = x * x + y * y;
        if rho_squared > self.radius * self.radius
            || rho_squared < self.hole_radius * self.hole_radius
        {
            return None;
        }
        Some(Candidate {
            t: t_rounded,
            t_precise: t,
            payload: [0.0; 2],
        })
    }

    /// Surface geometry; the point is put on the plane and inside the annulus.
    #[must_use]
    pub fn surface(&self, ray: &Ray, candidate: &Candidate) -> SurfaceHit {
        let (origin, direction) = local_ray(&self.transform, ray);
        let local = origin + candidate.t_precise * direction;
        let rho = local.x.hypot(local.y);
        let scale = if rho > self.radius {
            self.radius / rho
        } else if rho < self.hole_radius && rho > 0.0 {
            self.hole_radius / rho
        } else {
            1.0
        };
        let local = DVec3::new(local.x * scale, local.y * scale, 0.0);
        let (point, point_error) = world_point(&self.transform, local);
        let normal: Vec3 = world_normal(&self.transform, DVec3::Z);
        let (uv, dpdu) = self.parameterisation(local);
        SurfaceHit {
            t: candidate.t,
            point,
            point_error: point_error.into(),
            geometric_normal: normal,
            shading_normal: normal.into(),
            uv,
            dpdu,
            _lane1: Lane16,
            _lane2: Lane16,
            _lane3: Lane16,
        }
    }

    /// Mitsuba's disk uv and `∂p/∂u` at a canonical point of the disc.
    fn parameterisation(&self, local: DVec3) -> (Vec2, Vec3) {
        let rho = local.x.hypot(local.y);
        let (phi, radial) = azimuth(local);
        let uv = Vec2::new((rho / self.radius) as f32, (phi / TAU) as f32);
        let dpdu = self
            .transform
            .vector_to_world(radial * self.radius)
            .as_vec3();
        (uv, dpdu)
    }

    /// World-space area: `π(radius² − hole²)` times the area scale of the transform on the disc's plane.
    #[must_use]
    pub fn area(&self) -> f64 {
        let m = self.transform.world_from_object.matrix3;
        PI * (self.radius * self.radius - self.hole_radius * self.hole_radius)
            * m.x_axis.cross(m.y_axis).length()
    }

    /// A point uniform by area.
    #[must_use]
    pub fn sample_area(&self, u: Vec2) -> AreaSample {
        let local = if self.hole_radius == 0.0 {
            square_to_uniform_disk_concentric(u).as_dvec2() * self.radius
        } else {
            let (inner, outer) = (
                self.hole_radius * self.hole_radius,
                self.radius * self.radius,
            );
            let rho = (inner + f64::from(u.x) * (outer - inner)).sqrt();
            let phi = TAU * f64::from(u.y);
            glam::DVec2::new(rho * phi.cos(), rho * phi.sin())
        };
        let local = DVec3::new(local.x, local.y, 0.0);
        let (point, point_error) = world_point(&self.transform, local);
        let (uv, _) = self.parameterisation(local);
        AreaSample {
            point,
            point_error,
            normal: world_normal(&self.transform, DVec3::Z),
            pdf: (1.0 / self.area()) as f32,
            uv,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::sampling::Pcg32;
    use crate::shapes::axial::test_support::skewed_transform;

    fn contains(bounds: &Bounds3, p: Vec3) -> bool {
        p.cmpge(bounds.min).all() && p.cmple(bounds.max).all()
    }

    #[test]
    fn oblique_grids_hit_iff_inside_the_annulus() {
        let center = DVec3::new(0.5, -0.25, 1.0);
        let normal = DVec3::new(0.3, 1.0, -0.4);
        let unit = normal.normalize();
        for (radius, hole) in [(1.0, 0.0), (2.0, 0.75)] {
            let disc = Disc::new(center, normal, radius, hole, &Transform::IDENTITY);
            let bounds = disc.bounds();
            for view in [
                DVec3::new(0.0, -1.0, 0.0),
                DVec3::new(0.6, -0.5, 0.2),
                DVec3::new(-0.2, 0.9, 0.7),
            ] {
                let view = view.normalize();
                let (u, v) = view.any_orthonormal_pair();
                let n = 61;
                for i in 0..n {
                    for j in 0..n {
                        let a = (i as f64 / (n - 1) as f64 * 2.0 - 1.0) * radius * 1.3;
                        let b = (j as f64 / (n - 1) as f64 * 2.0 - 1.0) * radius * 1.3;
                        let origin = (center - 10.0 * view + a * u + b * v).as_vec3();
                        let ray = Ray::new(origin, view.as_vec3());
                        // Reference: the line meets the plane at t = (c − o)·n / (d·n).
                        let o = origin.as_dvec3();
                        let d = ray.direction.as_dvec3();
                        let t = (center - o).dot(unit) / d.dot(unit);
                        let rho = (o + t * d - center).length();
                        let hit = disc.intersect(&ray, f32::INFINITY);
                        let band = 1e-5 * radius;
                        if rho < radius - band && rho > hole + band {
                            let c =
                                hit.unwrap_or_else(|| panic!("missed at rho {rho}, view {view}"));
                            assert!((c.t_precise - t).abs() < 1e-5 * t);
                            let surface = disc.surface(&ray, &c);
                            assert!(contains(&bounds, surface.point));
                            assert!((surface.point.as_dvec3() - center).dot(unit).abs() < 1e-6);
                        } else if rho > radius + band || rho < hole - band {
                            assert!(hit.is_none(), "hit at rho {rho}, view {view}");
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn both_sides_hit_with_the_given_normal() {
        let disc = Disc::new(
            DVec3::ZERO,
            DVec3::new(0.0, 0.0, 2.0),
            1.0,
            0.0,
            &Transform::IDENTITY,
        );
        for (origin, direction) in [
            (Vec3::new(0.2, 0.1, 3.0), -Vec3::Z),
            (Vec3::new(0.2, 0.1, -3.0), Vec3::Z),
        ] {
            let ray = Ray::new(origin, direction);
            let c = disc.intersect(&ray, f32::INFINITY).expect("hit");
            assert_eq!(c.t, 3.0);
            let hit = disc.surface(&ray, &c);
            assert_eq!(hit.geometric_normal, Vec3::Z);
            assert_eq!(hit.point, Vec3::new(0.2, 0.1, 0.0));
        }
        // Parallel, on the plane, t_max and the hole.
        assert!(
            disc.intersect(&Ray::new(Vec3::new(-3.0, 0.0, 0.0), Vec3::X), f32::INFINITY)
                .is_none()
        );
        assert!(
            disc.intersect(&Ray::new(Vec3::new(0.0, 0.0, 3.0), -Vec3::Z), 2.5)
                .is_none()
        );
        let ring = Disc::new(DVec3::ZERO, DVec3::Z, 1.0, 0.5, &Transform::IDENTITY);
        assert!(
            ring.intersect(&Ray::new(Vec3::new(0.2, 0.1, 3.0), -Vec3::Z), f32::INFINITY)
                .is_none()
        );
        assert!(
            ring.intersect(&Ray::new(Vec3::new(0.7, 0.1, 3.0), -Vec3::Z), f32::INFINITY)
                .is_some()
        );
        // The hole's rim and the outer rim belong to the disc (POV-Ray includes both).
        assert!(
            ring.intersect(&Ray::new(Vec3::new(0.5, 0.0, 3.0), -Vec3::Z), f32::INFINITY)
                .is_some()
        );
        assert!(
            ring.intersect(&Ray::new(Vec3::new(1.0, 0.0, 3.0), -Vec3::Z), f32::INFINITY)
                .is_some()
        );
    }

    #[test]
    fn bounds_are_the_exact_ellipse_box() {
        let disc = Disc::new(DVec3::ZERO, DVec3::Z, 2.0, 0.0, &Transform::IDENTITY);
        let b = disc.bounds();
        assert!((b.min - Vec3::new(-2.0, -2.0, 0.0)).abs().max_element() < 1e-5);
        assert!((b.max - Vec3::new(2.0, 2.0, 0.0)).abs().max_element() < 1e-5);
        // Tilted 45° about x: y and z reach 2·cos 45°.
        let tilted = Disc::new(
            DVec3::ZERO,
            DVec3::new(0.0, 1.0, 1.0),
            2.0,
            0.0,
            &Transform::IDENTITY,
        );
        let b = tilted.bounds();
        let reach = 2.0 * std::f32::consts::FRAC_1_SQRT_2;
        assert!(
            (b.max - Vec3::new(2.0, reach, reach)).abs().max_element() < 1e-5,
            "{b:?}"
        );
    }

    #[test]
    fn spawned_rays_never_rehit_the_disc() {
        let mut rng = Pcg32::new(5, 6);
        for exponent in [-4i32, 0, 4] {
            let scale = 10f64.powi(exponent);
            for transform in [Transform::IDENTITY, skewed_transform(scale)] {
                let (center, radius) = if transform.is_identity() {
                    (DVec3::new(3.0, -2.0, 5.0) * scale, scale)
                } else {
                    (DVec3::new(0.1, 0.2, -0.1), 1.0)
                };
                let disc = Disc::new(
                    center,
                    DVec3::new(0.2, 1.0, 0.3),
                    radius,
                    0.3 * radius,
                    &transform,
                );
                let bounds = disc.bounds();
                let target_center = bounds.centroid();
                let extent = bounds.extent().max_element();
                let mut hits = 0;
                for _ in 0..400 {
                    let target = target_center
                        + (Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) - 0.5)
                            * extent;
                    let origin = target_center
                        + (Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) - 0.5)
                            .normalize_or(Vec3::Y)
                            * 10.0
                            * extent;
                    let ray = Ray::new(origin, (target - origin).normalize());
                    let Some(c) = disc.intersect(&ray, f32::INFINITY) else {
                        continue;
                    };
                    hits += 1;
                    let hit = disc.surface(&ray, &c);
                    assert!(contains(&bounds, hit.point));
                    assert!((hit.geometric_normal.length() - 1.0).abs() < 1e-6);
                    let n = hit.geometric_normal;
                    let reflected = ray.direction - 2.0 * ray.direction.dot(n) * n;
                    for direction in [reflected, ray.direction] {
                        let spawned = Ray::spawn(hit.point, hit.point_error.into(), n, direction);
                        assert!(
                            disc.intersect(&spawned, f32::INFINITY).is_none(),
                            "re-hit at scale {scale}"
                        );
                    }
                }
                assert!(hits > 50, "only {hits} hits at scale {scale}");
            }
        }
    }

    #[test]
    fn non_uniform_scale_stretches_the_disc() {
        let transform = Transform::from_world_from_object(glam::DAffine3::from_scale(DVec3::new(
            3.0, 1.0, 1.0,
        )))
        .expect("invertible");
        let disc = Disc::new(DVec3::ZERO, DVec3::new(0.0, 1.0, 1.0), 1.0, 0.0, &transform);
        // Object normal (0, 1, 1)/√2 under the inverse transpose: (0, 1, 1)/√2 still (x is scaled only).
        let ray = Ray::new(
            Vec3::new(2.5, 5.0, 5.0),
            Vec3::new(0.0, -1.0, -1.0).normalize(),
        );
        let c = disc
            .intersect(&ray, f32::INFINITY)
            .expect("stretched along x");
        let hit = disc.surface(&ray, &c);
        assert!((hit.geometric_normal - Vec3::new(0.0, 1.0, 1.0).normalize()).length() < 1e-6);
        assert!((hit.point - Vec3::new(2.5, 0.0, 0.0)).length() < 1e-5);
        let outside = Ray::new(
            Vec3::new(3.5, 5.0, 5.0),
            Vec3::new(0.0, -1.0, -1.0).normalize(),
        );
        assert!(disc.intersect(&outside, f32::INFINITY).is_none());
        let b = disc.bounds();
        assert!(b.max.x >= 3.0 && b.max.x < 3.0001);
    }

    #[test]
    fn uv_is_mitsubas_disk() {
        // Normal +z: the canonical frame is the object's (x, y), as Mitsuba's disk.
        let disc = Disc::new(
            DVec3::new(0.0, 0.0, 1.0),
            DVec3::Z,
            2.0,
            0.0,
            &Transform::IDENTITY,
        );
        for (x, y, u, v) in [
            (1.0, 0.0, 0.5, 0.0),
            (0.0, 1.0, 0.5, 0.25),
            (-2.0, 0.0, 1.0, 0.5),
            (0.0, -1.5, 0.75, 0.75),
        ] {
            let ray = Ray::new(Vec3::new(x, y, 5.0), -Vec3::Z);
            let c = disc.intersect(&ray, f32::INFINITY).expect("hit");
            let hit = disc.surface(&ray, &c);
            assert!(
                (hit.uv - glam::Vec2::new(u, v)).length() < 1e-5,
                "({x}, {y}): {}",
                hit.uv
            );
            // ∂p/∂u is radial, of length radius.
            let radial = Vec3::new(x, y, 0.0).normalize();
            assert!((hit.dpdu - radial * 2.0).length() < 1e-5, "{}", hit.dpdu);
        }
    }

    #[test]
    fn area_sampling_is_uniform_under_affine_maps() {
        let transform = Transform::from_world_from_object(
            glam::DAffine3::from_rotation_x(0.7)
                * glam::DAffine3::from_scale(DVec3::new(3.0, 1.0, 2.0)),
        )
        .expect("invertible");
        let normal = DVec3::new(0.0, 0.6, 0.8);
        for hole in [0.0, 0.5] {
            let disc = Disc::new(DVec3::new(0.3, 0.1, 0.0), normal, 1.0, hole, &transform);
            // Area: the canonical ellipse's area times the transform's area scale on the disc's plane.
            let (u, v) = normal.any_orthonormal_pair();
            let m = transform.world_from_object.matrix3;
            let expected =
                std::f64::consts::PI * (1.0 - hole * hole) * (m * u).cross(m * v).length();
            assert!((disc.area() - expected).abs() < 1e-9 * expected);
            let mut rng = Pcg32::new(8, 1);
            let n = 40_000;
            // Rings of equal area: ρ² in equal steps over [hole², 1].
            let mut rings = [0u32; 4];
            for _ in 0..n {
                let s = disc.sample_area(rng.next_2d());
                assert!((f64::from(s.pdf) - 1.0 / expected).abs() < 1e-5 / expected);
                let local = disc.transform.point_to_object(s.point.as_dvec3());
                assert!(local.z.abs() < 1e-5, "off the plane");
                let rho2 = local.x * local.x + local.y * local.y;
                assert!(rho2 <= 1.0 + 1e-5 && rho2 >= hole * hole - 1e-5);
                assert!((s.uv.x as f64 - rho2.sqrt()).abs() < 1e-4);
                let ring = ((rho2 - hole * hole) / (1.0 - hole * hole) * 4.0) as usize;
                rings[ring.min(3)] += 1;
            }
            for count in rings {
                assert!(
                    (f64::from(count) / f64::from(n) - 0.25).abs() < 0.012,
                    "{rings:?}"
                );
            }
        }
    }
}
