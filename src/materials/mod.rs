//! Materials, dispatched by a plain `enum` in the hot loop. Two families:
//!
//! - the classic illumination model of the lecture (and of POV-Ray's `finish`/`interior`), [`ClassicMaterial`];
//! - physical materials: [`Lambertian`], [`Conductor`] (perfect mirror or complex-index metal) and
//!   [`Dielectric`] (smooth glass with exact Fresnel and total internal reflection).
//!
//! Materials are plain values, independent of the radiance variant and of any scene format.

pub mod classic;
pub mod dispersion;
pub mod dispersion_presets;
pub mod fresnel;
pub mod interior;
pub mod texture;

pub use classic::{ClassicMaterial, Reflection};
pub use interior::{Interior, InteriorAttenuation};
pub use texture::{SurfaceColor, Texture};

use std::sync::Arc;

use crate::radiance::{MeasuredSpectrum, Radiance, Rgb, Spectrum};

/// An ideal diffuse reflector: `f = albedo/π`.
#[derive(Clone, Debug, PartialEq)]
pub struct Lambertian {
    /// Hemispherical reflectance (with a measured reflectance, its RGB stand-in, solid).
    pub albedo: Texture,
    /// A measured reflectance spectrum (a tabulated albedo): spectral mode reflects its curve per
    /// wavelength; RGB mode, the albedo AOV and cutoff weights use `albedo`, its stand-in.
    pub measured: Option<Arc<MeasuredSpectrum>>,
}

impl Lambertian {
    /// A Lambertian reflector of a (textured) colour.
    #[must_use]
    pub fn new(albedo: Texture) -> Self {
        Self {
            albedo,
            measured: None,
        }
    }

    /// A Lambertian reflector of a measured reflectance, its stand-in the solid `albedo`.
    #[must_use]
    pub fn from_measured(measured: Arc<MeasuredSpectrum>) -> Self {
        Self {
            albedo: Texture::Solid(SurfaceColor::opaque(measured.rgb)),
            measured: Some(measured),
        }
    }

    /// `albedo/π` in the radiance variant, `albedo` being this material's colour at the hit: the colour
    /// upsampled, or the measured curve at the sample's wavelengths (its stand-in in RGB mode: the same
    /// numbers as the colour).
    #[inline]
    #[must_use]
    pub fn reflectance_over_pi<R: Radiance>(&self, albedo: Rgb, wavelengths: &R::Wavelengths) -> R {
        match &self.measured {
            Some(m) => R::from_measured(m, wavelengths) * std::f32::consts::FRAC_1_PI,
            None => R::from_rgb(albedo * std::f32::consts::FRAC_1_PI, wavelengths),
        }
    }
}

/// How a conductor's reflectance depends on angle.
#[derive(Clone, Debug, PartialEq)]
pub enum ConductorFresnel {
    /// A constant reflectance at every angle (the perfect mirror when white).
    Constant(Rgb),
    /// A constant reflectance at every angle given as a measured spectrum (a tabulated mirror): the
    /// curve per wavelength in spectral mode, its RGB stand-in in RGB mode (and for the albedo AOV and
    /// cutoff weights).
    Measured(Arc<MeasuredSpectrum>),
    /// Exact Fresnel reflectance of the complex index `eta + i·k`: per channel for RGB values, per
    /// wavelength in spectral mode for measured spectra (Mitsuba's named metals).
    Complex {
        /// Real part of the index.
        eta: Spectrum,
        /// Imaginary part (extinction coefficient).
        k: Spectrum,
    },
}

/// A smooth conductor: a perfect specular reflector.
#[derive(Clone, Debug, PartialEq)]
pub struct Conductor {
    /// Its reflectance model.
    pub fresnel: ConductorFresnel,
}

/// A smooth dielectric interface (glass, water) with exact Fresnel splitting and total internal reflection.
#[derive(Clone, Debug, PartialEq)]
pub struct Dielectric {
    /// The medium inside: index of refraction (relative to the outside, vacuum/air = 1) and absorption.
    pub interior: Interior,
}

/// Every kind of material.
#[derive(Clone, Debug, PartialEq)]
pub enum Material {
    /// The classic (POV-Ray-compatible) illumination model.
    Classic(ClassicMaterial),
    /// Ideal diffuse.
    Lambertian(Lambertian),
    /// Smooth conductor / mirror.
    Conductor(Conductor),
    /// Smooth dielectric.
    Dielectric(Dielectric),
    /// One of Mitsuba 3's BSDFs (path tracing; the ray tree uses its non-delta lobes for direct light).
    Bsdf(Box<crate::bsdf::Bsdf>),
}

impl Material {
    /// Whether the ray tree spawns transmitted rays at this material (so it bounds a medium): dielectrics
    /// and classic surfaces whose pigment may be transparent.
    #[must_use]
    pub fn spawns_transmission(&self) -> bool {
        match self {
            Self::Dielectric(_) => true,
            Self::Classic(c) => c.pigment.may_be_transparent(),
            _ => false,
        }
    }

    /// Whether shading reads the surface parameterisation (`uv`, `∂p/∂u`) of a hit: Mitsuba's BSDFs do
    /// where they are textured ([`crate::bsdf::Bsdf::reads_uv`]; a diffuse reflector of one colour does
    /// not); classic, Lambertian, conductor and dielectric materials evaluate their textures at the 3-D
    /// texture point and need only the geometry. (No shading reads `∂p/∂u`: every shading frame is built
    /// around the shading normal alone.)
    #[must_use]
    pub fn reads_surface_parameters(&self) -> bool {
        matches!(self, Self::Bsdf(bsdf) if bsdf.reads_uv())
    }

    /// Whether a shadow ray may pass through this material: filtered classic surfaces, and index-matched
    /// (IOR 1) dielectrics, which light crosses undeflected (other dielectrics cast a full shadow: the ray
    /// tree does not follow light refracted toward a light).
    #[must_use]
    pub fn may_transmit_shadows(&self) -> bool {
        match self {
            Self::Classic(c) => c.pigment.may_be_transparent(),
            Self::Dielectric(d) => d.interior.ior == 1.0,
            _ => false,
        }
    }

    /// The Mitsuba BSDF the path tracer shades this material with where that BSDF is the same at every
    /// surface point and wavelength, so a scene can build it once: a Lambertian material of a solid or
    /// measured reflectance (Mitsuba's `diffuse`) and every conductor (Mitsuba's `conductor`: a complex
    /// index, or the perfect mirror — η 0, k 1, R = 1 — scaled by a constant or measured reflectance).
    /// `None` for textured Lambertian materials, dielectrics (a dispersive index varies with the path's
    /// wavelength), scene BSDFs (already built) and classic materials (none).
    #[must_use]
    pub fn uniform_bsdf(&self) -> Option<crate::bsdf::Bsdf> {
        use crate::bsdf::{Bsdf, ConductorParameters, Diffuse, Texture2d};
        match self {
            Self::Lambertian(lambertian) => {
                let reflectance = match (&lambertian.measured, &lambertian.albedo) {
                    (Some(measured), _) => Texture2d::Measured(Arc::clone(measured)),
                    (None, Texture::Solid(color)) => Texture2d::Constant(color.rgb),
                    // Evaluated at each hit's texture point.
                    (None, _) => return None,
                };
                Some(Bsdf::Diffuse(Diffuse::new(reflectance)))
            }
            Self::Conductor(conductor) => {
                let parameters = match &conductor.fresnel {
                    ConductorFresnel::Complex { eta, k } => ConductorParameters {
                        eta: eta.clone(),
                        k: k.clone(),
                        ..ConductorParameters::default()
                    },
                    ConductorFresnel::Constant(reflectance) => ConductorParameters {
                        specular_reflectance: Texture2d::Constant(*reflectance),
                        ..ConductorParameters::default()
                    },
                    ConductorFresnel::Measured(measured) => ConductorParameters {
                        specular_reflectance: Texture2d::Measured(Arc::clone(measured)),
                        ..ConductorParameters::default()
                    },
                };
                Some(Bsdf::Conductor(crate::bsdf::Conductor::new(parameters)))
            }
            Self::Dielectric(_) | Self::Bsdf(_) | Self::Classic(_) => None,
        }
    }

    /// Short kind name for diagnostics.
    #[must_use]
    pub fn kind_name(&self) -> &'static str {
        match self {
            Self::Classic(_) => "classic",
            Self::Lambertian(_) => "lambertian",
            Self::Conductor(_) => "conductor",
            Self::Dielectric(_) => "dielectric",
            Self::Bsdf(b) => b.kind_name(),
        }
    }
}
