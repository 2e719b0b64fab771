//! The search of a scene of a few spheres: the spheres side by side, four to a SIMD register, instead of
//! a BVH.
//!
//! A BVH over a handful of primitives is one node (or a few) whose four boxes every ray tests, sorting the
//! boxes it enters by distance. A box passes many rays that miss the sphere inside (a sphere's
//! cross-section is about half its box's, averaged over directions), and each of those pays the sphere's
//! exact test in double precision. Here each ray asks, for four spheres at once, whether its segment comes
//! within a sphere: the distance from the centre to the ray's line (through a cross product, which keeps
//! its precision for rays from far away) and the extent along it, so the exact test runs only for rays
//! whose line meets the sphere. The test is conservative (every radius is padded beyond the test's own
//! rounding; a NaN or an underflow culls nothing), and it only chooses which spheres the exact tests see,
//! so a query finds the hit the BVH finds (of two primitives at exactly the same distance, the first
//! given, where the BVH reports the first it reaches).
//!
//! Only spheres: other shapes' bounding spheres are looser than their boxes (a floor rectangle's holds
//! the whole room; a version that took every shape with a box-corner sphere made scenes with rectangles
//! up to 24 % slower).

use glam::{Vec3, Vec4};

use super::NodeCounter;
use crate::math::Ray;
use crate::shapes::triangle_pack::lanes;
use crate::shapes::{Shape, Sphere};

/// Four spheres in structure-of-arrays form: lane `i` of every vector belongs to `primitives[i]`.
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

/// A few spheres, four to a group ([`BoundingSpheres::MAX_PRIMITIVES`] at most), searched by every ray
/// in place of a BVH.
#[derive(Clone, Debug, Default)]
pub struct BoundingSpheres {
    quads: Vec<SphereQuad>,
}

/// Relative padding of every radius: far beyond the few `f32` roundings of a centre, an origin's
/// difference from it and a cross product (each ~6·10⁻⁸ relative). The unit tests still pass with 10⁻⁷
/// and fail with none.
const RELATIVE_MARGIN: f32 = 1e-5;

/// Below this `r²·|d|²` a lane culls nothing: products that small may have lost bits to underflow (a
/// sphere of radius 10⁻¹⁵ or a direction of length 10⁻¹⁵ and below; the integrators' rays have unit
/// directions).
const SMALLEST_CULLED_SCALE: f32 = 1e-30;

impl BoundingSpheres {
    /// Most primitives searched this way. Measured on scenes/whitted.toml's floor with a grid of spheres
    /// under its two point lights (portable build, one thread): 8 spheres render 2.8 % faster than
    /// through the BVH, 12 and 16 spheres 10–11 %; 32 spheres 9 % slower, 64 spheres 10 % slower.
    pub const MAX_PRIMITIVES: usize = 16;

    /// The spheres `shapes[i]` for every `i` of `bounded`, or `None` unless there are one to
    /// [`Self::MAX_PRIMITIVES`] of them and all are spheres (untransformed or under a similarity transform,
    /// which [`Sphere::new`] bakes into centre and radius; not ellipsoids).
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
                let Shape::Sphere(sphere) = &shapes[index as usize] else {
                    return None;
                };
                let (center, radius) = padded_sphere(sphere)?;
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

    /// Whether it holds no sphere (only the `Default` one: [`BoundingSpheres::new`] makes none for an
    /// empty scene).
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
        let length_squared = Vec4::splat(direction.length_squared());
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
            let scale = radius * radius * length_squared;
            let off_line = distance_squared.cmpgt(scale);
            // v·d is the closest approach's parameter times |d|²; the sphere spans ±r·|d| around it. Both
            // ends are compared squared, with `scale` = (r·|d|)², so that no square root of |d|² delays
            // the tests (it waited on the direction's own normalisation): `v·d + r·|d| < 0` is
            // `v·d < 0 ∧ (v·d)² > r²|d|²`, and `v·d − r·|d| > t·|d|²` is `x > 0 ∧ x² > r²|d|²` with
            // `x = v·d − t·|d|²`. A square that overflows culls only where the unsquared test would (its
            // operand is then far beyond `r·|d|`); with an infinite `t`, `x` is −∞ and culls nothing.
            let along = vx * dx + vy * dy + vz * dz;
            let behind = along.cmplt(Vec4::ZERO) & (along * along).cmpgt(scale);
            let past = along - reach_limit;
            let beyond = past.cmpgt(Vec4::ZERO) & (past * past).cmpgt(scale);
            // Culled only where a comparison says so: a NaN (a degenerate ray) or a scale small enough for
            // underflow leaves the sphere to its exact test.
            let cullable = scale.cmpge(Vec4::splat(SMALLEST_CULLED_SCALE));
            let culled = (off_line | behind | beyond) & cullable;
            for lane in lanes(!culled.bitmask() & quad.occupied) {
                if visit(quad.primitives[lane]) {
                    return true;
                }
            }
        }
        false
    }
}

/// A sphere's centre and radius in `f32`, the radius padded to cover their rounding; `None` for an
/// ellipsoid (a sphere under a transform that is not a similarity) and a non-finite sphere.
fn padded_sphere(sphere: &Sphere) -> Option<(Vec3, f32)> {
    if sphere.transform.is_some() {
        return None;
    }
    let (center, radius) = (sphere.center.as_vec3(), sphere.radius as f32);
    // The centre's rounding to f32 (half an ulp of each coordinate) and the radius's, with room to spare.
    let padding = RELATIVE_MARGIN * (radius + center.abs().element_sum());
    let radius = radius + padding;
    (radius.is_finite() && center.is_finite()).then_some((center, radius))
}

#[cfg(test)]
mod tests {
    use glam::{DAffine3, DMat3, DVec3};

    use super::*;
    use crate::accel::{Aggregate, NoNodeCount, Traversal};
    use crate::math::Transform;
    use crate::math::error_bounds::offset_ray_origin;
    use crate::math::sampling::Pcg32;
    use crate::shapes::{Cuboid, Plane, Triangle};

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

    /// A ray the search is hard on, of kind `kind % 4`: grazing the silhouette from outside (its line
    /// within ±2·10⁻⁵ of the radius from the centre), leaving the surface (offset off it as the
    /// integrators spawn), from inside, or from 10⁴ radii away at the silhouette. Every other ray's
    /// direction is scaled by up to 10⁶ either way, as `Ray` allows.
    fn hard_ray(rng: &mut Pcg32, center: Vec3, radius: f32, kind: usize) -> Ray {
        let ray = match kind % 4 {
            0 => {
                let distance = radius * (1.5 + 20.0 * rng.next_f32());
                let origin = center + unit_vector(rng) * distance;
                let to_center = (center - origin).normalize();
                let side = to_center.any_orthonormal_vector();
                // The angle at which the line passes the centre at r·(1 + ε).
                let epsilon = (rng.next_f32() - 0.5) * 4e-5;
                let sine = (radius * (1.0 + epsilon) / distance).min(1.0);
                let cosine = (1.0 - sine * sine).sqrt();
                Ray::new(origin, (to_center * cosine + side * sine).normalize())
            }
            1 => {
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
                let origin = center + unit_vector(rng) * radius * 1e4;
                let target = center + unit_vector(rng) * radius * 1.000_01;
                Ray::new(origin, (target - origin).normalize())
            }
        };
        if kind.is_multiple_of(2) {
            let scale = 10f32.powf((rng.next_f32() - 0.5) * 12.0);
            Ray::new(ray.origin, ray.direction * scale)
        } else {
            ray
        }
    }

    #[test]
    fn every_sphere_a_ray_hits_is_a_candidate() {
        let mut rng = Pcg32::new(3, 11);
        let (mut hits, mut grazing_hits, mut culled) = (0, 0, 0);
        for scene_index in 0..400 {
            // Scales from tiny spheres near the origin to large ones far from it; centres and radii not
            // exactly representable in f32.
            let scale = [1e-3, 1.0, 50.0, 1e3][scene_index % 4];
            let shapes: Vec<Shape> = (0..1 + scene_index % 8)
                .map(|_| {
                    let unit = Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32());
                    let jitter = DVec3::splat(f64::from(rng.next_f32()) * 1e-9);
                    let center = ((unit * 6.0 - 3.0).as_dvec3() + jitter) * scale;
                    let radius = (f64::from(rng.next_f32()) * 2.0 + 0.01 + 1e-9) * scale;
                    sphere(center, radius)
                })
                .collect();
            let bounded: Vec<u32> = (0..shapes.len() as u32).collect();
            let spheres = BoundingSpheres::new(&shapes, &bounded).expect("spheres are searched so");
            assert_eq!(spheres.len(), shapes.len());
            for ray_index in 0..200 {
                let target = (rng.next_f32() * shapes.len() as f32) as usize % shapes.len();
                let Shape::Sphere(target_sphere) = &shapes[target] else {
                    unreachable!()
                };
                let (center, radius) =
                    (target_sphere.center.as_vec3(), target_sphere.radius as f32);
                let ray = hard_ray(&mut rng, center, radius, ray_index);
                let t_max = [f32::INFINITY, 1.0 * scale as f32, 0.1 * scale as f32][ray_index % 3]
                    / ray.direction.length();
                let found = candidates(&spheres, &ray, t_max);
                for (index, shape) in shapes.iter().enumerate() {
                    let is_candidate = found.contains(&(index as u32));
                    if shape.intersect(&ray, t_max).is_some() {
                        hits += 1;
                        grazing_hits += usize::from(index == target && ray_index % 4 == 0);
                        assert!(
                            is_candidate,
                            "sphere {index} of {shapes:?} hit by {ray:?} before {t_max} but not a candidate"
                        );
                    } else if !is_candidate {
                        culled += 1;
                    }
                }
            }
        }
        // Every kind of ray hit, grazing ones included, and the search culls.
        assert!(
            hits > 20_000 && grazing_hits > 2_000 && culled > 20_000,
            "{hits} hits ({grazing_hits} grazing), {culled} culled"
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
            for ray_index in 0..4000 {
                let origin = unit_vector(&mut rng) * (1.0 + 4.0 * rng.next_f32());
                let ray = Ray::new(origin, unit_vector(&mut rng));
                let t_max = [f32::INFINITY, 2.0, 0.5][ray_index % 3];
                let bits = |hit: Option<(u32, crate::shapes::Candidate)>| {
                    hit.map(|(index, candidate)| {
                        (index, candidate.t.to_bits(), candidate.t_precise.to_bits())
                    })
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
    fn degenerate_and_underflowing_rays_cull_nothing() {
        let shapes = [sphere(DVec3::ZERO, 1.0), sphere(DVec3::X * 5.0, 1.0)];
        let spheres = BoundingSpheres::new(&shapes, &[0, 1]).expect("spheres");
        // A zero direction makes the extent test 0·∞ = NaN, a NaN origin every test NaN: both leave the
        // spheres to their exact tests rather than culling them.
        for ray in [
            Ray::new(Vec3::new(0.0, 3.0, 0.0), Vec3::ZERO),
            Ray::new(Vec3::NAN, Vec3::X),
        ] {
            assert_eq!(candidates(&spheres, &ray, f32::INFINITY), [0, 1], "{ray:?}");
        }
        // A clear miss is culled.
        let ray = Ray::new(Vec3::new(0.0, 3.0, 0.0), Vec3::X);
        assert!(candidates(&spheres, &ray, f32::INFINITY).is_empty());
        // A direction so short that |d|² underflows to 0 (the exact test still hits, at t ≈ 10²⁶), and a
        // sphere so small that r² is subnormal.
        let far = [sphere(DVec3::new(0.0, 0.0, 1000.0), 100.0)];
        let spheres = BoundingSpheres::new(&far, &[0]).expect("spheres");
        let ray = Ray::new(Vec3::new(90.0, 0.0, 0.0), Vec3::new(0.0, 0.0, 1e-23));
        assert!(far[0].intersect(&ray, f32::INFINITY).is_some());
        assert_eq!(candidates(&spheres, &ray, f32::INFINITY), [0]);
        let tiny = [sphere(DVec3::new(0.0, 0.0, 3e-21), 1e-21)];
        let spheres = BoundingSpheres::new(&tiny, &[0]).expect("spheres");
        let ray = Ray::new(Vec3::new(0.9e-21, 0.0, 0.0), Vec3::Z);
        assert!(tiny[0].intersect(&ray, f32::INFINITY).is_some());
        assert_eq!(candidates(&spheres, &ray, f32::INFINITY), [0]);
    }

    #[test]
    fn many_spheres_or_other_shapes_keep_the_bvh() {
        let spheres: Vec<Shape> = (0..=BoundingSpheres::MAX_PRIMITIVES)
            .map(|k| sphere(DVec3::new(k as f64 * 3.0, 0.0, 0.0), 1.0))
            .collect();
        let all: Vec<u32> = (0..spheres.len() as u32).collect();
        assert!(BoundingSpheres::new(&spheres, &all).is_none());
        assert!(BoundingSpheres::new(&spheres, &all[..all.len() - 1]).is_some());
        assert!(BoundingSpheres::new(&spheres, &[]).is_none());
        // A scaled and rotated sphere is still a sphere; an ellipsoid, a box or a triangle is not.
        let transform = |matrix: DMat3| {
            Transform::from_world_from_object(DAffine3::from_mat3(matrix)).expect("invertible")
        };
        let similar = transform(DMat3::from_rotation_z(0.5) * 2.0);
        let turned = Shape::Sphere(Sphere::new(DVec3::X, 1.0, &similar));
        assert!(BoundingSpheres::new(&[turned], &[0]).is_some());
        let stretched = transform(DMat3::from_diagonal(DVec3::new(1.0, 2.0, 1.0)));
        let ellipsoid = Shape::Sphere(Sphere::new(DVec3::ZERO, 1.0, &stretched));
        let cube = Shape::Cuboid(Cuboid::new(DVec3::ZERO, DVec3::ONE, &Transform::IDENTITY));
        let triangle = Shape::Triangle(Triangle::new([Vec3::ZERO, Vec3::X, Vec3::Y], None, None));
        for other in [ellipsoid, cube, triangle] {
            assert!(
                BoundingSpheres::new(&[spheres[0].clone(), other.clone()], &[0, 1]).is_none(),
                "{other:?}"
            );
        }
    }
}
