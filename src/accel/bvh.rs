//! A bounding volume hierarchy built with the binned surface area heuristic (Wald 2007, "On fast
//! Construction of SAH-based Bounding Volume Hierarchies"), flattened depth-first for traversal.

use glam::{Vec3, Vec3A};

use super::{NoNodeCount, NodeCounter};
use crate::math::{Bounds3, Ray};

/// Number of SAH bins per split.
const BIN_COUNT: usize = 16;
/// Largest number of primitives in a leaf.
const MAX_LEAF_SIZE: usize = 4;
/// Relative cost of a traversal step against one primitive test.
const TRAVERSAL_COST: f32 = 1.0;
/// Subtrees with more primitives than this are built in parallel.
const PARALLEL_THRESHOLD: usize = 4096;
/// Below this depth, splits halve the primitive list (median split) instead of following the SAH, so that
/// the tree is never deeper than this plus log₂(count) ≤ 32 levels and the traversal stack cannot overflow.
const SAH_DEPTH_LIMIT: usize = 28;
/// Traversal stack size: at least `SAH_DEPTH_LIMIT + 32 + 1`.
const STACK_SIZE: usize = 64;

/// A flattened BVH node: a leaf when `primitive_count > 0`.
#[derive(Clone, Copy, Debug)]
struct Node {
    bounds: Bounds3,
    /// Leaf: first index into `primitives`; interior: index of the second child (the first follows directly).
    offset: u32,
    primitive_count: u16,
}

/// A BVH over primitive indices.
#[derive(Debug, Default)]
pub struct Bvh {
    nodes: Vec<Node>,
    primitives: Vec<u32>,
}

/// Build-time tree before flattening.
enum BuildNode {
    Leaf {
        bounds: Bounds3,
        primitives: Vec<u32>,
    },
    Interior {
        bounds: Bounds3,
        children: Box<[BuildNode; 2]>,
    },
}

#[derive(Clone, Copy)]
struct Item {
    index: u32,
    bounds: Bounds3,
    centroid: Vec3,
}

impl Bvh {
    /// Builds the hierarchy over `(primitive index, bounds)` pairs.
    #[must_use]
    pub fn build(primitives: &[(u32, Bounds3)]) -> Self {
        if primitives.is_empty() {
            return Self::default();
        }
        let mut items: Vec<Item> = primitives
            .iter()
            .map(|&(index, bounds)| Item {
                index,
                bounds,
                centroid: bounds.centroid(),
            })
            .collect();
        let root = build_recursive(&mut items, 0);
        let mut bvh = Self {
            nodes: Vec::with_capacity(2 * primitives.len()),
            primitives: Vec::with_capacity(primitives.len()),
        };
        bvh.flatten(root);
        bvh
    }

    /// Number of nodes.
    #[must_use]
    pub fn node_count(&self) -> usize {
        self.nodes.len()
    }

    /// Bounds of everything in the hierarchy.
    #[must_use]
    pub fn bounds(&self) -> Bounds3 {
        self.nodes.first().map_or(Bounds3::EMPTY, |n| n.bounds)
    }

    fn flatten(&mut self, node: BuildNode) -> u32 {
        let index = self.nodes.len() as u32;
        match node {
            BuildNode::Leaf { bounds, primitives } => {
                self.nodes.push(Node {
                    bounds,
                    offset: self.primitives.len() as u32,
                    primitive_count: primitives.len() as u16,
                });
                self.primitives.extend(primitives);
            }
            BuildNode::Interior { bounds, children } => {
                self.nodes.push(Node {
                    bounds,
                    offset: 0,
                    primitive_count: 0,
                });
                let [first, second] = *children;
                self.flatten(first);
                let second_index = self.flatten(second);
                self.nodes[index as usize].offset = second_index;
            }
        }
        index
    }

    /// Visits leaves front to back along the ray; `visit(primitive, t_max)` returns the new `t_max`.
    #[inline]
    pub fn traverse_closest(&self, ray: &Ray, t_max: f32, visit: impl FnMut(u32, f32) -> f32) {
        self.traverse_closest_counted(ray, t_max, visit, &mut NoNodeCount);
    }

    /// [`Bvh::traverse_closest`] telling `counter` of every node it tests (`--stats`; [`NoNodeCount`]
    /// compiles the counting away).
    #[inline]
    pub fn traverse_closest_counted(
        &self,
        ray: &Ray,
        mut t_max: f32,
        mut visit: impl FnMut(u32, f32) -> f32,
        counter: &mut impl NodeCounter,
    ) {
        if self.nodes.is_empty() {
            return;
        }
        let inverse_direction = ray.direction.recip();
        // The ray in SIMD registers once, for every node's slab test.
        let (origin, inverse) = (Vec3A::from(ray.origin), Vec3A::from(inverse_direction));
        counter.visit_node();
        if !self.nodes[0].bounds.hit_by_wide(origin, inverse, t_max) {
            return;
        }
        // An interior node tests both children's boxes and descends into the one the ray enters first;
        // the other waits on the stack with its entry distance and is skipped when a closer hit has been
        // found meanwhile.
        let mut stack = [(0u32, 0.0f32); STACK_SIZE];
        let mut stack_size = 0usize;
        let mut current = 0u32;
        loop {
            let node = &self.nodes[current as usize];
            if node.primitive_count > 0 {
                let first = node.offset as usize;
                for &primitive in &self.primitives[first..first + node.primitive_count as usize] {
                    t_max = visit(primitive, t_max);
                }
            } else {
                let (first, second) = (current + 1, node.offset);
                counter.visit_node();
                counter.visit_node();
                let enter = |child: u32| {
                    self.nodes[child as usize]
                        .bounds
                        .entry_distance_wide(origin, inverse, t_max)
                };
                match (enter(first), enter(second)) {
                    (Some(t_first), Some(t_second)) => {
                        let (near, far, t_far) = if t_second < t_first {
                            (second, first, t_first)
                        } else {
                            (first, second, t_second)
                        };
                        stack[stack_size] = (far, t_far);
                        stack_size += 1;
                        current = near;
                        continue;
                    }
                    (Some(_), None) => {
                        current = first;
                        continue;
                    }
                    (None, Some(_)) => {
                        current = second;
                        continue;
                    }
                    (None, None) => {}
                }
            }
            // The next waiting subtree that the ray still enters before the closest hit found.
            loop {
                if stack_size == 0 {
                    return;
                }
                stack_size -= 1;
                let (node, t_entry) = stack[stack_size];
                if t_entry <= t_max {
                    current = node;
                    break;
                }
            }
        }
    }

    /// Whether `test(primitive)` holds for some primitive whose bounds the ray meets before `t_max`.
    #[inline]
    pub fn traverse_any(&self, ray: &Ray, t_max: f32, test: impl FnMut(u32) -> bool) -> bool {
        self.traverse_any_counted(ray, t_max, test, &mut NoNodeCount)
    }

    /// [`Bvh::traverse_any`] telling `counter` of every node it tests.
    #[inline]
    pub fn traverse_any_counted(
        &self,
        ray: &Ray,
        t_max: f32,
        mut test: impl FnMut(u32) -> bool,
        counter: &mut impl NodeCounter,
    ) -> bool {
        let mut found = false;
        self.traverse_closest_counted(
            ray,
            t_max,
            |primitive, limit| {
                if !found && test(primitive) {
                    found = true;
                    // A negative limit prunes every remaining node.
                    return -1.0;
                }
                limit
            },
            counter,
        );
        found
    }
}

fn leaf(items: &[Item], bounds: Bounds3) -> BuildNode {
    BuildNode::Leaf {
        bounds,
        primitives: items.iter().map(|i| i.index).collect(),
    }
}

fn build_recursive(items: &mut [Item], depth: usize) -> BuildNode {
    let bounds = items.iter().fold(Bounds3::EMPTY, |b, i| b.union(i.bounds));
    if items.len() <= 1 {
        return leaf(items, bounds);
    }
    let centroid_bounds = items
        .iter()
        .fold(Bounds3::EMPTY, |b, i| b.with_point(i.centroid));
    let axis = centroid_bounds.longest_axis();
    let (low, high) = (centroid_bounds.min[axis], centroid_bounds.max[axis]);
    if !(high > low) || depth >= SAH_DEPTH_LIMIT {
        // All centroids coincide, or the SAH has gone deep (geometrically spaced primitives): split the list
        // in half along the longest axis if the leaf would be too big.
        if items.len() <= MAX_LEAF_SIZE {
            return leaf(items, bounds);
        }
        let middle = items.len() / 2;
        items.select_nth_unstable_by(middle, |a, b| a.centroid[axis].total_cmp(&b.centroid[axis]));
        return interior(items, middle, bounds, depth);
    }
    // Bin the centroids and sweep for the cheapest split (surface area heuristic).
    let bin_of =
        |c: Vec3| (((c[axis] - low) / (high - low) * BIN_COUNT as f32) as usize).min(BIN_COUNT - 1);
    let mut bin_bounds = [Bounds3::EMPTY; BIN_COUNT];
    let mut bin_counts = [0usize; BIN_COUNT];
    for item in items.iter() {
        let bin = bin_of(item.centroid);
        bin_counts[bin] += 1;
        bin_bounds[bin] = bin_bounds[bin].union(item.bounds);
    }
    let mut right_area = [0.0f32; BIN_COUNT];
    let mut right_count = [0usize; BIN_COUNT];
    let (mut accumulated, mut count) = (Bounds3::EMPTY, 0);
    for bin in (1..BIN_COUNT).rev() {
        accumulated = accumulated.union(bin_bounds[bin]);
        count += bin_counts[bin];
        right_area[bin] = accumulated.surface_area();
        right_count[bin] = count;
    }
    let (mut best_cost, mut best_split) = (f32::INFINITY, 1);
    let (mut accumulated, mut count) = (Bounds3::EMPTY, 0);
    for split in 1..BIN_COUNT {
        accumulated = accumulated.union(bin_bounds[split - 1]);
        count += bin_counts[split - 1];
        if count == 0 || right_count[split] == 0 {
            continue;
        }
        let cost = accumulated.surface_area() * count as f32
            + right_area[split] * right_count[split] as f32;
        if cost < best_cost {
            best_cost = cost;
            best_split = split;
        }
    }
    let leaf_cost = items.len() as f32;
    let split_cost = TRAVERSAL_COST + best_cost / bounds.surface_area().max(f32::MIN_POSITIVE);
    if items.len() <= MAX_LEAF_SIZE && leaf_cost <= split_cost {
        return leaf(items, bounds);
    }
    // Partition by bin.
    let mut middle = 0;
    for i in 0..items.len() {
        if bin_of(items[i].centroid) < best_split {
            items.swap(i, middle);
            middle += 1;
        }
    }
    if middle == 0 || middle == items.len() {
        middle = items.len() / 2;
    }
    interior(items, middle, bounds, depth)
}

fn interior(items: &mut [Item], middle: usize, bounds: Bounds3, depth: usize) -> BuildNode {
    let parallel = items.len() > PARALLEL_THRESHOLD;
    let (left_items, right_items) = items.split_at_mut(middle);
    let (left, right) = if parallel {
        rayon::join(
            || build_recursive(left_items, depth + 1),
            || build_recursive(right_items, depth + 1),
        )
    } else {
        (
            build_recursive(left_items, depth + 1),
            build_recursive(right_items, depth + 1),
        )
    };
    BuildNode::Interior {
        bounds,
        children: Box::new([left, right]),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Ray;
    use crate::math::sampling::Pcg32;

    fn depth(bvh: &Bvh, node: usize) -> usize {
        let n = &bvh.nodes[node];
        if n.primitive_count > 0 {
            1
        } else {
            1 + depth(bvh, node + 1).max(depth(bvh, n.offset as usize))
        }
    }

    #[test]
    fn geometrically_spaced_primitives_stay_within_the_traversal_stack() {
        // Boxes at ±1.5^k on each axis: every SAH split peels off a few, which would make a tree hundreds
        // of levels deep without the depth limit.
        let mut prims = Vec::new();
        for k in 0..340 {
            let distance = 1.5f32.powi(k - 170);
            for axis in [Vec3::X, -Vec3::X, Vec3::Y, -Vec3::Y, Vec3::Z, -Vec3::Z] {
                let c = axis * distance;
                prims.push((
                    prims.len() as u32,
                    Bounds3::from_corners(c - 0.01 * distance, c + 0.01 * distance),
                ));
            }
        }
        let bvh = Bvh::build(&prims);
        assert!(depth(&bvh, 0) < STACK_SIZE, "depth {}", depth(&bvh, 0));
        // Traversal from the middle visits everything along an axis without overflowing.
        let mut visited = 0;
        bvh.traverse_closest(&Ray::new(Vec3::ZERO, Vec3::X), f32::INFINITY, |_, t| {
            visited += 1;
            t
        });
        assert!(visited >= 340);
    }

    #[test]
    fn every_primitive_lands_in_exactly_one_leaf() {
        let mut rng = Pcg32::new(5, 6);
        let prims: Vec<(u32, Bounds3)> = (0..10_000)
            .map(|i| {
                let c = Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) * 100.0;
                (i, Bounds3::from_corners(c - 0.5, c + 0.5))
            })
            .collect();
        let bvh = Bvh::build(&prims);
        let mut seen = vec![0u32; prims.len()];
        for &p in &bvh.primitives {
            seen[p as usize] += 1;
        }
        assert!(seen.iter().all(|&s| s == 1));
        // Children lie inside their parent.
        for (i, node) in bvh.nodes.iter().enumerate() {
            if node.primitive_count == 0 {
                for child in [i + 1, node.offset as usize] {
                    let c = bvh.nodes[child].bounds;
                    assert!(
                        c.min.cmpge(node.bounds.min).all() && c.max.cmple(node.bounds.max).all()
                    );
                }
            }
        }
    }
}
