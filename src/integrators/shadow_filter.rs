//! What the transparent shadow casters along a shadow ray do to the light: POV-Ray's filtered shadows.
//!
//! A shadow ray is not refracted. At every crossing of a transparent classic surface the light is filtered
//! by the pigment's `P·f + t` there, and inside an object whose interior fades, by the fade over the path
//! inside; an index-matched dielectric (IOR 1) passes light straight through, absorbed only inside. Any
//! other caster blocks the light. The ray tree's two shadow walks (one query per crossing, or every
//! crossing from one pass) both feed their crossings, nearest first, to [`ShadowFilter::cross`].

use glam::Vec3;

use crate::materials::{Interior, Material};
use crate::radiance::Radiance;
use crate::scene::Scene;

/// Deepest nesting of interiors a shadow ray tracks (a fixed stack: no allocation per shadow ray; deeper
/// nesting than this loses only the fade of the outermost objects).
const TRACKED_INTERIORS: usize = 8;

/// The light passed so far along one shadow ray, and the interiors it is inside.
pub(super) struct ShadowFilter<R> {
    /// The fraction of the light that passed the crossings so far.
    pub(super) transmittance: R,
    /// Each interior the ray is inside with the distance from the ray's origin where it entered; only the
    /// first `inside_count` entries mean anything (the rest start as zeros: one wide store).
    inside: [(u32, f32); TRACKED_INTERIORS],
    inside_count: usize,
}

/// What a crossing did.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Crossed {
    /// The light passed, filtered.
    Filtered,
    /// The surface blocks the light (opaque there, or a material shadow rays cannot pass).
    Blocked,
}

impl<R: Radiance> ShadowFilter<R> {
    /// Nothing crossed yet: all the light passes.
    pub(super) fn new() -> Self {
        Self {
            transmittance: R::splat(1.0),
            inside: [(0, 0.0); TRACKED_INTERIORS],
            inside_count: 0,
        }
    }

    /// The crossing of object `object_index`'s surface at `point`, `travelled` along the ray from its
    /// origin, leaving the object's inside where `exiting`. A classic pigment whose `filter + transmit`
    /// there is below `weight_threshold` blocks (POV-Ray's test).
    #[allow(clippy::too_many_arguments)]
    #[inline]
    pub(super) fn cross(
        &mut self,
        scene: &Scene,
        object_index: u32,
        point: Vec3,
        exiting: bool,
        travelled: f32,
        weight_threshold: f32,
        wavelengths: &R::Wavelengths,
    ) -> Crossed {
        let object = &scene.objects[object_index as usize];
        let interior: &Interior = match &scene.materials[object.material as usize] {
            Material::Classic(classic) => {
                let color = classic.pigment.evaluate(object.texture_point(point));
                if color.filter + color.transmit < weight_threshold {
                    return Crossed::Blocked;
                }
                self.transmittance *= R::from_rgb(color.transmitted(), wavelengths);
                &classic.interior
            }
            // An index-matched dielectric neither deflects nor reflects: light passes straight through
            // it, absorbed only inside (`Material::may_transmit_shadows`).
            Material::Dielectric(dielectric) if dielectric.interior.ior == 1.0 => {
                &dielectric.interior
            }
            _ => return Crossed::Blocked,
        };
        if exiting {
            let open = &self.inside[..self.inside_count];
            if let Some(position) = open.iter().position(|(o, _)| *o == object_index) {
                let (_, entered) = self.inside[position];
                self.inside_count -= 1;
                self.inside[position] = self.inside[self.inside_count];
                if interior.attenuates_shadows() {
                    self.transmittance *=
                        interior.transmittance::<R>(travelled - entered, wavelengths);
                }
            } else if interior.attenuates_shadows() {
                // Leaving an object never entered: the shadow ray started inside it (from the inner side
                // of a glass surface), so it fades over the whole way from its origin, as POV-Ray's shadow
                // rays, which inherit their parent ray's interiors.
                self.transmittance *= interior.transmittance::<R>(travelled, wavelengths);
            }
        } else if self.inside_count < self.inside.len() {
            self.inside[self.inside_count] = (object_index, travelled);
            self.inside_count += 1;
        }
        Crossed::Filtered
    }
}
