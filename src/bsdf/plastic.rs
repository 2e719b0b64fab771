//! Mitsuba's `plastic` and `roughplastic` (`src/bsdfs/plastic.cpp`, `roughplastic.cpp`): a diffuse base
//! under a dielectric coating of relative index `η = int_ior/ext_ior`, one-sided.
//!
//! - The coating reflects with Fresnel `F` (a delta lobe for `plastic`, a microfacet lobe for
//!   `roughplastic`, both times `specular_reflectance`).
//! - Light entering the coating scatters in the base and leaves again, with internal reflections at the
//!   coating summed geometrically: `diffuse_reflectance/(1 − F_int)` (or `/(1 − ρ·F_int)` per channel when
//!   `nonlinear`), times `(1 − F(θo))·(1 − F(θi))/η²` for `plastic`. `F_int` is the diffuse Fresnel
//!   reflectance from inside (Mitsuba's `fresnel_diffuse_reflectance(1/η)`).
//! - `roughplastic` replaces the Fresnel transmittances by the rough coating's directional transmittance
//!   `t(cos θ)`, tabulated at 64 cosines when the BSDF is made, and `F_int` by the rough coating's internal
//!   diffuse reflectance, both integrated by Gauss–Legendre quadrature of the visible-normal sampler as in
//!   Mitsuba (`eval_transmittance`, `eval_reflectance` in `microfacet.h`).
//! - Lobes are sampled in proportion to `F·s/(F·s + (1 − F)·(1 − s))` (`t` for the rough model), where
//!   `s = mean(specular)/(mean(diffuse) + mean(specular))` steers samples toward the brighter layer.
//!
//! ```xml
//! <bsdf type="roughplastic">
//!     <string name="distribution" value="ggx"/> <float name="alpha" value="0.1"/>
//!     <rgb name="diffuse_reflectance" value="0.1, 0.1, 0.4"/>
//! </bsdf>
//! ```

use std::f32::consts::FRAC_1_PI;

use glam::{Vec2, Vec3};
use rayon::prelude::*;

use super::ior::{AIR, POLYPROPYLENE};
use super::microfacet::{MicrofacetDistribution, MicrofacetParameters};
use super::texture::Texture2d;
use super::warp::{square_to_cosine_hemisphere, square_to_cosine_hemisphere_pdf};
use super::{
    BsdfError, BsdfSample, check_roughness, reflect_about, reflect_local, refract_about,
    relative_ior,
};
use crate::materials::fresnel::{fresnel_dielectric, fresnel_diffuse_reflectance};
use crate::radiance::{Radiance, Rgb};

/// Parameters of `plastic`, with Mitsuba's names and defaults (polypropylene in air, diffuse 0.5).
#[derive(Clone, Debug, PartialEq)]
pub struct PlasticParameters {
    /// Index of refraction of the coating (default 1.49, `polypropylene`).
    pub int_ior: f32,
    /// Index of refraction outside (default 1.000277, `air`).
    pub ext_ior: f32,
    /// Albedo of the base (default 0.5).
    pub diffuse_reflectance: Texture2d,
    /// Factor on the coating's reflection (default 1).
    pub specular_reflectance: Texture2d,
    /// Internal scattering darkens and saturates the base's colour (`nonlinear`, default false).
    pub nonlinear: bool,
}

impl Default for PlasticParameters {
    fn default() -> Self {
        Self {
            int_ior: POLYPROPYLENE,
            ext_ior: AIR,
            diffuse_reflectance: Texture2d::grey(0.5),
            specular_reflectance: Texture2d::default(),
            nonlinear: false,
        }
    }
}

impl PlasticParameters {
    /// `mean(specular)/(mean(diffuse) + mean(specular))`; ½ when both are black.
    fn specular_sampling_weight(&self) -> f32 {
        let d_mean = self.diffuse_reflectance.mean();
        let s_mean = self.specular_reflectance.mean();
        let total = d_mean + s_mean;
        if total > 0.0 { s_mean / total } else { 0.5 }
    }

    /// The base's albedo after internal reflections with diffuse internal reflectance `internal`, in the
    /// radiance variant: the RGB colour's, upsampled (as before measured reflectances existed), or a measured
    /// reflectance's per wavelength (its stand-in's, the same numbers, in RGB mode).
    fn scattered_base<R: Radiance>(
        &self,
        uv: Vec2,
        internal: f32,
        wavelengths: &R::Wavelengths,
    ) -> R {
        match self.diffuse_reflectance.measured() {
            None => R::from_rgb(self.scattered_base_rgb(uv, internal), wavelengths),
            Some(measured) => R::from_measured(measured, wavelengths)
                .map_components(|d| self.scatter(d, internal)),
        }
    }

    /// The scattered base of the RGB colour (a measured reflectance's stand-in).
    fn scattered_base_rgb(&self, uv: Vec2, internal: f32) -> Rgb {
        self.diffuse_reflectance
            .eval(uv)
            .map(|d| self.scatter(d, internal))
    }

    /// One component of the base's albedo `d` after internal reflections: `d/(1 − d·internal)` when
    /// `nonlinear`, else `d/(1 − internal)`.
    #[inline]
    fn scatter(&self, d: f32, internal: f32) -> f32 {
        if self.nonlinear {
            d / (1.0 - d * internal)
        } else {
            d * (1.0 / (1.0 - internal))
        }
    }
}

/// `plastic`: a delta coating reflection over a diffuse base.
#[derive(Clone, Debug, PartialEq)]
pub struct Plastic {
    parameters: PlasticParameters,
    eta: f32,
    inv_eta_2: f32,
    fdr_int: f32,
    specular_sampling_weight: f32,
}

/// Probability of sampling a plastic's coating rather than its base: the coating's reflected share and the
/// base's transmitted share at the outgoing angle, weighted by the sampling weight (Mitsuba's
/// `m_specular_sampling_weight`), normalised.
fn coating_specular_probability(specular_share: f32, diffuse_share: f32, weight: f32) -> f32 {
    let specular = specular_share * weight;
    let diffuse = diffuse_share * (1.0 - weight);
    specular / (specular + diffuse)
}

impl Plastic {
    /// A smooth plastic.
    ///
    /// # Errors
    /// [`BsdfError::InvalidIor`] unless both indices are finite and positive.
    pub fn new(parameters: PlasticParameters) -> Result<Self, BsdfError> {
        let eta = relative_ior(parameters.int_ior, parameters.ext_ior)?;
        Ok(Self {
            eta,
            inv_eta_2: 1.0 / (eta * eta),
            fdr_int: fresnel_diffuse_reflectance(1.0 / eta),
            specular_sampling_weight: parameters.specular_sampling_weight(),
            parameters,
        })
    }

    /// The parameters.
    #[must_use]
    pub fn parameters(&self) -> &PlasticParameters {
        &self.parameters
    }

    /// Probability of sampling the coating's reflection at `f_o = F(θo)`.
    fn specular_probability(&self, f_o: f32) -> f32 {
        coating_specular_probability(f_o, 1.0 - f_o, self.specular_sampling_weight)
    }

    pub(super) fn eval<R: Radiance>(
        &self,
        wo: Vec3,
        wi: Vec3,
        uv: Vec2,
        wavelengths: &R::Wavelengths,
    ) -> R {
        if !(wo.z > 0.0 && wi.z > 0.0) {
            return R::default();
        }
        let f_o = fresnel_dielectric(wo.z, self.eta).reflectance;
        let f_i = fresnel_dielectric(wi.z, self.eta).reflectance;
        let base: R = self
            .parameters
            .scattered_base(uv, self.fdr_int, wavelengths);
        let scale =
            square_to_cosine_hemisphere_pdf(wi) * self.inv_eta_2 * (1.0 - f_o) * (1.0 - f_i);
        base * scale
    }

    pub(super) fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        if !(wo.z > 0.0 && wi.z > 0.0) {
            return 0.0;
        }
        let f_o = fresnel_dielectric(wo.z, self.eta).reflectance;
        square_to_cosine_hemisphere_pdf(wi) * (1.0 - self.specular_probability(f_o))
    }

    pub(super) fn sample<R: Radiance>(
        &self,
        wo: Vec3,
        uv: Vec2,
        u_lobe: f32,
        u: Vec2,
        wavelengths: &R::Wavelengths,
    ) -> Option<BsdfSample<R>> {
        if !(wo.z > 0.0) {
            return None;
        }
        let f_o = fresnel_dielectric(wo.z, self.eta).reflectance;
        let prob_specular = self.specular_probability(f_o);
        let prob_diffuse = 1.0 - prob_specular;
        if u_lobe < prob_specular {
            let value = self.parameters.specular_reflectance.eval_scaled::<R>(
                uv,
                f_o / prob_specular,
                wavelengths,
            );
            Some(BsdfSample {
                wi: reflect_local(wo),
                weight: value,
                pdf: prob_specular,
                delta: true,
                eta: 1.0,
            })
        } else {
            let wi = square_to_cosine_hemisphere(u);
            let pdf = prob_diffuse * square_to_cosine_hemisphere_pdf(wi);
            if !(pdf > 0.0) {
                return None;
            }
            let f_i = fresnel_dielectric(wi.z, self.eta).reflectance;
            let base: R = self
                .parameters
                .scattered_base(uv, self.fdr_int, wavelengths);
            let scale = self.inv_eta_2 * (1.0 - f_o) * (1.0 - f_i) / prob_diffuse;
            Some(BsdfSample {
                wi,
                weight: base * scale,
                pdf,
                delta: false,
                eta: 1.0,
            })
        }
    }
}

/// Parameters of `roughplastic`, with Mitsuba's names and defaults (polypropylene in air, diffuse 0.5,
/// Beckmann, α = 0.1, visible normals). Roughness must be isotropic.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct RoughPlasticParameters {
    /// Indices, reflectances and `nonlinear`.
    pub plastic: PlasticParameters,
    /// `distribution`, `alpha`, `sample_visible`.
    pub microfacet: MicrofacetParameters,
}

/// Cosines at which the coating's transmittance is tabulated (`MI_ROUGH_TRANSMITTANCE_RES`).
const TRANSMITTANCE_RESOLUTION: usize = 64;

/// `roughplastic`: a microfacet coating over a diffuse base.
#[derive(Clone, Debug, PartialEq)]
pub struct RoughPlastic {
    parameters: RoughPlasticParameters,
    distribution: MicrofacetDistribution,
    eta: f32,
    inv_eta_2: f32,
    specular_sampling_weight: f32,
    external_transmittance: [f32; TRANSMITTANCE_RESOLUTION],
    internal_reflectance: f32,
}

impl RoughPlastic {
    /// A rough plastic; precomputes the coating's transmittance table (a few milliseconds).
    ///
    /// # Errors
    /// [`BsdfError::InvalidIor`], [`BsdfError::IndexMatched`], [`BsdfError::InvalidRoughness`],
    /// [`BsdfError::AnisotropicRoughPlastic`].
    pub fn new(parameters: RoughPlasticParameters) -> Result<Self, BsdfError> {
        let p = &parameters.plastic;
        let eta = relative_ior(p.int_ior, p.ext_ior)?;
        if p.int_ior == p.ext_ior {
            return Err(BsdfError::IndexMatched(p.int_ior));
        }
        let m = &parameters.microfacet;
        check_roughness(m)?;
        if m.alpha_u != m.alpha_v {
            return Err(BsdfError::AnisotropicRoughPlastic {
                alpha_u: m.alpha_u,
                alpha_v: m.alpha_v,
            });
        }
        let distribution = m.distribution();
        // The tables always integrate with visible normals, whatever `sample_visible` says.
        let quadrature = MicrofacetDistribution::new(m.distribution, m.alpha_u, m.alpha_u, true);
        let cosines: Vec<f32> = (0..TRANSMITTANCE_RESOLUTION)
            .map(|i| (i as f32 / (TRANSMITTANCE_RESOLUTION - 1) as f32).max(1e-6))
            .collect();
        let transmittance_and_reflectance: Vec<(f32, f32)> = cosines
            .par_iter()
            .map(|&mu| {
                let wi = Vec3::new((1.0 - mu * mu).sqrt(), 0.0, mu);
                (
                    coating_transmittance(&quadrature, wi, eta),
                    coating_reflectance(&quadrature, wi, 1.0 / eta) * mu,
                )
            })
            .collect();
        let mut external_transmittance = [0.0; TRANSMITTANCE_RESOLUTION];
        for (t, (transmittance, _)) in external_transmittance
            .iter_mut()
            .zip(&transmittance_and_reflectance)
        {
            *t = *transmittance;
        }
        let internal_reflectance = 2.0
            * transmittance_and_reflectance
                .iter()
                .map(|(_, r)| f64::from(*r))
                .sum::<f64>() as f32
            / TRANSMITTANCE_RESOLUTION as f32;
        Ok(Self {
            distribution,
            eta,
            inv_eta_2: 1.0 / (eta * eta),
            specular_sampling_weight: parameters.plastic.specular_sampling_weight(),
            external_transmittance,
            internal_reflectance,
            parameters,
        })
    }

    /// The parameters.
    #[must_use]
    pub fn parameters(&self) -> &RoughPlasticParameters {
        &self.parameters
    }

    /// The coating's diffuse internal reflectance (Mitsuba's `m_internal_reflectance`).
    #[must_use]
    pub fn internal_reflectance(&self) -> f32 {
        self.internal_reflectance
    }

    /// The coating's directional transmittance at `cos_theta ∈ [0, 1]`, interpolated in the table.
    #[must_use]
    pub fn external_transmittance(&self, cos_theta: f32) -> f32 {
        let x = cos_theta * (TRANSMITTANCE_RESOLUTION - 1) as f32;
        let index = (x as usize).min(TRANSMITTANCE_RESOLUTION - 2);
        let (v0, v1) = (
            self.external_transmittance[index],
            self.external_transmittance[index + 1],
        );
        let t = x - index as f32;
        v0 * (1.0 - t) + v1 * t
    }

    fn specular_probability(&self, t_o: f32) -> f32 {
        coating_specular_probability(1.0 - t_o, t_o, self.specular_sampling_weight)
    }

    pub(super) fn eval<R: Radiance>(
        &self,
        wo: Vec3,
        wi: Vec3,
        uv: Vec2,
        wavelengths: &R::Wavelengths,
    ) -> R {
        if !(wo.z > 0.0 && wi.z > 0.0) {
            return R::default();
        }
        let p = &self.parameters.plastic;
        let h = (wo + wi).normalize();
        let d = self.distribution.eval(h);
        let f = fresnel_dielectric(wo.dot(h), self.eta).reflectance;
        let g = self.distribution.g(wo, wi, h);
        let specular_scale = f * d * g / (4.0 * wo.z);
        let t_o = self.external_transmittance(wo.z);
        let t_i = self.external_transmittance(wi.z);
        let base_scale = FRAC_1_PI * self.inv_eta_2 * wi.z * t_o * t_i;
        if p.diffuse_reflectance.measured().is_none() && p.specular_reflectance.measured().is_none()
        {
            // RGB parameters: the RGB sum upsampled, as before measured reflectances existed.
            let specular = p.specular_reflectance.eval(uv) * specular_scale;
            let base = p.scattered_base_rgb(uv, self.internal_reflectance) * base_scale;
            return R::from_rgb(specular + base, wavelengths);
        }
        let specular: R = p
            .specular_reflectance
            .eval_scaled(uv, specular_scale, wavelengths);
        let base: R = p.scattered_base(uv, self.internal_reflectance, wavelengths);
        specular + base * base_scale
    }

    pub(super) fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        if !(wo.z > 0.0 && wi.z > 0.0) {
            return 0.0;
        }
        let prob_specular = self.specular_probability(self.external_transmittance(wo.z));
        let prob_diffuse = 1.0 - prob_specular;
        let h = (wo + wi).normalize();
        let specular = if self.distribution.sample_visible() {
            self.distribution.eval(h) * self.distribution.smith_g1(wo, h) / (4.0 * wo.z)
        } else {
            self.distribution.pdf(wo, h) / (4.0 * wi.dot(h))
        };
        specular * prob_specular + prob_diffuse * square_to_cosine_hemisphere_pdf(wi)
    }

    pub(super) fn sample<R: Radiance>(
        &self,
        wo: Vec3,
        uv: Vec2,
        u_lobe: f32,
        u: Vec2,
        wavelengths: &R::Wavelengths,
    ) -> Option<BsdfSample<R>> {
        if !(wo.z > 0.0) {
            return None;
        }
        let prob_specular = self.specular_probability(self.external_transmittance(wo.z));
        let wi = if u_lobe < prob_specular {
            let (m, _) = self.distribution.sample(wo, u);
            reflect_about(wo, m)
        } else {
            square_to_cosine_hemisphere(u)
        };
        let pdf = self.pdf(wo, wi);
        if !(pdf > 0.0) || !pdf.is_finite() {
            return None;
        }
        let value: R = self.eval(wo, wi, uv, wavelengths);
        Some(BsdfSample {
            wi,
            weight: value * (1.0 / pdf),
            pdf,
            delta: false,
            eta: 1.0,
        })
    }
}

/// Gauss–Legendre nodes and weights on `[−1, 1]` (Newton iteration on `P_n` from Chebyshev guesses, as
/// Mitsuba's `quad::gauss_legendre`).
fn gauss_legendre(n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut nodes = vec![0.0; n];
    let mut weights = vec![0.0; n];
    for i in 0..n.div_ceil(2) {
        let mut x = -(std::f64::consts::PI * (2 * i + 1) as f64 / (2 * n) as f64).cos();
        let mut derivative = 0.0;
        for _ in 0..100 {
            let (value, d) = legendre_with_derivative(n, x);
            derivative = d;
            let step = value / d;
            x -= step;
            if step.abs() <= 4.0 * x.abs() * f64::EPSILON {
                break;
            }
        }
        let (_, d) = legendre_with_derivative(n, x);
        if d != 0.0 {
            derivative = d;
        }
        let weight = 2.0 / ((1.0 - x * x) * derivative * derivative);
        nodes[i] = x;
        nodes[n - 1 - i] = -x;
        weights[i] = weight;
        weights[n - 1 - i] = weight;
    }
    if n % 2 == 1 {
        nodes[n / 2] = 0.0;
    }
    (nodes, weights)
}

/// `(P_n(x), P_n′(x))` by the three-term recurrence.
fn legendre_with_derivative(n: usize, x: f64) -> (f64, f64) {
    let (mut p0, mut p1) = (1.0, x);
    if n == 0 {
        return (1.0, 0.0);
    }
    for k in 2..=n {
        let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
        p0 = p1;
        p1 = p2;
    }
    // P_n′ = n (x P_n − P_{n−1}) / (x² − 1)
    let derivative = n as f64 * (x * p1 - p0) / (x * x - 1.0);
    (p1, derivative)
}

/// `∫∫` over the unit square of a function of the visible-normal sample, by a tensor Gauss–Legendre rule
/// with 32 points per axis when `eta > 1` and 128 otherwise (Mitsuba's resolution choice).
fn integrate_visible_normals(
    distribution: &MicrofacetDistribution,
    wi: Vec3,
    eta: f32,
    f: impl Fn(Vec3) -> f32,
) -> f32 {
    let resolution = if eta > 1.0 { 32 } else { 128 };
    let (nodes, weights) = gauss_legendre(resolution);
    let mut sum = 0.0f64;
    for (ny, wy) in nodes.iter().zip(&weights) {
        for (nx, wx) in nodes.iter().zip(&weights) {
            let u = Vec2::new((nx * 0.5 + 0.5) as f32, (ny * 0.5 + 0.5) as f32);
            let (m, _) = distribution.sample(wi, u);
            sum += f64::from(f(m)) * wx * wy * 0.25;
        }
    }
    sum as f32
}

/// The rough coating's directional reflectance at `wi` (Mitsuba's `eval_reflectance`): `E[F·G1(wo, m)]`
/// over visible normals.
fn coating_reflectance(distribution: &MicrofacetDistribution, wi: Vec3, eta: f32) -> f32 {
    integrate_visible_normals(distribution, wi, eta, |m| {
        let wo = reflect_about(wi, m);
        if wo.z <= 0.0 || wi.z <= 0.0 {
            return 0.0;
        }
        distribution.smith_g1(wo, m) * fresnel_dielectric(wi.dot(m), eta).reflectance
    })
}

/// The rough coating's directional transmittance at `wi` (Mitsuba's `eval_transmittance`):
/// `E[(1 − F)·G1(wt, m)]` over visible normals.
fn coating_transmittance(distribution: &MicrofacetDistribution, wi: Vec3, eta: f32) -> f32 {
    integrate_visible_normals(distribution, wi, eta, |m| {
        let fresnel = fresnel_dielectric(wi.dot(m), eta);
        let wt = refract_about(wi, m, fresnel.cos_theta_t, fresnel.eta_ti);
        if wt.z * wi.z >= 0.0 {
            return 0.0;
        }
        distribution.smith_g1(wt, m) * (1.0 - fresnel.reflectance)
    })
}

#[cfg(test)]
mod tests {
    use super::super::chi_square::{BsdfCase, check_bsdf, check_reciprocity};
    use super::super::microfacet::MicrofacetType;
    use super::super::{Bsdf, BsdfContext};
    use super::*;

    #[test]
    fn gauss_legendre_integrates_polynomials_exactly() {
        for n in [1, 2, 5, 32, 128] {
            let (nodes, weights) = gauss_legendre(n);
            assert!((weights.iter().sum::<f64>() - 2.0).abs() < 1e-12, "n = {n}");
            // Degree 2n − 1 is exact: ∫x^(2k) = 2/(2k+1).
            for k in 0..n {
                let integral: f64 = nodes
                    .iter()
                    .zip(&weights)
                    .map(|(x, w)| w * x.powi(2 * k as i32))
                    .sum();
                assert!(
                    (integral - 2.0 / (2 * k + 1) as f64).abs() < 1e-10,
                    "n = {n}, k = {k}"
                );
            }
            assert!(nodes.windows(2).all(|w| w[0] < w[1]));
        }
    }

    fn plastic(nonlinear: bool) -> Bsdf {
        Bsdf::Plastic(
            Plastic::new(PlasticParameters {
                diffuse_reflectance: Texture2d::Constant(Rgb::new(0.1, 0.5, 0.9)),
                nonlinear,
                ..Default::default()
            })
            .expect("valid"),
        )
    }

    #[test]
    fn smooth_plastic_values_follow_mitsuba() {
        let bsdf = plastic(false);
        let ctx = BsdfContext::default();
        let eta = 1.49 / 1.000_277f32;
        let (wo, wi) = (Vec3::new(0.6, 0.0, 0.8), Vec3::new(0.0, 0.28, 0.96));
        let value: Rgb = bsdf.eval(&ctx, wo, wi, Vec2::ZERO, &());
        let f_o = fresnel_dielectric(0.8, eta).reflectance;
        let f_i = fresnel_dielectric(0.96, eta).reflectance;
        let fdr = fresnel_diffuse_reflectance(1.0 / eta);
        let expected =
            0.5 / (1.0 - fdr) * 0.96 * FRAC_1_PI / (eta * eta) * (1.0 - f_o) * (1.0 - f_i);
        assert!(
            (value.g - expected).abs() < 1e-6 * expected.max(1.0),
            "{value:?} vs {expected}"
        );
        // Nonlinear: ρ/(1 − ρ·Fdr) per channel.
        let nonlinear: Rgb = plastic(true).eval(&ctx, wo, wi, Vec2::ZERO, &());
        let ratio = (0.9 / (1.0 - 0.9 * fdr)) / (0.9 / (1.0 - fdr));
        assert!((nonlinear.b / value.b - ratio).abs() < 1e-5);
        // The delta lobe: probability F·s/(F·s + (1 − F)(1 − s)) with s = 1/(0.5 + 1), weight F/probability.
        let s = 1.0 / (0.5 + 1.0);
        let probability = f_o * s / (f_o * s + (1.0 - f_o) * (1.0 - s));
        let sample = bsdf
            .sample::<Rgb>(&ctx, wo, Vec2::ZERO, 0.0, Vec2::splat(0.3), &())
            .expect("specular");
        assert!(sample.delta && (sample.pdf - probability).abs() < 1e-6);
        assert!((sample.weight.r - f_o / probability).abs() < 1e-5);
        assert_eq!(sample.wi, Vec3::new(-0.6, 0.0, 0.8));
        assert!(bsdf.has_delta_lobe() && !bsdf.is_purely_delta());
        assert_eq!(bsdf.albedo(Vec2::ZERO), Rgb::new(0.1, 0.5, 0.9));
    }

    #[test]
    fn smooth_plastic_statistics() {
        let bsdf = plastic(false);
        for wo in [Vec3::Z, Vec3::new(0.7, 0.2, 0.3)] {
            check_bsdf(&BsdfCase::new("plastic", &bsdf, wo));
        }
        check_reciprocity("plastic", &bsdf);
        check_reciprocity("plastic nonlinear", &plastic(true));
    }

    fn rough_plastic(kind: MicrofacetType, alpha: f32, visible: bool) -> Bsdf {
        Bsdf::RoughPlastic(Box::new(
            RoughPlastic::new(RoughPlasticParameters {
                plastic: PlasticParameters {
                    diffuse_reflectance: Texture2d::grey(0.1),
                    specular_reflectance: Texture2d::grey(0.7),
                    ..Default::default()
                },
                microfacet: MicrofacetParameters {
                    distribution: kind,
                    alpha_u: alpha,
                    alpha_v: alpha,
                    sample_visible: visible,
                },
            })
            .expect("valid"),
        ))
    }

    /// Mitsuba's test_rough_plastic.py parameters (specular 0.7, diffuse 0.1) at α = 0.1 and 0.5.
    fn rough_plastic_statistics(kind: MicrofacetType, cases: &[(f32, bool, usize)]) {
        for &(alpha, visible, ires) in cases {
            let bsdf = rough_plastic(kind, alpha, visible);
            let name = format!("roughplastic {kind:?} α={alpha} visible={visible}");
            check_bsdf(&BsdfCase::new(&name, &bsdf, Vec3::new(0.5, 0.1, 0.8)).ires(ires));
            check_reciprocity(&name, &bsdf);
        }
    }

    #[test]
    fn rough_plastic_statistics_beckmann() {
        rough_plastic_statistics(
            MicrofacetType::Beckmann,
            &[(0.1, true, 16), (0.5, false, 4)],
        );
    }

    #[test]
    fn rough_plastic_statistics_ggx() {
        rough_plastic_statistics(MicrofacetType::Ggx, &[(0.1, true, 16), (0.5, true, 4)]);
    }

    #[test]
    fn rough_plastic_tables_are_physical_and_approach_the_smooth_model() {
        for kind in [MicrofacetType::Beckmann, MicrofacetType::Ggx] {
            let Bsdf::RoughPlastic(rough) = rough_plastic(kind, 0.01, true) else {
                unreachable!()
            };
            let eta = 1.49 / 1.000_277f32;
            // At low roughness the coating's transmittance is 1 − F and its internal reflectance is the
            // hemispherical average of F from inside (Fdr).
            for cos in [0.2f32, 0.5, 0.9, 1.0] {
                let t = rough.external_transmittance(cos);
                let smooth = 1.0 - fresnel_dielectric(cos, eta).reflectance;
                assert!(
                    (t - smooth).abs() < 0.01,
                    "{kind:?} cos {cos}: {t} vs {smooth}"
                );
            }
            let fdr = fresnel_diffuse_reflectance(1.0 / eta);
            let internal = rough.internal_reflectance();
            assert!(
                (internal - fdr).abs() < 0.02,
                "{kind:?}: {internal} vs {fdr}"
            );
        }
        let Bsdf::RoughPlastic(very_rough) = rough_plastic(MicrofacetType::Ggx, 0.8, true) else {
            unreachable!()
        };
        for i in 0..=10 {
            let t = very_rough.external_transmittance(i as f32 / 10.0);
            assert!((0.0..=1.0).contains(&t), "{t}");
        }
        let anisotropic = RoughPlasticParameters {
            microfacet: MicrofacetParameters::anisotropic(MicrofacetType::Ggx, 0.1, 0.2),
            ..Default::default()
        };
        assert!(matches!(
            RoughPlastic::new(anisotropic),
            Err(BsdfError::AnisotropicRoughPlastic { .. })
        ));
    }
}
