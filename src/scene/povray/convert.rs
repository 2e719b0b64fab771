//! From what a POV-Ray file states to prism's format-neutral [`SceneDescription`]: POV-Ray's left-handed
//! world becomes prism's right-handed one by negating z, in world and in object space alike (an object
//! with POV-Ray transform `W` gets mirrored parameters and the transform `flip·W·flip`; its texture map
//! follows); the camera follows
//! POV-Ray's `Camera::Init` order (angle, then look_at keeping the vectors' lengths, then transforms);
//! unions are flattened, their texture and interior inherited by children that have none; every object
//! gets its own classic material (POV-Ray textures are per object).

use std::path::Path;

use glam::{DAffine3, DVec3};

use super::parser::{Parsed, Parser};
use super::statements::PovScene;
use super::textures::rgb_of;
use super::values::{InteriorSpec, ObjectShape, PatternSpec, PovObject, TextureSpec, Vector};
use crate::camera::FovAxis;
use crate::lights::{Attenuation, DirectionalLight, Light, PointLight};
use crate::materials::dispersion::Dispersion;
use crate::materials::{
    ClassicMaterial, Interior, InteriorAttenuation, Material, SurfaceColor, Texture,
};
use crate::math::Transform;
use crate::radiance::Rgb;
use crate::scene::description::{
    CameraDescription, ObjectDescription, RenderSettings, SceneDescription, ShapeDescription,
};
use crate::scene::error::line_and_column;

/// POV-Ray's default image size (its built-in `Width`/`Height`).
pub const DEFAULT_WIDTH: u32 = 320;
/// See [`DEFAULT_WIDTH`].
pub const DEFAULT_HEIGHT: u32 = 240;

/// The reflection z ↦ −z from POV-Ray's left-handed world to prism's right-handed one.
fn right_handed_from_povray() -> Transform {
    Transform {
        world_from_object: DAffine3::from_scale(DVec3::new(1.0, 1.0, -1.0)),
        object_from_world: DAffine3::from_scale(DVec3::new(1.0, 1.0, -1.0)),
    }
}

/// A point or direction in prism's world.
fn flip(v: DVec3) -> DVec3 {
    DVec3::new(v.x, v.y, -v.z)
}

/// The same shape in mirrored (z-negated) object coordinates. Objects keep a mirrored copy of POV-Ray's
/// object space, so an object whose POV-Ray transform is `W` gets prism's transform `flip·W·flip`: the
/// identity stays the identity (and its fast paths) and export followed by import is exact.
#[must_use]
pub fn mirror_shape(shape: &ShapeDescription) -> ShapeDescription {
    let m = flip;
    match shape {
        ShapeDescription::Sphere {
            center,
            radius,
            inward,
        } => ShapeDescription::Sphere {
            center: m(*center),
            radius: *radius,
            inward: *inward,
        },
        ShapeDescription::Plane { normal, offset } => ShapeDescription::Plane {
            normal: m(*normal),
            offset: *offset,
        },
        ShapeDescription::Box { corner_a, corner_b } => ShapeDescription::Box {
            corner_a: m(*corner_a),
            corner_b: m(*corner_b),
        },
        ShapeDescription::Disc {
            center,
            normal,
            radius,
            hole_radius,
        } => ShapeDescription::Disc {
            center: m(*center),
            normal: m(*normal),
            radius: *radius,
            hole_radius: *hole_radius,
        },
        ShapeDescription::Cylinder {
            base,
            cap,
            radius,
            open,
        } => ShapeDescription::Cylinder {
            base: m(*base),
            cap: m(*cap),
            radius: *radius,
            open: *open,
        },
        ShapeDescription::Cone {
            base,
            base_radius,
            cap,
            cap_radius,
            open,
        } => ShapeDescription::Cone {
            base: m(*base),
            base_radius: *base_radius,
            cap: m(*cap),
            cap_radius: *cap_radius,
            open: *open,
        },
        ShapeDescription::Mesh { triangles } => {
            let m32 = |v: glam::Vec3| glam::Vec3::new(v.x, v.y, -v.z);
            ShapeDescription::Mesh {
                triangles: triangles
                    .iter()
                    .map(|t| {
                        crate::shapes::Triangle::new(
                            t.vertices().map(m32),
                            t.normals().map(|ns| ns.map(m32)),
                            t.uvs,
                        )
                    })
                    .collect(),
            }
        }
    }
}

/// Text positions for object names.
struct Naming<'a> {
    text: &'a str,
}

impl Naming<'_> {
    fn name(&self, kind: &str, offset: usize) -> String {
        let (line, column) = line_and_column(self.text, offset);
        format!("{kind} at {line}:{column}")
    }
}

impl Parser<'_> {
    /// Converts the parsed file.
    pub fn convert(
        &mut self,
        scene: PovScene,
        path: &Path,
        text: &str,
    ) -> Parsed<SceneDescription> {
        let camera = self.convert_camera(scene.camera.clone().unwrap_or_default())?;
        let settings = RenderSettings {
            width: DEFAULT_WIDTH,
            height: DEFAULT_HEIGHT,
            max_depth: scene.max_trace_level.map_or(5, |l| l as u32),
            cutoff: scene.adc_bailout.map_or(1.0 / 255.0, |a| a as f32),
            ..RenderSettings::default()
        };
        let mut materials = Vec::new();
        let mut objects = Vec::new();
        let naming = Naming { text };
        for object in scene.objects {
            flatten(
                object,
                None,
                None,
                false,
                &naming,
                &mut materials,
                &mut objects,
            );
        }
        let mut lights = Vec::new();
        for light in &scene.lights {
            let attenuation = if light.fade_power > 0.0 && light.fade_distance > 1e-10 {
                Attenuation::Fade {
                    distance: light.fade_distance as f32,
                    power: light.fade_power as f32,
                }
            } else {
                Attenuation::NONE
            };
            let color = rgb_of(&light.color);
            if light.parallel {
                let Some(direction) = (light.point_at - light.location).try_normalize() else {
                    return self.error_at(
                        light.offset,
                        "a parallel light's point_at must differ from its location",
                    );
                };
                lights.push(Light::Directional(DirectionalLight {
                    direction: flip(direction).as_vec3(),
                    irradiance: color.into(),
                    casts_shadows: !light.shadowless,
                    emitting_plane_point: Some(flip(light.location).as_vec3()),
                    attenuation,
                }));
            } else {
                lights.push(Light::Point(PointLight {
                    position: flip(light.location).as_vec3(),
                    intensity: color.into(),
                    attenuation,
                    casts_shadows: !light.shadowless,
                }));
            }
        }
        // Without alpha output POV-Ray composites the background over black.
        let background = scene
            .background
            .map_or(Rgb::BLACK, |c| rgb_of(&c) * (1.0 - c.components[4] as f32));
        Ok(SceneDescription {
            source: path.to_owned(),
            camera,
            settings,
            background,
            ambient_light: scene.ambient_light.as_ref().map_or(Rgb::WHITE, rgb_of),
            materials,
            objects,
            lights,
            warnings: std::mem::take(&mut self.warnings),
        })
    }

    /// POV-Ray's camera vectors → prism's look-at camera with a horizontal field of view and the image-plane
    /// aspect of `right`/`up`.
    fn convert_camera(&mut self, c: super::values::CameraSpec) -> Parsed<CameraDescription> {
        let offset = c.offset;
        let mut direction = c.direction;
        let mut right = c.right;
        let mut up = c.up;
        if !(direction.length() > 0.0 && right.length() > 0.0 && up.length() > 0.0) {
            return self.error_at(
                offset,
                "the camera's direction, right and up vectors must be non-zero",
            );
        }
        if let Some(angle) = c.angle {
            direction =
                direction.normalize() * (0.5 * right.length()) / (0.5 * angle.to_radians()).tan();
        }
        if let Some(look_at) = c.look_at {
            let (dl, ul, rl) = (direction.length(), up.length(), right.length());
            let handedness = up.cross(direction).dot(right);
            let Some(d) = (look_at - c.location).try_normalize() else {
                return self.error_at(offset, "the camera's look_at equals its location");
            };
            direction = d;
            match c.sky.cross(direction).try_normalize() {
                Some(r) => right = r,
                None => {
                    self.warn_at(offset, "the camera looks along its sky vector; the previous right vector is kept, as POV-Ray does");
                    right = right.normalize();
                }
            }
            up = direction.cross(right);
            direction *= dl;
            right *= if handedness > 0.0 { rl } else { -rl };
            up *= ul;
        }
        let t = &c.transform;
        let location = flip(t.point_to_world(c.location));
        let direction = flip(t.vector_to_world(direction));
        let right = flip(t.vector_to_world(right));
        let up = flip(t.vector_to_world(up));
        let (d, r, u) = (direction.normalize(), right.normalize(), up.normalize());
        if d.dot(r).abs() > 1e-6 || d.dot(u).abs() > 1e-6 || r.dot(u).abs() > 1e-6 {
            return self.error_at(offset, "the camera's direction, right and up vectors must be perpendicular (skewed cameras are not supported)");
        }
        if d.cross(u).dot(r) < 0.0 {
            return self.error_at(offset, "the camera's right vector points left of its up and direction (a mirrored, right-handed image), which prism does not support");
        }
        let fov_degrees = 2.0
            * (0.5 * right.length() / direction.length())
                .atan()
                .to_degrees();
        let aspect = (right.length() / up.length()) as f32;
        if !(fov_degrees as f32 > 0.0
            && (fov_degrees as f32) < 180.0
            && aspect.is_finite()
            && aspect > 0.0)
        {
            return self.error_at(offset, "the camera's field of view must lie strictly between 0° and 180° (in single precision) with a finite aspect ratio");
        }
        Ok(CameraDescription {
            position: location.as_vec3(),
            look_at: (location + d).as_vec3(),
            up: u.as_vec3(),
            fov_degrees: fov_degrees as f32,
            fov_axis: FovAxis::Horizontal,
            image_plane_aspect: Some(aspect),
            clip: None,
        })
    }
}

/// Appends the leaves of `object` with their materials.
fn flatten(
    object: PovObject,
    inherited_texture: Option<&TextureSpec>,
    inherited_interior: Option<&InteriorSpec>,
    inherited_no_shadow: bool,
    naming: &Naming<'_>,
    materials: &mut Vec<(String, Material)>,
    objects: &mut Vec<ObjectDescription>,
) {
    let texture = object.texture.as_ref().or(inherited_texture);
    let interior = object.interior.as_ref().or(inherited_interior);
    let no_shadow = object.no_shadow || inherited_no_shadow;
    let (shape, kind) = match object.shape {
        ObjectShape::Union(children) => {
            for child in children {
                flatten(
                    child, texture, interior, no_shadow, naming, materials, objects,
                );
            }
            return;
        }
        ObjectShape::Mesh(triangles) => {
            let kind = if triangles.len() == 1 {
                "triangle"
            } else {
                "mesh"
            };
            (ShapeDescription::Mesh { triangles }, kind)
        }
        ObjectShape::Primitive(shape) => {
            let kind = match &shape {
                ShapeDescription::Sphere { .. } => "sphere",
                ShapeDescription::Plane { .. } => "plane",
                ShapeDescription::Box { .. } => "box",
                ShapeDescription::Disc { .. } => "disc",
                ShapeDescription::Cylinder { .. } => "cylinder",
                ShapeDescription::Cone { .. } => "cone",
                ShapeDescription::Mesh { .. } => "mesh",
            };
            let shape = match shape {
                ShapeDescription::Plane { normal, offset } if object.inverse => {
                    ShapeDescription::Plane {
                        normal: -normal,
                        offset: -offset,
                    }
                }
                other => other,
            };
            (shape, kind)
        }
    };
    let name = naming.name(kind, object.offset);
    let mirror = right_handed_from_povray();
    // prism's object space is the mirror image of POV-Ray's (see `mirror_shape`).
    let object_from_prism_object = &mirror;
    let material = classic_material(
        texture,
        interior,
        &object.world_from_object.after(object_from_prism_object),
    );
    materials.push((name.clone(), Material::Classic(material)));
    objects.push(ObjectDescription {
        name: Some(name),
        shape: mirror_shape(&shape),
        material: materials.len() - 1,
        transform: mirror.after(&object.world_from_object).after(&mirror),
        casts_shadows: !no_shadow,
        emission: None,
    });
}

/// The classic material of one object: its texture's finish, its pigment seen from object space, and its
/// interior. An object without a texture is black with the default finish, as in POV-Ray.
fn classic_material(
    texture: Option<&TextureSpec>,
    interior: Option<&InteriorSpec>,
    world_from_object: &Transform,
) -> ClassicMaterial {
    let default_texture = TextureSpec::default();
    let texture = texture.unwrap_or(&default_texture);
    let pattern_from_object = texture
        .pigment
        .world_from_pattern
        .inverse()
        .after(world_from_object);
    let pattern_from_object =
        (!pattern_from_object.is_identity()).then(|| Box::new(pattern_from_object));
    let surface = |c: &Vector| SurfaceColor {
        rgb: rgb_of(c),
        filter: c.components[3] as f32,
        transmit: c.components[4] as f32,
    };
    let pigment = match &texture.pigment.pattern {
        PatternSpec::Solid(c) => Texture::Solid(surface(c)),
        PatternSpec::Checker(even, odd) => Texture::Checker {
            even: surface(even),
            odd: surface(odd),
            pattern_from_object,
        },
    };
    let interior = interior.map_or_else(Interior::default, |i| Interior {
        ior: i.ior as f32,
        attenuation: if i.fade_distance > 1e-10 {
            ClassicMaterial::fade_attenuation(
                i.fade_distance as f32,
                i.fade_power as f32,
                rgb_of(&i.fade_color),
            )
        } else {
            InteriorAttenuation::None
        },
        // POV-Ray's ratio (1: none), which the spectral transport follows per wavelength.
        dispersion: (i.dispersion != 1.0).then_some(Dispersion::PovRayRatio(i.dispersion as f32)),
        dispersion_samples: i.dispersion_samples as u32,
    });
    ClassicMaterial {
        pigment,
        interior,
        ..texture.finish.clone()
    }
}
