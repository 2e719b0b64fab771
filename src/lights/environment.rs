//! Lights at infinity that surround the scene: a constant environment (Mitsuba 3's `constant`) and an
//! equirectangular environment map (Mitsuba 3's `envmap`, `src/emitters/envmap.cpp`).
//!
//! ## The environment map's conventions, exactly Mitsuba's
//! - Emitter space is `y`-up. A unit direction `d` in emitter space (`d = to_world⁻¹·ω`, normalised; Mitsuba
//!   applies `to_world.inverse()` and does not normalise, the same for the rotations a `to_world` holds) has
//!   `u = atan2(d.x, −d.z)/2π` and `v = acos(d.y)/π` (`direction_to_uv`); inversely
//!   `d = (sin φ sin θ, cos θ, −cos φ sin θ)` with `θ = πv`, `φ = 2πu` (`uv_to_direction`). So the image's top
//!   row is `+y`, its centre column looks along `+z`, and `u` grows from `−z` toward `+x`.
//! - Lookups are bilinear (`eval_spectrum`): texel-centred and periodic in `u` (column `i` at
//!   `u = (i + ½)/W`), "align corners" and clamped in `v` (row `j` at `v = j/(H − 1)`, so the first and last
//!   rows are the poles). The radiance is the interpolated pixel times `scale`.
//! - Images narrower than 2 or lower than 3 pixels are padded by repeating the last column and row (Mitsuba's
//!   `Bitmap::pad_to(2, 3)`). Negative and non-finite pixel values are read as 0.
//!
//! ## Sampling (prism's own, exact for the lookup above)
//! The `W × (H − 1)` cells between pixel centres (cell `(i, j)` spans `u ∈ [(i + ½)/W, (i + 3/2)/W)`,
//! wrapping, and `v ∈ [j/(H − 1), (j + 1)/(H − 1))`) form a 2D piecewise-constant distribution with weights
//! `mean luminance of the cell's four corner pixels × mean sin θ over the cell`. Bilinear radiance is positive
//! only where some corner is, so every direction with radiance has a positive density. A uniform point of the
//! cell gives the direction; its density per unit solid angle is `p(u, v)/(2π² sin θ)` (Mitsuba's
//! `pdf_direction` Jacobian). Mitsuba warps with a bilinear `Hierarchical2D` instead; both are unbiased.

use std::f32::consts::PI;
use std::sync::Arc;

use glam::{DVec3, Vec2, Vec3};

use crate::math::warp::{square_to_uniform_sphere, uniform_sphere_pdf};
use crate::math::{Distribution2D, Transform};
use crate::radiance::{Rgb, Spectrum};

use super::{LightSampleLi, luminance};

/// Uniform radiance from every direction (Mitsuba 3's `constant` emitter). Sampled uniformly over the sphere,
/// as Mitsuba's `sample_direction` (`pdf = 1/(4π)`).
#[derive(Clone, Debug, PartialEq)]
pub struct ConstantEnvironment {
    /// Radiance arriving from every direction (a colour or a measured spectrum).
    pub radiance: Spectrum,
}

impl ConstantEnvironment {
    /// See [`super::Light::sample_li`].
    #[inline]
    pub(super) fn sample_li(&self, u: Vec2) -> LightSampleLi {
        LightSampleLi {
            wi: square_to_uniform_sphere(u),
            distance: f32::INFINITY,
            radiance: self.radiance.rgb(),
            falloff: 1.0,
            pdf: uniform_sphere_pdf(),
            delta: false,
            target: None,
            casts_shadows: true,
        }
    }
}

/// An equirectangular (latitude–longitude) environment map with Mitsuba's orientation (see the module
/// documentation). Cheap to clone: the pixels and the distribution are shared.
#[derive(Clone, Debug, PartialEq)]
pub struct EnvironmentMap {
    data: Arc<MapData>,
}

#[derive(Debug, PartialEq)]
struct MapData {
    width: usize,
    height: usize,
    /// Row-major, top row (`v = 0`, `+y`) first.
    pixels: Vec<Rgb>,
    scale: f32,
    /// World from emitter space.
    to_world: Transform,
    distribution: Distribution2D,
}

impl EnvironmentMap {
    /// A map of `width × height` linear RGB `pixels` (row-major, top row first) scaled by `scale`, emitter
    /// space mapped to world space by `to_world` (its linear part; a rotation in every sensible scene).
    pub fn new(
        width: usize,
        height: usize,
        pixels: Vec<Rgb>,
        scale: f32,
        to_world: Transform,
    ) -> Result<Self, String> {
        if width == 0 || height == 0 || width.checked_mul(height) != Some(pixels.len()) {
            return Err(format!(
                "an environment map of {width}×{height} pixels needs {} values, found {}",
                width.saturating_mul(height),
                pixels.len()
            ));
        }
        if !(scale >= 0.0) || !scale.is_finite() {
            return Err(format!(
                "the environment map scale must be a finite number ≥ 0, found {scale}"
            ));
        }
        let clean = |c: f32| if c.is_finite() && c > 0.0 { c } else { 0.0 };
        // Mitsuba's `pad_to(2, 3)`: repeat the last column, then the last row.
        let (padded_width, padded_height) = (width.max(2), height.max(3));
        let mut padded = Vec::with_capacity(padded_width * padded_height);
        for y in 0..padded_height {
            let row = y.min(height - 1);
            for x in 0..padded_width {
                padded.push(pixels[row * width + x.min(width - 1)].map(clean));
            }
        }
        let (width, height) = (padded_width, padded_height);
        let cell_rows = height - 1;
        let mut weights = Vec::with_capacity(width * cell_rows);
        for j in 0..cell_rows {
            // Mean of sin θ over the cell's θ range.
            let (theta_a, theta_b) = (
                f64::from(PI) * j as f64 / cell_rows as f64,
                f64::from(PI) * (j + 1) as f64 / cell_rows as f64,
            );
            let sin_mean = (theta_a.cos() - theta_b.cos()) / (theta_b - theta_a);
            for i in 0..width {
                let i1 = (i + 1) % width;
                let corners = [
                    padded[j * width + i],
                    padded[j * width + i1],
                    padded[(j + 1) * width + i],
                    padded[(j + 1) * width + i1],
                ];
                let mean = corners
                    .iter()
                    .map(|&c| f64::from(luminance(c)))
                    .sum::<f64>()
                    / 4.0;
                weights.push((mean * sin_mean) as f32);
            }
        }
        let distribution = Distribution2D::new(&weights, width, cell_rows)
            .ok_or("the environment map's distribution could not be built")?;
        Ok(Self {
            data: Arc::new(MapData {
                width,
                height,
                pixels: padded,
                scale,
                to_world,
                distribution,
            }),
        })
    }

    /// Width and height in pixels, after padding.
    #[must_use]
    pub fn resolution(&self) -> (usize, usize) {
        (self.data.width, self.data.height)
    }

    /// The largest radiance component any direction can return: the largest texel times the scale (the
    /// bilinear lookup never exceeds its largest texel).
    #[must_use]
    pub fn max_radiance(&self) -> f32 {
        let texel = self
            .data
            .pixels
            .iter()
            .map(|p| p.max_value())
            .fold(0.0f32, f32::max);
        texel * self.data.scale.abs()
    }

    /// The scale applied to the pixels.
    #[must_use]
    pub fn scale(&self) -> f32 {
        self.data.scale
    }

    /// The world-from-emitter transform.
    #[must_use]
    pub fn to_world(&self) -> &Transform {
        &self.data.to_world
    }

    /// Mitsuba's `(u, v)` of a unit emitter-space direction, `u ∈ (−½, ½]`.
    #[inline]
    #[must_use]
    pub fn direction_to_uv(local: Vec3) -> Vec2 {
        Vec2::new(
            local.x.atan2(-local.z) * (0.5 / PI),
            local.y.clamp(-1.0, 1.0).acos() / PI,
        )
    }

    /// Mitsuba's emitter-space unit direction of `(u, v)`.
    #[inline]
    #[must_use]
    pub fn uv_to_direction(uv: Vec2) -> Vec3 {
        let (sin_theta, cos_theta) = (PI * uv.y).sin_cos();
        let (sin_phi, cos_phi) = (2.0 * PI * uv.x).sin_cos();
        Vec3::new(sin_phi * sin_theta, cos_theta, -cos_phi * sin_theta)
    }

    /// The unit emitter-space direction of a world direction.
    #[inline]
    fn to_local(&self, direction: Vec3) -> Vec3 {
        let local = self
            .data
            .to_world
            .vector_to_object(direction.as_dvec3())
            .normalize_or(DVec3::Y);
        local.as_vec3()
    }

    /// The bilinear lookup at `uv` (Mitsuba's `eval_spectrum`), times `scale`.
    #[must_use]
    pub fn eval_uv(&self, uv: Vec2) -> Rgb {
        let data = &*self.data;
        let (width, height) = (data.width, data.height);
        let u = uv.x - uv.x.floor();
        let v = uv.y.clamp(0.0, 1.0);
        // Column i is centred on u = (i + ½)/W (periodic); row j on v = j/(H − 1) (clamped).
        let x = u * width as f32 - 0.5;
        let y = v * (height - 1) as f32;
        let x0 = x.floor();
        let fx = x - x0;
        let column0 = (x0 as i64).rem_euclid(width as i64) as usize;
        let column1 = (column0 + 1) % width;
        let row0 = (y.floor() as usize).min(height - 2);
        let fy = (y - row0 as f32).clamp(0.0, 1.0);
        let pixel = |row: usize, column: usize| data.pixels[row * width + column];
        let top = pixel(row0, column0) * (1.0 - fx) + pixel(row0, column1) * fx;
        let bottom = pixel(row0 + 1, column0) * (1.0 - fx) + pixel(row0 + 1, column1) * fx;
        (top * (1.0 - fy) + bottom * fy) * data.scale
    }

    /// Radiance arriving from the world direction `direction` (travelling away from the scene toward the map).
    #[inline]
    #[must_use]
    pub fn radiance(&self, direction: Vec3) -> Rgb {
        self.eval_uv(Self::direction_to_uv(self.to_local(direction)))
    }

    /// See [`super::Light::sample_li`].
    #[inline]
    pub(super) fn sample_li(&self, u: Vec2) -> Option<LightSampleLi> {
        let data = &*self.data;
        let (cell, pdf_cells) = data.distribution.sample(u);
        if !(pdf_cells > 0.0) {
            return None;
        }
        let mut map_u = cell.x + 0.5 / data.width as f32;
        if map_u >= 1.0 {
            map_u -= 1.0;
        }
        let uv = Vec2::new(map_u, cell.y);
        let local = Self::uv_to_direction(uv);
        let sin_theta = local.x.hypot(local.z);
        if !(sin_theta > 0.0) {
            return None;
        }
        let wi = data
            .to_world
            .vector_to_world(local.as_dvec3())
            .normalize_or(DVec3::Y)
            .as_vec3();
        let pdf = pdf_cells / (2.0 * PI * PI * sin_theta);
        pdf.is_finite().then_some(LightSampleLi {
            wi,
            distance: f32::INFINITY,
            radiance: self.eval_uv(uv),
            falloff: 1.0,
            pdf,
            delta: false,
            target: None,
            casts_shadows: true,
        })
    }

    /// Density per unit solid angle with which `Self::sample_li` returns the world direction `wi`.
    #[inline]
    #[must_use]
    pub fn pdf(&self, wi: Vec3) -> f32 {
        let data = &*self.data;
        let local = self.to_local(wi);
        let uv = Self::direction_to_uv(local);
        let mut cell_u = uv.x - 0.5 / data.width as f32;
        cell_u -= cell_u.floor();
        if cell_u >= 1.0 {
            cell_u = 0.0;
        }
        let cell_v = uv.y.clamp(0.0, 1.0 - f32::EPSILON * 0.5);
        let sin_theta = local.x.hypot(local.z);
        if !(sin_theta > 0.0) {
            return 0.0;
        }
        data.distribution.pdf(Vec2::new(cell_u, cell_v)) / (2.0 * PI * PI * sin_theta)
    }

    /// `∫ luminance(L(ω)) dω` of the sampling weights' piecewise-constant approximation.
    #[must_use]
    pub fn luminance_integral(&self) -> f32 {
        let data = &*self.data;
        let cells = (data.width * (data.height - 1)) as f64;
        (data.distribution.total() / cells * 2.0 * f64::from(PI) * f64::from(PI)) as f32
            * data.scale
    }
}
