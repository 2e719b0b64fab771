//! Mitsuba's `conductor` and `roughconductor` (`src/bsdfs/conductor.cpp`, `roughconductor.cpp`): metal
//! interfaces with the exact unpolarised Fresnel reflectance of a complex index `eta + i·k` (per RGB
//! channel), one-sided (black from below; wrap in `twosided` otherwise).
//!
//! The rough model is the Cook–Torrance/Walter microfacet BRDF `F(wo·h)·D(h)·G(wo, wi, h) / (4 cos θo)`
//! (times `cos θi`, as every `eval`), sampled through the microfacet normal: visible normals by default,
//! whose weight is then `F·G1(wi, h)`.
//!
//! ```xml
//! <bsdf type="roughconductor">
//!     <string name="distribution" value="ggx"/>
//!     <float name="alpha_u" value="0.05"/> <float name="alpha_v" value="0.3"/>
//!     <rgb name="eta" value="0.2, 0.92, 1.1"/> <rgb name="k" value="3.9, 2.45, 2.14"/>
//! </bsdf>
//! ```
//!
//! Mitsuba's default (`material` none) is `eta = 0`, `k = 1`: a perfect mirror. Named material presets
//! ([`super::conductor_presets`]) are measured spectra of `eta` and `k`: RGB mode uses the RGB values
//! Mitsuba's RGB variants use, spectral mode evaluates the Fresnel reflectance at each of the sample's
//! wavelengths from the tabulated `eta(λ)`, `k(λ)`, as Mitsuba's spectral variants do. With RGB `eta` and
//! `k` the reflectance is computed per RGB channel and that colour upsampled.

use glam::{Vec2, Vec3};

use super::microfacet::MicrofacetParameters;
use super::texture::Texture2d;
use super::{BsdfError, BsdfSample, check_roughness, reflect_about, reflect_local};
use crate::materials::fresnel::fresnel_conductor;
use crate::radiance::{Radiance, Rgb, Spectrum};

/// Parameters of `conductor`, with Mitsuba's names and defaults.
#[derive(Clone, Debug, PartialEq)]
pub struct ConductorParameters {
    /// Real part of the relative index of refraction (default 0).
    pub eta: Spectrum,
    /// Imaginary part, the extinction coefficient (default 1).
    pub k: Spectrum,
    /// Factor on the reflection (default 1; "should never be touched" for realism).
    pub specular_reflectance: Texture2d,
}

impl Default for ConductorParameters {
    fn default() -> Self {
        Self {
            eta: Spectrum::Rgb(Rgb::BLACK),
            k: Spectrum::Rgb(Rgb::WHITE),
            specular_reflectance: Texture2d::default(),
        }
    }
}

/// Fresnel reflectance per channel.
#[inline]
fn fresnel_rgb(cos_theta_i: f32, eta: Rgb, k: Rgb) -> Rgb {
    Rgb::new(
        fresnel_conductor(cos_theta_i, eta.r, k.r),
        fresnel_conductor(cos_theta_i, eta.g, k.g),
        fresnel_conductor(cos_theta_i, eta.b, k.b),
    )
}

/// `reflectance(uv) × F(cos θi) × scale` in the variant: with RGB `eta`/`k`, the RGB product upsampled (as
/// before spectra existed, so RGB renders and spectral renders of RGB metals are unchanged); with a
/// measured index, the Fresnel reflectance per wavelength in spectral mode (per channel of the RGB
/// stand-ins in RGB mode, the same numbers as the RGB path). A measured `reflectance` is its curve per
/// wavelength in spectral mode, its stand-in (the same products) in RGB mode.
#[inline]
pub(crate) fn fresnel_times<R: Radiance>(
    cos_theta_i: f32,
    eta: &Spectrum,
    k: &Spectrum,
    reflectance: &Texture2d,
    uv: Vec2,
    scale: f32,
    wavelengths: &R::Wavelengths,
) -> R {
    match (eta, k) {
        (Spectrum::Rgb(eta), Spectrum::Rgb(k)) => match reflectance.measured() {
            None => R::from_rgb(
                reflectance.eval(uv) * fresnel_rgb(cos_theta_i, *eta, *k) * scale,
                wavelengths,
            ),
            Some(measured) => {
                R::from_measured(measured, wavelengths)
                    * R::from_rgb(fresnel_rgb(cos_theta_i, *eta, *k), wavelengths)
                    * scale
            }
        },
        _ => {
            reflectance.eval_scaled::<R>(uv, scale, wavelengths)
                * R::from_spectrum_pair(
                    eta,
                    k,
                    |eta, k| fresnel_conductor(cos_theta_i, eta, k),
                    wavelengths,
                )
        }
    }
}

/// A smooth conductor: one delta reflection lobe.
#[derive(Clone, Debug, PartialEq)]
pub struct Conductor {
    parameters: ConductorParameters,
}

impl Conductor {
    /// A smooth conductor (every complex index is accepted, as in Mitsuba).
    #[must_use]
    pub fn new(parameters: ConductorParameters) -> Self {
        Self { parameters }
    }

    /// The parameters.
    #[must_use]
    pub fn parameters(&self) -> &ConductorParameters {
        &self.parameters
    }

    pub(super) fn sample<R: Radiance>(
        &self,
        wo: Vec3,
        uv: Vec2,
        wavelengths: &R::Wavelengths,
    ) -> Option<BsdfSample<R>> {
        let cos_theta_o = wo.z;
        if !(cos_theta_o > 0.0) {
            return None;
        }
        let p = &self.parameters;
        let weight = fresnel_times::<R>(
            cos_theta_o,
            &p.eta,
            &p.k,
            &p.specular_reflectance,
            uv,
            1.0,
            wavelengths,
        );
        Some(BsdfSample {
            wi: reflect_local(wo),
            weight,
            pdf: 1.0,
            delta: true,
            eta: 1.0,
        })
    }
}

/// Parameters of `roughconductor`, with Mitsuba's names and defaults (Beckmann, α = 0.1, visible normals,
/// `eta` 0, `k` 1).
#[derive(Clone, Debug, PartialEq, Default)]
pub struct RoughConductorParameters {
    /// `eta`, `k` and `specular_reflectance`.
    pub conductor: ConductorParameters,
    /// `distribution`, `alpha`/`alpha_u`/`alpha_v`, `sample_visible`.
    pub microfacet: MicrofacetParameters,
}

/// A rough conductor: one glossy microfacet reflection lobe.
#[derive(Clone, Debug, PartialEq)]
pub struct RoughConductor {
    parameters: RoughConductorParameters,
}

impl RoughConductor {
    /// A rough conductor.
    ///
    /// # Errors
    /// [`BsdfError::InvalidRoughness`] for a negative or non-finite roughness.
    pub fn new(parameters: RoughConductorParameters) -> Result<Self, BsdfError> {
        check_roughness(&parameters.microfacet)?;
        Ok(Self { parameters })
    }

    /// The parameters.
    #[must_use]
    pub fn parameters(&self) -> &RoughConductorParameters {
        &self.parameters
    }

    fn fresnel_times_reflectance<R: Radiance>(
        &self,
        cos_theta: f32,
        uv: Vec2,
        scale: f32,
        wavelengths: &R::Wavelengths,
    ) -> R {
        let c = &self.parameters.conductor;
        fresnel_times::<R>(
            cos_theta,
            &c.eta,
            &c.k,
            &c.specular_reflectance,
            uv,
            scale,
            wavelengths,
        )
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
        let h = (wo + wi).normalize();
        let distribution = self.parameters.microfacet.distribution();
        let d = distribution.eval(h);
        if d == 0.0 {
            return R::default();
        }
        let g = distribution.g(wo, wi, h);
        let value = d * g / (4.0 * wo.z);
        self.fresnel_times_reflectance::<R>(wo.dot(h), uv, 1.0, wavelengths) * value
    }

    pub(super) fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        let h = (wo + wi).normalize();
        // The side checks smith_g1 applies inside eval and sample.
        if !(wo.z > 0.0 && wi.z > 0.0 && wo.dot(h) > 0.0 && wi.dot(h) > 0.0) {
            return 0.0;
        }
        let distribution = self.parameters.microfacet.distribution();
        if distribution.sample_visible() {
            distribution.eval(h) * distribution.smith_g1(wo, h) / (4.0 * wo.z)
        } else {
            distribution.pdf(wo, h) / (4.0 * wi.dot(h))
        }
    }

    pub(super) fn sample<R: Radiance>(
        &self,
        wo: Vec3,
        uv: Vec2,
        u: Vec2,
        wavelengths: &R::Wavelengths,
    ) -> Option<BsdfSample<R>> {
        let cos_theta_o = wo.z;
        if !(cos_theta_o > 0.0) {
            return None;
        }
        let distribution = self.parameters.microfacet.distribution();
        let (m, pdf_m) = distribution.sample(wo, u);
        let wi = reflect_about(wo, m);
        if !(pdf_m != 0.0 && wi.z > 0.0 && pdf_m.is_finite()) {
            return None;
        }
        let weight = if distribution.sample_visible() {
            distribution.smith_g1(wi, m)
        } else {
            distribution.g(wo, wi, m) * wo.dot(m) / (cos_theta_o * m.z)
        };
        // Jacobian of the half-vector mapping.
        let pdf = pdf_m / (4.0 * wi.dot(m));
        if !(weight > 0.0 && pdf > 0.0) {
            return None;
        }
        Some(BsdfSample {
            wi,
            weight: self.fresnel_times_reflectance::<R>(wo.dot(m), uv, weight, wavelengths),
            pdf,
            delta: false,
            eta: 1.0,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::super::chi_square::{BsdfCase, check_bsdf, check_reciprocity};
    use super::super::microfacet::MicrofacetType;
    use super::super::{Bsdf, BsdfContext};
    use super::*;

    /// Silver at 635.8 nm, Mitsuba's test_conductor.py.
    const SILVER: (f32, f32) = (0.136_125, 4.010_625);

    /// Unpolarised conductor Fresnel from the s and p amplitudes in f64 complex arithmetic, written
    /// independently of both `fresnel_conductor` implementations.
    fn reference_fresnel(cos_i: f64, eta: f64, k: f64) -> f64 {
        let mul = |a: (f64, f64), b: (f64, f64)| (a.0 * b.0 - a.1 * b.1, a.0 * b.1 + a.1 * b.0);
        let div = |a: (f64, f64), b: (f64, f64)| {
            let d = b.0 * b.0 + b.1 * b.1;
            ((a.0 * b.0 + a.1 * b.1) / d, (a.1 * b.0 - a.0 * b.1) / d)
        };
        let sqrt = |z: (f64, f64)| {
            let r = (z.0 * z.0 + z.1 * z.1).sqrt();
            let re = ((r + z.0) / 2.0).sqrt();
            let im = ((r - z.0) / 2.0).sqrt().copysign(z.1);
            (re, im)
        };
        let n = (eta, k);
        let sin2 = 1.0 - cos_i * cos_i;
        // n cos θt = sqrt(n² − sin²θi)
        let n2 = mul(n, n);
        let n_cos_t = sqrt((n2.0 - sin2, n2.1));
        let rs = div(
            (cos_i - n_cos_t.0, -n_cos_t.1),
            (cos_i + n_cos_t.0, n_cos_t.1),
        );
        let n2_cos_i = (n2.0 * cos_i, n2.1 * cos_i);
        let rp = div(
            (n2_cos_i.0 - n_cos_t.0, n2_cos_i.1 - n_cos_t.1),
            (n2_cos_i.0 + n_cos_t.0, n2_cos_i.1 + n_cos_t.1),
        );
        0.5 * (rs.0 * rs.0 + rs.1 * rs.1 + rp.0 * rp.0 + rp.1 * rp.1)
    }

    #[test]
    fn smooth_conductor_matches_mitsuba() {
        let ctx = BsdfContext::default();
        // test_conductor.py: silver at 45°; prism's Fresnel agrees with an independent complex evaluation.
        let (eta, k) = SILVER;
        let silver = Bsdf::Conductor(Conductor::new(ConductorParameters {
            eta: Rgb::new(eta, eta, eta).into(),
            k: Rgb::new(k, k, k).into(),
            ..Default::default()
        }));
        let theta = 45f32.to_radians();
        let wo = Vec3::new(-theta.sin(), 0.0, theta.cos());
        let s = silver
            .sample::<Rgb>(&ctx, wo, Vec2::ZERO, 0.0, Vec2::ZERO, &())
            .expect("front side");
        let expected = reference_fresnel(f64::from(theta.cos()), f64::from(eta), f64::from(k));
        assert!(
            (f64::from(s.weight.r) - expected).abs() < 1e-5,
            "{s:?} vs {expected}"
        );
        assert!(s.delta && s.pdf == 1.0 && s.eta == 1.0);
        assert!((s.wi - Vec3::new(theta.sin(), 0.0, theta.cos())).length() < 1e-6);
        // The default (eta 0, k 1) is a perfect mirror at every angle; from below it is black.
        let mirror = Bsdf::Conductor(Conductor::new(ConductorParameters::default()));
        for c in [1.0f32, 0.7, 0.2, 0.01] {
            let wo = Vec3::new((1.0 - c * c).sqrt(), 0.0, c);
            let s = mirror
                .sample::<Rgb>(&ctx, wo, Vec2::ZERO, 0.5, Vec2::ZERO, &())
                .expect("front side");
            assert!((s.weight.r - 1.0).abs() < 1e-6);
        }
        assert!(
            mirror
                .sample::<Rgb>(&ctx, -Vec3::Z, Vec2::ZERO, 0.5, Vec2::ZERO, &())
                .is_none()
        );
        assert!(mirror.is_purely_delta());
        assert_eq!(
            mirror.eval::<Rgb>(&ctx, Vec3::Z, Vec3::Z, Vec2::ZERO, &()),
            Rgb::BLACK
        );
        // Gold-like index at other angles.
        for cos in [0.95f32, 0.5, 0.1] {
            let f = fresnel_rgb(cos, Rgb::new(0.2, 0.2, 0.2), Rgb::new(3.0, 3.0, 3.0)).r;
            let expected = reference_fresnel(f64::from(cos), 0.2, 3.0);
            assert!((f64::from(f) - expected).abs() < 1e-5, "{f} vs {expected}");
        }
    }

    fn rough(kind: MicrofacetType, alpha_u: f32, alpha_v: f32, visible: bool) -> Bsdf {
        Bsdf::RoughConductor(
            RoughConductor::new(RoughConductorParameters {
                conductor: ConductorParameters {
                    eta: Rgb::new(0.2, 0.9, 1.1).into(),
                    k: Rgb::new(3.9, 2.4, 2.1).into(),
                    ..Default::default()
                },
                microfacet: MicrofacetParameters {
                    distribution: kind,
                    alpha_u,
                    alpha_v,
                    sample_visible: visible,
                },
            })
            .expect("valid roughness"),
        )
    }

    #[test]
    fn mitsuba_test06_eval_pdf_of_the_default() {
        // test_rough_conductor.py::test06_eval_pdf: the default roughconductor seen along +z is finite and
        // zero-pdf exactly at grazing.
        let bsdf = Bsdf::RoughConductor(
            RoughConductor::new(RoughConductorParameters::default()).expect("defaults"),
        );
        let ctx = BsdfContext::default();
        for i in 0..20 {
            let theta = i as f32 / 19.0 * std::f32::consts::FRAC_PI_2;
            let wi = Vec3::new(theta.sin(), 0.0, theta.cos());
            let (value, pdf) = bsdf.eval_pdf::<Rgb>(&ctx, Vec3::Z, wi, Vec2::ZERO, &());
            assert!(value.is_finite() && pdf.is_finite() && pdf >= 0.0);
        }
        // A perfect mirror (eta 0, k 1) at normal incidence: eval = D·G/4 with F = 1.
        let value: Rgb = bsdf.eval(&ctx, Vec3::Z, Vec3::Z, Vec2::ZERO, &());
        let expected = 1.0 / (std::f32::consts::PI * 0.01 * 4.0);
        assert!((value.r - expected).abs() < 1e-3 * expected, "{value:?}");
    }

    /// Mitsuba's test_rough_conductor.py configurations (α = (0.2, 0.05) with and without visible
    /// normals, seen from (1, 1, 1)), and isotropic α = 0.1 and 0.5.
    fn rough_conductor_statistics(kind: MicrofacetType) {
        let wo = Vec3::new(1.0, 1.0, 1.0);
        // Beckmann's narrow peaks need the finer pdf integration; GGX's long tails are smoother.
        let fine = if kind == MicrofacetType::Beckmann {
            32
        } else {
            16
        };
        for (alpha_u, alpha_v, visible, ires) in [
            (0.1, 0.1, true, fine),
            (0.5, 0.5, true, 4),
            (0.2, 0.05, true, fine),
            (0.2, 0.05, false, fine),
        ] {
            let bsdf = rough(kind, alpha_u, alpha_v, visible);
            let name =
                format!("roughconductor {kind:?} α=({alpha_u}, {alpha_v}) visible={visible}");
            check_bsdf(&BsdfCase::new(&name, &bsdf, wo).ires(ires));
            check_reciprocity(&name, &bsdf);
        }
        // Seen from near grazing.
        let bsdf = rough(kind, 0.5, 0.5, true);
        let name = format!("roughconductor {kind:?} α=0.5 grazing");
        check_bsdf(&BsdfCase::new(&name, &bsdf, Vec3::new(0.8, 0.3, 0.05)).ires(8));
    }

    #[test]
    fn rough_conductor_statistics_beckmann() {
        rough_conductor_statistics(MicrofacetType::Beckmann);
    }

    #[test]
    fn rough_conductor_statistics_ggx() {
        rough_conductor_statistics(MicrofacetType::Ggx);
    }

    #[test]
    fn white_rough_conductor_loses_only_multiple_scattering() {
        // A perfect mirror (eta 0, k 1): single scattering keeps most energy at small roughness.
        let ctx = BsdfContext::default();
        for kind in [MicrofacetType::Beckmann, MicrofacetType::Ggx] {
            let bsdf = Bsdf::RoughConductor(
                RoughConductor::new(RoughConductorParameters {
                    microfacet: MicrofacetParameters::isotropic(kind, 0.1),
                    ..Default::default()
                })
                .expect("valid"),
            );
            let mut rng = crate::math::sampling::Pcg32::new(3, 1);
            let wo = Vec3::new(0.3, 0.0, 0.95).normalize();
            let n = 20_000;
            let mut sum = 0.0;
            for _ in 0..n {
                if let Some(s) = bsdf.sample::<Rgb>(&ctx, wo, Vec2::ZERO, 0.5, rng.next_2d(), &()) {
                    sum += s.weight.r;
                }
            }
            let albedo = sum / n as f32;
            assert!(albedo > 0.97 && albedo <= 1.0, "{kind:?}: {albedo}");
        }
    }

    #[test]
    fn measured_presets_are_rgb_in_rgb_mode_and_per_wavelength_in_spectral_mode() {
        use crate::bsdf::conductor_presets::named_conductor;
        use crate::radiance::SampledSpectrum;
        let gold = named_conductor("Au").expect("gold");
        let measured = ConductorParameters {
            eta: gold.eta_spectrum(),
            k: gold.k_spectrum(),
            ..Default::default()
        };
        let stand_in = ConductorParameters {
            eta: Rgb::from_array(gold.eta_rgb).into(),
            k: Rgb::from_array(gold.k_rgb).into(),
            ..Default::default()
        };
        let (smooth, smooth_rgb) = (
            Bsdf::Conductor(Conductor::new(measured.clone())),
            Bsdf::Conductor(Conductor::new(stand_in.clone())),
        );
        let rough = |conductor| {
            Bsdf::RoughConductor(
                RoughConductor::new(RoughConductorParameters {
                    conductor,
                    microfacet: MicrofacetParameters::isotropic(MicrofacetType::Ggx, 0.2),
                })
                .expect("valid"),
            )
        };
        let (rough, rough_rgb) = (rough(measured), rough(stand_in));
        let ctx = BsdfContext::default();
        let wo = Vec3::new(0.3, -0.2, 0.9).normalize();
        let wi = Vec3::new(-0.4, 0.1, 0.8).normalize();
        let (uv, u) = (Vec2::splat(0.5), Vec2::new(0.3, 0.7));
        // RGB mode: the measured preset is exactly its RGB stand-in (RGB renders do not change).
        assert_eq!(
            rough.eval::<Rgb>(&ctx, wo, wi, uv, &()),
            rough_rgb.eval::<Rgb>(&ctx, wo, wi, uv, &())
        );
        for bsdf in [(&smooth, &smooth_rgb), (&rough, &rough_rgb)] {
            let a = bsdf
                .0
                .sample::<Rgb>(&ctx, wo, uv, 0.5, u, &())
                .expect("sample");
            let b = bsdf
                .1
                .sample::<Rgb>(&ctx, wo, uv, 0.5, u, &())
                .expect("sample");
            assert_eq!((a.wi, a.weight, a.pdf), (b.wi, b.weight, b.pdf));
        }
        // Spectral mode: the smooth conductor's weight is the Fresnel reflectance of (eta(λ), k(λ)) at each
        // hero wavelength.
        let wavelengths = SampledSpectrum::sample_wavelengths(0.37);
        let sample = smooth
            .sample::<SampledSpectrum>(&ctx, wo, uv, 0.5, u, &wavelengths)
            .expect("sample");
        let (eta, k) = (
            gold.eta_spectrum()
                .as_measured()
                .expect("measured")
                .curve
                .clone(),
            gold.k_spectrum()
                .as_measured()
                .expect("measured")
                .curve
                .clone(),
        );
        for (value, w) in sample.weight.values.iter().zip(wavelengths.wavelength_nm()) {
            let expected = fresnel_conductor(wo.z, eta.evaluate(w), k.evaluate(w));
            assert!(
                (value - expected).abs() < 1e-6,
                "{w} nm: {value} vs {expected}"
            );
        }
        // Gold: far more reflective in red than in blue.
        let at = |w: f32| fresnel_conductor(1.0, eta.evaluate(w), k.evaluate(w));
        assert!(
            at(650.0) > 0.9 && at(450.0) < 0.45,
            "{} {}",
            at(650.0),
            at(450.0)
        );
    }
}
