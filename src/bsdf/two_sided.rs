//! Mitsuba's `twosided` (`src/bsdfs/twosided.cpp`): makes one-sided reflectance models visible from both
//! sides. Seen from below (`cos θo < 0`) the query is mirrored through the surface (`z ↦ −z` for both
//! directions), given to the back BSDF, and the sampled direction mirrored back. With one nested BSDF the
//! back is the front.
//!
//! ```xml
//! <bsdf type="twosided"><bsdf type="diffuse"/></bsdf>
//! ```

use glam::{Vec2, Vec3};

use super::{Bsdf, BsdfContext, BsdfError, BsdfSample};
use crate::radiance::{Radiance, Rgb};

/// One BSDF per side.
#[derive(Clone, Debug, PartialEq)]
pub struct TwoSided {
    front: Bsdf,
    back: Bsdf,
}

#[inline]
fn flip(v: Vec3) -> Vec3 {
    Vec3::new(v.x, v.y, -v.z)
}

impl TwoSided {
    /// Whether either side's BSDF reads the surface's uv ([`Bsdf::reads_uv`]).
    #[must_use]
    pub fn reads_uv(&self) -> bool {
        self.front.reads_uv() || self.back.reads_uv()
    }

    /// Whether either side's BSDF is anisotropic ([`Bsdf::is_anisotropic`]).
    #[inline(never)]
    #[must_use]
    pub fn is_anisotropic(&self) -> bool {
        self.front.is_anisotropic() || self.back.is_anisotropic()
    }

    /// `front` on the side of the normal, `back` (or `front` again) on the other.
    ///
    /// # Errors
    /// [`BsdfError::TransmissiveTwoSided`] when a nested BSDF transmits and `allow_transmission` is false
    /// (Mitsuba's check).
    pub fn new(
        front: Bsdf,
        back: Option<Bsdf>,
        allow_transmission: bool,
    ) -> Result<Self, BsdfError> {
        let back = back.unwrap_or_else(|| front.clone());
        for b in [&front, &back] {
            if b.has_transmission() && !allow_transmission {
                return Err(BsdfError::TransmissiveTwoSided(b.kind_name()));
            }
        }
        Ok(Self { front, back })
    }

    /// The BSDF seen from the side of the normal.
    #[must_use]
    pub fn front(&self) -> &Bsdf {
        &self.front
    }

    /// The BSDF seen from the other side.
    #[must_use]
    pub fn back(&self) -> &Bsdf {
        &self.back
    }

    pub(super) fn eval<R: Radiance>(
        &self,
        ctx: &BsdfContext,
        wo: Vec3,
        wi: Vec3,
        uv: Vec2,
        wavelengths: &R::Wavelengths,
    ) -> R {
        if wo.z > 0.0 {
            self.front.eval(ctx, wo, wi, uv, wavelengths)
        } else if wo.z < 0.0 {
            self.back.eval(ctx, flip(wo), flip(wi), uv, wavelengths)
        } else {
            R::default()
        }
    }

    pub(super) fn pdf(&self, ctx: &BsdfContext, wo: Vec3, wi: Vec3, uv: Vec2) -> f32 {
        if wo.z > 0.0 {
            self.front.pdf(ctx, wo, wi, uv)
        } else if wo.z < 0.0 {
            self.back.pdf(ctx, flip(wo), flip(wi), uv)
        } else {
            0.0
        }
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
        if wo.z > 0.0 {
            self.front.sample(ctx, wo, uv, u_lobe, u, wavelengths)
        } else if wo.z < 0.0 {
            let mut s = self
                .back
                .sample(ctx, flip(wo), uv, u_lobe, u, wavelengths)?;
            s.wi = flip(s.wi);
            Some(s)
        } else {
            None
        }
    }

    pub(super) fn eval_null_transmission<R: Radiance>(
        &self,
        wo: Vec3,
        uv: Vec2,
        wavelengths: &R::Wavelengths,
    ) -> R {
        if wo.z > 0.0 {
            self.front.eval_null_transmission(wo, uv, wavelengths)
        } else if wo.z < 0.0 {
            self.back.eval_null_transmission(flip(wo), uv, wavelengths)
        } else {
            R::default()
        }
    }

    pub(super) fn eval_diffuse_reflectance(&self, wo: Vec3, uv: Vec2) -> Rgb {
        if wo.z > 0.0 {
            self.front.eval_diffuse_reflectance(wo, uv)
        } else if wo.z < 0.0 {
            self.back.eval_diffuse_reflectance(flip(wo), uv)
        } else {
            Rgb::BLACK
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::chi_square::{BsdfCase, check_bsdf, check_reciprocity};
    use super::super::conductor::{RoughConductor, RoughConductorParameters};
    use super::super::dielectric::{Dielectric, DielectricParameters};
    use super::super::diffuse::Diffuse;
    use super::super::microfacet::{MicrofacetParameters, MicrofacetType};
    use super::super::texture::Texture2d;
    use super::*;

    fn diffuse(value: f32) -> Bsdf {
        Bsdf::Diffuse(Diffuse::new(Texture2d::grey(value)))
    }

    #[test]
    fn mitsuba_test02_pdf_and_test03_sample_eval_pdf() {
        let ctx = BsdfContext::default();
        let single = Bsdf::TwoSided(Box::new(
            TwoSided::new(Bsdf::Diffuse(Diffuse::default()), None, false).expect("valid"),
        ));
        assert!(
            (single.pdf(&ctx, Vec3::Z, Vec3::Z, Vec2::ZERO) - std::f32::consts::FRAC_1_PI).abs()
                < 1e-6
        );
        assert_eq!(single.pdf(&ctx, Vec3::Z, -Vec3::Z, Vec2::ZERO), 0.0);
        // Two different sides: 0.1 in front, 0.9 behind; samples stay on the side of wo.
        let bsdf = Bsdf::TwoSided(Box::new(
            TwoSided::new(diffuse(0.1), Some(diffuse(0.9)), false).expect("valid"),
        ));
        let n = 5;
        for i in 0..n {
            for j in 0..n {
                // Mitsuba's square_to_uniform_sphere on a 5×5 grid.
                let (u, v) = (i as f32 / (n - 1) as f32, j as f32 / (n - 1) as f32);
                let z = 1.0 - 2.0 * v;
                let r = (1.0 - z * z).max(0.0).sqrt();
                let phi = 2.0 * std::f32::consts::PI * u;
                let wo = Vec3::new(r * phi.cos(), r * phi.sin(), z);
                if z == 0.0 {
                    // Exactly in the surface: neither side, nothing.
                    assert_eq!(bsdf.eval_diffuse_reflectance(wo, Vec2::ZERO), Rgb::BLACK);
                    continue;
                }
                let expected = if z > 0.0 { 0.1 } else { 0.9 };
                for x in 0..n {
                    for y in 0..n {
                        let sample_u =
                            Vec2::new(x as f32 / (n - 1) as f32, y as f32 / (n - 1) as f32);
                        let Some(s) = bsdf.sample::<Rgb>(&ctx, wo, Vec2::ZERO, 0.5, sample_u, &())
                        else {
                            continue;
                        };
                        assert!(s.wi.z * wo.z > 0.0);
                        assert!((s.weight.r - expected).abs() < 1e-6);
                        let value: Rgb = bsdf.eval(&ctx, wo, s.wi, Vec2::ZERO, &());
                        let pdf = bsdf.pdf(&ctx, wo, s.wi, Vec2::ZERO);
                        assert!((s.pdf - pdf).abs() < 1e-5);
                        assert!((value.r - s.weight.r * pdf).abs() < 1e-5);
                    }
                }
                assert!((bsdf.eval_diffuse_reflectance(wo, Vec2::ZERO).r - expected).abs() < 1e-6);
            }
        }
    }

    #[test]
    fn two_sided_statistics_from_below() {
        let rough = Bsdf::RoughConductor(
            RoughConductor::new(RoughConductorParameters {
                microfacet: MicrofacetParameters::isotropic(MicrofacetType::Ggx, 0.3),
                ..Default::default()
            })
            .expect("valid"),
        );
        let bsdf = Bsdf::TwoSided(Box::new(
            TwoSided::new(diffuse(0.5), Some(rough), false).expect("valid"),
        ));
        check_bsdf(&BsdfCase::new(
            "twosided diffuse/roughconductor from below",
            &bsdf,
            Vec3::new(0.5, -0.3, -0.6),
        ));
        check_reciprocity("twosided", &bsdf);
    }

    #[test]
    fn transmission_is_refused_unless_allowed() {
        let glass =
            Bsdf::Dielectric(Dielectric::new(DielectricParameters::default()).expect("valid"));
        assert_eq!(
            TwoSided::new(glass.clone(), None, false),
            Err(BsdfError::TransmissiveTwoSided("dielectric"))
        );
        assert!(TwoSided::new(glass, None, true).is_ok());
    }
}
