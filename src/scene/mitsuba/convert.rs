//! From the format-level [`MitsubaScene`] to prism's [`SceneDescription`], for what the description can
//! hold today; everything else is an error "not supported yet: … " at the element's line and column, never
//! dropped. What converts:
//!
//! - the first `perspective` sensor: Mitsuba's camera looks along local +z of `to_world` with local +y up
//!   and local +x toward the image's left edge (`look_at`'s `left = up × dir`; `perspective_projection` in
//!   include/mitsuba/render/sensor.h maps camera +x to screen x = 0). prism's camera has `right =
//!   forward × up`, which is local −x: the same image. The field of view becomes Mitsuba's horizontal one
//!   (`parse_fov`), prism's `FovAxis::Horizontal`. Like Mitsuba, a camera transform with scale is refused;
//!   a mirroring one is not supported yet;
//! - `hdrfilm` width/height with a `box` filter (prism's film is box-filtered); `sample_count` and `seed`;
//! - `path` integrator `max_depth`: Mitsuba counts path vertices with the emitter's (2 is direct
//!   lighting), prism counts rays along a branch with lighting at every hit (1 is direct lighting), so
//!   prism's depth is Mitsuba's minus 1; unlimited (−1) becomes [`UNLIMITED_DEPTH`]. The weight cutoff is 0:
//!   Mitsuba has none;
//! - `point` emitters: intensity in W/sr with inverse-square falloff; `directional`: irradiance along its
//!   direction, from infinity;
//! - shapes: `sphere` (Mitsuba's world sphere: centre `to_world·center`, radius `radius·|to_world·x̂|`), `rectangle` and `cube` as Mitsuba's triangle
//!   meshes ([`super::geometry`]), `disk` as prism's disc (unit radius, normal +z, under `to_world`), `obj`
//!   and `ply` meshes (`flip_tex_coords`, `face_normals`, `flip_normals` as Mitsuba applies them);
//! - BSDFs: `diffuse` with a constant reflectance → Lambertian (prism's is lit from both sides where
//!   Mitsuba's is black from behind; `twosided` diffuse is exactly Lambertian), `conductor` → prism's
//!   conductor (eta 0, k 1 with a `specular_reflectance` → constant reflectance; other eta/k with
//!   specular_reflectance 1 → exact complex Fresnel), `dielectric` with unit specular factors → prism's
//!   dielectric with ior = int_ior/ext_ior; a shape without a BSDF gets Mitsuba's default, diffuse 0.5
//!   (black, reflectance 0, on a shape with an area emitter).
//!
//! Kept in the tree without an effect on the converted scene, because they do not change the expected
//! image prism computes: `rr_depth` (Russian roulette is unbiased), `hide_emitters` (no emitter prism
//! converts is visible), `sampling_weight`, the sampler type and `jitter` (prism always stratifies), and the
//! film's pixel, component and file formats (prism writes its own EXR; a pixel format other than rgb/rgba
//! gets a warning).

use glam::{DAffine3, DMat4, DVec3, Vec3};

use super::geometry;
use super::ply;
use super::reader::Located;
use super::scene::{
    Bsdf, BsdfKind, ColorParam, Distribution, EmitterKind, FilterKind, FloatParam, MitsubaScene,
    Roughness, Sensor, Shape, ShapeKind,
};
use super::xml::Location;
use crate::bsdf::{Bsdf as BsdfModel, Texture2d};
use crate::camera::FovAxis;
use crate::lights::{Attenuation, DirectionalLight, Light, PointLight};
use crate::materials::{
    Conductor, ConductorFresnel, Dielectric, Interior, Lambertian, Material, SurfaceColor, Texture,
};
use crate::math::Transform;
use crate::radiance::Rgb;
use crate::reconstruction_filter::ReconstructionFilter;
use crate::scene::SceneError;
use crate::scene::description::{
    CameraDescription, ObjectDescription, RenderSettings, SceneDescription, ShapeDescription,
};

/// prism's depth for Mitsuba's unlimited `max_depth = -1`.
pub const UNLIMITED_DEPTH: u32 = 64;

fn not_supported(at: Location, what: impl AsRef<str>) -> Located {
    (at, format!("not supported yet: {}", what.as_ref()))
}

/// Converts the scene; errors are located in the scene file, except those of mesh files, which name theirs.
pub fn to_description(scene: &MitsubaScene) -> Result<SceneDescription, SceneError> {
    let at_scene = |(at, message): Located| SceneError::Invalid {
        path: scene.source.clone(),
        line: at.line,
        column: at.column,
        message,
    };
    let Some(sensor) = scene.sensors.first() else {
        return Err(SceneError::Scene {
            path: scene.source.clone(),
            message: "the scene has no <sensor>".to_owned(),
        });
    };
    if let Some(second) = scene.sensors.get(1) {
        return Err(at_scene(not_supported(
            second.at,
            "a second <sensor> (prism renders one camera)",
        )));
    }
    let camera = camera(sensor).map_err(at_scene)?;
    let mut settings = RenderSettings {
        width: sensor.film.width,
        height: sensor.film.height,
        samples_per_pixel: sensor.sampler.sample_count,
        seed: u64::from(sensor.sampler.seed),
        cutoff: 0.0,
        max_depth: UNLIMITED_DEPTH,
        integrator: crate::scene::description::IntegratorKind::Path,
        rr_depth: 5,
        hide_emitters: false,
        // Mitsuba's filters, Gaussian by default (prism's definitions follow Mitsuba's).
        filter: match sensor.film.rfilter.kind {
            FilterKind::Box => ReconstructionFilter::Box,
            FilterKind::Tent => ReconstructionFilter::TENT,
            FilterKind::Gaussian { stddev } => ReconstructionFilter::Gaussian {
                stddev: stddev as f32,
            },
        },
    };
    if let Some(problem) = RenderSettings::resolution_problem(settings.width, settings.height) {
        return Err(at_scene((sensor.film.at, problem)));
    }
    let mut warnings = Vec::new();
    if let Some(integrator) = &scene.integrator {
        match integrator.kind {
            super::scene::IntegratorKind::Path => {}
            super::scene::IntegratorKind::Direct { .. } => {
                return Err(at_scene(not_supported(
                    integrator.at,
                    "integrator \"direct\"",
                )));
            }
        }
        settings.max_depth = match integrator.max_depth {
            -1 => UNLIMITED_DEPTH,
            depth if depth >= 2 => (depth - 1) as u32,
            depth => {
                return Err(at_scene(not_supported(
                    integrator.at,
                    format!(
                        "max_depth {depth} (prism's ray tree always lights the first hit; use max_depth ≥ 2)"
                    ),
                )));
            }
        };
        settings.rr_depth = integrator.rr_depth.max(0) as u32;
        settings.hide_emitters = integrator.hide_emitters;
    }
    let mut lights = Vec::new();
    for emitter in &scene.emitters {
        match &emitter.kind {
            EmitterKind::Point {
                position,
                intensity,
            } => lights.push(Light::Point(PointLight {
                position: position.as_vec3(),
                intensity: *intensity,
                attenuation: Attenuation::INVERSE_SQUARE,
                casts_shadows: true,
            })),
            EmitterKind::Directional {
                direction,
                irradiance,
            } => lights.push(Light::Directional(DirectionalLight {
                direction: direction.as_vec3(),
                irradiance: *irradiance,
                casts_shadows: true,
                emitting_plane_point: None,
                attenuation: Attenuation::NONE,
            })),
            EmitterKind::Constant { radiance } => {
                lights.push(Light::Constant(crate::lights::ConstantEnvironment {
                    radiance: *radiance,
                }));
            }
            EmitterKind::EnvMap {
                filename,
                scale,
                to_world,
                ..
            } => {
                let to_world = affine_transform(to_world).ok_or_else(|| {
                    at_scene((
                        emitter.at,
                        "the envmap's to_world is singular, not finite or projective".to_owned(),
                    ))
                })?;
                let map =
                    crate::scene::environment::load_environment_map(filename, *scale, to_world)
                        .map_err(|message| at_scene((emitter.at, message.to_string())))?;
                lights.push(Light::EnvironmentMap(map));
            }
            other => {
                return Err(at_scene(not_supported(
                    emitter.at,
                    format!("emitter \"{}\"", other.plugin()),
                )));
            }
        }
    }
    let mut materials = Vec::new();
    let mut objects = Vec::new();
    for shape in &scene.shapes {
        let emission = match shape.emitter.as_ref().map(|e| (&e.kind, e.at)) {
            None => None,
            Some((
                EmitterKind::Area {
                    radiance: ColorParam::Value(radiance),
                },
                _,
            )) => Some(*radiance),
            Some((_, at)) => {
                return Err(at_scene(not_supported(
                    at,
                    "a textured or non-area emitter on a shape",
                )));
            }
        };
        let material = match &shape.bsdf {
            None => default_material(emission.is_some()),
            Some(bsdf) => material(bsdf).map_err(at_scene)?,
        };
        let name = shape
            .id
            .clone()
            .unwrap_or_else(|| format!("{} at {}", shape.kind.plugin(), shape.at));
        let material_name = shape
            .bsdf
            .as_ref()
            .and_then(|b| b.id.clone())
            .unwrap_or_else(|| format!("bsdf of {name}"));
        let index = match materials
            .iter()
            .position(|(n, m)| *n == material_name && *m == material)
        {
            Some(index) => index,
            None => {
                materials.push((material_name, material));
                materials.len() - 1
            }
        };
        let (description, transform, warning) = shape_description(shape, scene)?;
        warnings.extend(warning);
        objects.push(ObjectDescription {
            name: Some(name),
            shape: description,
            material: index,
            transform,
            casts_shadows: true,
            emission,
        });
    }
    let film = &sensor.film;
    if film.pixel_format != "rgb" && film.pixel_format != "rgba" {
        warnings.push(format!(
            "{}:{}: film pixel_format \"{}\" ignored: prism writes RGBA with its AOVs",
            film.at.line, film.at.column, film.pixel_format
        ));
    }
    Ok(SceneDescription {
        source: scene.source.clone(),
        camera,
        settings,
        background: Rgb::BLACK,
        ambient_light: Rgb::BLACK,
        materials,
        objects,
        lights,
        warnings,
    })
}

fn camera(sensor: &Sensor) -> Result<CameraDescription, Located> {
    let m = sensor.to_world;
    if !super::transforms::is_affine(&m) {
        return Err(not_supported(sensor.at, "a projective camera transform"));
    }
    let linear = glam::DMat3::from_mat4(m);
    for i in 0..3 {
        for j in i..3 {
            let dot = linear.row(i).dot(linear.row(j));
            if (dot - if i == j { 1.0 } else { 0.0 }).abs() > 1e-3 {
                return Err((
                    sensor.at,
                    "scale factors in the camera-to-world transformation are not allowed"
                        .to_owned(),
                ));
            }
        }
    }
    if linear.determinant() < 0.0 {
        return Err(not_supported(sensor.at, "a mirrored camera transform"));
    }
    let film = &sensor.film;
    if film.crop.is_some() {
        return Err(not_supported(film.at, "a crop window"));
    }
    if film.sample_border {
        return Err(not_supported(film.at, "sample_border"));
    }
    if sensor.principal_point_offset != [0.0, 0.0] {
        return Err(not_supported(sensor.at, "a principal point offset"));
    }
    if sensor.near_clip != 1e-2 || sensor.far_clip != 1e4 {
        return Err(not_supported(
            sensor.at,
            "near_clip/far_clip other than Mitsuba's defaults (prism's camera does not clip)",
        ));
    }
    let position = m.transform_point3(DVec3::ZERO);
    let forward = m.transform_vector3(DVec3::Z).normalize();
    let up = m.transform_vector3(DVec3::Y).normalize();
    Ok(CameraDescription {
        position: position.as_vec3(),
        look_at: (position + forward).as_vec3(),
        up: up.as_vec3(),
        fov_degrees: sensor.x_fov_degrees as f32,
        fov_axis: FovAxis::Horizontal,
        image_plane_aspect: None,
    })
}

fn constant(param: &ColorParam, what: &str, at: Location) -> Result<Rgb, Located> {
    match param {
        ColorParam::Value(c) => Ok(*c),
        ColorParam::Texture(texture) => Err(not_supported(
            texture.at,
            format!("a texture as {what} (at {at})"),
        )),
    }
}

/// The material of a shape without a BSDF, as Mitsuba 3 gives it (`Shape::Shape` in
/// `src/render/shape.cpp`): a `diffuse` BSDF, of reflectance 0.5, or 0 when the shape carries an emitter (an
/// area light reflects nothing unless its BSDF is given).
fn default_material(emitter: bool) -> Material {
    let reflectance = if emitter { 0.0 } else { 0.5 };
    Material::Lambertian(Lambertian {
        albedo: Texture::Solid(SurfaceColor::opaque(Rgb::new(
            reflectance,
            reflectance,
            reflectance,
        ))),
    })
}

fn material(bsdf: &Bsdf) -> Result<Material, Located> {
    let at = bsdf.at;
    match &bsdf.kind {
        BsdfKind::Diffuse { reflectance } => Ok(Material::Lambertian(Lambertian {
            albedo: Texture::Solid(SurfaceColor::opaque(constant(
                reflectance,
                "diffuse reflectance",
                at,
            )?)),
        })),
        BsdfKind::TwoSided { front, back: None }
            if matches!(front.kind, BsdfKind::Diffuse { .. }) =>
        {
            material(front)
        }
        BsdfKind::Conductor {
            eta,
            k,
            specular_reflectance,
            ..
        } => {
            let (eta, k) = (constant(eta, "eta", at)?, constant(k, "k", at)?);
            let s = constant(specular_reflectance, "specular_reflectance", at)?;
            let fresnel = if eta == Rgb::new(0.0, 0.0, 0.0) && k == Rgb::new(1.0, 1.0, 1.0) {
                ConductorFresnel::Constant(s)
            } else if s == Rgb::new(1.0, 1.0, 1.0) {
                ConductorFresnel::Complex { eta, k }
            } else {
                return Err(not_supported(
                    at,
                    "a conductor with both an index (eta/k) and a specular_reflectance",
                ));
            };
            Ok(Material::Conductor(Conductor { fresnel }))
        }
        BsdfKind::Dielectric {
            int_ior,
            ext_ior,
            specular_reflectance,
            specular_transmittance,
        } => {
            let one = Rgb::new(1.0, 1.0, 1.0);
            if constant(specular_reflectance, "specular_reflectance", at)? != one
                || constant(specular_transmittance, "specular_transmittance", at)? != one
            {
                return Err(not_supported(
                    at,
                    "a dielectric with specular_reflectance or specular_transmittance other than 1",
                ));
            }
            Ok(Material::Dielectric(Dielectric {
                interior: Interior {
                    ior: int_ior / ext_ior,
                    ..Interior::default()
                },
            }))
        }
        BsdfKind::RoughConductor {
            roughness,
            eta,
            k,
            specular_reflectance,
            ..
        } => {
            let conductor = crate::bsdf::ConductorParameters {
                eta: constant(eta, "eta", at)?,
                k: constant(k, "k", at)?,
                specular_reflectance: Texture2d::Constant(constant(
                    specular_reflectance,
                    "specular_reflectance",
                    at,
                )?),
            };
            let microfacet = microfacet(roughness, at)?;
            bsdf_material(
                crate::bsdf::RoughConductor::new(crate::bsdf::RoughConductorParameters {
                    conductor,
                    microfacet,
                })
                .map(BsdfModel::RoughConductor),
                at,
            )
        }
        BsdfKind::RoughDielectric {
            roughness,
            int_ior,
            ext_ior,
            specular_reflectance,
            specular_transmittance,
        } => {
            let dielectric = crate::bsdf::DielectricParameters {
                int_ior: *int_ior,
                ext_ior: *ext_ior,
                specular_reflectance: Texture2d::Constant(constant(
                    specular_reflectance,
                    "specular_reflectance",
                    at,
                )?),
                specular_transmittance: Texture2d::Constant(constant(
                    specular_transmittance,
                    "specular_transmittance",
                    at,
                )?),
            };
            let microfacet = microfacet(roughness, at)?;
            bsdf_material(
                crate::bsdf::RoughDielectric::new(crate::bsdf::RoughDielectricParameters {
                    dielectric,
                    microfacet,
                })
                .map(BsdfModel::RoughDielectric),
                at,
            )
        }
        BsdfKind::Plastic {
            int_ior,
            ext_ior,
            diffuse_reflectance,
            specular_reflectance,
            nonlinear,
        } => bsdf_material(
            crate::bsdf::Plastic::new(plastic_parameters(
                *int_ior,
                *ext_ior,
                diffuse_reflectance,
                specular_reflectance,
                *nonlinear,
                at,
            )?)
            .map(BsdfModel::Plastic),
            at,
        ),
        BsdfKind::RoughPlastic {
            roughness,
            int_ior,
            ext_ior,
            diffuse_reflectance,
            specular_reflectance,
            nonlinear,
        } => {
            let plastic = plastic_parameters(
                *int_ior,
                *ext_ior,
                diffuse_reflectance,
                specular_reflectance,
                *nonlinear,
                at,
            )?;
            let microfacet = microfacet(roughness, at)?;
            bsdf_material(
                crate::bsdf::RoughPlastic::new(crate::bsdf::RoughPlasticParameters {
                    plastic,
                    microfacet,
                })
                .map(|b| BsdfModel::RoughPlastic(Box::new(b))),
                at,
            )
        }
        other => Err(not_supported(at, format!("bsdf \"{}\"", other.plugin()))),
    }
}

/// A BSDF built by the BSDF library, or its parameter error at `at`.
fn bsdf_material(
    built: Result<BsdfModel, crate::bsdf::BsdfError>,
    at: Location,
) -> Result<Material, Located> {
    built
        .map(|b| Material::Bsdf(Box::new(b)))
        .map_err(|e| (at, e.to_string()))
}

/// Microfacet parameters with constant roughness.
fn microfacet(
    roughness: &Roughness,
    at: Location,
) -> Result<crate::bsdf::MicrofacetParameters, Located> {
    let alpha = |p: &FloatParam, what: &str| match p {
        FloatParam::Value(v) => Ok(*v),
        FloatParam::Texture(texture) => Err(not_supported(
            texture.at,
            format!("a texture as {what} (at {at})"),
        )),
    };
    Ok(crate::bsdf::MicrofacetParameters {
        distribution: match roughness.distribution {
            Distribution::Beckmann => crate::bsdf::MicrofacetType::Beckmann,
            Distribution::Ggx => crate::bsdf::MicrofacetType::Ggx,
        },
        alpha_u: alpha(&roughness.alpha_u, "alpha_u")?,
        alpha_v: alpha(&roughness.alpha_v, "alpha_v")?,
        sample_visible: roughness.sample_visible,
    })
}

/// Plastic parameters with constant reflectances.
fn plastic_parameters(
    int_ior: f32,
    ext_ior: f32,
    diffuse_reflectance: &ColorParam,
    specular_reflectance: &ColorParam,
    nonlinear: bool,
    at: Location,
) -> Result<crate::bsdf::PlasticParameters, Located> {
    Ok(crate::bsdf::PlasticParameters {
        int_ior,
        ext_ior,
        diffuse_reflectance: Texture2d::Constant(constant(
            diffuse_reflectance,
            "diffuse_reflectance",
            at,
        )?),
        specular_reflectance: Texture2d::Constant(constant(
            specular_reflectance,
            "specular_reflectance",
            at,
        )?),
        nonlinear,
    })
}

/// A shape's object-space description and its transform.
fn shape_description(
    shape: &Shape,
    scene: &MitsubaScene,
) -> Result<(ShapeDescription, Transform, Option<String>), SceneError> {
    let mut warning = None;
    let at_scene = |(at, message): Located| SceneError::Invalid {
        path: scene.source.clone(),
        line: at.line,
        column: at.column,
        message,
    };
    let transform = affine_transform(&shape.to_world).ok_or_else(|| {
        at_scene((
            shape.at,
            "the shape's to_world is singular, not finite or projective".to_owned(),
        ))
    })?;
    let flip_unsupported = |what: &str| {
        at_scene(not_supported(
            shape.at,
            format!("flip_normals on a {what} (prism's {what}s have a fixed outside)"),
        ))
    };
    let mesh = |triangles: Vec<crate::shapes::Triangle>| {
        let triangles = if shape.flip_normals {
            geometry::flipped(triangles)
        } else {
            triangles
        };
        ShapeDescription::Mesh {
            triangles: triangles
                .into_iter()
                .filter(|t| !t.is_degenerate())
                .collect(),
        }
    };
    let description = match &shape.kind {
        ShapeKind::Sphere { center, radius } => {
            // Mitsuba's sphere (src/shapes/sphere.cpp, `update`): M = to_world · translate(center) ·
            // scale(radius); the world sphere has centre M·0 and radius |M·x̂|, whatever else M does (it
            // warns about shear and non-uniform scale, and a mirroring M turns the normals inward).
            let m = shape.to_world
                * DMat4::from_translation(*center)
                * DMat4::from_scale(DVec3::splat(*radius));
            let linear = glam::DMat3::from_mat4(m);
            let flipped = shape.flip_normals != (linear.determinant() < 0.0);
            if flipped {
                return Err(flip_unsupported("sphere"));
            }
            let world_radius = m.transform_vector3(DVec3::X).length();
            let gram = linear.transpose() * linear;
            let similar = (0..3).all(|i| {
                (0..3).all(|j| {
                    let expected = if i == j {
                        world_radius * world_radius
                    } else {
                        0.0
                    };
                    (gram.col(j)[i] - expected).abs() <= 1e-6 * world_radius * world_radius
                })
            });
            if !similar {
                warning = Some(format!(
                    "{}:{}: the sphere's to_world has shear or non-uniform scale; like Mitsuba, prism renders the sphere of centre to_world·0 and radius |to_world·x| instead of an ellipsoid",
                    shape.at.line, shape.at.column
                ));
            }
            return Ok((
                ShapeDescription::Sphere {
                    center: m.transform_point3(DVec3::ZERO),
                    radius: world_radius,
                },
                Transform::IDENTITY,
                warning,
            ));
        }
        ShapeKind::Disk => {
            if shape.flip_normals {
                return Err(flip_unsupported("disk"));
            }
            ShapeDescription::Disc {
                center: DVec3::ZERO,
                normal: DVec3::Z,
                radius: 1.0,
                hole_radius: 0.0,
            }
        }
        ShapeKind::Rectangle => mesh(geometry::rectangle()),
        ShapeKind::Cube => mesh(geometry::cube()),
        ShapeKind::Obj {
            filename,
            face_normals,
            flip_tex_coords,
        } => {
            let mut triangles = crate::scene::obj::load_file(filename)?;
            adjust_mesh(&mut triangles, *face_normals, *flip_tex_coords).map_err(|m| {
                at_scene(not_supported(
                    shape.at,
                    format!("{m} in {}", filename.display()),
                ))
            })?;
            mesh(triangles)
        }
        ShapeKind::Ply {
            filename,
            face_normals,
            flip_tex_coords,
        } => {
            let data = std::fs::read(filename).map_err(|source| SceneError::Io {
                path: filename.clone(),
                source,
            })?;
            let parsed = ply::parse(&data).map_err(|message| SceneError::Scene {
                path: filename.clone(),
                message,
            })?;
            let mut triangles = parsed.to_triangles();
            adjust_mesh(&mut triangles, *face_normals, *flip_tex_coords).map_err(|m| {
                at_scene(not_supported(
                    shape.at,
                    format!("{m} in {}", filename.display()),
                ))
            })?;
            mesh(triangles)
        }
    };
    if let Some(problem) = description.problem() {
        return Err(at_scene((shape.at, problem)));
    }
    Ok((description, transform, warning))
}

/// Mitsuba's mesh options: `face_normals` drops the file's normals (flat shading), `flip_tex_coords`
/// maps v to 1 − v. A mesh without normals is smoothed by Mitsuba, which prism does not do yet.
fn adjust_mesh(
    triangles: &mut [crate::shapes::Triangle],
    face_normals: bool,
    flip_tex_coords: bool,
) -> Result<(), String> {
    for t in triangles.iter_mut() {
        if face_normals {
            t.normals = None;
        } else if t.normals.is_none() {
            return Err(
                "a mesh without vertex normals (Mitsuba computes smooth ones; set face_normals=true for flat shading)"
                    .to_owned(),
            );
        }
        if flip_tex_coords && let Some(uvs) = &mut t.uvs {
            for uv in uvs {
                uv.y = 1.0 - uv.y;
            }
        }
    }
    Ok(())
}

/// An affine 4×4 matrix as prism's transform; `None` when projective or singular.
#[must_use]
pub fn affine_transform(m: &DMat4) -> Option<Transform> {
    if !super::transforms::is_affine(m) {
        return None;
    }
    Transform::from_world_from_object(DAffine3::from_mat4(*m))
}

/// A point as f32 (re-exported for tests).
#[must_use]
pub fn to_vec3(v: DVec3) -> Vec3 {
    v.as_vec3()
}
