//! Physically based BSDFs with Mitsuba 3's definitions (`src/bsdfs/*.cpp`): the same parameters, defaults,
//! lobes, sampling strategies, sample weights and densities, so that a scene renders as Mitsuba renders it.
//!
//! Every BSDF works in the local [`ShadingFrame`]: `z` is the shading normal, and both directions point away
//! from the surface. `wo` is the direction toward the viewer (Mitsuba's `si.wi`), `wi` the other one (light
//! or the next path vertex; Mitsuba's `wo`). The API follows Mitsuba's `BSDF` interface:
//!
//! - [`Bsdf::eval`] is `f(wo, wi)·|cos θi|` (0 for delta lobes);
//! - [`Bsdf::pdf`] is the solid-angle density of [`Bsdf::sample`] for its non-delta lobes;
//! - [`Bsdf::sample`] returns `weight = f·|cos θi|/pdf`. For a delta lobe `pdf` is the probability with which
//!   that lobe was chosen (Mitsuba's convention), and `weight` its value divided by that probability.
//!
//! | plugin | type | lobes |
//! |---|---|---|
//! | `diffuse` | [`Diffuse`] | Lambertian |
//! | `conductor` | [`Conductor`] | delta reflection, complex Fresnel |
//! | `roughconductor` | [`RoughConductor`] | microfacet reflection (Beckmann/GGX, anisotropic) |
//! | `dielectric` | [`Dielectric`] | delta reflection + refraction |
//! | `roughdielectric` | [`RoughDielectric`] | microfacet reflection + refraction |
//! | `thindielectric` | [`ThinDielectric`] | delta reflection + straight transmission (inter-reflections summed) |
//! | `plastic` | [`Plastic`] | delta coating reflection + diffuse base |
//! | `roughplastic` | [`RoughPlastic`] | microfacet coating + diffuse base with precomputed transmittance |
//! | `twosided` | [`TwoSided`] | one BSDF per side |
//!
//! Colours are linear Rec.709 [`Rgb`] scene values (or [`Texture2d`]s of them), turned into the radiance
//! variant with [`Radiance::from_rgb`] at the point of use, or measured spectra ([`Texture2d::Measured`]),
//! evaluated per wavelength in spectral mode and as their RGB stand-in in RGB mode
//! ([`Texture2d::eval_radiance`]). The conductor Fresnel term of RGB `eta`/`k` is evaluated per RGB
//! channel before that conversion; measured `eta`/`k` per wavelength.

pub mod conductor;
pub mod conductor_presets;
mod conductor_spectra;
pub mod dielectric;
pub mod diffuse;
pub mod frame;
pub mod ior;
pub mod microfacet;
pub mod plastic;
pub mod texture;
pub mod thin_dielectric;
pub mod two_sided;
pub mod warp;

#[cfg(test)]
pub(crate) mod chi_square;
#[cfg(test)]
mod mitsuba_values;

use glam::{Vec2, Vec3};

use crate::radiance::{Radiance, Rgb};

pub use conductor::{Conductor, ConductorParameters, RoughConductor, RoughConductorParameters};
pub use dielectric::{
    Dielectric, DielectricParameters, RoughDielectric, RoughDielectricParameters,
};
pub use diffuse::Diffuse;
pub use frame::ShadingFrame;
pub use microfacet::{MicrofacetDistribution, MicrofacetParameters, MicrofacetType};
pub use plastic::{Plastic, PlasticParameters, RoughPlastic, RoughPlasticParameters};
pub use texture::{FilterType, RgbImage, Texture2d, TextureError, WrapMode};
pub use thin_dielectric::{ThinDielectric, ThinDielectricParameters};
pub use two_sided::TwoSided;

/// What the path carries, which decides how refraction scales it (Mitsuba's `TransportMode`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum TransportMode {
    /// Radiance from the camera side: transmission is scaled by `1/η²` (η the relative index crossed), as
    /// radiance is compressed into the smaller solid angle.
    #[default]
    Radiance,
    /// Importance (from the lights): no `1/η²` scaling, so reflectance and transmittance sum to 1.
    Importance,
}

/// Per-query settings (Mitsuba's `BSDFContext`, without lobe masks).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct BsdfContext {
    /// Radiance or importance transport.
    pub mode: TransportMode,
}

impl BsdfContext {
    /// A context for `mode`.
    #[must_use]
    pub const fn new(mode: TransportMode) -> Self {
        Self { mode }
    }
}

/// One sampled direction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BsdfSample<R> {
    /// The sampled direction, local frame, pointing away from the surface.
    pub wi: Vec3,
    /// `f·|cos θi| / pdf`: the path-throughput factor.
    pub weight: R,
    /// Solid-angle density for non-delta lobes; the lobe's selection probability for delta lobes.
    pub pdf: f32,
    /// Whether the sampled lobe is a Dirac delta (no MIS with light sampling is possible).
    pub delta: bool,
    /// Relative index of refraction crossed (`η_t/η_i`, Mitsuba's `eta`); 1 for reflection.
    pub eta: f32,
}

/// Invalid BSDF parameters (Mitsuba throws on the same conditions).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BsdfError {
    /// An index of refraction is not finite and positive.
    #[error(
        "the interior and exterior indices of refraction must be positive (int_ior {int_ior}, ext_ior {ext_ior})"
    )]
    InvalidIor {
        /// Interior index.
        int_ior: f32,
        /// Exterior index.
        ext_ior: f32,
    },
    /// A rough interface with equal indices (Mitsuba refuses it: no interface to be rough).
    #[error(
        "the interior and exterior indices of refraction of a rough interface must differ (both {0})"
    )]
    IndexMatched(f32),
    /// A roughness that is negative or not finite.
    #[error(
        "microfacet roughness must be finite and non-negative (alpha_u {alpha_u}, alpha_v {alpha_v})"
    )]
    InvalidRoughness {
        /// Tangent roughness.
        alpha_u: f32,
        /// Bitangent roughness.
        alpha_v: f32,
    },
    /// `roughplastic` with `alpha_u ≠ alpha_v`.
    #[error(
        "roughplastic does not support anisotropic roughness (alpha_u {alpha_u}, alpha_v {alpha_v})"
    )]
    AnisotropicRoughPlastic {
        /// Tangent roughness.
        alpha_u: f32,
        /// Bitangent roughness.
        alpha_v: f32,
    },
    /// `twosided` around a BSDF that transmits, without `allow_transmission`.
    #[error("twosided can only wrap materials without transmission ({0} transmits)")]
    TransmissiveTwoSided(&'static str),
}

/// Every BSDF, dispatched by `match` (no vtables in the hot loop).
#[derive(Clone, Debug, PartialEq)]
pub enum Bsdf {
    /// `diffuse`.
    Diffuse(Diffuse),
    /// `conductor`.
    Conductor(Conductor),
    /// `roughconductor`.
    RoughConductor(RoughConductor),
    /// `dielectric`.
    Dielectric(Dielectric),
    /// `roughdielectric`.
    RoughDielectric(RoughDielectric),
    /// `thindielectric`.
    ThinDielectric(ThinDielectric),
    /// `plastic`.
    Plastic(Plastic),
    /// `roughplastic` (boxed: it carries its precomputed transmittance table).
    RoughPlastic(Box<RoughPlastic>),
    /// `twosided` around one BSDF (both sides) or two (front, back).
    TwoSided(Box<TwoSided>),
}

impl Bsdf {
    /// Whether evaluating, sampling or taking the albedo of the BSDF reads the surface's uv: false for a
    /// diffuse reflector of one colour or measured spectrum (and two-sided wrappers of such), whose hits can
    /// skip the parameterisation; true, conservatively, for every other BSDF.
    #[must_use]
    pub fn reads_uv(&self) -> bool {
        match self {
            Self::Diffuse(diffuse) => !diffuse.reflectance().is_uniform(),
            Self::TwoSided(two_sided) => two_sided.reads_uv(),
            _ => true,
        }
    }

    /// Whether the BSDF's response turns with the surface's tangent (anisotropic roughness), so that its
    /// shading frame must follow `∂p/∂u` ([`Bsdf::shading_frame`]).
    #[inline]
    #[must_use]
    pub fn is_anisotropic(&self) -> bool {
        match self {
            Self::RoughConductor(rough) => rough.parameters().microfacet.is_anisotropic(),
            Self::RoughDielectric(rough) => rough.parameters().microfacet.is_anisotropic(),
            // Out of line (it recurses), so that this test inlines into the integrators.
            Self::TwoSided(two_sided) => two_sided.is_anisotropic(),
            _ => false,
        }
    }

    /// The local frame this BSDF is evaluated in at a surface with unit shading normal `normal` and
    /// `∂p/∂u` `dpdu`: Mitsuba 3's (`SurfaceInteraction::initialize_sh_frame`: the tangent is `∂p/∂u`
    /// made orthogonal to the normal, so `alpha_u` runs along u) for anisotropic BSDFs; for the others,
    /// whose response does not turn about the normal, the frame from the normal alone (Duff et al. 2017),
    /// which is also Mitsuba's where `∂p/∂u` is zero or undefined.
    #[inline]
    #[must_use]
    pub fn shading_frame(&self, normal: Vec3, dpdu: Vec3) -> ShadingFrame {
        if self.is_anisotropic() {
            ShadingFrame::from_normal_and_tangent(normal, dpdu)
        } else {
            ShadingFrame::from_normal(normal)
        }
    }

    /// `f(wo, wi)·|cos θi|`; 0 for delta lobes and for directions no lobe reaches.
    #[inline]
    #[must_use]
    pub fn eval<R: Radiance>(
        &self,
        ctx: &BsdfContext,
        wo: Vec3,
        wi: Vec3,
        uv: Vec2,
        wavelengths: &R::Wavelengths,
    ) -> R {
        match self {
            Self::Diffuse(b) => b.eval(wo, wi, uv, wavelengths),
            Self::Conductor(_) | Self::Dielectric(_) | Self::ThinDielectric(_) => R::default(),
            Self::RoughConductor(b) => b.eval(wo, wi, uv, wavelengths),
            Self::RoughDielectric(b) => b.eval(ctx, wo, wi, uv, wavelengths),
            Self::Plastic(b) => b.eval(wo, wi, uv, wavelengths),
            Self::RoughPlastic(b) => b.eval(wo, wi, uv, wavelengths),
            Self::TwoSided(b) => b.eval(ctx, wo, wi, uv, wavelengths),
        }
    }

    /// Solid-angle density with which [`Bsdf::sample`] returns `wi` through a non-delta lobe.
    #[inline]
    #[must_use]
    pub fn pdf(&self, ctx: &BsdfContext, wo: Vec3, wi: Vec3, uv: Vec2) -> f32 {
        match self {
            Self::Diffuse(b) => b.pdf(wo, wi),
            Self::Conductor(_) | Self::Dielectric(_) | Self::ThinDielectric(_) => 0.0,
            Self::RoughConductor(b) => b.pdf(wo, wi),
            Self::RoughDielectric(b) => b.pdf(wo, wi),
            Self::Plastic(b) => b.pdf(wo, wi),
            Self::RoughPlastic(b) => b.pdf(wo, wi),
            Self::TwoSided(b) => b.pdf(ctx, wo, wi, uv),
        }
    }

    /// [`Bsdf::eval`] and [`Bsdf::pdf`] together (Mitsuba's `eval_pdf`), for MIS.
    #[inline]
    #[must_use]
    pub fn eval_pdf<R: Radiance>(
        &self,
        ctx: &BsdfContext,
        wo: Vec3,
        wi: Vec3,
        uv: Vec2,
        wavelengths: &R::Wavelengths,
    ) -> (R, f32) {
        // Diffuse, the common case, in line and in one step (the same values as the general path).
        if let Self::Diffuse(b) = self {
            return (b.eval(wo, wi, uv, wavelengths), b.pdf(wo, wi));
        }
        self.eval_pdf_other(ctx, wo, wi, uv, wavelengths)
    }

    /// [`Self::eval_pdf`] for every BSDF, out of line.
    #[inline(never)]
    fn eval_pdf_other<R: Radiance>(
        &self,
        ctx: &BsdfContext,
        wo: Vec3,
        wi: Vec3,
        uv: Vec2,
        wavelengths: &R::Wavelengths,
    ) -> (R, f32) {
        (
            self.eval(ctx, wo, wi, uv, wavelengths),
            self.pdf(ctx, wo, wi, uv),
        )
    }

    /// A direction for `wo`: `u_lobe` picks the lobe, `u` the direction within it (both uniform in
    /// `[0, 1)`). `None` when nothing is reflected or transmitted (e.g. `wo` below a one-sided surface).
    #[inline]
    #[must_use]
    pub fn sample<R: Radiance>(
        &self,
        ctx: &BsdfContext,
        wo: Vec3,
        uv: Vec2,
        u_lobe: f32,
        u: Vec2,
        wavelengths: &R::Wavelengths,
    ) -> Option<BsdfSample<R>> {
        // Diffuse, the common case, in line; every other BSDF out of line.
        if let Self::Diffuse(b) = self {
            return b.sample(wo, uv, u, wavelengths);
        }
        self.sample_other(ctx, wo, uv, u_lobe, u, wavelengths)
    }

    /// [`Self::sample`] for every BSDF, out of line.
    #[inline(never)]
    fn sample_other<R: Radiance>(
        &self,
        ctx: &BsdfContext,
        wo: Vec3,
        uv: Vec2,
        u_lobe: f32,
        u: Vec2,
        wavelengths: &R::Wavelengths,
    ) -> Option<BsdfSample<R>> {
        match self {
            Self::Diffuse(b) => b.sample(wo, uv, u, wavelengths),
            Self::Conductor(b) => b.sample(wo, uv, wavelengths),
            Self::RoughConductor(b) => b.sample(wo, uv, u, wavelengths),
            Self::Dielectric(b) => b.sample(ctx, wo, uv, u_lobe, wavelengths),
            Self::RoughDielectric(b) => b.sample(ctx, wo, uv, u_lobe, u, wavelengths),
            Self::ThinDielectric(b) => b.sample(wo, uv, u_lobe, wavelengths),
            Self::Plastic(b) => b.sample(wo, uv, u_lobe, u, wavelengths),
            Self::RoughPlastic(b) => b.sample(wo, uv, u_lobe, u, wavelengths),
            Self::TwoSided(b) => b.sample(ctx, wo, uv, u_lobe, u, wavelengths),
        }
    }

    /// The fraction of light passing straight through the surface, `wi = −wo` (Mitsuba's
    /// `eval_null_transmission`): `(1 − R′)·specular_transmittance` for `thindielectric`, 0 otherwise.
    #[must_use]
    pub fn eval_null_transmission<R: Radiance>(
        &self,
        wo: Vec3,
        uv: Vec2,
        wavelengths: &R::Wavelengths,
    ) -> R {
        match self {
            Self::ThinDielectric(b) => b.eval_null_transmission(wo, uv, wavelengths),
            Self::TwoSided(b) => b.eval_null_transmission(wo, uv, wavelengths),
            _ => R::default(),
        }
    }

    /// Whether any lobe is a Dirac delta.
    #[must_use]
    pub fn has_delta_lobe(&self) -> bool {
        match self {
            Self::Conductor(_)
            | Self::Dielectric(_)
            | Self::ThinDielectric(_)
            | Self::Plastic(_) => true,
            Self::Diffuse(_)
            | Self::RoughConductor(_)
            | Self::RoughDielectric(_)
            | Self::RoughPlastic(_) => false,
            Self::TwoSided(b) => b.front().has_delta_lobe() || b.back().has_delta_lobe(),
        }
    }

    /// Whether every lobe is a Dirac delta ([`Bsdf::eval`] and [`Bsdf::pdf`] are always 0: light sampling
    /// is pointless). In line: only `twosided` recurses, through an out-of-line call.
    #[inline]
    #[must_use]
    pub fn is_purely_delta(&self) -> bool {
        match self {
            Self::Conductor(_) | Self::Dielectric(_) | Self::ThinDielectric(_) => true,
            Self::TwoSided(b) => Self::sides_purely_delta(b),
            _ => false,
        }
    }

    /// [`Self::is_purely_delta`] of both sides of a `twosided`.
    #[inline(never)]
    fn sides_purely_delta(two_sided: &TwoSided) -> bool {
        two_sided.front().is_purely_delta() && two_sided.back().is_purely_delta()
    }

    /// Whether light can pass through the surface.
    #[must_use]
    pub fn has_transmission(&self) -> bool {
        match self {
            Self::Dielectric(_) | Self::RoughDielectric(_) | Self::ThinDielectric(_) => true,
            Self::TwoSided(b) => b.front().has_transmission() || b.back().has_transmission(),
            _ => false,
        }
    }

    /// Mitsuba's `eval_diffuse_reflectance` for viewing direction `wo`: the diffuse reflectance of `diffuse`,
    /// `plastic` and `roughplastic` (the side `wo` is on for `twosided`); for the others
    /// `π·eval(wo, +z)` (0 for delta BSDFs).
    #[must_use]
    pub fn eval_diffuse_reflectance(&self, wo: Vec3, uv: Vec2) -> Rgb {
        match self {
            Self::Diffuse(b) => b.reflectance().eval(uv),
            Self::Plastic(b) => b.parameters().diffuse_reflectance.eval(uv),
            Self::RoughPlastic(b) => b.parameters().plastic.diffuse_reflectance.eval(uv),
            Self::TwoSided(b) => b.eval_diffuse_reflectance(wo, uv),
            _ => {
                self.eval::<Rgb>(&BsdfContext::default(), wo, Vec3::Z, uv, &())
                    * std::f32::consts::PI
            }
        }
    }

    /// The albedo AOV: [`Bsdf::eval_diffuse_reflectance`] seen along the normal (`wo = +z`), so it does not
    /// depend on the view.
    #[must_use]
    pub fn albedo(&self, uv: Vec2) -> Rgb {
        self.eval_diffuse_reflectance(Vec3::Z, uv)
    }

    /// Mitsuba's plugin name.
    #[must_use]
    pub fn kind_name(&self) -> &'static str {
        match self {
            Self::Diffuse(_) => "diffuse",
            Self::Conductor(_) => "conductor",
            Self::RoughConductor(_) => "roughconductor",
            Self::Dielectric(_) => "dielectric",
            Self::RoughDielectric(_) => "roughdielectric",
            Self::ThinDielectric(_) => "thindielectric",
            Self::Plastic(_) => "plastic",
            Self::RoughPlastic(_) => "roughplastic",
            Self::TwoSided(_) => "twosided",
        }
    }
}

/// Mirror of `w` about the local normal `+z`.
#[inline]
pub(crate) fn reflect_local(w: Vec3) -> Vec3 {
    Vec3::new(-w.x, -w.y, w.z)
}

/// Mirror of `w` (pointing away from the surface) about unit normal `m`: `2(w·m)m − w`.
#[inline]
pub(crate) fn reflect_about(w: Vec3, m: Vec3) -> Vec3 {
    crate::materials::fresnel::reflect(-w, m)
}

/// Refraction of `w` (pointing away from the surface) through microfacet normal `m`, with `cos_theta_t` and
/// `eta_ti` from [`crate::materials::fresnel::fresnel_dielectric`]`(w·m, η)` (Mitsuba's `refract`).
#[inline]
pub(crate) fn refract_about(w: Vec3, m: Vec3, cos_theta_t: f32, eta_ti: f32) -> Vec3 {
    m * (w.dot(m) * eta_ti + cos_theta_t) - w * eta_ti
}

/// Checks a pair of indices of refraction (positive and finite) and returns `int_ior/ext_ior`.
pub(crate) fn relative_ior(int_ior: f32, ext_ior: f32) -> Result<f32, BsdfError> {
    if int_ior > 0.0 && ext_ior > 0.0 && int_ior.is_finite() && ext_ior.is_finite() {
        Ok(int_ior / ext_ior)
    } else {
        Err(BsdfError::InvalidIor { int_ior, ext_ior })
    }
}

/// Checks microfacet parameters.
pub(crate) fn check_roughness(parameters: &MicrofacetParameters) -> Result<(), BsdfError> {
    if parameters.is_valid() {
        Ok(())
    } else {
        Err(BsdfError::InvalidRoughness {
            alpha_u: parameters.alpha_u,
            alpha_v: parameters.alpha_v,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::sampling::Pcg32;

    /// One of every variant with white (lossless where the model allows) parameters.
    fn white_bsdfs() -> Vec<(&'static str, Bsdf)> {
        let white = Texture2d::grey(1.0);
        let ggx = |alpha| MicrofacetParameters::isotropic(MicrofacetType::Ggx, alpha);
        let beckmann = |alpha| MicrofacetParameters::isotropic(MicrofacetType::Beckmann, alpha);
        let plastic = PlasticParameters {
            diffuse_reflectance: white.clone(),
            ..Default::default()
        };
        vec![
            ("diffuse", Bsdf::Diffuse(Diffuse::new(white.clone()))),
            (
                "conductor",
                Bsdf::Conductor(Conductor::new(ConductorParameters::default())),
            ),
            (
                "roughconductor",
                Bsdf::RoughConductor(
                    RoughConductor::new(RoughConductorParameters {
                        microfacet: MicrofacetParameters::anisotropic(
                            MicrofacetType::Ggx,
                            0.5,
                            0.1,
                        ),
                        ..Default::default()
                    })
                    .expect("valid"),
                ),
            ),
            (
                "dielectric",
                Bsdf::Dielectric(Dielectric::new(DielectricParameters::default()).expect("valid")),
            ),
            (
                "roughdielectric",
                Bsdf::RoughDielectric(
                    RoughDielectric::new(RoughDielectricParameters {
                        microfacet: beckmann(0.5),
                        ..Default::default()
                    })
                    .expect("valid"),
                ),
            ),
            (
                "thindielectric",
                Bsdf::ThinDielectric(
                    ThinDielectric::new(ThinDielectricParameters::default()).expect("valid"),
                ),
            ),
            (
                "plastic",
                Bsdf::Plastic(Plastic::new(plastic.clone()).expect("valid")),
            ),
            (
                "roughplastic",
                Bsdf::RoughPlastic(Box::new(
                    RoughPlastic::new(RoughPlasticParameters {
                        plastic: PlasticParameters {
                            nonlinear: true,
                            ..plastic
                        },
                        microfacet: ggx(0.3),
                    })
                    .expect("valid"),
                )),
            ),
            (
                "twosided",
                Bsdf::TwoSided(Box::new(
                    TwoSided::new(Bsdf::Diffuse(Diffuse::new(white)), None, false).expect("valid"),
                )),
            ),
        ]
    }

    #[test]
    fn monte_carlo_albedo_is_at_most_one_from_every_angle() {
        let ctx = BsdfContext::new(TransportMode::Importance);
        let mut rng = Pcg32::new(42, 7);
        let n = 20_000;
        for (name, bsdf) in white_bsdfs() {
            for degrees in [0.0f32, 30.0, 60.0, 80.0, 89.0, 100.0, 150.0, 180.0] {
                let theta = degrees.to_radians();
                let wo = Vec3::new(theta.sin(), 0.0, theta.cos());
                let (mut sum, mut sum_squares) = (0.0f64, 0.0f64);
                for _ in 0..n {
                    let (u_lobe, u) = (rng.next_f32(), rng.next_2d());
                    if let Some(s) = bsdf.sample::<Rgb>(&ctx, wo, Vec2::ZERO, u_lobe, u, &()) {
                        let w = f64::from(s.weight.max_component());
                        sum += w;
                        sum_squares += w * w;
                    }
                }
                let mean = sum / f64::from(n);
                let error =
                    ((sum_squares / f64::from(n) - mean * mean).max(0.0) / f64::from(n)).sqrt();
                assert!(
                    mean <= 1.0 + 1e-3 + 4.0 * error,
                    "{name} at {degrees}°: albedo {mean}"
                );
                // Lossless models reflect or transmit everything on the sides where they act.
                let lossless = matches!(name, "dielectric" | "thindielectric")
                    || (matches!(name, "diffuse" | "conductor") && wo.z > 0.0)
                    || name == "twosided" && wo.z.abs() > 1e-6;
                if lossless {
                    assert!(
                        (mean - 1.0).abs() < 1e-4,
                        "{name} at {degrees}°: albedo {mean}"
                    );
                }
                // One-sided models are black from below.
                if matches!(
                    name,
                    "diffuse" | "conductor" | "roughconductor" | "plastic" | "roughplastic"
                ) && wo.z < 0.0
                {
                    assert_eq!(mean, 0.0, "{name} from below");
                }
            }
        }
    }

    #[test]
    fn lobe_flags_albedo_and_names() {
        let expected = [
            ("diffuse", false, false, false, 1.0),
            ("conductor", true, true, false, 0.0),
            ("roughconductor", false, false, false, -1.0),
            ("dielectric", true, true, true, 0.0),
            ("roughdielectric", false, false, true, -1.0),
            ("thindielectric", true, true, true, 0.0),
            ("plastic", true, false, false, 1.0),
            ("roughplastic", false, false, false, 1.0),
            ("twosided", false, false, false, 1.0),
        ];
        for ((name, bsdf), (expected_name, delta, purely, transmits, albedo)) in
            white_bsdfs().into_iter().zip(expected)
        {
            assert_eq!((name, bsdf.kind_name()), (expected_name, expected_name));
            assert_eq!(bsdf.has_delta_lobe(), delta, "{name}");
            assert_eq!(bsdf.is_purely_delta(), purely, "{name}");
            assert_eq!(bsdf.has_transmission(), transmits, "{name}");
            let value = bsdf.albedo(Vec2::ZERO).r;
            if albedo >= 0.0 {
                assert_eq!(value, albedo, "{name}");
            } else {
                // Mitsuba's default: π·eval(+z, +z), finite and positive for rough models.
                assert!(value.is_finite() && value > 0.0, "{name}: {value}");
            }
            // Delta lobes never show in eval/pdf.
            if bsdf.is_purely_delta() {
                let ctx = BsdfContext::default();
                assert_eq!(bsdf.pdf(&ctx, Vec3::Z, Vec3::Z, Vec2::ZERO), 0.0);
                assert!(
                    bsdf.eval::<Rgb>(&ctx, Vec3::Z, -Vec3::Z, Vec2::ZERO, &())
                        .is_black()
                );
            }
        }
    }

    #[test]
    fn invalid_parameters_are_refused() {
        let negative = MicrofacetParameters::isotropic(MicrofacetType::Ggx, -0.1);
        assert!(matches!(
            RoughConductor::new(RoughConductorParameters {
                microfacet: negative,
                ..Default::default()
            }),
            Err(BsdfError::InvalidRoughness { .. })
        ));
        let nan = MicrofacetParameters::isotropic(MicrofacetType::Beckmann, f32::NAN);
        assert!(
            RoughDielectric::new(RoughDielectricParameters {
                microfacet: nan,
                ..Default::default()
            })
            .is_err()
        );
        assert!(
            Plastic::new(PlasticParameters {
                int_ior: 0.0,
                ..Default::default()
            })
            .is_err()
        );
        assert!(
            ThinDielectric::new(ThinDielectricParameters {
                ext_ior: f32::INFINITY,
                ..Default::default()
            })
            .is_err()
        );
        assert_eq!(
            BsdfError::IndexMatched(1.5).to_string(),
            "the interior and exterior indices of refraction of a rough interface must differ (both 1.5)"
        );
    }
}
