//! A bounding volume hierarchy built with the binned surface area heuristic (Wald 2007, "On fast
//! Construction of SAH-based Bounding Volume Hierarchies") as a binary tree, then collapsed into a 4-wide
//! tree whose nodes hold their four children's boxes side by side for one SIMD slab test (Dammertz et al.
//! 2008, "Shallow Bounding Volume Hierarchies for Fast SIMD Ray Tracing of Incoherent Rays"), flattened
//! depth-first for traversal.

use glam::{BVec4A, Vec3, Vec3A, Vec4};
use rayon::prelude::*;

use super::{NoNodeCount, NodeCounter};
use crate::math::{Bounds3, Bounds4, Ray, RayLanes};

/// Number of SAH bins per split.
const BIN_COUNT: usize = 16;
const _: () = assert!(BIN_COUNT <= u8::MAX as usize + 1);
/// Largest number of primitives in a leaf.
const MAX_LEAF_SIZE: usize = 4;
/// Relative cost of a traversal step against one primitive test.
const TRAVERSAL_COST: f32 = 1.0;
/// Subtrees with more primitives than this are built in parallel.
const PARALLEL_THRESHOLD: usize = 4096;
/// Below this depth, splits halve the primitive list (median split) instead of following the SAH, so that
/// the binary tree is never deeper than this plus log₂(count) ≤ 32 levels, and the 4-wide tree, whose every
/// level spans at least one binary level, no deeper either.
const SAH_DEPTH_LIMIT: usize = 28;
/// Children per node.
const WIDTH: usize = 4;
/// Traversal stack sizes, smallest first. A query takes the smallest that holds the tree's
/// [`Bvh::stack_entries_needed`]: a node of depth `d` pushes its four children above at most three waiting
/// siblings of each of its `d − 1` ancestors, so a tree of `d` levels needs `3(d − 1) + 4` entries. The
/// last size holds the deepest tree the depth limit allows (`d ≤ SAH_DEPTH_LIMIT + 32`). Safe Rust has no
/// uninitialised arrays, so each query zeroes its stack: up to 32 entries (256 bytes) that is a few vector
/// stores in line, beyond it a call to `memset`.
const STACK_SIZES: [usize; 4] = [16, 32, 64, 3 * (SAH_DEPTH_LIMIT + 32) + 1];

/// Marks a child reference as a leaf: `LEAF_FLAG | leaf number << LEAF_COUNT_BITS | (count − 1)`, the
/// leaf's primitives lying at `LEAF_SLOTS · leaf number` in [`Bvh::primitives`], so that the reference
/// without its flag and count bits is their offset. Otherwise a child reference is the index of an interior
/// node.
const LEAF_FLAG: u32 = 1 << 31;
/// Bits of a leaf reference that hold its primitive count less one.
const LEAF_COUNT_BITS: u32 = 2;
/// Primitive slots per leaf in [`Bvh::primitives`]: leaves shorter than this are padded, so that leaf
/// numbers index per-leaf data of the tree's users (an [`Aggregate`](super::Aggregate)'s triangle packs).
const LEAF_SLOTS: usize = 1 << LEAF_COUNT_BITS;
const _: () = assert!(MAX_LEAF_SIZE <= LEAF_SLOTS);
/// What fills the unused slots of a short leaf: no primitive's index (see [`Bvh::build`]), so that a leaf's
/// slots tell its primitives without its reference ([`Bvh::leaves`]); traversal reads only the slots that
/// the counts in the references bound.
const PADDING: u32 = u32::MAX;
/// Primitive counts from this on do not fit the leaf references.
const PRIMITIVE_LIMIT: usize = 1 << (31 - LEAF_COUNT_BITS);

/// A flattened interior node of the 4-wide tree: up to four children, each a box and a reference (an
/// interior node index, or a leaf's primitive range: see [`LEAF_FLAG`]).
#[derive(Clone, Copy, Debug)]
struct Node {
    /// The children's boxes; unused lanes hold [`Bounds3::EMPTY`], which the slab test does not reject by
    /// itself (it spans every slab), hence `occupied`.
    bounds: Bounds4,
    children: [u32; WIDTH],
    /// Lane `i` set when child `i` exists; the first `n` lanes for `n` children.
    occupied: BVec4A,
}

/// A BVH over primitive indices.
#[derive(Debug, Default)]
pub struct Bvh {
    /// Interior nodes, the root first (when there are primitives).
    nodes: Vec<Node>,
    /// Leaf `n`'s primitives at `LEAF_SLOTS · n`, in the order they are visited, then padding.
    primitives: Vec<u32>,
    bounds: Bounds3,
    /// Traversal stack entries that a query can need: `3(d − 1) + 4` for a tree of `d` node levels.
    stack_entries_needed: usize,
}

/// An interior node of the build-time binary tree, before collapsing and flattening. The binary tree over
/// `n` items (partitioned in place, so that every subtree holds a contiguous range of them) keeps its
/// interior nodes in `n − 1` slots of one array, without an allocation per node: a subtree over `count`
/// items owns `count − 1` consecutive slots, its root in the first, then its left subtree's `left − 1`
/// slots, then its right subtree's `count − left − 1` (`left` being the left subtree's item count). A
/// leaf owns no slot: its bounds are its items' union, computed again when flattening (in the same order,
/// so the same bits).
#[derive(Clone, Copy)]
struct BinaryNode {
    bounds: Bounds3,
    /// Items in the left subtree, with [`LEFT_IS_LEAF`] and [`RIGHT_IS_LEAF`] telling which children are
    /// leaves.
    split: u32,
}

impl BinaryNode {
    /// What fills a slot until its node is built; all zero bits, so that the allocator can hand out
    /// untouched zeroed pages and they are first written by the thread building the subtree.
    const UNBUILT: Self = Self {
        bounds: Bounds3 {
            min: Vec3::ZERO,
            max: Vec3::ZERO,
        },
        split: 0,
    };
}

/// Set in a [`BinaryNode`]'s split when its left child is a leaf.
const LEFT_IS_LEAF: u32 = 1 << 31;
/// Set in a [`BinaryNode`]'s split when its right child is a leaf.
const RIGHT_IS_LEAF: u32 = 1 << 30;
const _: () = assert!(PRIMITIVE_LIMIT <= RIGHT_IS_LEAF as usize);

/// A subtree of the binary tree while it is collapsed: the items `first..first + count`, and its root's
/// slot among the [`BinaryNode`]s unless it is a leaf.
#[derive(Clone, Copy)]
struct Subtree {
    bounds: Bounds3,
    first: u32,
    count: u32,
    slot: Option<u32>,
}

/// The binary tree built over `items`: its interior nodes, laid out as [`BinaryNode`] describes.
struct BinaryTree<'a> {
    items: &'a [Item],
    nodes: &'a [BinaryNode],
}

impl BinaryTree<'_> {
    /// The subtree over `count` items from `first`: a leaf, or rooted at `slot`.
    fn subtree(&self, first: u32, count: u32, leaf: bool, slot: u32) -> Subtree {
        if leaf {
            let items = &self.items[first as usize..(first + count) as usize];
            Subtree {
                bounds: items.iter().fold(Bounds3::EMPTY, |b, i| b.union(i.bounds)),
                first,
                count,
                slot: None,
            }
        } else {
            Subtree {
                bounds: self.nodes[slot as usize].bounds,
                first,
                count,
                slot: Some(slot),
            }
        }
    }

    /// The two children of the interior subtree rooted at `slot` over `count` items from `first`.
    fn children(&self, first: u32, count: u32, slot: u32) -> [Subtree; 2] {
        let split = self.nodes[slot as usize].split;
        let left = split & !(LEFT_IS_LEAF | RIGHT_IS_LEAF);
        [
            self.subtree(first, left, split & LEFT_IS_LEAF != 0, slot + 1),
            self.subtree(
                first + left,
                count - left,
                split & RIGHT_IS_LEAF != 0,
                slot + left,
            ),
        ]
    }
}

#[derive(Clone, Copy)]
struct Item {
    index: u32,
    bounds: Bounds3,
    centroid: Vec3,
}

/// Number of set bits of a four-bit mask.
const HIT_COUNT: [u8; 16] = [0, 1, 1, 2, 1, 2, 2, 3, 1, 2, 2, 3, 2, 3, 3, 4];

impl Bvh {
    /// Builds the hierarchy over `(primitive index, bounds)` pairs.
    ///
    /// # Panics
    ///
    /// With 2²⁹ primitives or more (far beyond what memory holds as shapes), or with `u32::MAX` as a
    /// primitive index (it marks the padding of short leaves).
    #[must_use]
    pub fn build(primitives: &[(u32, Bounds3)]) -> Self {
        Self::build_from(primitives.iter().copied())
    }

    /// [`Bvh::build`] over the pairs as an iterator yields them, so that no list of them need be made
    /// first; its size hint's upper bound, when it has one, sets the capacity of the build's working list.
    ///
    /// # Panics
    ///
    /// As [`Bvh::build`].
    #[must_use]
    pub fn build_from(primitives: impl Iterator<Item = (u32, Bounds3)> + Send) -> Self {
        // A large build runs on the thread pool, its serial parts too, so that its working memory (the items
        // and binary nodes, several times the finished tree) is taken from and given back to the pool
        // threads' allocator arenas rather than the caller's. With glibc the caller's heap then stays below
        // the trim threshold when builds repeat (as in the criterion bench, with a 19 MB clone of the shapes
        // each time), and is not handed back to the system and faulted in again at every build.
        if primitives
            .size_hint()
            .1
            .is_none_or(|upper| upper > PARALLEL_THRESHOLD)
        {
            rayon::scope(|_| Self::build_here(primitives))
        } else {
            Self::build_here(primitives)
        }
    }

    /// [`Bvh::build_from`] on the calling thread (its parallel parts still on the pool).
    fn build_here(primitives: impl Iterator<Item = (u32, Bounds3)>) -> Self {
        let (lower, upper) = primitives.size_hint();
        let mut items = Vec::with_capacity(upper.unwrap_or(lower));
        items.extend(primitives.map(|(index, bounds)| {
            assert_ne!(index, PADDING, "u32::MAX is no primitive index of a BVH");
            Item {
                index,
                bounds,
                centroid: bounds.centroid(),
            }
        }));
        if items.is_empty() {
            return Self::default();
        }
        assert!(
            items.len() < PRIMITIVE_LIMIT,
            "a BVH holds fewer than {PRIMITIVE_LIMIT} primitives"
        );
        let primitive_count = items.len();
        let mut nodes = vec![BinaryNode::UNBUILT; primitive_count - 1];
        let leaves = build_recursive(&mut items, &mut nodes, &mut vec![0; primitive_count], 0);
        let tree = BinaryTree {
            items: &items,
            nodes: &nodes,
        };
        let count = primitive_count as u32;
        let root = tree.subtree(0, count, leaves == 1, 0);
        let mut bvh = Self {
            nodes: Vec::with_capacity(primitive_count / 2 + 1),
            primitives: Vec::with_capacity(LEAF_SLOTS * leaves),
            bounds: root.bounds,
            stack_entries_needed: 0,
        };
        // A leaf root becomes the only child of a root node, so that traversal always starts at a node.
        let depth = if root.slot.is_none() {
            bvh.flatten_node(&tree, [root; WIDTH], 1)
        } else {
            let [left, right] = tree.children(0, count, 0);
            bvh.flatten_node(&tree, [left, right, left, left], 2)
        };
        bvh.stack_entries_needed = 3 * (depth - 1) + WIDTH;
        assert!(
            bvh.stack_entries_needed <= STACK_SIZES[STACK_SIZES.len() - 1],
            "BVH of {depth} levels is deeper than the traversal stack allows"
        );
        bvh
    }

    /// Number of (4-wide) nodes.
    #[must_use]
    pub fn node_count(&self) -> usize {
        self.nodes.len()
    }

    /// Bounds of everything in the hierarchy.
    #[must_use]
    pub fn bounds(&self) -> Bounds3 {
        self.bounds
    }

    /// Traversal stack entries a query can need: `3(d − 1) + 4` for a tree of `d` levels, at most 181.
    #[must_use]
    pub fn stack_entries_needed(&self) -> usize {
        self.stack_entries_needed
    }

    /// Flattens one 4-wide node over the first `count` of `children` (one or two binary subtrees at
    /// first): while there are fewer than four, the interior child with the largest surface area (the one
    /// a random ray most likely enters) gives way to its two children, as in Wald et al. 2008 ("Getting
    /// Rid of Packets", section 3.1). Returns the depth of the subtree in 4-wide nodes.
    fn flatten_node(
        &mut self,
        tree: &BinaryTree<'_>,
        mut children: [Subtree; WIDTH],
        mut count: usize,
    ) -> usize {
        while count < WIDTH {
            let largest = children[..count]
                .iter()
                .enumerate()
                .filter(|(_, child)| child.slot.is_some())
                .max_by(|(_, a), (_, b)| {
                    a.bounds.surface_area().total_cmp(&b.bounds.surface_area())
                })
                .map(|(position, _)| position);
            let Some(position) = largest else { break };
            let Subtree {
                first,
                count: items,
                slot: Some(slot),
                ..
            } = children[position]
            else {
                unreachable!("only interior children are expanded")
            };
            // In place, so that the children stay in depth-first order.
            children.copy_within(position + 1..count, position + 2);
            [children[position], children[position + 1]] = tree.children(first, items, slot);
            count += 1;
        }
        let index = self.nodes.len();
        let mut boxes = [Bounds3::EMPTY; WIDTH];
        for (slot, child) in children[..count].iter().enumerate() {
            boxes[slot] = child.bounds;
        }
        self.nodes.push(Node {
            bounds: Bounds4::new(boxes),
            children: [0; WIDTH],
            occupied: BVec4A::from_array(std::array::from_fn(|lane| lane < count)),
        });
        let mut depth = 1;
        for (slot, child) in children[..count].iter().enumerate() {
            let reference = match child.slot {
                None => {
                    debug_assert!((1..=MAX_LEAF_SIZE).contains(&(child.count as usize)));
                    let leaf = (self.primitives.len() / LEAF_SLOTS) as u32;
                    let items =
                        &tree.items[child.first as usize..(child.first + child.count) as usize];
                    let mut primitives = [PADDING; LEAF_SLOTS];
                    for (primitive, item) in primitives.iter_mut().zip(items) {
                        *primitive = item.index;
                    }
                    self.primitives.extend_from_slice(&primitives);
                    LEAF_FLAG | leaf << LEAF_COUNT_BITS | (child.count - 1)
                }
                Some(child_slot) => {
                    let child_index = self.nodes.len() as u32;
                    let [left, right] = tree.children(child.first, child.count, child_slot);
                    depth = depth.max(1 + self.flatten_node(tree, [left, right, left, left], 2));
                    child_index
                }
            };
            self.nodes[index].children[slot] = reference;
        }
        depth
    }

    /// Number of leaves; leaf numbers run from 0 to this less one.
    #[must_use]
    pub fn leaf_count(&self) -> usize {
        self.primitives.len() / LEAF_SLOTS
    }

    /// Every leaf's primitives, indexed by leaf number (as [`Bvh::traverse_leaves_counted`] names them).
    #[must_use]
    pub fn leaves(&self) -> Vec<&[u32]> {
        self.leaf_slots().iter().map(leaf_primitives).collect()
    }

    /// [`Bvh::leaves`] as a parallel iterator, indexed by leaf number, that collects nothing: for building
    /// per-leaf data.
    #[must_use]
    pub fn parallel_leaves(&self) -> impl IndexedParallelIterator<Item = &[u32]> {
        self.leaf_slots().par_iter().map(leaf_primitives)
    }

    /// Every leaf's [`LEAF_SLOTS`] slots of [`Bvh::primitives`], indexed by leaf number.
    fn leaf_slots(&self) -> &[[u32; LEAF_SLOTS]] {
        self.primitives.as_chunks().0
    }

    /// The number and primitives of the leaf of `reference` (one with [`LEAF_FLAG`] set).
    #[inline(always)]
    fn leaf(&self, reference: u32) -> (u32, &[u32]) {
        let unflagged = reference & !LEAF_FLAG;
        let first = (unflagged & !(LEAF_SLOTS as u32 - 1)) as usize;
        let count = (unflagged & (LEAF_SLOTS as u32 - 1)) as usize + 1;
        (
            unflagged >> LEAF_COUNT_BITS,
            &self.primitives[first..first + count],
        )
    }

    /// Visits leaves front to back along the ray; `visit(primitive, t_max)` returns the new `t_max`.
    #[inline]
    pub fn traverse_closest(&self, ray: &Ray, t_max: f32, visit: impl FnMut(u32, f32) -> f32) {
        self.traverse_closest_counted(ray, t_max, visit, &mut NoNodeCount);
    }

    /// [`Bvh::traverse_closest`] telling `counter` of every node it tests: one visit per 4-wide node,
    /// whose four boxes are tested at once (`--stats`; [`NoNodeCount`] compiles the counting away).
    #[inline]
    pub fn traverse_closest_counted(
        &self,
        ray: &Ray,
        t_max: f32,
        mut visit: impl FnMut(u32, f32) -> f32,
        counter: &mut impl NodeCounter,
    ) {
        self.traverse_leaves_counted(
            ray,
            t_max,
            |_, primitives, mut t_max| {
                for &primitive in primitives {
                    t_max = visit(primitive, t_max);
                }
                t_max
            },
            counter,
        );
    }

    /// [`Bvh::traverse_closest_counted`] visiting whole leaves: `visit(leaf number, primitives, t_max)`
    /// returns the new `t_max`.
    #[inline]
    pub fn traverse_leaves_counted(
        &self,
        ray: &Ray,
        t_max: f32,
        mut visit: impl FnMut(u32, &[u32], f32) -> f32,
        counter: &mut impl NodeCounter,
    ) {
        if self.nodes.is_empty() {
            return;
        }
        // The smallest stack the tree's depth allows, so that its zeroing stays short.
        let needed = self.stack_entries_needed;
        if needed <= STACK_SIZES[0] {
            self.traverse::<{ STACK_SIZES[0] }>(ray, t_max, &mut visit, counter);
        } else if needed <= STACK_SIZES[1] {
            self.traverse::<{ STACK_SIZES[1] }>(ray, t_max, &mut visit, counter);
        } else if needed <= STACK_SIZES[2] {
            self.traverse::<{ STACK_SIZES[2] }>(ray, t_max, &mut visit, counter);
        } else {
            self.traverse::<{ STACK_SIZES[3] }>(ray, t_max, &mut visit, counter);
        }
    }

    /// The traversal with a stack of `STACK` entries (at least [`Bvh::stack_entries_needed`]).
    #[inline]
    fn traverse<const STACK: usize>(
        &self,
        ray: &Ray,
        mut t_max: f32,
        visit: &mut impl FnMut(u32, &[u32], f32) -> f32,
        counter: &mut impl NodeCounter,
    ) {
        let lanes = ray_lanes(ray);
        // The root is tested before the stack exists, so that a ray missing all of the root's children
        // (as the old binary traversal's root-box test did) pays no zeroing.
        let (keys, count) = self.children_hit(0, &lanes, t_max, counter);
        if count == 0 {
            return;
        }
        let mut stack = [0u64; STACK];
        stack[..WIDTH].copy_from_slice(&keys);
        // The nearest child hit is visited next without going through the stack (the others wait on
        // it), so that descending does not wait for a store and the load that reads it back.
        let mut size = count - 1;
        let mut current = nearest(&keys, count);
        loop {
            if current & LEAF_FLAG == 0 {
                let (keys, count) = self.children_hit(current, &lanes, t_max, counter);
                stack[size..size + WIDTH].copy_from_slice(&keys);
                if count != 0 {
                    size += count - 1;
                    current = nearest(&keys, count);
                    continue;
                }
            } else {
                let (leaf, primitives) = self.leaf(current);
                t_max = visit(leaf, primitives, t_max);
            }
            // The next waiting child that the ray still enters before the closest hit found.
            current = loop {
                if size == 0 {
                    return;
                }
                size -= 1;
                let entry = stack[size];
                // The entry's high half is minus the child's entry distance (see `children_hit`).
                if f32::from_bits((entry >> 32) as u32) >= -t_max {
                    break entry as u32;
                }
            };
        }
    }

    /// Tests node `index`'s four boxes at once; returns the stack entries of its children hit before
    /// `t_max`, the farthest first, and how many there are. A hit child's entry is `(minus its entry
    /// distance) bits << 32 | child reference`: distances are ≥ 0 (and not NaN), so their negations all have
    /// the sign bit set, with the magnitude bits in distance order, and one integer sort orders the children
    /// as `(distance, reference)` pairs; pushing the first `count` entries puts the nearest child on top
    /// (children hit after a closer primitive hit are skipped when popped). Branch-free: a missed child's
    /// entry is its bare reference, below 2³² and so below every hit's entry, and sorts after the hits,
    /// into stack slots above the new top. The negation and the masking of missed lanes are two SIMD
    /// operations for all four children.
    #[inline(always)]
    fn children_hit(
        &self,
        index: u32,
        lanes: &RayLanes,
        t_max: f32,
        counter: &mut impl NodeCounter,
    ) -> ([u64; WIDTH], usize) {
        let node = &self.nodes[index as usize];
        counter.visit_node();
        let (hits, entry) = node.bounds.entry_lanes(lanes, t_max);
        let hits = hits & node.occupied;
        let high = Vec4::select(hits, -entry, Vec4::ZERO).to_array();
        let key =
            |lane: usize| u64::from(high[lane].to_bits()) << 32 | u64::from(node.children[lane]);
        (
            sort_descending([key(0), key(1), key(2), key(3)]),
            usize::from(HIT_COUNT[hits.bitmask() as usize]),
        )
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
        self.traverse_any_leaves_counted(
            ray,
            t_max,
            |_, primitives| {
                found = primitives.iter().any(|&primitive| test(primitive));
                found
            },
            counter,
        );
        found
    }

    /// Visits the leaves whose boxes the ray meets before `t_max`, in no particular order of distance,
    /// until `visit(leaf number, primitives)` returns true (it found what an any-hit query looks for).
    /// Unlike [`Bvh::traverse_leaves_counted`] it neither sorts a node's children nor tests their
    /// distances again when popping them: `t_max` never shrinks, so every child pushed is still entered.
    /// Leaves are reached in depth-first order of the tree, a node's children in the order they were
    /// built.
    #[inline]
    pub fn traverse_any_leaves_counted(
        &self,
        ray: &Ray,
        t_max: f32,
        mut visit: impl FnMut(u32, &[u32]) -> bool,
        counter: &mut impl NodeCounter,
    ) {
        if self.nodes.is_empty() {
            return;
        }
        let needed = self.stack_entries_needed;
        if needed <= STACK_SIZES[0] {
            self.traverse_any_with_stack::<{ STACK_SIZES[0] }>(ray, t_max, &mut visit, counter);
        } else if needed <= STACK_SIZES[1] {
            self.traverse_any_with_stack::<{ STACK_SIZES[1] }>(ray, t_max, &mut visit, counter);
        } else if needed <= STACK_SIZES[2] {
            self.traverse_any_with_stack::<{ STACK_SIZES[2] }>(ray, t_max, &mut visit, counter);
        } else {
            self.traverse_any_with_stack::<{ STACK_SIZES[3] }>(ray, t_max, &mut visit, counter);
        }
    }

    /// The any-hit traversal with a stack of `STACK` references (at least [`Bvh::stack_entries_needed`]).
    #[inline]
    fn traverse_any_with_stack<const STACK: usize>(
        &self,
        ray: &Ray,
        t_max: f32,
        visit: &mut impl FnMut(u32, &[u32]) -> bool,
        counter: &mut impl NodeCounter,
    ) {
        let lanes = ray_lanes(ray);
        // The root first, so that a ray missing all of its children pays no stack zeroing.
        let hits = self.children_entered(0, &lanes, t_max, counter);
        if hits == 0 {
            return;
        }
        let mut stack = [0u32; STACK];
        // The first child hit is visited next without going through the stack, the others pushed.
        let mut current = self.nodes[0].children[hits.trailing_zeros() as usize];
        let mut size = self.push_children(0, hits & (hits - 1), &mut stack[..WIDTH]);
        loop {
            if current & LEAF_FLAG == 0 {
                let hits = self.children_entered(current, &lanes, t_max, counter);
                if hits != 0 {
                    let next =
                        self.nodes[current as usize].children[hits.trailing_zeros() as usize];
                    size += self.push_children(
                        current,
                        hits & (hits - 1),
                        &mut stack[size..size + WIDTH],
                    );
                    current = next;
                    continue;
                }
            } else {
                let (leaf, primitives) = self.leaf(current);
                if visit(leaf, primitives) {
                    return;
                }
            }
            if size == 0 {
                return;
            }
            size -= 1;
            current = stack[size];
        }
    }

    /// Bit `i` set when the ray enters node `index`'s child `i` before `t_max`.
    #[inline(always)]
    fn children_entered(
        &self,
        index: u32,
        lanes: &RayLanes,
        t_max: f32,
        counter: &mut impl NodeCounter,
    ) -> u32 {
        let node = &self.nodes[index as usize];
        counter.visit_node();
        let (hits, _) = node.bounds.entry_lanes(lanes, t_max);
        (hits & node.occupied).bitmask()
    }

    /// Writes the references of node `index`'s children set in `hits` to `slots` (four), the first child
    /// last so that it is popped first, and returns how many. Branch-free: every reference is written at
    /// the current offset, which only moves past the hit ones (it never exceeds the lane, so masking it
    /// only shows the compiler the bound).
    #[inline(always)]
    fn push_children(&self, index: u32, hits: u32, slots: &mut [u32]) -> usize {
        let node = &self.nodes[index as usize];
        let mut offset = 0;
        for lane in (0..WIDTH).rev() {
            slots[offset & (WIDTH - 1)] = node.children[lane];
            offset += (hits >> lane & 1) as usize;
        }
        offset
    }
}

/// A leaf's primitives among its slots: those before the first padding.
fn leaf_primitives(slots: &[u32; LEAF_SLOTS]) -> &[u32] {
    let count = slots
        .iter()
        .position(|&primitive| primitive == PADDING)
        .unwrap_or(LEAF_SLOTS);
    &slots[..count]
}

/// The ray in SIMD registers for every node's slab test. Its inverse direction is one four-lane division
/// (`Vec3A`) rather than three scalar ones: each lane is the same correctly rounded quotient.
#[inline(always)]
fn ray_lanes(ray: &Ray) -> RayLanes {
    RayLanes::new(ray.origin, Vec3A::from(ray.direction).recip().into())
}

/// The reference of the nearest of `count` (1 to 4) children hit, from their entries sorted as
/// [`Bvh::children_hit`] returns them: entry `count − 1`, chosen by conditional moves rather than read
/// back from the stack.
#[inline(always)]
fn nearest(keys: &[u64; WIDTH], count: usize) -> u32 {
    let mut nearest = keys[0];
    for (position, &key) in keys.iter().enumerate().skip(1) {
        if count > position {
            nearest = key;
        }
    }
    nearest as u32
}

/// Sorts four keys, largest first, with the five compare-exchanges of the optimal sorting network (Knuth,
/// TAOCP vol. 3, 5.3.4), which compile to conditional moves.
#[inline]
fn sort_descending(mut keys: [u64; 4]) -> [u64; 4] {
    for (a, b) in [(0, 1), (2, 3), (0, 2), (1, 3), (1, 2)] {
        let (high, low) = (keys[a].max(keys[b]), keys[a].min(keys[b]));
        keys[a] = high;
        keys[b] = low;
    }
    keys
}

/// Builds the binary subtree over `items` (partitioning them), its interior nodes into `nodes` (one fewer
/// than the items, laid out as [`BinaryNode`] describes); returns its number of leaves, 1 when it is a leaf
/// itself. `bins` (one per item) is scratch space for the items' SAH bins.
fn build_recursive(
    items: &mut [Item],
    nodes: &mut [BinaryNode],
    bins: &mut [u8],
    depth: usize,
) -> usize {
    debug_assert_eq!(nodes.len() + 1, items.len());
    debug_assert_eq!(bins.len(), items.len());
    // Both folds in one pass, each in item order as before: two independent chains of dependent steps.
    let (bounds, centroid_bounds) = items
        .iter()
        .fold((Bounds3::EMPTY, Bounds3::EMPTY), |(b, c), i| {
            (b.union(i.bounds), c.with_point(i.centroid))
        });
    if items.len() <= 1 {
        return 1;
    }
    let axis = centroid_bounds.longest_axis();
    let (low, high) = (centroid_bounds.min[axis], centroid_bounds.max[axis]);
    if !(high > low) || depth >= SAH_DEPTH_LIMIT {
        // All centroids coincide, or the SAH has gone deep (geometrically spaced primitives): split the list
        // in half along the longest axis if the leaf would be too big.
        if items.len() <= MAX_LEAF_SIZE {
            return 1;
        }
        let middle = items.len() / 2;
        items.select_nth_unstable_by(middle, |a, b| a.centroid[axis].total_cmp(&b.centroid[axis]));
        return interior(items, nodes, bins, middle, bounds, depth);
    }
    // Bin the centroids and sweep for the cheapest split (surface area heuristic).
    let bin_of =
        |c: Vec3| (((c[axis] - low) / (high - low) * BIN_COUNT as f32) as usize).min(BIN_COUNT - 1);
    let mut bin_bounds = [Bounds3::EMPTY; BIN_COUNT];
    let mut bin_counts = [0usize; BIN_COUNT];
    for (item, item_bin) in items.iter().zip(bins.iter_mut()) {
        let bin = bin_of(item.centroid);
        // Kept for the partition, which would otherwise divide again.
        *item_bin = bin as u8;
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
        return 1;
    }
    // Partition by bin. The item at `i` when the loop reaches it has not moved yet (swaps only touch
    // positions up to `i`), so its bin is still `bins[i]`.
    let mut middle = 0;
    for (i, &bin) in bins.iter().enumerate() {
        if usize::from(bin) < best_split {
            items.swap(i, middle);
            middle += 1;
        }
    }
    if middle == 0 || middle == items.len() {
        middle = items.len() / 2;
    }
    interior(items, nodes, bins, middle, bounds, depth)
}

/// Builds the interior node over `items` split at `middle` into `nodes[0]`, its subtrees into the rest of
/// `nodes`; returns its number of leaves.
fn interior(
    items: &mut [Item],
    nodes: &mut [BinaryNode],
    bins: &mut [u8],
    middle: usize,
    bounds: Bounds3,
    depth: usize,
) -> usize {
    let parallel = items.len() > PARALLEL_THRESHOLD;
    let (left_items, right_items) = items.split_at_mut(middle);
    let (root, rest) = nodes
        .split_first_mut()
        .expect("an interior node over two items or more has a slot");
    let (left_nodes, right_nodes) = rest.split_at_mut(middle - 1);
    let (left_bins, right_bins) = bins.split_at_mut(middle);
    let (left, right) = if parallel {
        rayon::join(
            || build_recursive(left_items, left_nodes, left_bins, depth + 1),
            || build_recursive(right_items, right_nodes, right_bins, depth + 1),
        )
    } else {
        (
            build_recursive(left_items, left_nodes, left_bins, depth + 1),
            build_recursive(right_items, right_nodes, right_bins, depth + 1),
        )
    };
    let mut split = middle as u32;
    if left == 1 {
        split |= LEFT_IS_LEAF;
    }
    if right == 1 {
        split |= RIGHT_IS_LEAF;
    }
    *root = BinaryNode { bounds, split };
    left + right
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Ray;
    use crate::math::sampling::Pcg32;

    /// The children of node `index`: `(box, reference)` per occupied slot.
    fn children(bvh: &Bvh, index: usize) -> Vec<(Bounds3, u32)> {
        let node = &bvh.nodes[index];
        (0..WIDTH)
            .filter(|&slot| node.occupied.test(slot))
            .map(|slot| (node.bounds.lane(slot), node.children[slot]))
            .collect()
    }

    fn depth(bvh: &Bvh, index: usize) -> usize {
        1 + children(bvh, index)
            .into_iter()
            .filter(|&(_, reference)| reference & LEAF_FLAG == 0)
            .map(|(_, reference)| depth(bvh, reference as usize))
            .max()
            .unwrap_or(0)
    }

    fn random_boxes(count: u32, seed: u64) -> Vec<(u32, Bounds3)> {
        let mut rng = Pcg32::new(seed, 6);
        (0..count)
            .map(|i| {
                let c = Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) * 100.0;
                let half = Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) * 2.0;
                (i, Bounds3::from_corners(c - half, c + half))
            })
            .collect()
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
        let levels = depth(&bvh, 0);
        assert_eq!(bvh.stack_entries_needed(), 3 * (levels - 1) + WIDTH);
        assert!(levels <= SAH_DEPTH_LIMIT + 32, "depth {levels}");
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
        let prims = random_boxes(10_000, 5);
        let bvh = Bvh::build(&prims);
        let mut seen = vec![0u32; prims.len()];
        for &p in bvh.leaves().concat().iter() {
            seen[p as usize] += 1;
        }
        assert!(seen.iter().all(|&s| s == 1));
        // Only padding lies outside the leaves.
        let padding = bvh.primitives.iter().filter(|&&p| p == PADDING).count();
        assert_eq!(padding + prims.len(), bvh.primitives.len());
        let leaves = bvh.leaves();
        assert_eq!(leaves, bvh.parallel_leaves().collect::<Vec<_>>());
        let mut leaf_primitives = 0;
        for index in 0..bvh.nodes.len() {
            let node = &bvh.nodes[index];
            let occupied = node.occupied.bitmask();
            assert!(occupied != 0 && (occupied + 1).is_power_of_two());
            for (bounds, reference) in children(&bvh, index) {
                if reference & LEAF_FLAG != 0 {
                    // Leaf boxes hold their primitives.
                    let (leaf, primitives) = bvh.leaf(reference);
                    // The slots tell the same primitives as the reference.
                    assert_eq!(leaves[leaf as usize], primitives);
                    for &p in primitives {
                        assert_eq!(bounds.union(prims[p as usize].1), bounds);
                    }
                    leaf_primitives += primitives.len();
                } else {
                    // Children lie inside their parent.
                    for (child, _) in children(&bvh, reference as usize) {
                        assert_eq!(bounds.union(child), bounds);
                    }
                }
            }
        }
        assert_eq!(leaf_primitives, prims.len());
        // Interior nodes are mostly full: about a third as many as leaves.
        assert!(
            bvh.node_count() < prims.len() / 2,
            "{} nodes",
            bvh.node_count()
        );
    }

    #[test]
    fn traversal_finds_the_brute_force_closest_and_any_hit() {
        // Primitives are boxes, "hit" where the ray enters them; the closest hit must be the brute-force
        // minimum for every ray, and any-hit must agree with whether there is one.
        for (count, seed) in [(1, 1), (3, 2), (5, 3), (17, 4), (2_000, 5)] {
            let prims = random_boxes(count, seed);
            let bvh = Bvh::build(&prims);
            let mut rng = Pcg32::new(seed, 9);
            for _ in 0..2_000 {
                let origin =
                    Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) * 140.0 - 20.0;
                let target = Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) * 100.0;
                let ray = Ray::new(origin, (target - origin).normalize());
                let t_max = if rng.next_f32() < 0.5 {
                    f32::INFINITY
                } else {
                    60.0
                };
                let entry = |p: u32| {
                    prims[p as usize].1.entry_distance_wide(
                        ray.origin.into(),
                        ray.direction.recip().into(),
                        t_max,
                    )
                };
                let expected = (0..count).filter_map(entry).min_by(f32::total_cmp);
                let mut closest = None;
                bvh.traverse_closest(&ray, t_max, |p, limit| match entry(p) {
                    Some(t) if t < limit => {
                        closest = Some(t);
                        t
                    }
                    _ => limit,
                });
                // A hit at exactly `t_max` is no hit of the query.
                let expected = expected.filter(|&t| t < t_max);
                assert_eq!(closest, expected, "{count} boxes, ray {ray:?}");
                let any = bvh.traverse_any(&ray, t_max, |p| entry(p).is_some_and(|t| t < t_max));
                assert_eq!(any, expected.is_some(), "{count} boxes, ray {ray:?}");
            }
        }
    }

    #[test]
    fn unused_child_slots_are_never_entered() {
        // Two primitives: one node with two unused slots; a NaN ray meets every box the slab test sees.
        let prims = random_boxes(2, 7);
        let bvh = Bvh::build(&prims);
        assert_eq!(bvh.node_count(), 1);
        for direction in [Vec3::NAN, Vec3::X, Vec3::new(-1.0, 0.5, 0.25)] {
            let mut visited = Vec::new();
            bvh.traverse_closest(
                &Ray::new(Vec3::splat(-1.0), direction),
                f32::INFINITY,
                |p, t| {
                    visited.push(p);
                    t
                },
            );
            visited.sort_unstable();
            assert!(visited.len() <= 2 && visited.windows(2).all(|w| w[0] < w[1]));
        }
    }

    #[test]
    fn sorting_network_sorts_every_order() {
        let mut rng = Pcg32::new(3, 4);
        for _ in 0..1_000 {
            let keys = [0; 4].map(|_| u64::from(rng.next_u32() % 5));
            let mut expected = keys;
            expected.sort_unstable_by(|a, b| b.cmp(a));
            assert_eq!(sort_descending(keys), expected);
        }
    }
}
