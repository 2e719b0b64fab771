//! The perspective pinhole camera: a ray from the projection reference point through each pixel.

use glam::{Mat4, Vec3};

use crate::math::Ray;

/// Which image axis the field of view spans.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum FovAxis {
    /// The vertical extent (the default).
    #[default]
    Vertical,
    /// The horizontal extent.
    Horizontal,
}

/// A perspective camera in a right-handed world (image x to the right, y up, looking along −z in camera space).
#[derive(Clone, Debug, PartialEq)]
pub struct Camera {
    /// Projection reference point, world space.
    pub position: Vec3,
    /// Unit viewing direction.
    pub forward: Vec3,
    /// Unit image-right direction.
    pub right: Vec3,
    /// Unit image-up direction.
    pub up: Vec3,
    /// Image width, pixels.
    pub width: u32,
    /// Image height, pixels.
    pub height: u32,
    /// tan(½ horizontal field of view).
    pub tan_half_width: f32,
    /// tan(½ vertical field of view).
    pub tan_half_height: f32,
    /// Distance of the near clip plane along `forward`: camera rays start on it (0: at `position`).
    pub near_clip: f32,
    /// Distance of the far clip plane along `forward`: camera rays end on it (infinite: no plane).
    pub far_clip: f32,
    /// Whether the far clip plane can cut anything, i.e. camera rays must stop at it ([`Camera::reach`]);
    /// false without one, or where the scene's shapes all lie nearer ([`Camera::far_clip_cuts_nothing`]).
    far_clip_cuts: bool,
}

impl Camera {
    /// A camera at `position` looking at `look_at`, `up` giving the vertical; `fov_degrees` spans `fov_axis`.
    /// `None` when the view direction is zero or parallel to `up`, or the field of view is not in (0, 180).
    #[must_use]
    pub fn look_at(
        position: Vec3,
        look_at: Vec3,
        up: Vec3,
        fov_degrees: f32,
        fov_axis: FovAxis,
        width: u32,
        height: u32,
    ) -> Option<Self> {
        let forward = (look_at - position).try_normalize()?;
        let right = forward.cross(up).try_normalize()?;
        let true_up = right.cross(forward);
        if !(fov_degrees > 0.0 && fov_degrees < 180.0) || width == 0 || height == 0 {
            return None;
        }
        let tan_half = (0.5 * fov_degrees.to_radians()).tan();
        let aspect = width as f32 / height as f32;
        let (tan_half_width, tan_half_height) = match fov_axis {
            FovAxis::Vertical => (tan_half * aspect, tan_half),
            FovAxis::Horizontal => (tan_half, tan_half / aspect),
        };
        Some(Self {
            position,
            forward,
            right,
            up: true_up,
            width,
            height,
            tan_half_width,
            tan_half_height,
            near_clip: 0.0,
            far_clip: f32::INFINITY,
            far_clip_cuts: false,
        })
    }

    /// Clip planes perpendicular to the view direction at distances `near` and `far` from the camera
    /// (Mitsuba's `near_clip`/`far_clip`): nothing nearer than `near` or farther than `far` is seen.
    pub fn set_clip_planes(&mut self, near: f32, far: f32) {
        self.near_clip = near;
        self.far_clip = far;
        self.far_clip_cuts = far.is_finite();
    }

    /// Notes that nothing lies beyond the far clip plane (every shape is bounded and nearer): camera rays
    /// then need not stop at it, and keep the unbounded query. The plane itself stays as the scene
    /// states it (in `worldToNDC`).
    pub fn far_clip_cuts_nothing(&mut self) {
        self.far_clip_cuts = false;
    }

    /// Whether camera rays end at a far clip plane ([`Camera::reach`] is then finite).
    #[inline]
    #[must_use]
    pub fn clips_far(&self) -> bool {
        self.far_clip_cuts
    }

    /// How far along a camera ray from [`Camera::generate_ray`] the far clip plane lies: infinite
    /// without one (or where it cuts nothing), else `(far − near)/cos`, `cos` the ray's cosine to the view direction (Mitsuba's
    /// perspective sensor: `maxt = far_t − near_t`).
    #[inline]
    #[must_use]
    pub fn reach(&self, ray: &Ray) -> f32 {
        if !self.far_clip_cuts {
            return f32::INFINITY;
        }
        (self.far_clip - self.near_clip) / ray.direction.dot(self.forward)
    }

    /// Overrides the width/height ratio of the image plane (normally the pixel grid's), keeping the extent
    /// along `fov_axis`: POV-Ray maps the image onto its `right` and `up` vectors whatever the pixel
    /// dimensions, so a scene with `right 1.33` rendered at 640×480 has slightly non-square pixels.
    pub fn set_image_plane_aspect(&mut self, aspect: f32, fov_axis: FovAxis) {
        match fov_axis {
            FovAxis::Vertical => self.tan_half_width = self.tan_half_height * aspect,
            FovAxis::Horizontal => self.tan_half_height = self.tan_half_width / aspect,
        }
    }

    /// The primary ray through film position `(x, y)` in pixels, `(0, 0)` the top-left corner of the image.
    #[inline]
    #[must_use]
    pub fn generate_ray(&self, x: f32, y: f32) -> Ray {
        // Scaled by 2/width rather than divided by the width: the division then depends on the camera
        // alone and runs beside the sample's own work instead of delaying its ray (the last bit of the
        // film position may differ from `2x/width`).
        let ndc_x = x * (2.0 / self.width as f32) - 1.0;
        let ndc_y = 1.0 - y * (2.0 / self.height as f32);
        let direction = self.forward
            + (ndc_x * self.tan_half_width) * self.right
            + (ndc_y * self.tan_half_height) * self.up;
        let unit = direction.normalize();
        if self.near_clip > 0.0 {
            // The near plane is `near_clip` along `forward`, whose component of `direction` is 1: the
            // ray meets it `near_clip·|direction|` from the camera (Mitsuba: `near_t = near_clip/d.z`).
            return Ray::new(
                self.position + unit * (self.near_clip * direction.length()),
                unit,
            );
        }
        Ray::new(self.position, unit)
    }

    /// The world-to-camera matrix (camera looks along −z, y up), as OpenEXR's `worldToCamera` attribute.
    #[must_use]
    pub fn world_to_camera(&self) -> Mat4 {
        let camera_to_world = Mat4::from_cols(
            self.right.extend(0.0),
            self.up.extend(0.0),
            (-self.forward).extend(0.0),
            self.position.extend(1.0),
        );
        camera_to_world.inverse()
    }

    /// The world-to-NDC matrix (x, y in [−1, 1] across the image, OpenGL-style depth between the clip
    /// planes, or near 0.01 and far 1e4 for a camera without them).
    #[must_use]
    pub fn world_to_ndc(&self) -> Mat4 {
        // The camera's clip planes where it has them (Mitsuba's), else the 0.01 and 10⁴ convention.
        let near = if self.near_clip > 0.0 {
            self.near_clip
        } else {
            0.01
        };
        let far = if self.far_clip.is_finite() {
            self.far_clip
        } else {
            1.0e4
        };
        let projection = Mat4::from_cols_array(&[
            1.0 / self.tan_half_width,
            0.0,
            0.0,
            0.0,
            0.0,
            1.0 / self.tan_half_height,
            0.0,
            0.0,
            0.0,
            0.0,
            -(far + near) / (far - near),
            -1.0,
            0.0,
            0.0,
            -2.0 * far * near / (far - near),
            0.0,
        ]);
        projection * self.world_to_camera()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn centre_ray_looks_at_target_and_corners_span_the_fov() {
        let camera = Camera::look_at(
            Vec3::new(0.0, 0.0, 5.0),
            Vec3::ZERO,
            Vec3::Y,
            90.0,
            FovAxis::Vertical,
            200,
            100,
        )
        .expect("valid camera");
        let centre = camera.generate_ray(100.0, 50.0);
        assert!((centre.direction - -Vec3::Z).length() < 1e-6);
        let top = camera.generate_ray(100.0, 0.0);
        assert!((top.direction.y - std::f32::consts::FRAC_1_SQRT_2).abs() < 1e-6);
        let right = camera.generate_ray(200.0, 50.0);
        assert!(right.direction.x > 0.0);
        let m = camera.world_to_camera();
        assert!((m.transform_point3(Vec3::ZERO) - Vec3::new(0.0, 0.0, -5.0)).length() < 1e-5);
    }

    #[test]
    fn degenerate_cameras_are_rejected() {
        assert!(
            Camera::look_at(
                Vec3::ZERO,
                Vec3::ZERO,
                Vec3::Y,
                45.0,
                FovAxis::Vertical,
                10,
                10
            )
            .is_none()
        );
        assert!(
            Camera::look_at(
                Vec3::ZERO,
                Vec3::Y,
                Vec3::Y,
                45.0,
                FovAxis::Vertical,
                10,
                10
            )
            .is_none()
        );
        assert!(
            Camera::look_at(
                Vec3::ZERO,
                Vec3::Z,
                Vec3::Y,
                180.0,
                FovAxis::Vertical,
                10,
                10
            )
            .is_none()
        );
    }
}
