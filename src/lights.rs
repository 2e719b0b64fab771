//! Delta lights of the classic model: point and directional, with the radial attenuation
//! `1/(a0 + a1·d + a2·d²)` (`a2 = 1`, others 0, is physical inverse-square falloff).

use glam::Vec3;

use crate::radiance::Rgb;

/// Radial attenuation coefficients `[a0, a1, a2]` of `1/(a0 + a1·d + a2·d²)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Attenuation(pub [f32; 3]);

impl Attenuation {
    /// Physical inverse-square falloff.
    pub const INVERSE_SQUARE: Self = Self([0.0, 0.0, 1.0]);
    /// No falloff with distance.
    pub const NONE: Self = Self([1.0, 0.0, 0.0]);

    /// The factor at distance `d`; an infinite factor (a light on the surface with `a0 = 0`) is returned as
    /// such and handled by the caller.
    #[inline]
    #[must_use]
    pub fn factor(&self, distance: f32) -> f32 {
        let [a0, a1, a2] = self.0;
        1.0 / (a0 + distance * (a1 + distance * a2))
    }
}

/// A light that casts from a point: radiant intensity `intensity` (colour × scalar) in every direction.
#[derive(Clone, Debug, PartialEq)]
pub struct PointLight {
    /// Position, world space.
    pub position: Vec3,
    /// Radiant intensity per channel, W/sr under inverse-square falloff.
    pub intensity: Rgb,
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
    /// Irradiance per channel on a surface perpendicular to `direction`.
    pub irradiance: Rgb,
    /// Whether shadow rays are traced toward it.
    pub casts_shadows: bool,
}

/// Every kind of light, dispatched by `match`.
#[derive(Clone, Debug, PartialEq)]
pub enum Light {
    /// A point light.
    Point(PointLight),
    /// A directional light.
    Directional(DirectionalLight),
}

/// What a light delivers to one receiving point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LightSample {
    /// Unit direction from the receiver toward the light.
    pub wi: Vec3,
    /// Distance to the light (∞ for directional lights).
    pub distance: f32,
    /// The light's colour before attenuation (intensity or irradiance).
    pub emitted: Rgb,
    /// Radial attenuation factor applied to `emitted`.
    pub attenuation: f32,
    /// Whether a shadow ray must be traced.
    pub casts_shadows: bool,
}

impl LightSample {
    /// Irradiance-like quantity arriving at the receiver: `emitted × attenuation`.
    #[inline]
    #[must_use]
    pub fn arriving(&self) -> Rgb {
        self.emitted * self.attenuation
    }
}

impl Light {
    /// What the light delivers to `point`; `None` when the light sits exactly on the point or delivers nothing.
    #[inline]
    #[must_use]
    pub fn sample(&self, point: Vec3) -> Option<LightSample> {
        match self {
            Self::Point(light) => {
                let to_light = light.position - point;
                let distance = to_light.length();
                if !(distance > 0.0) || !distance.is_finite() {
                    return None;
                }
                let attenuation = light.attenuation.factor(distance);
                if !attenuation.is_finite() {
                    return None;
                }
                Some(LightSample {
                    wi: to_light / distance,
                    distance,
                    emitted: light.intensity,
                    attenuation,
                    casts_shadows: light.casts_shadows,
                })
            }
            Self::Directional(light) => Some(LightSample {
                wi: -light.direction,
                distance: f32::INFINITY,
                emitted: light.irradiance,
                attenuation: 1.0,
                casts_shadows: light.casts_shadows,
            }),
        }
    }

    /// Whether shadow rays are traced toward it (a shadowless light also gives no highlights).
    #[must_use]
    pub fn casts_shadows(&self) -> bool {
        match self {
            Self::Point(light) => light.casts_shadows,
            Self::Directional(light) => light.casts_shadows,
        }
    }

    /// Short kind name for diagnostics.
    #[must_use]
    pub fn kind_name(&self) -> &'static str {
        match self {
            Self::Point(_) => "point light",
            Self::Directional(_) => "directional light",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inverse_square_and_classic_falloff() {
        assert_eq!(Attenuation::INVERSE_SQUARE.factor(2.0), 0.25);
        assert_eq!(Attenuation::NONE.factor(123.0), 1.0);
        assert_eq!(Attenuation([0.5, 0.5, 0.0]).factor(1.0), 1.0);
        let light = Light::Point(PointLight {
            position: Vec3::new(0.0, 2.0, 0.0),
            intensity: Rgb::WHITE,
            attenuation: Attenuation::INVERSE_SQUARE,
            casts_shadows: true,
        });
        let s = light.sample(Vec3::ZERO).expect("light above");
        assert_eq!(s.wi, Vec3::Y);
        assert_eq!(s.arriving(), Rgb::new(0.25, 0.25, 0.25));
        assert!(light.sample(Vec3::new(0.0, 2.0, 0.0)).is_none());
    }
}
