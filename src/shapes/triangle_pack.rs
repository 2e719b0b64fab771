//! Four triangles tested against one ray at once: [`Triangle::intersect`]'s watertight test in SIMD lanes.
//!
//! The test of Woop, Benthin and Wald (pbrt-v4 §6.5.3) permutes the axes and shears by the ray's direction
//! alone, the same for every triangle, so that one [`TriangleRay`] per query serves all of them, and four
//! triangles stored side by side ([`TrianglePack`], structure of arrays: lane `i` of every vector belongs to
//! triangle `i`) go through each step in one vector operation. Every lane performs exactly the scalar test's
//! `f32` operations in the same order (no fused multiply-adds, the edge functions in double precision), so
//! that its hits, distances and barycentrics equal [`Triangle::intersect`]'s bit for bit; unit tests check
//! this on random and adversarial rays.

use glam::{Vec3, Vec4};

use super::Candidate;
use super::triangle::{CYCLIC_AXES, Triangle, difference_of_products};
use crate::math::Ray;
use crate::math::error_bounds::gamma;

/// What the watertight test derives from the ray alone (pbrt-v4 §6.5.3): the permutation that makes the
/// dominant axis of the direction `z′`, the permuted origin and the shear coefficients, each repeated over
/// four lanes. Computed once per query instead of once per triangle.
#[derive(Clone, Copy, Debug)]
pub struct TriangleRay {
    /// World axes `(x′, y′, z′)` of the permuted frame.
    axes: [usize; 3],
    /// The origin's permuted coordinates `(x′, y′, z′)`, each splatted.
    origin: [Vec4; 3],
    /// `−d_x′/d_z′`, `−d_y′/d_z′` and `1/d_z′`, each splatted.
    shear: [Vec4; 3],
}

impl TriangleRay {
    /// Prepares `ray` for [`TrianglePack::intersect`], choosing the permutation and computing the shear
    /// exactly as [`Triangle::intersect`] does.
    #[inline]
    #[must_use]
    pub fn new(ray: &Ray) -> Self {
        let d_abs = ray.direction.abs();
        let x_dominant = (d_abs.x > d_abs.y) & (d_abs.x > d_abs.z);
        let y_dominant = !(d_abs.x > d_abs.y) & (d_abs.y > d_abs.z);
        let axes = CYCLIC_AXES[2 - 2 * usize::from(x_dominant) - usize::from(y_dominant)];
        let [kx, ky, kz] = axes;
        let d = Vec3::new(ray.direction[kx], ray.direction[ky], ray.direction[kz]);
        Self {
            axes,
            origin: axes.map(|axis| Vec4::splat(ray.origin[axis])),
            shear: [
                Vec4::splat(-d.x / d.z),
                Vec4::splat(-d.y / d.z),
                Vec4::splat(1.0 / d.z),
            ],
        }
    }
}

/// Up to four triangles in structure-of-arrays form for [`TrianglePack::intersect`]: lane `i` of
/// `vertices[k][axis]` is coordinate `axis` of vertex `k` of triangle `i`. Unused lanes hold zeros and are
/// masked out of every result.
#[derive(Clone, Copy, Debug)]
pub struct TrianglePack {
    /// Vertex `k`'s world coordinates, per axis.
    vertices: [[Vec4; 3]; 3],
    /// Bit `i` set when lane `i` holds a triangle; the first `n` bits for `n` triangles, 0 for no pack.
    occupied: u32,
}

impl Default for TrianglePack {
    /// The pack of no triangle (every lane unused).
    fn default() -> Self {
        Self {
            vertices: [[Vec4::ZERO; 3]; 3],
            occupied: 0,
        }
    }
}

impl TrianglePack {
    /// Packs up to four triangles, lane `i` holding the `i`-th (no allocation: the BVH packs every leaf).
    ///
    /// # Panics
    ///
    /// With more than four triangles.
    #[must_use]
    pub fn new<'a>(triangles: impl IntoIterator<Item = &'a Triangle>) -> Self {
        let mut pack = Self::default();
        for (lane, triangle) in triangles.into_iter().enumerate() {
            assert!(lane < 4, "a pack holds at most four triangles");
            pack.occupied |= 1 << lane;
            for (vertex, point) in triangle.vertices().iter().enumerate() {
                for axis in 0..3 {
                    pack.vertices[vertex][axis][lane] = point[axis];
                }
            }
        }
        pack
    }

    /// Whether the pack holds no triangle.
    #[inline]
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.occupied == 0
    }

    /// [`Triangle::intersect`] for every lane at once, with the same `t_max`: lane `i` is a hit of the
    /// result exactly when `Triangle::intersect` on triangle `i` returns a candidate, and
    /// [`PackHits::candidate`] is then that candidate, bit for bit.
    #[inline(always)]
    #[must_use]
    pub fn intersect(&self, ray: &TriangleRay, t_max: f32) -> PackHits {
        let [kx, ky, kz] = ray.axes;
        let [shear_x, shear_y, shear_z] = ray.shear;
        // Translate to the ray origin in the permuted frame, then shear so that the ray runs along +z
        // (pbrt-v4 §6.5.3), as `Triangle::intersect`: `x += s_x·z` as a product then a sum.
        let transformed = |vertex: &[Vec4; 3]| {
            let x = vertex[kx] - ray.origin[0];
            let y = vertex[ky] - ray.origin[1];
            let z = vertex[kz] - ray.origin[2];
            (x + shear_x * z, y + shear_y * z, z)
        };
        let (p0x, p0y, p0z) = transformed(&self.vertices[0]);
        let (p1x, p1y, p1z) = transformed(&self.vertices[1]);
        let (p2x, p2y, p2z) = transformed(&self.vertices[2]);
        // Edge functions with exact products, rounded once from double precision.
        let e0 = difference_of_products_lanes(p1x, p2y, p1y, p2x);
        let e1 = difference_of_products_lanes(p2x, p0y, p2y, p0x);
        let e2 = difference_of_products_lanes(p0x, p1y, p0y, p1x);
        let zero = Vec4::ZERO;
        let any_negative = e0.cmplt(zero) | e1.cmplt(zero) | e2.cmplt(zero);
        let any_positive = e0.cmpgt(zero) | e1.cmpgt(zero) | e2.cmpgt(zero);
        let determinant = e0 + e1 + e2;
        // Scaled hit distance, compared against t_max without dividing.
        let (p0z, p1z, p2z) = (p0z * shear_z, p1z * shear_z, p2z * shear_z);
        let t_scaled = e0 * p0z + e1 * p1z + e2 * p2z;
        let limit = Vec4::splat(t_max) * determinant;
        let negative = determinant.cmplt(zero);
        let positive = determinant.cmpgt(zero);
        let rejected = (any_negative & any_positive)
            | determinant.cmpeq(zero)
            | (negative & (t_scaled.cmpge(zero) | t_scaled.cmplt(limit)))
            | (positive & (t_scaled.cmple(zero) | t_scaled.cmpgt(limit)));
        // Most packs a ray reaches are missed by these tests already: skip the division and error bound.
        let candidates = (!rejected).bitmask() & self.occupied;
        if candidates == 0 {
            return PackHits::NONE;
        }
        let inverse_determinant = Vec4::ONE / determinant;
        let b1 = e1 * inverse_determinant;
        let b2 = e2 * inverse_determinant;
        let t = t_scaled * inverse_determinant;
        // The conservative bound on the error of t (pbrt-v4 §6.8.5), term for term as the scalar test. Its
        // `max_element` is `if a > b { a } else { b }` folded left, which is SSE's `maxps(a, b)` and
        // glam's `Vec4::max(a, b)`, NaNs included.
        let max_of = |a: Vec4, b: Vec4, c: Vec4| a.abs().max(b.abs()).max(c.abs());
        let max_z = max_of(p0z, p1z, p2z);
        let delta_z = gamma(3) * max_z;
        let max_x = max_of(p0x, p1x, p2x);
        let max_y = max_of(p0y, p1y, p2y);
        let delta_x = gamma(5) * (max_x + max_z);
        let delta_y = gamma(5) * (max_y + max_z);
        let delta_e = 2.0 * (gamma(2) * max_x * max_y + delta_y * max_x + delta_x * max_y);
        let max_e = max_of(e0, e1, e2);
        let delta_t = 3.0
            * (gamma(3) * max_e * max_z + delta_e * max_z + delta_z * max_e)
            * inverse_determinant.abs();
        let finite = t.abs().cmplt(Vec4::INFINITY);
        let accepted = !(rejected | t.cmple(delta_t)) & finite;
        PackHits {
            mask: accepted.bitmask() & candidates,
            t,
            b1,
            b2,
            t_scaled,
            determinant,
        }
    }
}

/// The result of [`TrianglePack::intersect`]: which lanes hit, and each hit's candidate.
#[derive(Clone, Copy, Debug)]
pub struct PackHits {
    /// Bit `i` set when lane `i` holds a hit.
    pub mask: u32,
    t: Vec4,
    b1: Vec4,
    b2: Vec4,
    t_scaled: Vec4,
    determinant: Vec4,
}

impl PackHits {
    /// No hit in any lane.
    const NONE: Self = Self {
        mask: 0,
        t: Vec4::ZERO,
        b1: Vec4::ZERO,
        b2: Vec4::ZERO,
        t_scaled: Vec4::ZERO,
        determinant: Vec4::ZERO,
    };

    /// Lane `lane`'s hit as [`Triangle::intersect`] returns it (meaningful for the lanes of `mask`).
    #[inline]
    #[must_use]
    pub fn candidate(&self, lane: usize) -> Candidate {
        // Through arrays: `Vec4`'s indexing is a `match`, compiled to a jump table.
        let t = self.t.to_array()[lane];
        Candidate {
            t,
            t_precise: f64::from(t),
            payload: [self.b1.to_array()[lane], self.b2.to_array()[lane]],
        }
    }

    /// Whether lane `lane`'s hit (one of `mask`, found with some `t_max ≥ t_limit`) is also what
    /// `Triangle::intersect` returns with `t_max = t_limit`: the scalar test's only use of `t_max`, its
    /// comparisons of the scaled distance against `t_max·det`, redone with `t_limit` (the rest of the test
    /// does not depend on `t_max`, and those comparisons only reject more as `t_max` shrinks).
    #[inline]
    #[must_use]
    pub fn within(&self, lane: usize, t_limit: f32) -> bool {
        let t_scaled = self.t_scaled.to_array()[lane];
        let determinant = self.determinant.to_array()[lane];
        let limit = t_limit * determinant;
        !(determinant < 0.0 && (t_scaled >= 0.0 || t_scaled < limit))
            && !(determinant > 0.0 && (t_scaled <= 0.0 || t_scaled > limit))
    }
}

/// [`difference_of_products`] per lane: `a·b − c·d` with exact double-precision products, rounded to `f32`.
#[inline]
fn difference_of_products_lanes(a: Vec4, b: Vec4, c: Vec4, d: Vec4) -> Vec4 {
    let (a, b, c, d) = (a.to_array(), b.to_array(), c.to_array(), d.to_array());
    Vec4::from_array(std::array::from_fn(|lane| {
        difference_of_products(a[lane], b[lane], c[lane], d[lane])
    }))
}

/// Lanes set in a mask, lowest first.
#[inline]
pub fn lanes(mut mask: u32) -> impl Iterator<Item = usize> {
    std::iter::from_fn(move || {
        (mask != 0).then(|| {
            let lane = mask.trailing_zeros() as usize;
            mask &= mask - 1;
            lane
        })
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::sampling::Pcg32;

    /// A coordinate half the time from a small set (so that vertices share planes, edges and points with
    /// each other and with ray origins, and directions are often axis-parallel), else from [−2, 2).
    fn coordinate(rng: &mut Pcg32) -> f32 {
        let choices = [-1.0f32, 0.0, 0.5, 1.0, 2.0];
        if rng.next_f32() < 0.5 {
            choices[(rng.next_f32() * choices.len() as f32) as usize % choices.len()]
        } else {
            4.0 * rng.next_f32() - 2.0
        }
    }

    fn point(rng: &mut Pcg32) -> Vec3 {
        let x = coordinate(rng);
        let y = coordinate(rng);
        Vec3::new(x, y, coordinate(rng))
    }

    /// A triangle: random, sharing an edge with `previous`, degenerate (a repeated vertex or collinear), or
    /// with an infinite coordinate.
    fn triangle(rng: &mut Pcg32, previous: Option<&Triangle>) -> Triangle {
        let kind = (rng.next_f32() * 10.0) as u32;
        let vertices = match (kind, previous) {
            (0..=2, Some(previous)) => {
                let [a, b, _] = previous.vertices();
                [b, a, point(rng)]
            }
            (3, _) => {
                let a = point(rng);
                [a, a, point(rng)]
            }
            (4, _) => {
                let (a, b) = (point(rng), point(rng));
                [a, b, 0.5 * (a + b)]
            }
            (5, _) if rng.next_f32() < 0.2 => {
                [point(rng), Vec3::new(f32::INFINITY, 0.0, 1.0), point(rng)]
            }
            _ => [point(rng), point(rng), point(rng)],
        };
        Triangle::new(vertices, None, None)
    }

    /// A ray: from a grid point toward a vertex, an edge point or a random point of `aim`, or along a
    /// random (often axis-parallel, sometimes zero or NaN) direction.
    fn ray(rng: &mut Pcg32, aim: &Triangle) -> Ray {
        let origin = point(rng);
        let [a, b, c] = aim.vertices();
        let target = match (rng.next_f32() * 5.0) as u32 {
            0 => a,
            1 => 0.5 * (b + c),
            2 => {
                let (u, v) = (rng.next_f32(), rng.next_f32());
                let (u, v) = if u + v > 1.0 {
                    (1.0 - u, 1.0 - v)
                } else {
                    (u, v)
                };
                a + u * (b - a) + v * (c - a)
            }
            _ => origin + point(rng),
        };
        let direction = match (rng.next_f32() * 50.0) as u32 {
            0 => Vec3::NAN,
            1 => Vec3::ZERO,
            2 => Vec3::new(0.0, f32::NAN, 1.0),
            _ => target - origin,
        };
        let direction = if rng.next_f32() < 0.5 {
            direction.normalize_or(direction)
        } else {
            direction
        };
        let origin = if rng.next_f32() < 0.01 {
            Vec3::new(f32::NAN, 0.0, 0.0)
        } else {
            origin
        };
        Ray::new(origin, direction)
    }

    #[test]
    fn four_lanes_equal_the_scalar_test_bit_for_bit() {
        let mut rng = Pcg32::new(21, 5);
        let mut hits = 0;
        let mut misses = 0;
        for _ in 0..40_000 {
            let count = 1 + (rng.next_f32() * 4.0) as usize % 4;
            let mut triangles: Vec<Triangle> = Vec::new();
            for _ in 0..count {
                let next = triangle(&mut rng, triangles.last());
                triangles.push(next);
            }
            let pack = TrianglePack::new(triangles.iter());
            let aim = &triangles[(rng.next_f32() * count as f32) as usize % count];
            for _ in 0..4 {
                let ray = ray(&mut rng, aim);
                let t_max = [f32::INFINITY, 0.5, 2.0, 0.0, -1.0, f32::NAN]
                    [(rng.next_f32() * 6.0) as usize % 6];
                let hits_of_pack = pack.intersect(&TriangleRay::new(&ray), t_max);
                assert_eq!(hits_of_pack.mask >> count, 0, "an unused lane hit");
                for (lane, triangle) in triangles.iter().enumerate() {
                    let context = format!("{triangle:?}, lane {lane}, {ray:?}, t_max {t_max}");
                    let expected = triangle.intersect(&ray, t_max);
                    let got =
                        (hits_of_pack.mask >> lane & 1 != 0).then(|| hits_of_pack.candidate(lane));
                    let bits = |c: Candidate| {
                        (
                            c.t.to_bits(),
                            c.t_precise.to_bits(),
                            c.payload.map(f32::to_bits),
                        )
                    };
                    assert_eq!(got.map(bits), expected.map(bits), "{context}");
                    let Some(candidate) = expected else {
                        misses += 1;
                        continue;
                    };
                    hits += 1;
                    // A smaller limit: `within` is what the scalar test with that limit decides.
                    for limit in [candidate.t, 0.5 * candidate.t, candidate.t * (1.0 + 1e-7)] {
                        assert_eq!(
                            hits_of_pack.within(lane, limit),
                            triangle.intersect(&ray, limit).is_some(),
                            "{context}, limit {limit}"
                        );
                    }
                }
            }
        }
        // Both outcomes were exercised.
        assert!(
            hits > 10_000 && misses > 10_000,
            "{hits} hits, {misses} misses"
        );
    }

    #[test]
    fn rays_through_a_shared_edge_hit_a_lane_as_the_scalar_test() {
        // Two triangles sharing the diagonal of a unit square, as triangle.rs's watertightness test.
        let a = Triangle::new(
            [
                Vec3::ZERO,
                Vec3::new(1.0, 0.0, 0.0),
                Vec3::new(1.0, 1.0, 0.0),
            ],
            None,
            None,
        );
        let b = Triangle::new(
            [
                Vec3::ZERO,
                Vec3::new(1.0, 1.0, 0.0),
                Vec3::new(0.0, 1.0, 0.0),
            ],
            None,
            None,
        );
        let pack = TrianglePack::new([&a, &b]);
        for k in 1..64 {
            let s = k as f32 / 64.0;
            let origin = Vec3::new(0.3, -0.2, -1.5);
            let ray = Ray::new(origin, (Vec3::new(s, s, 0.0) - origin).normalize());
            let mask = pack.intersect(&TriangleRay::new(&ray), f32::INFINITY).mask;
            let expected = u32::from(a.intersect(&ray, f32::INFINITY).is_some())
                | u32::from(b.intersect(&ray, f32::INFINITY).is_some()) << 1;
            assert_eq!(mask, expected);
            assert_ne!(mask, 0, "ray at the shared edge point {s} passed through");
        }
    }

    #[test]
    fn lanes_lists_set_bits_lowest_first() {
        assert_eq!(lanes(0b1011).collect::<Vec<_>>(), [0, 1, 3]);
        assert_eq!(lanes(0).count(), 0);
    }
}
