//! What the axially symmetric shapes ([`super::Disc`], [`super::Cylinder`], [`super::Cone`]) share: a
//! canonical frame with the axis along +z, the ray mapped into it in double precision, world hit points with
//! their error bounds, and the exact bounds of an end disc.
//!
//! Each shape keeps one world-from-canonical [`Transform`]: the object's transform after a rigid frame that
//! puts the shape's origin at 0 and its axis on +z. Intersection then solves a quadric in canonical
//! coordinates, where the radius and height are the object-space values.

use glam::{DAffine3, DMat3, DVec3, Vec3};

use crate::math::{Bounds3, Ray, Transform};

/// Which part of an axial shape a candidate hit lies on (stored in `Candidate::payload[0]`).
pub(super) const SIDE: f32 = 0.0;
/// The end cap at canonical `z = 0`.
pub(super) const BASE_CAP: f32 = 1.0;
/// The end cap at canonical `z = height`.
pub(super) const TOP_CAP: f32 = 2.0;

/// The world-from-canonical transform for a shape whose canonical origin is `origin` and whose axis is the unit
/// vector `axis`, both in object space, under the object's `transform`.
pub(super) fn canonical_transform(
    origin: DVec3,
    axis: DVec3,
    transform: &Transform,
) -> Box<Transform> {
    let (u, v) = axis.any_orthonormal_pair();
    let object_from_canonical =
        DAffine3::from_mat3_translation(DMat3::from_cols(u, v, axis), origin);
    // Rigid, so the inverse is the transpose (computed exactly as glam's general inverse would, without the
    // determinant check `Transform::from_world_from_object` makes).
    let frame = Transform {
        world_from_object: object_from_canonical,
        object_from_world: object_from_canonical.inverse(),
    };
    Box::new(transform.after(&frame))
}

/// The ray in canonical coordinates, double precision. The direction is not normalised, so the ray parameter
/// `t` is the world one.
#[inline]
pub(super) fn local_ray(transform: &Transform, ray: &Ray) -> (DVec3, DVec3) {
    (
        transform.point_to_object(ray.origin.as_dvec3()),
        transform.vector_to_object(ray.direction.as_dvec3()),
    )
}

/// The world point of a canonical point that lies on the surface, rounded to `f32`, and a per-component bound
/// on its error (see [`super::world_point_and_error`]).
#[inline]
pub(super) fn world_point(transform: &Transform, local: DVec3) -> (Vec3, Vec3) {
    super::world_point_and_error(transform, local, local.abs())
}

/// A canonical-space normal as a unit world-space normal.
#[inline]
pub(super) fn world_normal(transform: &Transform, normal: DVec3) -> Vec3 {
    transform
        .normal_to_world(normal)
        .as_vec3()
        .normalize_or(Vec3::Z)
}

/// Exact world bounds of the canonical disc of `radius` at height `z` (an ellipse in world space): along world
/// axis `i` it reaches `radius · |(M_i0, M_i1)|` from its centre.
pub(super) fn disc_bounds(transform: &Transform, z: f64, radius: f64) -> (DVec3, DVec3) {
    let map = &transform.world_from_object;
    let center = map.transform_point3(DVec3::new(0.0, 0.0, z));
    let (x, y) = (map.matrix3.x_axis, map.matrix3.y_axis);
    let half = DVec3::new(x.x.hypot(y.x), x.y.hypot(y.y), x.z.hypot(y.z)) * radius;
    (center - half, center + half)
}

/// Bounds of a shape that is the convex hull of two canonical end discs (cylinders and cones), padded.
pub(super) fn hull_bounds(transform: &Transform, ends: [(f64, f64); 2]) -> Bounds3 {
    let (min_a, max_a) = disc_bounds(transform, ends[0].0, ends[0].1);
    let (min_b, max_b) = disc_bounds(transform, ends[1].0, ends[1].1);
    Bounds3::from_corners(min_a.min(min_b).as_vec3(), max_a.max(max_b).as_vec3()).padded()
}

/// The parameter where the canonical ray crosses the plane `z = plane`, if it lies in `(0, t_max)`.
#[inline]
pub(super) fn plane_crossing(
    origin: DVec3,
    direction: DVec3,
    plane: f64,
    t_max: f64,
) -> Option<f64> {
    if direction.z == 0.0 {
        return None;
    }
    let t = (plane - origin.z) / direction.z;
    (t > 0.0 && t < t_max).then_some(t)
}

/// The azimuth `φ ∈ [0, 2π)` of a canonical point about the z axis and the unit radial direction
/// `(cos φ, sin φ, 0)` (`φ = 0`, `+x`, on the axis).
#[inline]
pub(super) fn azimuth(local: DVec3) -> (f64, DVec3) {
    let rho = local.x.hypot(local.y);
    if !(rho > 0.0) {
        return (0.0, DVec3::X);
    }
    let mut phi = local.y.atan2(local.x);
    if phi < 0.0 {
        phi += std::f64::consts::TAU;
    }
    (phi, DVec3::new(local.x / rho, local.y / rho, 0.0))
}

/// The uv and `∂p/∂u` of a canonical point on a cylinder or cone of `height` (Mitsuba 3's `cylinder`,
/// `src/shapes/cylinder.cpp`): on the side `(φ/2π, z/height)` with `∂p/∂u = 2π·(−y, x, 0)`; on an end cap
/// (whose radius is `cap_radii.0` at the base, `.1` at the top) the disk's `(ρ/radius, φ/2π)`.
pub(super) fn axial_parameterisation(
    transform: &Transform,
    local: DVec3,
    part: f32,
    height: f64,
    cap_radii: (f64, f64),
) -> (glam::Vec2, Vec3) {
    let (phi, radial) = azimuth(local);
    let tau = std::f64::consts::TAU;
    if part == SIDE {
        let uv = glam::Vec2::new((phi / tau) as f32, (local.z / height) as f32);
        let dpdu = transform.vector_to_world(DVec3::new(-local.y, local.x, 0.0) * tau);
        (uv, dpdu.as_vec3())
    } else {
        let radius = if part == BASE_CAP {
            cap_radii.0
        } else {
            cap_radii.1
        };
        let rho = local.x.hypot(local.y);
        let uv = glam::Vec2::new((rho / radius) as f32, (phi / tau) as f32);
        (uv, transform.vector_to_world(radial * radius).as_vec3())
    }
}

/// Squared distance from the axis of the canonical ray's point at `t`.
#[inline]
pub(super) fn radial_squared_at(origin: DVec3, direction: DVec3, t: f64) -> f64 {
    let x = origin.x + t * direction.x;
    let y = origin.y + t * direction.y;
    x * x + y * y
}

/// The nearer of a kept hit and a new one.
#[inline]
pub(super) fn keep_nearer(best: &mut Option<(f64, f32)>, t: f64, part: f32) {
    if best.is_none_or(|(kept, _)| t < kept) {
        *best = Some((t, part));
    }
}

/// The point of a cap hit: on the plane `z = plane`, moved radially inside `radius` if rounding put it just
/// outside.
#[inline]
pub(super) fn cap_point(local: DVec3, plane: f64, radius: f64) -> DVec3 {
    let rho = local.x.hypot(local.y);
    let scale = if rho > radius { radius / rho } else { 1.0 };
    DVec3::new(local.x * scale, local.y * scale, plane)
}

/// Shared checks for the shapes' unit tests: an intersection-free reference for whether (and where) a ray
/// meets a convex solid, and the robust-offset experiment.
#[cfg(test)]
pub(super) mod test_support {
    use glam::{DAffine3, DVec3, Vec3};

    use crate::math::{Ray, Transform};

    /// A rotation, non-uniform scale and translation, the translation in units of `scale`.
    pub(crate) fn skewed_transform(scale: f64) -> Transform {
        let map = DAffine3::from_translation(DVec3::new(3.0, -2.0, 5.0) * scale)
            * DAffine3::from_axis_angle(DVec3::new(1.0, 2.0, 0.5).normalize(), 0.7)
            * DAffine3::from_scale(DVec3::new(1.7, 0.6, 1.1) * scale);
        Transform::from_world_from_object(map).expect("invertible")
    }

    /// Where a ray lies inside a convex solid given by a function `inside` that is concave along every line and
    /// positive exactly inside: `None` when the largest value along `t ∈ [0, t_end]` is below `-band`
    /// (certainly a miss), `Some(None)` when it is within `band` of 0 (undecided), and `Some(Some((t_in,
    /// t_out)))` when the ray clearly passes through, with the crossings found by bisection.
    #[allow(clippy::option_option)]
    pub(crate) fn chord(
        inside: impl Fn(DVec3) -> f64,
        ray: &Ray,
        t_end: f64,
        band: f64,
    ) -> Option<Option<(f64, f64)>> {
        let o = ray.origin.as_dvec3();
        let d = ray.direction.as_dvec3();
        let f = |t: f64| inside(o + t * d);
        // Ternary search for the maximum of the concave function.
        let (mut lo, mut hi) = (0.0, t_end);
        for _ in 0..200 {
            let m1 = lo + (hi - lo) / 3.0;
            let m2 = hi - (hi - lo) / 3.0;
            if f(m1) < f(m2) {
                lo = m1;
            } else {
                hi = m2;
            }
        }
        let t_peak = 0.5 * (lo + hi);
        let peak = f(t_peak);
        if peak < -band {
            return None;
        }
        if peak <= band {
            return Some(None);
        }
        let crossing = |mut outside: f64, mut inside_t: f64| {
            if f(outside) > 0.0 {
                return outside;
            }
            for _ in 0..200 {
                let mid = 0.5 * (outside + inside_t);
                if f(mid) > 0.0 {
                    inside_t = mid;
                } else {
                    outside = mid;
                }
            }
            0.5 * (outside + inside_t)
        };
        Some(Some((crossing(0.0, t_peak), crossing(t_end, t_peak))))
    }

    /// A point of a box around the origin of half-size `half`, from three numbers in [0, 1).
    pub(crate) fn spread(u: Vec3, half: f32) -> Vec3 {
        (u * 2.0 - 1.0) * half
    }
}
