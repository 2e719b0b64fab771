//! The recursive ray tree of the lecture (Whitted 1980), as POV-Ray evaluates it for classic materials.
//!
//! A camera ray finds its closest hit; there the local illumination is computed with one shadow ray per
//! light, and reflected and refracted children form a binary tree. A branch stops when it hits nothing (it
//! returns the background), at a surface that neither reflects nor transmits (an emitter is such a leaf),
//! when the depth limit is reached, or when its weight falls below the cutoff; a branch refused by the depth
//! limit or the cutoff contributes black, as in POV-Ray. Intensities propagate from the leaves up,
//! attenuated by the distance travelled inside media and by the lights' radial attenuation.
//!
//! Depth counts surface interactions along a branch: the primary hit is depth 1, and `max_depth = N` allows
//! N (POV-Ray's `max_trace_level`). A ray passing straight through an index-matched surface does not use up
//! depth.
//!
//! Each branch carries the stack of objects it is inside (`Media`), so an interface refracts with the
//! ratio of the indices on its two sides (glass in water is a water–glass interface) and absorption is
//! charged to the medium a segment really crosses. A hit that leaves an object the stack does not hold
//! (a camera inside glass) shows the segment ran inside it; surfaces that coincide with the hit within their
//! error bounds (two boxes sharing a face) are crossed together as one interface.
//!
//! Area and environment lights (for the path tracer) are seen, not sampled: a ray that hits the front side
//! of an emissive object adds its radiance to the surface's shading, and a ray that escapes returns the
//! environment light's radiance in its direction instead of the background when the scene has one. Local
//! illumination still comes from the point and directional lights alone: there is no next-event
//! estimation toward area lights or the environment here (the path tracer does that), so surfaces are not
//! lit by them unless a mirror or refraction branch happens to see them.

use glam::Vec3;

use super::radiance_bound::RadianceBounds;
use super::ray_counts::RayKind;
use super::shadow_filter::{Crossed, ShadowFilter};
use super::trace_record::{NodeKind, Recorder, TraceNode};
use crate::accel::{Crossing, NodeCounter, SegmentCrossings};
use crate::film::FirstHit;
use crate::lights::Light;
use crate::materials::classic::{ShadingFrame, povray_greyscale};
use crate::materials::fresnel::{fresnel_conductor, fresnel_dielectric, reflect, refract};
use crate::materials::{ConductorFresnel, Interior, Material, SurfaceColor};
use crate::math::error_bounds::next_float_up;
use crate::math::{Ray, SpawnOrigins};
use crate::radiance::{Radiance, Rgb};
use crate::scene::Scene;
use crate::scene::description::CutoffRule;
use crate::shapes::{GRAZING_COSINE, SurfaceHit};

/// Lights whose last opaque shadow blocker each thread remembers (POV-Ray's shadow cache); shadow rays
/// toward lights beyond these search the scene alone.
const SHADOW_CACHE_SLOTS: usize = 16;

/// Most crossings a shadow ray's one-pass walk lists (four transparent spheres on one line); beyond, the
/// walk asks again from each crossing.
const ONE_PASS_CROSSINGS: usize = 8;

/// A [`SHADOW_CACHE`] entry holding no primitive.
const NO_BLOCKER: u32 = u32::MAX;

/// A ray's [`Branch::unhittable`] when every primitive may be hit.
const NO_PRIMITIVE: u32 = u32::MAX;

/// `primitive` where a ray leaving it with cosine `cos_outward` against its geometric normal (as the
/// shape orients it: outward but for inward spheres) cannot hit it again ([`crate::shapes::Shape::cannot_meet_again`]), [`NO_PRIMITIVE`] otherwise.
#[inline(always)]
fn unhittable_leaving(scene: &Scene, primitive: u32, cos_outward: f32) -> u32 {
    if scene.aggregate.shapes[primitive as usize].cannot_meet_again(cos_outward) {
        primitive
    } else {
        NO_PRIMITIVE
    }
}

thread_local! {
    /// Per light, the primitive that last blocked a shadow ray toward it on this thread (an opaque
    /// shadow caster), or [`NO_BLOCKER`].
    static SHADOW_CACHE: [std::cell::Cell<u32>; SHADOW_CACHE_SLOTS] =
        const { [const { std::cell::Cell::new(NO_BLOCKER) }; SHADOW_CACHE_SLOTS] };
}

/// The ray-tree integrator.
#[derive(Clone, Debug, PartialEq)]
pub struct RayTree {
    /// Largest number of surface interactions along one branch.
    pub max_depth: u32,
    /// Branches with a weight (or, with [`CutoffRule::Contribution`], a largest possible contribution)
    /// below this are not traced.
    pub cutoff: f32,
    /// What is compared with `cutoff`.
    pub cutoff_rule: CutoffRule,
    /// Upper bounds of the radiance a branch can return (used by [`CutoffRule::Contribution`]).
    pub radiance_bounds: RadianceBounds,
}

/// Where a branch stands in the tree.
#[derive(Clone, Copy, Debug)]
struct Branch {
    kind: NodeKind,
    /// Surface interactions before this ray (0 for the camera ray); in `trace`, after the hit, the level of
    /// the hit itself.
    depth: u32,
    /// Product of the scalar weights from the root, compared with the cutoff.
    weight: f32,
    /// The objects whose interiors the ray travels through, innermost last.
    media: Media,
    parent: Option<usize>,
    /// Factor of this ray's radiance in its parent's sum (for the recorded tree only).
    coefficient: Rgb,
    /// The one wavelength (index into the sample's) the branch carries after a dispersive split; `None`
    /// while it carries them all.
    wavelength: Option<u8>,
    /// The primitive the ray leaves and cannot hit again
    /// ([`crate::shapes::Shape::cannot_meet_again`]), which its query refuses (skipping its exact test; a
    /// four-triangle leaf test still runs for its lane); [`NO_PRIMITIVE`] for none.
    unhittable: u32,
}

/// A child ray about to be traced.
#[derive(Clone, Copy, Debug)]
struct Spawn {
    ray: Ray,
    kind: NodeKind,
    /// The child's branch weight (compared with the cutoff).
    weight: f32,
    /// The objects whose interiors the child travels through.
    media: Media,
    /// Factor of the child's radiance in the parent's sum (recorded trees only).
    coefficient: Rgb,
    /// The primitive the child cannot hit again ([`Branch::unhittable`]).
    unhittable: u32,
}

/// The objects a ray is inside, innermost last: a fixed stack, so branches copy it without allocating
/// (deeper nesting than this forgets the innermost objects beyond it).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
struct Media {
    objects: [u32; 8],
    /// Four bytes, as wide as the copies of the struct read it: a one-byte count, incremented in place and
    /// then copied with the rest by a four-byte load, stalled that load (store forwarding fails when a
    /// load is wider than the store it reads).
    len: u32,
}

impl Media {
    fn innermost(&self) -> Option<u32> {
        self.len.checked_sub(1).map(|i| self.objects[i as usize])
    }

    fn contains(&self, object: u32) -> bool {
        self.objects[..self.len as usize].contains(&object)
    }

    // `with` and `without` build the new stack whole (element by element as selects, which the compiler
    // keeps in vector registers) instead of writing one element in place: the struct is copied right
    // after with 16-byte loads, and a load spanning a narrower store just made stalls (store forwarding).

    fn with(self, object: u32) -> Self {
        let len = self.len as usize;
        if self.contains(object) || len >= self.objects.len() {
            return self;
        }
        Self {
            objects: std::array::from_fn(|k| if k == len { object } else { self.objects[k] }),
            len: self.len + 1,
        }
    }

    fn without(self, object: u32) -> Self {
        let len = self.len as usize;
        let Some(i) = self.objects[..len].iter().position(|&o| o == object) else {
            return self;
        };
        if i + 1 == len {
            // The innermost object (a ray leaving the object it is in: every exit but from overlapping
            // objects): only the length changes, and the selects of the shift below are not needed.
            return Self {
                len: self.len - 1,
                ..self
            };
        }
        self.without_below_top(i)
    }

    /// [`Media::without`] for an object below the innermost, at `i`: the elements after it move down one
    /// (what `copy_within(i + 1..len, i)` leaves). Out of line: overlapping objects are rare.
    #[cold]
    #[inline(never)]
    fn without_below_top(self, i: usize) -> Self {
        let len = self.len as usize;
        Self {
            objects: std::array::from_fn(|k| {
                if k >= i && k + 1 < len {
                    self.objects[k + 1]
                } else {
                    self.objects[k]
                }
            }),
            len: self.len - 1,
        }
    }

    /// The media on both sides of a hit that crosses the surfaces of `crossings` (object, whether the ray
    /// leaves it) at one point: before (a left object the stack does not hold is added, since the segment
    /// ran inside it) and after.
    #[inline(always)]
    fn across(self, crossings: &[(u32, bool)]) -> (Self, Self) {
        // One surface (all but coincident ones): the loops of `across_coincident`, unrolled.
        match *crossings {
            [] => (self, self),
            [(object, leaving)] => {
                if leaving {
                    let before = self.with(object);
                    (before, before.without(object))
                } else {
                    (self, self.with(object))
                }
            }
            _ => self.across_coincident(crossings),
        }
    }

    /// [`Media::across`] for coincident surfaces, out of line: its loops, in line, had the compiler split
    /// every stack it holds in registers as `objects[0]`, `objects[1..5]` and the rest, and reload the
    /// stacks of the common one-surface case with a 16-byte load at offset 4 spanning the two 16-byte
    /// stores of their copy (a store-forwarding stall, ~6 % of `RayTree::trace`'s samples).
    #[cold]
    #[inline(never)]
    fn across_coincident(self, crossings: &[(u32, bool)]) -> (Self, Self) {
        let mut before = self;
        for &(object, leaving) in crossings {
            if leaving {
                before = before.with(object);
            }
        }
        let mut after = before;
        for &(object, leaving) in crossings {
            after = if leaving {
                after.without(object)
            } else {
                after.with(object)
            };
        }
        (before, after)
    }
}

/// The interior of an object as the ray tree sees it: dielectrics' and classic materials' (others bound
/// no medium).
fn object_interior(scene: &Scene, object: Option<u32>) -> Option<&Interior> {
    match &scene.materials[scene.objects[object? as usize].material as usize] {
        Material::Dielectric(d) => Some(&d.interior),
        Material::Classic(c) => Some(&c.interior),
        _ => None,
    }
}

/// Index of refraction of an object's interior as the ray tree refracts (and, for classic materials,
/// Fresnel-reflects) with it, at `wavelength_nm` when the branch carries one wavelength alone; 1 outside
/// every object and for Lambertian and conductor materials.
fn interior_ior(scene: &Scene, object: Option<u32>, wavelength_nm: Option<f32>) -> f32 {
    match (object_interior(scene, object), wavelength_nm) {
        (None, _) => 1.0,
        (Some(interior), None) => interior.ior,
        (Some(interior), Some(wavelength_nm)) => interior.ior_at(wavelength_nm),
    }
}

/// Whether an object's interior has an index that varies with wavelength.
fn interior_is_dispersive(scene: &Scene, object: Option<u32>) -> bool {
    object_interior(scene, object).is_some_and(Interior::is_dispersive)
}

/// The local frame at a hit, oriented toward the viewer.
#[derive(Clone, Copy)]
struct HitFrame<'a> {
    /// The shape's record of the hit, borrowed (not copied into every frame: a move of the whole record
    /// per hit).
    surface: &'a SurfaceHit,
    /// Geometric normal on the side the ray came from.
    geometric_normal: Vec3,
    /// Shading normal on the side the ray came from.
    shading_normal: Vec3,
    /// Whether the ray arrived from the back of the surface (leaving the object).
    exiting: bool,
    /// Media on the incident side (reflected children) and beyond the surface (transmitted children).
    media_before: Media,
    media_after: Media,
    /// The one wavelength the branch carries (after a dispersive split), which the indices of refraction
    /// are taken at; `None` while it carries them all.
    wavelength_nm: Option<f32>,
    /// Origins of the rays leaving the hit (shadow rays, children), offset off the surface once, told
    /// apart by `geometric_normal`.
    origins: SpawnOrigins,
    /// The primitive hit where a ray leaving it (beyond the grazing margin) on the side
    /// `geometric_normal` points to cannot hit it again
    /// ([`crate::shapes::Shape::cannot_meet_again`]), [`NO_PRIMITIVE`] otherwise; worked out once per hit
    /// for [`HitFrame::unhittable_toward`].
    unhittable_front: u32,
    /// The same for rays leaving to the other side.
    unhittable_back: u32,
}

impl HitFrame<'_> {
    /// The primitive a ray leaving the hit along `direction` cannot hit again
    /// ([`crate::shapes::Shape::cannot_meet_again`]), [`NO_PRIMITIVE`] where it may. Outside the grazing
    /// margin the cosine's sign is the side `SpawnOrigins::toward` and `toward_reversed` move the origin
    /// to, and also the sign of a point light's unnormalised offset from the hit.
    #[inline(always)]
    fn unhittable_toward(&self, direction: Vec3) -> u32 {
        let cos = direction.dot(self.geometric_normal);
        if cos > GRAZING_COSINE {
            self.unhittable_front
        } else if cos < -GRAZING_COSINE {
            self.unhittable_back
        } else {
            NO_PRIMITIVE
        }
    }

    /// Index beyond the surface over the index on the incident side, `η₂/η₁`, from the media on both
    /// sides. Computed where a shading model asks for it: most classic hits (opaque, not reflective)
    /// never do.
    fn relative_ior(&self, scene: &Scene) -> f32 {
        interior_ior(scene, self.media_after.innermost(), self.wavelength_nm)
            / interior_ior(scene, self.media_before.innermost(), self.wavelength_nm)
    }

    /// The mirror-reflected child, leaving on the viewer's side and staying in the current medium.
    #[inline(always)]
    fn reflected(&self, ray: &Ray, weight: f32, coefficient: Rgb) -> Spawn {
        let mut direction = reflect(ray.direction, self.shading_normal);
        // A shading normal can send the mirror direction below the geometric surface: reflect it back.
        if direction.dot(self.geometric_normal) < 0.0 {
            direction = reflect(direction, self.geometric_normal);
        }
        let direction = direction.normalize_or(self.geometric_normal);
        let unhittable = self.unhittable_toward(direction);
        Spawn {
            ray: Ray::new(self.origins.toward(direction), direction),
            kind: NodeKind::Reflected,
            weight,
            media: self.media_before,
            coefficient,
            unhittable,
        }
    }

    /// The transmitted child through an interface with `eta_ti = η_i/η_t`: straight on (a continued ray,
    /// using up no depth) when the interface is index-matched, refracted otherwise; `None` under total
    /// internal reflection.
    #[inline(always)]
    fn transmitted(
        &self,
        ray: &Ray,
        eta_ti: f32,
        index_matched: bool,
        weight: f32,
        coefficient: Rgb,
    ) -> Option<Spawn> {
        let (kind, direction) = if index_matched {
            (NodeKind::Continued, ray.direction)
        } else {
            (
                NodeKind::Refracted,
                refract(ray.direction, self.shading_normal, eta_ti)?,
            )
        };
        // Spawned through the surface: offset as along the reversed normal.
        let unhittable = self.unhittable_toward(direction);
        Some(Spawn {
            ray: Ray::new(self.origins.toward_reversed(direction), direction),
            kind,
            weight,
            media: self.media_after,
            coefficient,
            unhittable,
        })
    }
}

impl RayTree {
    /// The ray tree of `scene`'s settings (depth, cutoff and its rule), with the scene's radiance bounds
    /// when the rule needs them.
    #[must_use]
    pub fn for_scene(scene: &Scene) -> Self {
        let settings = &scene.settings;
        Self {
            max_depth: settings.max_depth,
            cutoff: settings.cutoff,
            cutoff_rule: settings.cutoff_rule,
            radiance_bounds: match settings.cutoff_rule {
                CutoffRule::Weight => RadianceBounds::unbounded(),
                CutoffRule::Contribution => RadianceBounds::for_scene(scene, settings.max_depth),
            },
        }
    }

    /// Whether a child of weight `weight` spawned at a hit of depth `parent_depth` is cut off: its weight
    /// below the cutoff (POV-Ray's rule), or its weight times the bound of the radiance it can return
    /// (the contribution rule: what pruning it can change the sample by).
    #[inline]
    fn cut_off(&self, weight: f32, parent_depth: u32) -> bool {
        match self.cutoff_rule {
            CutoffRule::Weight => weight < self.cutoff,
            CutoffRule::Contribution => {
                // The child's hit may spawn `max_depth − parent_depth − 1` more levels (one more when it
                // is a continued ray, which uses up no depth: take that, the larger).
                let levels = self.max_depth.saturating_sub(parent_depth);
                weight * self.radiance_bounds.below(levels) < self.cutoff
            }
        }
    }

    /// The threshold of POV-Ray's own weight tests outside [`RayTree::cut_off`] (a shadow caster whose
    /// `filter + transmit` is below it blocks; a transmitted share not above it spawns nothing): the
    /// cutoff under the weight rule, 0 (exact) under the contribution rule, where the child test alone
    /// prunes.
    #[inline]
    fn weight_threshold(&self) -> f32 {
        match self.cutoff_rule {
            CutoffRule::Weight => self.cutoff,
            CutoffRule::Contribution => 0.0,
        }
    }

    /// Radiance along a camera ray; its first-hit AOVs go to `first_hit` (`None` on entry, and left so
    /// when the ray escapes).
    pub fn sample<R: Radiance, T: Recorder>(
        &self,
        scene: &Scene,
        ray: &Ray,
        wavelengths: &R::Wavelengths,
        recorder: &mut T,
        first_hit: &mut Option<FirstHit>,
    ) -> R {
        let root = Branch {
            kind: NodeKind::Primary,
            depth: 0,
            weight: 1.0,
            media: Media::default(),
            parent: None,
            coefficient: Rgb::WHITE,
            wavelength: None,
            unhittable: NO_PRIMITIVE,
        };
        self.trace::<R, T>(scene, ray, root, wavelengths, recorder, first_hit)
    }

    /// Traces a child branch if the depth limit and cutoff allow it; black otherwise.
    fn child<R: Radiance, T: Recorder>(
        &self,
        scene: &Scene,
        parent: &Branch,
        node: usize,
        spawn: Spawn,
        wavelengths: &R::Wavelengths,
        recorder: &mut T,
    ) -> R {
        let Spawn {
            ray,
            kind,
            weight,
            media,
            coefficient,
            unhittable,
        } = spawn;
        // `parent.depth` is the level of the parent's hit; the child's own hit adds one unless it is a
        // continued ray. The limit is checked at the parent's level either way (POV-Ray's `TraceRay`).
        let branch = Branch {
            kind,
            depth: parent.depth,
            weight,
            media,
            parent: Some(node),
            coefficient,
            wavelength: parent.wavelength,
            unhittable,
        };
        let cut_off = !(weight > 0.0) || self.cut_off(weight, parent.depth);
        if parent.depth >= self.max_depth || cut_off {
            if T::ENABLED {
                let reason = if cut_off {
                    match self.cutoff_rule {
                        CutoffRule::Weight => "cut off (weight below cutoff)",
                        CutoffRule::Contribution => "cut off (largest contribution below cutoff)",
                    }
                } else {
                    "depth limit"
                };
                let index = recorder.push(empty_node(&branch, &ray, reason));
                recorder.finish(index, Rgb::BLACK);
            }
            return R::default();
        }
        recorder.count_ray(kind.into());
        self.trace::<R, T>(scene, &ray, branch, wavelengths, recorder, &mut None)
    }

    fn trace<R: Radiance, T: Recorder>(
        &self,
        scene: &Scene,
        ray: &Ray,
        mut branch: Branch,
        wavelengths: &R::Wavelengths,
        recorder: &mut T,
        first_hit: &mut Option<FirstHit>,
    ) -> R {
        let node = if T::ENABLED {
            let mut record = empty_node(&branch, ray, "background");
            record.wavelength_nm = branch
                .wavelength
                .and_then(|index| R::wavelength_nm(wavelengths, usize::from(index)));
            recorder.push(record)
        } else {
            0
        };
        let unhittable = branch.unhittable;
        // A camera ray ends at the camera's far clip plane.
        let reach = if branch.kind == NodeKind::Primary {
            scene.camera.reach(ray)
        } else {
            f32::INFINITY
        };
        let Some((primitive, candidate)) =
            scene
                .aggregate
                .closest_hit_counted(ray, reach, |index| index != unhittable, recorder)
        else {
            let background = scene.escaped::<R>(ray.direction, wavelengths);
            recorder.finish(node, background.to_rgb(wavelengths));
            return background;
        };
        let object_index = scene.primitive_objects[primitive as usize];
        let object = &scene.objects[object_index as usize];
        let material = &scene.materials[object.material as usize];
        // Mutable for a coincident surface's error bound alone (below): the frame borrows it.
        let mut surface = scene.surface_at(primitive, ray, &candidate);
        // Depth 0 (Mitsuba's `max_depth` 1): only emitters seen directly, no lighting at all.
        if self.max_depth == 0 {
            let emitted = match scene.emitted(
                primitive,
                surface.point,
                surface.geometric_normal,
                -ray.direction,
            ) {
                Some((light, emitted, _)) => scene.emission::<R>(light, emitted, wavelengths),
                None => R::default(),
            };
            recorder.finish(node, emitted.to_rgb(wavelengths));
            return emitted;
        }
        let exiting = ray.direction.dot(surface.geometric_normal) > 0.0;
        // The rule for each side, beyond its grazing margin (where it depends on the cosine's sign
        // alone): `geometric_normal` below faces the incident side, the outside unless exiting.
        let outward_sign = if exiting { -1.0 } else { 1.0 };
        let unhittable_front = unhittable_leaving(scene, primitive, outward_sign);
        let unhittable_back = unhittable_leaving(scene, primitive, -outward_sign);
        let geometric_normal = if exiting {
            -surface.geometric_normal
        } else {
            surface.geometric_normal
        };
        let shading_normal = if ray.direction.dot(Vec3::from(surface.shading_normal)) > 0.0 {
            -Vec3::from(surface.shading_normal)
        } else {
            Vec3::from(surface.shading_normal)
        };
        // Objects with an interior bound media (a classic surface's Fresnel reflection uses its interior's
        // index even when opaque, as in POV-Ray); Lambertian and conductor hits leave the stack as it is.
        let mut crossings = [(object_index, exiting), (u32::MAX, false)];
        let mut crossing_count = 0;
        if matches!(material, Material::Dielectric(_) | Material::Classic(_)) {
            crossing_count = 1;
            if scene.transmitting_objects > 1
                && material.spawns_transmission()
                && let Some((partner, partner_exiting, error)) =
                    coincident_surface(scene, ray, &candidate, &surface, object_index, recorder)
            {
                crossings[1] = (partner, partner_exiting);
                crossing_count = 2;
                // Children leave both surfaces: offset them by the error of either hit point.
                surface.point_error = error.into();
            }
        }
        let (media_before, media_after) = branch.media.across(&crossings[..crossing_count]);
        let wavelength_nm = branch
            .wavelength
            .and_then(|index| R::wavelength_nm(wavelengths, usize::from(index)));
        let frame = HitFrame {
            surface: &surface,
            geometric_normal,
            shading_normal,
            exiting,
            media_before,
            media_after,
            wavelength_nm,
            origins: SpawnOrigins::new(surface.point, surface.point_error.into(), geometric_normal),
            unhittable_front,
            unhittable_back,
        };
        if T::ENABLED {
            let name = format!(
                "{} ({} material '{}')",
                object.name,
                material.kind_name(),
                scene.material_names[object.material as usize]
            );
            recorder.annotate(node, |n| {
                n.hit = name;
                n.distance = frame.surface.t;
            });
        }
        let texture_point = object.texture_point(frame.surface.point);
        // In place rather than into a copy of the whole branch (one move of it less per hit).
        branch.depth += u32::from(branch.kind != NodeKind::Continued);
        // A transmitting interface whose index varies with wavelength, met by a branch that still carries
        // every wavelength: the tree splits deterministically, one branch per wavelength, each refracting
        // (and Fresnel-weighting) with its own index and carrying its wavelength alone from here on.
        let splits = if R::WAVELENGTH_COUNT > 0
            && branch.wavelength.is_none()
            && material.spawns_transmission()
            && (interior_is_dispersive(scene, frame.media_before.innermost())
                || interior_is_dispersive(scene, frame.media_after.innermost()))
        {
            R::WAVELENGTH_COUNT
        } else {
            0
        };
        let shade = |branch: &Branch,
                     frame: &HitFrame,
                     recorder: &mut T,
                     first_hit: &mut Option<FirstHit>| {
            self.shade_surface::<R, T>(
                scene,
                ray,
                branch,
                node,
                frame,
                material,
                texture_point,
                wavelengths,
                recorder,
                first_hit,
            )
        };
        let radiance = if splits == 0 {
            shade(&branch, &frame, recorder, first_hit)
        } else {
            // One wavelength per sample (`--wavelengths 1`) has nothing to split: the pass only gives the
            // branch its wavelength's index.
            if splits > 1 {
                if T::ENABLED {
                    recorder.annotate(node, |n| {
                        n.hit
                            .push_str(&format!(" (dispersive: split into {splits} wavelengths)"));
                    });
                }
                recorder.count_dispersive_split();
            }
            let mut sum = R::default();
            for index in 0..splits {
                let frame = HitFrame {
                    wavelength_nm: R::wavelength_nm(wavelengths, index),
                    ..frame
                };
                let branch = Branch {
                    wavelength: Some(index as u8),
                    ..branch
                };
                sum +=
                    shade(&branch, &frame, recorder, first_hit) * R::single_wavelength(index, 1.0);
            }
            sum
        };
        // An emitter seen from its front side adds its radiance.
        let radiance = match scene.emitted(
            primitive,
            frame.surface.point,
            frame.surface.geometric_normal,
            -ray.direction,
        ) {
            Some((light, emitted, _)) if emitted != Rgb::BLACK => {
                if T::ENABLED {
                    recorder.annotate(node, |n| n.local += emitted);
                }
                radiance + scene.emission::<R>(light, emitted, wavelengths)
            }
            _ => radiance,
        };
        // Physical media attenuate everything that reaches the ray through them (Beer–Lambert along the
        // segment); classic interiors fade as POV-Ray does, inside `shade_classic`.
        let radiance = match frame
            .media_before
            .innermost()
            .map(|o| &scene.materials[scene.objects[o as usize].material as usize])
        {
            Some(Material::Dielectric(d)) if d.interior.attenuates() => {
                let transmittance: R = d.interior.transmittance(frame.surface.t, wavelengths);
                if T::ENABLED {
                    let t = transmittance.to_rgb(wavelengths);
                    recorder.annotate(node, |n| n.attenuation = t);
                }
                radiance * transmittance
            }
            _ => radiance,
        };
        recorder.finish(node, radiance.to_rgb(wavelengths));
        radiance
    }

    /// The radiance a hit's material sends back along the ray (before emission and the absorption of the
    /// segment), with its children traced.
    #[allow(clippy::too_many_arguments)]
    fn shade_surface<R: Radiance, T: Recorder>(
        &self,
        scene: &Scene,
        ray: &Ray,
        branch: &Branch,
        node: usize,
        frame: &HitFrame,
        material: &Material,
        texture_point: Vec3,
        wavelengths: &R::Wavelengths,
        recorder: &mut T,
        first_hit: &mut Option<FirstHit>,
    ) -> R {
        match material {
            Material::Classic(classic) => {
                let color = classic.pigment.evaluate(texture_point);
                if branch.kind == NodeKind::Primary {
                    record_first_hit(first_hit, color.rgb, frame.shading_normal, frame.surface.t);
                }
                self.shade_classic::<R, T>(
                    scene,
                    ray,
                    branch,
                    node,
                    frame,
                    classic,
                    &color,
                    wavelengths,
                    recorder,
                )
            }
            Material::Bsdf(bsdf) => {
                // Direct light from the delta lights through the BSDF's non-delta lobes, in the surface's own
                // orientation (Mitsuba's one-sided BSDFs are black from behind); no recursion.
                let uv = frame.surface.uv;
                if branch.kind == NodeKind::Primary {
                    record_first_hit(
                        first_hit,
                        bsdf.albedo(uv),
                        Vec3::from(frame.surface.shading_normal),
                        frame.surface.t,
                    );
                }
                let shading = bsdf
                    .shading_frame(Vec3::from(frame.surface.shading_normal), frame.surface.dpdu);
                let ctx = crate::bsdf::BsdfContext::new(crate::bsdf::TransportMode::Radiance);
                let wo = shading.to_local(-ray.direction);
                self.gather_lights::<R, T>(
                    scene,
                    (frame, node, branch.weight),
                    wavelengths,
                    recorder,
                    |wi, arriving| {
                        bsdf.eval::<R>(&ctx, wo, shading.to_local(wi), uv, wavelengths) * arriving
                    },
                )
            }
            Material::Lambertian(lambertian) => {
                let albedo = lambertian.albedo.evaluate(texture_point).rgb;
                if branch.kind == NodeKind::Primary {
                    record_first_hit(first_hit, albedo, frame.shading_normal, frame.surface.t);
                }
                let albedo_over_pi: R = lambertian.reflectance_over_pi(albedo, wavelengths);
                let local = self.gather_lights::<R, T>(
                    scene,
                    (frame, node, branch.weight),
                    wavelengths,
                    recorder,
                    |wi, arriving| {
                        albedo_over_pi * arriving * frame.shading_normal.dot(wi).max(0.0)
                    },
                );
                if T::ENABLED {
                    let l = local.to_rgb(wavelengths);
                    recorder.annotate(node, |n| n.local = l);
                }
                local
            }
            Material::Conductor(conductor) => {
                let cos = (-ray.direction.dot(frame.shading_normal)).clamp(0.0, 1.0);
                // The RGB reflectance (albedo, cutoff weight), and for measured metals the variant's
                // per-wavelength value.
                let (reflectance, measured) = match &conductor.fresnel {
                    ConductorFresnel::Constant(r) => (*r, None),
                    ConductorFresnel::Measured(m) => {
                        (m.rgb, Some(R::from_measured(m, wavelengths)))
                    }
                    ConductorFresnel::Complex { eta, k } => {
                        let (e, kk) = (eta.rgb(), k.rgb());
                        let rgb = Rgb::new(
                            fresnel_conductor(cos, e.r, kk.r),
                            fresnel_conductor(cos, e.g, kk.g),
                            fresnel_conductor(cos, e.b, kk.b),
                        );
                        let measured = (eta.as_measured().is_some() || k.as_measured().is_some())
                            .then(|| {
                                R::from_spectrum_pair(
                                    eta,
                                    k,
                                    |eta, k| fresnel_conductor(cos, eta, k),
                                    wavelengths,
                                )
                            });
                        (rgb, measured)
                    }
                };
                if branch.kind == NodeKind::Primary {
                    record_first_hit(
                        first_hit,
                        reflectance,
                        frame.shading_normal,
                        frame.surface.t,
                    );
                }
                let weight = branch.weight * reflectance.max_value();
                let spawn = frame.reflected(ray, weight, reflectance);
                let child = self.child::<R, T>(scene, branch, node, spawn, wavelengths, recorder);
                measured.unwrap_or_else(|| R::from_rgb(reflectance, wavelengths)) * child
            }
            Material::Dielectric(_) => {
                if branch.kind == NodeKind::Primary {
                    record_first_hit(first_hit, Rgb::WHITE, frame.shading_normal, frame.surface.t);
                }
                self.shade_dielectric::<R, T>(
                    scene,
                    ray,
                    branch,
                    node,
                    frame,
                    wavelengths,
                    recorder,
                )
            }
        }
    }

    /// A light's colour arriving at the hit, after radial attenuation and shadow filtering, with the
    /// direction toward it. `None` when the light is behind the surface or fully shadowed.
    #[allow(clippy::too_many_arguments)]
    fn light_arriving<R: Radiance, T: Recorder>(
        &self,
        scene: &Scene,
        frame: &HitFrame,
        light: &Light,
        light_index: usize,
        node: usize,
        wavelengths: &R::Wavelengths,
        recorder: &mut T,
    ) -> Option<(Vec3, R, usize)> {
        let sample = light.sample(frame.surface.point)?;
        // No light from behind the surface, and no shadow ray wasted on it.
        if frame.shading_normal.dot(sample.wi) < 1e-10
            || frame.geometric_normal.dot(sample.wi) <= 0.0
        {
            return None;
        }
        // The light's own colour upsampled, then attenuated: its spectrum keeps its shape with distance.
        let mut arriving =
            R::from_emission(sample.emitted, || light.measured_spectrum(), wavelengths)
                * sample.attenuation;
        let mut transmittance = R::splat(1.0);
        let mut blocker = String::new();
        // Where a recorded shadow ray ends on its blocker (the light's distance otherwise).
        let mut blocker_distance = None;
        // The recorded shadow node (0 when nothing is recorded).
        let mut shadow_node = 0;
        // No shadow ray where nothing casts shadows (the answer would be "unblocked").
        if sample.casts_shadows && scene.has_shadow_casters {
            // Toward a point light the segment is measured from the offset origin and ends just short of
            // the light (`Ray::spawn_to`), so a surface the light lies on does not shadow it.
            let (shadow, distance) = match light.position() {
                Some(position) => Ray::spawn_to_point_from(&frame.origins, position),
                None => (
                    Ray::new(frame.origins.toward(sample.wi), sample.wi),
                    sample.distance,
                ),
            };
            // Toward a point light the origin's side is that of the unnormalised `position − point`,
            // whose sign against the normal can differ from `wi`'s only within the grazing margin.
            let unhittable = frame.unhittable_toward(sample.wi);
            recorder.count_ray(RayKind::Shadow);
            transmittance = self.shadow_transmittance::<R>(
                scene,
                shadow,
                distance,
                unhittable,
                light_index,
                wavelengths,
                (&mut blocker, &mut blocker_distance),
                T::ENABLED,
                recorder,
            );
            arriving *= transmittance;
        }
        if T::ENABLED {
            let branch = Branch {
                kind: NodeKind::Shadow,
                depth: 0,
                weight: 0.0,
                media: Media::default(),
                parent: Some(node),
                coefficient: Rgb::WHITE,
                wavelength: None,
                unhittable: NO_PRIMITIVE,
            };
            let origin_ray = Ray::new(frame.surface.point, sample.wi);
            let hit = if blocker.is_empty() {
                format!("light {light_index} ({})", light.kind_name())
            } else {
                blocker
            };
            let mut record = empty_node(&branch, &origin_ray, &hit);
            record.distance = blocker_distance.unwrap_or(sample.distance);
            record.local = arriving.to_rgb(wavelengths);
            let t = transmittance.to_rgb(wavelengths);
            record.attenuation = t * sample.attenuation;
            // Until the surface credits this light's share (`credit_shadow_node`): nothing.
            record.coefficient = Rgb::BLACK;
            shadow_node = recorder.push(record);
            recorder.finish(shadow_node, arriving.to_rgb(wavelengths));
        }
        if arriving.is_black() {
            None
        } else {
            Some((sample.wi, arriving, shadow_node))
        }
    }

    /// The light every light sends off the surface of `frame` toward the viewer, `share_of(wi, arriving)`
    /// for each light that reaches it (from `wi`, `arriving` after its shadow ray), summed; in a recorded
    /// tree each share is credited to its shadow ray ([`credit_shadow_node`]). `node` and `weight` are the
    /// surface's node and branch weight.
    fn gather_lights<R: Radiance, T: Recorder>(
        &self,
        scene: &Scene,
        (frame, node, weight): (&HitFrame, usize, f32),
        wavelengths: &R::Wavelengths,
        recorder: &mut T,
        share_of: impl Fn(Vec3, R) -> R,
    ) -> R {
        let mut local = R::default();
        for (light_index, light) in scene.lights.iter().enumerate() {
            if let Some((wi, arriving, shadow_node)) = self.light_arriving::<R, T>(
                scene,
                frame,
                light,
                light_index,
                node,
                wavelengths,
                recorder,
            ) {
                let share = share_of(wi, arriving);
                local += share;
                if T::ENABLED {
                    let (arriving, share) =
                        (arriving.to_rgb(wavelengths), share.to_rgb(wavelengths));
                    credit_shadow_node(recorder, shadow_node, arriving, share, weight);
                }
            }
        }
        local
    }

    /// Fraction of light passing from the shadow ray's origin to `distance` along it: 0 behind an opaque
    /// shadow caster; through transparent classic surfaces, filtered by `P·f + t` at every crossing and
    /// faded inside them (POV-Ray's filtered shadows; shadow rays are not refracted). `unhittable` is the
    /// primitive the ray leaves and cannot hit again ([`Branch::unhittable`]); at every crossing the walk
    /// goes on with the primitive crossed in its place where the rule holds for it.
    // Kept out of line, as before shadow rays were counted (inlining it into `light_arriving` costs ~1 %
    // more instructions on scenes/whitted.toml).
    #[inline(never)]
    #[allow(clippy::too_many_arguments)]
    fn shadow_transmittance<R: Radiance>(
        &self,
        scene: &Scene,
        mut ray: Ray,
        distance: f32,
        mut unhittable: u32,
        light_index: usize,
        wavelengths: &R::Wavelengths,
        (blocker, blocker_distance): (&mut String, &mut Option<f32>),
        describe: bool,
        counter: &mut impl NodeCounter,
    ) -> R {
        // POV-Ray's shadow cache (`Trace::TestShadow`'s light-source cache): the opaque caster that last
        // blocked a shadow ray toward this light, on this thread, is tested first, since neighbouring
        // points are usually shadowed by the same object. Exact: any opaque caster on the segment leaves it
        // in shadow, whatever else lies along it. A recorded tree names its blockers, so it walks as before.
        let cache_slot = (!describe && light_index < SHADOW_CACHE_SLOTS).then_some(light_index);
        if let Some(slot) = cache_slot {
            let cached = SHADOW_CACHE.with(|cache| cache[slot].get());
            if cached != NO_BLOCKER {
                // The entry may be from another scene rendered on this thread: use it only where it names
                // an opaque shadow caster of this one.
                let index = cached as usize;
                if cached != unhittable
                    && index < scene.primitive_casts_shadows.len()
                    && scene.primitive_casts_shadows[index]
                    && !scene.primitive_transmits_shadows[index]
                    && scene.aggregate.shapes[index]
                        .intersect(&ray, distance)
                        .is_some_and(|candidate| candidate.t < distance)
                {
                    return R::default();
                }
                SHADOW_CACHE.with(|cache| cache[slot].set(NO_BLOCKER));
            }
        }
        let remember = |primitive: u32| {
            if let Some(slot) = cache_slot {
                SHADOW_CACHE.with(|cache| cache[slot].set(primitive));
            }
        };
        // The shadow casters a query from a ray that cannot hit `unhittable` again admits.
        let casts = |unhittable: u32| {
            move |primitive: u32| {
                primitive != unhittable && scene.primitive_casts_shadows[primitive as usize]
            }
        };
        // (A recorded tree walks instead, to name the blocker and where it is.)
        if !scene.has_transmitting_shadow_casters && !describe {
            return if let Some(primitive) = scene.aggregate.any_hit_primitive_counted(
                &ray,
                distance,
                casts(unhittable),
                counter,
            ) {
                remember(primitive);
                R::default()
            } else {
                R::splat(1.0)
            };
        }
        // A scene of a few spheres over planes: every crossing of the segment from one pass, sorted by
        // distance (the walk below asks again from each crossing: three queries through one glass sphere).
        if !describe
            && scene.aggregate.bounding_spheres().is_some()
            && let Some(transmittance) = self.shadow_transmittance_in_one_pass::<R>(
                scene,
                &ray,
                distance,
                casts(unhittable),
                wavelengths,
                counter,
                &remember,
            )
        {
            return transmittance;
        }
        // One walk through every shadow caster, nearest first: an opaque one ends it in shadow, transparent
        // ones filter and fade the light. (Asking first for any opaque caster with an any-hit query costs a
        // second traversal on every unshadowed segment, the common case.)
        let mut filter = ShadowFilter::<R>::new();
        let mut remaining = distance;
        let mut travelled = 0.0f32;
        for _ in 0..1024 {
            let Some((primitive, candidate)) =
                scene
                    .aggregate
                    .closest_hit_counted(&ray, remaining, casts(unhittable), counter)
            else {
                return filter.transmittance;
            };
            if !describe && !scene.primitive_transmits_shadows[primitive as usize] {
                remember(primitive);
                return R::default();
            }
            let surface =
                scene.aggregate.shapes[primitive as usize].surface_geometry(&ray, &candidate);
            let object_index = scene.primitive_objects[primitive as usize];
            let cos_outward = ray.direction.dot(surface.geometric_normal);
            let exiting = cos_outward > 0.0;
            travelled += surface.t;
            let crossed = filter.cross(
                scene,
                object_index,
                surface.point,
                exiting,
                travelled,
                self.weight_threshold(),
                wavelengths,
            );
            if describe {
                let name = &scene.objects[object_index as usize].name;
                *blocker = match crossed {
                    Crossed::Filtered => format!("filtered by {name}"),
                    Crossed::Blocked => format!("blocked by {name}"),
                };
                if crossed == Crossed::Blocked {
                    *blocker_distance = Some(travelled);
                }
            }
            if crossed == Crossed::Blocked {
                return R::default();
            }
            remaining -= surface.t;
            if !(remaining > 0.0) {
                return filter.transmittance;
            }
            let normal = if exiting {
                -surface.geometric_normal
            } else {
                surface.geometric_normal
            };
            ray = Ray::spawn(
                surface.point,
                surface.point_error.into(),
                normal,
                ray.direction,
            );
            // `Ray::spawn` moves the origin to the side the direction points to, the outside where the
            // ray was exiting (a strict `direction·normal > 0`; the rule's margin keeps this exact).
            unhittable = unhittable_leaving(scene, primitive, cos_outward);
        }
        // More crossings than any real stack of transparent surfaces: treat the segment as blocked
        // rather than lit by what the walk has not reached.
        R::default()
    }

    /// [`RayTree::shadow_transmittance`]'s walk from one query, where the aggregate can list every crossing
    /// of the segment at once ([`crate::accel::Aggregate::segment_crossings`]: a few spheres over planes);
    /// `None` where it cannot. Each crossing is where the walk's query from the crossing before would find
    /// it, up to rounding: both are computed along one line, this one from the segment's origin. A sphere's
    /// exit is the far root of the same quadratic rather than a root from a ray spawned at its entry.
    #[allow(clippy::too_many_arguments)]
    #[inline]
    fn shadow_transmittance_in_one_pass<R: Radiance>(
        &self,
        scene: &Scene,
        ray: &Ray,
        distance: f32,
        casts: impl Fn(u32) -> bool,
        wavelengths: &R::Wavelengths,
        counter: &mut impl NodeCounter,
        remember: &impl Fn(u32),
    ) -> Option<R> {
        let mut crossings = [Crossing::default(); ONE_PASS_CROSSINGS];
        let blocks = |primitive: u32| !scene.primitive_transmits_shadows[primitive as usize];
        let count = match scene.aggregate.segment_crossings(
            ray,
            distance,
            casts,
            blocks,
            counter,
            &mut crossings,
        )? {
            // Any opaque caster on the segment leaves it in shadow, wherever it lies.
            SegmentCrossings::Blocked(primitive) => {
                remember(primitive);
                return Some(R::default());
            }
            SegmentCrossings::Listed(count) => count,
        };
        if count == 0 {
            return Some(R::splat(1.0));
        }
        let crossings = &mut crossings[..count];
        // Nearest first; the sort is stable, so a tangent sphere's entry stays ahead of its exit (the
        // distances are positive and finite: `total_cmp` orders them as `<` does).
        crossings.sort_by(|a, b| a.t.total_cmp(&b.t));
        let mut filter = ShadowFilter::<R>::new();
        let origin = ray.origin.as_dvec3();
        let direction = ray.direction.as_dvec3();
        for crossing in crossings.iter() {
            let point = (origin + crossing.t * direction).as_vec3();
            let object_index = scene.primitive_objects[crossing.primitive as usize];
            let crossed = filter.cross(
                scene,
                object_index,
                point,
                crossing.exiting,
                crossing.t as f32,
                self.weight_threshold(),
                wavelengths,
            );
            if crossed == Crossed::Blocked {
                return Some(R::default());
            }
        }
        Some(filter.transmittance)
    }

    /// POV-Ray's classic shading (see [`crate::materials::classic`]).
    #[allow(clippy::too_many_arguments)]
    fn shade_classic<R: Radiance, T: Recorder>(
        &self,
        scene: &Scene,
        ray: &Ray,
        branch: &Branch,
        node: usize,
        frame: &HitFrame,
        material: &crate::materials::ClassicMaterial,
        color: &SurfaceColor,
        wavelengths: &R::Wavelengths,
        recorder: &mut T,
    ) -> R {
        let shading = ShadingFrame {
            ray_direction: ray.direction,
            normal: frame.shading_normal,
        };
        let mut local = material.ambient_and_emission(color, scene.ambient_light);
        let mut pigment_spectrum: Option<R> = None;
        // Ambient and emission are the pigment times a colour; when that colour is grey (the usual case)
        // the pigment's spectrum serves here too, times white light.
        let ambient_factor = material.ambient * scene.ambient_light + material.emission;
        let mut radiance = if local.is_black() {
            R::default()
        } else if ambient_factor.r == ambient_factor.g && ambient_factor.g == ambient_factor.b {
            let opacity = 1.0 - color.filter - color.transmit;
            let pigment =
                *pigment_spectrum.get_or_insert_with(|| R::from_rgb(color.rgb, wavelengths));
            pigment * R::from_rgb_illuminant(Rgb::WHITE, wavelengths) * (ambient_factor.r * opacity)
        } else {
            R::from_rgb_illuminant(local, wavelengths)
        };
        for (light_index, light) in scene.lights.iter().enumerate() {
            if let Some((wi, arriving, shadow_node)) = self.light_arriving::<R, T>(
                scene,
                frame,
                light,
                light_index,
                node,
                wavelengths,
                recorder,
            ) {
                // `direct` is linear in the light's colour, channel by channel, and in the pigment: its
                // weights for white light times the arriving light are exact in RGB and evaluate per
                // wavelength in spectral variants (the arriving light stays an illuminant spectrum).
                let highlights = light.casts_shadows();
                if let Some(weights) = material.direct_weights(color, &shading, wi, highlights) {
                    // The pigment's spectrum is upsampled once per hit, whatever the number of lights.
                    let pigment = *pigment_spectrum
                        .get_or_insert_with(|| R::from_rgb(color.rgb, wavelengths));
                    radiance += (pigment * weights.pigment + R::splat(weights.white)) * arriving;
                    if T::ENABLED {
                        let arriving = arriving.to_rgb(wavelengths);
                        let share = weights.apply(color.rgb) * arriving;
                        local += share;
                        credit_shadow_node(recorder, shadow_node, arriving, share, branch.weight);
                    }
                }
            }
        }
        if T::ENABLED {
            recorder.annotate(node, |n| n.local = local);
        }

        let interior = &material.interior;
        let cos_incidence = (-ray.direction.dot(frame.shading_normal)).clamp(0.0, 1.0);
        let reflective = material.reflection.is_reflective();
        let transparent = color.is_transparent();
        // An opaque surface that does not reflect (most hits) spawns no child, and its reflectivity
        // weighs nothing: it is not computed, nor is the relative index beyond the surface over the index
        // here (η₂/η₁; unused then).
        let (reflectivity, reflection_weight, relative_ior) = if reflective || transparent {
            let relative_ior = frame.relative_ior(scene);
            let (reflectivity, weight) = material.reflectivity(color, cos_incidence, relative_ior);
            (reflectivity, weight, relative_ior)
        } else {
            (Rgb::BLACK, 0.0, 1.0)
        };
        let filter = material.transmission_filter(color, reflectivity);
        let transmitted_share = povray_greyscale(filter).abs().min(1.0);
        let mut total_internal_reflection = false;
        if transparent && transmitted_share > self.weight_threshold() {
            let weight = branch.weight * filter.r.abs().max(filter.g.abs()).max(filter.b.abs());
            // Fade over the path inside, applied where the ray leaves the object (POV-Ray's placement).
            let fade = if frame.exiting && interior.attenuates() {
                interior.transmittance::<R>(frame.surface.t, wavelengths)
            } else {
                R::splat(1.0)
            };
            let eta_ti = 1.0 / relative_ior;
            let index_matched = (eta_ti - 1.0).abs() < 1e-10;
            let coefficient = fade.to_rgb(wavelengths) * filter;
            match frame.transmitted(ray, eta_ti, index_matched, weight, coefficient) {
                Some(spawn) => {
                    let child =
                        self.child::<R, T>(scene, branch, node, spawn, wavelengths, recorder);
                    radiance += fade * child * R::from_rgb(filter, wavelengths);
                }
                None => {
                    // Total internal reflection: the reflected light is added unfiltered. POV-Ray weighs
                    // the branch by the filter all the same; its true coefficient is the fade.
                    total_internal_reflection = true;
                    let weight = match self.cutoff_rule {
                        CutoffRule::Weight => weight,
                        CutoffRule::Contribution => {
                            branch.weight * fade.to_rgb(wavelengths).max_value()
                        }
                    };
                    let spawn = frame.reflected(ray, weight, fade.to_rgb(wavelengths));
                    let child =
                        self.child::<R, T>(scene, branch, node, spawn, wavelengths, recorder);
                    radiance += fade * child;
                }
            }
        }
        if reflective && !total_internal_reflection {
            let weight = branch.weight * reflection_weight;
            let spawn = frame.reflected(ray, weight, reflectivity);
            let child = self.child::<R, T>(scene, branch, node, spawn, wavelengths, recorder);
            let child = if material.reflection.exponent == 1.0 {
                child
            } else {
                // Radiance is non-negative; clamp so a fractional power can never make NaN.
                child
                    .clamp_non_negative()
                    .powf(1.0 / material.reflection.exponent)
            };
            radiance += R::from_rgb(reflectivity, wavelengths) * child;
        }
        radiance
    }

    /// A smooth dielectric: exact Fresnel split into a reflected and a refracted child, total internal
    /// reflection, and the `η_i²/η_t²` radiance scaling across the interface.
    #[allow(clippy::too_many_arguments)]
    fn shade_dielectric<R: Radiance, T: Recorder>(
        &self,
        scene: &Scene,
        ray: &Ray,
        branch: &Branch,
        node: usize,
        frame: &HitFrame,
        wavelengths: &R::Wavelengths,
        recorder: &mut T,
    ) -> R {
        let cos_incidence = (-ray.direction.dot(frame.shading_normal)).clamp(0.0, 1.0);
        // The incident side is the "outside" of the interface, whose relative index is η₂/η₁.
        let relative_ior = frame.relative_ior(scene);
        let fresnel = fresnel_dielectric(cos_incidence, relative_ior);
        let mut radiance = R::default();
        if fresnel.reflectance < 1.0 {
            let share = (1.0 - fresnel.reflectance) * fresnel.eta_ti * fresnel.eta_ti;
            let coefficient = Rgb::new(share, share, share);
            let index_matched = relative_ior == 1.0;
            if let Some(spawn) = frame.transmitted(
                ray,
                fresnel.eta_ti,
                index_matched,
                branch.weight * share,
                coefficient,
            ) {
                let child = self.child::<R, T>(scene, branch, node, spawn, wavelengths, recorder);
                radiance += child * share;
            }
        }
        if fresnel.reflectance > 0.0 {
            let share = fresnel.reflectance;
            let spawn = frame.reflected(ray, branch.weight * share, Rgb::new(share, share, share));
            let child = self.child::<R, T>(scene, branch, node, spawn, wavelengths, recorder);
            radiance += child * share;
        }
        radiance
    }
}

/// Another transmitting object whose surface passes through the hit point within the two hit points' error
/// bounds (two boxes sharing a face, a sphere inside an identical one): `(object, whether the ray leaves
/// it, the error bound covering both hit points)`. The spawned children would start beyond such a surface
/// and never see it, so the hit crosses both at once.
fn coincident_surface(
    scene: &Scene,
    ray: &Ray,
    candidate: &crate::shapes::Candidate,
    surface: &SurfaceHit,
    object: u32,
    counter: &mut impl NodeCounter,
) -> Option<(u32, bool, Vec3)> {
    let cos = ray.direction.dot(surface.geometric_normal).abs();
    if !(cos > 0.0) {
        return None;
    }
    // Along the ray a surface within the error box lies at most |error|/cos beyond this hit (and at least
    // one float beyond, so that a surface at exactly the same t is found: the query's bound is exclusive).
    let reach = next_float_up(candidate.t + 2.0 * surface.point_error.length() / cos);
    let accept = |primitive: u32| {
        let other = scene.primitive_objects[primitive as usize];
        other != object
            && scene.materials[scene.objects[other as usize].material as usize]
                .spawns_transmission()
    };
    let (primitive, other) = scene
        .aggregate
        .closest_hit_counted(ray, reach, accept, counter)?;
    let other_surface = scene.aggregate.shapes[primitive as usize].surface_geometry(ray, &other);
    let gap = (other_surface.point - surface.point).abs();
    let error = Vec3::from(surface.point_error + other_surface.point_error);
    if gap.cmpgt(error).any() {
        return None;
    }
    Some((
        scene.primitive_objects[primitive as usize],
        ray.direction.dot(other_surface.geometric_normal) > 0.0,
        error + gap,
    ))
}

/// Credits a light's share of its surface's local light, `share` (RGB), to the recorded shadow ray that
/// fetched the light, `arriving` (`prism trace`): the node's coefficient becomes what the surface passes
/// on of the arriving light, per channel, so its contribution is that light's share of the pixel; its
/// weight is its parent's, `parent_weight`, times the largest of them.
fn credit_shadow_node<T: Recorder>(
    recorder: &mut T,
    shadow_node: usize,
    arriving: Rgb,
    share: Rgb,
    parent_weight: f32,
) {
    let ratio = |share: f32, arriving: f32| {
        if arriving > 0.0 {
            share / arriving
        } else {
            0.0
        }
    };
    let coefficient = Rgb::new(
        ratio(share.r, arriving.r),
        ratio(share.g, arriving.g),
        ratio(share.b, arriving.b),
    );
    recorder.annotate(shadow_node, |node| {
        node.coefficient = coefficient;
        node.weight = parent_weight * coefficient.max_component();
    });
    recorder.finish(shadow_node, arriving);
}

/// Records a camera ray's first hit in `first_hit`, field by field in place. Building the `FirstHit` in
/// a temporary and storing it whole had the compiler copy it with loads wider than the stores that had
/// just filled the temporary, which stalled (store forwarding fails for a load spanning two stores);
/// the sample reads the record back only after the whole ray tree, long after these stores.
#[inline(always)]
fn record_first_hit(first_hit: &mut Option<FirstHit>, albedo: Rgb, normal: Vec3, depth: f32) {
    let hit = first_hit.get_or_insert_with(FirstHit::default);
    hit.albedo = albedo;
    hit.normal = normal;
    hit.depth = depth;
}

/// A node with the branch's data and nothing hit yet.
fn empty_node(branch: &Branch, ray: &Ray, hit: &str) -> TraceNode {
    TraceNode {
        parent: branch.parent,
        kind: branch.kind,
        depth: branch.depth
            + u32::from(branch.kind != NodeKind::Continued && branch.kind != NodeKind::Shadow),
        origin: ray.origin,
        direction: ray.direction,
        hit: hit.to_owned(),
        distance: f32::INFINITY,
        local: Rgb::BLACK,
        attenuation: Rgb::WHITE,
        weight: branch.weight,
        coefficient: branch.coefficient,
        radiance: Rgb::BLACK,
        contribution: Rgb::BLACK,
        wavelength_nm: None,
    }
}
