//! The medium inside a closed object: its index of refraction and how light fades with the distance travelled
//! through it.

use super::dispersion::Dispersion;
use crate::radiance::{Radiance, Rgb, Spectrum};

/// Attenuation of light with distance inside an object.
#[derive(Clone, Debug, PartialEq)]
pub enum InteriorAttenuation {
    /// Clear: nothing is absorbed.
    None,
    /// Beer–Lambert: `T(d) = exp(−σ·d)` per channel (per wavelength in spectral mode), `σ` in inverse
    /// scene units.
    Exponential {
        /// Absorption coefficient: a colour (per channel; upsampled in spectral mode), or a measured
        /// spectrum σ(λ) evaluated per wavelength in spectral mode, its RGB stand-in in RGB mode.
        coefficient: Spectrum,
    },
    /// POV-Ray's `fade_distance`/`fade_power`/`fade_color` for powers below 1000:
    /// `T(d) = fade_color + (1 − fade_color)/(1 + (d/fade_distance)^fade_power)` per channel.
    Fade {
        /// Distance scale.
        distance: f32,
        /// Exponent.
        power: f32,
        /// Colour the transmittance tends to far away.
        color: Rgb,
    },
}

/// An object's interior.
#[derive(Clone, Debug, PartialEq)]
pub struct Interior {
    /// Index of refraction relative to the outside (≥ some small positive value; 1 is index-matched).
    pub ior: f32,
    /// Fading with distance.
    pub attenuation: InteriorAttenuation,
    /// How the index varies with wavelength (`None`: it does not). Spectral transport refracts each
    /// wavelength with [`Interior::ior_at`]; RGB rendering refracts every channel with `ior`.
    pub dispersion: Option<Dispersion>,
    /// POV-Ray's `dispersion_samples` (how many bands POV-Ray splits a dispersive refraction into), kept
    /// for export: prism samples wavelengths continuously instead.
    pub dispersion_samples: u32,
}

impl Default for Interior {
    fn default() -> Self {
        Self {
            ior: 1.0,
            attenuation: InteriorAttenuation::None,
            dispersion: None,
            dispersion_samples: 7,
        }
    }
}

impl Interior {
    /// A clear interior whose index follows `dispersion`, with `ior` its reference value (the d line, or
    /// `nominal_ior` for POV-Ray's ratio).
    #[must_use]
    pub fn dispersive(nominal_ior: f32, dispersion: Dispersion) -> Self {
        Self {
            ior: dispersion.reference_ior(nominal_ior),
            dispersion: Some(dispersion),
            ..Self::default()
        }
    }

    /// Whether the index varies with wavelength.
    #[inline]
    #[must_use]
    pub fn is_dispersive(&self) -> bool {
        self.dispersion.as_ref().is_some_and(Dispersion::varies)
    }

    /// The index of refraction at `wavelength_nm` (`ior` for a non-dispersive interior).
    #[inline]
    #[must_use]
    pub fn ior_at(&self, wavelength_nm: f32) -> f32 {
        match &self.dispersion {
            None => self.ior,
            Some(dispersion) => dispersion.ior_at(self.ior, wavelength_nm),
        }
    }

    /// Transmittance over a path of `distance` through the interior; 1 for clear interiors, exact 0 for
    /// absorbing ones at infinite distance (never NaN).
    #[inline]
    #[must_use]
    pub fn transmittance<R: Radiance>(&self, distance: f32, wavelengths: &R::Wavelengths) -> R {
        let distance = if distance.is_finite() {
            distance.max(0.0)
        } else {
            f32::MAX
        };
        match &self.attenuation {
            InteriorAttenuation::None => R::splat(1.0),
            InteriorAttenuation::Exponential { coefficient } => {
                // The (non-negative) coefficient is upsampled (or a measured one evaluated per
                // wavelength), then exponentiated per component: upsampling the negative optical depth
                // instead would clamp it to 0 in spectral variants. A zero coefficient stays exactly
                // transparent at any distance (0·∞ would be NaN).
                let sigma = match coefficient {
                    Spectrum::Rgb(rgb) => R::from_rgb(rgb.map(|c| c.max(0.0)), wavelengths),
                    Spectrum::Measured(measured) => {
                        R::from_measured(measured, wavelengths).clamp_non_negative()
                    }
                };
                if sigma.is_black() {
                    return R::splat(1.0);
                }
                (sigma * -distance).exp()
            }
            InteriorAttenuation::Fade {
                distance: scale,
                power,
                color,
            } => {
                let falloff = 1.0 / (1.0 + (distance / scale).powf(*power));
                let t = color.map(|c| c + (1.0 - c) * falloff);
                R::from_rgb(t, wavelengths)
            }
        }
    }

    /// The measured absorption spectrum, if the interior has one.
    #[must_use]
    pub fn measured_absorption(&self) -> Option<&crate::radiance::MeasuredSpectrum> {
        match &self.attenuation {
            InteriorAttenuation::Exponential { coefficient } => coefficient.as_measured(),
            _ => None,
        }
    }

    /// Whether light fades inside.
    #[must_use]
    pub fn attenuates(&self) -> bool {
        !matches!(self.attenuation, InteriorAttenuation::None)
    }

    /// Whether shadow rays fade inside: POV-Ray skips the fade of a `fade_power 0` interior on shadow rays
    /// (`ComputeShadowTexture` requires a positive power), though camera rays see it.
    #[must_use]
    pub fn attenuates_shadows(&self) -> bool {
        match self.attenuation {
            InteriorAttenuation::None => false,
            InteriorAttenuation::Fade { power, .. } => power > 0.0,
            InteriorAttenuation::Exponential { .. } => true,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn beer_lambert_limits_are_finite() {
        let clear = Interior {
            ior: 1.5,
            attenuation: InteriorAttenuation::Exponential {
                coefficient: Rgb::new(0.0, 1.0, 2.0).into(),
            },
            ..Interior::default()
        };
        let t: Rgb = clear.transmittance(f32::INFINITY, &());
        assert_eq!(t, Rgb::new(1.0, 0.0, 0.0));
        let t: Rgb = clear.transmittance(1.0, &());
        assert!((t.g - (-1.0f32).exp()).abs() < 1e-7);
        let fade = Interior {
            ior: 1.5,
            attenuation: InteriorAttenuation::Fade {
                distance: 2.0,
                power: 2.0,
                color: Rgb::new(0.5, 0.0, 1.0),
            },
            ..Interior::default()
        };
        let t: Rgb = fade.transmittance(2.0, &());
        assert_eq!(t, Rgb::new(0.75, 0.5, 1.0));
    }
}
