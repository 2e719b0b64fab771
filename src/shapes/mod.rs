//! Geometric primitives, dispatched by a plain `enum` in the hot loop.
//!
//! Every shape answers two questions: [`Shape::intersect`] (is there a hit closer than `t_max`, cheaply) and
//! [`Shape::surface`] (the full differential geometry of the accepted closest hit, with a bound on the rounding
//! error of the hit point that secondary rays use to leave the surface robustly). Quadrics (spheres,
//! cylinders, cones), discs, planes and boxes solve in double precision; triangles use the watertight
//! single-precision test of Woop et al. with a conservative bound on `t`.

mod axial;
pub mod cone;
pub mod cuboid;
pub mod cylinder;
pub mod disc;
pub mod plane;
pub mod sphere;
pub mod triangle;
pub mod triangle_pack;

use glam::{DVec3, Vec2, Vec3, Vec3A};

use crate::math::error_bounds::f64_point_error;
use crate::math::{Bounds3, Ray, Transform};

pub use cone::Cone;
pub use cuboid::Cuboid;
pub use cylinder::Cylinder;
pub use disc::Disc;
pub use plane::Plane;
pub use sphere::Sphere;
pub use triangle::Triangle;

/// A candidate hit found by [`Shape::intersect`]; only the closest one is turned into a [`SurfaceHit`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Candidate {
    /// Ray parameter, rounded to `f32`, used to order candidates.
    pub t: f32,
    /// The same parameter as computed (double precision for the analytic shapes).
    pub t_precise: f64,
    /// Shape-specific payload (barycentrics for triangles, face for boxes, part for cylinders and cones).
    pub payload: [f32; 2],
}

/// Zero-sized field of [`SurfaceHit`] that starts the vector after it on a 16-byte boundary.
///
/// With every vector in a lane of its own, no load of one vector can cover the end of the one before: the
/// shape's `surface` writes the struct through memory and the integrators read it back with loads LLVM
/// groups its own way, and a load spanning two of the callee's stores cannot be forwarded from them (a
/// store-forwarding stall of about a dozen cycles; see [`SurfaceHit`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[repr(align(16))]
struct Lane16;

/// The local geometry at a ray–surface hit.
///
/// The vectors sit at 16-byte boundaries, separated by private zero-sized padding fields: `Scene::surface_at`
/// returns the struct through memory, and in the tightly packed 72-byte layout the callee's 8 + 4-byte
/// stores and the ray tree's wider loads of neighbouring vectors straddled each other, stalling store
/// forwarding at the first reads of the normals.
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C, align(16))]
pub struct SurfaceHit {
    /// Unit geometric normal in the shape's outward orientation, world space.
    pub geometric_normal: Vec3,
    /// Unit shading normal (interpolated for smooth triangles), same hemisphere as `geometric_normal`; a
    /// [`Vec3A`], written as one 16-byte store that every narrower read of it forwards from.
    pub shading_normal: Vec3A,
    /// Hit point, world space.
    pub point: Vec3,
    /// Aligns `point_error`.
    _lane1: Lane16,
    /// Per-component bound on the absolute rounding error of `point`; a [`Vec3A`], like the shading
    /// normal: stored as a `Vec3`, it was written as an 8-byte and a 4-byte store and read back with loads
    /// of 4 and 8 bytes (the second straddling both stores, a store-forwarding stall at every spawn).
    pub point_error: Vec3A,
    /// Aligns `dpdu`.
    _lane2: Lane16,
    /// `∂p/∂u`, world space, not normalised (0 where the parameterisation is singular, such as a sphere's
    /// poles).
    pub dpdu: Vec3,
    /// Aligns `uv`.
    _lane3: Lane16,
    /// Surface parameterisation at the hit, Mitsuba 3's for every shape Mitsuba has (see each shape's
    /// `surface`): spheres `(φ/2π, θ/π)`, discs `(ρ/radius, φ/2π)`, triangles the interpolated vertex `uv`s or
    /// the barycentrics `(b₁, b₂)`, boxes each face onto `[0, 1]²` as Mitsuba's `cube`.
    pub uv: Vec2,
    /// Distance along the (unit) ray direction.
    pub t: f32,
}

/// A point drawn on a shape's surface by [`Shape::sample_area`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AreaSample {
    /// The point, world space.
    pub point: Vec3,
    /// Per-component bound on the absolute rounding error of `point`.
    pub point_error: Vec3,
    /// Unit geometric normal there, in the shape's outward orientation (the one [`SurfaceHit`] reports).
    pub normal: Vec3,
    /// Density of the point per unit world-space area.
    pub pdf: f32,
    /// Surface parameterisation at the point, as [`SurfaceHit::uv`].
    pub uv: Vec2,
}

impl AreaSample {
    /// This point as a direction sample from `reference`: the unit direction toward it, its distance, and
    /// the area density converted to solid angle, `p_A·d²/|cos θ|` (pbrt-v4 §6.1, `Shape::Sample(ctx, u)`'s
    /// fallback). `None` when the point coincides with `reference`, is seen edge-on, or the density is not
    /// finite.
    #[inline]
    #[must_use]
    pub fn seen_from(self, reference: Vec3) -> Option<DirectionSample> {
        let offset = self.point - reference;
        let distance_squared = offset.length_squared();
        let distance = distance_squared.sqrt();
        if !(distance > 0.0) || !distance.is_finite() {
            return None;
        }
        let wi = offset / distance;
        let cos = wi.dot(self.normal).abs();
        if !(cos > 0.0) {
            return None;
        }
        let pdf = self.pdf * distance_squared / cos;
        pdf.is_finite().then_some(DirectionSample {
            surface: self,
            wi,
            distance,
            pdf,
        })
    }
}

/// A point of a shape drawn as seen from a reference point by [`Shape::sample_solid_angle`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DirectionSample {
    /// The point on the surface, its error bound, normal, area density (unused here) and uv.
    pub surface: AreaSample,
    /// Unit direction from the reference point to `surface.point`.
    pub wi: Vec3,
    /// Distance from the reference point to `surface.point`.
    pub distance: f32,
    /// Density of `wi` per unit solid angle at the reference point.
    pub pdf: f32,
}

/// [`Shape::cannot_meet_again`]'s margin: rays leaving a surface with a smaller cosine against its normal
/// (grazing it) keep their exact test of it.
pub const GRAZING_COSINE: f32 = 1e-5;

/// Every kind of primitive prism intersects.
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// A sphere or, under a non-uniform transform, an ellipsoid.
    Sphere(Sphere),
    /// An infinite plane.
    Plane(Plane),
    /// A box, axis-aligned in its object space.
    Cuboid(Cuboid),
    /// One triangle (of a mesh or on its own).
    Triangle(Triangle),
    /// A flat disc, optionally with a hole; two-sided.
    Disc(Disc),
    /// A cylinder, open or closed by its end caps; elliptic under a non-uniform transform.
    Cylinder(Cylinder),
    /// A truncated or pointed cone, open or closed by its end caps.
    Cone(Cone),
}

impl Shape {
    /// World-space bounds; `None` for unbounded shapes (planes), which the BVH keeps aside.
    #[must_use]
    pub fn bounds(&self) -> Option<Bounds3> {
        match self {
            Self::Sphere(s) => Some(s.bounds()),
            Self::Plane(_) => None,
            Self::Cuboid(c) => Some(c.bounds()),
            Self::Triangle(t) => Some(t.bounds()),
            Self::Disc(d) => Some(d.bounds()),
            Self::Cylinder(c) => Some(c.bounds()),
            Self::Cone(c) => Some(c.bounds()),
        }
    }

    /// Whether a ray spawned off this shape's surface, its origin offset to the side its direction points
    /// to, can never hit the shape again, given `cos_outward`, the direction's cosine against the hit's
    /// geometric normal as the shape orients it (outward, but for a sphere with inward normals,
    /// [`Sphere::inward`]): a flat shape (plane, triangle, disc) lies in the plane the ray leaves,
    /// and a convex solid (sphere or ellipsoid, box) behind the tangent plane a ray leaving its outside
    /// moves away from. Queries then skip the shape's exact test, whose answer is known. Rays within
    /// [`GRAZING_COSINE`] of the tangent plane keep it: the `f32` normal the cosine is measured against is
    /// off the shape's own (the `f64` plane of a plane or box face, the triangle's exact plane) by ~10⁻⁷,
    /// so such a ray may in fact cross the surface far away, which the test, not this rule, decides.
    #[inline]
    #[must_use]
    pub fn cannot_meet_again(&self, cos_outward: f32) -> bool {
        match self {
            Self::Plane(_) | Self::Triangle(_) | Self::Disc(_) => {
                cos_outward.abs() > GRAZING_COSINE
            }
            // An inward-facing sphere's normal points into the solid: its outside is behind it.
            Self::Sphere(s) if s.inward => cos_outward < -GRAZING_COSINE,
            Self::Sphere(_) | Self::Cuboid(_) => cos_outward > GRAZING_COSINE,
            // Open ones are not convex; closed ones are left to their exact test.
            Self::Cylinder(_) | Self::Cone(_) => false,
        }
    }

    /// The nearest hit with `0 < t < t_max`, if any.
    #[inline]
    #[must_use]
    pub fn intersect(&self, ray: &Ray, t_max: f32) -> Option<Candidate> {
        match self {
            Self::Sphere(s) => s.intersect(ray, t_max),
            Self::Plane(p) => p.intersect(ray, t_max),
            Self::Triangle(t) => t.intersect(ray, t_max),
            _ => self.intersect_other(ray, t_max),
        }
    }

    /// [`Shape::intersect`] for boxes, discs, cylinders and cones, kept out of line: inlined beside the
    /// sphere, plane and triangle tests, their register-hungry code gave every call of `intersect` a
    /// prologue saving six registers and a 184-byte frame (about 20 instructions per test, 4 % of a
    /// render of scenes/whitted.toml).
    #[inline(never)]
    fn intersect_other(&self, ray: &Ray, t_max: f32) -> Option<Candidate> {
        match self {
            Self::Cuboid(c) => c.intersect(ray, t_max),
            Self::Disc(d) => d.intersect(ray, t_max),
            Self::Cylinder(c) => c.intersect(ray, t_max),
            Self::Cone(c) => c.intersect(ray, t_max),
            Self::Sphere(s) => s.intersect(ray, t_max),
            Self::Plane(p) => p.intersect(ray, t_max),
            Self::Triangle(t) => t.intersect(ray, t_max),
        }
    }

    /// Full surface geometry of a candidate returned by [`Shape::intersect`] for the same ray.
    #[must_use]
    pub fn surface(&self, ray: &Ray, candidate: &Candidate) -> SurfaceHit {
        match self {
            Self::Sphere(s) => s.surface(ray, candidate),
            Self::Plane(p) => p.surface(ray, candidate),
            Self::Cuboid(c) => c.surface(ray, candidate),
            Self::Triangle(t) => t.surface(ray, candidate),
            Self::Disc(d) => d.surface(ray, candidate),
            Self::Cylinder(c) => c.surface(ray, candidate),
            Self::Cone(c) => c.surface(ray, candidate),
        }
    }

    /// The hit's geometry (distance, point, error bound, normals) for shading that does not read the
    /// parameterisation: `uv` and `dpdu` may be left zero where computing them costs (spheres, planes,
    /// triangles).
    #[inline]
    #[must_use]
    pub fn surface_geometry(&self, ray: &Ray, candidate: &Candidate) -> SurfaceHit {
        match self {
            Self::Sphere(s) => s.surface_geometry(ray, candidate),
            Self::Plane(p) => p.surface_geometry(ray, candidate),
            Self::Triangle(t) => t.surface_geometry(ray, candidate),
            _ => self.surface(ray, candidate),
        }
    }

    /// World-space surface area of the shapes that can be sampled (spheres and ellipsoids, discs, triangles,
    /// boxes); `None` for planes, cylinders and cones, which cannot carry area lights.
    #[must_use]
    pub fn area(&self) -> Option<f64> {
        match self {
            Self::Sphere(s) => Some(s.area()),
            Self::Cuboid(c) => Some(c.area()),
            Self::Triangle(t) => Some(t.area()),
            Self::Disc(d) => Some(d.area()),
            Self::Plane(_) | Self::Cylinder(_) | Self::Cone(_) => None,
        }
    }

    /// A point of the surface from `u ∈ [0, 1)²`: uniform by world-space area for spheres, discs, triangles
    /// and boxes under any affine transform (an affine map scales every area of a plane by one factor), and
    /// for ellipsoids (spheres under a transform that is not a similarity) uniform on the object-space sphere
    /// with the exact, non-uniform, world-space density. `None` for shapes without [`Shape::area`].
    #[inline]
    #[must_use]
    pub fn sample_area(&self, u: Vec2) -> Option<AreaSample> {
        match self {
            Self::Sphere(s) => Some(s.sample_area(u)),
            Self::Cuboid(c) => Some(c.sample_area(u)),
            Self::Triangle(t) => Some(t.sample_area(u)),
            Self::Disc(d) => Some(d.sample_area(u)),
            Self::Plane(_) | Self::Cylinder(_) | Self::Cone(_) => None,
        }
    }

    /// Density per unit area of [`Shape::sample_area`] at a point on the surface (0 for shapes that cannot
    /// be sampled).
    #[inline]
    #[must_use]
    pub fn pdf_area(&self, point: Vec3) -> f32 {
        match self {
            Self::Sphere(s) => s.pdf_area(point),
            Self::Triangle(t) => t.area_pdf(),
            Self::Cuboid(_) | Self::Disc(_) => self.area().map_or(0.0, |a| (1.0 / a) as f32),
            Self::Plane(_) | Self::Cylinder(_) | Self::Cone(_) => 0.0,
        }
    }

    /// A point of the surface as seen from `reference`, with the density of its direction per unit solid
    /// angle: spheres (without a non-similarity transform) seen from outside sample the cone of directions
    /// that meets them uniformly (pbrt-v4 `Sphere::Sample(ctx, u)`, Mitsuba `Sphere::sample_direction`), every
    /// direction of which reaches the visible cap; every other case draws [`Shape::sample_area`] and converts
    /// its density by `d²/|cos θ|`. `None` when the point coincides with `reference` or is seen edge-on.
    #[inline]
    #[must_use]
    pub fn sample_solid_angle(&self, reference: Vec3, u: Vec2) -> Option<DirectionSample> {
        if let Self::Sphere(s) = self
            && let Some(sample) = s.sample_cone(reference, u)
        {
            return Some(sample);
        }
        // Triangles (meshes, the common emitters) by a test rather than through the jump table.
        let surface = if let Self::Triangle(t) = self {
            t.sample_area(u)
        } else {
            self.sample_area(u)?
        };
        surface.seen_from(reference)
    }

    /// Density per unit solid angle at `reference` of [`Shape::sample_solid_angle`] choosing the surface
    /// point `point` (with unit geometric normal `normal`), as when a ray from `reference` hits it.
    #[inline]
    #[must_use]
    pub fn pdf_solid_angle(&self, reference: Vec3, point: Vec3, normal: Vec3) -> f32 {
        if let Self::Sphere(s) = self
            && let Some(pdf) = s.cone_pdf(reference)
        {
            return pdf;
        }
        let offset = point - reference;
        let distance_squared = offset.length_squared();
        let cos = offset.dot(normal).abs() / distance_squared.sqrt();
        if !(cos > 0.0) || !(distance_squared > 0.0) {
            return 0.0;
        }
        let pdf = self.pdf_area(point) * distance_squared / cos;
        if pdf.is_finite() { pdf } else { 0.0 }
    }

    /// Short name of the shape kind, for diagnostics.
    #[must_use]
    pub fn kind_name(&self) -> &'static str {
        match self {
            Self::Sphere(_) => "sphere",
            Self::Plane(_) => "plane",
            Self::Cuboid(_) => "box",
            Self::Triangle(_) => "triangle",
            Self::Disc(_) => "disc",
            Self::Cylinder(_) => "cylinder",
            Self::Cone(_) => "cone",
        }
    }
}

/// The world point of an object-space point computed in double precision, rounded to `f32`, and a
/// per-component bound on its error: the rounding to `f32` plus the double-precision work, relative to the
/// magnitudes of the terms of `M·local + t` (`local_magnitude` bounds the terms that produced `local`).
#[inline]
pub(crate) fn world_point_and_error(
    transform: &Transform,
    local: DVec3,
    local_magnitude: DVec3,
) -> (Vec3, Vec3) {
    let map = &transform.world_from_object;
    let m = map.matrix3;
    let magnitude = m.x_axis.abs() * local_magnitude.x
        + m.y_axis.abs() * local_magnitude.y
        + m.z_axis.abs() * local_magnitude.z
        + map.translation.abs();
    let point = map.transform_point3(local).as_vec3();
    (point, f64_point_error(point, magnitude))
}

/// How far inside the edges of its face a hit point must stay, per object axis (object units), so that rays
/// spawned from it start inside every face of a closed solid, not only the one it lies on. A hit within
/// rounding of a box edge or of a cylinder's or cone's rim could otherwise be offset out through the
/// neighbouring face and escape the solid (or re-enter it). The spawned origin can lie up to the rounding
/// error plus the offset from the exact surface point, at most twice the ℓ¹ size of the world error box;
/// mapped to object space, that is the margin.
#[inline]
pub(crate) fn edge_margin(transform: &Transform, point_error: Vec3) -> DVec3 {
    let reach = 2.0 * f64::from(point_error.x + point_error.y + point_error.z);
    let m = transform.object_from_world.matrix3;
    (m.x_axis.abs() + m.y_axis.abs() + m.z_axis.abs()) * reach
}

/// `value` clamped to `[low + margin, high − margin]`, or the middle of `[low, high]` when the margins
/// overlap (a face narrower than its own rounding error).
#[inline]
pub(crate) fn clamp_inside(value: f64, low: f64, high: f64, margin: f64) -> f64 {
    if low + margin <= high - margin {
        value.clamp(low + margin, high - margin)
    } else {
        0.5 * (low + high)
    }
}

#[cfg(test)]
mod tests {
    use glam::{DAffine3, DMat3};

    use super::*;
    use crate::math::sampling::Pcg32;
    use crate::math::{Ray, SpawnOrigins, Transform};

    fn unit_vector(rng: &mut Pcg32) -> Vec3 {
        loop {
            let v = Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) * 2.0 - 1.0;
            if v.length_squared() > 1e-4 && v.length_squared() <= 1.0 {
                return v.normalize();
            }
        }
    }

    fn transform(matrix: DMat3, offset: DVec3) -> Transform {
        Transform::from_world_from_object(DAffine3::from_mat3_translation(matrix, offset))
            .expect("invertible")
    }

    /// Every shape kind `cannot_meet_again` answers for, some under rotations, non-uniform scales and
    /// mirroring transforms (a negative determinant must not turn a solid's outside in).
    fn shapes() -> Vec<Shape> {
        let skew = DMat3::from_cols(
            DVec3::new(1.7, 0.2, 0.0),
            DVec3::new(-0.3, 0.6, 0.4),
            DVec3::new(0.1, -0.2, 1.2),
        );
        let mirror = DMat3::from_diagonal(DVec3::new(-1.0, 1.0, 1.0)) * skew;
        let offset = DVec3::new(0.3, -0.2, 0.5);
        vec![
            Shape::Sphere(Sphere::new(offset, 1.3, &Transform::IDENTITY)),
            Shape::Sphere(Sphere::new(DVec3::ZERO, 1.0, &transform(skew, offset))),
            Shape::Sphere(Sphere::new(DVec3::ZERO, 1.0, &transform(mirror, offset))),
            // Normals turned inward (Mitsuba's flipped sphere), plain and under a transform.
            Shape::Sphere(Sphere::new(offset, 1.3, &Transform::IDENTITY).with_inward_normals()),
            Shape::Sphere(
                Sphere::new(DVec3::ZERO, 1.0, &transform(skew, offset)).with_inward_normals(),
            ),
            Shape::Cuboid(Cuboid::new(-DVec3::ONE, DVec3::ONE, &Transform::IDENTITY)),
            Shape::Cuboid(Cuboid::new(
                -DVec3::ONE,
                DVec3::ONE,
                &transform(skew, offset),
            )),
            Shape::Cuboid(Cuboid::new(
                -DVec3::ONE,
                DVec3::ONE,
                &transform(mirror, offset),
            )),
            Shape::Triangle(Triangle::new(
                [
                    Vec3::new(-1.0, -0.8, 0.2),
                    Vec3::new(1.3, -0.5, -0.4),
                    Vec3::new(0.1, 1.2, 0.6),
                ],
                None,
                None,
            )),
            Shape::Disc(Disc::new(
                offset,
                DVec3::new(0.3, 1.0, -0.2),
                1.1,
                0.0,
                &Transform::IDENTITY,
            )),
            Shape::Plane(Plane::new(
                DVec3::new(0.2, 1.0, 0.1),
                0.4,
                &Transform::IDENTITY,
            )),
        ]
    }

    /// Where `cannot_meet_again` says a ray spawned off a hit cannot hit its shape again, the shape's own
    /// test agrees: for rays from far away and from inside the solids, the mirror and shadow-like rays the
    /// integrators spawn on either side, grazing ones among them, and segments toward point targets.
    #[test]
    fn rays_leaving_a_shape_where_it_says_they_cannot_meet_it_again_miss_it() {
        let mut rng = Pcg32::new(3, 9);
        let mut checked = 0;
        for (kind, shape) in shapes().iter().enumerate() {
            for _ in 0..2000 {
                // Aimed at a point near the shape, from far away or (for the solids) from inside.
                let target = Vec3::new(0.3, -0.2, 0.5) + unit_vector(&mut rng) * 0.9;
                let origin = if rng.next_f32() < 0.3 {
                    Vec3::new(0.3, -0.2, 0.5) + unit_vector(&mut rng) * 0.2
                } else {
                    target + unit_vector(&mut rng) * 8.0
                };
                let ray = Ray::new(origin, (target - origin).normalize());
                let Some(candidate) = shape.intersect(&ray, f32::INFINITY) else {
                    continue;
                };
                let surface = shape.surface(&ray, &candidate);
                let outward = surface.geometric_normal;
                let exiting = ray.direction.dot(outward) > 0.0;
                let facing = if exiting { -outward } else { outward };
                let origins = SpawnOrigins::new(surface.point, surface.point_error.into(), facing);
                for _ in 0..8 {
                    let mut direction = unit_vector(&mut rng);
                    if rng.next_f32() < 0.3 {
                        // Grazing: nearly in the tangent plane, on either side.
                        let tangent =
                            (direction - direction.dot(facing) * facing).normalize_or(Vec3::X);
                        // Across the grazing margin, and exactly in the plane.
                        let lift = (rng.next_f32() - 0.5) * 1e-4 * f32::from(rng.next_f32() < 0.9);
                        direction = (tangent + lift * facing).normalize();
                    }
                    // Offset to the side the direction points to, as the integrators spawn.
                    let leaving = Ray::new(origins.toward(direction), direction);
                    let cos_outward = direction.dot(outward);
                    if shape.cannot_meet_again(cos_outward) {
                        assert!(
                            shape.intersect(&leaving, f32::INFINITY).is_none(),
                            "shape {kind} ({}) hit again by a ray leaving it at cosine \
                             {cos_outward}: {leaving:?}",
                            shape.kind_name(),
                        );
                        checked += 1;
                    }
                    // A shadow segment toward a point (`Ray::spawn_to_point_from` takes the side of
                    // the unnormalised offset), the rule asked with the unit direction, as `RayTree`.
                    let light = surface.point + direction * (0.01 + 5.0 * rng.next_f32());
                    let (segment, length) = Ray::spawn_to_point_from(&origins, light);
                    let cos_outward = (light - surface.point).normalize().dot(outward);
                    if shape.cannot_meet_again(cos_outward) {
                        assert!(
                            shape.intersect(&segment, length).is_none(),
                            "shape {kind} ({}) blocks a shadow segment leaving it: {segment:?}",
                            shape.kind_name(),
                        );
                    }
                }
            }
        }
        assert!(checked > 50_000, "only {checked} rays checked");
    }

    #[test]
    fn only_flat_shapes_and_convex_solids_left_outward_and_not_grazing_cannot_be_met_again() {
        for shape in shapes() {
            let flat = matches!(shape, Shape::Plane(_) | Shape::Triangle(_) | Shape::Disc(_));
            // Against an inward normal, leaving the outside is a negative cosine.
            let outward = if matches!(&shape, Shape::Sphere(s) if s.inward) {
                -1.0
            } else {
                1.0
            };
            assert!(shape.cannot_meet_again(0.5 * outward));
            assert_eq!(
                shape.cannot_meet_again(-0.5 * outward),
                flat,
                "{}",
                shape.kind_name()
            );
            // Grazing rays keep their test, on either side.
            for cos in [0.0, 1e-6, -1e-6, GRAZING_COSINE, -GRAZING_COSINE, f32::NAN] {
                assert!(
                    !shape.cannot_meet_again(cos),
                    "{} at {cos}",
                    shape.kind_name()
                );
            }
        }
        for open in [true, false] {
            let cylinder = Shape::Cylinder(Cylinder::new(
                DVec3::ZERO,
                DVec3::Y,
                1.0,
                open,
                &Transform::IDENTITY,
            ));
            assert!(!cylinder.cannot_meet_again(0.5) && !cylinder.cannot_meet_again(-0.5));
        }
    }
}
