//! Axis-aligned bounding boxes and the NaN-safe slab test used by the BVH, one box at a time
//! ([`Bounds3`]) and four at once ([`Bounds4`], the node of the 4-wide BVH).

use glam::{BVec4A, Vec3, Vec3A, Vec4};

use super::error_bounds::gamma;

/// An axis-aligned box `[min, max]`. The empty box has `min = +∞`, `max = −∞`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bounds3 {
    /// Lower corner.
    pub min: Vec3,
    /// Upper corner.
    pub max: Vec3,
}

impl Default for Bounds3 {
    fn default() -> Self {
        Self::EMPTY
    }
}

impl Bounds3 {
    /// The box that contains nothing; the identity of [`Bounds3::union`].
    pub const EMPTY: Self = Self {
        min: Vec3::INFINITY,
        max: Vec3::NEG_INFINITY,
    };

    /// The box spanned by two corners in any order.
    #[inline]
    #[must_use]
    pub fn from_corners(a: Vec3, b: Vec3) -> Self {
        Self {
            min: a.min(b),
            max: a.max(b),
        }
    }

    /// The smallest box holding both boxes.
    #[inline]
    #[must_use]
    pub fn union(self, other: Self) -> Self {
        Self {
            min: self.min.min(other.min),
            max: self.max.max(other.max),
        }
    }

    /// The smallest box holding this box and a point.
    #[inline]
    #[must_use]
    pub fn with_point(self, point: Vec3) -> Self {
        Self {
            min: self.min.min(point),
            max: self.max.max(point),
        }
    }

    /// Whether the box contains no point.
    #[inline]
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.min.x > self.max.x || self.min.y > self.max.y || self.min.z > self.max.z
    }

    /// Centre of the box.
    #[inline]
    #[must_use]
    pub fn centroid(&self) -> Vec3 {
        0.5 * (self.min + self.max)
    }

    /// Edge lengths (zero for the empty box).
    #[inline]
    #[must_use]
    pub fn extent(&self) -> Vec3 {
        (self.max - self.min).max(Vec3::ZERO)
    }

    /// Surface area, the cost weight of the surface area heuristic.
    #[inline]
    #[must_use]
    pub fn surface_area(&self) -> f32 {
        if self.is_empty() {
            return 0.0;
        }
        let e = self.extent();
        2.0 * (e.x * e.y + e.y * e.z + e.z * e.x)
    }

    /// Index of the longest axis.
    #[inline]
    #[must_use]
    pub fn longest_axis(&self) -> usize {
        let e = self.extent();
        if e.x >= e.y && e.x >= e.z {
            0
        } else if e.y >= e.z {
            1
        } else {
            2
        }
    }

    /// The box grown by a relative margin of its own magnitude, so that rounding in the shapes' bounds cannot
    /// clip a surface.
    #[inline]
    #[must_use]
    pub fn padded(self) -> Self {
        let pad = gamma(4) * self.min.abs().max(self.max.abs()) + Vec3::splat(f32::MIN_POSITIVE);
        Self {
            min: self.min - pad,
            max: self.max + pad,
        }
    }

    /// Slab test: whether the ray `origin + t·d` with `inverse_direction = 1/d` overlaps the box for some
    /// `t ∈ [0, t_max]`. Comparisons are ordered so that the NaN of `0·∞` (an axis-parallel ray starting on a
    /// slab plane) never replaces an interval end (pbrt-v4 `Bounds3::IntersectP`), and the far distance is
    /// widened by 1 + 2γ₃ to stay conservative.
    #[inline]
    #[must_use]
    pub fn hit_by(&self, origin: Vec3, inverse_direction: Vec3, t_max: f32) -> bool {
        self.entry_distance_wide(origin.into(), inverse_direction.into(), t_max)
            .is_some()
    }

    /// Where the ray enters the box within `[0, t_max]` (0 when its origin is inside), or `None` when it
    /// misses: the three slabs at once in SIMD registers, then one comparison. Each `min`/`max` keeps its
    /// second operand when the first is NaN (SSE's `minps`/`maxps`, as glam's `Vec3A::min`/`max` compute
    /// them on every backend of glam 0.34), and the operands are ordered so that the result is exactly the
    /// scalar per-axis sequence's, bit for bit: a NaN never replaces an interval end (a unit test checks
    /// this against the scalar test, so a glam change that broke it would fail there).
    #[inline]
    #[must_use]
    pub fn entry_distance_wide(
        &self,
        origin: Vec3A,
        inverse_direction: Vec3A,
        t_max: f32,
    ) -> Option<f32> {
        let t_near_raw = (Vec3A::from(self.min) - origin) * inverse_direction;
        let t_far_raw = (Vec3A::from(self.max) - origin) * inverse_direction;
        // `far.min(near)` is `near` unless `far < near`; `near.max(far)` is `far` unless `near > far`.
        let t_near = t_far_raw.min(t_near_raw);
        let t_far = t_near_raw.max(t_far_raw) * (1.0 + 2.0 * gamma(3));
        let t0 = t_near.max(Vec3A::ZERO).max_element();
        let t1 = t_far.min(Vec3A::splat(t_max)).min_element();
        (t0 <= t1).then_some(t0)
    }
}

/// A ray prepared for [`Bounds4::entry_distances`]: each coordinate of its origin and of its inverse
/// direction `1/d` repeated in all four SIMD lanes, computed once per traversal.
#[derive(Clone, Copy, Debug)]
pub struct RayLanes {
    origin: [Vec4; 3],
    inverse_direction: [Vec4; 3],
}

impl RayLanes {
    /// Splats `origin` and `inverse_direction` (`1/d` per axis, ±∞ for a zero component) over four lanes.
    #[inline]
    #[must_use]
    pub fn new(origin: Vec3, inverse_direction: Vec3) -> Self {
        Self {
            origin: [0, 1, 2].map(|axis| Vec4::splat(origin[axis])),
            inverse_direction: [0, 1, 2].map(|axis| Vec4::splat(inverse_direction[axis])),
        }
    }
}

/// Four boxes in structure-of-arrays form, lane `i` of every vector belonging to box `i`, so that one slab
/// test meets all four (the node layout of a 4-wide BVH: Dammertz et al. 2008, "Shallow Bounding Volume
/// Hierarchies for Fast SIMD Ray Tracing of Incoherent Rays"; Wald et al. 2008, "Getting Rid of Packets").
#[derive(Clone, Copy, Debug)]
pub struct Bounds4 {
    /// Lower corners, per axis (x, y, z).
    min: [Vec4; 3],
    /// Upper corners, per axis.
    max: [Vec4; 3],
}

impl Bounds4 {
    /// Packs four boxes, lane `i` holding `boxes[i]`.
    #[must_use]
    pub fn new(boxes: [Bounds3; 4]) -> Self {
        let mut packed = Self {
            min: [Vec4::ZERO; 3],
            max: [Vec4::ZERO; 3],
        };
        for (lane, b) in boxes.iter().enumerate() {
            for axis in 0..3 {
                packed.min[axis][lane] = b.min[axis];
                packed.max[axis][lane] = b.max[axis];
            }
        }
        packed
    }

    /// Box `lane` (0 to 3).
    #[must_use]
    pub fn lane(&self, lane: usize) -> Bounds3 {
        Bounds3 {
            min: Vec3::new(self.min[0][lane], self.min[1][lane], self.min[2][lane]),
            max: Vec3::new(self.max[0][lane], self.max[1][lane], self.max[2][lane]),
        }
    }

    /// [`Bounds3::entry_distance_wide`] for the four boxes at once: bit `i` of the returned mask is set when
    /// the ray meets box `i` within `[0, t_max]`, and lane `i` of the returned vector is then where it
    /// enters (undefined for a missed box). The per-axis `min`/`max` keep their second operand when the
    /// first is NaN (SSE's `minps`/`maxps`, glam's `Vec4::min`/`max`), and the axes are folded into the
    /// interval in the scalar test's order with the running interval end as second operand, so that hits and
    /// entry distances equal [`Bounds3::entry_distance_wide`]'s bit for bit (a unit test checks this). Note
    /// that no box is missed by every ray: the slab test orders each pair of planes itself, so even
    /// [`Bounds3::EMPTY`] spans every slab; a BVH masks its unused lanes out of the result.
    #[inline]
    #[must_use]
    pub fn entry_distances(&self, ray: &RayLanes, t_max: f32) -> (u32, Vec4) {
        let (hits, entry) = self.entry_lanes(ray, t_max);
        (hits.bitmask(), entry)
    }

    /// [`Bounds4::entry_distances`] with the hits as a lane mask, for work that stays in SIMD registers
    /// (lane `i` of the returned vector is always at least 0 and never NaN).
    #[inline]
    #[must_use]
    pub fn entry_lanes(&self, ray: &RayLanes, t_max: f32) -> (BVec4A, Vec4) {
        let mut t0 = Vec4::ZERO;
        let mut t1 = Vec4::splat(t_max);
        for axis in 0..3 {
            let t_near_raw = (self.min[axis] - ray.origin[axis]) * ray.inverse_direction[axis];
            let t_far_raw = (self.max[axis] - ray.origin[axis]) * ray.inverse_direction[axis];
            // As in `entry_distance_wide`: `far.min(near)` is `near` unless `far < near`, and so on; then
            // a NaN end (0·∞) leaves the running interval end in place.
            let t_near = t_far_raw.min(t_near_raw);
            let t_far = t_near_raw.max(t_far_raw) * (1.0 + 2.0 * gamma(3));
            t0 = t_near.max(t0);
            t1 = t_far.min(t1);
        }
        (t0.cmple(t1), t0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn union_and_area() {
        let a = Bounds3::from_corners(Vec3::ZERO, Vec3::ONE);
        let b = Bounds3::from_corners(Vec3::splat(2.0), Vec3::splat(3.0));
        let u = a.union(b);
        assert_eq!(u.min, Vec3::ZERO);
        assert_eq!(u.max, Vec3::splat(3.0));
        assert_eq!(a.surface_area(), 6.0);
        assert_eq!(Bounds3::EMPTY.surface_area(), 0.0);
        assert!(Bounds3::EMPTY.is_empty());
    }

    #[test]
    fn slab_test_survives_axis_parallel_rays_on_a_face() {
        let b = Bounds3::from_corners(Vec3::ZERO, Vec3::ONE);
        // Origin exactly on the x = 0 face plane, travelling along +z: 0·∞ appears on the x axis.
        let origin = Vec3::new(0.0, 0.5, -1.0);
        let direction = Vec3::Z;
        assert!(b.hit_by(origin, direction.recip(), f32::INFINITY));
        // Outside the slab along y: must miss.
        let origin = Vec3::new(0.5, 1.5, -1.0);
        assert!(!b.hit_by(origin, direction.recip(), f32::INFINITY));
        // Behind the ray: must miss.
        let origin = Vec3::new(0.5, 0.5, 2.0);
        assert!(!b.hit_by(origin, direction.recip(), f32::INFINITY));
    }

    /// The per-axis slab test with an early exit, as pbrt-v4 writes it: the reference the SIMD test must
    /// agree with exactly, NaNs included.
    fn scalar_entry(b: &Bounds3, origin: Vec3, inverse_direction: Vec3, t_max: f32) -> Option<f32> {
        let (mut t0, mut t1) = (0.0f32, t_max);
        for axis in 0..3 {
            let near = (b.min[axis] - origin[axis]) * inverse_direction[axis];
            let far = (b.max[axis] - origin[axis]) * inverse_direction[axis];
            let (near, far) = if near > far { (far, near) } else { (near, far) };
            let far = far * (1.0 + 2.0 * gamma(3));
            t0 = if near > t0 { near } else { t0 };
            t1 = if far < t1 { far } else { t1 };
            if t0 > t1 {
                return None;
            }
        }
        Some(t0)
    }

    /// A point (or direction) for the slab-test comparisons, coordinate by coordinate: half the time from
    /// a small set (so origins often lie exactly on slab planes and directions are often axis-parallel,
    /// making 0·∞), else from [−2, 2).
    fn grid_point(rng: &mut crate::math::sampling::Pcg32) -> Vec3 {
        let mut coordinate = || {
            let choices = [-1.0f32, 0.0, 0.5, 1.0, 2.0];
            if rng.next_f32() < 0.5 {
                choices[(rng.next_f32() * choices.len() as f32) as usize % choices.len()]
            } else {
                4.0 * rng.next_f32() - 2.0
            }
        };
        let x = coordinate();
        let y = coordinate();
        Vec3::new(x, y, coordinate())
    }

    #[test]
    fn simd_slab_test_and_entry_distance_agree_with_the_scalar_ones_on_random_and_degenerate_rays()
    {
        use crate::math::sampling::Pcg32;
        let mut rng = Pcg32::new(7, 11);
        let mut hits = 0;
        for _ in 0..200_000 {
            let b = Bounds3::from_corners(grid_point(&mut rng), grid_point(&mut rng));
            let origin = grid_point(&mut rng);
            let direction = grid_point(&mut rng);
            let t_max = [f32::INFINITY, 0.5, 3.0, -1.0][(rng.next_f32() * 4.0) as usize % 4];
            let inverse = direction.recip();
            let expected = scalar_entry(&b, origin, inverse, t_max);
            let context =
                format!("box {b:?}, origin {origin}, direction {direction}, t_max {t_max}");
            assert_eq!(
                b.hit_by(origin, inverse, t_max),
                expected.is_some(),
                "{context}"
            );
            // The entry distance too, bit for bit (the traversal orders children by it).
            let entry = b.entry_distance_wide(origin.into(), inverse.into(), t_max);
            assert_eq!(
                entry.map(f32::to_bits),
                expected.map(f32::to_bits),
                "{context}"
            );
            hits += usize::from(expected.is_some());
        }
        // Both outcomes were exercised.
        assert!(hits > 10_000 && hits < 190_000, "{hits} hits");
    }

    #[test]
    fn four_wide_slab_test_agrees_with_the_scalar_one_on_random_and_degenerate_rays() {
        use crate::math::sampling::Pcg32;
        let mut rng = Pcg32::new(13, 17);
        let mut hits = 0;
        for _ in 0..200_000 {
            let boxes =
                [0; 4].map(|_| Bounds3::from_corners(grid_point(&mut rng), grid_point(&mut rng)));
            let origin = grid_point(&mut rng);
            let direction = grid_point(&mut rng);
            let t_max = [f32::INFINITY, 0.5, 3.0, -1.0][(rng.next_f32() * 4.0) as usize % 4];
            let inverse = direction.recip();
            let four = Bounds4::new(boxes);
            let (mask, entry) = four.entry_distances(&RayLanes::new(origin, inverse), t_max);
            for (lane, b) in boxes.iter().enumerate() {
                assert_eq!(four.lane(lane), *b);
                let expected = scalar_entry(b, origin, inverse, t_max);
                let wide = b.entry_distance_wide(origin.into(), inverse.into(), t_max);
                let got = (mask >> lane & 1 != 0).then_some(entry[lane]);
                let context =
                    format!("box {b:?}, origin {origin}, direction {direction}, t_max {t_max}");
                assert_eq!(
                    got.map(f32::to_bits),
                    expected.map(f32::to_bits),
                    "{context}"
                );
                assert_eq!(got.map(f32::to_bits), wide.map(f32::to_bits), "{context}");
                hits += usize::from(expected.is_some());
            }
        }
        assert!(hits > 40_000 && hits < 760_000, "{hits} hits");
    }

    #[test]
    fn the_empty_box_spans_every_slab() {
        // Why a 4-wide BVH node masks its unused lanes instead of relying on an inverted box.
        let (mask, _) = Bounds4::new([Bounds3::EMPTY; 4])
            .entry_distances(&RayLanes::new(Vec3::ZERO, Vec3::ONE), f32::INFINITY);
        assert_eq!(mask, 0b1111);
    }
}
