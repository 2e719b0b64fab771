//! Boxes, axis-aligned in object space, intersected in double precision.

use glam::{DVec3, Vec3};

use super::{Candidate, SurfaceHit};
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
        SurfaceHit {
            t: candidate.t,
            point,
            point_error,
            geometric_normal: normal,
            shading_normal: normal,
        }
    }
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
}
