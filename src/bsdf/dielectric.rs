//! Mitsuba's `dielectric` and `roughdielectric` (`src/bsdfs/dielectric.cpp`, `roughdielectric.cpp`): an
//! interface between two dielectrics with relative index `η = int_ior/ext_ior` (normal toward the exterior),
//! two-sided by nature, with exact Fresnel splitting and total internal reflection.
//!
//! - Lobes are chosen with probability `F` (reflection) and `1 − F` (refraction), so with white
//!   `specular_reflectance`/`specular_transmittance` every smooth sample has weight 1 in importance mode.
//! - In radiance mode refraction is scaled by `η_ti² = (η_i/η_t)²` (Mitsuba's "solid angle compression").
//! - The rough model is Walter et al. 2007 with Mitsuba's half-vector conventions; visible normals are
//!   sampled for the side `wo` is on.
//!
//! ```xml
//! <bsdf type="roughdielectric">
//!     <string name="distribution" value="beckmann"/> <float name="alpha" value="0.1"/>
//!     <string name="int_ior" value="bk7"/> <string name="ext_ior" value="air"/>
//! </bsdf>
//! ```
//!
//! One deliberate difference: with `sample_visible = false` Mitsuba samples normals from a distribution
//! whose roughness is scaled by `1.2 − 0.2·√|cos θo|` (Walter's trick) and its `pdf` accounts for it, but
//! its sample weight omits the ratio `D(m)/D_scaled(m)`, so that weight is not `eval/pdf`. Here the weight
//! includes the ratio: `eval`, `pdf` and the sampled directions are Mitsuba's, and the weight is consistent
//! with them.

use glam::{Vec2, Vec3};

use super::ior::{AIR, BK7};
use super::microfacet::{MicrofacetDistribution, MicrofacetParameters, mulsign};
use super::texture::Texture2d;
use super::{
    BsdfContext, BsdfError, BsdfSample, TransportMode, check_roughness, reflect_about,
    reflect_local, refract_about, relative_ior,
};
use crate::materials::fresnel::fresnel_dielectric;
use crate::radiance::Radiance;

/// Parameters of `dielectric`, with Mitsuba's names and defaults (BK7 glass in air).
#[derive(Clone, Debug, PartialEq)]
pub struct DielectricParameters {
    /// Index of refraction inside (default 1.5046, `bk7`).
    pub int_ior: f32,
    /// Index of refraction outside (default 1.000277, `air`).
    pub ext_ior: f32,
    /// Factor on reflection (default 1).
    pub specular_reflectance: Texture2d,
    /// Factor on transmission (default 1).
    pub specular_transmittance: Texture2d,
}

impl Default for DielectricParameters {
    fn default() -> Self {
        Self {
            int_ior: BK7,
            ext_ior: AIR,
            specular_reflectance: Texture2d::default(),
            specular_transmittance: Texture2d::default(),
        }
    }
}

/// A smooth dielectric interface: delta reflection and delta refraction.
#[derive(Clone, Debug, PartialEq)]
pub struct Dielectric {
    parameters: DielectricParameters,
    eta: f32,
}

impl Dielectric {
    /// A smooth dielectric.
    ///
    /// # Errors
    /// [`BsdfError::InvalidIor`] unless both indices are finite and positive.
    pub fn new(parameters: DielectricParameters) -> Result<Self, BsdfError> {
        let eta = relative_ior(parameters.int_ior, parameters.ext_ior)?;
        Ok(Self { parameters, eta })
    }

    /// The parameters.
    #[must_use]
    pub fn parameters(&self) -> &DielectricParameters {
        &self.parameters
    }

    /// The relative index `int_ior/ext_ior`.
    #[must_use]
    pub fn eta(&self) -> f32 {
        self.eta
    }

    pub(super) fn sample<R: Radiance>(
        &self,
        ctx: &BsdfContext,
        wo: Vec3,
        uv: Vec2,
        u_lobe: f32,
        wavelengths: &R::Wavelengths,
    ) -> Option<BsdfSample<R>> {
        let fresnel = fresnel_dielectric(wo.z, self.eta);
        let r = fresnel.reflectance;
        let t = 1.0 - r;
        if u_lobe <= r {
            if !(r > 0.0) {
                return None;
            }
            Some(BsdfSample {
                wi: reflect_local(wo),
                weight: self
                    .parameters
                    .specular_reflectance
                    .eval_radiance::<R>(uv, wavelengths),
                pdf: r,
                delta: true,
                eta: 1.0,
            })
        } else {
            if !(t > 0.0) {
                return None;
            }
            let transmittance = &self.parameters.specular_transmittance;
            let value: R = if ctx.mode == TransportMode::Radiance {
                transmittance.eval_scaled(uv, fresnel.eta_ti * fresnel.eta_ti, wavelengths)
            } else {
                transmittance.eval_radiance(uv, wavelengths)
            };
            let wi = Vec3::new(
                -fresnel.eta_ti * wo.x,
                -fresnel.eta_ti * wo.y,
                fresnel.cos_theta_t,
            );
            Some(BsdfSample {
                wi,
                weight: value,
                pdf: t,
                delta: true,
                eta: fresnel.eta_it,
            })
        }
    }
}

/// Parameters of `roughdielectric`, with Mitsuba's names and defaults (BK7 in air, Beckmann, α = 0.1,
/// visible normals).
#[derive(Clone, Debug, PartialEq, Default)]
pub struct RoughDielectricParameters {
    /// Indices and the reflection/transmission factors.
    pub dielectric: DielectricParameters,
    /// `distribution`, `alpha`/`alpha_u`/`alpha_v`, `sample_visible`.
    pub microfacet: MicrofacetParameters,
}

/// A rough dielectric interface: glossy reflection and glossy refraction.
#[derive(Clone, Debug, PartialEq)]
pub struct RoughDielectric {
    parameters: RoughDielectricParameters,
    eta: f32,
    inv_eta: f32,
}

impl RoughDielectric {
    /// A rough dielectric.
    ///
    /// # Errors
    /// [`BsdfError::InvalidIor`], [`BsdfError::IndexMatched`] when `int_ior = ext_ior`,
    /// [`BsdfError::InvalidRoughness`].
    pub fn new(parameters: RoughDielectricParameters) -> Result<Self, BsdfError> {
        let d = &parameters.dielectric;
        let eta = relative_ior(d.int_ior, d.ext_ior)?;
        if d.int_ior == d.ext_ior {
            return Err(BsdfError::IndexMatched(d.int_ior));
        }
        check_roughness(&parameters.microfacet)?;
        Ok(Self {
            eta,
            inv_eta: d.ext_ior / d.int_ior,
            parameters,
        })
    }

    /// The parameters.
    #[must_use]
    pub fn parameters(&self) -> &RoughDielectricParameters {
        &self.parameters
    }

    /// The distribution normals are sampled from for `wo`: scaled by Walter's factor when visible normals
    /// are not used.
    fn sampling_distribution(
        &self,
        distribution: MicrofacetDistribution,
        cos_theta_o: f32,
    ) -> MicrofacetDistribution {
        if distribution.sample_visible() {
            distribution
        } else {
            distribution.scaled(1.2 - 0.2 * cos_theta_o.abs().sqrt())
        }
    }

    pub(super) fn eval<R: Radiance>(
        &self,
        ctx: &BsdfContext,
        wo: Vec3,
        wi: Vec3,
        uv: Vec2,
        wavelengths: &R::Wavelengths,
    ) -> R {
        let (cos_theta_o, cos_theta_i) = (wo.z, wi.z);
        if cos_theta_o == 0.0 {
            return R::default();
        }
        let reflect = cos_theta_o * cos_theta_i > 0.0;
        let (eta, inv_eta) = if cos_theta_o > 0.0 {
            (self.eta, self.inv_eta)
        } else {
            (self.inv_eta, self.eta)
        };
        // Generalised half-vector, on the side of the macro-normal.
        let m = (wo + wi * if reflect { 1.0 } else { eta }).normalize();
        let m = m * mulsign(1.0, m.z);
        let distribution = self.parameters.microfacet.distribution();
        let d = distribution.eval(m);
        let f = fresnel_dielectric(wo.dot(m), self.eta).reflectance;
        let g = distribution.g(wo, wi, m);
        let p = &self.parameters.dielectric;
        if reflect {
            let value = f * d * g / (4.0 * cos_theta_o.abs());
            p.specular_reflectance.eval_radiance::<R>(uv, wavelengths) * value
        } else {
            // Radiance is compressed into the smaller solid angle when entering the denser side.
            let scale = if ctx.mode == TransportMode::Radiance {
                inv_eta * inv_eta
            } else {
                1.0
            };
            let (dot_o, dot_i) = (wo.dot(m), wi.dot(m));
            let denominator = dot_o + eta * dot_i;
            let value = (scale * (1.0 - f) * d * g * eta * eta * dot_o * dot_i
                / (cos_theta_o * denominator * denominator))
                .abs();
            if !value.is_finite() {
                return R::default();
            }
            p.specular_transmittance.eval_radiance::<R>(uv, wavelengths) * value
        }
    }

    pub(super) fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        let (cos_theta_o, cos_theta_i) = (wo.z, wi.z);
        if cos_theta_o == 0.0 {
            return 0.0;
        }
        let reflect = cos_theta_o * cos_theta_i > 0.0;
        let eta = if cos_theta_o > 0.0 {
            self.eta
        } else {
            self.inv_eta
        };
        let m = (wo + wi * if reflect { 1.0 } else { eta }).normalize();
        let m = m * mulsign(1.0, m.z);
        let (dot_o, dot_i) = (wo.dot(m), wi.dot(m));
        // The side checks smith_g1 applies inside eval and sample.
        if !(dot_o * cos_theta_o > 0.0 && dot_i * cos_theta_i > 0.0) {
            return 0.0;
        }
        let jacobian = if reflect {
            1.0 / (4.0 * dot_i)
        } else {
            let denominator = dot_o + eta * dot_i;
            eta * eta * dot_i / (denominator * denominator)
        };
        let distribution =
            self.sampling_distribution(self.parameters.microfacet.distribution(), cos_theta_o);
        let mut probability = distribution.pdf(wo * mulsign(1.0, cos_theta_o), m);
        let f = fresnel_dielectric(dot_o, self.eta).reflectance;
        probability *= if reflect { f } else { 1.0 - f };
        let pdf = probability * jacobian.abs();
        if pdf.is_finite() { pdf } else { 0.0 }
    }

    pub(super) fn sample<R: Radiance>(
        &self,
        ctx: &BsdfContext,
        wo: Vec3,
        uv: Vec2,
        u_lobe: f32,
        u: Vec2,
        wavelengths: &R::Wavelengths,
    ) -> Option<BsdfSample<R>> {
        let cos_theta_o = wo.z;
        if cos_theta_o == 0.0 {
            return None;
        }
        let distribution = self.parameters.microfacet.distribution();
        let sampling = self.sampling_distribution(distribution, cos_theta_o);
        let (m, pdf_m) = sampling.sample(wo * mulsign(1.0, cos_theta_o), u);
        if !(pdf_m != 0.0) || !pdf_m.is_finite() {
            return None;
        }
        let fresnel = fresnel_dielectric(wo.dot(m), self.eta);
        let f = fresnel.reflectance;
        let p = &self.parameters.dielectric;
        let selected_reflection = u_lobe <= f;
        let (wi, eta, lobe_probability, jacobian, factor) = if selected_reflection {
            let wi = reflect_about(wo, m);
            let factor: R = p.specular_reflectance.eval_radiance(uv, wavelengths);
            (wi, 1.0, f, 1.0 / (4.0 * wi.dot(m)), factor)
        } else {
            let wi = refract_about(wo, m, fresnel.cos_theta_t, fresnel.eta_ti);
            let eta = fresnel.eta_it;
            let factor: R = if ctx.mode == TransportMode::Radiance {
                p.specular_transmittance.eval_scaled(
                    uv,
                    fresnel.eta_ti * fresnel.eta_ti,
                    wavelengths,
                )
            } else {
                p.specular_transmittance.eval_radiance(uv, wavelengths)
            };
            let denominator = wo.dot(m) + eta * wi.dot(m);
            let jacobian = eta * eta * wi.dot(m) / (denominator * denominator);
            (wi, eta, 1.0 - f, jacobian, factor)
        };
        let weight = if distribution.sample_visible() {
            distribution.smith_g1(wi, m)
        } else {
            // Mitsuba's weight times D(m)/D_sampling(m), which makes it eval/pdf (see the module notes).
            distribution.g(wo, wi, m) * wo.dot(m) / (cos_theta_o * m.z) * distribution.eval(m)
                / sampling.eval(m)
        };
        let pdf = pdf_m * lobe_probability * jacobian.abs();
        if !(weight > 0.0 && pdf > 0.0 && weight.is_finite() && pdf.is_finite()) {
            return None;
        }
        Some(BsdfSample {
            wi,
            weight: factor * weight,
            pdf,
            delta: false,
            eta,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::super::chi_square::{BsdfCase, check_bsdf, check_reciprocity};
    use super::super::microfacet::MicrofacetType;
    use super::super::{Bsdf, BsdfContext, TransportMode};
    use super::*;
    use crate::radiance::Rgb;

    /// Mitsuba's `example_bsdf` in test_dielectric.py.
    fn example() -> Bsdf {
        Bsdf::Dielectric(
            Dielectric::new(DielectricParameters {
                int_ior: 1.5,
                ext_ior: 1.0,
                specular_reflectance: Texture2d::grey(0.3),
                specular_transmittance: Texture2d::grey(0.6),
            })
            .expect("valid"),
        )
    }

    fn bsdf_eta(bsdf: &Bsdf) -> f32 {
        match bsdf {
            Bsdf::Dielectric(d) => d.eta(),
            _ => unreachable!("a dielectric"),
        }
    }

    fn sample(bsdf: &Bsdf, mode: TransportMode, wo: Vec3, u_lobe: f32) -> BsdfSample<Rgb> {
        bsdf.sample::<Rgb>(
            &BsdfContext::new(mode),
            wo,
            Vec2::ZERO,
            u_lobe,
            Vec2::ZERO,
            &(),
        )
        .expect("a sample")
    }

    fn assert_close(a: f32, b: f32) {
        assert!(
            (a - b).abs() <= 1e-5 * a.abs().max(b.abs()).max(1.0),
            "{a} vs {b}"
        );
    }

    #[test]
    fn mitsuba_test02_and_test03_sample_both_sides() {
        let bsdf = example();
        for (i, mode) in [TransportMode::Importance, TransportMode::Radiance]
            .into_iter()
            .enumerate()
        {
            for (wo, entering) in [(Vec3::Z, true), (-Vec3::Z, false)] {
                let r = sample(&bsdf, mode, wo, 0.0);
                assert_close(r.weight.r, 0.3);
                assert_close(r.pdf, 0.04);
                assert_eq!(r.eta, 1.0);
                assert!((r.wi - wo).length() < 1e-6 && r.delta);
                let t = sample(&bsdf, mode, wo, 0.05);
                let scale = match (i, entering) {
                    (0, _) => 1.0,
                    (_, true) => 1.0 / 1.5f32.powi(2),
                    (_, false) => 1.5f32.powi(2),
                };
                assert_close(t.weight.r, 0.6 * scale);
                assert_close(t.pdf, 1.0 - 0.04);
                assert_close(t.eta, if entering { 1.5 } else { 1.0 / 1.5 });
                assert!((t.wi + wo).length() < 1e-6);
            }
        }
    }

    #[test]
    #[allow(clippy::excessive_precision)]
    fn mitsuba_test05_spot_check() {
        let bsdf = example();
        let angle = 80f32.to_radians();
        let wo = Vec3::new(angle.sin(), 0.0, angle.cos());
        let r = sample(&bsdf, TransportMode::Radiance, wo, 0.0);
        assert_close(r.pdf, 0.387_704_354_691_473);
        assert!((r.wi - Vec3::new(-angle.sin(), 0.0, angle.cos())).length() < 1e-6);
        let t = sample(&bsdf, TransportMode::Radiance, wo, 1.0);
        let refracted = 41.036_410_525_203_35f32.to_radians();
        assert_close(t.pdf, 1.0 - 0.387_704_354_691_473);
        assert!((t.wi - Vec3::new(-refracted.sin(), 0.0, -refracted.cos())).length() < 1e-5);
        // And back out again: the same Fresnel split and the original direction.
        let back = sample(&bsdf, TransportMode::Radiance, t.wi, 1.0);
        assert_close(back.pdf, 1.0 - 0.387_704_354_691_473);
        assert!((back.wi - wo).length() < 1e-5);
    }

    #[test]
    fn smooth_dielectric_conserves_energy_and_rejects_bad_indices() {
        let bsdf =
            Bsdf::Dielectric(Dielectric::new(DielectricParameters::default()).expect("valid"));
        assert!(bsdf.is_purely_delta() && bsdf.has_transmission());
        for i in 0..50 {
            let cos = -1.0 + 2.0 * (i as f32 + 0.5) / 50.0;
            let wo = Vec3::new((1.0 - cos * cos).sqrt(), 0.0, cos);
            let ctx = BsdfContext::new(TransportMode::Importance);
            let r = fresnel_dielectric(cos, bsdf_eta(&bsdf)).reflectance;
            // Each lobe's share is weight·probability; both together are everything.
            let reflection = bsdf
                .sample::<Rgb>(&ctx, wo, Vec2::ZERO, 0.0, Vec2::ZERO, &())
                .expect("reflection");
            assert!(reflection.wi.z * wo.z > 0.0 && (reflection.pdf - r).abs() < 1e-6);
            let mut total = reflection.weight.r * reflection.pdf;
            if r < 1.0 {
                let transmission = bsdf
                    .sample::<Rgb>(&ctx, wo, Vec2::ZERO, 0.999_999_9, Vec2::ZERO, &())
                    .expect("transmission");
                assert!(transmission.wi.z * wo.z < 0.0);
                assert!((transmission.wi.length() - 1.0).abs() < 1e-5);
                total += transmission.weight.r * transmission.pdf;
            } else {
                // Total internal reflection: every sample reflects.
                let s = bsdf
                    .sample::<Rgb>(&ctx, wo, Vec2::ZERO, 0.999_999_9, Vec2::ZERO, &())
                    .expect("reflection");
                assert!(s.wi.z * wo.z > 0.0 && s.pdf == 1.0);
            }
            assert!((total - 1.0).abs() < 1e-5, "cos θ = {cos}: R + T = {total}");
        }
        for (int_ior, ext_ior) in [(-0.5, 1.0), (1.5, 0.0), (f32::NAN, 1.0)] {
            let parameters = DielectricParameters {
                int_ior,
                ext_ior,
                ..Default::default()
            };
            assert!(Dielectric::new(parameters).is_err());
        }
        let matched = RoughDielectricParameters {
            dielectric: DielectricParameters {
                int_ior: 1.3,
                ext_ior: 1.3,
                ..Default::default()
            },
            ..Default::default()
        };
        assert_eq!(
            RoughDielectric::new(matched),
            Err(BsdfError::IndexMatched(1.3))
        );
    }

    #[test]
    fn smooth_dielectric_lobe_frequencies_follow_fresnel() {
        use super::super::chi_square::{chi_square_survival, pearson};
        let bsdf = example();
        let wo = Vec3::new(0.8, 0.1, 0.3).normalize();
        let mut rng = crate::math::sampling::Pcg32::new(11, 0);
        let n = 100_000;
        let mut reflected = 0.0;
        for _ in 0..n {
            let s = sample(&bsdf, TransportMode::Radiance, wo, rng.next_f32());
            reflected += f64::from(u8::from(s.wi.z > 0.0));
        }
        let r = f64::from(fresnel_dielectric(wo.z, 1.5).reflectance);
        let (statistic, dof) = pearson(
            &[reflected, n as f64 - reflected],
            &[r * n as f64, (1.0 - r) * n as f64],
            5.0,
        );
        let p = chi_square_survival(dof, statistic);
        assert!(
            p > 1e-3,
            "reflected {reflected} of {n}, expected {}",
            r * n as f64
        );
    }

    fn rough(kind: MicrofacetType, alpha_u: f32, alpha_v: f32, visible: bool) -> Bsdf {
        rough_with_iors(kind, alpha_u, alpha_v, visible, 1.5046, 1.000_277)
    }

    fn rough_with_iors(
        kind: MicrofacetType,
        alpha_u: f32,
        alpha_v: f32,
        visible: bool,
        int_ior: f32,
        ext_ior: f32,
    ) -> Bsdf {
        Bsdf::RoughDielectric(
            RoughDielectric::new(RoughDielectricParameters {
                dielectric: DielectricParameters {
                    int_ior,
                    ext_ior,
                    ..Default::default()
                },
                microfacet: MicrofacetParameters {
                    distribution: kind,
                    alpha_u,
                    alpha_v,
                    sample_visible: visible,
                },
            })
            .expect("valid"),
        )
    }

    fn check_cases(cases: &[(&str, Bsdf, Vec3, usize)]) {
        for (name, bsdf, wo, ires) in cases {
            let name = format!("roughdielectric {name}");
            check_bsdf(&BsdfCase::new(&name, bsdf, *wo).ires(*ires).tolerance(2e-3));
            check_reciprocity(&name, bsdf);
        }
    }

    // Mitsuba's test_rough_dielectric.py configurations, and α = 0.1.

    #[test]
    fn rough_dielectric_statistics_from_outside() {
        use MicrofacetType::{Beckmann, Ggx};
        check_cases(&[
            (
                "α=0.5 grazing",
                rough(Beckmann, 0.5, 0.5, true),
                Vec3::new(0.8, 0.3, 0.05),
                8,
            ),
            (
                "Beckmann α=0.5 all",
                rough(Beckmann, 0.5, 0.5, false),
                Vec3::new(0.5, 0.0, 0.5),
                8,
            ),
            (
                "Beckmann α=0.5 visible",
                rough(Beckmann, 0.5, 0.5, true),
                Vec3::new(0.5, 0.0, 0.5),
                8,
            ),
            (
                "GGX α=0.5 all",
                rough(Ggx, 0.5, 0.5, false),
                Vec3::new(0.5, 0.0, 0.5),
                8,
            ),
            (
                "GGX α=0.5 visible",
                rough(Ggx, 0.5, 0.5, true),
                Vec3::new(0.5, 0.5, 0.001),
                8,
            ),
        ]);
    }

    #[test]
    fn rough_dielectric_statistics_from_inside() {
        use MicrofacetType::{Beckmann, Ggx};
        check_cases(&[
            (
                "α=0.5 from inside",
                rough(Beckmann, 0.5, 0.5, true),
                Vec3::new(0.2, -0.6, -0.5),
                8,
            ),
            (
                "α=0.5 from inside, TIR",
                rough(Beckmann, 0.5, 0.5, true),
                Vec3::new(0.8, 0.3, -0.05),
                8,
            ),
            (
                "α=0.5 from the denser side",
                rough_with_iors(Beckmann, 0.5, 0.5, true, 1.0, 1.5),
                Vec3::new(0.2, -0.6, 0.5),
                8,
            ),
            (
                "GGX α=0.1 from inside",
                rough(Ggx, 0.1, 0.1, true),
                Vec3::new(0.3, 0.2, -0.9),
                16,
            ),
        ]);
    }

    #[test]
    fn rough_dielectric_statistics_anisotropic_and_narrow() {
        use MicrofacetType::{Beckmann, Ggx};
        check_cases(&[
            (
                "Beckmann α=(0.5, 0.2)",
                rough(Beckmann, 0.5, 0.2, true),
                Vec3::new(-0.5, -0.5, 0.1),
                8,
            ),
            (
                "GGX α=(0.5, 0.2)",
                rough(Ggx, 0.5, 0.2, true),
                Vec3::new(-0.5, -0.5, 0.1),
                8,
            ),
            (
                "Beckmann α=0.1",
                rough(Beckmann, 0.1, 0.1, true),
                Vec3::new(0.3, 0.2, 0.9),
                32,
            ),
            (
                "GGX α=0.1",
                rough(Ggx, 0.1, 0.1, true),
                Vec3::new(0.3, 0.2, 0.9),
                16,
            ),
        ]);
    }

    #[test]
    fn rough_dielectric_nearly_conserves_energy_at_low_roughness() {
        let bsdf = rough(MicrofacetType::Ggx, 0.1, 0.1, true);
        let ctx = BsdfContext::new(TransportMode::Importance);
        let mut rng = crate::math::sampling::Pcg32::new(5, 5);
        for wo in [Vec3::new(0.3, 0.0, 0.95), Vec3::new(0.3, 0.0, -0.95)] {
            let wo = wo.normalize();
            let n = 20_000;
            let mut sum = 0.0;
            for _ in 0..n {
                let (u_lobe, u) = (rng.next_f32(), rng.next_2d());
                if let Some(s) = bsdf.sample::<Rgb>(&ctx, wo, Vec2::ZERO, u_lobe, u, &()) {
                    sum += s.weight.r;
                }
            }
            let albedo = sum / n as f32;
            assert!(albedo > 0.97 && albedo < 1.0 + 1e-2, "wo = {wo}: {albedo}");
        }
    }
}
