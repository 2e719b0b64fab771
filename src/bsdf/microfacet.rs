//! Beckmann and GGX (Trowbridge–Reitz) microfacet distributions exactly as Mitsuba 3 defines them
//! (`include/mitsuba/render/microfacet.h`): the distribution `D`, Smith's separable shadowing–masking
//! `G1`/`G`, sampling of all normals (`D·cos θm`) or of visible normals, and the matching density.
//!
//! - Walter et al. 2007, "Microfacet Models for Refraction through Rough Surfaces" (D, G1, Jacobians);
//! - Heitz 2018, "Sampling the GGX Distribution of Visible Normals" (GGX visible normals);
//! - Jakob 2014, "An Improved Visible Normal Sampling Routine for the Beckmann Distribution" (Beckmann
//!   visible normals by a Newton inversion in the erf domain).
//!
//! Directions are in the local shading frame; `wi` here is the direction the normals are seen from (the
//! direction toward the viewer in a BSDF query).

use std::f32::consts::PI;

use glam::{Vec2, Vec3};

use super::warp::square_to_uniform_disk_concentric;

/// `1/√π`.
const INV_SQRT_PI: f32 = 0.564_189_6;

/// Which normal distribution.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum MicrofacetType {
    /// Beckmann: Gaussian random surfaces (Mitsuba's default).
    #[default]
    Beckmann,
    /// GGX / Trowbridge–Reitz: long tails.
    Ggx,
}

impl MicrofacetType {
    /// From Mitsuba's `distribution` string (`beckmann`, `ggx`; case-insensitive).
    #[must_use]
    pub fn from_name(name: &str) -> Option<Self> {
        match name.to_ascii_lowercase().as_str() {
            "beckmann" => Some(Self::Beckmann),
            "ggx" => Some(Self::Ggx),
            _ => None,
        }
    }
}

/// The microfacet parameters of the rough BSDFs, named as in Mitsuba: `distribution`, `alpha` (or
/// `alpha_u`/`alpha_v` for anisotropic roughness along the shading frame's `s` and `t`) and
/// `sample_visible`. The default is Mitsuba's: Beckmann, α = 0.1, visible-normal sampling.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MicrofacetParameters {
    /// Which normal distribution.
    pub distribution: MicrofacetType,
    /// Roughness along the tangent `s` (local `x`).
    pub alpha_u: f32,
    /// Roughness along the bitangent `t` (local `y`).
    pub alpha_v: f32,
    /// Sample the distribution of visible normals (Mitsuba's default) rather than `D·cos θm`.
    pub sample_visible: bool,
}

impl Default for MicrofacetParameters {
    fn default() -> Self {
        Self {
            distribution: MicrofacetType::Beckmann,
            alpha_u: 0.1,
            alpha_v: 0.1,
            sample_visible: true,
        }
    }
}

impl MicrofacetParameters {
    /// Isotropic roughness `alpha` with visible-normal sampling.
    #[must_use]
    pub fn isotropic(distribution: MicrofacetType, alpha: f32) -> Self {
        Self {
            distribution,
            alpha_u: alpha,
            alpha_v: alpha,
            sample_visible: true,
        }
    }

    /// Anisotropic roughness with visible-normal sampling.
    #[must_use]
    pub fn anisotropic(distribution: MicrofacetType, alpha_u: f32, alpha_v: f32) -> Self {
        Self {
            distribution,
            alpha_u,
            alpha_v,
            sample_visible: true,
        }
    }

    /// Whether the roughness differs along the shading frame's two tangents.
    #[must_use]
    pub fn is_anisotropic(&self) -> bool {
        self.alpha_u != self.alpha_v
    }

    /// The distribution these parameters describe (roughness clamped to [`MIN_ALPHA`]).
    #[inline]
    #[must_use]
    pub fn distribution(&self) -> MicrofacetDistribution {
        MicrofacetDistribution::new(
            self.distribution,
            self.alpha_u,
            self.alpha_v,
            self.sample_visible,
        )
    }

    /// Whether both roughnesses are finite and non-negative.
    #[must_use]
    pub fn is_valid(&self) -> bool {
        self.alpha_u.is_finite()
            && self.alpha_v.is_finite()
            && self.alpha_u >= 0.0
            && self.alpha_v >= 0.0
    }
}

/// A microfacet distribution with roughness `alpha_u` along the local `x` (tangent) axis and `alpha_v`
/// along `y`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MicrofacetDistribution {
    kind: MicrofacetType,
    alpha_u: f32,
    alpha_v: f32,
    sample_visible: bool,
}

/// Smallest roughness; Mitsuba clamps to it (`configure()`), and smooth models should be used below.
pub const MIN_ALPHA: f32 = 1e-4;

impl MicrofacetDistribution {
    /// A distribution; roughness is clamped to at least [`MIN_ALPHA`] as in Mitsuba.
    #[inline]
    #[must_use]
    pub fn new(kind: MicrofacetType, alpha_u: f32, alpha_v: f32, sample_visible: bool) -> Self {
        Self {
            kind,
            alpha_u: alpha_u.max(MIN_ALPHA),
            alpha_v: alpha_v.max(MIN_ALPHA),
            sample_visible,
        }
    }

    /// The distribution type.
    #[inline]
    #[must_use]
    pub fn kind(&self) -> MicrofacetType {
        self.kind
    }

    /// Roughness along the tangent.
    #[inline]
    #[must_use]
    pub fn alpha_u(&self) -> f32 {
        self.alpha_u
    }

    /// Roughness along the bitangent.
    #[inline]
    #[must_use]
    pub fn alpha_v(&self) -> f32 {
        self.alpha_v
    }

    /// Whether [`MicrofacetDistribution::sample`] draws visible normals.
    #[inline]
    #[must_use]
    pub fn sample_visible(&self) -> bool {
        self.sample_visible
    }

    /// Whether `alpha_u == alpha_v`.
    #[inline]
    #[must_use]
    pub fn is_isotropic(&self) -> bool {
        self.alpha_u == self.alpha_v
    }

    /// Both roughnesses multiplied by `factor` (Walter's sampling trick in the rough dielectric).
    #[inline]
    #[must_use]
    pub fn scaled(mut self, factor: f32) -> Self {
        self.alpha_u *= factor;
        self.alpha_v *= factor;
        self
    }

    /// The distribution of normals `D(m)`; 0 where `D·cos θm ≤ 10⁻²⁰` (Mitsuba's guard).
    #[inline]
    #[must_use]
    pub fn eval(&self, m: Vec3) -> f32 {
        let alpha_uv = self.alpha_u * self.alpha_v;
        let cos_theta = m.z;
        let cos_theta_2 = cos_theta * cos_theta;
        let x = m.x / self.alpha_u;
        let y = m.y / self.alpha_v;
        let result = match self.kind {
            MicrofacetType::Beckmann => {
                (-(x * x + y * y) / cos_theta_2).exp() / (PI * alpha_uv * cos_theta_2 * cos_theta_2)
            }
            MicrofacetType::Ggx => {
                let d = x * x + y * y + m.z * m.z;
                1.0 / (PI * alpha_uv * d * d)
            }
        };
        // NaN (cos θm = 0 in Beckmann) fails the comparison too.
        if result * cos_theta > 1e-20 {
            result
        } else {
            0.0
        }
    }

    /// Solid-angle density of the normals [`MicrofacetDistribution::sample`] draws for direction `wi`:
    /// `D(m)·G1(wi, m)·|wi·m|/cos θi` for visible normals, `D(m)·cos θm` otherwise.
    #[inline]
    #[must_use]
    pub fn pdf(&self, wi: Vec3, m: Vec3) -> f32 {
        let d = self.eval(m);
        if self.sample_visible {
            d * self.smith_g1(wi, m) * wi.dot(m).abs() / wi.z
        } else {
            d * m.z
        }
    }

    /// A normal drawn for direction `wi` (which must be on the `+z` side when sampling visible normals)
    /// from `u ∈ [0, 1)²`, with its density.
    #[must_use]
    pub fn sample(&self, wi: Vec3, u: Vec2) -> (Vec3, f32) {
        if self.sample_visible {
            self.sample_visible_normal(wi, u)
        } else {
            self.sample_all_normals(u)
        }
    }

    fn sample_all_normals(&self, u: Vec2) -> (Vec3, f32) {
        // Azimuth (the same for both distributions).
        let (sin_phi, cos_phi, alpha_2) = if self.is_isotropic() {
            let (sin_phi, cos_phi) = (2.0 * PI * u.y).sin_cos();
            (sin_phi, cos_phi, self.alpha_u * self.alpha_u)
        } else {
            let ratio = self.alpha_v / self.alpha_u;
            let tmp = ratio * (2.0 * PI * u.y).tan();
            let cos_phi = mulsign(1.0 / (tmp * tmp + 1.0).sqrt(), (u.y - 0.5).abs() - 0.25);
            let sin_phi = cos_phi * tmp;
            let alpha_2 =
                1.0 / ((cos_phi / self.alpha_u).powi(2) + (sin_phi / self.alpha_v).powi(2));
            (sin_phi, cos_phi, alpha_2)
        };
        // Elevation.
        let (cos_theta, pdf) = match self.kind {
            MicrofacetType::Beckmann => {
                let cos_theta = 1.0 / (1.0 - alpha_2 * (1.0 - u.x).ln()).sqrt();
                let cos_theta_3 = (cos_theta * cos_theta * cos_theta).max(1e-20);
                let pdf = (1.0 - u.x) / (PI * self.alpha_u * self.alpha_v * cos_theta_3);
                (cos_theta, pdf)
            }
            MicrofacetType::Ggx => {
                let tan_theta_m_2 = alpha_2 * u.x / (1.0 - u.x);
                let cos_theta = 1.0 / (1.0 + tan_theta_m_2).sqrt();
                let temp = 1.0 + tan_theta_m_2 / alpha_2;
                let cos_theta_3 = (cos_theta * cos_theta * cos_theta).max(1e-20);
                let pdf = 1.0 / (PI * self.alpha_u * self.alpha_v * cos_theta_3 * temp * temp);
                (cos_theta, pdf)
            }
        };
        let sin_theta = (1.0 - cos_theta * cos_theta).max(0.0).sqrt();
        (
            Vec3::new(cos_phi * sin_theta, sin_phi * sin_theta, cos_theta),
            pdf,
        )
    }

    fn sample_visible_normal(&self, wi: Vec3, u: Vec2) -> (Vec3, f32) {
        // 1. Stretch wi to the configuration with unit roughness.
        let wi_p = Vec3::new(self.alpha_u * wi.x, self.alpha_v * wi.y, wi.z).normalize();
        let (sin_phi, cos_phi) = sincos_phi(wi_p);
        // 2. Sample the slopes of the unit-roughness distribution seen from wi_p.
        let slope = self.sample_visible_11(wi_p.z, u);
        // 3. Rotate back and unstretch.
        let slope = Vec2::new(
            (cos_phi * slope.x - sin_phi * slope.y) * self.alpha_u,
            (sin_phi * slope.x + cos_phi * slope.y) * self.alpha_v,
        );
        // 4. The normal and its density.
        let m = Vec3::new(-slope.x, -slope.y, 1.0).normalize();
        let pdf = self.eval(m) * self.smith_g1(wi, m) * wi.dot(m).abs() / wi.z;
        (m, pdf)
    }

    /// Smith's separable shadowing–masking `G1(wi, m)·G1(wo, m)`.
    #[inline]
    #[must_use]
    pub fn g(&self, wi: Vec3, wo: Vec3, m: Vec3) -> f32 {
        self.smith_g1(wi, m) * self.smith_g1(wo, m)
    }

    /// Smith's shadowing–masking for one direction `v`: exact for GGX, Walter's rational approximation
    /// (< 0.35 % error) for Beckmann; 1 at normal incidence, 0 when `v` sees the back of `m`.
    #[inline]
    #[must_use]
    pub fn smith_g1(&self, v: Vec3, m: Vec3) -> f32 {
        if v.dot(m) * v.z <= 0.0 {
            return 0.0;
        }
        let xy_alpha_2 = (self.alpha_u * v.x).powi(2) + (self.alpha_v * v.y).powi(2);
        if xy_alpha_2 == 0.0 {
            return 1.0;
        }
        let tan_theta_alpha_2 = xy_alpha_2 / (v.z * v.z);
        match self.kind {
            MicrofacetType::Beckmann => {
                let a = 1.0 / tan_theta_alpha_2.sqrt();
                if a >= 1.6 {
                    1.0
                } else {
                    let a_2 = a * a;
                    (3.535 * a + 2.181 * a_2) / (1.0 + 2.276 * a + 2.577 * a_2)
                }
            }
            MicrofacetType::Ggx => 2.0 / (1.0 + (1.0 + tan_theta_alpha_2).sqrt()),
        }
    }

    /// Slopes of visible normals for the unit-roughness distribution seen at `cos_theta_i`.
    fn sample_visible_11(&self, cos_theta_i: f32, u: Vec2) -> Vec2 {
        match self.kind {
            MicrofacetType::Beckmann => {
                // Jakob 2014: a numerical inversion (three Newton steps in the erf domain) that stays
                // continuous in u, unlike the original routine.
                let tan_theta_i = (1.0 - cos_theta_i * cos_theta_i).max(0.0).sqrt() / cos_theta_i;
                let cot_theta_i = 1.0 / tan_theta_i;
                let maxval = erf(cot_theta_i);
                let u = u.clamp(Vec2::splat(1e-6), Vec2::splat(1.0 - 1e-6));
                // Initial guess: the analytic solution for θi = π/2, the most nonlinear case.
                let mut x = maxval - (maxval + 1.0) * erf((-u.x.ln()).sqrt());
                // Normalisation of the CDF.
                let target = u.x
                    * (1.0
                        + maxval
                        + INV_SQRT_PI * tan_theta_i * (-cot_theta_i * cot_theta_i).exp());
                for _ in 0..3 {
                    let slope = erfinv(x);
                    let value =
                        1.0 + x + INV_SQRT_PI * tan_theta_i * (-slope * slope).exp() - target;
                    let derivative = 1.0 - slope * tan_theta_i;
                    x -= value / derivative;
                }
                Vec2::new(erfinv(x), erfinv(2.0 * u.y - 1.0))
            }
            MicrofacetType::Ggx => {
                // Heitz 2018: a point on the disk, squashed onto the visible half, projected to the
                // hemisphere.
                let mut p = square_to_uniform_disk_concentric(u);
                let s = 0.5 * (1.0 + cos_theta_i);
                let h = (1.0 - p.x * p.x).max(0.0).sqrt();
                p.y = h * (1.0 - s) + p.y * s;
                let (x, y) = (p.x, p.y);
                let z = (1.0 - p.length_squared()).max(0.0).sqrt();
                let sin_theta_i = (1.0 - cos_theta_i * cos_theta_i).max(0.0).sqrt();
                let norm = 1.0 / (sin_theta_i * y + cos_theta_i * z);
                Vec2::new((cos_theta_i * y - sin_theta_i * z) * norm, x * norm)
            }
        }
    }
}

/// `x` with the sign of `y` applied (`x·sign(y)`, sign bit of `y`; Dr.Jit's `mulsign`).
#[inline]
pub(crate) fn mulsign(x: f32, y: f32) -> f32 {
    if y.is_sign_negative() { -x } else { x }
}

/// Sine and cosine of the azimuth of unit vector `v`; `(0, 1)` at the poles (Mitsuba's `sincos_phi`).
#[inline]
fn sincos_phi(v: Vec3) -> (f32, f32) {
    let sin_theta_2 = 1.0 - v.z * v.z;
    if sin_theta_2.abs() <= 4.0 * (f32::EPSILON * 0.5) {
        return (0.0, 1.0);
    }
    let inv_sin_theta = 1.0 / sin_theta_2.sqrt();
    (
        (v.y * inv_sin_theta).clamp(-1.0, 1.0),
        (v.x * inv_sin_theta).clamp(-1.0, 1.0),
    )
}

/// The error function, from the complementary error function's Chebyshev-fitted form (Press et al.,
/// Numerical Recipes, `erfcc`: relative error of `erfc` below 1.2·10⁻⁷, absolute error of `erf` below
/// 2.4·10⁻⁷).
#[must_use]
fn erf(x: f32) -> f32 {
    let z = x.abs();
    let t = 1.0 / (1.0 + 0.5 * z);
    let poly = -1.265_512_2
        + t * (1.000_023_7
            + t * (0.374_091_96
                + t * (0.096_784_18
                    + t * (-0.186_288_06
                        + t * (0.278_868_07
                            + t * (-1.135_204
                                + t * (1.488_515_9 + t * (-0.822_152_2 + t * 0.170_872_77))))))));
    let erfc = t * (-z * z + poly).exp();
    if x >= 0.0 { 1.0 - erfc } else { erfc - 1.0 }
}

/// The inverse error function on `(−1, 1)`: Giles 2010, "Approximating the erfinv function" (the
/// single-precision polynomials, relative error about 4·10⁻⁷).
#[must_use]
fn erfinv(x: f32) -> f32 {
    let mut w = -((1.0 - x) * (1.0 + x)).ln();
    let p = if w < 5.0 {
        w -= 2.5;
        let mut p = 2.810_226_4e-08;
        p = 3.432_739_4e-07 + p * w;
        p = -3.523_387_7e-06 + p * w;
        p = -4.391_506_5e-06 + p * w;
        p = 0.000_218_580_87 + p * w;
        p = -0.001_253_725 + p * w;
        p = -0.004_177_681_6 + p * w;
        p = 0.246_640_73 + p * w;
        1.501_409_4 + p * w
    } else {
        w = w.sqrt() - 3.0;
        let mut p = -0.000_200_214_26;
        p = 0.000_100_950_56 + p * w;
        p = 0.001_349_343_2 + p * w;
        p = -0.003_673_428_4 + p * w;
        p = 0.005_739_507_7 + p * w;
        p = -0.007_622_461 + p * w;
        p = 0.009_438_870_5 + p * w;
        p = 1.001_674 + p * w;
        2.832_976_8 + p * w
    };
    p * x
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::sampling::Pcg32;

    const KINDS: [MicrofacetType; 2] = [MicrofacetType::Beckmann, MicrofacetType::Ggx];

    #[test]
    #[allow(clippy::excessive_precision)]
    fn erf_and_erfinv_match_reference_values_and_invert_each_other() {
        for (x, expected) in [
            (0.1f32, 0.112_462_916_018_284_9f64),
            (0.5, 0.520_499_877_813_046_5),
            (1.0, 0.842_700_792_949_714_9),
            (2.0, 0.995_322_265_018_952_7),
            (3.0, 0.999_977_909_503_001_4),
            (-0.7, -0.677_801_193_837_418_5),
        ] {
            assert!((f64::from(erf(x)) - expected).abs() < 3e-7, "erf({x})");
        }
        for i in -99..=99 {
            let y = i as f32 / 100.0;
            let x = erfinv(y);
            assert!((erf(x) - y).abs() < 1e-6, "erfinv({y}) = {x}");
        }
    }

    /// Hemisphere integral over a (θ, φ) midpoint grid fine enough for α ≥ 0.1.
    fn integrate_hemisphere(f: impl Fn(Vec3) -> f64) -> f64 {
        let (n_theta, n_phi) = (512, 192);
        let mut sum = 0.0;
        for i in 0..n_theta {
            let theta = (i as f64 + 0.5) / n_theta as f64 * std::f64::consts::FRAC_PI_2;
            for j in 0..n_phi {
                let phi = (j as f64 + 0.5) / n_phi as f64 * std::f64::consts::TAU;
                let m = Vec3::new(
                    (theta.sin() * phi.cos()) as f32,
                    (theta.sin() * phi.sin()) as f32,
                    theta.cos() as f32,
                );
                sum += f(m) * theta.sin();
            }
        }
        sum * std::f64::consts::FRAC_PI_2 / n_theta as f64 * std::f64::consts::TAU / n_phi as f64
    }

    #[test]
    fn projected_area_is_one_and_visible_normals_integrate_to_cos_theta() {
        for kind in KINDS {
            for (au, av) in [(0.1, 0.1), (0.5, 0.5), (0.2, 0.5)] {
                let distr = MicrofacetDistribution::new(kind, au, av, true);
                let area = integrate_hemisphere(|m| f64::from(distr.eval(m) * m.z));
                assert!(
                    (area - 1.0).abs() < 2e-3,
                    "{kind:?} {au} {av}: ∫D cos = {area}"
                );
                // ∫ D(m)·G1(v, m)·max(0, v·m) dm = cos θv, exactly for GGX, to Walter's 0.35 % for Beckmann.
                let v = Vec3::new(0.6, 0.3, 0.5).normalize();
                let visible = integrate_hemisphere(|m| {
                    f64::from(distr.eval(m) * distr.smith_g1(v, m) * v.dot(m).max(0.0))
                });
                let tolerance = if kind == MicrofacetType::Ggx {
                    3e-3
                } else {
                    6e-3
                };
                assert!(
                    (visible / f64::from(v.z) - 1.0).abs() < tolerance,
                    "{kind:?} {au} {av}: {visible} vs {}",
                    v.z
                );
            }
        }
    }

    #[test]
    fn sampled_normal_densities_match_pdf() {
        let mut rng = Pcg32::new(7, 0);
        for kind in KINDS {
            for visible in [false, true] {
                for (au, av) in [(0.1, 0.1), (0.5, 0.5), (0.2, 0.05)] {
                    let distr = MicrofacetDistribution::new(kind, au, av, visible);
                    let wi = Vec3::new(0.4, -0.3, 0.7).normalize();
                    for _ in 0..2000 {
                        let (m, pdf) = distr.sample(wi, rng.next_2d());
                        assert!((m.length() - 1.0).abs() < 1e-4 && m.z > 0.0, "{m}");
                        let expected = distr.pdf(wi, m);
                        assert!(
                            (pdf - expected).abs() <= 1e-3 * expected.max(1e-3),
                            "{kind:?} visible={visible}: {pdf} vs {expected}"
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn smith_g1_limits() {
        let v = Vec3::new(0.8, 0.0, 0.6);
        for kind in KINDS {
            let distr = MicrofacetDistribution::new(kind, 0.8, 0.8, true);
            assert_eq!(distr.smith_g1(Vec3::Z, Vec3::Z), 1.0);
            assert_eq!(distr.smith_g1(v, Vec3::new(-0.8, 0.0, -0.6)), 0.0);
            let g = distr.smith_g1(v, Vec3::Z);
            assert!(g > 0.7 && g < 0.99, "{kind:?}: {g}");
        }
        // Beckmann's rational fit is exactly 1 from a = 1/(α tan θ) ≥ 1.6 on.
        let beckmann = MicrofacetDistribution::new(MicrofacetType::Beckmann, 0.3, 0.3, true);
        assert_eq!(beckmann.smith_g1(v, Vec3::Z), 1.0);
        // GGX's closed form 2/(1 + √(1 + α²tan²θ)).
        let ggx = MicrofacetDistribution::new(MicrofacetType::Ggx, 0.3, 0.3, true);
        let tan2 = (0.8f32 / 0.6).powi(2);
        let expected = 2.0 / (1.0 + (1.0 + 0.09 * tan2).sqrt());
        assert!((ggx.smith_g1(v, Vec3::Z) - expected).abs() < 1e-6);
    }
}
