//! Integrators: how radiance along a camera ray is computed. One interface, generic over the radiance type
//! and monomorphized per variant: the recursive ray tree and the path tracer. No I/O here.

mod diffuse_lanes;
pub mod path;
pub mod radiance_bound;
pub mod ray_counts;
pub mod ray_tree;
mod shadow_filter;
pub mod trace_record;
pub mod wavefront;

use crate::film::FirstHit;
use crate::math::Ray;
use crate::math::sampling::Pcg32;
use crate::radiance::Radiance;
use crate::scene::Scene;
use crate::scene::description::IntegratorKind;

pub use path::PathTracer;
pub use ray_counts::{CountRays, RayCounts, RayKind};
pub use ray_tree::RayTree;
pub use trace_record::{NoRecord, Recorder, TraceNode, TraceTree};

/// Every integrator, dispatched by `match`.
#[derive(Clone, Debug, PartialEq)]
pub enum Integrator {
    /// The classic recursive ray tree (Whitted).
    RayTree(RayTree),
    /// Unidirectional path tracing with next-event estimation and MIS (Mitsuba's `path`).
    Path(PathTracer),
}

impl Integrator {
    /// The integrator a scene's settings ask for.
    #[must_use]
    pub fn for_scene(scene: &Scene) -> Self {
        let settings = &scene.settings;
        match settings.integrator {
            IntegratorKind::RayTree => Self::RayTree(RayTree::for_scene(scene)),
            // `max_depth` counts surface interactions; Mitsuba's counts path segments, one more.
            IntegratorKind::Path => Self::Path(PathTracer {
                max_depth: settings.max_depth.checked_add(1),
                rr_depth: settings.rr_depth,
                hide_emitters: settings.hide_emitters,
                first_hit_albedo: true,
            }),
        }
    }

    /// Whether camera-ray first hits report their material's albedo (the `albedo` AOV; on by default).
    /// Only the path tracer skips it when off, saving a BSDF evaluation per camera ray; the image itself
    /// is unchanged.
    pub fn set_first_hit_albedo(&mut self, enabled: bool) {
        if let Self::Path(path) = self {
            path.first_hit_albedo = enabled;
        }
    }

    /// Whether camera rays that hit nothing still show something, so that every sample covers its pixel
    /// (alpha 1): the ray tree shows the environment light or the background colour (transparent only
    /// where that is black); the path tracer shows the environment light unless `hide_emitters`, and
    /// nothing otherwise (Mitsuba 3's rule: its `path` starts `valid_ray` as
    /// `!hide_emitters && environment`). Elsewhere alpha is the primary rays' coverage, and the colour,
    /// which then holds nothing from the background, is premultiplied by it as OpenEXR expects.
    #[must_use]
    pub fn background_is_opaque(&self, scene: &Scene) -> bool {
        match self {
            Self::RayTree(_) => {
                scene.environment_light.is_some() || scene.background != crate::radiance::Rgb::BLACK
            }
            Self::Path(path) => scene.environment_light.is_some() && !path.hide_emitters,
        }
    }

    /// Name recorded in output metadata.
    #[must_use]
    pub fn name(&self) -> &'static str {
        match self {
            Self::RayTree(_) => "ray_tree",
            Self::Path(_) => "path",
        }
    }

    /// Radiance along one camera ray, its first-hit AOVs written to `first_hit`, which must be `None` on
    /// entry and stays so when the ray escapes (written in place, not returned with the radiance: see
    /// docs/performance.md, 2026-12-24's third session). `recorder` sees every node of the ray tree; `rng`
    /// is the sample's own random stream (the path tracer's; the ray tree is deterministic).
    #[inline]
    pub fn sample<R: Radiance, T: Recorder>(
        &self,
        scene: &Scene,
        ray: &Ray,
        wavelengths: &R::Wavelengths,
        rng: &mut Pcg32,
        recorder: &mut T,
        first_hit: &mut Option<FirstHit>,
    ) -> R {
        recorder.count_ray(RayKind::Primary);
        recorder.count_wavelengths(R::WAVELENGTH_COUNT as u64);
        match self {
            Self::RayTree(tree) => {
                tree.sample::<R, T>(scene, ray, wavelengths, recorder, first_hit)
            }
            Self::Path(path) => {
                path.sample::<R, T>(scene, ray, wavelengths, rng, recorder, first_hit)
            }
        }
    }
}
