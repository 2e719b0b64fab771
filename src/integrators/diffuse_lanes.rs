//! The lane executor's vertices for the scenes it sees most, diffuse triangles lit by triangle area
//! lights (the Cornell box): [`super::path::PathTracer::shade`] specialised to them, every path's state in
//! structure-of-arrays lanes, so that a vertex is straight-line arithmetic on table lookups instead of
//! the general vertex's dispatch over materials, lights and media.
//!
//! It computes what the general vertex computes for these scenes, operation for operation: the same
//! surface point and error bound (`Triangle::surface_geometry`), emission and its MIS weight (through the
//! scene's own `emitted` and `pdf_li`), next-event estimation (the light point drawn as
//! `AreaLight::sample_point` draws it, seen through `AreaSample::seen_from` with `sample_li_at`'s checks;
//! Mitsuba's diffuse `eval` and `pdf`), cosine-weighted BSDF sampling in the normal's orthonormal basis, the
//! spawned origins of [`SpawnOrigins`] and Russian roulette, drawing the same random numbers in the same
//! order. [`DiffuseScene::for_scene`] says where it applies.

use std::f32::consts::FRAC_1_PI;

use glam::Vec3;

use super::path::{PathTracer, power_heuristic};
use crate::accel::triangle_lanes::{LANES, NO_PRIMITIVE};
use crate::bsdf::{Bsdf, Texture2d};
use crate::film::FirstHit;
use crate::lights::Light;
use crate::math::error_bounds::gamma;
use crate::math::ray::SurfacePoint;
use crate::math::sampling::Pcg32;
use crate::math::warp::{square_to_cosine_hemisphere, square_to_uniform_triangle};
use crate::math::{Ray, SpawnOrigins, orthonormal_basis};
use crate::radiance::{Radiance, Rgb};
use crate::scene::Scene;
use crate::shapes::{AreaSample, Candidate, Shape};

/// Per primitive, what a diffuse vertex reads.
#[derive(Clone, Debug)]
pub(crate) struct DiffuseScene {
    vertices: Vec<[Vec3; 3]>,
    geometric_normal: Vec<Vec3>,
    shading_normal: Vec<Vec3>,
    albedo: Vec<Rgb>,
    /// Whether the primitive belongs to an area light.
    emits: Vec<bool>,
    /// Per primitive, the density of its area samples, `1/area`.
    area_pdf: Vec<f32>,
    /// Per light: its radiance.
    radiance: Vec<Rgb>,
}

/// A point drawn on an area light for the vertex a ray is about to find (`AreaLight::sample_point`
/// without the uv, which uniform emitters do not read).
#[derive(Clone, Copy, Debug)]
struct DrawnPoint {
    light: usize,
    pick_probability: f32,
    /// The point (its uv left zero).
    surface: AreaSample,
    /// Probability of the triangle it lies on.
    probability: f32,
}

impl DiffuseScene {
    /// The tables of `scene` where every primitive is a flat-shaded triangle (no interpolated normals)
    /// with a uniform diffuse BSDF, every light is an area light on triangles, there is no environment,
    /// and no dielectric attenuates or disperses (none is there).
    pub(crate) fn for_scene(scene: &Scene) -> Option<Self> {
        if scene.environment_light.is_some()
            || !scene.lights.iter().all(|l| matches!(l, Light::Area(_)))
        {
            return None;
        }
        let mut tables = Self {
            vertices: Vec::new(),
            geometric_normal: Vec::new(),
            shading_normal: Vec::new(),
            albedo: Vec::new(),
            emits: Vec::new(),
            area_pdf: Vec::new(),
            radiance: Vec::new(),
        };
        for light in &scene.lights {
            let Light::Area(area) = light else {
                return None;
            };
            tables.radiance.push(area.radiance.rgb());
        }
        for (primitive, shape) in scene.aggregate.shapes.iter().enumerate() {
            let Shape::Triangle(triangle) = shape else {
                return None;
            };
            let material = scene.object_of(primitive as u32).material as usize;
            let Some(Bsdf::Diffuse(diffuse)) = scene.material_bsdfs.get(material)?.as_ref() else {
                return None;
            };
            let Texture2d::Constant(albedo) = diffuse.reflectance() else {
                return None;
            };
            // Flat faces only: a hit's shading normal is then the face's, whatever the barycentrics.
            let shading = triangle.uniform_shading_normal()?;
            tables.vertices.push(triangle.vertices());
            tables.geometric_normal.push(triangle.geometric_normal());
            tables.shading_normal.push(shading);
            tables.albedo.push(*albedo);
            tables
                .emits
                .push(scene.emitter_of(primitive as u32).is_some());
            tables.area_pdf.push(triangle.area_pdf());
        }
        Some(tables)
    }
}

/// The paths in the lanes, component by component.
pub(crate) struct DiffuseLanes {
    /// Whether the lane holds a path.
    pub(crate) active: [bool; LANES],
    /// The pixel of the tile each path belongs to.
    pub(crate) pixel: [usize; LANES],
    pub(crate) rng: [Pcg32; LANES],
    throughput: [Rgb; LANES],
    pub(crate) result: [Rgb; LANES],
    pub(crate) ray: [Ray; LANES],
    previous_point: [Vec3; LANES],
    previous_pdf: [f32; LANES],
    previous_delta: [bool; LANES],
    pub(crate) depth: [u32; LANES],
    /// The primitive each ray leaves.
    pub(crate) leaving: [u32; LANES],
    pub(crate) first_hit: [Option<FirstHit>; LANES],
    /// The light point drawn for the vertex each ray will find, where one was.
    light: [Option<DrawnPoint>; LANES],
}

/// The drawn light point seen from `reference` (`AreaSample::seen_from`, then `AreaLight::sample_li_at`'s
/// checks): the unit direction toward it and the density per solid angle of drawing it (the light's
/// pick left out); `None` where the point cannot light `reference`.
#[inline(always)]
fn seen_from(drawn: &DrawnPoint, reference: Vec3) -> Option<(Vec3, f32)> {
    let sample = drawn.surface.seen_from(reference)?;
    // Only the front side emits.
    if drawn.surface.normal.dot(-sample.wi) <= 0.0 {
        return None;
    }
    let pdf = sample.pdf * drawn.probability;
    (pdf > 0.0 && pdf.is_finite()).then_some((sample.wi, pdf))
}

/// A shadow ray set up by a vertex and the contribution it lets through.
pub(crate) type Shadowed = Option<(Ray, f32, u32, Rgb)>;

impl DiffuseLanes {
    /// Empty lanes.
    pub(crate) fn new() -> Self {
        Self {
            active: [false; LANES],
            pixel: [0; LANES],
            rng: std::array::from_fn(|_| Pcg32::new(0, 0)),
            throughput: [Rgb::WHITE; LANES],
            result: [Rgb::BLACK; LANES],
            ray: [Ray::new(Vec3::ZERO, Vec3::Z); LANES],
            previous_point: [Vec3::ZERO; LANES],
            previous_pdf: [1.0; LANES],
            previous_delta: [true; LANES],
            depth: [0; LANES],
            leaving: [NO_PRIMITIVE; LANES],
            first_hit: [None; LANES],
            light: [None; LANES],
        }
    }

    /// Starts lane `lane` on camera ray `ray` with the sample's stream `rng`, for tile pixel `pixel`.
    pub(crate) fn start(&mut self, lane: usize, ray: Ray, rng: Pcg32, pixel: usize) {
        self.active[lane] = true;
        self.pixel[lane] = pixel;
        self.rng[lane] = rng;
        self.throughput[lane] = Rgb::WHITE;
        self.result[lane] = Rgb::BLACK;
        self.ray[lane] = ray;
        self.previous_point[lane] = ray.origin;
        self.previous_pdf[lane] = 1.0;
        self.previous_delta[lane] = true;
        self.depth[lane] = 0;
        self.leaving[lane] = NO_PRIMITIVE;
        self.first_hit[lane] = None;
    }

    /// [`super::path::PathState::draw_light_choice`] for every active lane: a light, then a triangle of
    /// it by area and a point uniform on that (`AreaLight::sample_point`, `Triangle::sample_area`).
    pub(crate) fn draw_light_choices(&mut self, scene: &Scene, tables: &DiffuseScene) {
        for lane in 0..LANES {
            if !self.active[lane] {
                continue;
            }
            let rng = &mut self.rng[lane];
            self.light[lane] = scene.light_sampler.pick(rng.next_f32()).and_then(
                |(light, pick_probability, _)| {
                    let u = rng.next_2d();
                    let Light::Area(area) = &scene.lights[light] else {
                        return None;
                    };
                    let (index, probability, reused) = area.selection().sample_discrete(u.x);
                    let primitive = area.primitives.start as usize + index;
                    let [p0, p1, p2] = tables.vertices[primitive];
                    let b = square_to_uniform_triangle(glam::Vec2::new(reused, u.y));
                    let b0 = (1.0 - b.x - b.y).max(0.0);
                    Some(DrawnPoint {
                        light,
                        pick_probability,
                        surface: AreaSample {
                            point: b0 * p0 + b.x * p1 + b.y * p2,
                            point_error: gamma(6)
                                * ((b0 * p0).abs() + (b.x * p1).abs() + (b.y * p2).abs()),
                            normal: tables.geometric_normal[primitive],
                            pdf: tables.area_pdf[primitive],
                            uv: glam::Vec2::ZERO,
                        },
                        probability,
                    })
                },
            );
        }
    }

    /// The vertex lane `lane`'s ray found (`hit`), as [`PathTracer::shade`] computes it for a diffuse
    /// triangle: returns the shadow ray (ray, limit, primitive it leaves, contribution) and whether the
    /// path goes on.
    #[inline(always)]
    pub(crate) fn shade(
        &mut self,
        lane: usize,
        scene: &Scene,
        tables: &DiffuseScene,
        path_tracer: &PathTracer,
        hit: Option<(u32, Candidate)>,
    ) -> (Shadowed, bool) {
        let Some((primitive, candidate)) = hit else {
            return (None, false);
        };
        let index = primitive as usize;
        let ray = self.ray[lane];
        let depth = self.depth[lane];
        // Triangle::surface_geometry.
        let [p0, p1, p2] = tables.vertices[index];
        let [b1, b2] = candidate.payload;
        let b0 = (1.0 - b1 - b2).max(0.0);
        let point = b0 * p0 + b1 * p1 + b2 * p2;
        let point_error = gamma(7) * ((b0 * p0).abs() + (b1 * p1).abs() + (b2 * p2).abs());
        let geometric_normal = tables.geometric_normal[index];
        let shading_normal = tables.shading_normal[index];
        let albedo = tables.albedo[index];
        if tables.emits[index]
            && let Some((light, radiance, emitter_hit)) =
                scene.emitted(primitive, point, geometric_normal, -ray.direction)
            && !radiance.is_black()
        {
            let weight = if self.previous_delta[lane] {
                1.0
            } else {
                let light_pdf = scene.light_sampler.probability(light as usize)
                    * scene.lights[light as usize].pdf_li(
                        self.previous_point[lane],
                        ray.direction,
                        Some(&emitter_hit),
                        &scene.aggregate.shapes,
                    );
                power_heuristic(self.previous_pdf[lane], light_pdf)
            };
            self.result[lane] +=
                self.throughput[lane] * scene.emission::<Rgb>(light, radiance, &()) * weight;
        }
        if depth == 0 {
            self.first_hit[lane] = Some(FirstHit {
                albedo: if path_tracer.first_hit_albedo {
                    albedo
                } else {
                    Rgb::BLACK
                },
                normal: shading_normal,
                depth: candidate.t,
            });
        }
        if path_tracer.max_depth.is_some_and(|m| depth + 1 >= m) {
            return (None, false);
        }
        // ShadingFrame::from_normal.
        let (s, t) = orthonormal_basis(shading_normal);
        let to_local = |v: Vec3| Vec3::new(v.dot(s), v.dot(t), v.dot(shading_normal));
        let wo = to_local(-ray.direction);
        let origins = SpawnOrigins::new(point, point_error, geometric_normal);
        let mut shadowed = None;
        if let Some(drawn) = self.light[lane].take()
            && let Some((light_wi, light_pdf)) = seen_from(&drawn, point)
        {
            let radiance = tables.radiance[drawn.light];
            if !radiance.is_black() {
                let pick_probability = drawn.pick_probability;
                let wi = to_local(light_wi);
                // Mitsuba's diffuse eval and pdf (bsdf::Diffuse).
                let (f, bsdf_pdf) = if wo.z > 0.0 && wi.z > 0.0 {
                    (albedo * (FRAC_1_PI * wi.z), FRAC_1_PI * wi.z)
                } else {
                    (Rgb::BLACK, 0.0)
                };
                if !f.is_black() {
                    let light_pdf = light_pdf * pick_probability;
                    let weight = power_heuristic(light_pdf, bsdf_pdf);
                    // (The general vertex's radiance · falloff, the falloff 1: the same value.)
                    let contribution = self.throughput[lane] * f * radiance * (weight / light_pdf);
                    if !scene.has_shadow_casters {
                        self.result[lane] += contribution;
                    } else if let Some((shadow, t_max)) = Ray::spawn_to_from(
                        point,
                        &origins,
                        SurfacePoint {
                            point: drawn.surface.point,
                            error: drawn.surface.point_error,
                            normal: drawn.surface.normal,
                        },
                    ) {
                        shadowed = Some((shadow, t_max, primitive, contribution));
                    }
                }
            }
        }
        // Diffuse::sample.
        let rng = &mut self.rng[lane];
        let _u_lobe = rng.next_f32();
        let u = rng.next_2d();
        if !(wo.z > 0.0) {
            return (shadowed, false);
        }
        let wi = square_to_cosine_hemisphere(u);
        let pdf = FRAC_1_PI * wi.z;
        if !(pdf > 0.0) {
            return (shadowed, false);
        }
        let wi = s * wi.x + t * wi.y + shading_normal * wi.z;
        let mut throughput = self.throughput[lane] * albedo;
        self.previous_point[lane] = point;
        self.previous_pdf[lane] = pdf;
        self.previous_delta[lane] = false;
        self.ray[lane] = Ray::new(origins.toward(wi), wi);
        self.leaving[lane] = primitive;
        let depth = depth + 1;
        self.depth[lane] = depth;
        // Russian roulette (η stays 1 at diffuse vertices).
        let throughput_max = throughput.max_component();
        let mut continues = throughput_max > 0.0;
        if continues && depth >= path_tracer.rr_depth {
            let q = (throughput_max * 1.0 * 1.0).min(0.95);
            if rng.next_f32() >= q {
                continues = false;
            } else {
                throughput = throughput * (1.0 / q);
            }
        }
        self.throughput[lane] = throughput;
        (shadowed, continues)
    }
}
