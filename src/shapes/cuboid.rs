//! Boxes, axis-aligned in object space, intersected in double precision.
//!
//! Each face maps onto `[0, 1]²` exactly as Mitsuba 3's `cube` mesh lays out its uvs (`src/shapes/cube.cpp`:
//! the per-face vertex uvs `(0,1), (1,1), (1,0), (0,0)` on the corners it lists), with the box rescaled to
//! `[−1, 1]³` (see `face_uv`). Sampling picks a face by world area and a point uniformly on it, exact
//! under any affine transform.

use glam::{DVec3, Vec2, Vec3};

use super::{AreaSample, Candidate, Lane16, SurfaceHit};
use crate::math::error_bounds::rounding_error;
use crate::math::{Bounds3, Ray, Transform};

/// The box `[min, max]` in object space, mapped to world space by `transform`.
#[derive(Clone, Debug, PartialEq)]
pub struct Cuboid {
    /// Lower corner, object space.
    pub min: DVec3,
    /// Upper corner, object space.
    pub max: DVec3,
    /// World-from-object map (boxed: it is large and rarely touched outside intersection).
    pub transform: Box<Transform>,
}

impl Cuboid {
    /// A box between two object-space corners (in any order) under `transform`.
    #[must_use]
    pub fn new(corner_a: DVec3, corner_b: DVec3, transform: &Transform) -> Self {
        Self {
            min: corner_a.min(corner_b),
            max: corner_a.max(corner_b),
            transform: Box::new(*transform),
        }
    }

    /// World-space bounds of the transformed box.
    #[must_use]
    pub fn bounds(&self) -> Bounds3 {
        let mut bounds = Bounds3::EMPTY;
        for corner in 0..8 {
            let p = DVec3::new(
                if corner & 1 != 0 {
                    self.max.x
                } else {
                    self.min.x
                },
                if corner & 2 != 0 {
                    self.max.y
                } else {
                    self.min.y
                },
                if corner & 4 != 0 {
                    self.max.z
                } else {
                    self.min.z
                },
            );
            bounds = bounds.with_point(self.transform.point_to_world(p).as_vec3());
        }
        bounds.padded()
    }

    /// Slab intersection; the payload records the face: `[axis, side]` with side 0 = min, 1 = max.
    #[inline]
    #[must_use]
    pub fn intersect(&self, ray: &Ray, t_max: f32) -> Option<Candidate> {
        let origin = self.transform.point_to_object(ray.origin.as_dvec3());
        let direction = self.transform.vector_to_object(ray.direction.as_dvec3());
        let mut t_enter = f64::NEG_INFINITY;
        let mut t_exit = f64::INFINITY;
        let (mut enter_face, mut exit_face) = ((0usize, 0usize), (0usize, 0usize));
        for axis in 0..3 {
            if direction[axis] == 0.0 {
                // Parallel to this slab: inside it or never.
                if origin[axis] < self.min[axis] || origin[axis] > self.max[axis] {
                    return None;
                }
                continue;
            }
            let inverse = 1.0 / direction[axis];
            let mut t_near = (self.min[axis] - origin[axis]) * inverse;
            let mut t_far = (self.max[axis] - origin[axis]) * inverse;
            let (mut near_side, mut far_side) = (0, 1);
            if t_near > t_far {
                std::mem::swap(&mut t_near, &mut t_far);
                std::mem::swap(&mut near_side, &mut far_side);
            }
            if t_near > t_enter {
                t_enter = t_near;
                enter_face = (axis, near_side);
            }
            if t_far < t_exit {
                t_exit = t_far;
                exit_face = (axis, far_side);
            }
        }
        if t_enter > t_exit {
            return None;
        }
        let (t, face) = if t_enter > 0.0 {
            (t_enter, enter_face)
        } else {
            (t_exit, exit_face)
        };
        let t_rounded = t as f32;
        if !(t > 0.0 && t < f64::from(t_max)) || t_rounded <= 0.0 {
            return None;
        }
        Some(Candidate {
            t: t_rounded,
            t_precise: t,
            payload: [face.0 as f32, face.1 as f32],
        })
    }

    /// Surface geometry; the hit coordinate on the face's axis is snapped onto the face.
    #[must_use]
    pub fn surface(&self, ray: &Ray, candidate: &Candidate) -> SurfaceHit {
        let origin = self.transform.point_to_object(ray.origin.as_dvec3());
        let direction = self.transform.vector_to_object(ray.direction.as_dvec3());
        let axis = candidate.payload[0] as usize;
        let max_side = candidate.payload[1] > 0.5;
        let mut local = (origin + candidate.t_precise * direction).clamp(self.min, self.max);
        local[axis] = if max_side {
            self.max[axis]
        } else {
            self.min[axis]
        };
        let mut object_normal = DVec3::ZERO;
        object_normal[axis] = if max_side { 1.0 } else { -1.0 };
        let (_, first_error) = super::world_point_and_error(&self.transform, local, local.abs());
        // Keep the point its spawned rays' reach inside the face's edges, so they start inside the box.
        let margin = super::edge_margin(&self.transform, first_error);
        for other in (0..3).filter(|&a| a != axis) {
            local[other] = super::clamp_inside(
                local[other],
                self.min[other],
                self.max[other],
                margin[other],
            );
        }
        let (point, point_error) =
            super::world_point_and_error(&self.transform, local, local.abs());
        let normal = self
            .transform
            .normal_to_world(object_normal)
            .as_vec3()
            .normalize_or(Vec3::Z);
        let extent = self.max - self.min;
        let (uv, dpdu_object) = face_uv(
            axis,
            max_side,
            2.0 * (local - self.min) / extent - 1.0,
            extent,
        );
        SurfaceHit {
            t: candidate.t,
            point,
            point_error: point_error.into(),
            geometric_normal: normal,
            shading_normal: normal.into(),
            uv,
            dpdu: self.transform.vector_to_world(dpdu_object).as_vec3(),
            _lane1: Lane16,
            _lane2: Lane16,
            _lane3: Lane16,
        }
    }

    /// World areas of the six faces, in the order `(axis, side)` = (0,0), (0,1), (1,0), (1,1), (2,0), (2,1).
    fn face_areas(&self) -> [f64; 6] {
        let m = self.transform.world_from_object.matrix3;
        let extent = self.max - self.min;
        let columns = [m.x_axis, m.y_axis, m.z_axis];
        let mut areas = [0.0; 6];
        for axis in 0..3 {
            let (b, c) = ((axis + 1) % 3, (axis + 2) % 3);
            let area = columns[b].cross(columns[c]).length() * extent[b] * extent[c];
            areas[2 * axis] = area;
            areas[2 * axis + 1] = area;
        }
        areas
    }

    /// World-space surface area.
    #[must_use]
    pub fn area(&self) -> f64 {
        self.face_areas().iter().sum()
    }

    /// A point uniform by area: the face chosen by area with `u.x`, reused for the point.
    #[must_use]
    pub fn sample_area(&self, u: Vec2) -> AreaSample {
        let areas = self.face_areas();
        let total: f64 = areas.iter().sum();
        let mut target = f64::from(u.x) * total;
        let mut face = 5;
        for (index, &area) in areas.iter().enumerate() {
            if target < area {
                face = index;
                break;
            }
            target -= area;
        }
        let reused = (target / areas[face]).clamp(0.0, 1.0);
        let (axis, max_side) = (face / 2, face % 2 == 1);
        let (b, c) = ((axis + 1) % 3, (axis + 2) % 3);
        let mut local = DVec3::ZERO;
        local[axis] = if max_side {
            self.max[axis]
        } else {
            self.min[axis]
        };
        local[b] = self.min[b] + reused * (self.max[b] - self.min[b]);
        local[c] = self.min[c] + f64::from(u.y) * (self.max[c] - self.min[c]);
        let mut object_normal = DVec3::ZERO;
        object_normal[axis] = if max_side { 1.0 } else { -1.0 };
        let extent = self.max - self.min;
        let point = self.transform.point_to_world(local).as_vec3();
        AreaSample {
            point,
            point_error: rounding_error(point),
            normal: self
                .transform
                .normal_to_world(object_normal)
                .as_vec3()
                .normalize_or(Vec3::Z),
            pdf: (1.0 / total) as f32,
            uv: face_uv(
                axis,
                max_side,
                2.0 * (local - self.min) / extent - 1.0,
                extent,
            )
            .0,
        }
    }
}

/// Mitsuba's `cube` uv of a point `s ∈ [−1, 1]³` on the face `(axis, max_side)`, and `∂p/∂u` in object units
/// for a box of `extent`. Per face (`u`, `v`): −y `((z+1)/2, (x+1)/2)`, +y `((1−x)/2, (1−z)/2)`, +x
/// `((y+1)/2, (1−z)/2)`, +z `((y+1)/2, (x+1)/2)`, −x `((y+1)/2, (z+1)/2)`, −z `((1−y)/2, (x+1)/2)`.
fn face_uv(axis: usize, max_side: bool, s: DVec3, extent: DVec3) -> (Vec2, DVec3) {
    let half = |a: f64| 0.5 * (a + 1.0);
    let flip = |a: f64| 0.5 * (1.0 - a);
    let (u, v, dpdu) = match (axis, max_side) {
        (1, false) => (half(s.z), half(s.x), DVec3::new(0.0, 0.0, extent.z)),
        (1, true) => (flip(s.x), flip(s.z), DVec3::new(-extent.x, 0.0, 0.0)),
        (0, true) => (half(s.y), flip(s.z), DVec3::new(0.0, extent.y, 0.0)),
        (2, true) => (half(s.y), half(s.x), DVec3::new(0.0, extent.y, 0.0)),
        (0, false) => (half(s.y), half(s.z), DVec3::new(0.0, extent.y, 0.0)),
        _ => (flip(s.y), half(s.x), DVec3::new(0.0, -extent.y, 0.0)),
    };
    (Vec2::new(u as f32, v as f32), dpdu)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hits_front_face_and_from_inside() {
        let cuboid = Cuboid::new(DVec3::splat(-1.0), DVec3::ONE, &Transform::IDENTITY);
        let ray = Ray::new(Vec3::new(0.2, 0.3, -5.0), Vec3::Z);
        let c = cuboid.intersect(&ray, f32::INFINITY).expect("hit");
        assert_eq!(c.t, 4.0);
        let hit = cuboid.surface(&ray, &c);
        assert_eq!(hit.geometric_normal, -Vec3::Z);
        assert_eq!(hit.point.z, -1.0);
        let inside = Ray::new(Vec3::ZERO, Vec3::X);
        let c = cuboid
            .intersect(&inside, f32::INFINITY)
            .expect("hit from inside");
        assert_eq!(cuboid.surface(&inside, &c).geometric_normal, Vec3::X);
        let miss = Ray::new(Vec3::new(2.0, 0.0, -5.0), Vec3::Z);
        assert!(cuboid.intersect(&miss, f32::INFINITY).is_none());
    }

    #[test]
    fn axis_parallel_ray_on_a_face_plane_is_not_nan() {
        let cuboid = Cuboid::new(DVec3::ZERO, DVec3::ONE, &Transform::IDENTITY);
        let ray = Ray::new(Vec3::new(0.0, 0.5, -1.0), Vec3::Z);
        let c = cuboid
            .intersect(&ray, f32::INFINITY)
            .expect("grazes the face");
        // Inside the x slab (on its boundary), it enters through the z = 0 face.
        assert_eq!(c.t, 1.0);
        let hit = cuboid.surface(&ray, &c);
        assert_eq!(hit.geometric_normal, -Vec3::Z);
        // On the z = 0 face at y = 0.5; the x = 0 edge is moved inside by the reach of the spawned rays'
        // origins (`edge_margin`), a few ulps.
        assert_eq!((hit.point.y, hit.point.z), (0.5, 0.0));
        assert!(hit.point.x > 0.0 && hit.point.x < 1e-6, "{}", hit.point.x);
    }

    #[test]
    fn face_uvs_follow_mitsubas_cube() {
        // Mitsuba's cube lists, per face, the corners carrying uv (0,1), (1,1), (1,0), (0,0).
        let cuboid = Cuboid::new(DVec3::splat(-1.0), DVec3::ONE, &Transform::IDENTITY);
        let faces: [(Vec3, [[f32; 3]; 4]); 6] = [
            (
                -Vec3::Y,
                [
                    [1., -1., -1.],
                    [1., -1., 1.],
                    [-1., -1., 1.],
                    [-1., -1., -1.],
                ],
            ),
            (
                Vec3::Y,
                [[1., 1., -1.], [-1., 1., -1.], [-1., 1., 1.], [1., 1., 1.]],
            ),
            (
                Vec3::X,
                [[1., -1., -1.], [1., 1., -1.], [1., 1., 1.], [1., -1., 1.]],
            ),
            (
                Vec3::Z,
                [[1., -1., 1.], [1., 1., 1.], [-1., 1., 1.], [-1., -1., 1.]],
            ),
            (
                -Vec3::X,
                [
                    [-1., -1., 1.],
                    [-1., 1., 1.],
                    [-1., 1., -1.],
                    [-1., -1., -1.],
                ],
            ),
            (
                -Vec3::Z,
                [
                    [1., 1., -1.],
                    [1., -1., -1.],
                    [-1., -1., -1.],
                    [-1., 1., -1.],
                ],
            ),
        ];
        let corner_uvs = [[0.0, 1.0], [1.0, 1.0], [1.0, 0.0], [0.0, 0.0]];
        for (normal, corners) in faces {
            for (corner, uv) in corners.iter().zip(corner_uvs) {
                // Aim just inside the corner along the face normal.
                let corner = Vec3::from_array(*corner);
                let inside = corner - 0.001 * (corner - normal * corner.dot(normal));
                let ray = Ray::new(inside + normal * 5.0, -normal);
                let c = cuboid.intersect(&ray, f32::INFINITY).expect("hit");
                let hit = cuboid.surface(&ray, &c);
                assert_eq!(hit.geometric_normal, normal);
                assert!(
                    (hit.uv - Vec2::from_array(uv)).abs().max_element() < 2e-3,
                    "face {normal}, corner {corner}: {}",
                    hit.uv
                );
                // ∂p/∂u lies in the face.
                assert!(hit.dpdu.dot(normal).abs() < 1e-6 && hit.dpdu.length() > 1.9);
            }
        }
    }

    #[test]
    fn area_sampling_picks_faces_by_area() {
        let transform = Transform::from_world_from_object(
            glam::DAffine3::from_rotation_z(0.4)
                * glam::DAffine3::from_scale(DVec3::new(1.0, 2.0, 3.0)),
        )
        .expect("invertible");
        let cuboid = Cuboid::new(DVec3::ZERO, DVec3::ONE, &transform);
        // Faces ⊥ x: 2·3 = 6, ⊥ y: 3, ⊥ z: 2 (each twice): total 22.
        assert!((cuboid.area() - 22.0).abs() < 1e-9);
        let mut rng = crate::math::sampling::Pcg32::new(2, 2);
        let mut per_axis = [0u32; 3];
        let n = 44_000;
        for _ in 0..n {
            let s = cuboid.sample_area(rng.next_2d());
            assert!((s.pdf - 1.0 / 22.0).abs() < 1e-7);
            let local = transform.point_to_object(s.point.as_dvec3());
            let mut on_face =
                (0..3).filter(|&a| local[a].abs() < 1e-5 || (local[a] - 1.0).abs() < 1e-5);
            let axis = on_face.next_back().expect("on a face");
            assert!(
                local.cmpge(DVec3::splat(-1e-5)).all()
                    && local.cmple(DVec3::splat(1.0 + 1e-5)).all()
            );
            per_axis[axis] += 1;
        }
        for (count, share) in per_axis.iter().zip([12.0 / 22.0, 6.0 / 22.0, 4.0 / 22.0]) {
            assert!(
                (f64::from(*count) / f64::from(n) - share).abs() < 0.01,
                "{per_axis:?}"
            );
        }
    }
}
