//! Lanes over rays: the triangles of a small scene tested against [`LANES`] rays at once, every triangle
//! against every ray, one vector operation for all the lanes at each step (the closest-hit and any-hit
//! queries of the path tracer's lane executor, [`crate::integrators::wavefront`]).
//!
//! For a scene of a few dozen triangles a BVH saves little: its 4-wide nodes still leave each ray a few
//! node tests and a leaf or two, done one ray at a time (843 instructions a closest-hit query on the
//! Cornell box, docs/performance.md). Here each step of the test (the edge functions, the division, the
//! choice of the nearer hit) runs on all the lanes together, each lane keeping its own limit, so the
//! compiler turns the loops over lanes into SIMD code (16 lanes of AVX-512, two AVX2 halves, four SSE
//! quarters).
//!
//! The test is watertight along shared edges (not quite at shared vertices: see the octahedron test,
//! where 1.6 % of rays aimed exactly at a vertex pass through): the edge functions are the signed volumes
//! `d · ((a − o) × (b − o))` of the ray against each edge `ab` (Plücker coordinates, as Embree's watertight
//! test), evaluated in `f32` from the vertices translated to the ray origin. Two triangles sharing an edge
//! evaluate it from the same two translated vertices in opposite order, which gives exactly negated
//! products, differences and sums, so a ray through the edge is inside one of them (or both, at zero).
//! The hit distance is `n·(p₀ − o) / n·d` against the face's unnormalised normal. There is no error bound
//! on the distance: the ray's own triangle is skipped instead (the caller names it; a ray leaving a flat
//! triangle cannot meet it again, [`crate::shapes::Shape::cannot_meet_again`]), and the spawned origins
//! are offset past the hit point's error bound as for every other query.

// Loops over lane indices read and write several arrays at the same index: the form the compiler
// vectorises, and the clearest for structure-of-arrays code.
#![allow(clippy::needless_range_loop)]

use crate::math::Ray;
use crate::shapes::{Candidate, Shape};

/// Rays searched together.
pub const LANES: usize = 16;

/// The most triangles a scene may have for the lane search to pay: every ray tests every triangle.
pub const MAX_TRIANGLES: usize = 64;

/// A lane's index meaning "no primitive".
pub const NO_PRIMITIVE: u32 = u32::MAX;

/// The triangles of a scene laid out for the lane search.
#[derive(Clone, Debug)]
pub struct TriangleLanes {
    /// Per triangle: its vertices and the unnormalised normal `(p₁ − p₀) × (p₂ − p₀)` in `f32`.
    triangles: Vec<LaneTriangle>,
    /// The triangles shadow rays test (the shadow casters), as indices into `triangles`.
    casters: Vec<u32>,
}

#[derive(Clone, Copy, Debug)]
struct LaneTriangle {
    vertices: [[f32; 3]; 3],
    normal: [f32; 3],
}

/// Up to [`LANES`] rays, component by component; a lane with `t_max` 0 (or NaN) finds nothing.
#[derive(Clone, Debug)]
pub struct RayLanes {
    origin: [[f32; LANES]; 3],
    direction: [[f32; LANES]; 3],
    t_max: [f32; LANES],
    /// The primitive each ray leaves and cannot meet again, [`NO_PRIMITIVE`] where it may meet any.
    skip: [u32; LANES],
}

impl Default for RayLanes {
    fn default() -> Self {
        Self {
            origin: [[0.0; LANES]; 3],
            direction: [[0.0; LANES]; 3],
            t_max: [0.0; LANES],
            skip: [NO_PRIMITIVE; LANES],
        }
    }
}

impl RayLanes {
    /// Sets lane `lane` to `ray` searched up to `t_max`, skipping primitive `skip`.
    #[inline]
    pub fn set(&mut self, lane: usize, ray: &Ray, t_max: f32, skip: u32) {
        for axis in 0..3 {
            self.origin[axis][lane] = ray.origin[axis];
            self.direction[axis][lane] = ray.direction[axis];
        }
        self.t_max[lane] = t_max;
        self.skip[lane] = skip;
    }

    /// Empties lane `lane`: it finds nothing.
    #[inline]
    pub fn clear(&mut self, lane: usize) {
        self.t_max[lane] = 0.0;
    }

    /// Whether lane `lane` holds a ray that can find something (a positive `t_max`).
    #[inline]
    #[must_use]
    pub fn is_set(&self, lane: usize) -> bool {
        self.t_max[lane] > 0.0
    }
}

/// The closest hit of each lane: the primitive ([`NO_PRIMITIVE`] where none), its distance and
/// barycentrics `(b₁, b₂)`.
#[derive(Clone, Debug)]
pub struct LaneHits {
    primitive: [u32; LANES],
    t: [f32; LANES],
    b1: [f32; LANES],
    b2: [f32; LANES],
}

impl LaneHits {
    /// Lane `lane`'s hit as the aggregate's queries report one: the primitive and its candidate.
    #[inline]
    #[must_use]
    pub fn get(&self, lane: usize) -> Option<(u32, Candidate)> {
        let primitive = self.primitive[lane];
        (primitive != NO_PRIMITIVE).then(|| {
            let t = self.t[lane];
            (
                primitive,
                Candidate {
                    t,
                    t_precise: f64::from(t),
                    payload: [self.b1[lane], self.b2[lane]],
                },
            )
        })
    }
}

/// The lane test of one triangle against every lane: `(inside and in front, t, u, v, w)` per lane, the
/// edge functions `u`, `v`, `w` opposite vertices 0, 1 and 2.
#[inline(always)]
#[allow(clippy::type_complexity)]
fn test_triangle(
    triangle: &LaneTriangle,
    rays: &RayLanes,
    lane: usize,
) -> (bool, f32, f32, f32, f32) {
    let [p0, p1, p2] = triangle.vertices;
    let (ox, oy, oz) = (
        rays.origin[0][lane],
        rays.origin[1][lane],
        rays.origin[2][lane],
    );
    let (dx, dy, dz) = (
        rays.direction[0][lane],
        rays.direction[1][lane],
        rays.direction[2][lane],
    );
    let a = [p0[0] - ox, p0[1] - oy, p0[2] - oz];
    let b = [p1[0] - ox, p1[1] - oy, p1[2] - oz];
    let c = [p2[0] - ox, p2[1] - oy, p2[2] - oz];
    // d · (p × q), p and q translated vertices: antisymmetric in p and q, exactly.
    let edge = |p: [f32; 3], q: [f32; 3]| {
        let x = p[1] * q[2] - p[2] * q[1];
        let y = p[2] * q[0] - p[0] * q[2];
        let z = p[0] * q[1] - p[1] * q[0];
        dx * x + dy * y + dz * z
    };
    let u = edge(b, c);
    let v = edge(c, a);
    let w = edge(a, b);
    // Non-short-circuiting operators: the compiler keeps every lane's comparison as a mask.
    let inside = ((u >= 0.0) & (v >= 0.0) & (w >= 0.0)) | ((u <= 0.0) & (v <= 0.0) & (w <= 0.0));
    let n = triangle.normal;
    let denominator = n[0] * dx + n[1] * dy + n[2] * dz;
    let numerator = n[0] * a[0] + n[1] * a[1] + n[2] * a[2];
    let t = numerator / denominator;
    let hit = inside & (u + v + w != 0.0) & (t > 0.0) & (t < rays.t_max[lane]);
    (hit, t, u, v, w)
}

impl TriangleLanes {
    /// The lane layout of `shapes` when every one is a triangle and there are at most [`MAX_TRIANGLES`];
    /// `casts_shadows` says which of them shadow rays test.
    #[must_use]
    pub fn new(shapes: &[Shape], casts_shadows: &[bool]) -> Option<Self> {
        if shapes.is_empty() || shapes.len() > MAX_TRIANGLES {
            return None;
        }
        let triangles = shapes
            .iter()
            .map(|shape| match shape {
                Shape::Triangle(triangle) => {
                    let [p0, p1, p2] = triangle.vertices();
                    let normal = (p1 - p0).cross(p2 - p0);
                    Some(LaneTriangle {
                        vertices: [p0.to_array(), p1.to_array(), p2.to_array()],
                        normal: normal.to_array(),
                    })
                }
                _ => None,
            })
            .collect::<Option<Vec<_>>>()?;
        let casters = (0..shapes.len() as u32)
            .filter(|&index| casts_shadows.get(index as usize).copied().unwrap_or(true))
            .collect();
        Some(Self { triangles, casters })
    }

    /// The nearest hit of every lane within its `t_max`.
    #[must_use]
    pub fn closest(&self, rays: &RayLanes) -> LaneHits {
        let mut hits = LaneHits {
            primitive: [NO_PRIMITIVE; LANES],
            t: rays.t_max,
            b1: [0.0; LANES],
            b2: [0.0; LANES],
        };
        let mut limit = rays.t_max;
        let mut best = [[0.0f32; LANES]; 3];
        for (index, triangle) in self.triangles.iter().enumerate() {
            let index = index as u32;
            for lane in 0..LANES {
                let (hit, t, u, v, w) = test_triangle(triangle, rays, lane);
                let hit = hit & (t < limit[lane]) & (rays.skip[lane] != index);
                limit[lane] = if hit { t } else { limit[lane] };
                hits.primitive[lane] = if hit { index } else { hits.primitive[lane] };
                best[0][lane] = if hit { u } else { best[0][lane] };
                best[1][lane] = if hit { v } else { best[1][lane] };
                best[2][lane] = if hit { w } else { best[2][lane] };
            }
        }
        for lane in 0..LANES {
            let sum = best[0][lane] + best[1][lane] + best[2][lane];
            let inverse = 1.0 / sum;
            hits.t[lane] = limit[lane];
            hits.b1[lane] = (best[1][lane] * inverse).clamp(0.0, 1.0);
            hits.b2[lane] = (best[2][lane] * inverse).clamp(0.0, 1.0);
        }
        hits
    }

    /// Whether each lane meets a shadow caster before its `t_max`.
    #[must_use]
    pub fn occluded(&self, rays: &RayLanes) -> [bool; LANES] {
        let mut blocked = [false; LANES];
        for (k, &index) in self.casters.iter().enumerate() {
            let triangle = &self.triangles[index as usize];
            for lane in 0..LANES {
                let (hit, ..) = test_triangle(triangle, rays, lane);
                blocked[lane] |= hit & (rays.skip[lane] != index);
            }
            // Every lane blocked: nothing further can change the answer.
            if k % 8 == 7 && blocked.iter().all(|&b| b) {
                break;
            }
        }
        blocked
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::sampling::Pcg32;
    use crate::shapes::Triangle;
    use glam::Vec3;

    fn unit(rng: &mut Pcg32) -> Vec3 {
        loop {
            let v = Vec3::new(
                rng.next_f32() * 2.0 - 1.0,
                rng.next_f32() * 2.0 - 1.0,
                rng.next_f32() * 2.0 - 1.0,
            );
            if v.length_squared() > 1e-3 && v.length_squared() <= 1.0 {
                return v.normalize();
            }
        }
    }

    /// A closed octahedron (eight triangles sharing edges and vertices) and a loose triangle.
    fn shapes() -> Vec<Shape> {
        let axes = [Vec3::X, Vec3::Y, Vec3::Z];
        let mut shapes = Vec::new();
        for sx in [-1.0f32, 1.0] {
            for sy in [-1.0f32, 1.0] {
                for sz in [-1.0f32, 1.0] {
                    let (a, b, c) = (axes[0] * sx, axes[1] * sy, axes[2] * sz);
                    // Counter-clockwise seen from outside.
                    let vertices = if sx * sy * sz > 0.0 {
                        [a, b, c]
                    } else {
                        [a, c, b]
                    };
                    shapes.push(Shape::Triangle(Triangle::new(vertices, None, None)));
                }
            }
        }
        shapes.push(Shape::Triangle(Triangle::new(
            [
                Vec3::new(2.0, -1.0, 0.5),
                Vec3::new(3.0, 1.0, 0.2),
                Vec3::new(2.5, 0.0, -1.5),
            ],
            None,
            None,
        )));
        shapes
    }

    #[test]
    fn the_lane_search_agrees_with_each_triangles_own_test() {
        let shapes = shapes();
        let lanes = TriangleLanes::new(&shapes, &vec![true; shapes.len()]).expect("triangles");
        let mut rng = Pcg32::new(5, 2);
        let (mut hits, mut compared) = (0, 0);
        for _ in 0..4000 {
            let mut rays = RayLanes::default();
            let mut list = Vec::new();
            for lane in 0..LANES {
                let origin = unit(&mut rng) * (0.3 + 4.0 * rng.next_f32());
                let ray = Ray::new(origin, unit(&mut rng));
                let t_max = if lane % 5 == 0 { 1.5 } else { f32::INFINITY };
                rays.set(lane, &ray, t_max, NO_PRIMITIVE);
                list.push((ray, t_max));
            }
            let found = lanes.closest(&rays);
            let blocked = lanes.occluded(&rays);
            for (lane, (ray, t_max)) in list.iter().enumerate() {
                let expected = shapes
                    .iter()
                    .enumerate()
                    .filter_map(|(i, s)| s.intersect(ray, *t_max).map(|c| (i as u32, c.t)))
                    .min_by(|a, b| a.1.total_cmp(&b.1));
                let got = found.get(lane);
                assert_eq!(blocked[lane], got.is_some(), "lane {lane}: {ray:?}");
                match (expected, got) {
                    (Some((i, t)), Some((j, candidate))) => {
                        hits += 1;
                        assert!(
                            (t - candidate.t).abs() <= 1e-5 * t.max(1.0),
                            "lane {lane}: t {t} against {}",
                            candidate.t
                        );
                        // The same triangle, or one at the same distance (a shared edge).
                        if i != j {
                            assert!((t - candidate.t).abs() <= 1e-5 * t.max(1.0));
                        }
                        // The barycentrics give the hit point.
                        let Shape::Triangle(triangle) = &shapes[j as usize] else {
                            unreachable!()
                        };
                        let surface = triangle.surface_geometry(ray, &candidate);
                        let along = ray.origin + ray.direction * candidate.t;
                        assert!(
                            (surface.point - along).length() <= 1e-4 * (1.0 + candidate.t),
                            "lane {lane}: {:?} against {along:?}",
                            surface.point
                        );
                    }
                    (None, None) => {}
                    (expected, got) => {
                        // Only where the two tests round differently at an edge of an open triangle.
                        compared += 1;
                        assert!(
                            compared < 4,
                            "lane {lane}: {expected:?} against {got:?} for {ray:?}"
                        );
                    }
                }
            }
        }
        assert!(hits > 5_000, "{hits} hits");
    }

    #[test]
    fn no_ray_slips_through_the_closed_octahedrons_edges() {
        // Rays from inside toward its edges and vertices.
        let shapes = shapes();
        let lanes = TriangleLanes::new(&shapes[..8], &[true; 8]).expect("triangles");
        let mut rng = Pcg32::new(8, 1);
        let corners = [Vec3::X, -Vec3::X, Vec3::Y, -Vec3::Y, Vec3::Z, -Vec3::Z];
        let (mut edge_escapes, mut vertex_escapes, mut vertex_rays) = (0, 0, 0);
        for _ in 0..2000 {
            let mut rays = RayLanes::default();
            let mut at_vertex = [false; LANES];
            for lane in 0..LANES {
                let origin = unit(&mut rng) * 0.3 * rng.next_f32();
                let a = corners[(rng.next_f32() * 6.0) as usize % 6];
                let b = corners[(rng.next_f32() * 6.0) as usize % 6];
                // A point on an edge (or at a vertex when a and b coincide or are opposite).
                let target = if a.dot(b) == 0.0 {
                    a.lerp(b, rng.next_f32())
                } else {
                    at_vertex[lane] = true;
                    a
                };
                let direction = (target - origin).normalize();
                rays.set(
                    lane,
                    &Ray::new(origin, direction),
                    f32::INFINITY,
                    NO_PRIMITIVE,
                );
            }
            let found = lanes.closest(&rays);
            for lane in 0..LANES {
                vertex_rays += usize::from(at_vertex[lane]);
                if found.get(lane).is_none() {
                    if at_vertex[lane] {
                        vertex_escapes += 1;
                    } else {
                        edge_escapes += 1;
                    }
                }
            }
        }
        // Along edges the test is watertight. At a vertex the spokes' edge functions are all rounding
        // error, and a ray aimed exactly at it can find them all of one sign (measured: 169 of 10 766):
        // a ray must pass within a rounding error of a vertex for that, ~10⁻¹³ of random rays.
        assert_eq!(edge_escapes, 0, "rays slipped through edges");
        assert!(
            vertex_escapes * 30 < vertex_rays,
            "{vertex_escapes} of {vertex_rays} rays aimed at vertices escaped"
        );
    }

    #[test]
    fn a_skipped_triangle_is_never_found() {
        let shapes = shapes();
        let lanes = TriangleLanes::new(&shapes, &vec![true; shapes.len()]).expect("triangles");
        let mut rays = RayLanes::default();
        // From outside toward the face of octant (+, +, +).
        let ray = Ray::new(Vec3::splat(2.0), -Vec3::ONE.normalize());
        for lane in 0..LANES {
            rays.set(lane, &ray, f32::INFINITY, NO_PRIMITIVE);
        }
        let first = lanes.closest(&rays).get(0).expect("hit").0;
        rays.set(3, &ray, f32::INFINITY, first);
        let found = lanes.closest(&rays);
        assert_eq!(found.get(0).map(|h| h.0), Some(first));
        assert_ne!(found.get(3).map(|h| h.0), Some(first));
        assert!(found.get(3).is_some(), "the far side is still hit");
    }
}
