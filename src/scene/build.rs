//! Turning a scene description into a renderable [`Scene`]: transforms baked into primitives, the BVH
//! built, and the flags the integrators use to skip work a scene does not need.

use super::description::{SceneDescription, ShapeDescription};
use super::error::SceneError;
use super::{ObjectInstance, Scene};
use crate::accel::{Aggregate, Traversal};
use crate::camera::Camera;
use crate::materials::Material;
use crate::shapes::{Cuboid, Plane, Shape, Sphere, Triangle};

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
    let mut shapes = Vec::new();
    let mut primitive_objects = Vec::new();
    let mut objects = Vec::new();
    let mut kind_counts = std::collections::HashMap::<&str, usize>::new();
    for object in &description.objects {
        let object_index = objects.len() as u32;
        let transform = &object.transform;
        let kind = match &object.shape {
            ShapeDescription::Sphere { center, radius } => {
                shapes.push(Shape::Sphere(Sphere::new(*center, *radius, transform)));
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
            ShapeDescription::Disc { .. }
            | ShapeDescription::Cylinder { .. }
            | ShapeDescription::Cone { .. } => {
                return Err(SceneError::Scene {
                    path: description.source.clone(),
                    message: "discs, cylinders and cones are not renderable yet".to_owned(),
                });
            }
            ShapeDescription::Mesh { triangles } => {
                for triangle in triangles {
                    let world = if transform.is_identity() {
                        triangle.clone()
                    } else {
                        Triangle {
                            vertices: triangle.vertices.map(|v| transform.point_to_world_f32(v)),
                            normals: triangle.normals.map(|ns| {
                                ns.map(|n| transform.normal_to_world(n.as_dvec3()).as_vec3())
                            }),
                            uvs: triangle.uvs,
                        }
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
    let material_names = description
        .materials
        .iter()
        .map(|(n, _)| n.clone())
        .collect();
    let has_transmitting_shadow_casters = objects
        .iter()
        .any(|o| o.casts_shadows && materials[o.material as usize].may_transmit_shadows());
    let primitive_casts_shadows = primitive_objects
        .iter()
        .map(|&o| objects[o as usize].casts_shadows)
        .collect();
    Ok(Scene {
        aggregate: Aggregate::new(shapes, traversal),
        primitive_objects,
        primitive_casts_shadows,
        objects,
        materials,
        material_names,
        lights: description.lights.clone(),
        camera,
        background: description.background,
        ambient_light: description.ambient_light,
        settings,
        has_transmitting_shadow_casters,
        source: description.source.display().to_string(),
    })
}
