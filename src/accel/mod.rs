//! Acceleration structures: a SAH-binned BVH over every bounded primitive, with unbounded planes kept aside;
//! for a scene of a few spheres, their SIMD-tested bounding spheres instead ([`bounding_spheres`]); and a
//! brute-force mode kept for tests (all give identical hits).

pub mod bounding_spheres;
pub mod bvh;
pub mod triangle_lanes;

use rayon::prelude::*;

use crate::math::Ray;
use crate::shapes::triangle_pack::{TrianglePack, TriangleRay, lanes};
use crate::shapes::{Candidate, Shape};

pub use bounding_spheres::BoundingSpheres;
pub use bvh::Bvh;

/// Told of every BVH node a traversal tests (or group of four spheres a [`BoundingSpheres`] search tests,
/// the same work), for `prism render --stats`. Traversal is generic over it, so [`NoNodeCount`] costs
/// nothing: plain renders run the same code as before counters existed.
pub trait NodeCounter {
    /// One more node tested against the ray.
    fn visit_node(&mut self);
}

/// Counts nothing.
#[derive(Clone, Copy, Debug, Default)]
pub struct NoNodeCount;

impl NodeCounter for NoNodeCount {
    #[inline(always)]
    fn visit_node(&mut self) {}
}

/// How [`Aggregate`] searches its primitives.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Traversal {
    /// Through the BVH, or for a scene of a few spheres through their bounding spheres
    /// ([`BoundingSpheres::new`]).
    #[default]
    Bvh,
    /// Every primitive, for reference tests.
    BruteForce,
}

/// All primitives of a scene and the structure that finds the closest one along a ray.
#[derive(Debug)]
pub struct Aggregate {
    /// Every primitive; indices into this list identify primitives everywhere else.
    pub shapes: Vec<Shape>,
    bounded: Vec<u32>,
    unbounded: Vec<u32>,
    bvh: Bvh,
    /// Per BVH leaf number, its triangles packed for the four-lane test when the leaf holds only
    /// triangles, else an empty pack; no packs at all when no leaf is all triangles.
    packs: Vec<TrianglePack>,
    /// For a scene of a few spheres, the spheres searched instead of the BVH.
    spheres: Option<BoundingSpheres>,
    traversal: Traversal,
}

impl Aggregate {
    /// Builds the BVH over the bounded shapes (in parallel for large scenes).
    #[must_use]
    pub fn new(shapes: Vec<Shape>, traversal: Traversal) -> Self {
        let mut bounded = Vec::with_capacity(shapes.len());
        let mut unbounded = Vec::new();
        // The BVH takes the bounds as they are computed, without a list of them.
        let bvh = Bvh::build_from(shapes.iter().enumerate().filter_map(|(index, shape)| {
            let bounds = shape.bounds();
            match bounds {
                Some(_) => bounded.push(index as u32),
                None => unbounded.push(index as u32),
            }
            bounds.map(|bounds| (index as u32, bounds))
        }));
        let packs = triangle_packs(&shapes, &bvh);
        let spheres = (traversal == Traversal::Bvh)
            .then(|| BoundingSpheres::new(&shapes, &bounded))
            .flatten();
        Self {
            shapes,
            bounded,
            unbounded,
            bvh,
            packs,
            spheres,
            traversal,
        }
    }

    /// Primitive `index`'s test for a closest-hit query: when `accept` admits it and it is hit before
    /// `t_limit`, it becomes `best` and its distance the returned limit.
    #[inline(always)]
    fn test_closest(
        &self,
        ray: &Ray,
        index: u32,
        t_limit: f32,
        accept: &impl Fn(u32) -> bool,
        best: &mut Best,
    ) -> f32 {
        if accept(index)
            && let Some(candidate) = self.shapes[index as usize].intersect(ray, t_limit)
            && candidate.t < t_limit
        {
            best.set(index, candidate);
            return candidate.t;
        }
        t_limit
    }

    /// The BVH (for statistics and benches).
    #[must_use]
    pub fn bvh(&self) -> &Bvh {
        &self.bvh
    }

    /// The spheres searched instead of the BVH, for a scene of a few spheres ([`BoundingSpheres::new`]).
    #[must_use]
    pub fn bounding_spheres(&self) -> Option<&BoundingSpheres> {
        self.spheres.as_ref()
    }

    /// How this aggregate searches.
    #[must_use]
    pub fn traversal(&self) -> Traversal {
        self.traversal
    }

    /// Closest hit with `0 < t < t_max` among the primitives `accept` admits: `(primitive index, candidate)`.
    #[inline]
    pub fn closest_hit(
        &self,
        ray: &Ray,
        t_max: f32,
        accept: impl Fn(u32) -> bool,
    ) -> Option<(u32, Candidate)> {
        self.closest_hit_counted(ray, t_max, accept, &mut NoNodeCount)
    }

    /// [`Aggregate::closest_hit`] telling `counter` of every BVH node (or group of four spheres) it tests.
    #[inline]
    pub fn closest_hit_counted(
        &self,
        ray: &Ray,
        t_max: f32,
        accept: impl Fn(u32) -> bool,
        counter: &mut impl NodeCounter,
    ) -> Option<(u32, Candidate)> {
        let mut best = Best::NONE;
        let mut t_limit = t_max;
        for &index in &self.unbounded {
            t_limit = self.test_closest(ray, index, t_limit, &accept, &mut best);
        }
        if let Some(spheres) = &self.spheres {
            spheres.visit_candidates(ray, t_limit, counter, |index| {
                t_limit = self.test_closest(ray, index, t_limit, &accept, &mut best);
                false
            });
            return best.get();
        }
        match self.traversal {
            Traversal::Bvh if self.packs.is_empty() => {
                self.bvh.traverse_closest_counted(
                    ray,
                    t_limit,
                    |index, t_limit| self.test_closest(ray, index, t_limit, &accept, &mut best),
                    counter,
                );
            }
            Traversal::Bvh => {
                // Prepared at the first pack the ray reaches: many rays reach none.
                let mut triangle_ray = None;
                let visit = |leaf: u32, primitives: &[u32], mut t_limit: f32| {
                    let pack = &self.packs[leaf as usize];
                    if pack.is_empty() {
                        for &index in primitives {
                            t_limit = self.test_closest(ray, index, t_limit, &accept, &mut best);
                        }
                        return t_limit;
                    }
                    // The lanes in leaf order, each admitted as the scalar loop would with the limit
                    // its predecessors left.
                    let triangle_ray = triangle_ray.get_or_insert_with(|| TriangleRay::new(ray));
                    let hits = pack.intersect(triangle_ray, t_limit);
                    for lane in lanes(hits.mask) {
                        let index = primitives[lane];
                        let candidate = hits.candidate(lane);
                        if accept(index) && hits.within(lane, t_limit) && candidate.t < t_limit {
                            best.set(index, candidate);
                            t_limit = candidate.t;
                        }
                    }
                    t_limit
                };
                self.bvh
                    .traverse_leaves_counted(ray, t_limit, visit, counter);
            }
            Traversal::BruteForce => {
                for &index in &self.bounded {
                    t_limit = self.test_closest(ray, index, t_limit, &accept, &mut best);
                }
            }
        }
        best.get()
    }

    /// Whether any primitive that `accept` admits is hit with `0 < t < t_max` (shadow rays).
    #[inline]
    pub fn any_hit(&self, ray: &Ray, t_max: f32, accept: impl Fn(u32) -> bool) -> bool {
        self.any_hit_counted(ray, t_max, accept, &mut NoNodeCount)
    }

    /// [`Aggregate::any_hit_counted`] naming the primitive it found (the first found, not the nearest).
    #[inline]
    pub fn any_hit_primitive_counted(
        &self,
        ray: &Ray,
        t_max: f32,
        accept: impl Fn(u32) -> bool,
        counter: &mut impl NodeCounter,
    ) -> Option<u32> {
        let test = |index: u32| {
            accept(index) && self.shapes[index as usize].intersect(ray, t_max).is_some()
        };
        let mut found = self.unbounded.iter().copied().find(|&index| test(index));
        if found.is_some() {
            return found;
        }
        if let Some(spheres) = &self.spheres {
            spheres.visit_candidates(ray, t_max, counter, |index| {
                found = test(index).then_some(index);
                found.is_some()
            });
            return found;
        }
        match self.traversal {
            Traversal::Bvh if self.packs.is_empty() => {
                self.bvh.traverse_any_leaves_counted(
                    ray,
                    t_max,
                    |_, primitives| {
                        found = primitives.iter().copied().find(|&index| test(index));
                        found.is_some()
                    },
                    counter,
                );
            }
            Traversal::Bvh => {
                let mut triangle_ray = None;
                let visit = |leaf: u32, primitives: &[u32]| {
                    let pack = &self.packs[leaf as usize];
                    // The first primitive in leaf order that is admitted and hit, as the scalar loop.
                    if pack.is_empty() {
                        found = primitives.iter().copied().find(|&index| test(index));
                        return found.is_some();
                    }
                    let triangle_ray = triangle_ray.get_or_insert_with(|| TriangleRay::new(ray));
                    let hits = pack.intersect(triangle_ray, t_max);
                    found = lanes(hits.mask)
                        .map(|lane| primitives[lane])
                        .find(|&index| accept(index));
                    found.is_some()
                };
                self.bvh
                    .traverse_any_leaves_counted(ray, t_max, visit, counter);
            }
            Traversal::BruteForce => {
                found = self.bounded.iter().copied().find(|&index| test(index));
            }
        }
        found
    }

    /// [`Aggregate::any_hit`] telling `counter` of every BVH node (or group of four spheres) it tests.
    #[inline]
    pub fn any_hit_counted(
        &self,
        ray: &Ray,
        t_max: f32,
        accept: impl Fn(u32) -> bool,
        counter: &mut impl NodeCounter,
    ) -> bool {
        self.any_hit_primitive_counted(ray, t_max, accept, counter)
            .is_some()
    }

    /// Every crossing of the segment `(0, t_max)` with a primitive `accept` admits, in one pass, written to
    /// `crossings` in no particular order, unless one of them is a primitive `blocks` names (then that
    /// primitive alone, found by its plain [`Shape::intersect`]); `None` where this aggregate cannot list
    /// the crossings (it is not a [`BoundingSpheres`] search over spheres and planes, or they are more
    /// than `crossings` holds). A sphere gives the two roots of [`crate::shapes::Sphere::crossings`], a
    /// plane its one hit; each crossing says whether the ray leaves the primitive's inside there.
    #[inline]
    pub fn segment_crossings(
        &self,
        ray: &Ray,
        t_max: f32,
        accept: impl Fn(u32) -> bool,
        blocks: impl Fn(u32) -> bool,
        counter: &mut impl NodeCounter,
        crossings: &mut [Crossing],
    ) -> Option<SegmentCrossings> {
        let spheres = self.spheres.as_ref()?;
        let mut count = 0;
        for &index in &self.unbounded {
            let Shape::Plane(plane) = &self.shapes[index as usize] else {
                return None;
            };
            if accept(index)
                && let Some(candidate) = plane.intersect(ray, t_max)
            {
                if blocks(index) {
                    return Some(SegmentCrossings::Blocked(index));
                }
                let exiting = ray.direction.as_dvec3().dot(plane.normal) > 0.0;
                if !record(crossings, &mut count, index, candidate, exiting) {
                    return None;
                }
            }
        }
        // Why the search stopped early: a blocker found, or no room left.
        let mut blocker = None;
        let mut overflow = false;
        spheres.visit_candidates(ray, t_max, counter, |index| {
            let Shape::Sphere(sphere) = &self.shapes[index as usize] else {
                return false;
            };
            if !accept(index) {
                return false;
            }
            if blocks(index) {
                blocker = sphere.intersect(ray, t_max).map(|_| index);
                return blocker.is_some();
            }
            let [entry, exit] = sphere.crossings(ray, t_max);
            // Exiting as the ray tree tells it, by the normal's side: an inward sphere's geometric
            // entry is where the ray goes along its (flipped) normal.
            for (candidate, exiting) in [(entry, sphere.inward), (exit, !sphere.inward)] {
                if let Some(candidate) = candidate
                    && !record(crossings, &mut count, index, candidate, exiting)
                {
                    overflow = true;
                    return true;
                }
            }
            false
        });
        match (blocker, overflow) {
            (Some(primitive), _) => Some(SegmentCrossings::Blocked(primitive)),
            (None, true) => None,
            (None, false) => Some(SegmentCrossings::Listed(count)),
        }
    }
}

/// Writes primitive `primitive`'s crossing at `candidate` as the `count`-th of `crossings` and counts it;
/// `false` when there is no room.
#[inline(always)]
fn record(
    crossings: &mut [Crossing],
    count: &mut usize,
    primitive: u32,
    candidate: Candidate,
    exiting: bool,
) -> bool {
    let Some(slot) = crossings.get_mut(*count) else {
        return false;
    };
    *slot = Crossing {
        t: candidate.t_precise,
        primitive,
        exiting,
    };
    *count += 1;
    true
}

/// What [`Aggregate::segment_crossings`] found.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SegmentCrossings {
    /// A primitive that blocks the segment.
    Blocked(u32),
    /// No blocker; this many crossings listed.
    Listed(usize),
}

/// One crossing of a segment with a primitive's surface ([`Aggregate::segment_crossings`]): 16 bytes, so
/// that a list of them starts as a few wide stores of zeros.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Crossing {
    /// Where along the ray: the root as the shape's test computed it ([`Candidate::t_precise`]).
    pub t: f64,
    /// The primitive crossed.
    pub primitive: u32,
    /// Whether the ray leaves the primitive's inside there (its direction along the outward normal).
    pub exiting: bool,
}

/// The closest hit found so far by a closest-hit query, its fields apart: stored one by one as traversal
/// finds hits and read back one by one once it ends, so that no wide load of the whole record waits on
/// several narrow stores just made (an `Option<(u32, Candidate)>` was copied out with 16-byte loads that
/// straddled them, a store-forwarding stall per ray).
#[derive(Clone, Copy)]
struct Best {
    /// The primitive, [`Best::NO_PRIMITIVE`] while there is none.
    index: u32,
    t: f32,
    t_precise: f64,
    payload: [f32; 2],
}

impl Best {
    /// No primitive has this index (it would take 2³² shapes, far more than memory holds).
    const NO_PRIMITIVE: u32 = u32::MAX;

    /// No hit yet.
    const NONE: Self = Self {
        index: Self::NO_PRIMITIVE,
        t: 0.0,
        t_precise: 0.0,
        payload: [0.0; 2],
    };

    /// Records primitive `index`'s hit.
    #[inline(always)]
    fn set(&mut self, index: u32, candidate: Candidate) {
        self.index = index;
        self.t = candidate.t;
        self.t_precise = candidate.t_precise;
        self.payload = candidate.payload;
    }

    /// The hit, if one was recorded.
    #[inline(always)]
    fn get(self) -> Option<(u32, Candidate)> {
        (self.index != Self::NO_PRIMITIVE).then_some((
            self.index,
            Candidate {
                t: self.t,
                t_precise: self.t_precise,
                payload: self.payload,
            },
        ))
    }
}

/// The triangle packs of `bvh`'s leaves over `shapes`, by leaf number: a pack for every leaf of triangles
/// only, an empty one for the others; none at all when no leaf is all triangles.
fn triangle_packs(shapes: &[Shape], bvh: &Bvh) -> Vec<TrianglePack> {
    // Leaves are packed in parallel, like the tree was built (a serial pass took ~30 ms, 70 % of the build,
    // for 159 600 triangles).
    let packs: Vec<TrianglePack> = bvh
        .parallel_leaves()
        .map(|primitives| {
            let triangle = |&index: &u32| match &shapes[index as usize] {
                Shape::Triangle(triangle) => Some(triangle),
                _ => None,
            };
            if primitives.iter().all(|index| triangle(index).is_some()) {
                TrianglePack::new(primitives.iter().filter_map(triangle))
            } else {
                TrianglePack::default()
            }
        })
        .collect();
    if packs.iter().all(TrianglePack::is_empty) {
        Vec::new()
    } else {
        packs
    }
}

#[cfg(test)]
mod tests {
    use glam::{DVec3, Vec3};

    use super::*;
    use crate::math::Transform;
    use crate::math::sampling::Pcg32;
    use crate::shapes::{Plane, Sphere, Triangle};

    /// A height field of `size × size` quads, two triangles each (shared edges and vertices, whole leaves
    /// of triangles), with a few spheres among them (leaves of mixed shapes) and a plane below.
    fn scene(rng: &mut Pcg32, size: usize) -> Vec<Shape> {
        let height = |i: usize, j: usize| 0.3 * ((i * 7 + j * 3) % 5) as f32 / 5.0;
        let point = |i: usize, j: usize| Vec3::new(i as f32, height(i, j), j as f32) / size as f32;
        let mut shapes = Vec::new();
        for i in 0..size {
            for j in 0..size {
                let (a, b, c, d) = (
                    point(i, j),
                    point(i + 1, j),
                    point(i + 1, j + 1),
                    point(i, j + 1),
                );
                shapes.push(Shape::Triangle(Triangle::new([a, b, c], None, None)));
                shapes.push(Shape::Triangle(Triangle::new([a, c, d], None, None)));
            }
        }
        for _ in 0..6 {
            let center = DVec3::new(f64::from(rng.next_f32()), 0.2, f64::from(rng.next_f32()));
            shapes.push(Shape::Sphere(Sphere::new(
                center,
                0.05,
                &Transform::IDENTITY,
            )));
        }
        shapes.push(Shape::Plane(Plane::new(
            DVec3::Y,
            -0.5,
            &Transform::IDENTITY,
        )));
        shapes
    }

    /// Rays from above and from the side toward the field, some aimed at its vertices.
    fn rays(rng: &mut Pcg32, size: usize, count: usize) -> Vec<Ray> {
        (0..count)
            .map(|k| {
                let origin = Vec3::new(rng.next_f32() * 2.0 - 0.5, 1.0, rng.next_f32() * 2.0 - 0.5);
                let target = if k % 4 == 0 {
                    let (i, j) = (
                        (rng.next_f32() * size as f32) as usize,
                        (rng.next_f32() * size as f32) as usize,
                    );
                    Vec3::new(i as f32, 0.3 * ((i * 7 + j * 3) % 5) as f32 / 5.0, j as f32)
                        / size as f32
                } else {
                    Vec3::new(rng.next_f32(), rng.next_f32() * 0.3, rng.next_f32())
                };
                Ray::new(origin, (target - origin).normalize())
            })
            .collect()
    }

    #[test]
    fn triangle_packs_give_the_scalar_traversal_s_hits_and_brute_force_distances() {
        let mut rng = Pcg32::new(8, 3);
        let size = 24;
        let shapes = scene(&mut rng, size);
        let packed = Aggregate::new(shapes.clone(), Traversal::Bvh);
        assert!(
            packed.packs.iter().any(TrianglePack::is_empty),
            "no mixed leaf"
        );
        assert!(packed.packs.iter().any(|pack| !pack.is_empty()), "no pack");
        let mut scalar = Aggregate::new(shapes.clone(), Traversal::Bvh);
        scalar.packs.clear();
        let brute = Aggregate::new(shapes, Traversal::BruteForce);
        let filters: [&dyn Fn(u32) -> bool; 3] = [&|_| true, &|p| p % 3 != 0, &|p| p % 2 == 0];
        let mut hits = 0;
        for ray in rays(&mut rng, size, 4_000) {
            for (filter, accept) in filters.iter().enumerate() {
                for t_max in [f32::INFINITY, 1.0, 0.7] {
                    let context = format!("{ray:?}, filter {filter}, t_max {t_max}");
                    let got = packed.closest_hit(&ray, t_max, accept);
                    assert_eq!(got, scalar.closest_hit(&ray, t_max, accept), "{context}");
                    // The brute-force order may differ by an ulp: the scalar test compares its scaled
                    // distance against the limit before dividing, so of two hits an ulp apart the one
                    // found second can be rejected although its rounded distance is smaller.
                    let expected = brute.closest_hit(&ray, t_max, accept);
                    assert_eq!(got.is_some(), expected.is_some(), "{context}");
                    if let (Some((_, got)), Some((_, expected))) = (got, expected) {
                        assert!((got.t - expected.t).abs() <= 1e-6 * expected.t, "{context}");
                    }
                    let found =
                        packed.any_hit_primitive_counted(&ray, t_max, accept, &mut NoNodeCount);
                    assert_eq!(
                        found,
                        scalar.any_hit_primitive_counted(&ray, t_max, accept, &mut NoNodeCount),
                        "{context}"
                    );
                    assert_eq!(found.is_some(), expected.is_some(), "{context}");
                    hits += usize::from(got.is_some());
                }
            }
        }
        assert!(hits > 10_000, "{hits} hits");
    }

    #[test]
    fn segment_crossings_are_every_crossing_of_every_admitted_primitive() {
        // Spheres (overlapping, one inside another) over two planes; rays from everywhere, some from inside
        // the spheres. The one-pass listing must hold exactly what each admitted primitive's own test gives
        // (the bounding-sphere search drops none), report a blocker exactly when one is hit, and give up
        // where it cannot list (too many crossings, or a BVH).
        let mut rng = Pcg32::new(4, 9);
        let mut shapes: Vec<Shape> = (0..7)
            .map(|k| {
                let center = DVec3::new(
                    f64::from(rng.next_f32()) * 4.0 - 2.0,
                    f64::from(rng.next_f32()) * 2.0,
                    f64::from(rng.next_f32()) * 4.0 - 2.0,
                );
                let radius = if k == 6 {
                    0.3
                } else {
                    0.4 + f64::from(rng.next_f32())
                };
                Shape::Sphere(Sphere::new(center, radius, &Transform::IDENTITY))
            })
            .collect();
        // The last sphere sits inside the first.
        if let Shape::Sphere(first) = &shapes[0] {
            let center = first.center;
            shapes[6] = Shape::Sphere(Sphere::new(center, 0.3, &Transform::IDENTITY));
        }
        shapes.push(Shape::Plane(Plane::new(
            DVec3::Y,
            -0.2,
            &Transform::IDENTITY,
        )));
        shapes.push(Shape::Plane(Plane::new(
            DVec3::new(1.0, 0.2, 0.0).normalize(),
            2.5,
            &Transform::IDENTITY,
        )));
        let aggregate = Aggregate::new(shapes.clone(), Traversal::Bvh);
        assert!(aggregate.bounding_spheres().is_some());
        let filters: [&dyn Fn(u32) -> bool; 2] = [&|_| true, &|index| index % 3 != 1];
        let (mut listed, mut blocked) = (0, 0);
        for k in 0..20_000 {
            let origin = Vec3::new(
                rng.next_f32() * 6.0 - 3.0,
                rng.next_f32() * 3.0 - 0.5,
                rng.next_f32() * 6.0 - 3.0,
            );
            let direction = Vec3::new(
                rng.next_f32() - 0.5,
                rng.next_f32() - 0.5,
                rng.next_f32() - 0.5,
            )
            .normalize();
            let ray = Ray::new(origin, direction);
            let t_max = [f32::INFINITY, 3.0, 0.5][k % 3];
            let accept = filters[k % 2];
            let mut expected: Vec<(u32, u64, bool)> = Vec::new();
            for (index, shape) in shapes.iter().enumerate() {
                let index = index as u32;
                if !accept(index) {
                    continue;
                }
                match shape {
                    Shape::Sphere(sphere) => {
                        let [entry, exit] = sphere.crossings(&ray, t_max);
                        expected.extend(entry.map(|c| (index, c.t_precise.to_bits(), false)));
                        expected.extend(exit.map(|c| (index, c.t_precise.to_bits(), true)));
                    }
                    Shape::Plane(plane) => expected.extend(plane.intersect(&ray, t_max).map(|c| {
                        (
                            index,
                            c.t_precise.to_bits(),
                            direction.as_dvec3().dot(plane.normal) > 0.0,
                        )
                    })),
                    _ => unreachable!(),
                }
            }
            expected.sort_unstable();
            let mut crossings = [Crossing::default(); 32];
            let got = aggregate.segment_crossings(
                &ray,
                t_max,
                accept,
                |_| false,
                &mut NoNodeCount,
                &mut crossings,
            );
            let Some(SegmentCrossings::Listed(count)) = got else {
                panic!("{got:?} for {ray:?}");
            };
            let mut got: Vec<(u32, u64, bool)> = crossings[..count]
                .iter()
                .map(|c| (c.primitive, c.t.to_bits(), c.exiting))
                .collect();
            got.sort_unstable();
            assert_eq!(got, expected, "{ray:?}, t_max {t_max}");
            listed += count;
            // A blocker is reported exactly when that primitive is hit on the segment.
            let blocker = (k % 9) as u32;
            let blocks = |index: u32| index == blocker;
            let hit = accept(blocker) && shapes[blocker as usize].intersect(&ray, t_max).is_some();
            let got = aggregate.segment_crossings(
                &ray,
                t_max,
                accept,
                blocks,
                &mut NoNodeCount,
                &mut crossings,
            );
            if hit {
                assert_eq!(got, Some(SegmentCrossings::Blocked(blocker)), "{ray:?}");
                blocked += 1;
            } else {
                assert!(matches!(got, Some(SegmentCrossings::Listed(_))), "{got:?}");
            }
            // No room for every crossing: no listing.
            if count > 1 {
                let got = aggregate.segment_crossings(
                    &ray,
                    t_max,
                    accept,
                    |_| false,
                    &mut NoNodeCount,
                    &mut crossings[..count - 1],
                );
                assert_eq!(got, None, "{ray:?}");
            }
        }
        assert!(
            listed > 10_000 && blocked > 1_000,
            "{listed} crossings, {blocked} blocked"
        );
        // A BVH's aggregate lists nothing.
        let mut with_triangle = shapes;
        with_triangle.push(Shape::Triangle(Triangle::new(
            [Vec3::ZERO, Vec3::X, Vec3::Y],
            None,
            None,
        )));
        let bvh = Aggregate::new(with_triangle, Traversal::Bvh);
        let ray = Ray::new(Vec3::new(0.2, 0.2, -1.0), Vec3::Z);
        let mut crossings = [Crossing::default(); 32];
        assert_eq!(
            bvh.segment_crossings(
                &ray,
                f32::INFINITY,
                |_| true,
                |_| false,
                &mut NoNodeCount,
                &mut crossings
            ),
            None
        );
    }
}
