//! The search of a scene of a few bounded primitives: their bounding spheres side by side, four to a SIMD
//! register, instead of a BVH.
//!
//! A BVH over a handful of primitives is one node whose four boxes every ray tests, sorting the boxes it
//! enters by distance. A box passes many rays that miss the primitive inside (a sphere's cross-section is
//! about half its box's, averaged over directions), and each of those pays the primitive's exact test.
//! Here each ray asks, for four primitives at once, whether its segment comes within a primitive's
//! bounding sphere: the distance from the centre to the ray's line (through a cross product, which keeps
//! its precision for rays from far away) and the extent along it. For a sphere the bounding sphere is the
//! sphere itself, so the exact test runs only for rays whose line meets it. The test is conservative
//! (every radius is padded beyond the test's own rounding), and it only chooses which primitives the exact
//! tests see, so a query finds the hit the BVH finds (of two primitives at exactly the same distance, the
//! first given, where the BVH reports the first it reaches).

use glam::{Vec3, Vec4};

use super::NodeCounter;
use crate::math::Ray;
use crate::shapes::Shape;

/// Four primitives' bounding spheres in structure-of-arrays form: lane `i` of every vector belongs to
/// `primitives[i]`.
#[derive(Clone, Copy, Debug)]
struct SphereQuad {
    /// Centres, per axis.
    center: [Vec4; 3],
    /// Radii, padded to cover the rounding of the centres to `f32`.
    radius: Vec4,
    /// The primitives' indices among the aggregate's shapes.
    primitives: [u32; 4],
    /// Bit `i` set when lane `i` holds a primitive.
    occupied: u32,
}

/// The bounding spheres of a few primitives, four to a group ([`BoundingSpheres::MAX_PRIMITIVES`] at
/// most), searched by every ray in place of a BVH.
#[derive(Clone, Debug, Default)]
pub struct BoundingSpheres {
    quads: Vec<SphereQuad>,
}

/// Relative padding of every radius: far beyond the few `f32` roundings of a centre, an origin's
/// difference from it and a cross product (each ~6·10⁻⁸ relative).
const RELATIVE_MARGIN: f32 = 1e-5;

impl BoundingSpheres {
    /// Most primitives searched this way. Measured on scenes/whitted.toml's floor with a grid of spheres
    /// under its two point lights (portable build, one thread): 8 spheres render 2.8 % faster than
    /// through the BVH, 12 and 16 spheres 10–11 %; 32 spheres 9 % slower, 64 spheres 10 % slower.
    pub const MAX_PRIMITIVES: usize = 16;

    /// The bounding spheres of `shapes[i]` for every `i` of `bounded`, or `None` unless there are one to
    /// [`Self::MAX_PRIMITIVES`] of them, each about as tight as its box ([`bounding_sphere`]): a flat
    /// shape's sphere is far looser (a floor rectangle's holds the whole room), and a scene with one
    /// traces faster through the BVH.
    #[must_use]
    pub fn new(shapes: &[Shape], bounded: &[u32]) -> Option<Self> {
        if bounded.is_empty() || bounded.len() > Self::MAX_PRIMITIVES {
            return None;
        }
        let mut quads = Vec::new();
        for group in bounded.chunks(4) {
            let mut quad = SphereQuad {
                center: [Vec4::ZERO; 3],
                radius: Vec4::ZERO,
                primitives: [0; 4],
                occupied: 0,
            };
            for (lane, &index) in group.iter().enumerate() {
                let (center, radius) = bounding_sphere(&shapes[index as usize])?;
                for axis in 0..3 {
                    quad.center[axis][lane] = center[axis];
                }
                quad.radius[lane] = radius;
                quad.primitives[lane] = index;
                quad.occupied |= 1 << lane;
            }
            quads.push(quad);
        }
        Some(Self { quads })
    }

    /// How many primitives are searched this way.
    #[must_use]
    pub fn len(&self) -> usize {
        self.quads
            .iter()
            .map(|quad| quad.occupied.count_ones() as usize)
            .sum()
    }

    /// Whether no primitive is (never: [`BoundingSpheres::new`] makes none for an empty scene).
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.quads.is_empty()
    }

    /// Calls `visit` with every primitive whose bounding sphere the ray's segment `(0, t_max)` may meet,
    /// in the order they were given, until it returns `true`; returns whether one did. `counter` is told
    /// of every group of four tested, the work of one 4-wide BVH node.
    #[inline(always)]
    pub fn visit_candidates(
        &self,
        ray: &Ray,
        t_max: f32,
        counter: &mut impl NodeCounter,
        mut visit: impl FnMut(u32) -> bool,
    ) -> bool {
        let direction = ray.direction;
        let length_squared = direction.length_squared();
        let length = Vec4::splat(length_squared.sqrt());
        let length_squared = Vec4::splat(length_squared);
        let reach_limit = Vec4::splat(t_max) * length_squared;
        let [dx, dy, dz] = direction.to_array().map(Vec4::splat);
        let [ox, oy, oz] = ray.origin.to_array().map(Vec4::splat);
        for quad in &self.quads {
            counter.visit_node();
            let vx = quad.center[0] - ox;
            let vy = quad.center[1] - oy;
            let vz = quad.center[2] - oz;
            // |v × d|² is the squared distance from the centre to the line times |d|².
            let cx = vy * dz - vz * dy;
            let cy = vz * dx - vx * dz;
            let cz = vx * dy - vy * dx;
            let distance_squared = cx * cx + cy * cy + cz * cz;
            let radius = quad.radius + RELATIVE_MARGIN * (vx.abs() + vy.abs() + vz.abs());
            let off_line = distance_squared.cmpgt(radius * radius * length_squared);
            // v·d is the closest approach's parameter times |d|²; the sphere spans ±r·|d| around it.
            let along = vx * dx + vy * dy + vz * dz;
            let reach = radius * length;
            let behind = (along + reach).cmplt(Vec4::ZERO);
            let beyond = (along - reach).cmpgt(reach_limit);
            // Culled only where a comparison says so: a NaN (a degenerate ray) leaves the primitive to its
            // exact test.
            let mut candidates = !(off_line | behind | beyond).bitmask() & quad.occupied;
            while candidates != 0 {
                let lane = candidates.trailing_zeros() as usize;
                if visit(quad.primitives[lane]) {
                    return true;
                }
                candidates &= candidates - 1;
            }
        }
        false
    }
}

/// Most a bounding sphere's cross-section may exceed the mean cross-section of the primitive's box (a
/// quarter of its surface area: Cauchy's formula for convex bodies), as a measure of how many more rays
/// it lets through to the exact test. A sphere's own is 0.52 of its box's and a cube's 1.57; a square's
/// is 3.14 (its box is flat).
const MOST_LOOSENESS: f32 = 1.6;

/// A sphere around `shape` in `f32`, padded: a sphere's own (untransformed, or under a similarity
/// transform, which is baked into it), else the sphere through the corners of its bounding box; `None`
/// for unbounded shapes and where that sphere is much looser than the box ([`MOST_LOOSENESS`]).
fn bounding_sphere(shape: &Shape) -> Option<(Vec3, f32)> {
    let bounds = shape.bounds()?;
    let (center, radius) = match shape {
        Shape::Sphere(sphere) if sphere.transform.is_none() => {
            (sphere.center.as_vec3(), sphere.radius as f32)
        }
        _ => (
            (bounds.min + bounds.max) * 0.5,
            (bounds.max - bounds.min).length() * 0.5,
        ),
    };
    let box_cross_section = bounds.surface_area() / 4.0;
    if !(std::f32::consts::PI * radius * radius <= MOST_LOOSENESS * box_cross_section) {
        return None;
    }
    // The centre's rounding to f32 (half an ulp of each coordinate) and the radius's, with room to spare.
    let padding = RELATIVE_MARGIN * (radius + center.abs().element_sum());
    let radius = radius + padding;
    (radius.is_finite() && center.is_finite()).then_some((center, radius))
}

#[cfg(test)]
mod tests {
    use glam::DVec3;

    use super::*;
    use crate::accel::{Aggregate, NoNodeCount, Traversal};
    use crate::math::Transform;
    use crate::math::error_bounds::offset_ray_origin;
    use crate::math::sampling::Pcg32;
    use crate::shapes::{Cuboid, Plane, Sphere, Triangle};

    fn sphere(center: DVec3, radius: f64) -> Shape {
        Shape::Sphere(Sphere::new(center, radius, &Transform::IDENTITY))
    }

    fn unit_vector(rng: &mut Pcg32) -> Vec3 {
        loop {
            let v = Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) * 2.0 - 1.0;
            if v.length_squared() > 1e-4 && v.length_squared() <= 1.0 {
                return v.normalize();
            }
        }
    }

    /// The candidates a ray gets, as a list of primitive indices.
    fn candidates(spheres: &BoundingSpheres, ray: &Ray, t_max: f32) -> Vec<u32> {
        let mut found = Vec::new();
        spheres.visit_candidates(ray, t_max, &mut NoNodeCount, |index| {
            found.push(index);
            false
        });
        found
    }

    /// A ray the sphere test is hard on: grazing the silhouette, starting on the surface (offset off it as
    /// the integrators spawn), inside, or from far away.
    fn hard_ray(rng: &mut Pcg32, center: Vec3, radius: f32, k: usize) -> Ray {
        match k % 4 {
            0 => {
                // Aimed at a point just inside or outside the silhouette seen from a random origin.
                let origin = center + unit_vector(rng) * radius * (1.5 + 20.0 * rng.next_f32());
                let to_center = (center - origin).normalize();
                let side = to_center.any_orthonormal_vector();
                let offset = radius * (1.0 + (rng.next_f32() - 0.5) * 2e-5);
                Ray::new(origin, (center + side * offset - origin).normalize())
            }
            1 => {
                // Leaving the surface, outward or into the sphere.
                let normal = unit_vector(rng);
                let point = center + normal * radius;
                let direction = unit_vector(rng);
                let error = Vec3::splat(1e-6 * (point.abs().max_element() + radius));
                Ray::new(
                    offset_ray_origin(point, error, normal, direction),
                    direction,
                )
            }
            2 => Ray::new(
                center + unit_vector(rng) * radius * rng.next_f32(),
                unit_vector(rng),
            ),
            _ => {
                let origin = center + unit_vector(rng) * 1e4;
                let target = center + unit_vector(rng) * radius * 1.001;
                Ray::new(origin, (target - origin).normalize())
            }
        }
    }

    #[test]
    fn every_sphere_a_ray_hits_is_a_candidate() {
        let mut rng = Pcg32::new(3, 11);
        let mut hits = 0;
        let mut misses = 0;
        for scene in 0..400 {
            // Scales from tiny spheres near the origin to large ones far from it.
            let scale = [1e-3, 1.0, 50.0, 1e3][scene % 4];
            let shapes: Vec<Shape> = (0..1 + scene % 8)
                .map(|_| {
                    let center = (Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) * 6.0
                        - 3.0)
                        * scale;
                    sphere(
                        center.as_dvec3(),
                        f64::from((0.01 + 2.0 * rng.next_f32()) * scale),
                    )
                })
                .collect();
            let bounded: Vec<u32> = (0..shapes.len() as u32).collect();
            let spheres = BoundingSpheres::new(&shapes, &bounded).expect("spheres are searched so");
            assert_eq!(spheres.len(), shapes.len());
            for k in 0..200 {
                let target = (rng.next_f32() * shapes.len() as f32) as usize % shapes.len();
                let Shape::Sphere(s) = &shapes[target] else {
                    unreachable!()
                };
                let ray = hard_ray(&mut rng, s.center.as_vec3(), s.radius as f32, k);
                let t_max = [f32::INFINITY, 1.0 * scale, 0.1 * scale][k % 3];
                let found = candidates(&spheres, &ray, t_max);
                for (index, shape) in shapes.iter().enumerate() {
                    if shape.intersect(&ray, t_max).is_some() {
                        hits += 1;
                        assert!(
                            found.contains(&(index as u32)),
                            "sphere {index} of {shapes:?} hit by {ray:?} before {t_max} but not a candidate"
                        );
                    } else if !found.contains(&(index as u32)) {
                        misses += 1;
                    }
                }
            }
        }
        // Both outcomes were exercised, and the test culls.
        assert!(
            hits > 20_000 && misses > 20_000,
            "{hits} hits, {misses} culled"
        );
    }

    #[test]
    fn an_aggregate_of_spheres_finds_what_brute_force_finds() {
        let mut rng = Pcg32::new(5, 7);
        for count in 1..=BoundingSpheres::MAX_PRIMITIVES {
            let mut shapes: Vec<Shape> = (0..count)
                .map(|_| {
                    let center =
                        Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) * 4.0 - 2.0;
                    sphere(center.as_dvec3(), f64::from(0.2 + 0.6 * rng.next_f32()))
                })
                .collect();
            shapes.push(Shape::Plane(Plane::new(
                DVec3::Y,
                -2.5,
                &Transform::IDENTITY,
            )));
            let searched = Aggregate::new(shapes.clone(), Traversal::Bvh);
            assert!(searched.bounding_spheres().is_some());
            let reference = Aggregate::new(shapes, Traversal::BruteForce);
            assert!(reference.bounding_spheres().is_none());
            for k in 0..4000 {
                let origin = unit_vector(&mut rng) * (1.0 + 4.0 * rng.next_f32());
                let ray = Ray::new(origin, unit_vector(&mut rng));
                let t_max = [f32::INFINITY, 2.0, 0.5][k % 3];
                let bits = |hit: Option<(u32, crate::shapes::Candidate)>| {
                    hit.map(|(index, c)| (index, c.t.to_bits(), c.t_precise.to_bits()))
                };
                assert_eq!(
                    bits(searched.closest_hit(&ray, t_max, |_| true)),
                    bits(reference.closest_hit(&ray, t_max, |_| true)),
                    "{ray:?}"
                );
                // Shadow queries among the primitives an `accept` admits (every other one).
                let odd = |index: u32| index % 2 == 1;
                assert_eq!(
                    searched.any_hit(&ray, t_max, odd),
                    reference.any_hit(&ray, t_max, odd),
                    "{ray:?}"
                );
                assert_eq!(
                    bits(searched.closest_hit(&ray, t_max, odd)),
                    bits(reference.closest_hit(&ray, t_max, odd)),
                    "{ray:?}"
                );
            }
        }
    }

    #[test]
    fn degenerate_rays_cull_nothing() {
        let shapes = [sphere(DVec3::ZERO, 1.0), sphere(DVec3::X * 5.0, 1.0)];
        let spheres = BoundingSpheres::new(&shapes, &[0, 1]).expect("spheres");
        // A zero direction makes the extent test 0·∞ = NaN, a NaN origin every test NaN: both leave the
        // primitives to their exact tests rather than culling them.
        for ray in [
            Ray::new(Vec3::new(0.0, 3.0, 0.0), Vec3::ZERO),
            Ray::new(Vec3::NAN, Vec3::X),
        ] {
            assert_eq!(candidates(&spheres, &ray, f32::INFINITY), [0, 1], "{ray:?}");
        }
        // A clear miss is culled.
        let ray = Ray::new(Vec3::new(0.0, 3.0, 0.0), Vec3::X);
        assert!(candidates(&spheres, &ray, f32::INFINITY).is_empty());
    }

    #[test]
    fn many_or_flat_primitives_keep_the_bvh() {
        let spheres: Vec<Shape> = (0..=BoundingSpheres::MAX_PRIMITIVES)
            .map(|k| sphere(DVec3::new(k as f64 * 3.0, 0.0, 0.0), 1.0))
            .collect();
        let all: Vec<u32> = (0..spheres.len() as u32).collect();
        assert!(BoundingSpheres::new(&spheres, &all).is_none());
        assert!(BoundingSpheres::new(&spheres, &all[..all.len() - 1]).is_some());
        assert!(BoundingSpheres::new(&spheres, &[]).is_none());
        // A cube's bounding sphere is about as tight as its box; a triangle's (a flat box) is not.
        let cube = Shape::Cuboid(Cuboid::new(DVec3::ZERO, DVec3::ONE, &Transform::IDENTITY));
        assert!(BoundingSpheres::new(&[cube], &[0]).is_some());
        let triangle = Shape::Triangle(Triangle::new([Vec3::ZERO, Vec3::X, Vec3::Y], None, None));
        assert!(BoundingSpheres::new(&[spheres[0].clone(), triangle], &[0, 1]).is_none());
    }
}
