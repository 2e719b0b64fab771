//! Choosing one light for next-event estimation.
//!
//! Scenes build a [`LightSampler::uniform`] sampler: Mitsuba 3's path integrator picks every emitter with
//! the same probability unless an emitter sets `sampling_weight` (`Scene::sample_emitter` in
//! `src/render/scene.cpp`: `m_emitter_pmf = 1/n`, or a `DiscreteDistribution` over the weights). Matching it
//! keeps prism's noise comparable with Mitsuba's at equal sample counts, and it needs no scene-dependent
//! estimate. [`LightSampler::from_weights`] reproduces `sampling_weight`; [`LightSampler::by_power`] is
//! offered for scenes whose lights differ by orders of magnitude, where choosing in proportion to emitted
//! power (pbrt-v4's `PowerLightSampler`) lowers variance.

use super::Light;
use crate::math::Distribution1D;

/// A distribution over a scene's lights.
#[derive(Clone, Debug, PartialEq)]
pub struct LightSampler {
    /// `None`: uniform over `count` lights.
    distribution: Option<Distribution1D>,
    count: usize,
    /// `count` as `f32` and `1/count`, converted once (a `usize` → `f32` conversion is a dozen
    /// instructions on x86-64, which has no unsigned 64-bit conversion).
    count_f32: f32,
    uniform_probability: f32,
}

impl LightSampler {
    /// Every one of `count` lights with probability `1/count`.
    #[must_use]
    pub fn uniform(count: usize) -> Self {
        Self::with_distribution(None, count)
    }

    /// A sampler over `count` lights, uniform without a distribution.
    fn with_distribution(distribution: Option<Distribution1D>, count: usize) -> Self {
        Self {
            distribution,
            count,
            count_f32: count as f32,
            uniform_probability: 1.0 / count as f32,
        }
    }

    /// Lights in proportion to `weights` (Mitsuba's `sampling_weight`, default 1). Weights that are all 0
    /// (or not positive) fall back to uniform.
    #[must_use]
    pub fn from_weights(weights: &[f32]) -> Self {
        match Distribution1D::new(weights) {
            Some(d) if d.total() > 0.0 => Self::with_distribution(Some(d), weights.len()),
            _ => Self::uniform(weights.len()),
        }
    }

    /// Lights in proportion to their emitted power ([`Light::power`]); environment and directional lights
    /// are measured through a disc of `scene_radius`.
    #[must_use]
    pub fn by_power(lights: &[Light], scene_radius: f32) -> Self {
        let weights: Vec<f32> = lights.iter().map(|l| l.power(scene_radius)).collect();
        Self::from_weights(&weights)
    }

    /// Number of lights.
    #[must_use]
    pub fn len(&self) -> usize {
        self.count
    }

    /// Whether there are no lights to choose.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.count == 0
    }

    /// The light `u ∈ [0, 1)` chooses, with its probability and `u` rescaled to `[0, 1)` for reuse; `None`
    /// without lights.
    #[inline]
    #[must_use]
    pub fn pick(&self, u: f32) -> Option<(usize, f32, f32)> {
        if self.count == 0 {
            return None;
        }
        Some(match &self.distribution {
            Some(d) => d.sample_discrete(u),
            None => {
                let scaled = u * self.count_f32;
                // Through u32, whose conversions to and from f32 are a few instructions on x86-64 (usize's
                // take a dozen); `scaled < count`, which a scene's light count keeps far below 2³².
                let index = (scaled as u32 as usize).min(self.count - 1);
                let reused = (scaled - index as u32 as f32).clamp(0.0, 1.0 - f32::EPSILON * 0.5);
                (index, self.uniform_probability, reused)
            }
        })
    }

    /// Probability that [`Self::pick`] chooses light `index` (0 out of range).
    #[inline]
    #[must_use]
    pub fn probability(&self, index: usize) -> f32 {
        if index >= self.count {
            return 0.0;
        }
        match &self.distribution {
            Some(d) => d.probability(index),
            None => self.uniform_probability,
        }
    }
}
