//! Area lights: an emitter attached to every primitive of one object, as Mitsuba 3's `area` emitter
//! (`src/emitters/area.cpp`) with a uniform `radiance`.
//!
//! - One-sided: radiance leaves the front side only, the side the primitive's geometric normal points to
//!   (Mitsuba: `eval` returns the radiance when `Frame3f::cos_theta(si.wi) > 0`; `sample_direction` and
//!   `pdf_direction` require `dot(ds.d, ds.n) < 0`). Mitsuba measures that on smooth meshes against the
//!   interpolated normal; prism uses the geometric normal throughout, which agrees wherever the two lie on the
//!   same side (prism keeps shading normals on the geometric side).
//! - Sampling: a primitive is chosen in proportion to its area (Mitsuba's mesh `m_area_pmf`), then a point on
//!   it as [`Shape::sample_solid_angle`] does (the cone for spheres seen from outside, area otherwise).
//! - The shapes that can carry one: spheres and ellipsoids, discs, triangles (meshes) and boxes.

use std::ops::Range;

use glam::{Vec2, Vec3};

use crate::math::{Distribution1D, SurfacePoint};
use crate::radiance::{Rgb, Spectrum};
use crate::shapes::{AreaSample, DirectionSample, Shape};

use super::{EmitterHit, LightSampleLi};

/// A point drawn on a triangle of an area light before the receiving point is known
/// ([`AreaLight::sample_point`]): the first half of [`AreaLight`]'s light sampling, which depends on the
/// random numbers alone.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LightPoint {
    /// The point, its error bound, normal and area density.
    surface: AreaSample,
    /// Probability of the triangle it lies on.
    probability: f32,
}

/// An area light on the primitives `primitives` (indices into the scene's shapes) of object `object`.
#[derive(Clone, Debug, PartialEq)]
pub struct AreaLight {
    /// Emitted radiance, uniform over the surface and over the front hemisphere.
    pub radiance: Spectrum,
    /// Index of the object it belongs to.
    pub object: u32,
    /// The object's primitives: a contiguous range of indices into the scene's shapes.
    pub primitives: Range<u32>,
    /// Total world-space area.
    pub area: f64,
    /// Choice of a primitive, by area.
    selection: Distribution1D,
}

impl AreaLight {
    /// The choice of one of its primitives, by area.
    #[inline]
    #[must_use]
    pub(crate) fn selection(&self) -> &crate::math::distribution::Distribution1D {
        &self.selection
    }

    /// An area light of `radiance` on `shapes[primitives]`; an error naming the problem when the range is
    /// empty, a primitive cannot be sampled (planes, cylinders, cones) or the total area is not positive.
    pub fn new(
        radiance: Spectrum,
        object: u32,
        primitives: Range<u32>,
        shapes: &[Shape],
    ) -> Result<Self, String> {
        let Some(range) = shapes.get(primitives.start as usize..primitives.end as usize) else {
            return Err(format!(
                "primitives {primitives:?} lie outside the {} shapes",
                shapes.len()
            ));
        };
        let mut areas = Vec::with_capacity(range.len());
        for shape in range {
            match shape.area() {
                Some(area) => areas.push(area),
                None => {
                    return Err(format!(
                        "a {} cannot carry an area light (only spheres, discs, boxes and triangle meshes can)",
                        shape.kind_name()
                    ));
                }
            }
        }
        let area: f64 = areas.iter().sum();
        if !(area > 0.0) || !area.is_finite() {
            return Err(format!("an area light needs a positive area, found {area}"));
        }
        let weights: Vec<f32> = areas.iter().map(|&a| a as f32).collect();
        let selection = Distribution1D::new(&weights).ok_or("an area light needs a primitive")?;
        Ok(Self {
            radiance,
            object,
            primitives,
            area,
            selection,
        })
    }

    /// Probability that sampling chooses `primitive` (0 for a primitive of another object).
    #[inline]
    #[must_use]
    pub fn primitive_probability(&self, primitive: u32) -> f32 {
        if self.primitives.contains(&primitive) {
            self.selection
                .probability((primitive - self.primitives.start) as usize)
        } else {
            0.0
        }
    }

    /// Radiance leaving a point of the light with unit geometric normal `normal` toward `wo` (pointing away
    /// from the surface): `radiance` on the front side, black behind.
    #[inline]
    #[must_use]
    pub fn radiance_leaving(&self, normal: Vec3, wo: Vec3) -> Rgb {
        if normal.dot(wo) > 0.0 {
            self.radiance.rgb()
        } else {
            Rgb::BLACK
        }
    }

    /// See [`super::Light::sample_li`].
    #[inline]
    pub(super) fn sample_li(
        &self,
        reference: Vec3,
        u: Vec2,
        shapes: &[Shape],
    ) -> Option<LightSampleLi> {
        let (index, probability, reused) = self.selection.sample_discrete(u.x);
        let shape = &shapes[self.primitives.start as usize + index];
        let sample = shape.sample_solid_angle(reference, Vec2::new(reused, u.y))?;
        // Only the front side emits: the direction from the light to the receiver must leave through it.
        if sample.surface.normal.dot(-sample.wi) <= 0.0 {
            return None;
        }
        let pdf = sample.pdf * probability;
        (pdf > 0.0 && pdf.is_finite()).then_some(LightSampleLi {
            wi: sample.wi,
            distance: sample.distance,
            radiance: self.radiance.rgb(),
            falloff: 1.0,
            pdf,
            delta: false,
            target: Some(SurfacePoint {
                point: sample.surface.point,
                error: sample.surface.point_error,
                normal: sample.surface.normal,
            }),
            casts_shadows: true,
        })
    }

    /// The point `Self::sample_li` draws with `u` when it falls on a triangle (`None` for other
    /// primitives, whose sampling may depend on the receiver: the cone of a sphere).
    #[inline]
    #[must_use]
    pub fn sample_point(&self, u: Vec2, shapes: &[Shape]) -> Option<LightPoint> {
        let (index, probability, reused) = self.selection.sample_discrete(u.x);
        match &shapes[self.primitives.start as usize + index] {
            Shape::Triangle(triangle) => Some(LightPoint {
                surface: triangle.sample_area(Vec2::new(reused, u.y)),
                probability,
            }),
            _ => None,
        }
    }

    /// `Self::sample_li` from `reference` completed from the point it draws, `point`: the conversion
    /// from area to solid angle that [`Shape::sample_solid_angle`] makes ([`AreaSample::seen_from`]), then
    /// the same checks.
    #[inline]
    #[must_use]
    pub fn sample_li_at(&self, reference: Vec3, point: &LightPoint) -> Option<LightSampleLi> {
        let DirectionSample {
            surface,
            wi,
            distance,
            pdf,
        } = point.surface.seen_from(reference)?;
        // Only the front side emits: the direction from the light to the receiver must leave through it.
        if surface.normal.dot(-wi) <= 0.0 {
            return None;
        }
        let pdf = pdf * point.probability;
        (pdf > 0.0 && pdf.is_finite()).then_some(LightSampleLi {
            wi,
            distance,
            radiance: self.radiance.rgb(),
            falloff: 1.0,
            pdf,
            delta: false,
            target: Some(SurfacePoint {
                point: surface.point,
                error: surface.point_error,
                normal: surface.normal,
            }),
            casts_shadows: true,
        })
    }

    /// See [`super::Light::pdf_li`].
    #[inline]
    pub(super) fn pdf_li(
        &self,
        reference: Vec3,
        wi: Vec3,
        hit: Option<&EmitterHit>,
        shapes: &[Shape],
    ) -> f32 {
        let Some(hit) = hit else {
            return 0.0;
        };
        let probability = self.primitive_probability(hit.primitive);
        if probability == 0.0 || hit.normal.dot(wi) >= 0.0 {
            return 0.0;
        }
        probability
            * shapes[hit.primitive as usize].pdf_solid_angle(reference, hit.point, hit.normal)
    }

    /// Emitted power `π·A·L` (luminance), for power-proportional light selection.
    #[must_use]
    pub fn power(&self) -> f32 {
        std::f32::consts::PI * self.area as f32 * super::luminance(self.radiance.rgb())
    }
}
