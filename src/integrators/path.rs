//! The unidirectional path tracer, following Mitsuba 3's `path` integrator (`src/integrators/path.cpp`):
//! at every vertex, next-event estimation toward one uniformly chosen light (shadow-tested) and a BSDF-sampled
//! continuation, the two combined by multiple importance sampling with the power heuristic (Veach 1997);
//! emitters hit by BSDF-sampled rays are weighted by the same heuristic. Russian roulette from `rr_depth` on,
//! with Mitsuba's continuation probability `min(max(throughput)·η², 0.95)`. `max_depth` has Mitsuba's meaning:
//! the longest path, in segments, that is followed (1: only emitters seen directly; 2: direct lighting);
//! `None` is unlimited. Materials are evaluated through [`crate::bsdf::Bsdf`] in the shading frame of the
//! surface as oriented by the shape (one-sided BSDFs are black from behind, as in Mitsuba). Physical
//! dielectrics with an absorbing interior attenuate the segments that run inside them (Beer–Lambert).

use glam::Vec3;

use super::ray_counts::RayKind;
use super::trace_record::Recorder;
use crate::bsdf::{
    Bsdf, BsdfContext, Dielectric, DielectricParameters, Diffuse, Texture2d, TransportMode,
};
use crate::film::FirstHit;
use crate::materials::Material;
use crate::math::sampling::Pcg32;
use crate::math::{Ray, SpawnOrigins};
use crate::radiance::{Radiance, Rgb};
use crate::scene::Scene;

/// Mitsuba's default `rr_depth`.
pub const DEFAULT_RUSSIAN_ROULETTE_DEPTH: u32 = 5;

/// The first hit of a camera ray where the camera or the integrator asks for more than the plain query:
/// within the camera's far clip plane ([`crate::camera::Camera::reach`]), and under `hide_emitters` not on
/// an area emitter (Mitsuba 3's `Integrator::skip_area_emitters`: the camera ray goes on through them to
/// what lies behind, one query that passes over every emitting primitive). Out of line, so that the
/// common query keeps its constant, unbounded reach.
#[inline(never)]
fn first_camera_hit(
    scene: &Scene,
    ray: &Ray,
    hide_emitters: bool,
    recorder: &mut impl Recorder,
) -> Option<(u32, crate::shapes::Candidate)> {
    let reach = scene.camera.reach(ray);
    if hide_emitters {
        scene.aggregate.closest_hit_counted(
            ray,
            reach,
            |primitive| scene.emitter_of(primitive).is_none(),
            recorder,
        )
    } else {
        scene
            .aggregate
            .closest_hit_counted(ray, reach, |_| true, recorder)
    }
}

/// The path-tracing integrator.
#[derive(Clone, Debug, PartialEq)]
pub struct PathTracer {
    /// Longest path followed, in segments from the camera (`None`: unlimited, Mitsuba's `-1`).
    pub max_depth: Option<u32>,
    /// Path depth from which Russian roulette may end paths.
    pub rr_depth: u32,
    /// Whether camera rays pass through area emitters and do not see the environment (Mitsuba's
    /// `hide_emitters`).
    pub hide_emitters: bool,
    /// Whether the first hit reports its material's albedo (black when off: no AOV asks for it).
    pub first_hit_albedo: bool,
}

/// The power heuristic with exponent 2 (Veach 1997, §9.2.4), `a²/(a² + b²)`, safe for infinite or zero
/// densities (Mitsuba's `mis_weight`).
#[inline]
#[must_use]
pub fn power_heuristic(a: f32, b: f32) -> f32 {
    let (a2, b2) = (a * a, b * b);
    let w = a2 / (a2 + b2);
    if w.is_finite() {
        w
    } else if a2 > b2 {
        1.0
    } else {
        0.0
    }
}

/// The BSDF of a scene material at a hit: scene BSDFs as they are, the TOML front-end's physical materials
/// translated to their Mitsuba equivalents — built once by the scene where they are uniform
/// ([`Scene::material_bsdfs`]), otherwise here into `storage`: a textured Lambertian's reflectance
/// evaluated at the point, a dispersive dielectric's index at `wavelength_nm`, the one wavelength the path
/// carries. Classic (POV-Ray) materials have none.
#[inline]
fn bsdf_at<'a>(
    scene: &'a Scene,
    primitive: u32,
    point: Vec3,
    wavelength_nm: Option<f32>,
    storage: &'a mut Option<Bsdf>,
) -> Option<&'a Bsdf> {
    let object = scene.object_of(primitive);
    let material = object.material as usize;
    if let Some(bsdf) = &scene.material_bsdfs[material] {
        return Some(bsdf);
    }
    match &scene.materials[material] {
        Material::Bsdf(bsdf) => Some(bsdf.as_ref()),
        Material::Lambertian(lambertian) => {
            let albedo = lambertian.albedo.evaluate(object.texture_point(point)).rgb;
            Some(storage.insert(Bsdf::Diffuse(Diffuse::new(Texture2d::Constant(albedo)))))
        }
        Material::Dielectric(dielectric) => Dielectric::new(DielectricParameters {
            int_ior: wavelength_nm
                .map_or(dielectric.interior.ior, |nm| dielectric.interior.ior_at(nm)),
            ext_ior: 1.0,
            ..DielectricParameters::default()
        })
        .ok()
        .map(|d| &*storage.insert(Bsdf::Dielectric(d))),
        // Conductors are uniform (built by the scene).
        Material::Conductor(_) | Material::Classic(_) => None,
    }
}

/// A path in flight between two vertices: what [`PathTracer::shade`] carries from one to the next, so
/// that a path can wait for its search while others are searched with it ([`super::wavefront`]).
#[derive(Clone, Debug)]
pub(crate) struct PathState<R: Radiance> {
    /// Radiance gathered so far.
    pub(crate) result: R,
    throughput: R,
    eta: f32,
    /// The ray the path follows next.
    pub(crate) ray: Ray,
    /// The previous vertex, for MIS on emitters hit by a BSDF-sampled ray.
    previous_point: Vec3,
    previous_bsdf_pdf: f32,
    previous_bsdf_delta: bool,
    /// Segments followed so far (0: the camera ray).
    pub(crate) depth: u32,
    /// The wavelength the path carries alone since a dispersive interface (pbrt-v4's
    /// `TerminateSecondary`: the hero wavelength goes on, weighted by the number of wavelengths).
    wavelength_nm: Option<f32>,
    /// The sample's random stream.
    pub(crate) rng: Pcg32,
    /// The generator before the light choice of the vertex the ray is about to find was drawn.
    before_light_draws: Pcg32,
    /// That light choice: the light, its probability, the random numbers and the point they choose on
    /// an area light's triangle.
    light_choice: Option<(usize, f32, glam::Vec2, Option<crate::lights::LightPoint>)>,
}

impl<R: Radiance> PathState<R> {
    /// A path starting along the camera ray `ray` with the sample's random stream `rng`.
    #[inline(always)]
    pub(crate) fn start(ray: Ray, rng: Pcg32) -> Self {
        Self {
            result: R::default(),
            throughput: R::splat(1.0),
            eta: 1.0,
            ray,
            previous_point: ray.origin,
            previous_bsdf_pdf: 1.0,
            previous_bsdf_delta: true,
            depth: 0,
            wavelength_nm: None,
            before_light_draws: rng.clone(),
            rng,
            light_choice: None,
        }
    }

    /// Next-event estimation's random numbers for the vertex the path's ray is about to find, and the
    /// point they choose on an area light, drawn before the ray is traced: they do not depend on where
    /// it lands, and that work then does not wait behind the traversal. A vertex that does not estimate
    /// (a purely specular BSDF) puts the generator back, so every later number is the one it would have
    /// drawn; where the path ends first, none is drawn after them.
    #[inline(always)]
    pub(crate) fn draw_light_choice(&mut self, scene: &Scene) {
        self.before_light_draws = self.rng.clone();
        let rng = &mut self.rng;
        self.light_choice =
            scene
                .light_sampler
                .pick(rng.next_f32())
                .map(|(index, pick_probability, _)| {
                    let u_light = rng.next_2d();
                    let point = scene.lights[index].sample_point(u_light, &scene.aggregate.shapes);
                    (index, pick_probability, u_light, point)
                });
    }
}

/// What a path vertex leaves to its caller ([`PathTracer::shade`]).
pub(crate) struct Vertex<R> {
    /// Next-event estimation's shadow ray, untraced, and the contribution it lets through.
    pub(crate) shadowed: Option<(Visibility, R)>,
    /// Whether the path goes on along its new ray.
    pub(crate) continues: bool,
}

impl PathTracer {
    /// Radiance along a camera ray; its first-hit AOVs go to `first_hit` (`None` on entry, and left so
    /// when the ray escapes).
    pub fn sample<R: Radiance, T: Recorder>(
        &self,
        scene: &Scene,
        camera_ray: &Ray,
        wavelengths: &R::Wavelengths,
        rng: &mut Pcg32,
        recorder: &mut T,
        first_hit: &mut Option<FirstHit>,
    ) -> R {
        let mut path = PathState::<R>::start(*camera_ray, rng.clone());
        loop {
            path.draw_light_choice(scene);
            // A camera ray ends at the camera's far clip plane, where it has one, and passes through
            // area emitters under `hide_emitters` ([`first_camera_hit`]); every other query is unbounded.
            let hit = if path.depth == 0 && (self.hide_emitters || scene.camera.clips_far()) {
                first_camera_hit(scene, &path.ray, self.hide_emitters, &mut *recorder)
            } else {
                scene.aggregate.closest_hit_counted(
                    &path.ray,
                    f32::INFINITY,
                    |_| true,
                    &mut *recorder,
                )
            };
            let vertex = self.shade(scene, &mut path, hit, wavelengths, recorder, first_hit);
            if let Some((visibility, contribution)) = vertex.shadowed
                && visibility.holds(scene, recorder)
            {
                path.result += contribution;
            }
            if !vertex.continues {
                break;
            }
        }
        *rng = path.rng;
        path.result
    }

    /// The vertex the path's ray found (`hit`; `None` where it escaped): the emission it sees, weighted
    /// by MIS, then next-event estimation toward the light drawn before the ray was traced
    /// ([`PathState::draw_light_choice`]), returned with its shadow ray untraced, and the BSDF-sampled
    /// continuation and Russian roulette, which set the path's next ray. The caller traces the shadow ray
    /// and adds the contribution where it holds ([`Visibility::holds`]): one path at a time in
    /// [`PathTracer::sample`], or many at once by a lane search ([`super::wavefront`]).
    #[inline(always)]
    pub(crate) fn shade<R: Radiance, T: Recorder>(
        &self,
        scene: &Scene,
        path: &mut PathState<R>,
        hit: Option<(u32, crate::shapes::Candidate)>,
        wavelengths: &R::Wavelengths,
        recorder: &mut T,
        first_hit: &mut Option<FirstHit>,
    ) -> Vertex<R> {
        let ended = Vertex {
            shadowed: None,
            continues: false,
        };
        let ctx = BsdfContext::new(TransportMode::Radiance);
        let ray = path.ray;
        let depth = path.depth;
        let emitter_visible = depth > 0 || !self.hide_emitters;
        // ---- Emission seen by this ray (area light hit, or the environment on a miss) ----
        let Some((primitive, candidate)) = hit else {
            if emitter_visible && let Some(index) = scene.environment_light {
                let light = &scene.lights[index as usize];
                let radiance = light.environment_radiance(ray.direction);
                let weight = if path.previous_bsdf_delta {
                    1.0
                } else {
                    let light_pdf = scene.light_sampler.probability(index as usize)
                        * light.pdf_li(
                            path.previous_point,
                            ray.direction,
                            None,
                            &scene.aggregate.shapes,
                        );
                    power_heuristic(path.previous_bsdf_pdf, light_pdf)
                };
                path.result +=
                    path.throughput * scene.emission::<R>(index, radiance, wavelengths) * weight;
            }
            return ended;
        };
        // Only Mitsuba's BSDFs read uv (their textures); the physical materials' BSDFs are uniform or
        // textured at the 3-D point, so their hits skip the parameterisation. Computed into its own
        // variable, not into an `Option` with the primitive: moved out of that, the record was copied
        // with loads that straddled the stores `surface_at` had just made (a store-forwarding stall).
        let surface = scene.surface_at(primitive, &ray, &candidate);
        if emitter_visible
            && let Some((index, radiance, emitter_hit)) = scene.emitted(
                primitive,
                surface.point,
                surface.geometric_normal,
                -ray.direction,
            )
            && !radiance.is_black()
        {
            let weight = if path.previous_bsdf_delta {
                1.0
            } else {
                let light = &scene.lights[index as usize];
                let light_pdf = scene.light_sampler.probability(index as usize)
                    * light.pdf_li(
                        path.previous_point,
                        ray.direction,
                        Some(&emitter_hit),
                        &scene.aggregate.shapes,
                    );
                power_heuristic(path.previous_bsdf_pdf, light_pdf)
            };
            path.result +=
                path.throughput * scene.emission::<R>(index, radiance, wavelengths) * weight;
        }
        // Beer–Lambert absorption inside a physical dielectric: a segment that ends on the inner side of
        // such an object's surface ran through its interior (closed objects, not nested in one another;
        // the ray tree's media stack handles nesting).
        if ray.direction.dot(surface.geometric_normal) > 0.0
            && let Material::Dielectric(dielectric) =
                &scene.materials[scene.object_of(primitive).material as usize]
            && dielectric.interior.attenuates()
        {
            path.throughput *= dielectric
                .interior
                .transmittance::<R>(surface.t, wavelengths);
        }
        if R::WAVELENGTH_COUNT > 0
            && path.wavelength_nm.is_none()
            && let Material::Dielectric(dielectric) =
                &scene.materials[scene.object_of(primitive).material as usize]
            && dielectric.interior.is_dispersive()
        {
            path.throughput *= R::single_wavelength(0, R::WAVELENGTH_COUNT as f32);
            recorder.count_dispersive_split();
            path.wavelength_nm = R::wavelength_nm(wavelengths, 0);
        }
        let mut bsdf_storage = None;
        let bsdf = bsdf_at(
            scene,
            primitive,
            surface.point,
            path.wavelength_nm,
            &mut bsdf_storage,
        );
        if depth == 0 {
            *first_hit = Some(FirstHit {
                albedo: match bsdf {
                    Some(bsdf) if self.first_hit_albedo => bsdf.albedo(surface.uv),
                    _ => Rgb::BLACK,
                },
                normal: Vec3::from(surface.shading_normal),
                depth: surface.t,
            });
        }
        // Mitsuba: the path continues past this vertex only while depth + 1 < max_depth.
        if self.max_depth.is_some_and(|m| depth + 1 >= m) {
            return ended;
        }
        let Some(bsdf) = bsdf else { return ended };
        let frame = bsdf.shading_frame(Vec3::from(surface.shading_normal), surface.dpdu);
        let wo = frame.to_local(-ray.direction);
        // Where the shadow ray and the continuation start: both sides of the surface, offset once.
        let origins = SpawnOrigins::new(
            surface.point,
            surface.point_error.into(),
            surface.geometric_normal,
        );
        // ---- Next-event estimation ----
        // The light sample and its contribution come first (their random numbers are drawn before the
        // BSDF's), the shadow ray last, after the continuation is set up: that work then does not wait
        // behind the shadow ray's traversal, whose mispredicted branches would discard it.
        let mut shadowed = None;
        if bsdf.is_purely_delta() {
            path.rng = path.before_light_draws.clone();
        } else if let Some((index, pick_probability, u_light, point)) = path.light_choice.take() {
            let light = &scene.lights[index];
            if let Some(sample) = light.sample_li_from(
                surface.point,
                u_light,
                point.as_ref(),
                &scene.aggregate.shapes,
            ) && sample.pdf > 0.0
                && !sample.arriving().is_black()
            {
                let wi_local = frame.to_local(sample.wi);
                let (f, bsdf_pdf) = bsdf.eval_pdf::<R>(&ctx, wo, wi_local, surface.uv, wavelengths);
                if !f.is_black() {
                    let light_pdf = sample.pdf * pick_probability;
                    let weight = if sample.delta {
                        1.0
                    } else {
                        power_heuristic(light_pdf, bsdf_pdf)
                    };
                    let contribution = path.throughput
                        * f
                        * (R::from_emission(
                            sample.radiance,
                            || light.measured_spectrum(),
                            wavelengths,
                        ) * sample.falloff)
                        * (weight / light_pdf);
                    shadowed = Some((
                        self.shadow_test(scene, surface.point, &origins, &sample, recorder),
                        contribution,
                    ));
                }
            }
        }
        // ---- BSDF sampling ----
        let u_lobe = path.rng.next_f32();
        let u = path.rng.next_2d();
        let continuation = bsdf.sample::<R>(&ctx, wo, surface.uv, u_lobe, u, wavelengths);
        let Some(sample) = continuation else {
            return Vertex {
                shadowed,
                continues: false,
            };
        };
        let wi = frame.to_world(sample.wi);
        recorder.count_ray(RayKind::PathBounce);
        // A bounce to the other side of the surface is a transmission (refraction).
        recorder.count_ray(if sample.wi.z * wo.z < 0.0 {
            RayKind::Refracted
        } else {
            RayKind::Reflected
        });
        path.throughput *= sample.weight;
        path.eta *= sample.eta;
        path.previous_point = surface.point;
        path.previous_bsdf_pdf = sample.pdf;
        path.previous_bsdf_delta = sample.delta;
        path.ray = Ray::new(origins.toward(wi), wi);
        path.depth += 1;
        // ---- Russian roulette ----
        let throughput_max = path.throughput.max_component();
        let mut continues = throughput_max > 0.0;
        if continues && path.depth >= self.rr_depth {
            let q = (throughput_max * path.eta * path.eta).min(0.95);
            if path.rng.next_f32() >= q {
                continues = false;
            } else {
                path.throughput = path.throughput * (1.0 / q);
            }
        }
        Vertex {
            shadowed,
            continues,
        }
    }

    /// The test of whether nothing blocks the way from the surface point `point` (whose ray origins are
    /// `origins`) to the light sample: its shadow ray, set up but not yet traced. In line: returned
    /// through memory, its ray was read back with wider loads than the stores that wrote it (a
    /// store-forwarding stall).
    #[inline(always)]
    fn shadow_test<T: Recorder>(
        &self,
        scene: &Scene,
        point: Vec3,
        origins: &SpawnOrigins,
        sample: &crate::lights::LightSampleLi,
        recorder: &mut T,
    ) -> Visibility {
        if !sample.casts_shadows || !scene.has_shadow_casters {
            return Visibility::Seen;
        }
        recorder.count_ray(RayKind::Shadow);
        match sample.target {
            Some(target) => match Ray::spawn_to_from(point, origins, target) {
                Some((ray, t_max)) => Visibility::Unless(ray, t_max),
                None => Visibility::Hidden,
            },
            None => Visibility::Unless(
                Ray::new(origins.toward(sample.wi), sample.wi),
                sample.distance,
            ),
        }
    }
}

/// Whether a light sample is seen from a path vertex, as far as is known before tracing its shadow ray.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Visibility {
    /// Seen without a test (the light casts no shadows, or nothing in the scene does).
    Seen,
    /// Hidden without a test (the shadow ray has no length).
    Hidden,
    /// Seen unless a shadow caster meets the ray before the parameter.
    Unless(Ray, f32),
}

impl Visibility {
    /// Whether the light sample is seen: the shadow ray traced, where there is one.
    #[inline(always)]
    pub(crate) fn holds<T: Recorder>(self, scene: &Scene, recorder: &mut T) -> bool {
        match self {
            Self::Seen => true,
            Self::Hidden => false,
            Self::Unless(ray, t_max) => {
                let casts = |p: u32| scene.primitive_casts_shadows[p as usize];
                !scene
                    .aggregate
                    .any_hit_counted(&ray, t_max, casts, recorder)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn power_heuristic_limits() {
        assert_eq!(power_heuristic(1.0, 1.0), 0.5);
        assert_eq!(power_heuristic(1.0, 0.0), 1.0);
        assert_eq!(power_heuristic(0.0, 1.0), 0.0);
        assert_eq!(power_heuristic(f32::INFINITY, 1.0), 1.0);
        assert!((power_heuristic(3.0, 1.0) - 0.9).abs() < 1e-6);
    }
}
