//! Mitsuba's `diffuse` (`src/bsdfs/diffuse.cpp`): an ideal Lambertian reflector, `f = reflectance/π` on the
//! front side only, sampled with the cosine-weighted hemisphere.
//!
//! ```xml
//! <bsdf type="diffuse"><rgb name="reflectance" value="0.2, 0.25, 0.7"/></bsdf>
//! ```

use std::f32::consts::FRAC_1_PI;

use glam::{Vec2, Vec3};

use super::BsdfSample;
use super::texture::Texture2d;
use super::warp::{square_to_cosine_hemisphere, square_to_cosine_hemisphere_pdf};
use crate::radiance::Radiance;

/// An ideal diffuse reflector.
#[derive(Clone, Debug, PartialEq)]
pub struct Diffuse {
    reflectance: Texture2d,
}

impl Default for Diffuse {
    /// Mitsuba's default: reflectance 0.5.
    fn default() -> Self {
        Self::new(Texture2d::grey(0.5))
    }
}

impl Diffuse {
    /// A diffuse reflector with hemispherical reflectance `reflectance`.
    #[must_use]
    pub fn new(reflectance: Texture2d) -> Self {
        Self { reflectance }
    }

    /// The `reflectance` parameter.
    #[must_use]
    pub fn reflectance(&self) -> &Texture2d {
        &self.reflectance
    }

    pub(super) fn eval<R: Radiance>(
        &self,
        wo: Vec3,
        wi: Vec3,
        uv: Vec2,
        wavelengths: &R::Wavelengths,
    ) -> R {
        if wo.z > 0.0 && wi.z > 0.0 {
            self.reflectance.eval_radiance::<R>(uv, wavelengths) * (FRAC_1_PI * wi.z)
        } else {
            R::default()
        }
    }

    pub(super) fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        if wo.z > 0.0 && wi.z > 0.0 {
            square_to_cosine_hemisphere_pdf(wi)
        } else {
            0.0
        }
    }

    pub(super) fn sample<R: Radiance>(
        &self,
        wo: Vec3,
        uv: Vec2,
        u: Vec2,
        wavelengths: &R::Wavelengths,
    ) -> Option<BsdfSample<R>> {
        if !(wo.z > 0.0) {
            return None;
        }
        let wi = square_to_cosine_hemisphere(u);
        let pdf = square_to_cosine_hemisphere_pdf(wi);
        if !(pdf > 0.0) {
            return None;
        }
        Some(BsdfSample {
            wi,
            weight: self.reflectance.eval_radiance::<R>(uv, wavelengths),
            pdf,
            delta: false,
            eta: 1.0,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::super::chi_square::{BsdfCase, check_bsdf, check_reciprocity};
    use super::super::{Bsdf, BsdfContext};
    use super::*;
    use crate::radiance::Rgb;

    #[test]
    fn mitsuba_test02_eval_pdf() {
        // test_diffuse.py::test02_eval_pdf: default reflectance 0.5, wo = +z.
        let bsdf = Bsdf::Diffuse(Diffuse::default());
        let ctx = BsdfContext::default();
        for i in 0..20 {
            let theta = i as f32 / 19.0 * std::f32::consts::FRAC_PI_2;
            let wi = Vec3::new(theta.sin(), 0.0, theta.cos());
            let pdf = bsdf.pdf(&ctx, Vec3::Z, wi, Vec2::ZERO);
            let value: Rgb = bsdf.eval(&ctx, Vec3::Z, wi, Vec2::ZERO, &());
            assert!((pdf - wi.z * FRAC_1_PI).abs() < 1e-6);
            assert!((value.r - 0.5 * wi.z * FRAC_1_PI).abs() < 1e-6);
        }
        // One-sided: nothing from below, nothing into the lower hemisphere.
        assert_eq!(bsdf.pdf(&ctx, -Vec3::Z, Vec3::Z, Vec2::ZERO), 0.0);
        assert_eq!(bsdf.pdf(&ctx, Vec3::Z, -Vec3::Z, Vec2::ZERO), 0.0);
        assert!(
            bsdf.sample::<Rgb>(&ctx, -Vec3::Z, Vec2::ZERO, 0.5, Vec2::splat(0.5), &())
                .is_none()
        );
    }

    #[test]
    fn white_diffuse_reflects_everything() {
        let bsdf = Bsdf::Diffuse(Diffuse::new(Texture2d::grey(1.0)));
        for wo in [Vec3::Z, Vec3::new(0.9, 0.1, 0.2).normalize()] {
            for k in 0..64 {
                let u = Vec2::new((k % 8) as f32 / 8.0 + 0.01, (k / 8) as f32 / 8.0 + 0.03);
                let s = bsdf
                    .sample::<Rgb>(&BsdfContext::default(), wo, Vec2::ZERO, 0.0, u, &())
                    .expect("front side");
                assert_eq!(s.weight, Rgb::WHITE);
            }
        }
        assert_eq!(bsdf.albedo(Vec2::ZERO), Rgb::WHITE);
    }

    #[test]
    fn statistical_checks() {
        let bsdf = Bsdf::Diffuse(Diffuse::new(Texture2d::grey(0.8)));
        check_bsdf(&BsdfCase::new("diffuse", &bsdf, Vec3::Z));
        check_bsdf(&BsdfCase::new("diffuse oblique", &bsdf, Vec3::new(0.6, -0.3, 0.2)).seed(1));
        check_reciprocity("diffuse", &bsdf);
    }
}
