//! Right circular cylinders, POV-Ray 3.7's `cylinder { base, cap, radius [open] }`: the points within `radius`
//! of the segment from `base` to `cap`, closed by the two end discs unless `open`. Under a transform that is
//! not a similarity the cross-section becomes an ellipse. Solved in double precision in a canonical frame with
//! the base at the origin and the axis along +z.

use glam::DVec3;

use super::axial::{
    BASE_CAP, SIDE, TOP_CAP, axial_parameterisation, canonical_transform, cap_point, hull_bounds,
    keep_nearer, local_ray, plane_crossing, radial_squared_at, world_normal, world_point,
};
use super::{Candidate, Lane16, SurfaceHit};
use crate::math::{Bounds3, Ray, Transform};

/// A cylinder of `radius` along canonical z from 0 to `height`, mapped to world space.
#[derive(Clone, Debug, PartialEq)]
pub struct Cylinder {
    /// Radius (object units), > 0.
    pub radius: f64,
    /// Length of the axis, `|cap − base|` (object units), > 0.
    pub height: f64,
    /// Whether the end caps are left out.
    pub open: bool,
    /// World from canonical: the object's transform after the frame that puts `base` at 0 and the axis on +z.
    pub transform: Box<Transform>,
}

impl Cylinder {
    /// The object-space cylinder from `base` to `cap` under `transform`. The scene loader has checked the values
    /// (`base ≠ cap`, `radius > 0`; `ShapeDescription::problem` in the scene layer).
    #[must_use]
    pub fn new(base: DVec3, cap: DVec3, radius: f64, open: bool, transform: &Transform) -> Self {
        let axis = cap - base;
        let height = axis.length();
        Self {
            radius,
            height,
            open,
            transform: canonical_transform(base, axis / height, transform),
        }
    }

    /// World-space bounds: the box of the two end discs (exact for the transformed solid), padded.
    #[must_use]
    pub fn bounds(&self) -> Bounds3 {
        hull_bounds(
            &self.transform,
            [(0.0, self.radius), (self.height, self.radius)],
        )
    }

    /// Nearest hit with `0 < t < t_max`; the payload records the part (side, base cap, top cap).
    ///
    /// The side solves `a·t² + 2b′·t + c = 0` in the cross-section plane with the discriminant formed as
    /// `(r√a − |o×d|)(r√a + |o×d|)`, the two-dimensional Hearn–Baker form pbrt-v4's `Cylinder` uses (no
    /// cancellation of `b′² − ac`), and the roots as `q/a`, `c/q` (Numerical Recipes).
    #[inline]
    #[must_use]
    pub fn intersect(&self, ray: &Ray, t_max: f32) -> Option<Candidate> {
        let (origin, direction) = local_ray(&self.transform, ray);
        let t_max = f64::from(t_max);
        let r = self.radius;
        let h = self.height;
        let mut best = None;
        let a = direction.x * direction.x + direction.y * direction.y;
        if a > 0.0 {
            let half_b = origin.x * direction.x + origin.y * direction.y;
            let c = origin.x * origin.x + origin.y * origin.y - r * r;
            let cross = (origin.x * direction.y - origin.y * direction.x).abs();
            let reach = r * a.sqrt();
            let discriminant = (reach - cross) * (reach + cross);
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
        }
        if !self.open {
            for (plane, part) in [(0.0, BASE_CAP), (h, TOP_CAP)] {
                if let Some(t) = plane_crossing(origin, direction, plane, t_max)
                    && radial_squared_at(origin, direction, t) <= r * r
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

    /// Surface geometry; the point is re-projected onto the part it hit.
    #[must_use]
    pub fn surface(&self, ray: &Ray, candidate: &Candidate) -> SurfaceHit {
        let (origin, direction) = local_ray(&self.transform, ray);
        let local = origin + candidate.t_precise * direction;
        let part = candidate.payload[0];
        let (local, object_normal) = if part == SIDE {
            let rho = local.x.hypot(local.y);
            let (cos, sin) = if rho > 0.0 {
                (local.x / rho, local.y / rho)
            } else {
                (1.0, 0.0)
            };
            (
                DVec3::new(
                    cos * self.radius,
                    sin * self.radius,
                    local.z.clamp(0.0, self.height),
                ),
                DVec3::new(cos, sin, 0.0),
            )
        } else if part == BASE_CAP {
            (cap_point(local, 0.0, self.radius), -DVec3::Z)
        } else {
            (cap_point(local, self.height, self.radius), DVec3::Z)
        };
        let (_, first_error) = world_point(&self.transform, local);
        // Keep the point its spawned rays' reach inside the rim, so they start inside the cylinder.
        let margin = super::edge_margin(&self.transform, first_error);
        let local = if part == SIDE {
            DVec3::new(
                local.x,
                local.y,
                super::clamp_inside(local.z, 0.0, self.height, margin.z),
            )
        } else {
            let rim = (self.radius - margin.x.hypot(margin.y)).max(0.0);
            cap_point(local, local.z, rim)
        };
        let (point, point_error) = world_point(&self.transform, local);
        let normal = world_normal(&self.transform, object_normal);
        let (uv, dpdu) = axial_parameterisation(
            &self.transform,
            local,
            part,
            self.height,
            (self.radius, self.radius),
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
    use crate::shapes::axial::test_support::{chord, skewed_transform, spread};

    const BASE: DVec3 = DVec3::new(0.3, -0.2, 0.1);
    const CAP: DVec3 = DVec3::new(0.3, 1.8, 0.6);

    fn contains(bounds: &Bounds3, p: Vec3) -> bool {
        p.cmpge(bounds.min).all() && p.cmple(bounds.max).all()
    }

    /// Concave inside-ness of the closed solid (positive inside), object space: the least of the distance
    /// inside the side and inside each end plane.
    fn inside_solid(base: DVec3, cap: DVec3, radius: f64) -> impl Fn(DVec3) -> f64 {
        let axis = (cap - base).normalize();
        let height = (cap - base).length();
        move |p: DVec3| {
            let along = (p - base).dot(axis);
            let rho = (p - base - along * axis).length();
            (radius - rho).min(along).min(height - along)
        }
    }

    /// Inside-ness of the infinite cylinder (the side alone).
    fn inside_side(base: DVec3, cap: DVec3, radius: f64) -> impl Fn(DVec3) -> f64 {
        let axis = (cap - base).normalize();
        move |p: DVec3| radius - (p - base - (p - base).dot(axis) * axis).length()
    }

    fn views() -> [DVec3; 5] {
        [
            DVec3::new(1.0, 0.0, 0.0),
            DVec3::new(0.0, -1.0, -0.25),
            DVec3::new(0.3, -0.8, 0.5),
            DVec3::new(-0.7, 0.4, -0.2),
            DVec3::new(0.05, 1.0, 0.25),
        ]
    }

    /// Orthographic rays over a square of half-size `half` around `center`, looking along `view`.
    fn grid(center: DVec3, view: DVec3, half: f64, n: usize) -> Vec<Ray> {
        let view = view.normalize();
        let (u, v) = view.any_orthonormal_pair();
        let mut rays = Vec::new();
        for i in 0..n {
            for j in 0..n {
                let a = (i as f64 / (n - 1) as f64 * 2.0 - 1.0) * half;
                let b = (j as f64 / (n - 1) as f64 * 2.0 - 1.0) * half;
                let origin = center - 10.0 * view + a * u + b * v;
                rays.push(Ray::new(origin.as_vec3(), view.as_vec3()));
            }
        }
        rays
    }

    #[test]
    fn closed_silhouette_grids_hit_iff_the_ray_meets_the_solid() {
        for radius in [0.5, 1.5] {
            let cylinder = Cylinder::new(BASE, CAP, radius, false, &Transform::IDENTITY);
            let bounds = cylinder.bounds();
            let inside = inside_solid(BASE, CAP, radius);
            let center = 0.5 * (BASE + CAP);
            for view in views() {
                let mut hits = 0;
                for ray in grid(center, view, 2.0, 51) {
                    let reference = chord(&inside, &ray, 20.0, 1e-6);
                    let hit = cylinder.intersect(&ray, f32::INFINITY);
                    match reference {
                        None => assert!(hit.is_none(), "{ray:?} should miss"),
                        Some(None) => {}
                        Some(Some((t_in, _))) => {
                            let c = hit.unwrap_or_else(|| panic!("{ray:?} should hit"));
                            assert!(
                                (c.t_precise - t_in).abs() < 1e-6,
                                "t {} vs {t_in}",
                                c.t_precise
                            );
                            let surface = cylinder.surface(&ray, &c);
                            assert!(contains(&bounds, surface.point));
                            assert!(inside(surface.point.as_dvec3()).abs() < 1e-6);
                            hits += 1;
                        }
                    }
                }
                assert!(hits > 100, "{hits} hits for view {view}");
            }
        }
    }

    #[test]
    fn open_cylinder_is_hit_where_a_ray_crosses_the_wall_between_the_ends() {
        let radius = 0.8;
        let cylinder = Cylinder::new(BASE, CAP, radius, true, &Transform::IDENTITY);
        let side = inside_side(BASE, CAP, radius);
        let axis = (CAP - BASE).normalize();
        let height = (CAP - BASE).length();
        let center = 0.5 * (BASE + CAP);
        for view in views() {
            for ray in grid(center, view, 2.0, 41) {
                let hit = cylinder.intersect(&ray, f32::INFINITY);
                match chord(&side, &ray, 20.0, 1e-6) {
                    None => assert!(hit.is_none()),
                    Some(None) => {}
                    Some(Some((t_in, t_out))) => {
                        let o = ray.origin.as_dvec3();
                        let d = ray.direction.as_dvec3();
                        let along = |t: f64| (o + t * d - BASE).dot(axis);
                        let between = |t: f64| {
                            let z = along(t);
                            if z > 1e-6 && z < height - 1e-6 {
                                Some(true)
                            } else if z < -1e-6 || z > height + 1e-6 {
                                Some(false)
                            } else {
                                None
                            }
                        };
                        let (enter, exit) = (between(t_in), between(t_out));
                        if enter == Some(true) {
                            let c = hit.expect("enters through the wall");
                            assert!((c.t_precise - t_in).abs() < 1e-6);
                        } else if enter == Some(false) && exit == Some(true) {
                            let c = hit.expect("leaves through the wall");
                            assert!((c.t_precise - t_out).abs() < 1e-6);
                            // Seen from inside: the outward normal faces away from the ray.
                            let surface = cylinder.surface(&ray, &c);
                            assert!(surface.geometric_normal.dot(ray.direction) > 0.0);
                        } else if enter == Some(false) && exit == Some(false) {
                            assert!(hit.is_none(), "passes through both mouths");
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn rays_along_the_axis_hit_the_caps_unless_open() {
        let closed = Cylinder::new(
            DVec3::ZERO,
            DVec3::new(0.0, 2.0, 0.0),
            1.0,
            false,
            &Transform::IDENTITY,
        );
        let open = Cylinder::new(
            DVec3::ZERO,
            DVec3::new(0.0, 2.0, 0.0),
            1.0,
            true,
            &Transform::IDENTITY,
        );
        for x in [0.0f32, 0.5, -0.9] {
            let down = Ray::new(Vec3::new(x, 5.0, 0.1), -Vec3::Y);
            let c = closed.intersect(&down, f32::INFINITY).expect("top cap");
            assert_eq!(c.t, 3.0);
            let hit = closed.surface(&down, &c);
            assert_eq!(hit.geometric_normal, Vec3::Y);
            assert!((hit.point - Vec3::new(x, 2.0, 0.1)).length() < 1e-6);
            let up = Ray::new(Vec3::new(x, -1.0, 0.1), Vec3::Y);
            let c = closed.intersect(&up, f32::INFINITY).expect("base cap");
            assert_eq!(c.t, 1.0);
            assert_eq!(closed.surface(&up, &c).geometric_normal, -Vec3::Y);
            // Inside, along the axis: the cap ahead, facing along the ray.
            let inside = Ray::new(Vec3::new(x, 0.5, 0.1), Vec3::Y);
            let c = closed
                .intersect(&inside, f32::INFINITY)
                .expect("from inside");
            assert_eq!(c.t, 1.5);
            assert_eq!(closed.surface(&inside, &c).geometric_normal, Vec3::Y);
            // Open: a ray parallel to the wall passes through both mouths.
            assert!(open.intersect(&down, f32::INFINITY).is_none());
            assert!(open.intersect(&inside, f32::INFINITY).is_none());
        }
    }

    #[test]
    fn a_ray_into_an_open_mouth_hits_the_inside_wall() {
        let open = Cylinder::new(
            DVec3::ZERO,
            DVec3::new(0.0, 2.0, 0.0),
            1.0,
            true,
            &Transform::IDENTITY,
        );
        let closed = Cylinder::new(
            DVec3::ZERO,
            DVec3::new(0.0, 2.0, 0.0),
            1.0,
            false,
            &Transform::IDENTITY,
        );
        // From above the mouth, slanting to cross the axis and meet the far wall at x = 1, y = 1.
        let origin = Vec3::new(-1.0, 5.0, 0.0);
        let direction = (Vec3::new(1.0, 1.0, 0.0) - origin).normalize();
        let ray = Ray::new(origin, direction);
        let c = open.intersect(&ray, f32::INFINITY).expect("inside wall");
        let hit = open.surface(&ray, &c);
        assert!(
            (hit.point - Vec3::new(1.0, 1.0, 0.0)).length() < 1e-5,
            "{:?}",
            hit.point
        );
        assert!((hit.geometric_normal - Vec3::X).length() < 1e-6);
        assert!(
            hit.geometric_normal.dot(ray.direction) > 0.0,
            "seen from inside"
        );
        // Closed, the same ray stops at the top cap first.
        let c = closed.intersect(&ray, f32::INFINITY).expect("cap");
        assert_eq!(c.payload[0], TOP_CAP);
        assert!((closed.surface(&ray, &c).point.y - 2.0).abs() < 1e-6);
    }

    #[test]
    fn normals_are_unit_and_outward_and_inside_rays_exit() {
        let mut rng = Pcg32::new(3, 4);
        for transform in [Transform::IDENTITY, skewed_transform(1.0)] {
            let cylinder = Cylinder::new(BASE, CAP, 0.7, false, &transform);
            let inside = inside_solid(BASE, CAP, 0.7);
            let inside_world = |p: Vec3| inside(transform.point_to_object(p.as_dvec3()));
            let bounds = cylinder.bounds();
            let center = transform.point_to_world(0.5 * (BASE + CAP)).as_vec3();
            let extent = bounds.extent().max_element();
            for _ in 0..2000 {
                let u = Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32());
                let w = Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32());
                let from_inside = rng.next_f32() < 0.3;
                let origin = if from_inside {
                    transform.point_to_world_f32(
                        (BASE + (CAP - BASE) * (0.2 + 0.6 * f64::from(u.x))).as_vec3()
                            + spread(w, 0.2),
                    )
                } else {
                    center + spread(u, 1.0).normalize_or(Vec3::X) * 4.0 * extent
                };
                let target = center + spread(w, 0.5 * extent);
                let ray = Ray::new(origin, (target - origin).normalize_or(Vec3::X));
                let Some(c) = cylinder.intersect(&ray, f32::INFINITY) else {
                    assert!(!from_inside, "a ray from inside must leave");
                    continue;
                };
                let hit = cylinder.surface(&ray, &c);
                let n = hit.geometric_normal;
                assert!((n.length() - 1.0).abs() < 1e-6);
                assert!(contains(&bounds, hit.point));
                assert!(inside_world(hit.point).abs() < 1e-5);
                if from_inside {
                    assert!(n.dot(ray.direction) > 0.0, "exits along the outward normal");
                }
                // Outward: a step along n leaves the solid, a step against it enters (away from the rims).
                let step = 1e-3 * extent;
                let local = transform.point_to_object(hit.point.as_dvec3()) - BASE;
                let along = local.dot((CAP - BASE).normalize());
                let rho = (local - along * (CAP - BASE).normalize()).length();
                let near_rim = (rho - 0.7).abs() < 20.0 * f64::from(step)
                    && (along.abs() < 20.0 * f64::from(step)
                        || (along - (CAP - BASE).length()).abs() < 20.0 * f64::from(step));
                if !near_rim {
                    assert!(inside_world(hit.point + step * n) < 0.0);
                    assert!(inside_world(hit.point - step * n) > 0.0);
                }
            }
        }
    }

    #[test]
    fn spawned_rays_never_rehit_their_cylinder() {
        let mut rng = Pcg32::new(7, 8);
        for exponent in [-4i32, 0, 4] {
            let scale = 10f64.powi(exponent);
            for skewed in [false, true] {
                let (transform, base, cap, radius) = if skewed {
                    (skewed_transform(scale), BASE, CAP, 0.6)
                } else {
                    (
                        Transform::IDENTITY,
                        (BASE + DVec3::new(3.0, -2.0, 5.0)) * scale,
                        (CAP + DVec3::new(3.0, -2.0, 5.0)) * scale,
                        0.6 * scale,
                    )
                };
                for open in [false, true] {
                    let cylinder = Cylinder::new(base, cap, radius, open, &transform);
                    let inside = inside_solid(base, cap, radius);
                    let bounds = cylinder.bounds();
                    let center = bounds.centroid();
                    let extent = bounds.extent().max_element();
                    let mut hits = 0;
                    for _ in 0..300 {
                        let target = center
                            + spread(
                                Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()),
                                0.4 * extent,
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
                        let Some(c) = cylinder.intersect(&ray, f32::INFINITY) else {
                            continue;
                        };
                        let hit = cylinder.surface(&ray, &c);
                        let n = hit.geometric_normal;
                        if n.dot(ray.direction) >= 0.0 {
                            continue; // an open cylinder's inside wall
                        }
                        hits += 1;
                        assert!(contains(&bounds, hit.point));
                        // Reflected off the outside of a convex solid (or wall): nothing more to hit.
                        let reflected = ray.direction - 2.0 * ray.direction.dot(n) * n;
                        let spawned = Ray::spawn(hit.point, hit.point_error.into(), n, reflected);
                        assert!(
                            cylinder.intersect(&spawned, f32::INFINITY).is_none(),
                            "reflected ray re-hit at scale {scale}, open {open}"
                        );
                        // Transmitted: the next hit is the far side, never the entry point.
                        let spawned =
                            Ray::spawn(hit.point, hit.point_error.into(), n, ray.direction);
                        let next = cylinder.intersect(&spawned, f32::INFINITY);
                        if open {
                            if let Some(next) = next {
                                let far = cylinder.surface(&spawned, &next);
                                assert!(
                                    (far.point - hit.point).length()
                                        > 100.0 * hit.point_error.length()
                                );
                            }
                        } else {
                            let next = next.expect("the far side");
                            let inside_world = |p: DVec3| inside(transform.point_to_object(p));
                            let reference = chord(
                                inside_world,
                                &spawned,
                                3.0 * f64::from(extent),
                                1e-9 * radius,
                            );
                            if let Some(Some((_, t_out))) = reference {
                                assert!(
                                    (next.t_precise - t_out).abs() < 1e-4 * f64::from(extent),
                                    "far side at {} instead of {t_out}, scale {scale}",
                                    next.t_precise
                                );
                            }
                        }
                    }
                    assert!(hits > 40, "{hits} hits at scale {scale}");
                }
            }
        }
    }

    #[test]
    fn non_uniform_scale_gives_an_elliptic_cylinder() {
        let transform =
            Transform::from_world_from_object(DAffine3::from_scale(DVec3::new(2.0, 1.0, 1.0)))
                .expect("invertible");
        let cylinder = Cylinder::new(
            DVec3::new(0.0, 0.0, -1.0),
            DVec3::new(0.0, 0.0, 1.0),
            1.0,
            false,
            &transform,
        );
        let ray = Ray::new(Vec3::new(10.0, 0.0, 0.0), -Vec3::X);
        let c = cylinder.intersect(&ray, f32::INFINITY).expect("hit");
        assert!((c.t - 8.0).abs() < 1e-6);
        assert!((cylinder.surface(&ray, &c).geometric_normal - Vec3::X).length() < 1e-6);
        // On the ellipse x²/4 + y² = 1 at (√2, 1/√2), the normal is along (x/4, y).
        let target = Vec3::new(
            std::f32::consts::SQRT_2,
            std::f32::consts::FRAC_1_SQRT_2,
            0.0,
        );
        let ray = Ray::new(target + 5.0 * Vec3::Y, -Vec3::Y);
        let c = cylinder.intersect(&ray, f32::INFINITY).expect("hit");
        let hit = cylinder.surface(&ray, &c);
        assert!((hit.point - target).length() < 1e-5);
        let expected = Vec3::new(target.x / 4.0, target.y, 0.0).normalize();
        assert!((hit.geometric_normal - expected).length() < 1e-5);
        let b = cylinder.bounds();
        assert!((b.max - Vec3::new(2.0, 1.0, 1.0)).abs().max_element() < 1e-5);
        assert!((b.min - Vec3::new(-2.0, -1.0, -1.0)).abs().max_element() < 1e-5);
    }

    #[test]
    fn small_distant_cylinder_keeps_its_silhouette_and_its_offsets() {
        // Seen from the origin at 10⁴ times its size (the hard case for a naive discriminant).
        let mut rng = Pcg32::new(21, 22);
        for radius in [1.0, 0.1] {
            let base = DVec3::new(0.3, -0.2, 1e4);
            let cap = base + DVec3::new(0.5, 2.0, 0.3) * radius;
            let shape = Cylinder::new(base, cap, radius, false, &Transform::IDENTITY);
            let inside = inside_solid(base, cap, radius);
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
        let cylinder = Cylinder::new(DVec3::ZERO, DVec3::Z, 1.0, false, &Transform::IDENTITY);
        let rays = [
            Ray::new(Vec3::ZERO, Vec3::Z),                  // on the axis, along it
            Ray::new(Vec3::new(1.0, 0.0, 0.5), Vec3::Y),    // on the wall, tangent
            Ray::new(Vec3::new(1.0, 0.0, -3.0), Vec3::Z),   // along the wall line
            Ray::new(Vec3::new(0.0, 0.0, 1.0), Vec3::X),    // in the top cap's plane
            Ray::new(Vec3::new(2.0, 0.0, 0.5), Vec3::ZERO), // no direction
        ];
        for ray in rays {
            if let Some(c) = cylinder.intersect(&ray, f32::INFINITY) {
                assert!(c.t_precise.is_finite() && c.t > 0.0, "{ray:?}");
                let hit = cylinder.surface(&ray, &c);
                assert!(
                    hit.point.is_finite() && hit.geometric_normal.is_finite(),
                    "{ray:?}"
                );
            }
        }
    }

    #[test]
    fn uv_is_mitsubas_cylinder_and_disk_on_the_caps() {
        let cylinder = Cylinder::new(
            DVec3::ZERO,
            DVec3::new(0.0, 0.0, 2.0),
            1.0,
            false,
            &Transform::IDENTITY,
        );
        // Side: (φ/2π, z/height).
        let ray = Ray::new(Vec3::new(0.0, 5.0, 1.5), -Vec3::Y);
        let c = cylinder.intersect(&ray, f32::INFINITY).expect("hit");
        let hit = cylinder.surface(&ray, &c);
        assert!(
            (hit.uv - glam::Vec2::new(0.25, 0.75)).length() < 1e-5,
            "{}",
            hit.uv
        );
        assert!((hit.dpdu - Vec3::new(-std::f32::consts::TAU, 0.0, 0.0)).length() < 1e-4);
        // Top cap: (ρ/radius, φ/2π).
        let ray = Ray::new(Vec3::new(-0.5, 0.0, 5.0), -Vec3::Z);
        let c = cylinder.intersect(&ray, f32::INFINITY).expect("hit");
        let hit = cylinder.surface(&ray, &c);
        assert!(
            (hit.uv - glam::Vec2::new(0.5, 0.5)).length() < 1e-5,
            "{}",
            hit.uv
        );
    }
}
