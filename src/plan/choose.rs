//! Choosing the plan from the findings: the integrator, the radiance representation and the ray kinds
//! that can be spawned, each with its reasons; and what a forced integrator drops.
//!
//! Integrator rules:
//! 1. The scene file's or the command line's integrator stands ([`IntegratorChoice`]); the plan still says
//!    what it drops.
//! 2. Otherwise, the ray tree when it renders every finding exactly (only delta lights reach the diffuse
//!    surfaces, no interreflection within the depth, no glossy reflection of other objects, no delta lobes of
//!    Mitsuba BSDFs): it is deterministic and traces the fewest rays.
//! 3. Otherwise the path tracer when it renders every finding.
//! 4. Otherwise (no integrator renders everything): the ray tree when classic (POV-Ray) materials are used,
//!    which the path tracer renders black; else the one dropping fewer effects, the path tracer on a tie.
//!
//! Radiance: RGB, unless dispersion or spectral data is found (`super::findings::dispersion_sources`,
//! `super::findings::spectral_sources`); `RadianceKind::mode` is the variant `prism render` runs
//! when `--spectral` forces none.

use super::effect::{Effect, EffectUse, Finding, group};
use super::findings::delivers_light;
use crate::integrators::RayKind;
use crate::lights::Light;
use crate::materials::Material;
use crate::scene::Scene;
use crate::scene::description::{IntegratorChoice, IntegratorKind};

/// How radiance is represented.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RadianceKind {
    /// Linear Rec.709 RGB.
    Rgb,
    /// Sampled wavelengths.
    Spectral,
}

impl RadianceKind {
    /// `rgb` or `spectral`.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Rgb => "rgb",
            Self::Spectral => "spectral",
        }
    }
}

/// The command-line name of an integrator: `whitted` or `path`.
#[must_use]
pub fn integrator_name(kind: IntegratorKind) -> &'static str {
    match kind {
        IntegratorKind::RayTree => "whitted",
        IntegratorKind::Path => "path",
    }
}

/// Who chose the integrator, in words: `plan`, `scene`, `command line`.
#[must_use]
pub fn choice_name(choice: IntegratorChoice) -> &'static str {
    match choice {
        IntegratorChoice::FrontEndDefault => "plan",
        IntegratorChoice::Scene => "scene",
        IntegratorChoice::CommandLine => "command line",
    }
}

/// The render plan of a scene.
#[derive(Clone, Debug, PartialEq)]
pub struct Plan {
    /// Every finding, in scene order.
    pub findings: Vec<Finding>,
    /// The findings grouped by effect.
    pub effects: Vec<EffectUse>,
    /// The integrator that renders: the plan's own choice unless the scene or command line forced one.
    pub integrator: IntegratorKind,
    /// Who chose `integrator`.
    pub chosen_by: IntegratorChoice,
    /// What the plan itself would choose.
    pub automatic: IntegratorKind,
    /// How radiance is represented.
    pub radiance: RadianceKind,
    /// The ray kinds `integrator` can spawn on this scene (a superset: a kind left out is never spawned).
    pub rays: Vec<RayKind>,
    /// Why, one sentence each.
    pub reasons: Vec<String>,
    /// Effects the scene calls for that `integrator` does not simulate.
    pub dropped: Vec<EffectUse>,
}

impl Plan {
    /// The plan for a built scene, honouring the integrator its settings were forced to.
    #[must_use]
    pub fn for_scene(scene: &Scene) -> Self {
        let findings = super::findings::findings(scene);
        let all: Vec<&Finding> = findings.iter().collect();
        let effects = group(&all);
        let dropped_by = |kind: IntegratorKind| -> Vec<EffectUse> {
            let missing: Vec<&Finding> = findings
                .iter()
                .filter(|f| match kind {
                    IntegratorKind::RayTree => !f.support.ray_tree,
                    IntegratorKind::Path => !f.support.path,
                })
                .collect();
            group(&missing)
        };
        let tree_drops = dropped_by(IntegratorKind::RayTree);
        let path_drops = dropped_by(IntegratorKind::Path);
        let mut reasons = Vec::new();
        let describe = |uses: &[EffectUse]| {
            uses.iter()
                .map(|u| format!("{} ({})", u.effect.name(), u.sources.join("; ")))
                .collect::<Vec<_>>()
                .join(", ")
        };
        let automatic = if tree_drops.is_empty() {
            reasons.push(
                "the ray tree renders every effect the scene calls for exactly (only point and \
                 directional lights reach its diffuse surfaces, no interreflection within the depth): \
                 it is deterministic and traces the fewest rays"
                    .to_owned(),
            );
            IntegratorKind::RayTree
        } else if path_drops.is_empty() {
            reasons.push(format!(
                "path tracing, since the ray tree does not simulate {}",
                describe(&tree_drops)
            ));
            IntegratorKind::Path
        } else if path_drops
            .iter()
            .any(|u| u.effect == Effect::ClassicMaterials)
        {
            reasons.push(format!(
                "the ray tree, since the path tracer renders classic (POV-Ray) materials black; it does \
                 not simulate {}",
                describe(&tree_drops)
            ));
            IntegratorKind::RayTree
        } else {
            let kind = if tree_drops.len() < path_drops.len() {
                IntegratorKind::RayTree
            } else {
                IntegratorKind::Path
            };
            reasons.push(format!(
                "no integrator renders every effect: the ray tree drops {}; the path tracer drops {}; \
                 chose {}, which drops fewer (the path tracer on a tie)",
                describe(&tree_drops),
                describe(&path_drops),
                integrator_name(kind)
            ));
            kind
        };
        let chosen_by = scene.settings.integrator_choice;
        let integrator = match chosen_by {
            IntegratorChoice::FrontEndDefault => automatic,
            IntegratorChoice::Scene | IntegratorChoice::CommandLine => scene.settings.integrator,
        };
        if chosen_by != IntegratorChoice::FrontEndDefault {
            reasons.push(format!(
                "{} forces {} (the plan would choose {})",
                match chosen_by {
                    IntegratorChoice::Scene => "the scene file",
                    _ => "--integrator",
                },
                integrator_name(integrator),
                integrator_name(automatic)
            ));
        }
        if integrator == IntegratorKind::RayTree && scene.settings.cutoff > 0.0 {
            reasons.push(match scene.settings.cutoff_rule {
                crate::scene::description::CutoffRule::Weight => format!(
                    "the ray tree prunes branches whose weight is below the cutoff {} (POV-Ray's adc_bailout)",
                    scene.settings.cutoff
                ),
                crate::scene::description::CutoffRule::Contribution => format!(
                    "the ray tree prunes branches whose largest possible contribution (weight × the scene's \
                     radiance bound) is below the cutoff {}",
                    scene.settings.cutoff
                ),
            });
        }
        let spectral = effects
            .iter()
            .any(|u| matches!(u.effect, Effect::Dispersion | Effect::SpectralData));
        let radiance = if spectral {
            reasons.push("spectral radiance: the scene has dispersion or spectral data".to_owned());
            RadianceKind::Spectral
        } else {
            reasons.push(
                "RGB radiance: no dispersion and no spectral data, so RGB is exact".to_owned(),
            );
            RadianceKind::Rgb
        };
        let (rays, ray_reasons) = ray_kinds(scene, integrator);
        reasons.extend(ray_reasons);
        let dropped = match integrator {
            IntegratorKind::RayTree => tree_drops,
            IntegratorKind::Path => path_drops,
        };
        Self {
            findings,
            effects,
            integrator,
            chosen_by,
            automatic,
            radiance,
            rays,
            reasons,
            dropped,
        }
    }

    /// One warning per dropped effect, naming the effect and what calls for it (printed by the binary).
    #[must_use]
    pub fn warnings(&self) -> Vec<String> {
        let who = match self.chosen_by {
            IntegratorChoice::FrontEndDefault => "the plan's",
            IntegratorChoice::Scene => "the scene's",
            IntegratorChoice::CommandLine => "--integrator",
        };
        let integrator = match self.integrator {
            IntegratorKind::RayTree => "whitted (the ray tree)",
            IntegratorKind::Path => "path (the path tracer)",
        };
        self.dropped
            .iter()
            .map(|u| {
                format!(
                    "{who} {integrator} does not simulate {} ({}), called for by {}",
                    u.effect.description(),
                    u.effect.name(),
                    u.sources.join("; ")
                )
            })
            .collect()
    }

    /// One warning per effect that RGB radiance cannot render (dispersion, spectral data), for a render
    /// forced to RGB with `--spectral off`.
    #[must_use]
    pub fn rgb_warnings(&self) -> Vec<String> {
        self.effects
            .iter()
            .filter(|u| matches!(u.effect, Effect::Dispersion | Effect::SpectralData))
            .map(|u| {
                format!(
                    "RGB radiance does not simulate {} ({}), called for by {}; render with --spectral on",
                    u.effect.description(),
                    u.effect.name(),
                    u.sources.join("; ")
                )
            })
            .collect()
    }

    /// The effect names, in order.
    #[must_use]
    pub fn effect_names(&self) -> Vec<&'static str> {
        self.effects.iter().map(|u| u.effect.name()).collect()
    }
}

/// The ray kinds an integrator can spawn on a scene, and why each absent kind is absent. Superset rules:
/// a kind is listed whenever some used material and light could spawn it.
fn ray_kinds(scene: &Scene, integrator: IntegratorKind) -> (Vec<RayKind>, Vec<String>) {
    let used: Vec<&Material> = {
        let mut indices: Vec<u32> = scene.objects.iter().map(|o| o.material).collect();
        indices.sort_unstable();
        indices.dedup();
        indices
            .into_iter()
            .filter_map(|m| scene.materials.get(m as usize))
            .collect()
    };
    let secondary = scene.settings.max_depth >= 2;
    let transmissive: Vec<f32> = scene
        .objects
        .iter()
        .filter_map(|o| match &scene.materials[o.material as usize] {
            Material::Dielectric(d) => Some(d.interior.ior),
            Material::Classic(c) if c.pigment.may_be_transparent() => Some(c.interior.ior),
            _ => None,
        })
        .collect();
    let nested = transmissive.len() >= 2;
    let mut rays = vec![RayKind::Primary];
    let mut reasons = Vec::new();
    let mut decide = |kind: RayKind, spawned: bool, why_not: &str| {
        if spawned {
            rays.push(kind);
        } else {
            reasons.push(format!("no {} rays: {why_not}", kind.name()));
        }
    };
    let shadowing = |light: &Light| light.casts_shadows() && delivers_light(light);
    match integrator {
        IntegratorKind::RayTree => {
            let lit_materials = used.iter().any(|m| {
                matches!(
                    m,
                    Material::Classic(_) | Material::Lambertian(_) | Material::Bsdf(_)
                )
            });
            let shadow_lights = scene.lights.iter().any(|l| l.is_delta() && shadowing(l));
            decide(
                RayKind::Shadow,
                lit_materials && shadow_lights && scene.has_shadow_casters,
                if !scene.has_shadow_casters {
                    "no object casts shadows"
                } else if shadow_lights {
                    "no used material takes direct light"
                } else {
                    "no point or directional light casts shadows (all shadowless or dark)"
                },
            );
            let reflects = used.iter().any(|m| match m {
                Material::Conductor(_) | Material::Dielectric(_) => true,
                Material::Classic(c) => {
                    c.reflection.is_reflective() || c.pigment.may_be_transparent()
                }
                _ => false,
            });
            let depth_note = "max_depth is 1";
            decide(
                RayKind::Reflected,
                secondary && reflects,
                if secondary {
                    "no used material reflects"
                } else {
                    depth_note
                },
            );
            decide(
                RayKind::Refracted,
                secondary && (nested || transmissive.iter().any(|&ior| ior != 1.0)),
                if secondary {
                    "no used material refracts"
                } else {
                    depth_note
                },
            );
            decide(
                RayKind::Continued,
                secondary && (nested || transmissive.contains(&1.0)),
                if secondary {
                    "no index-matched transmissive surface"
                } else {
                    depth_note
                },
            );
            decide(
                RayKind::PathBounce,
                false,
                "the ray tree does not path trace",
            );
        }
        IntegratorKind::Path => {
            let scatters = |m: &&&Material| match m {
                Material::Lambertian(_) | Material::Conductor(_) | Material::Bsdf(_) => true,
                Material::Dielectric(d) => d.interior.ior != 1.0,
                Material::Classic(_) => false,
            };
            let samples_lights = used.iter().any(|m| match m {
                Material::Lambertian(_) => true,
                Material::Bsdf(b) => !b.is_purely_delta(),
                _ => false,
            });
            let shadow_lights = scene.lights.iter().any(shadowing);
            decide(
                RayKind::Shadow,
                samples_lights && shadow_lights && scene.has_shadow_casters,
                if !scene.has_shadow_casters {
                    "no object casts shadows"
                } else if shadow_lights {
                    "every used material is purely specular or classic (no light sampling)"
                } else {
                    "no light casts shadows (all shadowless or dark)"
                },
            );
            let bounces = used.iter().any(|m| scatters(&m));
            decide(
                RayKind::Reflected,
                bounces,
                "no used material scatters light",
            );
            let transmits = used.iter().any(|m| match m {
                Material::Dielectric(d) => d.interior.ior != 1.0,
                Material::Bsdf(b) => b.has_transmission(),
                _ => false,
            });
            decide(
                RayKind::Refracted,
                transmits,
                "no used material transmits light",
            );
            decide(
                RayKind::Continued,
                false,
                "the path tracer does not spawn them",
            );
            decide(
                RayKind::PathBounce,
                bounces,
                "no used material scatters light",
            );
        }
    }
    (rays, reasons)
}
