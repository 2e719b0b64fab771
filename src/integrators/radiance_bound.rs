//! An upper bound on the radiance a branch of the ray tree can return, for the contribution cutoff
//! ([`CutoffRule::Contribution`]): a child branch of weight `w` whose bound is `B` changes the sample's
//! radiance by at most `w·B` in every channel when it is not traced, so pruning it when `w·B < cutoff`
//! bounds the visible error of each pruned branch by the cutoff.
//!
//! The bound is per scene and per number of levels of children a hit may still spawn, built up from the
//! leaves. With `B₀ = 0` (a branch refused by the depth limit returns black) and `L` any radiance
//! component:
//!
//! ```text
//! B_{k+1} = max( escaped,  media · (emitted + max over used materials m of hit_m(B_k)) )
//! ```
//!
//! - `escaped`: the environment light's largest radiance when the scene has one, else the background's.
//! - `emitted`: the largest radiance of any area light (added at any hit: loose, never too small).
//! - `media`: the largest transmittance of any interior (1 for Beer–Lambert; POV-Ray's fade can exceed 1
//!   only with a `fade_color` above 1).
//! - `lights`: Σ over point and directional lights of the largest colour component times the largest
//!   radial attenuation (`1/a0` for `1/(a0 + a1·d + a2·d²)`, 2 for POV-Ray's fade): **infinite for
//!   inverse-square lights** (`a0 = 0`), whose arriving light has no bound without the distance to the
//!   nearest surface; the contribution cutoff then prunes only branches of weight 0.
//! - classic (POV-Ray) material, `P` its largest pigment component, `o` its largest opacity `1 − f − t`,
//!   `F` its largest filter `P·f + t`, `ρ` its largest reflection `max(min, max)` (times `max(P, 1)` when
//!   metallic), `a` its fade bound: `hit = P·(ambient·ambient_light + emission)·o + lights·(diffuse·P·o +
//!   (phong + specular)·max(P, 1)) + max(a·F·B + ρ·B, a·B under total internal reflection)`.
//! - Lambertian: `max albedo/π · lights`; conductor: its largest reflectance times `B`; smooth dielectric:
//!   `max(1, η²)·B` with `η` the largest ratio of two indices in the scene (the `η_i²/η_t²` radiance
//!   scaling); Mitsuba BSDFs: their delta lobes spawn nothing in the ray tree, their other lobes are lit by
//!   the delta lights through `f`, which has no finite bound for glossy lobes: infinite when lit.
//!
//! Continued rays (straight through index-matched surfaces) use up no depth, so `2 ×` the transmitting
//! objects are added to the levels (a straight ray crosses a convex object's surface twice; non-convex
//! transmitting meshes can be crossed more often, which this does not cover). The bound covers RGB
//! transport exactly; POV-Ray's `reflection_exponent ≠ 1` (the reflected radiance raised to `1/e`) is
//! outside it. Each pruned branch is bounded on its own: a sample's error is at most the cutoff times the
//! number of branches pruned in its tree.

use crate::lights::{Attenuation, Light};
use crate::materials::{
    ConductorFresnel, Interior, InteriorAttenuation, Material, SurfaceColor, Texture,
};
use crate::scene::Scene;

#[cfg(doc)]
use crate::scene::description::CutoffRule;

/// Levels the bound table holds at most; a recursion that has not settled by then is unbounded beyond.
const MAX_LEVELS: usize = 512;

/// Upper bounds of the radiance (any RGB component) a ray can return, by the levels of children its hit
/// may still spawn.
#[derive(Clone, Debug, PartialEq)]
pub struct RadianceBounds {
    /// `levels[k]`: the bound with `k` levels of children allowed below the hit; constant beyond the end
    /// when `settled`, infinite beyond it otherwise.
    levels: Vec<f32>,
    /// Whether the recursion reached its fixed point within the table.
    settled: bool,
    /// Levels added for continued rays.
    extra_levels: u32,
}

impl RadianceBounds {
    /// No bound at all (every lookup is infinite).
    #[must_use]
    pub fn unbounded() -> Self {
        Self {
            levels: vec![f32::INFINITY],
            settled: true,
            extra_levels: 0,
        }
    }

    /// The bounds of `scene` (see the module documentation), for every depth up to `max_depth`.
    #[must_use]
    pub fn for_scene(scene: &Scene, max_depth: u32) -> Self {
        let extra_levels = 2 * u32::try_from(scene.transmitting_objects).unwrap_or(u32::MAX / 4);
        let wanted = (max_depth as usize)
            .saturating_add(extra_levels as usize)
            .saturating_add(1);
        let terms = SceneTerms::of(scene);
        let mut levels = vec![terms.hit_bound(0.0)];
        let mut settled = false;
        while levels.len() < wanted.min(MAX_LEVELS) {
            let previous = levels[levels.len() - 1];
            let next = terms.hit_bound(previous);
            levels.push(next);
            if !(next.is_finite()) || next <= previous {
                settled = true;
                break;
            }
        }
        if levels.len() >= wanted {
            settled = true;
        }
        Self {
            levels,
            settled,
            extra_levels,
        }
    }

    /// The bound for a ray whose hit is followed by at most `levels` levels of children (before the levels
    /// added for continued rays).
    #[must_use]
    pub fn below(&self, levels: u32) -> f32 {
        let index = levels.saturating_add(self.extra_levels) as usize;
        match self.levels.get(index) {
            Some(bound) => *bound,
            None if self.settled => self.levels[self.levels.len() - 1],
            None => f32::INFINITY,
        }
    }
}

/// The scene-wide terms of the recursion and each used material's `hit_m`.
struct SceneTerms {
    escaped: f32,
    emitted: f32,
    media: f32,
    materials: Vec<MaterialTerm>,
}

/// One material's `hit_m(B) = local + max(transmitted·B + reflected·B, internal·B)`.
struct MaterialTerm {
    local: f32,
    transmitted: f32,
    reflected: f32,
    internal: f32,
}

fn colours(texture: &Texture) -> Vec<SurfaceColor> {
    match texture {
        Texture::Solid(colour) => vec![*colour],
        Texture::Checker { even, odd, .. } => vec![*even, *odd],
    }
}

/// `factor · bound`, 0 when `factor` is 0 (so that an infinite bound times nothing is nothing, not NaN).
fn scaled(factor: f32, bound: f32) -> f32 {
    if factor > 0.0 { factor * bound } else { 0.0 }
}

fn largest(values: impl Iterator<Item = f32>) -> f32 {
    values.fold(
        0.0f32,
        |a, b| if b.is_nan() { f32::INFINITY } else { a.max(b) },
    )
}

fn attenuation_bound(attenuation: &Attenuation) -> f32 {
    match *attenuation {
        Attenuation::Polynomial([a0, _, _]) if a0 > 0.0 => 1.0 / a0,
        Attenuation::Polynomial(_) => f32::INFINITY,
        Attenuation::Fade { .. } => 2.0,
    }
}

fn interior_bound(interior: &Interior) -> f32 {
    match &interior.attenuation {
        InteriorAttenuation::None | InteriorAttenuation::Exponential { .. } => 1.0,
        InteriorAttenuation::Fade { color, .. } => color.max_value().max(1.0),
    }
}

// Lights and emitters with measured spectra (blackbody, tabulated) enter through their RGB stand-in: the
// bound is exact for RGB renders; in spectral renders such a light's value at one wavelength can exceed it.
impl SceneTerms {
    fn of(scene: &Scene) -> Self {
        let escaped = match scene.environment_light.map(|i| &scene.lights[i as usize]) {
            Some(Light::Constant(constant)) => constant.radiance.rgb().max_value(),
            Some(Light::EnvironmentMap(map)) => map.max_radiance(),
            _ => scene.background.max_value(),
        };
        let mut emitted = 0.0f32;
        let mut lights = 0.0f32;
        for light in &scene.lights {
            match light {
                Light::Area(area) => emitted = emitted.max(area.radiance.rgb().max_value()),
                Light::Point(point) => {
                    lights +=
                        point.intensity.rgb().max_value() * attenuation_bound(&point.attenuation);
                }
                Light::Directional(directional) => {
                    let attenuation = if directional.emitting_plane_point.is_some() {
                        attenuation_bound(&directional.attenuation)
                    } else {
                        1.0
                    };
                    lights += directional.irradiance.rgb().max_value() * attenuation;
                }
                Light::Constant(_) | Light::EnvironmentMap(_) => {}
            }
        }
        let used: Vec<&Material> = {
            let mut seen = vec![false; scene.materials.len()];
            for object in &scene.objects {
                if let Some(flag) = seen.get_mut(object.material as usize) {
                    *flag = true;
                }
            }
            scene
                .materials
                .iter()
                .zip(seen)
                .filter_map(|(m, used)| used.then_some(m))
                .collect()
        };
        // The largest ratio of the indices on two sides of an interface (1 outside every object).
        let iors: Vec<f32> = used
            .iter()
            .filter_map(|m| match m {
                Material::Classic(c) => Some(c.interior.ior),
                Material::Dielectric(d) => Some(d.interior.ior),
                _ => None,
            })
            .chain(std::iter::once(1.0))
            .collect();
        let (lowest, highest) = iors.iter().fold((f32::INFINITY, 0.0f32), |(lo, hi), &i| {
            (lo.min(i), hi.max(i))
        });
        let ior_ratio = if lowest > 0.0 {
            highest / lowest
        } else {
            f32::INFINITY
        };
        let media = largest(used.iter().map(|m| match m {
            Material::Classic(c) => interior_bound(&c.interior),
            Material::Dielectric(d) => interior_bound(&d.interior),
            _ => 1.0,
        }))
        .max(1.0);
        let ambient_light = scene.ambient_light;
        let materials = used
            .iter()
            .map(|material| match material {
                Material::Classic(c) => {
                    let colours = colours(&c.pigment);
                    let pigment = largest(colours.iter().map(|s| s.rgb.max_value()));
                    let opacity = largest(colours.iter().map(|s| 1.0 - s.filter - s.transmit));
                    let filter = largest(colours.iter().map(|s| s.transmitted().max_value()));
                    let transparent = colours.iter().any(SurfaceColor::is_transparent);
                    let ambient = (c.ambient * ambient_light + c.emission)
                        .max_value()
                        .max(0.0);
                    let highlights = c.phong.max(0.0) + c.specular.max(0.0);
                    let local = pigment * ambient * opacity
                        + scaled(
                            c.diffuse.max(0.0) * pigment * opacity + highlights * pigment.max(1.0),
                            lights,
                        );
                    let tint = if c.reflection.metallic > 0.0 {
                        pigment.max(1.0)
                    } else {
                        1.0
                    };
                    let reflected = if c.reflection.is_reflective() {
                        c.reflection
                            .min
                            .max_value()
                            .max(c.reflection.max.max_value())
                            * tint
                    } else {
                        0.0
                    };
                    let fade = interior_bound(&c.interior);
                    MaterialTerm {
                        local,
                        transmitted: if transparent { fade * filter } else { 0.0 },
                        reflected,
                        internal: if transparent && ior_ratio > 1.0 {
                            fade
                        } else {
                            0.0
                        },
                    }
                }
                Material::Lambertian(l) => MaterialTerm {
                    local: scaled(
                        largest(colours(&l.albedo).iter().map(|s| s.rgb.max_value()))
                            .max(l.measured.as_ref().map_or(0.0, |m| m.largest_value()))
                            * std::f32::consts::FRAC_1_PI,
                        lights,
                    ),
                    transmitted: 0.0,
                    reflected: 0.0,
                    internal: 0.0,
                },
                Material::Conductor(conductor) => MaterialTerm {
                    local: 0.0,
                    transmitted: 0.0,
                    reflected: match &conductor.fresnel {
                        ConductorFresnel::Constant(r) => r.max_value(),
                        // The larger of the stand-in (RGB mode) and the curve (spectral mode).
                        ConductorFresnel::Measured(m) => m.largest_value(),
                        // Fresnel reflectance of a complex index never exceeds 1.
                        ConductorFresnel::Complex { .. } => 1.0,
                    },
                    internal: 0.0,
                },
                Material::Dielectric(_) => MaterialTerm {
                    local: 0.0,
                    transmitted: 0.0,
                    reflected: (ior_ratio * ior_ratio).max(1.0),
                    internal: 0.0,
                },
                Material::Bsdf(bsdf) => MaterialTerm {
                    local: if bsdf.is_purely_delta() || lights == 0.0 {
                        0.0
                    } else {
                        f32::INFINITY
                    },
                    transmitted: 0.0,
                    reflected: 0.0,
                    internal: 0.0,
                },
            })
            .collect();
        Self {
            escaped,
            emitted,
            media,
            materials,
        }
    }

    /// `B_{k+1}` from `B_k = below`.
    fn hit_bound(&self, below: f32) -> f32 {
        let hits = largest(self.materials.iter().map(|m| {
            let children = (scaled(m.transmitted, below) + scaled(m.reflected, below))
                .max(scaled(m.internal, below));
            m.local + children
        }));
        self.escaped.max(scaled(self.media, self.emitted + hits))
    }
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use super::*;
    use crate::accel::Traversal;
    use crate::integrators::Integrator;
    use crate::radiance::Rgb;
    use crate::render::{RenderOptions, render};
    use crate::scene::build::build;
    use crate::scene::description::CutoffRule;

    /// A corridor of two facing half-silvered mirrors over a brightly lit floor: every hit on a mirror
    /// spawns exactly one child, so each sample's tree is a chain and prunes at most one branch.
    const CORRIDOR: &str = include_str!("../../tests/data/mirror-corridor.toml");

    fn render_corridor(cutoff: f32, rule: CutoffRule) -> (Vec<Rgb>, f32) {
        let mut description =
            crate::scene::toml_format::parse(CORRIDOR, Path::new("corridor.toml")).expect("parses");
        description.settings.cutoff = cutoff;
        description.settings.cutoff_rule = rule;
        let scene = build(&description, Traversal::Bvh).expect("builds");
        let integrator = Integrator::for_scene(&scene);
        let bound = RadianceBounds::for_scene(&scene, scene.settings.max_depth)
            .below(scene.settings.max_depth);
        let result =
            render::<Rgb>(&scene, &integrator, &RenderOptions::default()).expect("renders");
        let framebuffer = result.framebuffer;
        let pixels = (0..framebuffer.width * framebuffer.height)
            .map(|i| {
                Rgb::new(
                    framebuffer.red[i],
                    framebuffer.green[i],
                    framebuffer.blue[i],
                )
            })
            .collect();
        (pixels, bound)
    }

    fn largest_difference(a: &[Rgb], b: &[Rgb]) -> f32 {
        a.iter()
            .zip(b)
            .map(|(x, y)| (*x - *y).map(f32::abs).max_value())
            .fold(0.0, f32::max)
    }

    #[test]
    fn the_bound_covers_every_radiance_the_untruncated_tree_returns() {
        let (pixels, bound) = render_corridor(0.0, CutoffRule::Weight);
        // lights = 20, floor 0.8/π·20 ≈ 5.09, mirrors 0.5: B = 5.09 / (1 − 0.5) at the fixed point.
        assert!(bound.is_finite() && bound < 11.0, "bound {bound}");
        let brightest = pixels.iter().map(|p| p.max_value()).fold(0.0, f32::max);
        assert!(brightest > 1.0, "the scene is bright: {brightest}");
        assert!(
            brightest <= bound,
            "radiance {brightest} above the bound {bound}"
        );
    }

    #[test]
    fn the_contribution_rule_bounds_each_samples_error_by_the_cutoff_and_the_weight_rule_does_not()
    {
        let cutoff = 0.05;
        let (exact, _) = render_corridor(0.0, CutoffRule::Weight);
        let (bounded, _) = render_corridor(cutoff, CutoffRule::Contribution);
        let (weighted, _) = render_corridor(cutoff, CutoffRule::Weight);
        let bounded_error = largest_difference(&bounded, &exact);
        let weighted_error = largest_difference(&weighted, &exact);
        assert!(bounded_error > 0.0, "the contribution rule pruned nothing");
        assert!(
            bounded_error <= cutoff,
            "a pruned chain changed a sample by {bounded_error} > cutoff {cutoff}"
        );
        assert!(
            weighted_error > cutoff,
            "the weight rule's error {weighted_error} happens to stay under the cutoff"
        );
    }

    #[test]
    fn unbounded_cases_are_infinite_not_nan() {
        let table = RadianceBounds::unbounded();
        assert_eq!(table.below(3), f32::INFINITY);
        assert_eq!(scaled(0.0, f32::INFINITY), 0.0);
        assert_eq!(
            attenuation_bound(&Attenuation::INVERSE_SQUARE),
            f32::INFINITY
        );
        assert_eq!(attenuation_bound(&Attenuation::NONE), 1.0);
    }
}
