//! Mitsuba's `thindielectric` (`src/bsdfs/thindielectric.cpp`): an infinitely thin slab of dielectric
//! (a window pane, a bubble) that reflects specularly and lets light through without bending it.
//! Inter-reflections inside the slab are summed in closed form: with `R` the single-interface Fresnel
//! reflectance, the slab reflects `R′ = R + T²R/(1 − R²) = 2R/(1 + R)` and transmits `1 − R′`.
//!
//! ```xml
//! <bsdf type="thindielectric"><string name="int_ior" value="bk7"/></bsdf>
//! ```

use glam::{Vec2, Vec3};

use super::ior::{AIR, BK7};
use super::texture::Texture2d;
use super::{BsdfError, BsdfSample, reflect_local, relative_ior};
use crate::materials::fresnel::fresnel_dielectric;
use crate::radiance::Radiance;

/// Parameters of `thindielectric`, with Mitsuba's names and defaults (BK7 in air).
#[derive(Clone, Debug, PartialEq)]
pub struct ThinDielectricParameters {
    /// Index of refraction of the slab (default 1.5046, `bk7`).
    pub int_ior: f32,
    /// Index of refraction around it (default 1.000277, `air`).
    pub ext_ior: f32,
    /// Factor on reflection (default 1).
    pub specular_reflectance: Texture2d,
    /// Factor on transmission (default 1).
    pub specular_transmittance: Texture2d,
}

impl Default for ThinDielectricParameters {
    fn default() -> Self {
        Self {
            int_ior: BK7,
            ext_ior: AIR,
            specular_reflectance: Texture2d::default(),
            specular_transmittance: Texture2d::default(),
        }
    }
}

/// A thin dielectric slab: delta reflection and straight-through (null) transmission.
#[derive(Clone, Debug, PartialEq)]
pub struct ThinDielectric {
    parameters: ThinDielectricParameters,
    eta: f32,
}

impl ThinDielectric {
    /// A thin dielectric.
    ///
    /// # Errors
    /// [`BsdfError::InvalidIor`] unless both indices are finite and positive.
    pub fn new(parameters: ThinDielectricParameters) -> Result<Self, BsdfError> {
        let eta = relative_ior(parameters.int_ior, parameters.ext_ior)?;
        Ok(Self { parameters, eta })
    }

    /// The parameters.
    #[must_use]
    pub fn parameters(&self) -> &ThinDielectricParameters {
        &self.parameters
    }

    /// The slab's reflectance `2R/(1 + R)` at `cos_theta`.
    fn slab_reflectance(&self, cos_theta: f32) -> f32 {
        let r = fresnel_dielectric(cos_theta.abs(), self.eta).reflectance;
        r * 2.0 / (1.0 + r)
    }

    pub(super) fn sample<R: Radiance>(
        &self,
        wo: Vec3,
        uv: Vec2,
        u_lobe: f32,
        wavelengths: &R::Wavelengths,
    ) -> Option<BsdfSample<R>> {
        let r = self.slab_reflectance(wo.z);
        let t = 1.0 - r;
        let p = &self.parameters;
        let (wi, pdf, factor) = if u_lobe <= r {
            (reflect_local(wo), r, &p.specular_reflectance)
        } else {
            (-wo, t, &p.specular_transmittance)
        };
        if !(pdf > 0.0) {
            return None;
        }
        Some(BsdfSample {
            wi,
            weight: factor.eval_radiance::<R>(uv, wavelengths),
            pdf,
            delta: true,
            eta: 1.0,
        })
    }

    pub(super) fn eval_null_transmission<R: Radiance>(
        &self,
        wo: Vec3,
        uv: Vec2,
        wavelengths: &R::Wavelengths,
    ) -> R {
        let t = 1.0 - self.slab_reflectance(wo.z);
        self.parameters
            .specular_transmittance
            .eval_radiance::<R>(uv, wavelengths)
            * t
    }
}

#[cfg(test)]
mod tests {
    use super::super::chi_square::{chi_square_survival, pearson};
    use super::super::{Bsdf, BsdfContext};
    use super::*;
    use crate::radiance::Rgb;

    #[test]
    fn slab_sums_inter_reflections_and_passes_straight_through() {
        let thin = ThinDielectric::new(ThinDielectricParameters {
            int_ior: 1.5,
            ext_ior: 1.0,
            ..Default::default()
        })
        .expect("valid");
        let bsdf = Bsdf::ThinDielectric(thin);
        let ctx = BsdfContext::default();
        // Normal incidence: R = 0.04, R′ = 0.08/1.04 = 0.076923…
        let r = bsdf
            .sample::<Rgb>(&ctx, Vec3::Z, Vec2::ZERO, 0.0, Vec2::ZERO, &())
            .expect("reflection");
        assert!((r.pdf - 0.08 / 1.04).abs() < 1e-6 && r.wi == Vec3::Z && r.weight == Rgb::WHITE);
        let wo = Vec3::new(0.6, 0.0, -0.8);
        let t = bsdf
            .sample::<Rgb>(&ctx, wo, Vec2::ZERO, 0.99, Vec2::ZERO, &())
            .expect("transmission");
        assert_eq!((t.wi, t.eta), (-wo, 1.0));
        // The same R′ from both sides; null transmission is 1 − R′.
        let rho = 2.0 * fresnel_dielectric(0.8, 1.5).reflectance
            / (1.0 + fresnel_dielectric(0.8, 1.5).reflectance);
        assert!((t.pdf - (1.0 - rho)).abs() < 1e-6);
        let null: Rgb = bsdf.eval_null_transmission(wo, Vec2::ZERO, &());
        assert!((null.r - (1.0 - rho)).abs() < 1e-6);
        assert!(bsdf.is_purely_delta() && bsdf.has_transmission());
        assert_eq!(bsdf.pdf(&ctx, wo, -wo, Vec2::ZERO), 0.0);
        // Lobe frequencies follow R′.
        let mut rng = crate::math::sampling::Pcg32::new(2, 3);
        let n = 100_000;
        let mut reflected = 0.0;
        for _ in 0..n {
            let s = bsdf
                .sample::<Rgb>(&ctx, wo, Vec2::ZERO, rng.next_f32(), Vec2::ZERO, &())
                .expect("sample");
            reflected += f64::from(u8::from(s.wi.z * wo.z > 0.0));
        }
        let expected = f64::from(rho) * n as f64;
        let (statistic, dof) = pearson(
            &[reflected, n as f64 - reflected],
            &[expected, n as f64 - expected],
            5.0,
        );
        assert!(
            chi_square_survival(dof, statistic) > 1e-3,
            "{reflected} vs {expected}"
        );
    }
}
