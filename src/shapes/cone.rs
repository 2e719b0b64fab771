//! Truncated cones, POV-Ray 3.7's `cone { base, base_radius, cap, cap_radius [open] }`: the solid whose
//! cross-section at a fraction `f` of the way from `base` to `cap` is a disc of radius
//! `base_radius + f·(cap_radius − base_radius)`, closed by the end discs unless `open`. One radius may be 0 (an
//! apex, with no disc there); equal radii give a cylinder. Solved in double precision in a canonical frame
//! with the base at the origin and the axis along +z.

use glam::DVec3;

use super::axial::{
    BASE_CAP, SIDE, TOP_CAP, axial_parameterisation, canonical_transform, cap_point, hull_bounds,
    keep_nearer, local_ray, plane_crossing, radial_squared_at, world_normal, world_point,
};
use super::{Candidate, Lane16, SurfaceHit};
use crate::math::{Bounds3, Ray, Transform};

/// A cone along canonical z from 0 (radius `base_radius`) to `height` (radius `cap_radius`), mapped to world
/// space.
#[derive(Clone, Debug, PartialEq)]
pub struct Cone {
    /// Radius at the base (object units), ≥ 0.
    pub base_radius: f64,
    /// Radius at the cap (object units), ≥ 0; not both radii 0.
    pub cap_radius: f64,
    /// Length of the axis, `|cap − base|` (object units), > 0.
    pub height: f64,
    /// Change of radius per unit of height, `(cap_radius − base_radius) / height`.
    pub slope: f64,
    /// Whether the end caps are left out.
    pub open: bool,
    /// World from canonical: the object's transform after the frame that puts `base` at 0 and the axis on +z.
    pub transform: Box<Transform>,
}

impl Cone {
    /// The object-space cone from `base` to `cap` under `transform`. The scene loader has checked the values
    /// (`base ≠ cap`, radii ≥ 0 and not both 0; `ShapeDescription::problem` in the scene layer).
    #[must_use]
    pub fn new(
        base: DVec3,
        base_radius: f64,
        cap: DVec3,
        cap_radius: f64,
        open: bool,
        transform: &Transform,
    ) -> Self {
        let axis = cap - base;
        let height = axis.length();
        Self {
            base_radius,
            cap_radius,
            height,
            slope: (cap_radius - base_radius) / height,
            open,
            transform: canonical_transform(base, axis / height, transform),
        }
    }

    /// World-space bounds: the box of the two end discs (exact for the transformed solid), padded.
    #[must_use]
    pub fn bounds(&self) -> Bounds3 {
        hull_bounds(
            &self.transform,
            [(0.0, self.base_radius), (self.height, self.cap_radius)],
        )
    }

    /// Nearest hit with `0 < t < t_max`; the payload records the part (side, base cap, top cap).
    ///
    /// The side is the quadric `x² + y² = ρ(z)²` with `ρ(z) = base_radius + slope·z`. With `u`, `e` the ray's
    /// origin and direction in the cross-section plane and `w` its axial direction, `b′² − ac` equals
    /// `|ρ(o_z)·e − slope·w·u|² − (u×e)²`, formed as a product of a sum and a difference (the cone's
    /// Hearn–Baker form; with slope 0 it is the cylinder's), and the roots as `q/a`, `c/q`. `a` may be 0 or
    /// negative (rays parallel to, or steeper than, the cone's lines); only roots with `0 ≤ z ≤ height` lie on
    /// the cone's nappe, where `ρ ≥ 0`.
    #[inline]
    #[must_use]
    pub fn intersect(&self, ray: &Ray, t_max: f32) -> Option<Candidate> {
        let (origin, direction) = local_ray(&self.transform, ray);
        let t_max = f64::from(t_max);
        let s = self.slope;
        let h = self.height;
        let mut best = None;
        let rho_origin = self.base_radius + s * origin.z;
        let s_w = s * direction.z;
        let a = direction.x * direction.x + direction.y * direction.y - s_w * s_w;
        let half_b = origin.x * direction.x + origin.y * direction.y - rho_origin * s_w;
        let c = origin.x * origin.x + origin.y * origin.y - rho_origin * rho_origin;
        let g_x = rho_origin * direction.x - s_w * origin.x;
        let g_y = rho_origin * direction.y - s_w * origin.y;
        let g = g_x.hypot(g_y);
        let cross = (origin.x * direction.y - origin.y * direction.x).abs();
        let discriminant = (g - cross) * (g + cross);
        if discriminant >= 0.0 {
            let root = discriminant.sqrt();
            let q = if half_b < 0.0 {
                root - half_b
            } else {
                -root - half_b
            };
            for t in [q / a, c / q] {
                if t > 0.0 && t < t_max {
                    let z = origin.z + t * direction.z;
                    if (0.0..=h).contains(&z) {
                        keep_nearer(&mut best, t, SIDE);
                    }
                }
            }
        }
        if !self.open {
            for (plane, radius, part) in [
                (0.0, self.base_radius, BASE_CAP),
                (h, self.cap_radius, TOP_CAP),
            ] {
                if radius > 0.0
                    && let Some(t) = plane_crossing(origin, direction, plane, t_max)
                    && radial_squared_at(origin, direction, t) <= radius * radius
                {
                    keep_nearer(&mut best, t, part);
                }
            }
        }
        let (t, part) = best?;
        let t_rounded = t as f32;
        if t_rounded <= 0.0 {
            return None;
        }
        Some(Candidate {
            t: t_rounded,
            t_precise: t,
            payload: [part, 0.0],
        })
    }

    /// Surface geometry; the point is re-projected onto the part it hit. The side normal is
    /// `(cos φ, sin φ, −slope)/√(1 + slope²)`, outward; at an apex it takes the direction of the point's
    /// (rounded) azimuth.
    #[must_use]
    pub fn surface(&self, ray: &Ray, candidate: &Candidate) -> SurfaceHit {
        let (origin, direction) = local_ray(&self.transform, ray);
        let local = origin + candidate.t_precise * direction;
        let part = candidate.payload[0];
        let (local, object_normal) = if part == SIDE {
            let z = local.z.clamp(0.0, self.height);
            let radius = (self.base_radius + self.slope * z).max(0.0);
            let rho = local.x.hypot(local.y);
            let (cos, sin) = if rho > 0.0 {
                (local.x / rho, local.y / rho)
            } else {
                (1.0, 0.0)
            };
            (
                DVec3::new(cos * radius, sin * radius, z),
                DVec3::new(cos, sin, -self.slope).normalize(),
            )
        } else if part == BASE_CAP {
            (cap_point(local, 0.0, self.base_radius), -DVec3::Z)
        } else {
            (cap_point(local, self.height, self.cap_radius), DVec3::Z)
        };
        let (_, first_error) = world_point(&self.transform, local);
        // Keep the point its spawned rays' reach inside the rims, so they start inside the cone.
        let margin = super::edge_margin(&self.transform, first_error);
        let local = if part == SIDE {
            let z = super::clamp_inside(local.z, 0.0, self.height, margin.z);
            let radius = (self.base_radius + self.slope * z).max(0.0);
            let rho = local.x.hypot(local.y);
            let (cos, sin) = if rho > 0.0 {
                (local.x / rho, local.y / rho)
            } else {
                (1.0, 0.0)
            };
            DVec3::new(cos * radius, sin * radius, z)
        } else {
            let radius = if part == BASE_CAP {
                self.base_radius
            } else {
                self.cap_radius
            };
            let rim = (radius - margin.x.hypot(margin.y)).max(0.0);
            cap_point(local, local.z, rim)
        };
        let (point, point_error) = world_point(&self.transform, local);
        let normal = world_normal(&self.transform, object_normal);
        let (uv, dpdu) = axial_parameterisation(
            &self.transform,
            local,
            part,
            self.height,
            (self.base_radius, self.cap_radius),
        );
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
}

#[cfg(test)]
mod tests {
    use glam::{DAffine3, Vec3};

    use super::*;
    use crate::math::sampling::Pcg32;
    use crate::shapes::Cylinder;
    use crate::shapes::axial::test_support::{chord, skewed_transform, spread};

    const BASE: DVec3 = DVec3::new(0.3, -0.2, 0.1);
    const CAP: DVec3 = DVec3::new(0.3, 1.8, 0.6);

    fn contains(bounds: &Bounds3, p: Vec3) -> bool {
        p.cmpge(bounds.min).all() && p.cmple(bounds.max).all()
    }

    /// Concave inside-ness of the closed solid, object space (positive inside; not a distance on the side).
    fn inside_solid(base: DVec3, r0: f64, cap: DVec3, r1: f64) -> impl Fn(DVec3) -> f64 {
        let axis = (cap - base).normalize();
        let height = (cap - base).length();
        move |p: DVec3| {
            let along = (p - base).dot(axis);
            let rho = (p - base - along * axis).length();
            let radius = r0 + (r1 - r0) * along / height;
            (radius - rho).min(along).min(height - along)
        }
    }

    fn grid(center: DVec3, view: DVec3, half: f64, n: usize) -> Vec<Ray> {
        let view = view.normalize();
        let (u, v) = view.any_orthonormal_pair();
        let mut rays = Vec::new();
        for i in 0..n {
            for j in 0..n {
                let a = (i as f64 / (n - 1) as f64 * 2.0 - 1.0) * half;
                let b = (j as f64 / (n - 1) as f64 * 2.0 - 1.0) * half;
                rays.push(Ray::new(
                    (center - 10.0 * view + a * u + b * v).as_vec3(),
                    view.as_vec3(),
                ));
            }
        }
        rays
    }

    const SHAPES: [(f64, f64); 4] = [(1.0, 0.4), (0.3, 1.2), (1.0, 0.0), (0.0, 0.8)];

    #[test]
    fn discriminant_matches_the_expanded_form() {
        let mut rng = Pcg32::new(1, 1);
        for _ in 0..1000 {
            let mut next = || f64::from(rng.next_f32()) * 4.0 - 2.0;
            let (o, d) = (
                DVec3::new(next(), next(), next()),
                DVec3::new(next(), next(), next()),
            );
            let (r0, s) = (next().abs(), next());
            let rho = r0 + s * o.z;
            let a = d.x * d.x + d.y * d.y - s * s * d.z * d.z;
            let half_b = o.x * d.x + o.y * d.y - rho * s * d.z;
            let c = o.x * o.x + o.y * o.y - rho * rho;
            let g = DVec3::new(rho * d.x - s * d.z * o.x, rho * d.y - s * d.z * o.y, 0.0);
            let cross = o.x * d.y - o.y * d.x;
            let factored = g.length_squared() - cross * cross;
            assert!((factored - (half_b * half_b - a * c)).abs() < 1e-9 * (1.0 + factored.abs()));
        }
    }

    #[test]
    fn closed_silhouette_grids_hit_iff_the_ray_meets_the_solid() {
        let center = 0.5 * (BASE + CAP);
        for (r0, r1) in SHAPES {
            let cone = Cone::new(BASE, r0, CAP, r1, false, &Transform::IDENTITY);
            let bounds = cone.bounds();
            let inside = inside_solid(BASE, r0, CAP, r1);
            for view in [
                DVec3::new(1.0, 0.0, 0.0),
                DVec3::new(0.0, -1.0, -0.25),
                DVec3::new(0.05, 1.0, 0.25),
                DVec3::new(0.3, -0.8, 0.5),
                DVec3::new(-0.7, 0.4, -0.2),
            ] {
                let mut hits = 0;
                for ray in grid(center, view, 2.0, 51) {
                    let hit = cone.intersect(&ray, f32::INFINITY);
                    match chord(&inside, &ray, 20.0, 1e-6) {
                        None => assert!(hit.is_none(), "{ray:?} should miss ({r0}, {r1})"),
                        Some(None) => {}
                        Some(Some((t_in, _))) => {
                            let c =
                                hit.unwrap_or_else(|| panic!("{ray:?} should hit ({r0}, {r1})"));
                            assert!(
                                (c.t_precise - t_in).abs() < 1e-5,
                                "t {} vs {t_in}",
                                c.t_precise
                            );
                            let surface = cone.surface(&ray, &c);
                            assert!(contains(&bounds, surface.point));
                            assert!(inside(surface.point.as_dvec3()).abs() < 1e-5);
                            hits += 1;
                        }
                    }
                }
                assert!(hits > 50, "{hits} hits for view {view}, radii ({r0}, {r1})");
            }
        }
    }

    #[test]
    fn equal_radii_behave_as_the_cylinder() {
        let mut rng = Pcg32::new(9, 9);
        let transform = skewed_transform(1.0);
        for open in [false, true] {
            let cone = Cone::new(BASE, 0.7, CAP, 0.7, open, &transform);
            let cylinder = Cylinder::new(BASE, CAP, 0.7, open, &transform);
            assert_eq!(cone.bounds(), cylinder.bounds());
            let center = cylinder.bounds().centroid();
            let extent = cylinder.bounds().extent().max_element();
            for _ in 0..2000 {
                let origin = center
                    + spread(
                        Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()),
                        2.0 * extent,
                    );
                let target = center
                    + spread(
                        Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()),
                        0.5 * extent,
                    );
                let ray = Ray::new(origin, (target - origin).normalize());
                let (a, b) = (
                    cone.intersect(&ray, f32::INFINITY),
                    cylinder.intersect(&ray, f32::INFINITY),
                );
                assert_eq!(a.is_some(), b.is_some(), "{ray:?}");
                if let (Some(a), Some(b)) = (a, b) {
                    assert!((a.t_precise - b.t_precise).abs() < 1e-9 * (1.0 + b.t_precise));
                    assert_eq!(a.payload, b.payload);
                    let (p, q) = (cone.surface(&ray, &a), cylinder.surface(&ray, &b));
                    assert!((p.point - q.point).length() < 1e-5);
                    assert!((p.geometric_normal - q.geometric_normal).length() < 1e-5);
                }
            }
        }
    }

    #[test]
    fn swapping_the_ends_describes_the_same_cone() {
        let mut rng = Pcg32::new(2, 9);
        for (r0, r1) in SHAPES {
            let forward = Cone::new(BASE, r0, CAP, r1, false, &Transform::IDENTITY);
            let backward = Cone::new(CAP, r1, BASE, r0, false, &Transform::IDENTITY);
            for _ in 0..1000 {
                let origin = spread(
                    Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()),
                    4.0,
                );
                let target = spread(
                    Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()),
                    1.0,
                ) + Vec3::Y;
                let ray = Ray::new(origin, (target - origin).normalize());
                let (a, b) = (
                    forward.intersect(&ray, f32::INFINITY),
                    backward.intersect(&ray, f32::INFINITY),
                );
                match (a, b) {
                    (Some(a), Some(b)) => {
                        assert!((a.t_precise - b.t_precise).abs() < 1e-9);
                        let (p, q) = (forward.surface(&ray, &a), backward.surface(&ray, &b));
                        assert!((p.geometric_normal - q.geometric_normal).length() < 1e-5);
                    }
                    (None, None) => {}
                    // Only a ray grazing an edge may be decided differently.
                    _ => panic!("the two descriptions disagree on {ray:?}"),
                }
            }
        }
    }

    #[test]
    fn rays_along_the_axis_hit_the_caps_and_the_apex() {
        // Narrowing upwards from radius 1 at y = 0 to 0.5 at y = 2.
        let cone = Cone::new(
            DVec3::ZERO,
            1.0,
            DVec3::new(0.0, 2.0, 0.0),
            0.5,
            false,
            &Transform::IDENTITY,
        );
        let down = Ray::new(Vec3::new(0.3, 5.0, 0.1), -Vec3::Y);
        let c = cone.intersect(&down, f32::INFINITY).expect("top cap");
        assert_eq!(c.t, 3.0);
        assert_eq!(cone.surface(&down, &c).geometric_normal, Vec3::Y);
        let up = Ray::new(Vec3::new(0.3, -1.0, 0.1), Vec3::Y);
        let c = cone.intersect(&up, f32::INFINITY).expect("base cap");
        assert_eq!(c.t, 1.0);
        assert_eq!(cone.surface(&up, &c).geometric_normal, -Vec3::Y);
        // Outside the top disc but inside the base disc: down onto the sloping side at radius 0.8 (y = 0.8),
        // whose outward normal leans up.
        let slope = Ray::new(Vec3::new(0.8, 5.0, 0.0), -Vec3::Y);
        let c = cone.intersect(&slope, f32::INFINITY).expect("side");
        assert!((c.t_precise - 4.2).abs() < 1e-6, "{}", c.t_precise);
        let hit = cone.surface(&slope, &c);
        assert!((hit.geometric_normal - Vec3::new(4.0, 1.0, 0.0).normalize()).length() < 1e-6);
        // Open: the same vertical rays go through both mouths, except the one on the slope.
        let open = Cone::new(
            DVec3::ZERO,
            1.0,
            DVec3::new(0.0, 2.0, 0.0),
            0.5,
            true,
            &Transform::IDENTITY,
        );
        assert!(open.intersect(&down, f32::INFINITY).is_none());
        assert!(open.intersect(&slope, f32::INFINITY).is_some());
        // A pointed cone: the ray down the axis meets the apex, the tip of the surface.
        let pointed = Cone::new(
            DVec3::ZERO,
            1.0,
            DVec3::new(0.0, 2.0, 0.0),
            0.0,
            false,
            &Transform::IDENTITY,
        );
        let apex = Ray::new(Vec3::new(0.0, 5.0, 0.0), -Vec3::Y);
        let c = pointed.intersect(&apex, f32::INFINITY).expect("apex");
        assert!((c.t_precise - 3.0).abs() < 1e-6);
        let hit = pointed.surface(&apex, &c);
        assert!(hit.point.is_finite() && (hit.geometric_normal.length() - 1.0).abs() < 1e-6);
        // And from below it meets the base disc, from inside the apex.
        let c = pointed
            .intersect(&Ray::new(Vec3::new(0.0, 1.0, 0.0), Vec3::Y), f32::INFINITY)
            .expect("tip");
        assert!((c.t_precise - 1.0).abs() < 1e-6);
    }

    #[test]
    fn a_ray_into_an_open_mouth_hits_the_inside_wall() {
        // Widening upwards: radius 0.5 at y = 0, 1 at y = 2.
        let open = Cone::new(
            DVec3::ZERO,
            0.5,
            DVec3::new(0.0, 2.0, 0.0),
            1.0,
            true,
            &Transform::IDENTITY,
        );
        // Aim at the far wall at y = 1 (radius 0.75) from above the mouth.
        let target = Vec3::new(0.75, 1.0, 0.0);
        let origin = Vec3::new(-1.0, 4.0, 0.0);
        let ray = Ray::new(origin, (target - origin).normalize());
        let c = open.intersect(&ray, f32::INFINITY).expect("inside wall");
        assert_eq!(c.payload[0], SIDE);
        let hit = open.surface(&ray, &c);
        assert!((hit.point - target).length() < 1e-5);
        assert!(
            hit.geometric_normal.dot(ray.direction) > 0.0,
            "seen from inside"
        );
        // Outward normal of a cone widening upwards leans down.
        assert!((hit.geometric_normal - Vec3::new(4.0, -1.0, 0.0).normalize()).length() < 1e-5);
    }

    #[test]
    fn normals_are_unit_and_outward_and_inside_rays_exit() {
        let mut rng = Pcg32::new(3, 5);
        for (r0, r1) in SHAPES {
            for transform in [Transform::IDENTITY, skewed_transform(1.0)] {
                let cone = Cone::new(BASE, r0, CAP, r1, false, &transform);
                let inside = inside_solid(BASE, r0, CAP, r1);
                let inside_world = |p: Vec3| inside(transform.point_to_object(p.as_dvec3()));
                let bounds = cone.bounds();
                let extent = bounds.extent().max_element();
                let axis = (CAP - BASE).normalize();
                let height = (CAP - BASE).length();
                for _ in 0..1500 {
                    let u = Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32());
                    let w = Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32());
                    let from_inside = rng.next_f32() < 0.3;
                    // Inside: a point on the axis between 20 % and 80 % of the height.
                    let axis_point = BASE + (CAP - BASE) * (0.2 + 0.6 * f64::from(u.x));
                    let origin = if from_inside {
                        transform.point_to_world(axis_point).as_vec3()
                    } else {
                        bounds.centroid() + spread(u, 1.0).normalize_or(Vec3::X) * 4.0 * extent
                    };
                    let target = bounds.centroid() + spread(w, 0.5 * extent);
                    let ray = Ray::new(origin, (target - origin).normalize_or(Vec3::X));
                    let Some(c) = cone.intersect(&ray, f32::INFINITY) else {
                        assert!(!from_inside, "a ray from inside must leave");
                        continue;
                    };
                    let hit = cone.surface(&ray, &c);
                    let n = hit.geometric_normal;
                    assert!((n.length() - 1.0).abs() < 1e-6);
                    assert!(contains(&bounds, hit.point));
                    assert!(inside_world(hit.point).abs() < 1e-5);
                    if from_inside {
                        assert!(n.dot(ray.direction) > 0.0, "exits along the outward normal");
                    }
                    let step = 1e-3 * extent;
                    let local = transform.point_to_object(hit.point.as_dvec3()) - BASE;
                    let along = local.dot(axis);
                    let margin = 20.0 * f64::from(step);
                    let near_rim = along.abs() < margin || (along - height).abs() < margin;
                    if !near_rim {
                        assert!(inside_world(hit.point + step * n) < 0.0, "({r0}, {r1})");
                        assert!(inside_world(hit.point - step * n) > 0.0, "({r0}, {r1})");
                    }
                }
            }
        }
    }

    #[test]
    fn spawned_rays_never_rehit_their_cone() {
        let mut rng = Pcg32::new(7, 9);
        for exponent in [-4i32, 0, 4] {
            let scale = 10f64.powi(exponent);
            for (r0, r1) in SHAPES {
                for skewed in [false, true] {
                    let (transform, base, cap, r0, r1) = if skewed {
                        (skewed_transform(scale), BASE, CAP, r0, r1)
                    } else {
                        let shift = DVec3::new(3.0, -2.0, 5.0);
                        (
                            Transform::IDENTITY,
                            (BASE + shift) * scale,
                            (CAP + shift) * scale,
                            r0 * scale,
                            r1 * scale,
                        )
                    };
                    let cone = Cone::new(base, r0, cap, r1, false, &transform);
                    let inside = inside_solid(base, r0, cap, r1);
                    let inside_world = |p: DVec3| inside(transform.point_to_object(p));
                    let bounds = cone.bounds();
                    let center = bounds.centroid();
                    let extent = bounds.extent().max_element();
                    let mut hits = 0;
                    for _ in 0..200 {
                        let target = center
                            + spread(
                                Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()),
                                0.3 * extent,
                            );
                        let origin = center
                            + spread(
                                Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()),
                                1.0,
                            )
                            .normalize_or(Vec3::X)
                                * 5.0
                                * extent;
                        let ray = Ray::new(origin, (target - origin).normalize());
                        let Some(c) = cone.intersect(&ray, f32::INFINITY) else {
                            continue;
                        };
                        hits += 1;
                        let hit = cone.surface(&ray, &c);
                        let n = hit.geometric_normal;
                        assert!(contains(&bounds, hit.point));
                        let reflected = ray.direction - 2.0 * ray.direction.dot(n) * n;
                        let spawned = Ray::spawn(hit.point, hit.point_error.into(), n, reflected);
                        assert!(
                            cone.intersect(&spawned, f32::INFINITY).is_none(),
                            "reflected ray re-hit at scale {scale}, radii ({r0}, {r1})"
                        );
                        let spawned =
                            Ray::spawn(hit.point, hit.point_error.into(), n, ray.direction);
                        let next = cone
                            .intersect(&spawned, f32::INFINITY)
                            .expect("the far side");
                        let radius = r0.max(r1);
                        if let Some(Some((_, t_out))) = chord(
                            inside_world,
                            &spawned,
                            3.0 * f64::from(extent),
                            1e-9 * radius,
                        ) {
                            assert!(
                                (next.t_precise - t_out).abs() < 1e-4 * f64::from(extent),
                                "far side at {} instead of {t_out}, scale {scale}",
                                next.t_precise
                            );
                        }
                    }
                    assert!(hits > 20, "{hits} hits at scale {scale}");
                }
            }
        }
    }

    #[test]
    fn non_uniform_scale_instance() {
        // A cone along z under a stretch of 2 along x: elliptic cross-sections.
        let transform =
            Transform::from_world_from_object(DAffine3::from_scale(DVec3::new(2.0, 1.0, 1.0)))
                .expect("invertible");
        let cone = Cone::new(DVec3::ZERO, 1.0, DVec3::Z, 0.0, false, &transform);
        // At z = 0.5 the object radius is 0.5: world x reaches 1.
        let ray = Ray::new(Vec3::new(10.0, 0.0, 0.5), -Vec3::X);
        let c = cone.intersect(&ray, f32::INFINITY).expect("hit");
        assert!((c.t_precise - 9.0).abs() < 1e-6);
        let hit = cone.surface(&ray, &c);
        // Object normal (1, 0, 1)/√2; the inverse transpose halves x: (0.5, 0, 1).
        assert!((hit.geometric_normal - Vec3::new(0.5, 0.0, 1.0).normalize()).length() < 1e-6);
        let b = cone.bounds();
        assert!((b.max - Vec3::new(2.0, 1.0, 1.0)).abs().max_element() < 1e-5);
        assert!((b.min - Vec3::new(-2.0, -1.0, 0.0)).abs().max_element() < 1e-5);
    }

    #[test]
    fn small_distant_cone_keeps_its_silhouette_and_its_offsets() {
        // Seen from the origin at 10⁴ times its size (the hard case for a naive discriminant).
        let mut rng = Pcg32::new(21, 22);
        for radius in [1.0, 0.1] {
            let base = DVec3::new(0.3, -0.2, 1e4);
            let cap = base + DVec3::new(0.5, 2.0, 0.3) * radius;
            let shape = Cone::new(base, radius, cap, 0.4 * radius, false, &Transform::IDENTITY);
            let inside = inside_solid(base, radius, cap, 0.4 * radius);
            let bounds = shape.bounds();
            let (mut hits, mut misses) = (0, 0);
            for _ in 0..3000 {
                let target = bounds.centroid()
                    + spread(
                        Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()),
                        2.0 * radius as f32,
                    );
                let ray = Ray::new(Vec3::ZERO, target.normalize());
                let hit = shape.intersect(&ray, f32::INFINITY);
                match chord(&inside, &ray, 2e4, 1e-6 * radius) {
                    None => {
                        assert!(hit.is_none(), "{ray:?} should miss");
                        misses += 1;
                    }
                    Some(None) => {}
                    Some(Some((t_in, _))) => {
                        let c = hit.unwrap_or_else(|| panic!("{ray:?} should hit"));
                        assert!(
                            (c.t_precise - t_in).abs() < 1e-6 * radius,
                            "t {} vs {t_in}",
                            c.t_precise
                        );
                        let surface = shape.surface(&ray, &c);
                        assert!(contains(&bounds, surface.point));
                        let n = surface.geometric_normal;
                        let reflected = ray.direction - 2.0 * ray.direction.dot(n) * n;
                        let spawned =
                            Ray::spawn(surface.point, surface.point_error.into(), n, reflected);
                        assert!(
                            shape.intersect(&spawned, f32::INFINITY).is_none(),
                            "re-hit, radius {radius}"
                        );
                        hits += 1;
                    }
                }
            }
            assert!(hits > 300 && misses > 300, "{hits} hits, {misses} misses");
        }
    }

    #[test]
    fn degenerate_rays_give_no_nan() {
        let cone = Cone::new(DVec3::ZERO, 1.0, DVec3::Z, 0.0, false, &Transform::IDENTITY);
        let rays = [
            Ray::new(Vec3::new(0.0, 0.0, 1.0), Vec3::Z), // from the apex, outward
            Ray::new(Vec3::new(0.0, 0.0, 1.0), -Vec3::Z), // from the apex, down the axis
            Ray::new(Vec3::new(1.0, 0.0, 0.0), Vec3::new(-1.0, 0.0, 1.0)), // along a generator line
            Ray::new(Vec3::new(2.0, 0.0, -1.0), Vec3::new(-1.0, 0.0, 1.0)), // parallel to one
            Ray::new(Vec3::new(0.5, 0.0, 0.5), Vec3::Y), // tangent on the side
            Ray::new(Vec3::new(2.0, 0.0, 0.5), Vec3::ZERO), // no direction
        ];
        for ray in rays {
            if let Some(c) = cone.intersect(&ray, f32::INFINITY) {
                assert!(c.t_precise.is_finite() && c.t > 0.0, "{ray:?}");
                let hit = cone.surface(&ray, &c);
                assert!(
                    hit.point.is_finite() && hit.geometric_normal.is_finite(),
                    "{ray:?}"
                );
            }
        }
    }
}
