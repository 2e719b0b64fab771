//! Adaptive sampling (`prism render --target-error E`): each pixel takes samples in rounds until the
//! estimated relative error of its mean is at or below `E`, or until it reaches the maximum sample count
//! (the scene's `samples_per_pixel`, which `--spp` sets).
//!
//! Design (docs/adaptive.md has the measurements):
//!
//! - **The estimate.** The relative error of a pixel's mean is
//!   `e = sqrt(mean over R, G, B of Var[mean_c] / (mean_c² + ε))` with `ε = `[`ERROR_FLOOR_SQUARED`]` = 1e-2`,
//!   the ε of `prism compare`'s relMSE: `e²` is the pixel's expected relMSE, so the target and the error
//!   `prism compare` measures are the same quantity, and the floor (√ε = 0.1 in radiance) lets black
//!   pixels converge.
//! - **The variance of a stratified mean** ([`StratifiedSums`]). Each sample lies in its own stratum, so
//!   the plain sample variance (the uniform render's `variance` AOV, [`PixelSums::variance_of_mean`])
//!   counts the differences *between* strata as noise: at an anti-aliased edge it over-states the error
//!   of a stratified mean many times over. The estimate here collapses strata in pairs (Cochran,
//!   *Sampling Techniques*, §5A.12): samples `2j` and `2j + 1` of a round are independent and lie in
//!   neighbouring cells, `E[(f_a − f_b)²] = σ_a² + σ_b² + (μ_a − μ_b)²`, so
//!   `Var[mean] ≈ (Σ_pairs (f_a − f_b)² + u·s²) / n²` (`u` unpaired samples, `s²` their plain sample
//!   variance), unbiased where the strata's means agree and conservative (too large) where they do not.
//!   Under `--target-error` the `variance` AOV is this estimate. Sums and sums of squares in f64 rather
//!   than Welford's update: radiance samples are f32, so the cancellation in `Σx² − n·x̄²` loses about
//!   1e-16·x̄²/σ² of the variance, far below anything a target error asks for, and the non-adaptive film
//!   (and its bit-exact means) stays as it was, with no division per sample.
//! - **Rounds of complete stratified sets.** The uniform sampler stratifies a pixel's `spp` samples as one set
//!   (a jittered `√spp × √spp` grid, or correlated multi-jitter): a pixel stopped part-way through such a
//!   set would keep only the first rows of its grid, a biased estimate. Under a target error a pixel instead
//!   takes rounds of [`ROUND_SAMPLES`] (a complete 4 × 4 jittered grid each, with its own decorrelation
//!   pattern per round), the last round filling up to the maximum with a complete set of the remainder. Each
//!   round is an unbiased stratified estimate of the pixel, so any number of complete rounds is too. The
//!   random stream of sample `k` is still `(seed, pixel, k)`.
//! - **Per pixel, not per tile.** The decision to stop depends only on the pixel's own samples, so the image
//!   is bit-identical for any thread count and tile order; a per-tile rule would spend a noisy pixel's
//!   samples on every quiet pixel of its tile. The minimum is one round (16 samples).
//! - **Known limits.** Stopping on an estimate from the samples themselves is slightly biased (a pixel whose
//!   first round under-estimates its variance stops early); a pixel whose 16 samples all miss a small bright
//!   feature (a caustic, a tiny light) shows no variance and stops at the minimum. With a reconstruction
//!   filter wider than a pixel the estimate is of the pixel's own (box) mean, and the filtered image mixes
//!   neighbours with different sample counts (still consistent).

use glam::Vec2;

use crate::film::PixelSums;
use crate::math::sampling::{hash_words, stratified_sample};
use crate::radiance::Rgb;

/// Samples in one round of adaptive sampling: a complete 4 × 4 jittered grid. The first round is the
/// minimum every pixel takes.
pub const ROUND_SAMPLES: u32 = 16;

/// `ε` in the relative error's denominator `mean² + ε` (linear radiance units squared): the ε of
/// `prism compare`'s relMSE (`compare::RELATIVE_MSE_EPSILON`, equal by a test; the driver does not import
/// the comparison layer).
pub const ERROR_FLOOR_SQUARED: f64 = 1e-2;

/// The percentile of per-pixel error estimates reported besides their mean and maximum.
pub const REPORTED_PERCENTILE: f64 = 99.0;

/// The sums behind the collapsed-strata variance estimate of one pixel (see the module documentation):
/// squared differences of the paired samples `2j`, `2j + 1` of each round.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StratifiedSums {
    paired_squared_differences: [f64; 3],
    paired_samples: u32,
}

impl StratifiedSums {
    /// Adds a pair of samples from neighbouring strata (radiance already finite).
    #[inline]
    pub fn add_pair(&mut self, a: Rgb, b: Rgb) {
        for (sum, (x, y)) in
            self.paired_squared_differences
                .iter_mut()
                .zip([(a.r, b.r), (a.g, b.g), (a.b, b.b)])
        {
            let d = f64::from(x) - f64::from(y);
            *sum += d * d;
        }
        self.paired_samples += 2;
    }

    /// Per channel, the estimated variance of the mean of `pixel`'s samples, of which the pairs added here
    /// are part: `(Σ_pairs (f_a − f_b)² + u·s²) / n²` with `u` unpaired samples and `s²` the plain sample
    /// variance; 0 with fewer than two samples.
    #[must_use]
    pub fn variance_of_mean(&self, pixel: &PixelSums) -> [f64; 3] {
        let n = pixel.sample_count();
        if n < 2 {
            return [0.0; 3];
        }
        let n = f64::from(n);
        let unpaired = (n - f64::from(self.paired_samples)).max(0.0);
        let plain = pixel.variance_of_mean();
        let mut variance = [0.0; 3];
        for (c, v) in variance.iter_mut().enumerate() {
            // `plain` is s²/n; the unpaired samples contribute u·s².
            *v = (self.paired_squared_differences[c] + unpaired * plain[c] * n) / (n * n);
        }
        variance
    }
}

/// The estimated relative error of a pixel's mean radiance,
/// `sqrt(mean over R, G, B of Var[mean_c] / (mean_c² + ε))` with the collapsed-strata variance (see the
/// module documentation); 0 for a pixel with fewer than two samples, whose variance is unknown.
#[must_use]
pub fn relative_error(pixel: &PixelSums, strata: &StratifiedSums) -> f64 {
    let variance = strata.variance_of_mean(pixel);
    let mean = pixel.mean_radiance();
    let sum: f64 = variance
        .iter()
        .zip(mean)
        .map(|(v, m)| v / (m * m + ERROR_FLOOR_SQUARED))
        .sum();
    (sum / 3.0).sqrt()
}

/// The length of the round that starts after `taken` of at most `maximum` samples: [`ROUND_SAMPLES`], or
/// what is left when fewer remain (0 once the maximum is reached).
#[must_use]
pub fn round_length(taken: u32, maximum: u32) -> u32 {
    ROUND_SAMPLES.min(maximum.saturating_sub(taken))
}

/// The offset inside the pixel (`[0, 1)²`) of sample `index` of a round of `length` samples: a complete
/// stratified set per round ([`stratified_sample`]), decorrelated between rounds by hashing the pixel's
/// `pattern` with the round number.
#[must_use]
pub fn round_offset(index: u32, length: u32, round: u32, pattern: u32) -> Vec2 {
    let round_pattern = hash_words(&[u64::from(pattern), u64::from(round), 0xADA9_7111]) as u32;
    stratified_sample(index, length, round_pattern)
}

/// Whether a pixel that has taken `pixel.sample_count()` of at most `maximum` samples stops: it reached the
/// maximum, or its [`relative_error`] is at or below `target_error` (never before two samples).
#[must_use]
pub fn pixel_done(
    pixel: &PixelSums,
    strata: &StratifiedSums,
    target_error: f64,
    maximum: u32,
) -> bool {
    let taken = pixel.sample_count();
    taken >= maximum || (taken >= 2 && relative_error(pixel, strata) <= target_error)
}

/// What an adaptive render achieved, over the pixels it rendered (an interrupted render's unfinished tiles
/// are left out).
#[derive(Clone, Debug, PartialEq)]
pub struct AdaptiveSummary {
    /// The target relative error `E`.
    pub target_error: f64,
    /// The largest number of samples a pixel could take.
    pub maximum_samples_per_pixel: u32,
    /// Pixels rendered (with at least one sample).
    pub pixels: u64,
    /// Samples taken, all pixels together.
    pub samples_taken: u64,
    /// Pixels that reached the maximum with an estimate still above the target.
    pub pixels_at_maximum_above_target: u64,
    /// Mean of the per-pixel [`relative_error`] estimates.
    pub mean_error: f64,
    /// The [`REPORTED_PERCENTILE`]th percentile (nearest rank) of the per-pixel estimates.
    pub percentile_error: f64,
    /// The largest per-pixel estimate.
    pub maximum_error: f64,
    /// Mean of the squared estimates: the relMSE `prism compare` is expected to measure against a converged
    /// reference (before any downsampling, for a box filter).
    pub predicted_relative_mse: f64,
}

impl AdaptiveSummary {
    /// The summary of `sums` and `strata`, the pixels of an adaptive render with target `target_error` and
    /// at most `maximum` samples per pixel.
    #[must_use]
    pub fn of(
        sums: &[PixelSums],
        strata: &[StratifiedSums],
        target_error: f64,
        maximum: u32,
    ) -> Self {
        let mut errors = Vec::with_capacity(sums.len());
        let mut samples_taken = 0u64;
        let mut at_maximum = 0u64;
        for (pixel, strata) in sums
            .iter()
            .zip(strata)
            .filter(|(p, _)| p.sample_count() > 0)
        {
            let error = relative_error(pixel, strata);
            samples_taken += u64::from(pixel.sample_count());
            if pixel.sample_count() >= maximum && error > target_error {
                at_maximum += 1;
            }
            errors.push(error);
        }
        let pixels = errors.len() as u64;
        let count = errors.len().max(1) as f64;
        let mean_error = errors.iter().sum::<f64>() / count;
        let predicted_relative_mse = errors.iter().map(|e| e * e).sum::<f64>() / count;
        let maximum_error = errors.iter().copied().fold(0.0, f64::max);
        let percentile_error = if errors.is_empty() {
            0.0
        } else {
            errors.sort_unstable_by(f64::total_cmp);
            let rank = ((REPORTED_PERCENTILE / 100.0) * errors.len() as f64).ceil() as usize;
            errors[rank.clamp(1, errors.len()) - 1]
        };
        Self {
            target_error,
            maximum_samples_per_pixel: maximum,
            pixels,
            samples_taken,
            pixels_at_maximum_above_target: at_maximum,
            mean_error,
            percentile_error,
            maximum_error,
            predicted_relative_mse,
        }
    }

    /// The samples a uniform render at the maximum would have taken over the same pixels.
    #[must_use]
    pub fn uniform_samples(&self) -> u64 {
        self.pixels * u64::from(self.maximum_samples_per_pixel)
    }

    /// Mean samples per rendered pixel.
    #[must_use]
    pub fn mean_samples_per_pixel(&self) -> f64 {
        self.samples_taken as f64 / self.pixels.max(1) as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::film::FilmSample;
    use crate::math::sampling::Pcg32;

    fn grey(value: f32) -> FilmSample {
        FilmSample {
            radiance: Rgb::new(value, value, value),
            first_hit: None,
        }
    }

    /// A pixel of `values`, paired `2j`, `2j + 1` as the render loop pairs them.
    fn pixel_of(values: &[f32]) -> (PixelSums, StratifiedSums) {
        let mut pixel = PixelSums::default();
        let mut strata = StratifiedSums::default();
        for (k, &v) in values.iter().enumerate() {
            pixel.add(&grey(v));
            if k % 2 == 1 {
                let a = values[k - 1];
                strata.add_pair(Rgb::new(a, a, a), Rgb::new(v, v, v));
            }
        }
        (pixel, strata)
    }

    #[test]
    fn the_floor_is_the_epsilon_of_relmse() {
        assert_eq!(ERROR_FLOOR_SQUARED, crate::compare::RELATIVE_MSE_EPSILON);
    }

    #[test]
    fn estimate_matches_a_known_variance() {
        // Independent uniform samples on [0, 2): mean 1, variance 1/3. With n samples Var[mean] = 1/(3n),
        // so e² = 1/(3n) / (1 + ε), for the paired estimate as for the plain one.
        let mut rng = Pcg32::new(11, 5);
        let n = 40_001; // odd: one sample stays unpaired
        let values: Vec<f32> = (0..n).map(|_| 2.0 * rng.next_f32()).collect();
        let (pixel, strata) = pixel_of(&values);
        let expected = (1.0 / (3.0 * f64::from(n)) / (1.0 + ERROR_FLOOR_SQUARED)).sqrt();
        let e = relative_error(&pixel, &strata);
        assert!(
            (e / expected - 1.0).abs() < 0.02,
            "estimate {e}, expected {expected}"
        );
        let plain = pixel.variance_of_mean()[0];
        let paired = strata.variance_of_mean(&pixel)[0];
        assert!((paired / plain - 1.0).abs() < 0.03, "{paired} vs {plain}");
    }

    #[test]
    fn pairs_do_not_count_differences_between_strata_as_noise() {
        // Half the strata see 0, half see 1, each constant (an edge through a stratified pixel): the
        // stratified mean has no variance, the plain estimate reports a large one.
        let values = [0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 1.0, 1.0];
        let (pixel, strata) = pixel_of(&values);
        assert_eq!(strata.variance_of_mean(&pixel), [0.0; 3]);
        assert!(pixel.variance_of_mean()[0] > 0.03);
        // Where paired strata differ, the difference counts (conservative): (4 · 1²) / 8².
        let (pixel, strata) = pixel_of(&[0.0, 1.0, 0.0, 1.0, 0.0, 1.0, 0.0, 1.0]);
        assert!((strata.variance_of_mean(&pixel)[0] - 4.0 / 64.0).abs() < 1e-12);
    }

    #[test]
    fn constant_pixels_have_no_error_and_black_ones_use_the_floor() {
        let (flat, strata) = pixel_of(&[0.37; 16]);
        assert_eq!(relative_error(&flat, &strata), 0.0);
        assert!(pixel_done(&flat, &strata, 1e-6, 1024));
        // Mean 0.005 from the pair (0, 0.01): Var[mean] = 0.01² / 2²; the floor keeps the estimate finite,
        // near the absolute error over 0.1.
        let (dark, strata) = pixel_of(&[0.0, 0.01]);
        let d = f64::from(0.01f32);
        let (variance, mean) = (d * d / 4.0, d / 2.0);
        let expected = (variance / (mean * mean + ERROR_FLOOR_SQUARED)).sqrt();
        assert!((relative_error(&dark, &strata) - expected).abs() < 1e-9);
    }

    #[test]
    fn a_single_sample_never_stops_a_pixel_early() {
        let (pixel, strata) = pixel_of(&[1.0]);
        assert!(!pixel_done(&pixel, &strata, 0.5, 64));
        assert!(pixel_done(&pixel, &strata, 0.5, 1));
    }

    #[test]
    fn rounds_fill_up_to_the_maximum_with_complete_sets() {
        let mut taken = 0;
        let mut lengths = Vec::new();
        while round_length(taken, 50) > 0 {
            lengths.push(round_length(taken, 50));
            taken += round_length(taken, 50);
        }
        assert_eq!(lengths, vec![16, 16, 16, 2]);
        // Each round of 16 covers every cell of the 4 × 4 grid once, pairs 2j, 2j + 1 are neighbours in a
        // row, and rounds differ.
        for round in 0..3 {
            let mut cells = [false; 16];
            for index in 0..16 {
                let p = round_offset(index, 16, round, 1234);
                let (column, row) = ((p.x * 4.0) as usize, (p.y * 4.0) as usize);
                assert!(!cells[row * 4 + column], "round {round} repeats a cell");
                cells[row * 4 + column] = true;
                if index % 2 == 1 {
                    let q = round_offset(index - 1, 16, round, 1234);
                    assert_eq!((q.y * 4.0) as usize, row);
                    assert_eq!((q.x * 4.0) as usize + 1, column);
                }
            }
        }
        assert_ne!(round_offset(0, 16, 0, 1234), round_offset(0, 16, 1, 1234));
    }

    #[test]
    fn summary_counts_samples_and_percentiles() {
        let pixels: Vec<(PixelSums, StratifiedSums)> = (0..100)
            .map(|i| {
                // Pixel i: pairs 1 ± d with d growing with i, so the error estimates are ordered.
                let d = i as f32 * 0.01;
                let values: Vec<f32> = (0..16)
                    .map(|k| if k % 2 == 0 { 1.0 + d } else { 1.0 - d })
                    .collect();
                pixel_of(&values)
            })
            .collect();
        let sums: Vec<PixelSums> = pixels.iter().map(|p| p.0).collect();
        let strata: Vec<StratifiedSums> = pixels.iter().map(|p| p.1).collect();
        let summary = AdaptiveSummary::of(&sums, &strata, 0.5, 16);
        assert_eq!(summary.pixels, 100);
        assert_eq!(summary.samples_taken, 1600);
        assert_eq!(summary.uniform_samples(), 1600);
        assert_eq!(summary.pixels_at_maximum_above_target, 0);
        let errors: Vec<f64> = pixels.iter().map(|(p, s)| relative_error(p, s)).collect();
        assert!(errors.windows(2).all(|w| w[0] < w[1]));
        assert_eq!(summary.maximum_error, errors[99]);
        assert_eq!(summary.percentile_error, errors[98]);
        let summary = AdaptiveSummary::of(&sums, &strata, errors[49], 16);
        assert_eq!(summary.pixels_at_maximum_above_target, 50);
    }
}
