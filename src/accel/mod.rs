//! Acceleration structures: a SAH-binned BVH over every bounded primitive, with unbounded planes kept aside,
//! and a brute-force mode kept for tests (both give identical hits).

pub mod bvh;

use crate::math::Ray;
use crate::shapes::{Candidate, Shape};

pub use bvh::Bvh;

/// Told of every BVH node a traversal tests, for `prism render --stats`. Traversal is generic over it, so
/// [`NoNodeCount`] costs nothing: plain renders run the same code as before counters existed.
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
    /// Through the BVH.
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
    traversal: Traversal,
}

impl Aggregate {
    /// Builds the BVH over the bounded shapes (in parallel for large scenes).
    #[must_use]
    pub fn new(shapes: Vec<Shape>, traversal: Traversal) -> Self {
        let mut bounded = Vec::new();
        let mut bounded_indices = Vec::new();
        let mut unbounded = Vec::new();
        for (index, shape) in shapes.iter().enumerate() {
            match shape.bounds() {
                Some(bounds) => {
                    bounded.push((index as u32, bounds));
                    bounded_indices.push(index as u32);
                }
                None => unbounded.push(index as u32),
            }
        }
        let bvh = Bvh::build(&bounded);
        Self {
            shapes,
            bounded: bounded_indices,
            unbounded,
            bvh,
            traversal,
        }
    }

    /// The BVH (for statistics and benches).
    #[must_use]
    pub fn bvh(&self) -> &Bvh {
        &self.bvh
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

    /// [`Aggregate::closest_hit`] telling `counter` of every BVH node it tests.
    #[inline]
    pub fn closest_hit_counted(
        &self,
        ray: &Ray,
        t_max: f32,
        accept: impl Fn(u32) -> bool,
        counter: &mut impl NodeCounter,
    ) -> Option<(u32, Candidate)> {
        let mut best: Option<(u32, Candidate)> = None;
        let mut test = |index: u32, t_limit: f32| -> f32 {
            if accept(index)
                && let Some(candidate) = self.shapes[index as usize].intersect(ray, t_limit)
                && candidate.t < t_limit
            {
                best = Some((index, candidate));
                return candidate.t;
            }
            t_limit
        };
        let mut t_limit = t_max;
        for &index in &self.unbounded {
            t_limit = test(index, t_limit);
        }
        match self.traversal {
            Traversal::Bvh => {
                self.bvh
                    .traverse_closest_counted(ray, t_limit, &mut test, counter);
            }
            Traversal::BruteForce => {
                for &index in &self.bounded {
                    t_limit = test(index, t_limit);
                }
            }
        }
        best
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
        let mut found = None;
        let mut test = |index: u32| {
            let hit = accept(index) && self.shapes[index as usize].intersect(ray, t_max).is_some();
            if hit {
                found = Some(index);
            }
            hit
        };
        if self.unbounded.iter().any(|&index| test(index)) {
            return found;
        }
        match self.traversal {
            Traversal::Bvh => {
                self.bvh
                    .traverse_any_counted(ray, t_max, &mut test, counter);
            }
            Traversal::BruteForce => {
                self.bounded.iter().any(|&index| test(index));
            }
        }
        found
    }

    /// [`Aggregate::any_hit`] telling `counter` of every BVH node it tests.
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
}
