//! Delta lights of the classic model: point and directional, with the radial attenuation
//! `1/(a0 + a1·d + a2·d²)` (`a2 = 1`, others 0, is physical inverse-square falloff) or POV-Ray's distance
//! fade `2/(1 + (d/fade_distance)^fade_power)` (POV-Ray 3.7 `Attenuate_Light`, `source/backend/lighting/point.cpp`).

use glam::Vec3;

use super::LightSample;
use crate::radiance::Spectrum;

/// How a light's contribution falls off with the distance `d` to the receiver.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Attenuation {
    /// `1/(a0 + a1·d + a2·d²)` with coefficients `[a0, a1, a2]`.
    Polynomial([f32; 3]),
    /// POV-Ray's `fade_distance`/`fade_power`: `2/(1 + (d/distance)^power)`, 1 at `d = distance` and 2 at
    /// the light.
    Fade {
        /// `fade_distance` (> 0).
        distance: f32,
        /// `fade_power` (> 0).
        power: f32,
    },
}

impl Attenuation {
    /// Physical inverse-square falloff.
    pub const INVERSE_SQUARE: Self = Self::Polynomial([0.0, 0.0, 1.0]);
    /// No falloff with distance.
    pub const NONE: Self = Self::Polynomial([1.0, 0.0, 0.0]);

    /// The factor at distance `d`; an infinite factor (a light on the surface with `a0 = 0`) is returned as
    /// such and handled by the caller.
    #[inline]
    #[must_use]
    pub fn factor(&self, distance: f32) -> f32 {
        match *self {
            // Without a distance term (POV-Ray's lights without fade) the factor is 1/a0: bit for bit the
            // value the polynomial gives at any finite distance (for a0 > 0; scene files reject a0 = 0
            // here), without waiting for the distance's square root.
            Self::Polynomial([a0, 0.0, 0.0]) => 1.0 / a0,
            Self::Polynomial([a0, a1, a2]) => 1.0 / (a0 + distance * (a1 + distance * a2)),
            Self::Fade {
                distance: scale,
                power,
            } => 2.0 / (1.0 + (distance / scale).powf(power)),
        }
    }
}

/// A light that casts from a point: radiant intensity `intensity` (colour × scalar) in every direction.
#[derive(Clone, Debug, PartialEq)]
pub struct PointLight {
    /// Position, world space.
    pub position: Vec3,
    /// Radiant intensity, W/sr under inverse-square falloff (a colour or a measured spectrum).
    pub intensity: Spectrum,
    /// Falloff with distance.
    pub attenuation: Attenuation,
    /// Whether shadow rays are traced toward it.
    pub casts_shadows: bool,
}

/// A light infinitely far away: irradiance `irradiance` on a surface facing it, arriving along `direction`.
#[derive(Clone, Debug, PartialEq)]
pub struct DirectionalLight {
    /// Unit direction the light travels in, world space.
    pub direction: Vec3,
    /// Irradiance on a surface perpendicular to `direction` (a colour or a measured spectrum).
    pub irradiance: Spectrum,
    /// Whether shadow rays are traced toward it.
    pub casts_shadows: bool,
    /// A point of the plane the light leaves from (POV-Ray's `parallel` light at its `location`): shadow
    /// rays stop there and `attenuation` is evaluated at the distance to it. `None`: light from infinity.
    pub emitting_plane_point: Option<Vec3>,
    /// Falloff with the distance to the emitting plane (only with `emitting_plane_point`).
    pub attenuation: Attenuation,
}

impl PointLight {
    /// What the light delivers to `point`; `None` when the light sits exactly on the point or its
    /// attenuation there is infinite.
    #[inline]
    #[must_use]
    pub fn sample(&self, point: Vec3) -> Option<LightSample> {
        let to_light = self.position - point;
        let distance = to_light.length();
        if !(distance > 0.0) || !distance.is_finite() {
            return None;
        }
        let attenuation = self.attenuation.factor(distance);
        if !attenuation.is_finite() {
            return None;
        }
        Some(LightSample {
            wi: to_light / distance,
            distance,
            emitted: self.intensity.rgb(),
            attenuation,
            casts_shadows: self.casts_shadows,
        })
    }
}

impl DirectionalLight {
    /// What the light delivers to `point`; `None` when its attenuation there is infinite.
    #[inline]
    #[must_use]
    pub fn sample(&self, point: Vec3) -> Option<LightSample> {
        let (distance, attenuation) = match self.emitting_plane_point {
            None => (f32::INFINITY, 1.0),
            Some(plane_point) => {
                // POV-Ray's parallel lights: the depth is the projection of (location − p) onto the
                // light's direction; points beyond the plane see no blockers.
                let distance = (plane_point - point).dot(-self.direction).max(0.0);
                (distance, self.attenuation.factor(distance))
            }
        };
        if !attenuation.is_finite() {
            return None;
        }
        Some(LightSample {
            wi: -self.direction,
            distance,
            emitted: self.irradiance.rgb(),
            attenuation,
            casts_shadows: self.casts_shadows,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lights::Light;
    use crate::radiance::Rgb;

    #[test]
    fn a_constant_factor_is_the_polynomial_s_value_bit_for_bit() {
        // The shortcut for `[a0, 0, 0]` must give exactly what the general formula gives at every finite
        // distance, signed zeros in the unused terms included.
        let general = |[a0, a1, a2]: [f32; 3], d: f32| 1.0 / (a0 + d * (a1 + d * a2));
        for a0 in [1.0f32, 0.5, 3.0, 1e-30, 7.25e20] {
            for (a1, a2) in [(0.0f32, 0.0f32), (-0.0, 0.0), (0.0, -0.0), (-0.0, -0.0)] {
                for d in [0.0f32, 1e-38, 1e-7, 0.3, 1.0, 17.5, 1e19, f32::MAX] {
                    let factor = Attenuation::Polynomial([a0, a1, a2]).factor(d);
                    assert_eq!(
                        factor.to_bits(),
                        general([a0, a1, a2], d).to_bits(),
                        "a0 {a0} a1 {a1} a2 {a2} d {d}"
                    );
                }
            }
        }
    }

    #[test]
    fn inverse_square_and_classic_falloff() {
        assert_eq!(Attenuation::INVERSE_SQUARE.factor(2.0), 0.25);
        assert_eq!(Attenuation::NONE.factor(123.0), 1.0);
        assert_eq!(Attenuation::Polynomial([0.5, 0.5, 0.0]).factor(1.0), 1.0);
        // POV-Ray: d 10, fade_distance 5, fade_power 2 → 2/(1 + 4) = 0.4.
        let fade = Attenuation::Fade {
            distance: 5.0,
            power: 2.0,
        };
        assert!((fade.factor(10.0) - 0.4).abs() < 1e-6);
        assert_eq!(fade.factor(5.0), 1.0);
        let light = Light::Point(PointLight {
            position: Vec3::new(0.0, 2.0, 0.0),
            intensity: Rgb::WHITE.into(),
            attenuation: Attenuation::INVERSE_SQUARE,
            casts_shadows: true,
        });
        let s = light.sample(Vec3::ZERO).expect("light above");
        assert_eq!(s.wi, Vec3::Y);
        assert_eq!(s.arriving(), Rgb::new(0.25, 0.25, 0.25));
        assert!(light.sample(Vec3::new(0.0, 2.0, 0.0)).is_none());
    }

    #[test]
    fn parallel_light_measures_distance_to_its_plane() {
        // POV-Ray's check: a parallel light 10 units up and 10 across, fade 5/2: the projected depth onto
        // the 45° direction is 14.142 → 2/(1 + 8) = 0.2222.
        let direction = Vec3::new(-1.0, -1.0, 0.0).normalize();
        let light = Light::Directional(DirectionalLight {
            direction,
            irradiance: Rgb::WHITE.into(),
            casts_shadows: true,
            emitting_plane_point: Some(Vec3::new(10.0, 10.0, 0.0)),
            attenuation: Attenuation::Fade {
                distance: 5.0,
                power: 2.0,
            },
        });
        let s = light.sample(Vec3::ZERO).expect("lit");
        assert!((s.distance - 200f32.sqrt()).abs() < 1e-4);
        assert!((s.attenuation - 2.0 / 9.0).abs() < 1e-5);
        assert_eq!(s.wi, -direction);
    }
}
