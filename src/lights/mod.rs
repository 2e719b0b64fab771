//! Lights: the delta lights of the classic model (point and directional, [`delta`]), area lights on shapes
//! ([`area`]), lights at infinity ([`environment`]: constant and equirectangular map), and the choice of a
//! light for next-event estimation ([`sampler`]).
//!
//! Two interfaces:
//! - [`Light::sample`], the classic one the ray tree uses: what a *delta* light delivers to a point. It is
//!   `None` for area and environment lights, which the ray tree does not sample (it sees them only where a
//!   ray hits an emitter or escapes to the environment).
//! - [`Light::sample_li`] / [`Light::pdf_li`] / [`Light::radiance_leaving`] / [`Light::environment_radiance`],
//!   for path tracing with next-event estimation and multiple importance sampling, with Mitsuba 3's
//!   emitter semantics (units: point `intensity` W/sr, directional `irradiance` W/m², area and environment
//!   `radiance` W/(m²·sr)).
//!
//! Lights import `shapes` (area lights sample their primitives); nothing here reads files (the scene layer
//! loads environment maps and hands the pixels to [`EnvironmentMap::new`]).

pub mod area;
pub mod delta;
pub mod environment;
pub mod sampler;
#[cfg(test)]
mod tests;

use glam::{Vec2, Vec3};

use crate::math::SurfacePoint;
use crate::radiance::{MeasuredSpectrum, Rgb};
use crate::shapes::Shape;

pub use area::{AreaLight, LightPoint};
pub use delta::{Attenuation, DirectionalLight, PointLight};
pub use environment::{ConstantEnvironment, EnvironmentMap};
pub use sampler::LightSampler;

/// Every kind of light, dispatched by `match`.
#[derive(Clone, Debug, PartialEq)]
pub enum Light {
    /// A point light.
    Point(PointLight),
    /// A directional light.
    Directional(DirectionalLight),
    /// An area light on the primitives of one object (built by the scene from `ObjectDescription::emission`).
    Area(AreaLight),
    /// Uniform radiance from every direction.
    Constant(ConstantEnvironment),
    /// An equirectangular environment map.
    EnvironmentMap(EnvironmentMap),
}

/// What a delta light delivers to one receiving point (the classic interface, [`Light::sample`]).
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

/// One light sample for next-event estimation ([`Light::sample_li`]).
///
/// The estimate of the light's contribution is `f(wi)·|cos θ|·radiance·falloff/pdf` (`radiance·falloff` is
/// [`LightSampleLi::arriving`]) times the shadow ray's visibility (and divided by the light's selection
/// probability). For area and environment lights `falloff` is 1. For delta lights `delta` is true, `pdf`
/// is 1, `radiance` is the intensity or irradiance and `falloff` its attenuation at the receiver (`1/d²`
/// for a physical point light), so the same expression holds.
///
/// Shadow rays: with a `target` (a point on an area light), trace
/// [`Ray::spawn_to`](crate::math::Ray::spawn_to) from the receiver to it; otherwise spawn a ray along `wi`
/// and test up to `distance` (∞ for directional and environment lights).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LightSampleLi {
    /// Unit direction from the receiver toward the light.
    pub wi: Vec3,
    /// Distance to the sampled point (∞ for lights at infinity).
    pub distance: f32,
    /// Incident radiance along `wi` before shadowing and before `falloff` (for delta lights, the light's
    /// intensity or irradiance).
    pub radiance: Rgb,
    /// A delta light's radial attenuation at the receiver, 1 for other lights: what arrives is
    /// `radiance × falloff` ([`LightSampleLi::arriving`]). Kept apart so that spectral variants upsample
    /// the light's own colour and then scale it: a light's spectrum keeps its shape with distance (and
    /// the colour's upsampling is remembered, not redone for each distance).
    pub falloff: f32,
    /// Density of `wi` per unit solid angle (1 for delta lights).
    pub pdf: f32,
    /// Whether the light is a delta light (point, directional): no other technique can sample it.
    pub delta: bool,
    /// The sampled point on an area light, for a robust shadow ray to it.
    pub target: Option<SurfacePoint>,
    /// Whether a shadow ray must be traced (false for shadowless classic lights).
    pub casts_shadows: bool,
}

impl LightSampleLi {
    /// What arrives before shadowing: `radiance × falloff`.
    #[inline]
    #[must_use]
    pub fn arriving(&self) -> Rgb {
        self.radiance * self.falloff
    }
}

/// Where a ray from a shading point hit an area light's primitive (for [`Light::pdf_li`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EmitterHit {
    /// The primitive hit (an index into the scene's shapes).
    pub primitive: u32,
    /// The hit point.
    pub point: Vec3,
    /// The unit geometric normal there (`SurfaceHit::geometric_normal`).
    pub normal: Vec3,
}

impl Light {
    /// Where the light is, for lights at a point (shadow rays end exactly there).
    #[must_use]
    pub fn position(&self) -> Option<Vec3> {
        match self {
            Self::Point(light) => Some(light.position),
            _ => None,
        }
    }

    /// What a delta light delivers to `point`; `None` when the light sits exactly on the point, delivers
    /// nothing, or is not a delta light (area and environment lights).
    #[inline]
    #[must_use]
    pub fn sample(&self, point: Vec3) -> Option<LightSample> {
        match self {
            Self::Point(light) => light.sample(point),
            Self::Directional(light) => light.sample(point),
            Self::Area(_) | Self::Constant(_) | Self::EnvironmentMap(_) => None,
        }
    }

    /// A direction toward the light from `reference` chosen with `u ∈ [0, 1)²`, with the radiance arriving
    /// along it (as `radiance × falloff`) and its density; `shapes` are the scene's primitives
    /// (`Aggregate::shapes`), which area lights sample. `None` when the light sends nothing toward
    /// `reference` this time (behind an area light's front side, exactly at a point light, a zero-density
    /// map region).
    ///
    /// Strategies: point and directional as delta lights; area lights choose a primitive by area and then
    /// [`Shape::sample_solid_angle`]; the constant environment uniformly over the sphere (Mitsuba); the map by
    /// its luminance distribution (see [`environment`]).
    #[inline]
    #[must_use]
    pub fn sample_li(&self, reference: Vec3, u: Vec2, shapes: &[Shape]) -> Option<LightSampleLi> {
        match self {
            Self::Point(_) | Self::Directional(_) => {
                let sample = self.sample(reference)?;
                Some(LightSampleLi {
                    wi: sample.wi,
                    distance: sample.distance,
                    radiance: sample.emitted,
                    falloff: sample.attenuation,
                    pdf: 1.0,
                    delta: true,
                    target: None,
                    casts_shadows: sample.casts_shadows,
                })
            }
            Self::Area(light) => light.sample_li(reference, u, shapes),
            Self::Constant(light) => Some(light.sample_li(u)),
            Self::EnvironmentMap(light) => light.sample_li(u),
        }
    }

    /// The point an area light's [`Self::sample_li`] draws with `u` before the receiver is known, where
    /// that is possible ([`AreaLight::sample_point`]); `None` for every other light.
    #[inline]
    #[must_use]
    pub fn sample_point(&self, u: Vec2, shapes: &[Shape]) -> Option<LightPoint> {
        match self {
            Self::Area(light) => light.sample_point(u, shapes),
            _ => None,
        }
    }

    /// [`Self::sample_li`] from `reference` with the random numbers `u` that drew `point`, if
    /// [`Self::sample_point`] drew one: the same sample, bit for bit, either way.
    // Always inlined: the path tracer's loop is past the inliner's budget, and out of line this call
    // (once per vertex) returned its record through memory.
    #[inline(always)]
    #[must_use]
    pub fn sample_li_from(
        &self,
        reference: Vec3,
        u: Vec2,
        point: Option<&LightPoint>,
        shapes: &[Shape],
    ) -> Option<LightSampleLi> {
        match (self, point) {
            (Self::Area(light), Some(point)) => light.sample_li_at(reference, point),
            _ => self.sample_li(reference, u, shapes),
        }
    }

    /// Density per unit solid angle with which [`Self::sample_li`] from `reference` returns the unit
    /// direction `wi`: for area lights `hit` is where the ray along `wi` first hit one of the light's
    /// primitives (0 without it, for another light's primitive, or on the back side); environment lights need
    /// only `wi` (pass `None`); delta lights give 0 (no ray can hit them). The light's selection probability
    /// is not included.
    #[inline]
    #[must_use]
    pub fn pdf_li(
        &self,
        reference: Vec3,
        wi: Vec3,
        hit: Option<&EmitterHit>,
        shapes: &[Shape],
    ) -> f32 {
        match self {
            Self::Point(_) | Self::Directional(_) => 0.0,
            Self::Area(light) => light.pdf_li(reference, wi, hit, shapes),
            Self::Constant(_) => crate::math::warp::uniform_sphere_pdf(),
            Self::EnvironmentMap(light) => light.pdf(wi),
        }
    }

    /// Radiance an area light emits from a surface point with unit geometric normal `normal` toward `wo`
    /// (unit, pointing away from the surface, e.g. `−ray.direction`): its radiance on the front side, black
    /// behind and for every other kind of light.
    #[inline]
    #[must_use]
    pub fn radiance_leaving(&self, normal: Vec3, wo: Vec3) -> Rgb {
        match self {
            Self::Area(light) => light.radiance_leaving(normal, wo),
            _ => Rgb::BLACK,
        }
    }

    /// Radiance an environment light sends along the reverse of the escaping unit direction `direction`
    /// (the ray's own direction); black for lights that are not at infinity (directional lights are delta
    /// lights no ray can hit).
    #[inline]
    #[must_use]
    pub fn environment_radiance(&self, direction: Vec3) -> Rgb {
        match self {
            Self::Constant(light) => light.radiance.rgb(),
            Self::EnvironmentMap(light) => light.radiance(direction),
            _ => Rgb::BLACK,
        }
    }

    /// The measured spectrum the light emits, if it has one (environment maps never do): every value the
    /// light returns is then that spectrum's colour times a scalar, and spectral mode evaluates the curve
    /// instead ([`crate::radiance::Radiance::from_emission`]).
    #[inline]
    #[must_use]
    pub fn measured_spectrum(&self) -> Option<&MeasuredSpectrum> {
        match self {
            Self::Point(light) => light.intensity.as_measured(),
            Self::Directional(light) => light.irradiance.as_measured(),
            Self::Area(light) => light.radiance.as_measured(),
            Self::Constant(light) => light.radiance.as_measured(),
            Self::EnvironmentMap(_) => None,
        }
    }

    /// Whether this is a point or directional light (sampled only by next-event estimation).
    #[must_use]
    pub fn is_delta(&self) -> bool {
        matches!(self, Self::Point(_) | Self::Directional(_))
    }

    /// Whether this is a constant or map environment (seen by rays that escape the scene).
    #[must_use]
    pub fn is_environment(&self) -> bool {
        matches!(self, Self::Constant(_) | Self::EnvironmentMap(_))
    }

    /// Whether shadow rays are traced toward it (a shadowless light also gives no highlights).
    #[must_use]
    pub fn casts_shadows(&self) -> bool {
        match self {
            Self::Point(light) => light.casts_shadows,
            Self::Directional(light) => light.casts_shadows,
            Self::Area(_) | Self::Constant(_) | Self::EnvironmentMap(_) => true,
        }
    }

    /// Emitted power (luminance), for [`LightSampler::by_power`]: `4π·I` for point lights, `π r²·E` for
    /// directional lights and `π r²·∫L dω` for environments through a disc of the scene's radius `r`,
    /// `π·A·L` for area lights.
    #[must_use]
    pub fn power(&self, scene_radius: f32) -> f32 {
        let disc = std::f32::consts::PI * scene_radius * scene_radius;
        match self {
            Self::Point(light) => 4.0 * std::f32::consts::PI * luminance(light.intensity.rgb()),
            Self::Directional(light) => disc * luminance(light.irradiance.rgb()),
            Self::Area(light) => light.power(),
            Self::Constant(light) => {
                disc * 4.0 * std::f32::consts::PI * luminance(light.radiance.rgb())
            }
            Self::EnvironmentMap(light) => disc * light.luminance_integral(),
        }
    }

    /// Short kind name for diagnostics.
    #[must_use]
    pub fn kind_name(&self) -> &'static str {
        match self {
            Self::Point(_) => "point light",
            Self::Directional(_) => "directional light",
            Self::Area(_) => "area light",
            Self::Constant(_) => "constant environment",
            Self::EnvironmentMap(_) => "environment map",
        }
    }
}

/// Luminance of linear Rec.709 RGB with Mitsuba 3's coefficients (`include/mitsuba/core/spectrum.h`,
/// `luminance`: 0.212671, 0.715160, 0.072169).
#[inline]
#[must_use]
pub fn luminance(rgb: Rgb) -> f32 {
    0.212_671 * rgb.r + 0.715_160 * rgb.g + 0.072_169 * rgb.b
}
