//! Writes a scene description as an equivalent POV-Ray 3.7 file, the inverse of this front-end:
//! importing the result gives back the same scene (same camera rays, lights, shapes and materials up to
//! decimal round trip of the printed numbers). prism's right-handed world becomes POV-Ray's left-handed
//! one by negating z, and so does each object's own space (shape parameters are mirrored too, and the
//! object matrix is conjugated by the mirror), so that patterns evaluated in object space land where they
//! did. Objects are written with their texture first and one `matrix` after it. Only what POV-Ray's model can express exactly is exported:
//! classic materials (physical ones have no POV-Ray equivalent) and light falloff that POV-Ray's
//! `fade_distance`/`fade_power` reproduces; scenes with area lights (emissive objects) or environment lights
//! are refused.

use std::fmt::Write as _;

use glam::{DAffine3, DVec3, Vec3};
use thiserror::Error;

use crate::camera::FovAxis;
use crate::lights::{Attenuation, Light};
use crate::materials::{ClassicMaterial, InteriorAttenuation, Material, SurfaceColor, Texture};
use crate::math::Transform;
use crate::radiance::Rgb;
use crate::scene::description::{SceneDescription, ShapeDescription};

/// Why a scene cannot be written as POV-Ray.
#[derive(Debug, Error)]
#[error("cannot export to POV-Ray: {0}")]
pub struct ExportError(String);

/// Distance of the emitting plane written for a directional light from infinity (POV-Ray's parallel lights
/// need a location; shadow rays stop there).
const FAR_LIGHT_DISTANCE: f64 = 1.0e6;

/// The POV-Ray text of `scene`.
pub fn to_povray(scene: &SceneDescription) -> Result<String, ExportError> {
    let mut out = String::new();
    let settings = &scene.settings;
    let _ = writeln!(
        out,
        "// Exported by prism {} from {}.\n// Render at the scene's resolution: povray +W{} +H{} (File_Gamma=1.0, +FE for linear EXR).\n",
        env!("CARGO_PKG_VERSION"),
        scene.source.display(),
        settings.width,
        settings.height
    );
    out.push_str("#version 3.7;\n\n");
    let _ = writeln!(
        out,
        "global_settings {{\n  assumed_gamma 1.0\n  max_trace_level {}\n  adc_bailout {:?}\n  ambient_light {}\n}}\n",
        settings.max_depth.clamp(1, 256),
        settings.cutoff,
        rgb(scene.ambient_light)
    );
    let _ = writeln!(out, "background {{ color {} }}\n", rgb(scene.background));
    write_camera(&mut out, scene);
    for light in &scene.lights {
        write_light(&mut out, light)?;
    }
    for object in &scene.objects {
        let (name, material) = &scene.materials[object.material];
        let Material::Classic(material) = material else {
            return Err(ExportError(format!(
                "material '{name}' is a physical material; POV-Ray's classic model has no exact equivalent"
            )));
        };
        if object.emission.is_some() {
            return Err(ExportError(format!(
                "object {} is an area light; POV-Ray's classic model has no exact equivalent",
                object.name.as_deref().unwrap_or("(unnamed)")
            )));
        }
        if let Some(name) = &object.name {
            let _ = writeln!(out, "// {name}");
        }
        write_shape(&mut out, &super::convert::mirror_shape(&object.shape));
        write_material(&mut out, material);
        // Objects are written in mirrored object coordinates q = flip(p), so that POV-Ray's object space is
        // a left-handed copy of prism's and textures land on the same points: world = flip·T·flip·q.
        let povray_from_object = povray_from_prism()
            .after(&object.transform)
            .after(&povray_from_prism());
        if !povray_from_object.is_identity() {
            let _ = writeln!(out, "  {}", matrix(&povray_from_object.world_from_object));
        }
        if !object.casts_shadows {
            out.push_str("  no_shadow\n");
        }
        out.push_str("}\n\n");
    }
    Ok(out)
}

/// z ↦ −z.
fn povray_from_prism() -> Transform {
    let flip = DAffine3::from_scale(DVec3::new(1.0, 1.0, -1.0));
    Transform {
        world_from_object: flip,
        object_from_world: flip,
    }
}

fn flip(v: Vec3) -> DVec3 {
    DVec3::new(f64::from(v.x), f64::from(v.y), -f64::from(v.z))
}

fn vector(v: DVec3) -> String {
    format!("<{:?}, {:?}, {:?}>", v.x, v.y, v.z)
}

fn vector32(v: Vec3) -> String {
    format!("<{:?}, {:?}, {:?}>", v.x, v.y, v.z)
}

fn rgb(c: Rgb) -> String {
    format!("rgb <{:?}, {:?}, {:?}>", c.r, c.g, c.b)
}

fn surface_color(c: &SurfaceColor) -> String {
    format!(
        "rgbft <{:?}, {:?}, {:?}, {:?}, {:?}>",
        c.rgb.r, c.rgb.g, c.rgb.b, c.filter, c.transmit
    )
}

/// POV-Ray's row-vector `matrix` of an affine map.
fn matrix(m: &DAffine3) -> String {
    let (x, y, z, t) = (
        m.matrix3.x_axis,
        m.matrix3.y_axis,
        m.matrix3.z_axis,
        m.translation,
    );
    format!(
        "matrix <{:?}, {:?}, {:?}, {:?}, {:?}, {:?}, {:?}, {:?}, {:?}, {:?}, {:?}, {:?}>",
        x.x, x.y, x.z, y.x, y.y, y.z, z.x, z.y, z.z, t.x, t.y, t.z
    )
}

fn write_camera(out: &mut String, scene: &SceneDescription) {
    let c = &scene.camera;
    let aspect = f64::from(
        c.image_plane_aspect
            .unwrap_or(scene.settings.width as f32 / scene.settings.height as f32),
    );
    let tan_half = (0.5 * f64::from(c.fov_degrees).to_radians()).tan();
    let tan_half_width = match c.fov_axis {
        FovAxis::Horizontal => tan_half,
        FovAxis::Vertical => tan_half * aspect,
    };
    // right = aspect, up = 1, and the direction length that gives the horizontal extent.
    let direction = 0.5 * aspect / tan_half_width;
    let _ = writeln!(
        out,
        "camera {{\n  perspective\n  location {}\n  right x*{:?}\n  up y\n  direction z*{:?}\n  sky {}\n  look_at {}\n}}\n",
        vector(flip(c.position)),
        aspect,
        direction,
        vector(flip(c.up)),
        vector(flip(c.look_at))
    );
}

/// POV-Ray's fade for a polynomial falloff, when one reproduces it: `(colour scale, distance, power)`.
fn fade_of(attenuation: &Attenuation) -> Result<Option<(f32, f32, f32)>, ExportError> {
    match *attenuation {
        Attenuation::Fade { distance, power } => Ok(Some((1.0, distance, power))),
        Attenuation::Polynomial([a0, a1, a2]) if a0 > 0.0 && a1 == 0.0 && a2 == 0.0 => {
            Ok((a0 != 1.0).then_some((1.0 / a0, 0.0, 0.0)))
        }
        // 1/(a0 + a·d^p) = (0.5/a0) · 2/(1 + (d/fd)^p) with fd = (a0/a)^(1/p).
        Attenuation::Polynomial([a0, a1, 0.0]) if a0 > 0.0 && a1 > 0.0 => {
            Ok(Some((0.5 / a0, a0 / a1, 1.0)))
        }
        Attenuation::Polynomial([a0, 0.0, a2]) if a0 > 0.0 && a2 > 0.0 => {
            Ok(Some((0.5 / a0, (a0 / a2).sqrt(), 2.0)))
        }
        Attenuation::Polynomial(a) => Err(ExportError(format!(
            "light attenuation {a:?} has no POV-Ray equivalent (POV-Ray fades as 2/(1 + (d/fade_distance)^fade_power); physical inverse-square falloff needs a0 > 0)"
        ))),
    }
}

fn write_light(out: &mut String, light: &Light) -> Result<(), ExportError> {
    let (location, color, attenuation, casts_shadows, parallel) = match light {
        Light::Point(p) => (
            flip(p.position),
            p.intensity.rgb(),
            &p.attenuation,
            p.casts_shadows,
            None,
        ),
        Light::Directional(d) => {
            let direction = flip(d.direction).normalize();
            let location = d
                .emitting_plane_point
                .map_or(-direction * FAR_LIGHT_DISTANCE, flip);
            (
                location,
                d.irradiance.rgb(),
                &d.attenuation,
                d.casts_shadows,
                Some(location + direction),
            )
        }
        Light::Area(_) | Light::Constant(_) | Light::EnvironmentMap(_) => {
            return Err(ExportError(format!(
                "a {} has no exact equivalent in POV-Ray's classic model",
                light.kind_name()
            )));
        }
    };
    let fade = match (light, parallel) {
        (Light::Directional(d), _) if d.emitting_plane_point.is_none() => None,
        _ => fade_of(attenuation)?,
    };
    let scale = fade.map_or(1.0, |f| f.0);
    let _ = write!(
        out,
        "light_source {{\n  {}\n  color {}\n",
        vector(location),
        rgb(color * scale)
    );
    if let Some((_, distance, power)) = fade
        && power > 0.0
    {
        let _ = write!(
            out,
            "  fade_distance {distance:?}\n  fade_power {power:?}\n"
        );
    }
    if let Some(point_at) = parallel {
        let _ = writeln!(out, "  parallel\n  point_at {}", vector(point_at));
    }
    if !casts_shadows {
        out.push_str("  shadowless\n");
    }
    out.push_str("}\n\n");
    Ok(())
}

/// Writes the opening of the object statement.
fn write_shape(out: &mut String, shape: &ShapeDescription) {
    match shape {
        ShapeDescription::Sphere { center, radius, .. } => {
            let _ = writeln!(out, "sphere {{\n  {}, {radius:?}", vector(*center));
        }
        ShapeDescription::Plane { normal, offset } => {
            let _ = writeln!(
                out,
                "plane {{\n  {}, {offset:?}",
                vector(normal.normalize())
            );
        }
        ShapeDescription::Box { corner_a, corner_b } => {
            let _ = writeln!(
                out,
                "box {{\n  {}, {}",
                vector(*corner_a),
                vector(*corner_b)
            );
        }
        ShapeDescription::Disc {
            center,
            normal,
            radius,
            hole_radius,
        } => {
            let _ = writeln!(
                out,
                "disc {{\n  {}, {}, {radius:?}, {hole_radius:?}",
                vector(*center),
                vector(*normal)
            );
        }
        ShapeDescription::Cylinder {
            base,
            cap,
            radius,
            open,
        } => {
            let _ = writeln!(
                out,
                "cylinder {{\n  {}, {}, {radius:?}{}",
                vector(*base),
                vector(*cap),
                if *open { " open" } else { "" }
            );
        }
        ShapeDescription::Cone {
            base,
            base_radius,
            cap,
            cap_radius,
            open,
        } => {
            let _ = writeln!(
                out,
                "cone {{\n  {}, {base_radius:?}, {}, {cap_radius:?}{}",
                vector(*base),
                vector(*cap),
                if *open { " open" } else { "" }
            );
        }
        ShapeDescription::Mesh { triangles } => {
            out.push_str("mesh {\n");
            for t in triangles {
                let [a, b, c] = t.vertices();
                match t.normals() {
                    // POV-Ray shades a smooth triangle with three equal normals flat; so does the importer.
                    Some([na, nb, nc]) if na != nb || na != nc => {
                        let _ = writeln!(
                            out,
                            "  smooth_triangle {{ {}, {}, {}, {}, {}, {} }}",
                            vector32(a),
                            vector32(na),
                            vector32(b),
                            vector32(nb),
                            vector32(c),
                            vector32(nc)
                        );
                    }
                    _ => {
                        let _ = writeln!(
                            out,
                            "  triangle {{ {}, {}, {} }}",
                            vector32(a),
                            vector32(b),
                            vector32(c)
                        );
                    }
                }
            }
        }
    }
}

fn write_material(out: &mut String, m: &ClassicMaterial) {
    out.push_str("  texture {\n    pigment { ");
    match &m.pigment {
        Texture::Solid(c) => {
            let _ = write!(out, "color {}", surface_color(c));
        }
        Texture::Checker {
            even,
            odd,
            pattern_from_object,
        } => {
            let _ = write!(
                out,
                "checker color {}, color {}",
                surface_color(even),
                surface_color(odd)
            );
            // Written before the object's matrix, in mirrored object coordinates q = flip(p): the pigment's
            // own map must send pattern space to q, i.e. flip ∘ (pattern_from_object)⁻¹.
            let pattern_to_object = pattern_from_object
                .as_deref()
                .map_or(DAffine3::IDENTITY, |t| t.object_from_world);
            let local = povray_from_prism().world_from_object * pattern_to_object;
            let _ = write!(out, " {}", matrix(&local));
        }
    }
    out.push_str(" }\n");
    let r = &m.reflection;
    let _ = writeln!(
        out,
        "    finish {{\n      ambient {}\n      emission {}\n      diffuse {:?}\n      brilliance {:?}\n      phong {:?}\n      phong_size {:?}\n      specular {:?}\n      roughness {:?}\n      metallic {:?}\n      reflection {{ {}, {} fresnel {} falloff {:?} exponent {:?} metallic {:?} }}{}\n    }}\n  }}",
        rgb(m.ambient),
        rgb(m.emission),
        m.diffuse,
        m.brilliance,
        m.phong,
        m.phong_size,
        m.specular,
        m.roughness,
        m.metallic,
        rgb(r.min),
        rgb(r.max),
        if r.fresnel { "on" } else { "off" },
        r.falloff,
        r.exponent,
        r.metallic,
        if m.conserve_energy {
            "\n      conserve_energy"
        } else {
            ""
        }
    );
    let i = &m.interior;
    let _ = write!(out, "  interior {{ ior {:?}", i.ior);
    match &i.attenuation {
        InteriorAttenuation::None => {}
        InteriorAttenuation::Fade {
            distance,
            power,
            color,
        } => {
            let _ = write!(
                out,
                " fade_distance {distance:?} fade_power {power:?} fade_color {}",
                rgb(*color)
            );
        }
        InteriorAttenuation::Exponential { coefficient } => {
            // POV-Ray's fade_power ≥ 1000: exp(−(1 − fade_color)·d/fade_distance); fade_distance 1.
            // (Classic interiors hold RGB coefficients; a measured one would export its stand-in.)
            let color = coefficient.rgb().map(|sigma| 1.0 - sigma);
            let _ = write!(
                out,
                " fade_distance 1.0 fade_power 1001 fade_color {}",
                rgb(color)
            );
        }
    }
    if let Some(dispersion) = i.dispersion.as_ref().filter(|d| d.varies()) {
        // POV-Ray's own law is a ratio; Sellmeier and Cauchy laws export as the ratio across its band.
        let _ = write!(
            out,
            " dispersion {:?} dispersion_samples {}",
            dispersion.povray_ratio(i.ior),
            i.dispersion_samples
        );
    }
    out.push_str(" }\n");
}
