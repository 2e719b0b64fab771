//! Test support: Mitsuba 3's chi-square goodness-of-fit test of a sampler against its density
//! (`src/python/python/chi2.py`, `include/mitsuba/core/math.h: chi2`), and the checks every BSDF passes.
//!
//! The sphere is parameterised by `(φ, −cos θ) ∈ [−π, π] × [−1, 1]` (area-preserving, so the density needs no
//! Jacobian) and cut into `res/2 × res` cells. The expected count of each cell is `N·∫pdf`, integrated with
//! the trapezoid rule on `ires × ires` points (refined only where a coarse 4 × 4 pass finds density, a
//! shortcut Mitsuba does not take); the observed count is the histogram of `N` samples. Cells are
//! sorted by expected count, those expecting fewer than 5 pooled, and Pearson's statistic gives a p-value,
//! compared with a significance level of 1 % made family-wise over all chi-square tests of the suite by the
//! Šidák correction. Everything is seeded, so each test is deterministic.

use std::f64::consts::PI;

use glam::{Vec2, Vec3};

use super::{Bsdf, BsdfContext, TransportMode};
use crate::math::sampling::Pcg32;
use crate::radiance::{Radiance, Rgb};

/// Upper bound on the number of chi-square tests in the suite, for the Šidák correction.
const TEST_COUNT: u32 = 40;
/// Family-wise significance level.
const SIGNIFICANCE: f64 = 0.01;

/// Outcome of one goodness-of-fit test.
#[derive(Debug)]
pub(super) struct ChiSquareOutcome {
    /// Pearson's statistic.
    pub statistic: f64,
    /// Degrees of freedom after pooling.
    pub dof: usize,
    /// Probability of a statistic at least this large if the sampler follows the density.
    pub p_value: f64,
    /// Reasons the test fails regardless of the p-value.
    pub failures: Vec<String>,
    /// Total of the observed histogram divided by the sample count.
    pub histogram_sum: f64,
    /// Total of the expected counts divided by the sample count (the density's integral).
    pub pdf_sum: f64,
}

impl ChiSquareOutcome {
    /// The Šidák-corrected per-test significance level.
    pub fn significance() -> f64 {
        1.0 - (1.0 - SIGNIFICANCE).powf(1.0 / f64::from(TEST_COUNT))
    }

    /// Whether the null hypothesis (samples follow the density) stands.
    pub fn passed(&self) -> bool {
        self.failures.is_empty() && self.p_value.is_finite() && self.p_value >= Self::significance()
    }
}

/// Histogram of directions on the `(φ, −cos θ)` grid.
pub(super) struct SphereHistogram {
    res_x: usize,
    res_y: usize,
    counts: Vec<f64>,
    total: usize,
}

impl SphereHistogram {
    /// An empty histogram with Mitsuba's `res` (`res/2` cells in φ, `res` in cos θ).
    pub fn new(res: usize) -> Self {
        let res_x = (res / 2).max(1);
        Self {
            res_x,
            res_y: res,
            counts: vec![0.0; res_x * res],
            total: 0,
        }
    }

    /// Counts one draw of the sampler (`None`: the sampler returned nothing or zero weight).
    pub fn add(&mut self, direction: Option<Vec3>) {
        self.total += 1;
        if let Some(d) = direction {
            let x = (f64::from(d.y).atan2(f64::from(d.x)) + PI) / (2.0 * PI);
            let y = (-f64::from(d.z) + 1.0) / 2.0;
            let cx = ((x * self.res_x as f64).max(0.0) as usize).min(self.res_x - 1);
            let cy = ((y * self.res_y as f64).max(0.0) as usize).min(self.res_y - 1);
            self.counts[cy * self.res_x + cx] += 1.0;
        }
    }

    /// Runs the test against `pdf` (solid-angle density), integrated with the trapezoid rule on
    /// `ires × ires` points per cell. To keep narrow lobes cheap, every cell is first integrated on 4 × 4
    /// points and only cells that expect at least 0.05 samples, or received any, are integrated again on
    /// the finer grid.
    pub fn test(&self, pdf: impl Fn(Vec3) -> f64, ires: usize) -> ChiSquareOutcome {
        assert!(ires >= 2);
        let n = self.total as f64;
        let coarse = ires.min(4);
        let mut expected: Vec<f64> = (0..self.counts.len())
            .map(|cell| self.integrate_cell(&pdf, cell, coarse) * n)
            .collect();
        if ires > coarse {
            for (cell, e) in expected.iter_mut().enumerate() {
                if *e >= 0.05 || self.counts[cell] > 0.0 || !(*e >= 0.0) {
                    *e = self.integrate_cell(&pdf, cell, ires) * n;
                }
            }
        }
        let mut failures = Vec::new();
        let histogram_sum = self.counts.iter().sum::<f64>() / n;
        let pdf_sum = expected.iter().sum::<f64>() / n;
        if expected.iter().any(|e| !(*e >= 0.0)) {
            failures.push("a cell has a negative or NaN expected count".to_owned());
        }
        if histogram_sum > 1.1 {
            failures.push(format!("sample weights add up to {histogram_sum}"));
        }
        if pdf_sum > 1.1 {
            failures.push(format!("the density integrates to {pdf_sum}"));
        }
        if expected
            .iter()
            .zip(&self.counts)
            .any(|(e, o)| *e == 0.0 && *o != 0.0)
        {
            failures.push("samples in a cell with expected count 0".to_owned());
        }
        let (statistic, dof) = pearson(&self.counts, &expected, 5.0);
        if dof < 1 {
            failures.push("too few degrees of freedom".to_owned());
        }
        ChiSquareOutcome {
            statistic,
            dof,
            p_value: chi_square_survival(dof, statistic),
            failures,
            histogram_sum,
            pdf_sum,
        }
    }
}

impl SphereHistogram {
    /// `∫pdf` over one cell by the trapezoid rule on `ires × ires` points (Mitsuba's placement: the grid
    /// spans the cell, pulled in by 10⁻⁴ of a spacing at the edges).
    fn integrate_cell(&self, pdf: &impl Fn(Vec3) -> f64, cell: usize, ires: usize) -> f64 {
        let (cx, cy) = (cell % self.res_x, cell / self.res_x);
        let size = [2.0 * PI / self.res_x as f64, 2.0 / self.res_y as f64];
        let spacing = [size[0] / (ires - 1) as f64, size[1] / (ires - 1) as f64];
        let end = |s: usize| if s == 0 || s == ires - 1 { 0.5 } else { 1.0 };
        let mut sum = 0.0;
        for sy in 0..ires {
            let py = -1.0 + cy as f64 * size[1] + (sy as f64 + 1e-4) * (1.0 - 2e-4) * spacing[1];
            let cos_theta = -py;
            let sin_theta = (1.0 - cos_theta * cos_theta).max(0.0).sqrt();
            for sx in 0..ires {
                let px = -PI + cx as f64 * size[0] + (sx as f64 + 1e-4) * (1.0 - 2e-4) * spacing[0];
                let (sin_phi, cos_phi) = px.sin_cos();
                let direction = Vec3::new(
                    (cos_phi * sin_theta) as f32,
                    (sin_phi * sin_theta) as f32,
                    cos_theta as f32,
                );
                sum += pdf(direction) * end(sx) * end(sy);
            }
        }
        sum * spacing[0] * spacing[1]
    }
}

/// Pearson's statistic with Mitsuba's pooling: cells sorted by expected count, those below `threshold`
/// merged in that order until each pool exceeds it; returns the statistic and degrees of freedom.
pub(super) fn pearson(observed: &[f64], expected: &[f64], threshold: f64) -> (f64, usize) {
    let mut order: Vec<usize> = (0..expected.len()).collect();
    order.sort_by(|&a, &b| expected[a].total_cmp(&expected[b]));
    let (mut statistic, mut pooled_observed, mut pooled_expected) = (0.0, 0.0, 0.0);
    let mut dof = 0usize;
    for i in order {
        let (o, e) = (observed[i], expected[i]);
        if e == 0.0 && o == 0.0 {
            continue;
        }
        if e < threshold {
            pooled_observed += o;
            pooled_expected += e;
            if pooled_expected > threshold {
                statistic += (pooled_observed - pooled_expected).powi(2) / pooled_expected;
                pooled_observed = 0.0;
                pooled_expected = 0.0;
                dof += 1;
            }
        } else {
            statistic += (o - e).powi(2) / e;
            dof += 1;
        }
    }
    (statistic, dof.saturating_sub(1))
}

/// `P(χ²_dof ≥ statistic)`: the regularised upper incomplete gamma function `Q(dof/2, statistic/2)`.
pub(crate) fn chi_square_survival(dof: usize, statistic: f64) -> f64 {
    if dof == 0 {
        return f64::NAN;
    }
    upper_regularized_gamma(dof as f64 / 2.0, statistic / 2.0)
}

/// `Q(a, x) = Γ(a, x)/Γ(a)`, by the series for `x < a + 1` and Lentz's continued fraction otherwise
/// (Press et al., Numerical Recipes §6.2), iterated to convergence for the large `a` of fine histograms.
fn upper_regularized_gamma(a: f64, x: f64) -> f64 {
    if !(x > 0.0) {
        return 1.0;
    }
    let log_prefactor = -x + a * x.ln() - ln_gamma(a);
    if x < a + 1.0 {
        let (mut term, mut sum, mut ap) = (1.0 / a, 1.0 / a, a);
        for _ in 0..1_000_000 {
            ap += 1.0;
            term *= x / ap;
            sum += term;
            if term.abs() < sum.abs() * 1e-16 {
                break;
            }
        }
        1.0 - sum * log_prefactor.exp()
    } else {
        let tiny = 1e-300;
        let mut b = x + 1.0 - a;
        let mut c = 1.0 / tiny;
        let mut d = 1.0 / b;
        let mut h = d;
        for i in 1..1_000_000 {
            let an = -(i as f64) * (i as f64 - a);
            b += 2.0;
            d = an * d + b;
            if d.abs() < tiny {
                d = tiny;
            }
            c = b + an / c;
            if c.abs() < tiny {
                c = tiny;
            }
            d = 1.0 / d;
            let delta = d * c;
            h *= delta;
            if (delta - 1.0).abs() < 1e-16 {
                break;
            }
        }
        h * log_prefactor.exp()
    }
}

/// `ln Γ(x)` for `x > 0` (Lanczos, g = 7, n = 9).
#[allow(clippy::excessive_precision)]
fn ln_gamma(x: f64) -> f64 {
    const COEFFICIENTS: [f64; 9] = [
        0.999_999_999_999_809_93,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_13,
        -176.615_029_162_140_59,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_571_6e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if x < 0.5 {
        // Reflection formula.
        return (PI / (PI * x).sin()).ln() - ln_gamma(1.0 - x);
    }
    let x = x - 1.0;
    let mut sum = COEFFICIENTS[0];
    for (i, c) in COEFFICIENTS.iter().enumerate().skip(1) {
        sum += c / (x + i as f64);
    }
    let t = x + 7.5;
    0.5 * (2.0 * PI).ln() + (x + 0.5) * t.ln() - t + sum.ln()
}

/// One BSDF configuration and how finely to test it.
pub(super) struct BsdfCase<'a> {
    /// Shown in failure messages and the p-value log.
    pub name: &'a str,
    /// The BSDF.
    pub bsdf: &'a Bsdf,
    /// Viewing direction, local frame.
    pub wo: Vec3,
    /// Histogram resolution (cells in cos θ; half as many in φ).
    pub res: usize,
    /// Trapezoid points per cell side.
    pub ires: usize,
    /// Number of samples.
    pub samples: usize,
    /// Random stream.
    pub seed: u64,
    /// Relative tolerance of `weight = eval/pdf` and `pdf(sample) = sample.pdf`.
    pub tolerance: f32,
}

impl<'a> BsdfCase<'a> {
    /// Mitsuba's defaults (`res` 101, `ires` 4) with 2·10⁵ samples (Mitsuba: 10⁶) to keep the suite fast.
    pub fn new(name: &'a str, bsdf: &'a Bsdf, wo: Vec3) -> Self {
        Self {
            name,
            bsdf,
            wo: wo.normalize(),
            res: 101,
            ires: 4,
            samples: 200_000,
            seed: 0,
            tolerance: 1e-3,
        }
    }

    /// A finer pdf integration (for narrow lobes).
    pub fn ires(mut self, ires: usize) -> Self {
        self.ires = ires;
        self
    }

    /// Another random stream.
    pub fn seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }

    /// Another tolerance for the sample/eval/pdf agreement.
    pub fn tolerance(mut self, tolerance: f32) -> Self {
        self.tolerance = tolerance;
        self
    }
}

fn close(a: f32, b: f32, relative: f32) -> bool {
    (a - b).abs() <= relative * a.abs().max(b.abs()) + 1e-7
}

fn close_rgb(a: Rgb, b: Rgb, relative: f32) -> bool {
    let scale =
        a.r.abs()
            .max(a.g.abs())
            .max(a.b.abs())
            .max(b.r.abs())
            .max(b.g.abs())
            .max(b.b.abs());
    [(a.r, b.r), (a.g, b.g), (a.b, b.b)]
        .iter()
        .all(|(x, y)| (x - y).abs() <= relative * scale + 1e-7)
}

/// Runs every generic check on one configuration and panics with a description on failure:
///
/// 1. chi-square goodness of fit of the non-delta samples against [`Bsdf::pdf`] (skipped for purely
///    delta BSDFs);
/// 2. for non-delta samples, `weight = eval/pdf` and `pdf(wi) = sample.pdf`; delta samples have zero
///    `eval` and `pdf`;
/// 3. the Monte Carlo albedo `E[weight]` in importance mode is at most 1 (plus 4 standard errors).
///
/// Prints the p-value, so `cargo test -- --nocapture` lists them all.
pub(super) fn check_bsdf(case: &BsdfCase<'_>) {
    let start = std::time::Instant::now();
    let ctx = BsdfContext::new(TransportMode::Importance);
    let bsdf = case.bsdf;
    let uv = Vec2::new(0.5, 0.5);
    let mut rng = Pcg32::new(0x5EED_0000 + case.seed, case.seed);
    let mut histogram = SphereHistogram::new(case.res);
    let (mut sum, mut sum_squares) = ([0.0f64; 3], 0.0f64);
    let mut checked = 0usize;
    for i in 0..case.samples {
        let u_lobe = rng.next_f32();
        let u = rng.next_2d();
        let sample = bsdf.sample::<Rgb>(&ctx, case.wo, uv, u_lobe, u, &());
        let Some(s) = sample else {
            histogram.add(None);
            continue;
        };
        let w = s.weight;
        assert!(
            w.is_finite() && w.r >= 0.0 && w.g >= 0.0 && w.b >= 0.0 && s.pdf > 0.0,
            "{}: invalid sample {s:?}",
            case.name
        );
        for (acc, c) in sum.iter_mut().zip([w.r, w.g, w.b]) {
            *acc += f64::from(c);
        }
        sum_squares += f64::from(w.max_component()).powi(2);
        histogram.add((!s.delta && !w.is_black()).then_some(s.wi));
        if i % 16 == 0 {
            checked += 1;
            let eval: Rgb = bsdf.eval(&ctx, case.wo, s.wi, uv, &());
            let pdf = bsdf.pdf(&ctx, case.wo, s.wi, uv);
            if s.delta {
                // A delta direction has measure zero for the non-delta lobes (up to rounding in mixtures).
                if bsdf.is_purely_delta() {
                    assert!(
                        eval.is_black() && pdf == 0.0,
                        "{}: delta lobe evaluates",
                        case.name
                    );
                }
            } else {
                assert!(
                    close(pdf, s.pdf, case.tolerance),
                    "{}: pdf(sample) = {pdf} but sample.pdf = {} at wi = {}",
                    case.name,
                    s.pdf,
                    s.wi
                );
                assert!(
                    close_rgb(eval * (1.0 / pdf), w, case.tolerance),
                    "{}: eval/pdf = {:?} but weight = {w:?} at wi = {}",
                    case.name,
                    eval * (1.0 / pdf),
                    s.wi
                );
            }
        }
    }
    assert!(checked > 0);
    // Energy conservation in importance mode (radiance mode scales by 1/η² on purpose).
    let n = case.samples as f64;
    let mean = sum.iter().fold(0.0f64, |m, s| m.max(s / n));
    let standard_error = ((sum_squares / n - mean * mean).max(0.0) / n).sqrt();
    assert!(
        mean <= 1.0 + 1e-3 + 4.0 * standard_error,
        "{}: Monte Carlo albedo {mean} > 1",
        case.name
    );
    if bsdf.is_purely_delta() {
        return;
    }
    let outcome = histogram.test(|wi| f64::from(bsdf.pdf(&ctx, case.wo, wi, uv)), case.ires);
    println!(
        "chi2 {:<48} p = {:.4} (χ² = {:.1}, dof = {}, histogram {:.4}, pdf {:.4}) {:?}",
        case.name,
        outcome.p_value,
        outcome.statistic,
        outcome.dof,
        outcome.histogram_sum,
        outcome.pdf_sum,
        start.elapsed()
    );
    assert!(
        outcome.passed(),
        "{}: chi-square test rejected the sampler: {outcome:?} (level {})",
        case.name,
        ChiSquareOutcome::significance()
    );
}

/// Checks reciprocity on a grid of direction pairs: `f(a, b) = f(b, a)` for reflection (in the form
/// `eval(a, b)·|cos a| = eval(b, a)·|cos b|`), and for transmission the adjoint form
/// `f_radiance(a, b) = f_importance(b, a)`. Tolerance: 0.2 % of the larger value plus 10⁻⁴ of the largest
/// value on the grid (near the critical angle F is steep in the f32 half-vector, so tiny values carry large
/// relative rounding errors).
pub(super) fn check_reciprocity(name: &str, bsdf: &Bsdf) {
    let radiance = BsdfContext::new(TransportMode::Radiance);
    let importance = BsdfContext::new(TransportMode::Importance);
    let uv = Vec2::new(0.5, 0.5);
    let mut directions = Vec::new();
    for i in 0..12 {
        let z = -0.95 + 1.9 * (i as f32 + 0.5) / 12.0;
        for j in 0..7 {
            let phi = j as f32 * 0.9 + i as f32 * 0.37;
            let r = (1.0 - z * z).sqrt();
            directions.push(Vec3::new(r * phi.cos(), r * phi.sin(), z));
        }
    }
    let mut pairs = Vec::new();
    for &a in &directions {
        for &b in &directions {
            // Reflection pairs are reciprocal in one mode; transmission pairs are adjoint across modes.
            let reverse = if a.z * b.z > 0.0 {
                &radiance
            } else {
                &importance
            };
            let ab: Rgb = bsdf.eval(&radiance, a, b, uv, &());
            let ba: Rgb = bsdf.eval(reverse, b, a, uv, &());
            pairs.push((a, b, ab * a.z.abs(), ba * b.z.abs()));
        }
    }
    let scale = pairs.iter().fold(0.0f32, |m, (_, _, ab, ba)| {
        m.max(ab.max_component()).max(ba.max_component())
    });
    assert!(scale > 0.0, "{name}: eval is zero everywhere");
    for (a, b, ab, ba) in pairs {
        let ok = [(ab.r, ba.r), (ab.g, ba.g), (ab.b, ba.b)]
            .iter()
            .all(|(x, y)| (x - y).abs() <= 2e-3 * x.abs().max(y.abs()) + 1e-4 * scale);
        assert!(ok, "{name}: not reciprocal for {a}, {b}: {ab:?} vs {ba:?}");
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gamma_function_and_chi_square_tail_match_tables() {
        assert!((ln_gamma(5.0) - 24f64.ln()).abs() < 1e-12);
        assert!((ln_gamma(0.5) - PI.sqrt().ln()).abs() < 1e-12);
        // χ² quantiles: P(χ²₁ ≥ 3.841) = 0.05, P(χ²₁₀ ≥ 23.209) = 0.01, P(χ²₁₀₀ ≥ 124.342) = 0.05.
        for (dof, x, p) in [
            (1, 3.841_459, 0.05),
            (10, 23.209_25, 0.01),
            (100, 124.342_1, 0.05),
        ] {
            let q = chi_square_survival(dof, x);
            assert!((q - p).abs() < 1e-5, "dof {dof}: {q}");
        }
        // Large dof: the median of χ²_k is about k(1 − 2/(9k))³.
        let k = 5000.0f64;
        let median = k * (1.0 - 2.0 / (9.0 * k)).powi(3);
        assert!((chi_square_survival(5000, median) - 0.5).abs() < 1e-3);
    }

    #[test]
    fn the_test_rejects_a_wrong_density() {
        // Uniform-sphere samples against the cosine-hemisphere density (and against the right one).
        let mut rng = Pcg32::new(1, 2);
        let mut histogram = SphereHistogram::new(51);
        for _ in 0..200_000 {
            let u = rng.next_2d();
            let z = 1.0 - 2.0 * u.x;
            let r = (1.0 - z * z).max(0.0).sqrt();
            let phi = 2.0 * std::f32::consts::PI * u.y;
            histogram.add(Some(Vec3::new(r * phi.cos(), r * phi.sin(), z)));
        }
        let uniform = histogram.test(|_| 1.0 / (4.0 * PI), 4);
        assert!(uniform.passed(), "{uniform:?}");
        let wrong = histogram.test(|d| f64::from(d.z.max(0.0)) / PI, 4);
        assert!(!wrong.passed());
        let slightly_wrong = histogram.test(|d| (1.0 + 0.05 * f64::from(d.z)) / (4.0 * PI), 4);
        assert!(!slightly_wrong.passed(), "{slightly_wrong:?}");
    }
}
