//! Scenes: the format-neutral description every front-end produces ([`description`]), the native TOML
//! front-end ([`toml_format`]) with its OBJ loader ([`obj`]), the POV-Ray ([`povray`]) and Mitsuba 3
//! ([`mitsuba`]) front-ends, and the renderable [`Scene`] built from a
//! description ([`build`]).

pub mod build;
pub mod description;
pub mod error;
pub mod mitsuba;
pub mod obj;
pub mod povray;
pub mod toml_format;

use glam::Vec3;

use crate::accel::Aggregate;
use crate::camera::Camera;
use crate::lights::Light;
use crate::materials::Material;
use crate::math::Transform;
use crate::radiance::Rgb;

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
    /// Objects.
    pub objects: Vec<ObjectInstance>,
    /// Materials.
    pub materials: Vec<Material>,
    /// Material names, parallel to `materials`.
    pub material_names: Vec<String>,
    /// Lights.
    pub lights: Vec<Light>,
    /// The camera.
    pub camera: Camera,
    /// Radiance of rays that hit nothing.
    pub background: Rgb,
    /// Global ambient light for classic materials (POV-Ray's `ambient_light`).
    pub ambient_light: Rgb,
    /// Render settings.
    pub settings: RenderSettings,
    /// Whether some shadow caster lets light through (filtered shadows need the slower shadow query).
    pub has_transmitting_shadow_casters: bool,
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
