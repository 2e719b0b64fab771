//! Integrators: how radiance along a camera ray is computed. One interface, generic over the radiance type
//! and monomorphized per variant; the recursive ray tree now, the path tracer joins it later. No I/O here.

pub mod ray_tree;
pub mod trace_record;

use crate::film::FilmSample;
use crate::math::Ray;
use crate::radiance::Radiance;
use crate::scene::Scene;

pub use ray_tree::RayTree;
pub use trace_record::{NoRecord, Recorder, TraceNode, TraceTree};

/// Every integrator, dispatched by `match`.
#[derive(Clone, Debug, PartialEq)]
pub enum Integrator {
    /// The classic recursive ray tree (Whitted).
    RayTree(RayTree),
}

impl Integrator {
    /// The integrator a scene's settings ask for.
    #[must_use]
    pub fn for_scene(scene: &Scene) -> Self {
        Self::RayTree(RayTree {
            max_depth: scene.settings.max_depth,
            cutoff: scene.settings.cutoff,
        })
    }

    /// Name recorded in output metadata.
    #[must_use]
    pub fn name(&self) -> &'static str {
        match self {
            Self::RayTree(_) => "ray_tree",
        }
    }

    /// Radiance and first-hit AOVs along one camera ray; `recorder` sees every node of the ray tree.
    #[inline]
    pub fn sample<R: Radiance, T: Recorder>(
        &self,
        scene: &Scene,
        ray: &Ray,
        wavelengths: &R::Wavelengths,
        recorder: &mut T,
    ) -> (R, FilmSample) {
        match self {
            Self::RayTree(tree) => tree.sample::<R, T>(scene, ray, wavelengths, recorder),
        }
    }
}
