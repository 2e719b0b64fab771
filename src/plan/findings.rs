//! What a built scene calls for: every [`Finding`], derived from the objects, the materials they use and
//! the lights that reach something. The rules (each is a function below):
//!
//! - **Only used materials count**: a material no object uses adds nothing. Every finding of a material
//!   names it and the objects using it.
//! - **Secondary rays need depth**: reflection, refraction, transparency, total internal reflection and
//!   absorption inside media count only when `max_depth ≥ 2` (with 1, no ray leaves the first hit).
//! - **Classic (POV-Ray) materials** call for `classic_materials` and, as their finish asks, reflection,
//!   refraction (a transparent pigment with an index ≠ 1; also total internal reflection), transparency
//!   (index 1), absorption (a fading interior behind a transparent pigment), textures (a pattern pigment)
//!   and specular highlights (Phong or specular > 0, with a light that casts shadows: shadowless lights give
//!   no highlights). Only the ray tree renders them.
//! - **Physical materials**: Lambertian → diffuse; conductor → reflection; dielectric → reflection,
//!   refraction and total internal reflection (index ≠ 1) or transparency (index 1, which the path tracer
//!   cannot render), and absorption (an attenuating interior: both integrators, unless another object may
//!   lie inside the glass, which only the ray tree's media stack handles). Mitsuba's
//!   BSDFs by their lobes: delta lobes → reflection/refraction/transparency, rough lobes → glossy, diffuse
//!   and plastic bases → diffuse, non-constant parameters → textures; the ray tree renders their non-delta
//!   lobes under delta lights only, so their delta lobes and (with `max_depth ≥ 2`) glossy reflection of
//!   other objects need the path tracer.
//! - **A light counts only when it reaches something**: a point or directional light with zero intensity,
//!   or in a scene with no surface that reflects light from a point (no diffuse, glossy or classic
//!   diffuse/highlight finish), adds nothing; its shadows count when it casts them and some object casts
//!   shadows. An area light or environment with zero radiance adds nothing; otherwise it is seen, which both
//!   integrators render, and it lights every physical (non-classic) diffuse or glossy surface, which only the
//!   path tracer renders (then also `soft_shadows` for area lights when objects cast shadows). Hidden
//!   emitters (`hide_emitters`) need the path tracer.
//! - **Global illumination** is called for when some light reaches a physical diffuse or glossy surface and
//!   light can bounce between such surfaces within the depth: `max_depth ≥ 2` with two such objects or one
//!   that can see itself (anything but a single convex shape or a flat mesh), or `max_depth ≥ 3` with a
//!   physical specular object between them (diffuse–mirror–diffuse).
//! - **Dispersion** is called for by a used transmitting material (a dielectric, or a classic material
//!   that may be transparent) whose interior's index varies with wavelength, when refracted rays are
//!   traced at all (`max_depth ≥ 2`); both integrators render it, in spectral radiance only.
//! - **Spectral data** ([`spectral_sources`]): a used material with a measured spectrum (a named
//!   conductor's `eta`/`k`, a tabulated reflectance of a Lambertian, a mirror or any Mitsuba BSDF
//!   parameter, a tabulated absorption coefficient of a dielectric's interior) and a light that delivers
//!   light with one (a blackbody or tabulated emitter).
//!   Both integrators render it; the plan then picks spectral radiance.
//!
//! Caustics from delta lights through specular surfaces are rendered by neither integrator (as in Mitsuba's
//! `path`) and are not listed.

use glam::Vec3;

use super::effect::{Effect, Finding, Support};
use crate::bsdf::{Bsdf, Texture2d};
use crate::lights::Light;
use crate::materials::{ClassicMaterial, Material, Texture};
use crate::scene::Scene;
use crate::shapes::Shape;

/// Every finding of a built scene, in scene order (materials, then lights, then interreflection).
#[must_use]
pub fn findings(scene: &Scene) -> Vec<Finding> {
    let context = Context::new(scene);
    let mut found = Vec::new();
    for (index, material) in scene.materials.iter().enumerate() {
        let users = &context.users[index];
        if users.is_empty() || black(material) {
            continue;
        }
        let source = material_source(scene, index, users);
        let mut add = |effect, support| {
            found.push(Finding {
                effect,
                source: source.clone(),
                support,
            });
        };
        material_findings(scene, material, users, &context, &mut add);
    }
    for (index, light) in scene.lights.iter().enumerate() {
        light_findings(scene, index, light, &context, &mut found);
    }
    found.extend(interreflection(scene, &context));
    found.extend(spectral_sources(scene));
    found
}

/// What the rules need to know about the scene as a whole.
struct Context {
    /// For each material, the objects using it.
    users: Vec<Vec<u32>>,
    /// Whether rays leave the first hit (`max_depth ≥ 2`).
    secondary: bool,
    /// Whether some used material reflects light from a point or a direction (diffuse, glossy, classic
    /// diffuse or highlights).
    receivers: bool,
    /// Objects with a physical (non-classic) diffuse or glossy material: lit by area lights and the
    /// environment, and the ends of interreflection.
    physical_receivers: Vec<u32>,
    /// Whether some object blocks shadow rays.
    casters: bool,
    /// Whether some delta light with non-zero intensity casts shadows (classic highlights need one).
    shadowing_delta_light: bool,
}

impl Context {
    fn new(scene: &Scene) -> Self {
        let mut users = vec![Vec::new(); scene.materials.len()];
        for (index, object) in scene.objects.iter().enumerate() {
            if let Some(list) = users.get_mut(object.material as usize) {
                list.push(index as u32);
            }
        }
        let mut receivers = false;
        let mut physical_receivers = Vec::new();
        for (index, object) in scene.objects.iter().enumerate() {
            match &scene.materials[object.material as usize] {
                Material::Classic(classic) => {
                    receivers |= classic.diffuse > 0.0 || has_highlights(classic);
                }
                material if physical_receiver(material) => {
                    receivers = true;
                    physical_receivers.push(index as u32);
                }
                _ => {}
            }
        }
        Self {
            users,
            secondary: scene.settings.max_depth >= 2,
            receivers,
            physical_receivers,
            casters: scene.objects.iter().any(|o| o.casts_shadows),
            shadowing_delta_light: scene
                .lights
                .iter()
                .any(|l| l.is_delta() && l.casts_shadows() && delivers_light(l)),
        }
    }
}

fn has_highlights(classic: &ClassicMaterial) -> bool {
    classic.phong > 0.0 || classic.specular > 0.0
}

/// Whether a material reflects and transmits nothing: a black Lambertian or `diffuse` (Mitsuba's default
/// BSDF of an emitter). It adds no effect.
fn black(material: &Material) -> bool {
    let dark = |c: crate::radiance::Rgb| !(c.r > 0.0 || c.g > 0.0 || c.b > 0.0);
    match material {
        Material::Lambertian(l) => matches!(&l.albedo, Texture::Solid(c) if dark(c.rgb)),
        Material::Bsdf(b) => {
            matches!(b.as_ref(), Bsdf::Diffuse(d) if matches!(d.reflectance(), Texture2d::Constant(c) if dark(*c)))
        }
        _ => false,
    }
}

/// Whether a material reflects light diffusely or glossily in the path tracer (a non-delta lobe).
fn physical_receiver(material: &Material) -> bool {
    if black(material) {
        return false;
    }
    match material {
        Material::Lambertian(_) => true,
        Material::Bsdf(bsdf) => !bsdf.is_purely_delta(),
        Material::Classic(_) | Material::Conductor(_) | Material::Dielectric(_) => false,
    }
}

/// Whether a material has a delta lobe the path tracer follows (a physical mirror or glass).
fn physical_specular(material: &Material) -> bool {
    match material {
        Material::Conductor(_) => true,
        Material::Dielectric(d) => d.interior.ior != 1.0,
        Material::Bsdf(bsdf) => bsdf.has_delta_lobe(),
        Material::Classic(_) | Material::Lambertian(_) => false,
    }
}

/// Whether a light sends out anything: a non-zero intensity, irradiance or radiance.
pub(super) fn delivers_light(light: &Light) -> bool {
    let positive = |c: crate::radiance::Rgb| c.r > 0.0 || c.g > 0.0 || c.b > 0.0;
    match light {
        Light::Point(l) => positive(l.intensity.rgb()),
        Light::Directional(l) => positive(l.irradiance.rgb()),
        Light::Area(l) => positive(l.radiance.rgb()),
        Light::Constant(l) => positive(l.radiance.rgb()),
        Light::EnvironmentMap(l) => l.luminance_integral() > 0.0,
    }
}

/// `material 'name' (object, object)`, at most four objects named.
fn material_source(scene: &Scene, index: usize, users: &[u32]) -> String {
    let mut names: Vec<&str> = users
        .iter()
        .take(4)
        .map(|&o| scene.objects[o as usize].name.as_str())
        .collect();
    let more = users.len().saturating_sub(names.len());
    let mut list = names.join(", ");
    names.clear();
    if more > 0 {
        list.push_str(&format!(" and {more} more"));
    }
    let name = scene.material_names.get(index).map_or("?", String::as_str);
    format!("material '{name}' ({list})")
}

fn material_findings(
    scene: &Scene,
    material: &Material,
    users: &[u32],
    context: &Context,
    add: &mut impl FnMut(Effect, Support),
) {
    let secondary = context.secondary;
    match material {
        Material::Classic(classic) => {
            add(Effect::ClassicMaterials, Support::RAY_TREE);
            let transparent = classic.pigment.may_be_transparent();
            if secondary && classic.reflection.is_reflective() {
                add(Effect::Reflection, Support::RAY_TREE);
            }
            if secondary && transparent {
                if classic.interior.ior == 1.0 {
                    add(Effect::Transparency, Support::RAY_TREE);
                } else {
                    add(Effect::Refraction, Support::RAY_TREE);
                    add(Effect::TotalInternalReflection, Support::RAY_TREE);
                }
                if classic.interior.is_dispersive() {
                    add(Effect::Dispersion, Support::RAY_TREE);
                }
            }
            // Filtered shadows fade through the interior even at depth 1.
            if transparent && classic.interior.attenuates() {
                add(Effect::Absorption, Support::RAY_TREE);
            }
            if !matches!(classic.pigment, Texture::Solid(_)) {
                add(Effect::Textures, Support::RAY_TREE);
            }
            if has_highlights(classic) && context.shadowing_delta_light {
                add(Effect::SpecularHighlights, Support::RAY_TREE);
            }
        }
        Material::Lambertian(lambertian) => {
            add(Effect::Diffuse, Support::BOTH);
            if !matches!(lambertian.albedo, Texture::Solid(_)) {
                add(Effect::Textures, Support::BOTH);
            }
        }
        Material::Conductor(_) => {
            if secondary {
                add(Effect::Reflection, Support::BOTH);
            }
        }
        Material::Dielectric(dielectric) => {
            if secondary {
                if dielectric.interior.ior == 1.0 {
                    // The path tracer has no BSDF for an index-matched interface: its paths end there.
                    add(Effect::Transparency, Support::RAY_TREE);
                } else {
                    add(Effect::Reflection, Support::BOTH);
                    add(Effect::Refraction, Support::BOTH);
                    add(Effect::TotalInternalReflection, Support::BOTH);
                }
                if dielectric.interior.is_dispersive() {
                    add(Effect::Dispersion, Support::BOTH);
                }
                if dielectric.interior.attenuates() {
                    // The path tracer attenuates segments that end on the glass's own inner side; with
                    // another object possibly inside (its bounds overlapping), only the ray tree's media
                    // stack attenuates the segments that end on that object.
                    let support = if users.iter().any(|&object| encloses_others(scene, object)) {
                        Support::RAY_TREE
                    } else {
                        Support::BOTH
                    };
                    add(Effect::Absorption, support);
                }
            }
        }
        Material::Bsdf(bsdf) => bsdf_findings(bsdf, secondary, add),
    }
}

/// A Mitsuba BSDF's effects. The ray tree evaluates its non-delta lobes under delta lights and follows no
/// ray from it.
fn bsdf_findings(bsdf: &Bsdf, secondary: bool, add: &mut impl FnMut(Effect, Support)) {
    let glossy = if secondary {
        Support::PATH
    } else {
        Support::BOTH
    };
    match bsdf {
        Bsdf::Diffuse(_) => add(Effect::Diffuse, Support::BOTH),
        Bsdf::Conductor(_) => {
            if secondary {
                add(Effect::Reflection, Support::PATH);
            }
        }
        Bsdf::RoughConductor(_) => add(Effect::Glossy, glossy),
        Bsdf::Dielectric(_) => {
            if secondary {
                add(Effect::Reflection, Support::PATH);
                add(Effect::Refraction, Support::PATH);
                add(Effect::TotalInternalReflection, Support::PATH);
            }
        }
        Bsdf::RoughDielectric(_) => {
            add(Effect::Glossy, glossy);
            if secondary {
                add(Effect::Refraction, Support::PATH);
            }
        }
        Bsdf::ThinDielectric(_) => {
            if secondary {
                add(Effect::Reflection, Support::PATH);
                add(Effect::Transparency, Support::PATH);
            }
        }
        Bsdf::Plastic(_) => {
            add(Effect::Diffuse, Support::BOTH);
            if secondary {
                add(Effect::Reflection, Support::PATH);
            }
        }
        Bsdf::RoughPlastic(_) => {
            add(Effect::Diffuse, Support::BOTH);
            add(Effect::Glossy, glossy);
        }
        Bsdf::TwoSided(two_sided) => {
            bsdf_findings(two_sided.front(), secondary, add);
            bsdf_findings(two_sided.back(), secondary, add);
        }
    }
    if bsdf_textured(bsdf) {
        add(Effect::Textures, Support::BOTH);
    }
}

/// Whether some colour parameter of a BSDF varies over the surface.
fn bsdf_textured(bsdf: &Bsdf) -> bool {
    // A measured spectrum is constant over the surface: spectral data, not a texture.
    let varies = |t: &Texture2d| !matches!(t, Texture2d::Constant(_) | Texture2d::Measured(_));
    match bsdf {
        Bsdf::Diffuse(b) => varies(b.reflectance()),
        Bsdf::Conductor(b) => varies(&b.parameters().specular_reflectance),
        Bsdf::RoughConductor(b) => varies(&b.parameters().conductor.specular_reflectance),
        Bsdf::Dielectric(b) => {
            let p = b.parameters();
            varies(&p.specular_reflectance) || varies(&p.specular_transmittance)
        }
        Bsdf::RoughDielectric(b) => {
            let p = &b.parameters().dielectric;
            varies(&p.specular_reflectance) || varies(&p.specular_transmittance)
        }
        Bsdf::ThinDielectric(b) => {
            let p = b.parameters();
            varies(&p.specular_reflectance) || varies(&p.specular_transmittance)
        }
        Bsdf::Plastic(b) => {
            let p = b.parameters();
            varies(&p.diffuse_reflectance) || varies(&p.specular_reflectance)
        }
        Bsdf::RoughPlastic(b) => {
            let p = &b.parameters().plastic;
            varies(&p.diffuse_reflectance) || varies(&p.specular_reflectance)
        }
        Bsdf::TwoSided(b) => bsdf_textured(b.front()) || bsdf_textured(b.back()),
    }
}

/// A light's name in findings: `point light 1`, `area light of 'lamp'`, `environment map`.
#[must_use]
pub fn light_source(scene: &Scene, index: usize, light: &Light) -> String {
    match light {
        Light::Area(area) => {
            let name = scene
                .objects
                .get(area.object as usize)
                .map_or("?", |o| o.name.as_str());
            format!("area light of '{name}'")
        }
        Light::Constant(_) | Light::EnvironmentMap(_) => light.kind_name().to_owned(),
        Light::Point(_) | Light::Directional(_) => {
            // Numbered among the lights of its kind, from 1.
            let number = scene.lights[..index]
                .iter()
                .filter(|l| l.kind_name() == light.kind_name())
                .count()
                + 1;
            format!("{} {number}", light.kind_name())
        }
    }
}

fn light_findings(
    scene: &Scene,
    index: usize,
    light: &Light,
    context: &Context,
    found: &mut Vec<Finding>,
) {
    if !delivers_light(light) {
        return;
    }
    let source = light_source(scene, index, light);
    let mut add = |effect, support| {
        found.push(Finding {
            effect,
            source: source.clone(),
            support,
        });
    };
    let lit = !context.physical_receivers.is_empty();
    let hidden = scene.settings.hide_emitters;
    let seen_or_lighting = if lit || hidden {
        Support::PATH
    } else {
        Support::BOTH
    };
    match light {
        Light::Point(_) | Light::Directional(_) => {
            if !context.receivers {
                return;
            }
            let effect = if matches!(light, Light::Point(_)) {
                Effect::PointLights
            } else {
                Effect::DirectionalLights
            };
            add(effect, Support::BOTH);
            if light.casts_shadows() && context.casters {
                add(Effect::Shadows, Support::BOTH);
            }
        }
        Light::Area(_) => {
            add(Effect::AreaLights, seen_or_lighting);
            if lit && context.casters {
                add(Effect::SoftShadows, Support::PATH);
            }
        }
        Light::Constant(_) | Light::EnvironmentMap(_) => {
            add(Effect::Environment, seen_or_lighting);
        }
    }
}

/// Diffuse or glossy interreflection between physical surfaces (see the module rules).
fn interreflection(scene: &Scene, context: &Context) -> Vec<Finding> {
    let receivers = &context.physical_receivers;
    let depth = scene.settings.max_depth;
    let lit = scene
        .lights
        .iter()
        .any(|light| delivers_light(light) && (!light.is_delta() || context.receivers));
    if receivers.is_empty() || !lit || depth < 2 {
        return Vec::new();
    }
    let direct = receivers.len() >= 2 || receivers.iter().any(|&o| !convex(scene, o));
    let via_specular = depth >= 3
        && scene
            .objects
            .iter()
            .any(|o| physical_specular(&scene.materials[o.material as usize]));
    if !(direct || via_specular) {
        return Vec::new();
    }
    let mut materials: Vec<u32> = receivers
        .iter()
        .map(|&o| scene.objects[o as usize].material)
        .collect();
    materials.sort_unstable();
    materials.dedup();
    materials
        .into_iter()
        .map(|m| Finding {
            effect: Effect::GlobalIllumination,
            source: material_source(scene, m as usize, &context.users[m as usize]),
            support: Support::PATH,
        })
        .collect()
}

/// Whether no point of an object can see another point of it: a single sphere, box, plane, disc, closed
/// cylinder or cone, or triangles all in one plane.
fn convex(scene: &Scene, object: u32) -> bool {
    let shapes: Vec<&Shape> = scene
        .primitive_objects
        .iter()
        .zip(&scene.aggregate.shapes)
        .filter(|(o, _)| **o == object)
        .map(|(_, s)| s)
        .collect();
    match shapes.as_slice() {
        [] => true,
        // Open surfaces never see themselves; a closed one does from inside, so it counts only when neither
        // the camera nor a light can be inside it (within its bounds).
        [single] => match single {
            Shape::Plane(_) | Shape::Disc(_) | Shape::Triangle(_) => true,
            Shape::Sphere(_) | Shape::Cuboid(_) => !viewed_or_lit_from_inside(scene, single),
            Shape::Cylinder(c) => !c.open && !viewed_or_lit_from_inside(scene, single),
            Shape::Cone(c) => !c.open && !viewed_or_lit_from_inside(scene, single),
        },
        several => flat(several),
    }
}

/// Whether the camera or a light (a point light's position, an area light's primitives) lies within the
/// bounds of a closed shape, so that its inside may be seen or lit.
fn viewed_or_lit_from_inside(scene: &Scene, shape: &Shape) -> bool {
    let Some(bounds) = shape.bounds() else {
        return true;
    };
    let within = |p: Vec3| p.cmpge(bounds.min).all() && p.cmple(bounds.max).all();
    if within(scene.camera.position) {
        return true;
    }
    scene.lights.iter().enumerate().any(|(index, light)| {
        light.position().is_some_and(within)
            || scene
                .emitter_of_primitive
                .iter()
                .zip(&scene.aggregate.shapes)
                .filter(|(emitter, _)| **emitter == Some(index as u32))
                .filter_map(|(_, s)| s.bounds())
                .any(|b| within(b.centroid()))
    })
}

/// Whether another object's bounded primitives overlap the bounds of `object`'s: something may lie inside
/// it.
fn encloses_others(scene: &Scene, object: u32) -> bool {
    let bounds_of = |wanted: &dyn Fn(u32) -> bool| {
        scene
            .primitive_objects
            .iter()
            .zip(&scene.aggregate.shapes)
            .filter(|(o, _)| wanted(**o))
            .filter_map(|(_, s)| s.bounds())
            .collect::<Vec<_>>()
    };
    let own = bounds_of(&|o| o == object);
    let others = bounds_of(&|o| o != object);
    own.iter().any(|a| {
        others
            .iter()
            .any(|b| a.min.cmple(b.max).all() && b.min.cmple(a.max).all())
    })
}

/// Whether every shape is a triangle in the plane of the first.
fn flat(shapes: &[&Shape]) -> bool {
    let Some(Shape::Triangle(first)) = shapes.first() else {
        return false;
    };
    let [a, b, c] = first.vertices();
    let normal = (b - a).cross(c - a);
    let length = normal.length();
    if !(length > 0.0) {
        return false;
    }
    let normal = normal / length;
    let scale = shapes
        .iter()
        .filter_map(|s| match s {
            Shape::Triangle(t) => Some(t.vertices()),
            _ => None,
        })
        .flatten()
        .map(|v| (v - a).abs().max_element())
        .fold(0.0f32, f32::max)
        .max(1e-6);
    shapes.iter().all(|s| match s {
        Shape::Triangle(t) => t
            .vertices()
            .iter()
            .all(|v| normal.dot(*v - a).abs() <= 1e-4 * scale),
        _ => false,
    })
}

/// Spectra the RGB conversion loses: every used material holding a measured spectrum (a named
/// conductor's `eta`/`k`, natively or in a Mitsuba BSDF, also inside `twosided`; a tabulated reflectance
/// or BSDF colour parameter; a tabulated absorption coefficient) and every light that
/// delivers light with one (blackbody or tabulated emission), each named as the other findings name it.
#[must_use]
pub fn spectral_sources(scene: &Scene) -> Vec<Finding> {
    let context = Context::new(scene);
    let mut found = Vec::new();
    for (index, material) in scene.materials.iter().enumerate() {
        let users = &context.users[index];
        if !users.is_empty() && material_has_measured_spectra(material) {
            found.push(Finding {
                effect: Effect::SpectralData,
                source: material_source(scene, index, users),
                support: Support::BOTH,
            });
        }
    }
    for (index, light) in scene.lights.iter().enumerate() {
        if light.measured_spectrum().is_some() && delivers_light(light) {
            found.push(Finding {
                effect: Effect::SpectralData,
                source: light_source(scene, index, light),
                support: Support::BOTH,
            });
        }
    }
    found
}

/// Whether a material holds a measured spectrum.
fn material_has_measured_spectra(material: &Material) -> bool {
    match material {
        Material::Conductor(c) => match &c.fresnel {
            crate::materials::ConductorFresnel::Complex { eta, k } => {
                eta.as_measured().is_some() || k.as_measured().is_some()
            }
            crate::materials::ConductorFresnel::Measured(_) => true,
            crate::materials::ConductorFresnel::Constant(_) => false,
        },
        Material::Bsdf(bsdf) => bsdf_has_measured_spectra(bsdf),
        Material::Lambertian(l) => l.measured.is_some(),
        Material::Dielectric(d) => d.interior.measured_absorption().is_some(),
        Material::Classic(c) => c.interior.measured_absorption().is_some(),
    }
}

/// Whether a Mitsuba BSDF holds a measured spectrum (a conductor's `eta`/`k`, a tabulated colour
/// parameter).
fn bsdf_has_measured_spectra(bsdf: &Bsdf) -> bool {
    let measured = |t: &Texture2d| t.measured().is_some();
    let conductor = |p: &crate::bsdf::ConductorParameters| {
        p.eta.as_measured().is_some()
            || p.k.as_measured().is_some()
            || measured(&p.specular_reflectance)
    };
    match bsdf {
        Bsdf::Diffuse(b) => measured(b.reflectance()),
        Bsdf::Conductor(c) => conductor(c.parameters()),
        Bsdf::RoughConductor(c) => conductor(&c.parameters().conductor),
        Bsdf::Dielectric(b) => {
            let p = b.parameters();
            measured(&p.specular_reflectance) || measured(&p.specular_transmittance)
        }
        Bsdf::RoughDielectric(b) => {
            let p = &b.parameters().dielectric;
            measured(&p.specular_reflectance) || measured(&p.specular_transmittance)
        }
        Bsdf::ThinDielectric(b) => {
            let p = b.parameters();
            measured(&p.specular_reflectance) || measured(&p.specular_transmittance)
        }
        Bsdf::Plastic(b) => {
            let p = b.parameters();
            measured(&p.diffuse_reflectance) || measured(&p.specular_reflectance)
        }
        Bsdf::RoughPlastic(b) => {
            let p = &b.parameters().plastic;
            measured(&p.diffuse_reflectance) || measured(&p.specular_reflectance)
        }
        Bsdf::TwoSided(t) => {
            bsdf_has_measured_spectra(t.front()) || bsdf_has_measured_spectra(t.back())
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shapes::Triangle;
    use glam::Vec3;

    fn triangle(a: Vec3, b: Vec3, c: Vec3) -> Shape {
        Shape::Triangle(Triangle::new([a, b, c], None, None))
    }

    #[test]
    fn coplanar_triangles_are_flat_and_a_fold_is_not() {
        let square = [
            triangle(Vec3::ZERO, Vec3::X, Vec3::new(1.0, 0.0, 1.0)),
            triangle(Vec3::ZERO, Vec3::new(1.0, 0.0, 1.0), Vec3::Z),
        ];
        assert!(flat(&square.iter().collect::<Vec<_>>()));
        let folded = [
            triangle(Vec3::ZERO, Vec3::X, Vec3::new(1.0, 0.0, 1.0)),
            triangle(
                Vec3::ZERO,
                Vec3::new(1.0, 0.0, 1.0),
                Vec3::new(0.0, 1.0, 1.0),
            ),
        ];
        assert!(!flat(&folded.iter().collect::<Vec<_>>()));
    }
}
