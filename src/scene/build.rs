//! Turning a scene description into a renderable [`Scene`]: transforms baked into primitives, the BVH
//! built, and the flags the integrators use to skip work a scene does not need.

use super::description::{SceneDescription, ShapeDescription};
use super::error::SceneError;
use super::{ObjectInstance, Scene};
use crate::accel::{Aggregate, Traversal};
use crate::camera::Camera;
use crate::lights::{AreaLight, Light, LightSampler};
use crate::materials::Material;
use crate::shapes::{Cone, Cuboid, Cylinder, Disc, Plane, Shape, Sphere, Triangle};

/// Builds the scene with the given traversal mode.
pub fn build(description: &SceneDescription, traversal: Traversal) -> Result<Scene, SceneError> {
    let settings = description.settings.clone();
    let c = &description.camera;
    let mut camera = Camera::look_at(c.position, c.look_at, c.up, c.fov_degrees, c.fov_axis, settings.width, settings.height)
        .ok_or_else(|| SceneError::Scene {
            path: description.source.clone(),
            message: "the camera is degenerate (look_at equals position, up parallel to the view, or fov not in (0, 180))".to_owned(),
        })?;
    if let Some(aspect) = c.image_plane_aspect {
        camera.set_image_plane_aspect(aspect, c.fov_axis);
    }
    if let Some((near, far)) = c.clip {
        camera.set_clip_planes(near, far);
    }
    let mut shapes = Vec::new();
    let mut primitive_objects = Vec::new();
    let mut objects = Vec::new();
    let mut kind_counts = std::collections::HashMap::<&str, usize>::new();
    // The primitive range of every emissive object, for its area light.
    let mut emitters = Vec::new();
    let object_label = |index: u32, name: &Option<String>| {
        name.as_ref()
            .map_or_else(|| format!("#{}: ", index + 1), |n| format!("'{n}': "))
    };
    for object in &description.objects {
        let object_index = objects.len() as u32;
        let transform = &object.transform;
        let first_primitive = shapes.len() as u32;
        if let Some(problem) = object.emission_problem() {
            return Err(SceneError::Scene {
                path: description.source.clone(),
                message: format!(
                    "object {}{problem}",
                    object_label(object_index, &object.name)
                ),
            });
        }
        // Front-ends validate as they read; this catches a description from anywhere else.
        if let Some(problem) = object.shape.problem() {
            return Err(SceneError::Scene {
                path: description.source.clone(),
                message: format!(
                    "object {}{problem}",
                    object_label(object_index, &object.name)
                ),
            });
        }
        let kind = match &object.shape {
            ShapeDescription::Sphere {
                center,
                radius,
                inward,
            } => {
                let sphere = Sphere::new(*center, *radius, transform);
                shapes.push(Shape::Sphere(if *inward {
                    sphere.with_inward_normals()
                } else {
                    sphere
                }));
                primitive_objects.push(object_index);
                "sphere"
            }
            ShapeDescription::Plane { normal, offset } => {
                shapes.push(Shape::Plane(Plane::new(*normal, *offset, transform)));
                primitive_objects.push(object_index);
                "plane"
            }
            ShapeDescription::Box { corner_a, corner_b } => {
                shapes.push(Shape::Cuboid(Cuboid::new(*corner_a, *corner_b, transform)));
                primitive_objects.push(object_index);
                "box"
            }
            ShapeDescription::Disc {
                center,
                normal,
                radius,
                hole_radius,
            } => {
                shapes.push(Shape::Disc(Disc::new(
                    *center,
                    *normal,
                    *radius,
                    *hole_radius,
                    transform,
                )));
                primitive_objects.push(object_index);
                "disc"
            }
            ShapeDescription::Cylinder {
                base,
                cap,
                radius,
                open,
            } => {
                shapes.push(Shape::Cylinder(Cylinder::new(
                    *base, *cap, *radius, *open, transform,
                )));
                primitive_objects.push(object_index);
                "cylinder"
            }
            ShapeDescription::Cone {
                base,
                base_radius,
                cap,
                cap_radius,
                open,
            } => {
                shapes.push(Shape::Cone(Cone::new(
                    *base,
                    *base_radius,
                    *cap,
                    *cap_radius,
                    *open,
                    transform,
                )));
                primitive_objects.push(object_index);
                "cone"
            }
            ShapeDescription::Mesh { triangles } => {
                for triangle in triangles {
                    let world = if transform.is_identity() {
                        triangle.clone()
                    } else {
                        Triangle::new(
                            triangle.vertices().map(|v| transform.point_to_world_f32(v)),
                            triangle.normals().map(|ns| {
                                ns.map(|n| transform.normal_to_world(n.as_dvec3()).as_vec3())
                            }),
                            triangle.uvs,
                        )
                    };
                    // Transforms can collapse a triangle in single precision; such triangles are invisible.
                    if world.is_degenerate() {
                        continue;
                    }
                    shapes.push(Shape::Triangle(world));
                    primitive_objects.push(object_index);
                }
                if triangles.len() == 1 {
                    "triangle"
                } else {
                    "mesh"
                }
            }
        };
        if let Some(radiance) = &object.emission {
            emitters.push((
                object_index,
                radiance.clone(),
                first_primitive..shapes.len() as u32,
            ));
        }
        let count = kind_counts.entry(kind).or_insert(0);
        *count += 1;
        objects.push(ObjectInstance {
            name: object
                .name
                .clone()
                .unwrap_or_else(|| format!("{kind} #{count}")),
            material: object.material as u32,
            casts_shadows: object.casts_shadows,
            transform: *transform,
            transform_is_identity: transform.is_identity(),
        });
    }
    let materials: Vec<Material> = description
        .materials
        .iter()
        .map(|(_, m)| m.clone())
        .collect();
    let material_bsdfs = materials.iter().map(Material::uniform_bsdf).collect();
    let material_names = description
        .materials
        .iter()
        .map(|(n, _)| n.clone())
        .collect();
    let has_transmitting_shadow_casters = objects
        .iter()
        .any(|o| o.casts_shadows && materials[o.material as usize].may_transmit_shadows());
    let has_shadow_casters = objects.iter().any(|o| o.casts_shadows);
    let primitive_casts_shadows = primitive_objects
        .iter()
        .map(|&o| objects[o as usize].casts_shadows)
        .collect();
    let primitive_reads_surface_parameters = primitive_objects
        .iter()
        .map(|&o| materials[objects[o as usize].material as usize].reads_surface_parameters())
        .collect();
    let primitive_transmits_shadows = primitive_objects
        .iter()
        .map(|&o| {
            let object = &objects[o as usize];
            object.casts_shadows && materials[object.material as usize].may_transmit_shadows()
        })
        .collect();
    let transmitting_objects = objects
        .iter()
        .filter(|o| materials[o.material as usize].spawns_transmission())
        .count();
    let scene_error = |message: String| SceneError::Scene {
        path: description.source.clone(),
        message,
    };
    let mut lights = description.lights.clone();
    let mut environment_light = None;
    for (index, light) in lights.iter().enumerate() {
        match light {
            Light::Area(_) => {
                return Err(scene_error(
                    "area lights come from an object's emission, not from the list of lights"
                        .to_owned(),
                ));
            }
            Light::Constant(_) | Light::EnvironmentMap(_) => {
                if environment_light.is_some() {
                    return Err(scene_error(
                        "a scene can have at most one environment light (constant or map), as in Mitsuba"
                            .to_owned(),
                    ));
                }
                environment_light = Some(index as u32);
            }
            Light::Point(_) | Light::Directional(_) => {}
        }
    }
    let mut emitter_of_primitive = vec![None; shapes.len()];
    for (object_index, radiance, primitives) in emitters {
        let light = AreaLight::new(radiance, object_index, primitives.clone(), &shapes).map_err(
            |problem| {
                scene_error(format!(
                    "object {}{problem}",
                    object_label(
                        object_index,
                        &description.objects[object_index as usize].name
                    )
                ))
            },
        )?;
        let light_index = lights.len() as u32;
        for primitive in primitives {
            emitter_of_primitive[primitive as usize] = Some(light_index);
        }
        lights.push(Light::Area(light));
    }
    let light_sampler = LightSampler::uniform(lights.len());
    // A far clip plane beyond every shape cuts nothing (Mitsuba's default 10⁴ in nearly every scene):
    // camera rays then keep the unbounded query. Exact: a point at distance d from the camera lies at most
    // d in front of it.
    if camera.clips_far() {
        let farthest = shapes.iter().try_fold(0.0f32, |farthest, shape| {
            let bounds = shape.bounds()?;
            let corner = (bounds.min - camera.position)
                .abs()
                .max((bounds.max - camera.position).abs());
            Some(farthest.max(corner.length()))
        });
        if farthest.is_some_and(|d| d < camera.far_clip) {
            camera.far_clip_cuts_nothing();
        }
    }
    Ok(Scene {
        aggregate: Aggregate::new(shapes, traversal),
        primitive_objects,
        primitive_casts_shadows,
        primitive_reads_surface_parameters,
        objects,
        materials,
        material_bsdfs,
        material_names,
        lights,
        emitter_of_primitive,
        environment_light,
        light_sampler,
        camera,
        background: description.background,
        ambient_light: description.ambient_light,
        settings,
        has_transmitting_shadow_casters,
        has_shadow_casters,
        primitive_transmits_shadows,
        transmitting_objects,
        source: description.source.display().to_string(),
    })
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use glam::DVec3;

    use super::*;
    use crate::radiance::Rgb;
    use crate::scene::toml_format;

    const SCENE: &str = r#"
[camera]
position = [0, 0, 5]
look_at = [0, 0, 0]

[material.white.lambertian]
albedo = { color = 0.5 }

[[disc]]
center = [0, 0, 0]
normal = [0, 0, 1]
radius = 1
material = "white"

[[cylinder]]
base = [0, 0, 0]
cap = [0, 1, 0]
radius = 0.5
material = "white"

[[cone]]
base = [0, 0, 0]
base_radius = 1
cap = [0, 1, 0]
cap_radius = 0
material = "white"
"#;

    fn description() -> SceneDescription {
        toml_format::parse(SCENE, Path::new("scene.toml")).expect("valid scene")
    }

    #[test]
    fn quadrics_become_bounded_shapes() {
        let scene = build(&description(), Traversal::BruteForce).expect("builds");
        let names: Vec<&str> = scene.objects.iter().map(|o| o.name.as_str()).collect();
        assert_eq!(names, ["disc #1", "cylinder #1", "cone #1"]);
        for shape in &scene.aggregate.shapes {
            assert!(shape.bounds().is_some(), "{}", shape.kind_name());
        }
    }

    #[test]
    fn degenerate_descriptions_from_any_front_end_are_rejected() {
        let bad = [
            ShapeDescription::Disc {
                center: DVec3::new(0.0, f64::NAN, 0.0),
                normal: DVec3::Z,
                radius: 1.0,
                hole_radius: 0.0,
            },
            ShapeDescription::Disc {
                center: DVec3::ZERO,
                normal: DVec3::ZERO,
                radius: 1.0,
                hole_radius: 0.0,
            },
            ShapeDescription::Disc {
                center: DVec3::ZERO,
                normal: DVec3::Z,
                radius: 1.0,
                hole_radius: 2.0,
            },
            ShapeDescription::Cylinder {
                base: DVec3::ONE,
                cap: DVec3::ONE,
                radius: 1.0,
                open: false,
            },
            ShapeDescription::Cylinder {
                base: DVec3::ZERO,
                cap: DVec3::ONE,
                radius: f64::NAN,
                open: true,
            },
            ShapeDescription::Cylinder {
                base: DVec3::ZERO,
                cap: DVec3::splat(f64::INFINITY),
                radius: 1.0,
                open: false,
            },
            ShapeDescription::Cone {
                base: DVec3::ZERO,
                base_radius: 0.0,
                cap: DVec3::Y,
                cap_radius: 0.0,
                open: false,
            },
            ShapeDescription::Cone {
                base: DVec3::ZERO,
                base_radius: -1.0,
                cap: DVec3::Y,
                cap_radius: 1.0,
                open: false,
            },
        ];
        for shape in bad {
            let mut description = description();
            description.objects[1].shape = shape.clone();
            match build(&description, Traversal::BruteForce) {
                Err(SceneError::Scene { message, .. }) => {
                    assert!(message.starts_with("object #2: "), "{message}")
                }
                other => panic!("{shape:?} was accepted: {:?}", other.map(|_| ())),
            }
        }
        // Equal cone radii are a cylinder, not an error.
        let mut description = description();
        description.objects[2].shape = ShapeDescription::Cone {
            base: DVec3::ZERO,
            base_radius: 0.5,
            cap: DVec3::Y,
            cap_radius: 0.5,
            open: true,
        };
        assert!(build(&description, Traversal::BruteForce).is_ok());
    }

    const EMITTERS: &str = r#"
[camera]
position = [0, 0, 5]
look_at = [0, 0, 0]

[material.white.lambertian]
albedo = { color = 0.5 }

[[plane]]
normal = [0, 1, 0]
offset = -1
material = "white"

[[sphere]]
center = [0, 0, 0]
radius = 0.5
material = "white"
emission = [4, 3, 2]

[[box]]
min = [1, 0, 0]
max = [2, 1, 1]
material = "white"
emission = 1

[[point_light]]
position = [0, 3, 0]

[environment]
radiance = [0.1, 0.2, 0.3]
"#;

    #[test]
    fn emissive_objects_become_area_lights_on_their_primitives() {
        let description = toml_format::parse(EMITTERS, Path::new("emitters.toml")).expect("valid");
        // The TOML front-end lists spheres, then planes, then boxes.
        assert_eq!(
            description.objects[0].emission,
            Some(Rgb::new(4.0, 3.0, 2.0).into())
        );
        let scene = build(&description, Traversal::BruteForce).expect("builds");
        // The description's lights first (point, environment), then one area light per emitter.
        let kinds: Vec<&str> = scene.lights.iter().map(Light::kind_name).collect();
        assert_eq!(
            kinds,
            [
                "point light",
                "constant environment",
                "area light",
                "area light"
            ]
        );
        assert_eq!(scene.environment_light, Some(1));
        assert_eq!(scene.emitter_of_primitive, [Some(2), None, Some(3)]);
        let Light::Area(sphere_light) = &scene.lights[2] else {
            panic!("area light expected")
        };
        assert_eq!(sphere_light.object, 0);
        assert_eq!(sphere_light.primitives, 0..1);
        assert!((sphere_light.area - std::f64::consts::PI).abs() < 1e-9);
        assert_eq!(scene.light_sampler.len(), 4);
        assert_eq!(scene.light_sampler.probability(3), 0.25);
        // Escaping rays see the environment; the sphere emits toward the outside only.
        assert_eq!(
            scene.escaped_radiance(glam::Vec3::X),
            Rgb::new(0.1, 0.2, 0.3)
        );
        let (index, radiance, hit) = scene
            .emitted(
                0,
                glam::Vec3::new(0.0, 0.0, 0.5),
                glam::Vec3::Z,
                glam::Vec3::Z,
            )
            .expect("an emitter");
        assert_eq!(
            (index, radiance, hit.primitive),
            (2, Rgb::new(4.0, 3.0, 2.0), 0)
        );
        let (_, behind, _) = scene
            .emitted(
                0,
                glam::Vec3::new(0.0, 0.0, 0.5),
                glam::Vec3::Z,
                -glam::Vec3::Z,
            )
            .expect("an emitter");
        assert_eq!(behind, Rgb::BLACK);
        assert!(
            scene
                .emitted(1, glam::Vec3::ZERO, glam::Vec3::Y, glam::Vec3::Y)
                .is_none()
        );
        // Without an environment, escaping rays see the background.
        let mut plain = description.clone();
        plain.lights.truncate(1);
        plain.background = Rgb::new(0.5, 0.5, 0.5);
        let scene = build(&plain, Traversal::BruteForce).expect("builds");
        assert_eq!(scene.environment_light, None);
        assert_eq!(
            scene.escaped_radiance(glam::Vec3::X),
            Rgb::new(0.5, 0.5, 0.5)
        );
    }

    #[test]
    fn emitters_and_environments_that_cannot_be_built_are_rejected() {
        let description = toml_format::parse(EMITTERS, Path::new("emitters.toml")).expect("valid");
        let reject = |d: &SceneDescription, expected: &str| match build(d, Traversal::BruteForce) {
            Err(SceneError::Scene { message, .. }) => {
                assert!(message.contains(expected), "{message}")
            }
            other => panic!("accepted: {:?}", other.map(|_| ())),
        };
        // A plane cannot carry an area light (from any front-end).
        let mut plane = description.clone();
        plane.objects[1].emission = Some(Rgb::WHITE.into());
        reject(&plane, "object #2: a plane cannot be an area light");
        let mut negative = description.clone();
        negative.objects[0].emission = Some(Rgb::new(1.0, -1.0, 0.0).into());
        reject(&negative, "emission must be finite and ≥ 0");
        // At most one environment, as in Mitsuba.
        let mut two = description.clone();
        two.lights.push(description.lights[1].clone());
        reject(&two, "at most one environment light");
        // Area lights are made from emission, not listed.
        let mut listed = description.clone();
        let scene = build(&description, Traversal::BruteForce).expect("builds");
        listed.lights.push(scene.lights[2].clone());
        reject(&listed, "area lights come from an object's emission");
    }
}
