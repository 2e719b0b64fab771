//! The render plan: what a built scene calls for and the cheapest simulation that renders it.
//!
//! [`findings`] derives the effects a scene calls for ([`Effect`]), each with the materials, objects and
//! lights calling for it and the integrators that render it; [`choose`] picks the integrator, the radiance
//! representation and the ray kinds that can be spawned, with reasons, and says what a forced integrator
//! drops; [`json`] writes the plan for `prism info --json` and the EXR header.
//!
//! Layering: the plan reads a built [`crate::scene::Scene`] and names [`crate::integrators::RayKind`]s; it
//! does no I/O. The binary (`prism info`, `prism render`) and tests import it; the renderer core
//! (`render`, `integrators`, `film`) never does: applying a plan is setting
//! [`crate::scene::RenderSettings::integrator`] before [`crate::integrators::Integrator::for_scene`].

pub mod choose;
pub mod effect;
pub mod findings;
pub mod json;

pub use choose::{Plan, RadianceKind, integrator_name};
pub use effect::{Effect, EffectUse, Finding, Support};
pub use json::{plan_json, plan_summary_json};

use crate::scene::Scene;
use crate::scene::description::IntegratorChoice;

/// Computes the plan and applies it: unless the scene file or the command line chose the integrator, the
/// scene's settings take the plan's. Returns the plan.
pub fn apply(scene: &mut Scene) -> Plan {
    let plan = Plan::for_scene(scene);
    if scene.settings.integrator_choice == IntegratorChoice::FrontEndDefault {
        scene.settings.integrator = plan.integrator;
    }
    plan
}
