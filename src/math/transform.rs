//! Affine transforms between object and world space, kept in double precision with their inverse.

use glam::{DAffine3, DMat3, DVec3, Vec3};

/// An invertible affine map `world_from_object` together with its inverse.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transform {
    /// Maps object-space points to world space.
    pub world_from_object: DAffine3,
    /// Maps world-space points to object space.
    pub object_from_world: DAffine3,
}

impl Default for Transform {
    fn default() -> Self {
        Self::IDENTITY
    }
}

impl Transform {
    /// The identity map.
    pub const IDENTITY: Self = Self {
        world_from_object: DAffine3::IDENTITY,
        object_from_world: DAffine3::IDENTITY,
    };

    /// A transform from its forward map; `None` when the map is singular or not finite.
    #[must_use]
    pub fn from_world_from_object(world_from_object: DAffine3) -> Option<Self> {
        let determinant = world_from_object.matrix3.determinant();
        if !determinant.is_finite() || determinant.abs() < 1e-300 || !world_from_object.is_finite()
        {
            return None;
        }
        Some(Self {
            world_from_object,
            object_from_world: world_from_object.inverse(),
        })
    }

    /// Translation by `offset`.
    #[must_use]
    pub fn translation(offset: DVec3) -> Self {
        Self {
            world_from_object: DAffine3::from_translation(offset),
            object_from_world: DAffine3::from_translation(-offset),
        }
    }

    /// `self` applied after `first`: the map `x ↦ self(first(x))`.
    #[must_use]
    pub fn after(&self, first: &Self) -> Self {
        Self {
            world_from_object: self.world_from_object * first.world_from_object,
            object_from_world: first.object_from_world * self.object_from_world,
        }
    }

    /// The inverse map.
    #[must_use]
    pub fn inverse(&self) -> Self {
        Self {
            world_from_object: self.object_from_world,
            object_from_world: self.world_from_object,
        }
    }

    /// Whether this is the identity map exactly.
    #[must_use]
    pub fn is_identity(&self) -> bool {
        self.world_from_object == DAffine3::IDENTITY
    }

    /// If the linear part is a rotation times a uniform scale, that scale factor.
    #[must_use]
    pub fn uniform_scale(&self) -> Option<f64> {
        let m: DMat3 = self.world_from_object.matrix3;
        let lengths = [m.x_axis.length(), m.y_axis.length(), m.z_axis.length()];
        let scale = lengths[0];
        let same_length = lengths.iter().all(|l| (l - scale).abs() <= 1e-12 * scale);
        let orthogonal = m.x_axis.dot(m.y_axis).abs() <= 1e-12 * scale * scale
            && m.y_axis.dot(m.z_axis).abs() <= 1e-12 * scale * scale
            && m.z_axis.dot(m.x_axis).abs() <= 1e-12 * scale * scale;
        (same_length && orthogonal).then_some(scale)
    }

    /// Object-space point to world space.
    #[inline]
    #[must_use]
    pub fn point_to_world(&self, point: DVec3) -> DVec3 {
        self.world_from_object.transform_point3(point)
    }

    /// World-space point to object space.
    #[inline]
    #[must_use]
    pub fn point_to_object(&self, point: DVec3) -> DVec3 {
        self.object_from_world.transform_point3(point)
    }

    /// World-space direction to object space (not normalised).
    #[inline]
    #[must_use]
    pub fn vector_to_object(&self, vector: DVec3) -> DVec3 {
        self.object_from_world.transform_vector3(vector)
    }

    /// Object-space direction to world space (not normalised).
    #[inline]
    #[must_use]
    pub fn vector_to_world(&self, vector: DVec3) -> DVec3 {
        self.world_from_object.transform_vector3(vector)
    }

    /// Object-space surface normal to a unit world-space normal, by the inverse transpose.
    #[inline]
    #[must_use]
    pub fn normal_to_world(&self, normal: DVec3) -> DVec3 {
        self.object_from_world
            .matrix3
            .transpose()
            .mul_vec3(normal)
            .normalize()
    }

    /// World-space surface normal to a unit object-space normal: the transpose of `world_from_object`'s
    /// linear part, the inverse of [`Transform::normal_to_world`] up to length.
    #[inline]
    #[must_use]
    pub fn normal_to_object(&self, normal: DVec3) -> DVec3 {
        self.world_from_object
            .matrix3
            .transpose()
            .mul_vec3(normal)
            .normalize()
    }

    /// Single-precision convenience for [`Transform::point_to_world`].
    #[inline]
    #[must_use]
    pub fn point_to_world_f32(&self, point: Vec3) -> Vec3 {
        self.point_to_world(point.as_dvec3()).as_vec3()
    }

    /// Single-precision convenience for [`Transform::point_to_object`].
    #[inline]
    #[must_use]
    pub fn point_to_object_f32(&self, point: Vec3) -> Vec3 {
        self.point_to_object(point.as_dvec3()).as_vec3()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn composition_order_and_inverse() {
        let scale = Transform::from_world_from_object(DAffine3::from_scale(DVec3::splat(2.0)))
            .expect("invertible");
        let shift = Transform::translation(DVec3::new(1.0, 0.0, 0.0));
        // Scale first, then translate.
        let both = shift.after(&scale);
        let p = both.point_to_world(DVec3::new(1.0, 1.0, 1.0));
        assert_eq!(p, DVec3::new(3.0, 2.0, 2.0));
        assert!((both.point_to_object(p) - DVec3::ONE).length() < 1e-15);
        assert_eq!(both.uniform_scale(), Some(2.0));
        let squash =
            Transform::from_world_from_object(DAffine3::from_scale(DVec3::new(1.0, 2.0, 1.0)))
                .expect("ok");
        assert_eq!(squash.uniform_scale(), None);
        assert!(
            Transform::from_world_from_object(DAffine3::from_scale(DVec3::new(1.0, 0.0, 1.0)))
                .is_none()
        );
    }

    #[test]
    fn normals_use_the_inverse_transpose() {
        let squash =
            Transform::from_world_from_object(DAffine3::from_scale(DVec3::new(1.0, 4.0, 1.0)))
                .expect("ok");
        // A 45° normal in object space tilts towards the unstretched axis.
        let n = squash.normal_to_world(DVec3::new(1.0, 1.0, 0.0).normalize());
        assert!(n.x > n.y);
        assert!((n.length() - 1.0).abs() < 1e-12);
    }
}
