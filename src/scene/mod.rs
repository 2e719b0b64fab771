//! Scenes: the format-neutral description every front-end produces ([`description`]), the native TOML
//! front-end ([`toml_format`]) with its OBJ loader ([`obj`]), the POV-Ray ([`povray`]) and Mitsuba 3
//! ([`mitsuba`]) front-ends, and the renderable [`Scene`] built from a
//! description ([`build`]).

pub mod build;
pub mod description;
pub mod environment;
pub mod error;
pub mod mitsuba;
pub mod obj;
pub mod povray;
pub mod toml_format;

use glam::Vec3;

use crate::accel::Aggregate;
use crate::camera::Camera;
use crate::lights::{EmitterHit, Light, LightSampler};
use crate::materials::Material;
use crate::math::Transform;
use crate::radiance::{Radiance, Rgb};

pub use description::{RenderSettings, SceneDescription};
pub use error::SceneError;

/// One object of the scene as the integrators see it: what its primitives are made of.
#[derive(Clone, Debug, PartialEq)]
pub struct ObjectInstance {
    /// Name for diagnostics (`sphere #2` when the scene gave none).
    pub name: String,
    /// Index into [`Scene::materials`].
    pub material: u32,
    /// Whether the object blocks shadow rays.
    pub casts_shadows: bool,
    /// The object's transform; textures are evaluated in its object space.
    pub transform: Transform,
    /// Whether `transform` is the identity (checked once, at build time).
    pub transform_is_identity: bool,
}

impl ObjectInstance {
    /// World point to the object space its textures use.
    #[inline]
    #[must_use]
    pub fn texture_point(&self, world_point: Vec3) -> Vec3 {
        if self.transform_is_identity {
            world_point
        } else {
            self.transform.point_to_object_f32(world_point)
        }
    }
}

/// A scene ready to render: primitives in an acceleration structure, their objects, materials and lights.
#[derive(Debug)]
pub struct Scene {
    /// All primitives and their BVH.
    pub aggregate: Aggregate,
    /// For each primitive, its index into `objects`.
    pub primitive_objects: Vec<u32>,
    /// For each primitive, whether it blocks shadow rays (a compact copy of its object's flag, read by
    /// every shadow ray).
    pub primitive_casts_shadows: Vec<bool>,
    /// For each primitive, whether its material reads the surface parameterisation
    /// ([`Material::reads_surface_parameters`]), which [`Scene::surface_at`] computes only then.
    pub primitive_reads_surface_parameters: Vec<bool>,
    /// Objects.
    pub objects: Vec<ObjectInstance>,
    /// Materials.
    pub materials: Vec<Material>,
    /// For each material, its BSDF built once where it is the same at every point and wavelength
    /// ([`Material::uniform_bsdf`]), so path vertices borrow it instead of building it.
    pub material_bsdfs: Vec<Option<crate::bsdf::Bsdf>>,
    /// Material names, parallel to `materials`.
    pub material_names: Vec<String>,
    /// Lights: the description's (point, directional, at most one environment) in their order, then one
    /// [`Light::Area`] per emissive object, in object order.
    pub lights: Vec<Light>,
    /// For each primitive, the index into `lights` of the area light it belongs to.
    pub emitter_of_primitive: Vec<Option<u32>>,
    /// Index into `lights` of the environment light (constant or map), if there is one.
    pub environment_light: Option<u32>,
    /// How next-event estimation chooses a light: uniformly, as Mitsuba 3 (see [`LightSampler`]).
    pub light_sampler: LightSampler,
    /// The camera.
    pub camera: Camera,
    /// Radiance of rays that hit nothing when there is no environment light (the ray tree's background).
    pub background: Rgb,
    /// Global ambient light for classic materials (POV-Ray's `ambient_light`).
    pub ambient_light: Rgb,
    /// Render settings.
    pub settings: RenderSettings,
    /// Whether some shadow caster lets light through (filtered shadows need the slower shadow query).
    pub has_transmitting_shadow_casters: bool,
    /// Whether any object casts shadows at all: when none does, no shadow ray is spawned.
    pub has_shadow_casters: bool,
    /// For each primitive, whether it casts shadows and may let light through them
    /// ([`Material::may_transmit_shadows`]): a shadow ray first asks whether any opaque caster blocks it, and
    /// walks through these only when none does.
    pub primitive_transmits_shadows: Vec<bool>,
    /// Objects whose material spawns transmitted rays ([`Material::spawns_transmission`]): with fewer than
    /// two, no hit can be on two coincident transmitting surfaces, and the ray tree skips that query.
    pub transmitting_objects: usize,
    /// The file the scene came from.
    pub source: String,
}

impl Scene {
    /// The object a primitive belongs to.
    #[inline]
    #[must_use]
    pub fn object_of(&self, primitive: u32) -> &ObjectInstance {
        &self.objects[self.primitive_objects[primitive as usize] as usize]
    }

    /// The surface at a primitive's accepted candidate, as its material needs it: with the
    /// parameterisation (uv, dpdu) for materials that read it, without for the rest
    /// ([`Shape::surface_geometry`](crate::shapes::Shape::surface_geometry): no `atan2`/`hypot` for a sphere,
    /// no uv interpolation for a triangle).
    #[inline]
    #[must_use]
    pub fn surface_at(
        &self,
        primitive: u32,
        ray: &crate::math::Ray,
        candidate: &crate::shapes::Candidate,
    ) -> crate::shapes::SurfaceHit {
        let shape = &self.aggregate.shapes[primitive as usize];
        if self.primitive_reads_surface_parameters[primitive as usize] {
            shape.surface(ray, candidate)
        } else {
            shape.surface_geometry(ray, candidate)
        }
    }

    /// Radiance seen along an escaping ray's unit `direction`: the environment light's when there is one,
    /// the background otherwise.
    #[inline]
    #[must_use]
    pub fn escaped_radiance(&self, direction: Vec3) -> Rgb {
        match self.environment_light {
            Some(index) => self.lights[index as usize].environment_radiance(direction),
            None => self.background,
        }
    }

    /// Light of colour `rgb` emitted by `lights[light]`, in the radiance variant: the colour itself in RGB
    /// mode; in spectral mode the light's measured spectrum (scaled as `rgb` is) when it has one, else
    /// the colour upsampled as an illuminant ([`Radiance::from_emission`]).
    #[inline]
    #[must_use]
    pub fn emission<R: Radiance>(&self, light: u32, rgb: Rgb, wavelengths: &R::Wavelengths) -> R {
        R::from_emission(
            rgb,
            || self.lights[light as usize].measured_spectrum(),
            wavelengths,
        )
    }

    /// [`Self::escaped_radiance`] in the radiance variant (the environment's measured spectrum in
    /// spectral mode, when it has one).
    #[inline]
    #[must_use]
    pub fn escaped<R: Radiance>(&self, direction: Vec3, wavelengths: &R::Wavelengths) -> R {
        match self.environment_light {
            Some(index) => self.emission(
                index,
                self.lights[index as usize].environment_radiance(direction),
                wavelengths,
            ),
            None => R::from_rgb_illuminant(self.background, wavelengths),
        }
    }

    /// The area light of `primitive`, if it emits, with its index into `lights`.
    #[inline]
    #[must_use]
    pub fn emitter_of(&self, primitive: u32) -> Option<(u32, &Light)> {
        let index = self.emitter_of_primitive[primitive as usize]?;
        Some((index, &self.lights[index as usize]))
    }

    /// Radiance emitted toward `wo` (unit, away from the surface) by the point `point` with unit geometric
    /// normal `normal` of `primitive`, and the [`EmitterHit`] to give [`Light::pdf_li`]; `None` when the
    /// primitive is not an emitter.
    #[inline]
    #[must_use]
    pub fn emitted(
        &self,
        primitive: u32,
        point: Vec3,
        normal: Vec3,
        wo: Vec3,
    ) -> Option<(u32, Rgb, EmitterHit)> {
        let (index, light) = self.emitter_of(primitive)?;
        Some((
            index,
            light.radiance_leaving(normal, wo),
            EmitterHit {
                primitive,
                point,
                normal,
            },
        ))
    }
}

/// Reads a scene file of any supported format, chosen by its extension.
pub fn load_description(path: &std::path::Path) -> Result<SceneDescription, SceneError> {
    match path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .as_deref()
    {
        Some("toml") => toml_format::load_file(path),
        Some("pov") => povray::load_file(path),
        Some("xml") => mitsuba::load_file(path),
        other => Err(SceneError::Scene {
            path: path.to_owned(),
            message: format!(
                "unsupported scene format {}: expected a .toml, .pov or .xml (Mitsuba 3) scene",
                other.map_or_else(|| "(no extension)".to_owned(), |e| format!("'.{e}'"))
            ),
        }),
    }
}
