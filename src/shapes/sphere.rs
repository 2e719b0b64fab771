//! Spheres (and ellipsoids under non-uniform transforms), intersected in double precision.
//!
//! The surface parameterisation is Mitsuba 3's (`src/shapes/sphere.cpp`, `compute_surface_interaction`): with
//! `(x, y, z)` the unit direction from the centre in the object's frame, `θ = acos z` (0 at the +z pole),
//! `φ = atan2(y, x)` in `[0, 2π)`, and `uv = (φ/2π, θ/π)`; `∂p/∂u = 2π·r·(−y, x, 0)` mapped to world space.
//!
//! Sampling: uniform by area (`4πr²`); seen from an outside point, the cone of directions that meets the
//! sphere is sampled uniformly (pbrt-v4 `Sphere::Sample(ctx, u)` after Akalin's visible-sphere mapping, as
//! Mitsuba's `Sphere::sample_direction`). Ellipsoids are sampled uniformly on their object-space sphere; the
//! world density is then `1/(4πr²·J)` with the area scale `J = |det M|·|M⁻ᵀn|` of the affine map `M` at the
//! object normal `n`, exact although not uniform, and their area is integrated numerically.

use std::f64::consts::{PI, TAU};

use glam::{DMat3, DVec3, Vec2, Vec3};

use super::{AreaSample, Candidate, DirectionSample, Lane16, SurfaceHit};
use crate::math::error_bounds::{f64_point_error, rounding_error};
use crate::math::warp::square_to_uniform_sphere;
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
    /// For a similarity transform with a rotation (or reflection): the orthonormal object-from-world map of
    /// directions, used only by the uv parameterisation. `None`: the object's axes are the world's.
    pub rotation: Option<Box<DMat3>>,
    /// Whether its normals point inward, toward the centre (Mitsuba's `flip_normals`): one-sided BSDFs and
    /// area emission then face the inside. The solid is the same: a ray leaving its outside still cannot
    /// meet it again ([`crate::shapes::Shape::cannot_meet_again`] measures against the flipped normal).
    pub inward: bool,
}

/// Seen from farther than this fraction of the radius from the centre, a point is outside the sphere for
/// cone sampling (Mitsuba's `radius·(1 − RayEpsilon)` test, with room for a reference point rounded onto the
/// surface).
const OUTSIDE: f64 = 1.0 - 1e-5;

/// The same for a sphere with inward normals: outside only beyond the surface (Mitsuba's
/// `radius·(1 + RayEpsilon)` for flipped spheres), so points on it sample its area, which faces them.
const OUTSIDE_INWARD: f64 = 1.0 + 1e-5;

/// Below this `sin²θ_max` (1.5°) the cone is sampled by its small-angle expansion (Mitsuba's threshold).
const SMALL_CONE: f64 = 0.000_685_23;

impl Sphere {
    /// A sphere under `transform`: similarity transforms are baked into centre and radius (their rotation
    /// kept for the uv parameterisation).
    #[must_use]
    pub fn new(center: DVec3, radius: f64, transform: &Transform) -> Self {
        if let Some(scale) = transform.uniform_scale() {
            let rotation = transform.object_from_world.matrix3 * scale;
            // Translations and scales alone leave the axes as they are (up to the inverse's rounding).
            let turned = !rotation.abs_diff_eq(DMat3::IDENTITY, 1e-12);
            Self {
                center: transform.point_to_world(center),
                radius: radius * scale,
                transform: None,
                rotation: turned.then(|| Box::new(rotation)),
                inward: false,
            }
        } else {
            Self {
                center,
                radius,
                transform: Some(Box::new(*transform)),
                rotation: None,
                inward: false,
            }
        }
    }

    /// The same sphere with its normals turned inward ([`Sphere::inward`]).
    #[must_use]
    pub fn with_inward_normals(mut self) -> Self {
        self.inward = true;
        self
    }

    /// The outward unit normal `n` turned inward where the sphere's normals point inward.
    #[inline(always)]
    fn oriented<V: std::ops::Neg<Output = V>>(&self, n: V) -> V {
        if self.inward { -n } else { n }
    }

    /// The unit object-space direction `n` from the centre as a world point, world normal and uv.
    fn on_surface(&self, n: DVec3) -> (Vec3, Vec3, Vec2) {
        let local = self.center + n * self.radius;
        match &self.transform {
            None => {
                let frame_n = self.rotation.as_ref().map_or(n, |r| r.mul_vec3(n));
                (
                    local.as_vec3(),
                    self.oriented(n.as_vec3()),
                    sphere_uv(frame_n),
                )
            }
            Some(t) => (
                t.point_to_world(local).as_vec3(),
                self.oriented(t.normal_to_world(n).as_vec3().normalize_or(Vec3::Z)),
                sphere_uv(n),
            ),
        }
    }

    /// `∂p/∂u` at the unit object-space direction `n`.
    fn dpdu(&self, n: DVec3) -> Vec3 {
        let object = DVec3::new(-n.y, n.x, 0.0) * (TAU * self.radius);
        match &self.transform {
            None => match &self.rotation {
                // The rotation's inverse is its transpose.
                Some(r) => {
                    let frame_n = r.mul_vec3(n);
                    r.transpose()
                        .mul_vec3(DVec3::new(-frame_n.y, frame_n.x, 0.0) * (TAU * self.radius))
                        .as_vec3()
                }
                None => object.as_vec3(),
            },
            Some(t) => t.vector_to_world(object).as_vec3(),
        }
    }

    /// World area: `4πr²`, or for an ellipsoid the integral of the area scale over the object sphere
    /// (midpoint rule in θ and φ with 32, 64 and 128 rows of 128 columns, Romberg-extrapolated: the
    /// integrand is smooth, periodic in φ, so the result is accurate to ~1e-9 relative).
    #[must_use]
    pub fn area(&self) -> f64 {
        let sphere = 4.0 * PI * self.radius * self.radius;
        let Some(t) = &self.transform else {
            return sphere;
        };
        let midpoint = |rows: usize| {
            let columns = 128usize;
            let mut sum = 0.0;
            for i in 0..rows {
                let theta = (i as f64 + 0.5) * PI / rows as f64;
                let (sin_theta, cos_theta) = theta.sin_cos();
                for j in 0..columns {
                    let phi = (j as f64 + 0.5) * TAU / columns as f64;
                    let (sin_phi, cos_phi) = phi.sin_cos();
                    let n = DVec3::new(sin_theta * cos_phi, sin_theta * sin_phi, cos_theta);
                    sum += area_scale(t, n) * sin_theta;
                }
            }
            sum * (PI / rows as f64) * (TAU / columns as f64)
        };
        let (coarse, middle, fine) = (midpoint(32), midpoint(64), midpoint(128));
        let first = (4.0 * middle - coarse) / 3.0;
        let second = (4.0 * fine - middle) / 3.0;
        (16.0 * second - first) / 15.0 * self.radius * self.radius
    }

    /// A point uniform on the object-space sphere (uniform by area unless an ellipsoid).
    #[must_use]
    pub fn sample_area(&self, u: Vec2) -> AreaSample {
        let n = square_to_uniform_sphere(u).as_dvec3().normalize();
        let (point, normal, uv) = self.on_surface(n);
        let scale = self.transform.as_ref().map_or(1.0, |t| area_scale(t, n));
        AreaSample {
            point,
            point_error: rounding_error(point),
            normal,
            pdf: (1.0 / (4.0 * PI * self.radius * self.radius * scale)) as f32,
            uv,
        }
    }

    /// Density per unit world area of [`Self::sample_area`] at a surface point.
    #[must_use]
    pub fn pdf_area(&self, point: Vec3) -> f32 {
        let scale = match &self.transform {
            None => 1.0,
            Some(t) => {
                let n = (t.point_to_object(point.as_dvec3()) - self.center).normalize_or(DVec3::Z);
                area_scale(t, n)
            }
        };
        (1.0 / (4.0 * PI * self.radius * self.radius * scale)) as f32
    }

    /// The cone seen from `reference`, when it is outside an untransformed sphere: `(axis from the centre
    /// toward the reference, distance to the centre, sin²θ_max, 1 − cos θ_max)`.
    fn cone(&self, reference: Vec3) -> Option<(DVec3, f64, f64, f64)> {
        if self.transform.is_some() {
            return None;
        }
        let offset = reference.as_dvec3() - self.center;
        let distance_squared = offset.length_squared();
        let r = self.radius;
        let outside = if self.inward { OUTSIDE_INWARD } else { OUTSIDE };
        if !(distance_squared > r * r * outside * outside) || !distance_squared.is_finite() {
            return None;
        }
        let distance = distance_squared.sqrt();
        let sin2_max = (r * r / distance_squared).min(1.0);
        let one_minus_cos_max = if sin2_max < SMALL_CONE {
            // 1 − √(1 − x) = x/2 + x²/8 + …; the first term is Mitsuba's.
            0.5 * sin2_max
        } else {
            1.0 - (1.0 - sin2_max).sqrt()
        };
        Some((offset / distance, distance, sin2_max, one_minus_cos_max))
    }

    /// Density per unit solid angle of cone sampling from `reference`, `None` when cone sampling does not
    /// apply (inside, or an ellipsoid).
    #[must_use]
    pub fn cone_pdf(&self, reference: Vec3) -> Option<f32> {
        let (_, _, _, one_minus_cos_max) = self.cone(reference)?;
        Some((1.0 / (TAU * one_minus_cos_max)) as f32)
    }

    /// Uniform sampling of the cone of directions from `reference` that meet the sphere, with the point each
    /// direction first reaches (on the visible cap); `None` when cone sampling does not apply.
    #[must_use]
    pub fn sample_cone(&self, reference: Vec3, u: Vec2) -> Option<DirectionSample> {
        let (axis, distance_to_center, sin2_max, one_minus_cos_max) = self.cone(reference)?;
        let (u0, u1) = (f64::from(u.x), f64::from(u.y));
        // θ from the reference point: cos θ uniform in [cos θ_max, 1].
        let sin2_theta = if sin2_max < SMALL_CONE {
            sin2_max * u0
        } else {
            let cos_theta = 1.0 - u0 * one_minus_cos_max;
            (1.0 - cos_theta * cos_theta).max(0.0)
        };
        let cos_theta = (1.0 - sin2_theta).max(0.0).sqrt();
        // α, the angle at the centre between the axis and the point the direction first meets.
        let sin_max = sin2_max.sqrt();
        let cos_alpha =
            sin2_theta / sin_max + cos_theta * (1.0 - sin2_theta / sin2_max).max(0.0).sqrt();
        let sin_alpha = (1.0 - cos_alpha * cos_alpha).max(0.0).sqrt();
        let phi = TAU * u1;
        let (s, t) = axis.any_orthonormal_pair();
        let n = (s * (sin_alpha * phi.cos()) + t * (sin_alpha * phi.sin()) + axis * cos_alpha)
            .normalize();
        let (point, normal, uv) = self.on_surface(n);
        let offset = self.center + n * self.radius - reference.as_dvec3();
        let distance = offset.length();
        if !(distance > 0.0) || !(distance_to_center > 0.0) {
            return None;
        }
        Some(DirectionSample {
            surface: AreaSample {
                point,
                point_error: rounding_error(point),
                normal,
                pdf: self.pdf_area(point),
                uv,
            },
            wi: (offset / distance).as_vec3(),
            distance: distance as f32,
            pdf: (1.0 / (TAU * one_minus_cos_max)) as f32,
        })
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
    /// The discriminant is formed as `a·r² − |o × d|²`: `|o × d|²/a` is the squared distance from the centre to
    /// the ray's line, so this is `a·(r² − |v|²)` with `v` the ray's closest approach to the centre, the
    /// quantity Hearn & Baker's `a·(r + |v|)(r − |v|)` forms (pbrt-v4 `Sphere::BasicIntersect`), with the
    /// same accuracy: both avoid the cancellation of `b² − 4ac` for small or distant spheres (each is off by
    /// about `ε·|o|·r·a`, where `b² − 4ac` is off by `ε·|o|²·a`). It needs neither `1/a` nor `|v|`'s square
    /// root first, so a miss is told after a few products and a hit waits on one square root. The roots are
    /// `q/a` and `c/q` (Numerical Recipes), so the near root keeps precision.
    #[inline]
    #[must_use]
    pub fn intersect(&self, ray: &Ray, t_max: f32) -> Option<Candidate> {
        let (a, half_b, c, discriminant) = self.quadratic(ray)?;
        nearest_root(discriminant, half_b, c, a, t_max)
    }

    /// The ray's quadratic `a·t² + 2b′·t + c` against the sphere and its quarter discriminant
    /// ([`line_discriminant`]) as `(a, b′, c, Δ)`; `None` where the ray starts outside (`c > 0`) and moves
    /// away (`b′ ≥ 0`), so that both roots are negative.
    #[inline(always)]
    fn quadratic(&self, ray: &Ray) -> Option<(f64, f64, f64, f64)> {
        let (origin, direction) = self.local_ray(ray);
        let r = self.radius;
        let a = direction.length_squared();
        let half_b = origin.dot(direction);
        let c = origin.length_squared() - r * r;
        if c > 0.0 && half_b >= 0.0 {
            return None;
        }
        Some((a, half_b, c, line_discriminant(origin, direction, a, r)))
    }

    /// Both crossings of the surface with `0 < t < t_max`, nearest first: where the ray enters
    /// (`None` when its origin is inside, or the nearer root is out of range) and where it leaves. Each
    /// root is the one [`Sphere::intersect`] computes and accepts by the same range test, so the entry is
    /// `intersect`'s hit from outside and the exit its hit from inside.
    #[inline]
    #[must_use]
    pub fn crossings(&self, ray: &Ray, t_max: f32) -> [Option<Candidate>; 2] {
        let Some((a, half_b, c, discriminant)) = self.quadratic(ray) else {
            return [None, None];
        };
        if discriminant < 0.0 {
            return [None, None];
        }
        // The roots `c/q` and `q/a` of `nearest_root`: with b′ < 0 (q > 0) the near and the far one; with
        // b′ ≥ 0 (the origin inside or on the surface), `c/q` is the one that can be positive.
        let root = discriminant.sqrt();
        let (near, far) = if half_b < 0.0 {
            let q = root - half_b;
            // Near the silhouette of a far sphere `c/q` can round above `q/a` (`c` carries the rounding of
            // |o|²): keep the entry first, so that the ray never leaves before it enters.
            let (near, far) = (c / q, q / a);
            (near.min(far), near.max(far))
        } else {
            let q = -root - half_b;
            if q == 0.0 {
                return [None, None];
            }
            (q / a, c / q)
        };
        let accepted = |t: f64| {
            let t_rounded = t as f32;
            (t > 0.0 && t < f64::from(t_max) && t_rounded > 0.0).then_some(Candidate {
                t: t_rounded,
                t_precise: t,
                payload: [0.0; 2],
            })
        };
        [if c > 0.0 { accepted(near) } else { None }, accepted(far)]
    }

    /// Surface geometry and parameterisation at an accepted candidate; the point is re-projected onto the
    /// sphere.
    #[must_use]
    pub fn surface(&self, ray: &Ray, candidate: &Candidate) -> SurfaceHit {
        self.surface_at(ray, candidate, true)
    }

    /// [`Sphere::surface`] without `uv` and `dpdu` (left zero): the spherical coordinates cost two `atan2`
    /// and a `hypot`, which shading that reads only the geometry does not need.
    #[must_use]
    pub fn surface_geometry(&self, ray: &Ray, candidate: &Candidate) -> SurfaceHit {
        self.surface_at(ray, candidate, false)
    }

    #[inline]
    fn surface_at(&self, ray: &Ray, candidate: &Candidate, parametric: bool) -> SurfaceHit {
        let (origin, direction) = self.local_ray(ray);
        let local = origin + candidate.t_precise * direction;
        let length = local.length();
        // Re-project onto the sphere; the unit normal comes with it.
        // One division and three products rather than three divisions: the normal's f64 components may
        // differ in their last bit, far below the f32 rounding of the point and normal that leave here.
        let object_normal = if length > 0.0 {
            local * (1.0 / length)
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
                    self.oriented(object_normal.as_vec3()),
                )
            }
            Some(t) => {
                let (point, error) =
                    super::world_point_and_error(t, self.center + local, magnitude);
                let normal = t
                    .normal_to_world(object_normal)
                    .as_vec3()
                    .normalize_or(Vec3::Z);
                (point, error, self.oriented(normal))
            }
        };
        let (uv, dpdu) = if parametric {
            let frame_normal = match &self.rotation {
                Some(r) if self.transform.is_none() => r.mul_vec3(object_normal),
                _ => object_normal,
            };
            (sphere_uv(frame_normal), self.dpdu(object_normal))
        } else {
            (Vec2::ZERO, Vec3::ZERO)
        };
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

/// The nearest root in `(0, t_max)` of the ray's quadratic, from its discriminant `Δ`, `b′` (`half_b`), `c`
/// and `a`, as a candidate.
#[inline(always)]
fn nearest_root(discriminant: f64, half_b: f64, c: f64, a: f64, t_max: f32) -> Option<Candidate> {
    // A negative discriminant: no hit. An infinite or NaN one needs no test of its own (the test's bit
    // manipulation costs ~20 instructions): its root makes `q` infinite or NaN below, so `t` is
    // infinite (≥ `t_max`), zero (`c/±∞`) or NaN, all rejected by the range test.
    if discriminant < 0.0 {
        return None;
    }
    let root = discriminant.sqrt();
    // Roots are q/a and c/q with q = −(b′ + sign(b′)·√Δ). With b′ < 0, q > 0: c/q is the near root and
    // q/a the far one. With b′ ≥ 0 (so c ≤ 0 here), c/q is the only non-negative root.
    let t = if half_b < 0.0 {
        let q = root - half_b;
        if c > 0.0 { c / q } else { q / a }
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

/// The quarter discriminant `b′² − a·c` of the ray `o + t·d` against a sphere of radius `r` at the origin, as
/// `a·r² − |o × d|²` (Lagrange's identity: `|o|²|d|² − (o·d)² = |o × d|²`), which takes the line's distance
/// from the centre straight from the cross product instead of subtracting two large squares.
#[inline(always)]
fn line_discriminant(origin: DVec3, direction: DVec3, a: f64, r: f64) -> f64 {
    a * (r * r) - origin.cross(direction).length_squared()
}

/// Mitsuba's sphere uv of a unit direction in the object's frame: `(φ/2π, θ/π)`, `φ ∈ [0, 2π)`.
#[inline]
fn sphere_uv(n: DVec3) -> Vec2 {
    let theta = n.x.hypot(n.y).atan2(n.z);
    let mut phi = n.y.atan2(n.x);
    if phi < 0.0 {
        phi += TAU;
    }
    Vec2::new((phi / TAU) as f32, (theta / PI) as f32)
}

/// Area scale `|det M|·|M⁻ᵀn|` of the affine map at the unit object normal `n`.
#[inline]
fn area_scale(transform: &Transform, n: DVec3) -> f64 {
    let m = transform.world_from_object.matrix3;
    m.determinant().abs()
        * transform
            .object_from_world
            .matrix3
            .transpose()
            .mul_vec3(n)
            .length()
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

    /// A ray from `origin` along +z tilted by up to 5·10⁻⁸ on each side: an f32 ray aimed with about its own
    /// resolution.
    fn tilted_ray_along_z(rng: &mut crate::math::sampling::Pcg32, origin: DVec3) -> Ray {
        let tilt = DVec3::new(
            f64::from(rng.next_f32()) - 0.5,
            f64::from(rng.next_f32()) - 0.5,
            0.0,
        ) * 1e-7;
        Ray::new(origin.as_vec3(), (DVec3::Z + tilt).as_vec3())
    }

    /// The sphere test with Hearn & Baker's discriminant `a·(r + |v|)(r − |v|)` (pbrt-v4's form, and
    /// prism's before the cross-product form): `v` the ray's closest approach to the centre.
    fn intersect_hearn_baker(sphere: &Sphere, ray: &Ray, t_max: f32) -> Option<f64> {
        let (origin, direction) = sphere.local_ray(ray);
        let r = sphere.radius;
        let a = direction.length_squared();
        let half_b = origin.dot(direction);
        let c = origin.length_squared() - r * r;
        if c > 0.0 && half_b >= 0.0 {
            return None;
        }
        let distance = (origin - (half_b / a) * direction).length();
        let discriminant = a * (r + distance) * (r - distance);
        nearest_root(discriminant, half_b, c, a, t_max).map(|candidate| candidate.t_precise)
    }

    #[test]
    fn the_cross_product_discriminant_is_as_accurate_as_hearn_and_baker_s() {
        // Rays at scales from 10⁻⁶ to 10¹², from 10 radii away and from just inside, every other one aimed
        // within a few parts in 10⁷ of the silhouette (the f32 ray's own resolution), the others anywhere
        // across the disc. Both forms agree on hit or miss except for lines within 10⁻¹⁰ of the radius
        // from the centre (where either is rounding), and on the distance: to 10⁻¹² of the size across
        // the disc; near the silhouette, where the chord's half-length √Δ turns a rounding of Δ (about
        // 10⁻¹⁵ of r², the origin 10 radii out) into one of ~√10⁻¹⁵ = 3·10⁻⁸ of r, to 10⁻⁷.
        let mut rng = crate::math::sampling::Pcg32::new(7, 11);
        let (mut hits, mut misses) = (0, 0);
        for scale in [1e-6f64, 1e-3, 1.0, 37.0, 1e3, 1e6, 1e12] {
            let center = DVec3::new(0.3, -0.2, 0.1) * scale;
            let sphere = Sphere::new(center, scale, &Transform::IDENTITY);
            for k in 0..20_000 {
                let grazing = k % 2 == 0;
                let angle = f64::from(rng.next_f32()) * std::f64::consts::TAU;
                let offset = if grazing {
                    1.0 + (f64::from(rng.next_f32()) - 0.5) * 1e-6
                } else {
                    f64::from(rng.next_f32()) * 0.99
                };
                let side = DVec3::new(angle.cos(), angle.sin(), 0.0) * scale * offset;
                let distance = if rng.next_f32() < 0.9 { 10.0 } else { 0.999 };
                let origin = center + side - DVec3::Z * scale * distance;
                let ray = tilted_ray_along_z(&mut rng, origin);
                let expected = intersect_hearn_baker(&sphere, &ray, f32::INFINITY);
                let got = sphere.intersect(&ray, f32::INFINITY).map(|c| c.t_precise);
                // The line's distance from the centre, relative to the radius, in double precision.
                let (o, d) = sphere.local_ray(&ray);
                let line = o.cross(d).length() / d.length() / scale;
                let tolerance = if grazing { 1e-7 } else { 1e-12 } * scale;
                match (got, expected) {
                    (Some(got), Some(expected)) => {
                        assert!(
                            (got - expected).abs() <= tolerance,
                            "{got} against {expected}"
                        );
                        hits += 1;
                    }
                    (None, None) => misses += 1,
                    _ => assert!(
                        (line - 1.0).abs() < 1e-10,
                        "{ray:?}: {got:?} against {expected:?}"
                    ),
                }
            }
        }
        // Both outcomes were exercised.
        assert!(
            misses > 10_000 && hits > 50_000,
            "{hits} hits, {misses} misses"
        );
    }

    #[test]
    fn the_nearest_crossing_is_the_hit_of_intersect_and_both_lie_on_the_sphere() {
        // Rays near the silhouette, through the middle and from inside, at scales from 10⁻⁶ to 10¹², with
        // limits before, between and beyond the roots: the nearer crossing listed is `intersect`'s hit bit
        // for bit (or both are none), and both crossings lie on the sphere, nearest first.
        let mut rng = crate::math::sampling::Pcg32::new(3, 5);
        let (mut both, mut exits_only, mut entries_only) = (0, 0, 0);
        for scale in [1e-6f64, 1e-3, 1.0, 37.0, 1e3, 1e6, 1e12] {
            let center = DVec3::new(0.3, -0.2, 0.1) * scale;
            let sphere = Sphere::new(center, scale, &Transform::IDENTITY);
            for k in 0..20_000 {
                let angle = f64::from(rng.next_f32()) * std::f64::consts::TAU;
                let spread = if k % 2 == 0 { 1e-6 } else { 1.5 };
                let offset = 1.0 + (f64::from(rng.next_f32()) - 0.5) * spread;
                let side = DVec3::new(angle.cos(), angle.sin(), 0.0) * scale * offset;
                let distance = [10.0, 0.999, 0.0][k % 3];
                let origin = center + side - DVec3::Z * scale * distance;
                let ray = tilted_ray_along_z(&mut rng, origin);
                // Independent of the origin's distance, so that every origin meets every limit (an entry
                // listed with its exit beyond the limit is a shadow ray toward a light inside the sphere).
                let t_max =
                    [f32::INFINITY, (scale * 10.0) as f32, (scale * 0.5) as f32][(k / 3) % 3];
                let [entry, exit] = sphere.crossings(&ray, t_max);
                for crossing in [entry, exit].into_iter().flatten() {
                    assert!(
                        crossing.t_precise < f64::from(t_max),
                        "{crossing:?} beyond {t_max}"
                    );
                }
                let nearest = entry.or(exit);
                let hit = sphere.intersect(&ray, t_max);
                // The same root, unless the two rounded out of order (a near-tangent ray) and were swapped.
                if nearest != hit {
                    let (Some(nearest), Some(hit)) = (nearest, hit) else {
                        panic!("{ray:?}: {nearest:?} against {hit:?}");
                    };
                    assert!(
                        (nearest.t_precise - hit.t_precise).abs() <= 1e-9 * hit.t_precise,
                        "{ray:?}: {nearest:?} against {hit:?}"
                    );
                }
                if entry.is_some() && exit.is_none() {
                    entries_only += 1;
                }
                if let (Some(entry), Some(exit)) = (entry, exit) {
                    both += 1;
                    assert!(entry.t <= exit.t, "{entry:?} {exit:?}");
                    // Both lie on the sphere (the line's points at either root, in double precision).
                    for t in [entry.t_precise, exit.t_precise] {
                        let point = ray.origin.as_dvec3() + t * ray.direction.as_dvec3();
                        let radius = (point - center).length();
                        assert!(
                            (radius - scale).abs() <= 1e-6 * scale,
                            "{ray:?} at {t}: radius {radius}"
                        );
                    }
                } else if exit.is_some() {
                    exits_only += 1;
                }
            }
        }
        assert!(
            both > 10_000 && exits_only > 1_000 && entries_only > 1_000,
            "{both} with both, {exits_only} exits only, {entries_only} entries only"
        );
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
                let spawned = Ray::spawn(
                    hit.point,
                    hit.point_error.into(),
                    hit.geometric_normal,
                    reflected,
                );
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

    fn hit_from(sphere: &Sphere, origin: Vec3, target: Vec3) -> SurfaceHit {
        let ray = Ray::new(origin, (target - origin).normalize());
        let c = sphere
            .intersect(&ray, f32::INFINITY)
            .expect("aimed at the sphere");
        sphere.surface(&ray, &c)
    }

    #[test]
    fn uv_of_poles_and_equator_is_mitsubas() {
        let r = 2.0;
        let sphere = Sphere::new(DVec3::new(1.0, -1.0, 0.5), r, &Transform::IDENTITY);
        let c = sphere.center.as_vec3();
        // (direction from the centre, expected uv): θ from +z, φ from +x toward +y.
        let cases = [
            (Vec3::Z, None, 0.0),
            (-Vec3::Z, None, 1.0),
            (Vec3::X, Some(0.0), 0.5),
            (Vec3::Y, Some(0.25), 0.5),
            (-Vec3::X, Some(0.5), 0.5),
            (-Vec3::Y, Some(0.75), 0.5),
            (Vec3::new(1.0, 0.0, 1.0).normalize(), Some(0.0), 0.25),
        ];
        for (direction, u, v) in cases {
            let hit = hit_from(&sphere, c + direction * 10.0, c);
            assert!((hit.uv.y - v).abs() < 1e-5, "{direction}: {}", hit.uv);
            if let Some(u) = u {
                assert!((hit.uv.x - u).abs() < 1e-5, "{direction}: {}", hit.uv);
            }
        }
        // ∂p/∂u = 2πr(−y, x, 0): at +x it points along +y with length 2πr.
        let hit = hit_from(&sphere, c + Vec3::X * 10.0, c);
        assert!((hit.dpdu - Vec3::Y * (std::f32::consts::TAU * 2.0)).length() < 1e-3);
        // Under a rotation (a similarity: baked, its frame kept), the object's +x maps to world +y: the
        // world +y point has u = 0 and ∂p/∂u along world −x.
        let rotation = Transform::from_world_from_object(DAffine3::from_rotation_z(
            std::f64::consts::FRAC_PI_2,
        ))
        .expect("rotation");
        let rotated = Sphere::new(DVec3::ZERO, 1.0, &rotation);
        assert!(rotated.transform.is_none());
        let hit = hit_from(&rotated, Vec3::Y * 10.0, Vec3::ZERO);
        assert!(
            hit.uv.x.abs() < 1e-5 && (hit.uv.y - 0.5).abs() < 1e-5,
            "{}",
            hit.uv
        );
        assert!(
            (hit.dpdu.normalize() + Vec3::X).length() < 1e-5,
            "{}",
            hit.dpdu
        );
        // An ellipsoid's uv is that of its object-space direction.
        let stretch =
            Transform::from_world_from_object(DAffine3::from_scale(DVec3::new(3.0, 1.0, 1.0)))
                .expect("scale");
        let ellipsoid = Sphere::new(DVec3::ZERO, 1.0, &stretch);
        let hit = hit_from(&ellipsoid, Vec3::new(0.0, -10.0, 0.0), Vec3::ZERO);
        assert!(
            (hit.uv - Vec2::new(0.75, 0.5)).length() < 1e-5,
            "{}",
            hit.uv
        );
    }

    #[test]
    fn area_samples_lie_on_the_sphere_with_pdf_one_over_area() {
        let sphere = Sphere::new(DVec3::new(0.5, 2.0, -1.0), 1.5, &Transform::IDENTITY);
        let area = sphere.area();
        assert!((area - 4.0 * std::f64::consts::PI * 2.25).abs() < 1e-9);
        let mut rng = crate::math::sampling::Pcg32::new(4, 4);
        let mut hemisphere = 0;
        let n = 20_000;
        for _ in 0..n {
            let s = sphere.sample_area(rng.next_2d());
            let offset = s.point.as_dvec3() - sphere.center;
            assert!((offset.length() - 1.5).abs() < 1e-5);
            assert!((offset.normalize().as_vec3() - s.normal).length() < 1e-5);
            assert!((f64::from(s.pdf) - 1.0 / area).abs() < 1e-6 / area);
            assert_eq!(s.pdf, sphere.pdf_area(s.point));
            hemisphere += usize::from(offset.z > 0.0);
        }
        assert!((hemisphere as f64 / n as f64 - 0.5).abs() < 0.015);
    }

    #[test]
    fn ellipsoid_area_and_density_are_exact() {
        // A prolate spheroid with semi-axes a = 2 (x), b = c = 1: area 2πb²(1 + a/(b e)·asin e),
        // e = √(1 − b²/a²).
        let stretch =
            Transform::from_world_from_object(DAffine3::from_scale(DVec3::new(2.0, 1.0, 1.0)))
                .expect("scale");
        let spheroid = Sphere::new(DVec3::ZERO, 1.0, &stretch);
        let e = (1.0f64 - 0.25).sqrt();
        let exact = 2.0 * std::f64::consts::PI * (1.0 + 2.0 / e * e.asin());
        assert!(
            (spheroid.area() - exact).abs() < 1e-8 * exact,
            "{} vs {exact}",
            spheroid.area()
        );
        // A rotated, sheared, translated ellipsoid: E[1/pdf] over its samples is its area, and the density
        // at a sampled point is what pdf_area says.
        let general = Transform::from_world_from_object(
            DAffine3::from_translation(DVec3::new(1.0, 2.0, 3.0))
                * DAffine3::from_rotation_y(0.3)
                * DAffine3::from_cols_array(&[
                    1.0, 0.4, 0.0, 0.0, 0.7, 0.2, 0.1, 0.0, 1.8, 0.0, 0.0, 0.0,
                ]),
        )
        .expect("invertible");
        let ellipsoid = Sphere::new(DVec3::new(0.2, 0.0, 0.0), 0.8, &general);
        let area = ellipsoid.area();
        let mut rng = crate::math::sampling::Pcg32::new(5, 4);
        let n = 200_000;
        let (mut sum, mut sum2) = (0.0f64, 0.0f64);
        for _ in 0..n {
            let s = ellipsoid.sample_area(rng.next_2d());
            let inverse = 1.0 / f64::from(s.pdf);
            sum += inverse;
            sum2 += inverse * inverse;
            assert!((s.pdf - ellipsoid.pdf_area(s.point)).abs() < 1e-4 * s.pdf);
            // On the surface: the object-space point is at the radius.
            let local = general.point_to_object(s.point.as_dvec3()) - ellipsoid.center;
            assert!((local.length() - 0.8).abs() < 1e-5);
        }
        let mean = sum / n as f64;
        let error = ((sum2 / n as f64 - mean * mean) / n as f64).sqrt();
        assert!(
            (mean - area).abs() < 4.0 * error,
            "{mean} ± {error} vs {area}"
        );
    }
}
