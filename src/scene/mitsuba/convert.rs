//! From the format-level [`MitsubaScene`] to prism's [`SceneDescription`], for what the description can
//! hold today; everything else is an error "not supported yet: … " at the element's line and column, never
//! dropped. What converts:
//!
//! - the first `perspective` sensor: Mitsuba's camera looks along local +z of `to_world` with local +y up
//!   and local +x toward the image's left edge (`look_at`'s `left = up × dir`; `perspective_projection` in
//!   include/mitsuba/render/sensor.h maps camera +x to screen x = 0). prism's camera has `right =
//!   forward × up`, which is local −x: the same image. The field of view becomes Mitsuba's horizontal one
//!   (`parse_fov`), prism's `FovAxis::Horizontal`. Like Mitsuba, a camera transform with scale is refused;
//!   a mirroring one, a crop window, `sample_border` and a principal point offset are not supported yet;
//!   `near_clip` and `far_clip` clip the camera rays as Mitsuba's (`Camera::set_clip_planes`);
//! - `hdrfilm` width/height with its `rfilter`: `box`, `tent` (radius 1) or `gaussian` (Mitsuba's default,
//!   σ 0.5), prism's reconstruction filters having Mitsuba's definitions; `sample_count` and `seed`;
//! - `path` integrator, and `direct` as `path` with max_depth 2 (the same expected image): `max_depth` (Mitsuba counts path vertices with the emitter's, 2 being direct
//!   lighting; prism counts rays along a branch with lighting at every hit, 1 being direct lighting, so
//!   prism's depth is Mitsuba's minus 1; unlimited (−1) becomes [`UNLIMITED_DEPTH`]), `rr_depth` and
//!   `hide_emitters` for prism's path tracer. The weight cutoff is 0: Mitsuba has none;
//! - emitters: `point` (intensity in W/sr, inverse-square falloff), `directional` (irradiance along its
//!   direction, from infinity), `constant` (uniform radiance from every direction), `envmap` (an EXR
//!   environment with `scale` and `to_world`), and `area` on a shape with a constant `radiance`;
//! - shapes: `sphere` (Mitsuba's world sphere: centre `to_world·center`, radius `radius·|to_world·x̂|`,
//!   kept as the unit sphere under a similarity `to_world` so that its uv — `(φ/2π, θ/π)` of the
//!   object-space direction, src/shapes/sphere.cpp — turns with it), `rectangle` and `cube` as Mitsuba's
//!   triangle meshes with their uv ([`super::geometry`]); `flip_normals`, or a mirroring `to_world`
//!   (Mitsuba flips where its scale is negative), turns a sphere's normals inward
//!   ([`crate::shapes::Sphere::inward`]); `disk` as prism's disc (unit radius, normal +z,
//!   under `to_world`; `flip_normals` mirrors it in z), `obj` and `ply` meshes (`flip_tex_coords`,
//!   `face_normals`, `flip_normals` as Mitsuba applies them; a mesh without normals smoothed as Mitsuba
//!   does);
//! - BSDFs, all nine plugins the reader knows with Mitsuba's semantics (src/bsdfs/*.cpp, prism's
//!   [`crate::bsdf`]): `diffuse`, `conductor`, `roughconductor`, `dielectric`, `roughdielectric`,
//!   `thindielectric` (delta reflection of the slab's summed inter-reflections, straight-through
//!   transmission), `plastic`, `roughplastic`, and `twosided` around one BSDF (both sides) or two (front,
//!   back; the back one sees the mirrored frame), with `allow_transmission`. Untextured `diffuse`,
//!   `conductor` (a preset, or a plain reflectance) and `dielectric` (unit factors) become prism's own
//!   materials, which prism's ray tree also traces recursively; the rest become [`Material::Bsdf`] (the
//!   ray tree lights those directly only). A shape without a BSDF gets Mitsuba's default, diffuse 0.5 (black, reflectance 0, on a shape with an area
//!   emitter: `Shape::Shape`, src/render/shape.cpp);
//! - textures as any colour parameter a BSDF takes as a [`Texture2d`] (reflectances, specular factors):
//!   `checkerboard` with constant `color0`/`color1` and `to_uv`, and `bitmap` (PNG sRGB-decoded unless
//!   `raw`, EXR linear; `filter_type`, `wrap_mode`, `to_uv`; the image's top row at v = 0), looked up as
//!   src/textures/checkerboard.cpp and bitmap.cpp do (see [`crate::bsdf::texture`]). A file is read once
//!   for all the BSDFs that use it. Still errors: textured roughness, eta/k, emitter radiance, and
//!   checkerboards of textures;
//! - `λ:v` spectra on a BSDF's colour parameters as [`Texture2d::Measured`] (a `diffuse` as a
//!   [`Lambertian`] with the measured reflectance): the curve per wavelength in spectral mode, Mitsuba's RGB
//!   colour for it in RGB mode (what RGB mode rendered before they stayed spectral).
//!
//! Kept in the tree without an effect on the converted scene, because they do not change the expected
//! image prism computes: `sampling_weight` and the envmap's `mis_compensation` (they change how lights are
//! sampled, not what they emit), the sampler type and `jitter` (prism always stratifies), a bitmap's
//! `accel` and storage `format` (other than `uint8`, refused), and the film's pixel, component and file
//! formats (prism writes its own EXR; a pixel format other than rgb/rgba gets a warning).

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use glam::{Affine2, DAffine3, DMat3, DMat4, DVec3, Vec3};

use super::geometry;
use super::ply;
use super::reader::Located;
use super::scene::{
    Bsdf, BsdfKind, ColorParam, Distribution, EmitterKind, FilterKind, FloatParam, MitsubaScene,
    Roughness, Sensor, Shape, ShapeKind, TextureKind,
};
use super::xml::Location;
use crate::bsdf::{Bsdf as BsdfModel, FilterType, RgbImage, Texture2d, TextureError, WrapMode};
use crate::camera::FovAxis;
use crate::lights::{Attenuation, DirectionalLight, Light, PointLight};
use crate::materials::{
    Conductor, ConductorFresnel, Dielectric, Interior, Lambertian, Material, SurfaceColor, Texture,
};
use crate::math::Transform;
use crate::radiance::{Rgb, Spectrum};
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
        target_error: None,
        spectral_channels: 0,
        wavelength_count: crate::radiance::WavelengthCount::Four,
        seed: u64::from(sensor.sampler.seed),
        cutoff: 0.0,
        cutoff_rule: crate::scene::description::CutoffRule::Weight,
        max_depth: UNLIMITED_DEPTH,
        integrator: crate::scene::description::IntegratorKind::Path,
        // Mitsuba's `<integrator>` states the image (light transport to `max_depth`), not prism's algorithm:
        // the render plan may take the ray tree where it computes the same image.
        integrator_choice: crate::scene::description::IntegratorChoice::FrontEndDefault,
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
        // `direct` (src/integrators/direct.cpp) estimates the directly visible emitters plus one bounce of
        // emitter and BSDF samples combined by MIS, as `path` with max_depth 2 does (the reader sets that
        // depth): the same expected image. Its `emitter_samples`/`bsdf_samples` split only changes the noise,
        // so prism's one sample of each per camera sample stands for it.
        match integrator.kind {
            super::scene::IntegratorKind::Path | super::scene::IntegratorKind::Direct { .. } => {}
        }
        settings.max_depth = match integrator.max_depth {
            -1 => UNLIMITED_DEPTH,
            depth if depth >= 1 => (depth - 1) as u32,
            depth => {
                return Err(at_scene(not_supported(
                    integrator.at,
                    format!("max_depth {depth} (an image with nothing in it; use max_depth ≥ 1)"),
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
                intensity: intensity.clone(),
                attenuation: Attenuation::INVERSE_SQUARE,
                casts_shadows: true,
            })),
            EmitterKind::Directional {
                direction,
                irradiance,
            } => lights.push(Light::Directional(DirectionalLight {
                direction: direction.as_vec3(),
                irradiance: irradiance.clone(),
                casts_shadows: true,
                emitting_plane_point: None,
                attenuation: Attenuation::NONE,
            })),
            EmitterKind::Constant { radiance } => {
                lights.push(Light::Constant(crate::lights::ConstantEnvironment {
                    radiance: radiance.clone(),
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
    let mut images = Images::default();
    for shape in &scene.shapes {
        let emission = match shape.emitter.as_ref().map(|e| (&e.kind, e.at)) {
            None => None,
            Some((EmitterKind::Area { radiance }, at)) => {
                Some(radiance.spectrum().ok_or_else(|| {
                    at_scene(not_supported(
                        at,
                        "a textured or non-area emitter on a shape",
                    ))
                })?)
            }
            Some((_, at)) => {
                return Err(at_scene(not_supported(
                    at,
                    "a textured or non-area emitter on a shape",
                )));
            }
        };
        let material = match &shape.bsdf {
            None => default_material(emission.is_some()),
            Some(bsdf) => material(bsdf, &mut images).map_err(at_scene)?,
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
    // The reader checked 0 < near < far in double precision; in single precision they must still differ.
    let (near, far) = (sensor.near_clip as f32, sensor.far_clip as f32);
    if !(near < far) {
        return Err((
            sensor.at,
            format!(
                "near_clip {} and far_clip {} are too close to tell apart in single precision",
                sensor.near_clip, sensor.far_clip
            ),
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
        // Mitsuba clips every camera ray, at its defaults (0.01 and 10⁴) when the file names none.
        clip: Some((near, far)),
    })
}

/// A constant parameter as a scene spectrum (colours and measured spectra); textures are refused.
fn constant_spectrum(param: &ColorParam, what: &str, at: Location) -> Result<Spectrum, Located> {
    match param.spectrum() {
        Some(spectrum) => Ok(spectrum),
        None => constant(param, what, at).map(Spectrum::Rgb),
    }
}

/// A constant parameter as a colour (a measured spectrum's colour stands for it); textures are refused.
fn constant(param: &ColorParam, what: &str, at: Location) -> Result<Rgb, Located> {
    match param {
        ColorParam::Value(c) => Ok(*c),
        ColorParam::Measured(m) => Ok(m.rgb),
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
    Material::Lambertian(Lambertian::new(Texture::Solid(SurfaceColor::opaque(
        Rgb::new(reflectance, reflectance, reflectance),
    ))))
}

/// Bitmaps read so far, by file and `raw`: a texture that several BSDFs reference (or one BSDF twice) is
/// read once and its texels shared.
#[derive(Debug, Default)]
struct Images {
    loaded: HashMap<(PathBuf, bool), Arc<RgbImage>>,
}

impl Images {
    /// The image of `filename`, read on first use.
    fn get(&mut self, filename: &Path, raw: bool) -> Result<Arc<RgbImage>, TextureError> {
        let key = (filename.to_path_buf(), raw);
        if let Some(image) = self.loaded.get(&key) {
            return Ok(Arc::clone(image));
        }
        let image = Arc::new(RgbImage::load(filename, raw)?);
        self.loaded.insert(key, Arc::clone(&image));
        Ok(image)
    }
}

/// A `to_uv` map (3×3, affine) as the texture's 2-D affine map.
fn uv_map(m: &DMat3) -> Affine2 {
    Affine2::from_mat3(m.as_mat3())
}

/// A colour parameter as a BSDF texture: constants as they are, `checkerboard` with constant colours and
/// `bitmap` as prism's [`Texture2d`] (whose lookups follow src/textures/checkerboard.cpp and bitmap.cpp).
/// A checkerboard of textures stays an error at the nested texture.
fn texture(param: &ColorParam, images: &mut Images) -> Result<Texture2d, Located> {
    let texture = match param {
        ColorParam::Value(c) => return Ok(Texture2d::Constant(*c)),
        ColorParam::Measured(m) => return Ok(Texture2d::Measured(Arc::clone(m))),
        ColorParam::Texture(texture) => texture,
    };
    match &texture.kind {
        TextureKind::Checkerboard {
            color0,
            color1,
            to_uv,
        } => Ok(Texture2d::Checkerboard {
            color0: constant(color0, "checkerboard color0", texture.at)?,
            color1: constant(color1, "checkerboard color1", texture.at)?,
            to_uv: uv_map(to_uv),
        }),
        TextureKind::Bitmap {
            filename,
            filter_type,
            wrap_mode,
            raw,
            to_uv,
        } => {
            let filter = FilterType::from_name(filter_type).ok_or_else(|| {
                (
                    texture.at,
                    format!("invalid filter_type \"{filter_type}\": expected bilinear or nearest"),
                )
            })?;
            let wrap = WrapMode::from_name(wrap_mode).ok_or_else(|| {
                (
                    texture.at,
                    format!("invalid wrap_mode \"{wrap_mode}\": expected repeat, mirror or clamp"),
                )
            })?;
            let image = images
                .get(filename, *raw)
                .map_err(|e| (texture.at, e.to_string()))?;
            Ok(Texture2d::Bitmap {
                image,
                filter,
                wrap,
                to_uv: uv_map(to_uv),
            })
        }
    }
}

/// The scene material of a Mitsuba BSDF. Untextured `diffuse`, `conductor` (a preset or a plain
/// reflectance) and `dielectric` (unit factors) become prism's own materials, which both integrators
/// render; everything else becomes the Mitsuba BSDF itself ([`Material::Bsdf`], path tracer only).
fn material(bsdf: &Bsdf, images: &mut Images) -> Result<Material, Located> {
    let one = Rgb::new(1.0, 1.0, 1.0);
    match &bsdf.kind {
        BsdfKind::Diffuse {
            reflectance: ColorParam::Value(reflectance),
        } => Ok(Material::Lambertian(Lambertian::new(Texture::Solid(
            SurfaceColor::opaque(*reflectance),
        )))),
        // A `λ:v` reflectance: spectral per wavelength, its Mitsuba RGB colour as the stand-in.
        BsdfKind::Diffuse {
            reflectance: ColorParam::Measured(measured),
        } => Ok(Material::Lambertian(Lambertian::from_measured(Arc::clone(
            measured,
        )))),
        BsdfKind::Conductor {
            eta,
            k,
            specular_reflectance: ColorParam::Value(s),
            ..
        } if eta.spectrum().is_some()
            && k.spectrum().is_some()
            && ((*eta == ColorParam::Value(Rgb::BLACK) && *k == ColorParam::Value(one))
                || *s == one) =>
        {
            let fresnel = if *eta == ColorParam::Value(Rgb::BLACK) && *k == ColorParam::Value(one) {
                ConductorFresnel::Constant(*s)
            } else {
                ConductorFresnel::Complex {
                    eta: eta.spectrum().unwrap_or_default(),
                    k: k.spectrum().unwrap_or_default(),
                }
            };
            Ok(Material::Conductor(Conductor { fresnel }))
        }
        // A mirror (eta 0, k 1) with a `λ:v` reflectance: the tabulated mirror.
        BsdfKind::Conductor {
            eta,
            k,
            specular_reflectance: ColorParam::Measured(measured),
            ..
        } if *eta == ColorParam::Value(Rgb::BLACK) && *k == ColorParam::Value(one) => {
            Ok(Material::Conductor(Conductor {
                fresnel: ConductorFresnel::Measured(Arc::clone(measured)),
            }))
        }
        BsdfKind::Dielectric {
            int_ior,
            ext_ior,
            specular_reflectance: ColorParam::Value(r),
            specular_transmittance: ColorParam::Value(t),
        } if *r == one && *t == one => Ok(Material::Dielectric(Dielectric {
            interior: Interior {
                ior: int_ior / ext_ior,
                ..Interior::default()
            },
        })),
        _ => Ok(Material::Bsdf(Box::new(bsdf_model(bsdf, images)?))),
    }
}

/// A Mitsuba BSDF as prism's BSDF of the same plugin, every colour parameter as a [`Texture2d`].
fn bsdf_model(bsdf: &Bsdf, images: &mut Images) -> Result<BsdfModel, Located> {
    let at = bsdf.at;
    let built = match &bsdf.kind {
        BsdfKind::Diffuse { reflectance } => Ok(BsdfModel::Diffuse(crate::bsdf::Diffuse::new(
            texture(reflectance, images)?,
        ))),
        // src/bsdfs/conductor.cpp: the Fresnel term of (eta, k) times specular_reflectance.
        BsdfKind::Conductor {
            eta,
            k,
            specular_reflectance,
            ..
        } => Ok(BsdfModel::Conductor(crate::bsdf::Conductor::new(
            crate::bsdf::ConductorParameters {
                eta: constant_spectrum(eta, "eta", at)?,
                k: constant_spectrum(k, "k", at)?,
                specular_reflectance: texture(specular_reflectance, images)?,
            },
        ))),
        BsdfKind::RoughConductor {
            roughness,
            eta,
            k,
            specular_reflectance,
            ..
        } => {
            let conductor = crate::bsdf::ConductorParameters {
                eta: constant_spectrum(eta, "eta", at)?,
                k: constant_spectrum(k, "k", at)?,
                specular_reflectance: texture(specular_reflectance, images)?,
            };
            let microfacet = microfacet(roughness, at)?;
            crate::bsdf::RoughConductor::new(crate::bsdf::RoughConductorParameters {
                conductor,
                microfacet,
            })
            .map(BsdfModel::RoughConductor)
        }
        BsdfKind::Dielectric {
            int_ior,
            ext_ior,
            specular_reflectance,
            specular_transmittance,
        } => crate::bsdf::Dielectric::new(dielectric_parameters(
            *int_ior,
            *ext_ior,
            specular_reflectance,
            specular_transmittance,
            images,
        )?)
        .map(BsdfModel::Dielectric),
        BsdfKind::RoughDielectric {
            roughness,
            int_ior,
            ext_ior,
            specular_reflectance,
            specular_transmittance,
        } => {
            let dielectric = dielectric_parameters(
                *int_ior,
                *ext_ior,
                specular_reflectance,
                specular_transmittance,
                images,
            )?;
            let microfacet = microfacet(roughness, at)?;
            crate::bsdf::RoughDielectric::new(crate::bsdf::RoughDielectricParameters {
                dielectric,
                microfacet,
            })
            .map(BsdfModel::RoughDielectric)
        }
        // src/bsdfs/thindielectric.cpp: delta reflection R′ = R + T²R/(1 − R²) and straight-through
        // transmission 1 − R′, each times its factor.
        BsdfKind::ThinDielectric {
            int_ior,
            ext_ior,
            specular_reflectance,
            specular_transmittance,
        } => crate::bsdf::ThinDielectric::new(crate::bsdf::ThinDielectricParameters {
            int_ior: *int_ior,
            ext_ior: *ext_ior,
            specular_reflectance: texture(specular_reflectance, images)?,
            specular_transmittance: texture(specular_transmittance, images)?,
        })
        .map(BsdfModel::ThinDielectric),
        BsdfKind::Plastic {
            int_ior,
            ext_ior,
            diffuse_reflectance,
            specular_reflectance,
            nonlinear,
        } => crate::bsdf::Plastic::new(plastic_parameters(
            *int_ior,
            *ext_ior,
            diffuse_reflectance,
            specular_reflectance,
            *nonlinear,
            images,
        )?)
        .map(BsdfModel::Plastic),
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
                images,
            )?;
            let microfacet = microfacet(roughness, at)?;
            crate::bsdf::RoughPlastic::new(crate::bsdf::RoughPlasticParameters {
                plastic,
                microfacet,
            })
            .map(|b| BsdfModel::RoughPlastic(Box::new(b)))
        }
        // src/bsdfs/twosided.cpp: the front BSDF seen from the side of the normal, the back one (or the
        // front again) from the other side with the local frame mirrored (z ↦ −z).
        BsdfKind::TwoSided {
            front,
            back,
            allow_transmission,
        } => {
            let front_model = bsdf_model(front, images)?;
            let back_model = match back {
                Some(back) => Some(bsdf_model(back, images)?),
                None => None,
            };
            crate::bsdf::TwoSided::new(front_model, back_model, *allow_transmission)
                .map(|b| BsdfModel::TwoSided(Box::new(b)))
        }
    };
    built.map_err(|e| (at, e.to_string()))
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

/// Dielectric parameters with textured factors.
fn dielectric_parameters(
    int_ior: f32,
    ext_ior: f32,
    specular_reflectance: &ColorParam,
    specular_transmittance: &ColorParam,
    images: &mut Images,
) -> Result<crate::bsdf::DielectricParameters, Located> {
    Ok(crate::bsdf::DielectricParameters {
        int_ior,
        ext_ior,
        specular_reflectance: texture(specular_reflectance, images)?,
        specular_transmittance: texture(specular_transmittance, images)?,
    })
}

/// Plastic parameters with textured reflectances.
fn plastic_parameters(
    int_ior: f32,
    ext_ior: f32,
    diffuse_reflectance: &ColorParam,
    specular_reflectance: &ColorParam,
    nonlinear: bool,
    images: &mut Images,
) -> Result<crate::bsdf::PlasticParameters, Located> {
    Ok(crate::bsdf::PlasticParameters {
        int_ior,
        ext_ior,
        diffuse_reflectance: texture(diffuse_reflectance, images)?,
        specular_reflectance: texture(specular_reflectance, images)?,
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
            // A mirroring `m` turns the normals inward as `flip_normals` does; both cancel.
            let inward = shape.flip_normals != (linear.determinant() < 0.0);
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
            let center = m.transform_point3(DVec3::ZERO);
            // The uv parameterisation is that of the object-space direction `to_object·p`
            // (sphere.cpp, `compute_surface_interaction`): a rotation in `to_world` turns the poles and the
            // seam with the sphere. A similarity keeps it as the unit sphere under `m`, its rotation
            // re-orthonormalised (prism's sphere keeps an exact rotation for its uv).
            let transform = if similar {
                rotation_of(linear * (1.0 / world_radius)).and_then(|rotation| {
                    Transform::from_world_from_object(DAffine3::from_mat3_translation(
                        rotation * world_radius,
                        center,
                    ))
                })
            } else {
                None
            };
            return Ok(match transform {
                Some(transform) => (
                    ShapeDescription::Sphere {
                        center: DVec3::ZERO,
                        radius: 1.0,
                        inward,
                    },
                    transform,
                    warning,
                ),
                None => (
                    ShapeDescription::Sphere {
                        center,
                        radius: world_radius,
                        inward,
                    },
                    Transform::IDENTITY,
                    warning,
                ),
            });
        }
        ShapeKind::Disk => {
            let disc = ShapeDescription::Disc {
                center: DVec3::ZERO,
                normal: DVec3::Z,
                radius: 1.0,
                hole_radius: 0.0,
            };
            if shape.flip_normals {
                // Mitsuba's flipped disk (src/shapes/disk.cpp) negates the normal and keeps the uv and
                // ∂p/∂u: the disk under to_world · diag(1, 1, −1), whose normal transform turns +z over
                // and leaves the plane's x and y as they are.
                let mirror = Transform::from_world_from_object(DAffine3::from_scale(DVec3::new(
                    1.0, 1.0, -1.0,
                )))
                .expect("a mirror is invertible");
                return Ok((disc, transform.after(&mirror), warning));
            }
            disc
        }
        ShapeKind::Rectangle => mesh(geometry::rectangle()),
        ShapeKind::Cube => mesh(geometry::cube()),
        ShapeKind::Obj {
            filename,
            face_normals,
            flip_tex_coords,
        } => {
            let mut triangles = crate::scene::obj::load_file(filename)?;
            adjust_mesh(&mut triangles, *face_normals, *flip_tex_coords, &transform);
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
            let mut parsed = parsed;
            if parsed.normals.is_none() && !*face_normals {
                // Mitsuba's PLY loader keeps the file's vertices as they are: faces share a vertex, and
                // its smooth normal, only where they index the same one.
                let faces = parsed.triangles.iter().map(|&face| {
                    face.map(|i| {
                        (
                            i,
                            transform.point_to_world(parsed.positions[i as usize].as_dvec3()),
                        )
                    })
                });
                let sums = angle_weighted_normals(faces);
                parsed.normals = Some(
                    (0..parsed.positions.len() as u32)
                        .map(|i| {
                            sums.get(&i)
                                .and_then(|sum| sum.try_normalize())
                                .map_or(Vec3::ZERO, |n| transform.normal_to_object(n).as_vec3())
                        })
                        .collect(),
                );
            }
            let mut triangles = parsed.to_triangles();
            adjust_mesh(&mut triangles, *face_normals, *flip_tex_coords, &transform);
            mesh(triangles)
        }
    };
    if let Some(problem) = description.problem() {
        return Err(at_scene((shape.at, problem)));
    }
    Ok((description, transform, warning))
}

/// The rotation closest to `m` (Gram–Schmidt on its columns), for a matrix that is a rotation up to
/// rounding; `None` when degenerate or mirroring.
fn rotation_of(m: DMat3) -> Option<DMat3> {
    let x = m.x_axis.try_normalize()?;
    let y = (m.y_axis - x * x.dot(m.y_axis)).try_normalize()?;
    let z = x.cross(y);
    (z.dot(m.z_axis) > 0.0).then(|| DMat3::from_cols(x, y, z))
}

/// Mitsuba's mesh options: `face_normals` drops the file's normals (flat shading), `flip_tex_coords`
/// maps v to 1 − v; the faces of a mesh that has no normals (without `face_normals`) get Mitsuba's
/// smooth ones ([`smooth_vertex_normals`]), computed where `transform` places the mesh.
fn adjust_mesh(
    triangles: &mut [crate::shapes::Triangle],
    face_normals: bool,
    flip_tex_coords: bool,
    transform: &Transform,
) {
    for t in triangles.iter_mut() {
        if face_normals {
            t.clear_normals();
        }
        if flip_tex_coords && let Some(uvs) = &mut t.uvs {
            for uv in uvs {
                uv.y = 1.0 - uv.y;
            }
        }
    }
    if !face_normals {
        smooth_vertex_normals(triangles, transform);
    }
}

/// Mitsuba 3's normals for the faces of an OBJ mesh that gives none (`Mesh::recompute_vertex_normals`,
/// [`angle_weighted_normals`]), computed on `transform`'s image of the triangles, as Mitsuba computes them
/// on the world-space positions its loaders produce, and returned to object space, where prism's normal
/// transform maps them back. Corners are one vertex where position and uv are equal: Mitsuba's OBJ loader
/// merges a file's corners by their position, uv and normal indices, which differ from this only for a
/// file that repeats a vertex's values under another index. Faces that have normals keep them.
fn smooth_vertex_normals(triangles: &mut [crate::shapes::Triangle], transform: &Transform) {
    let key = |t: &crate::shapes::Triangle, corner: usize| -> [u32; 5] {
        let p = t.vertices()[corner];
        let uv = t.uvs.map_or(glam::Vec2::NAN, |uvs| uvs[corner]);
        [p.x, p.y, p.z, uv.x, uv.y].map(f32::to_bits)
    };
    let faces = triangles.iter().filter(|t| t.normals().is_none()).map(|t| {
        let v = t.vertices();
        [0, 1, 2].map(|corner| {
            (
                key(t, corner),
                transform.point_to_world(v[corner].as_dvec3()),
            )
        })
    });
    let sums = angle_weighted_normals(faces);
    for t in triangles.iter_mut().filter(|t| t.normals().is_none()) {
        let normals = [0, 1, 2].map(|corner| {
            sums.get(&key(t, corner))
                .and_then(|sum| sum.try_normalize())
                .map(|n| transform.normal_to_object(n).as_vec3())
        });
        if let [Some(n0), Some(n1), Some(n2)] = normals {
            *t = crate::shapes::Triangle::new(t.vertices(), Some([n0, n1, n2]), t.uvs);
        }
    }
}

/// Mitsuba 3's vertex normals (`Mesh::recompute_vertex_normals`): at each vertex, identified by its key,
/// the unit normals of the faces around it, weighted by the face's angle there (Thürmer and Wüthrich,
/// "Computing vertex normals from polygonal facets", JGT 1998), summed (not yet normalised). Each face
/// is its three corners' keys and positions; degenerate faces and corners add nothing.
fn angle_weighted_normals<K: std::hash::Hash + Eq>(
    faces: impl Iterator<Item = [(K, DVec3); 3]>,
) -> HashMap<K, DVec3> {
    let mut sums: HashMap<K, DVec3> = HashMap::new();
    for face in faces {
        let v = face.each_ref().map(|(_, p)| *p);
        let Some(normal) = (v[1] - v[0]).cross(v[2] - v[0]).try_normalize() else {
            continue;
        };
        for (corner, (key, _)) in face.into_iter().enumerate() {
            let (Some(d0), Some(d1)) = (
                (v[(corner + 1) % 3] - v[corner]).try_normalize(),
                (v[(corner + 2) % 3] - v[corner]).try_normalize(),
            ) else {
                continue;
            };
            let angle = d0.dot(d1).clamp(-1.0, 1.0).acos();
            *sums.entry(key).or_insert(DVec3::ZERO) += normal * angle;
        }
    }
    sums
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
