//! Acceleration structures: a SAH-binned BVH over every bounded primitive, with unbounded planes kept aside,
//! and a brute-force mode kept for tests (both give identical hits).

pub mod bvh;

use crate::math::Ray;
use crate::shapes::{Candidate, Shape};

pub use bvh::Bvh;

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
                self.bvh.traverse_closest(ray, t_limit, &mut test);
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
        let test = |index: u32| {
            accept(index) && self.shapes[index as usize].intersect(ray, t_max).is_some()
        };
        if self.unbounded.iter().any(|&index| test(index)) {
            return true;
        }
        match self.traversal {
            Traversal::Bvh => self.bvh.traverse_any(ray, t_max, test),
            Traversal::BruteForce => self.bounded.iter().any(|&index| test(index)),
        }
    }
}
