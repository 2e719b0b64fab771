//! Piecewise-constant distributions: discrete choices with reusable samples and their continuous
//! counterparts on `[0, 1)` and `[0, 1)²` (the semantics of Mitsuba 3's `DiscreteDistribution` in
//! `include/mitsuba/core/distr_1d.h`, the marginal–conditional construction of pbrt-v4's
//! `PiecewiseConstant2D`).
//!
//! Weights that are negative, NaN or infinite count as 0. A distribution whose weights are all 0 has
//! `total() == 0` and samples uniformly, so it never divides by zero; callers that must not sample it check
//! `total()`.

use glam::Vec2;

/// A distribution over `n ≥ 1` cells with probabilities proportional to their weights.
#[derive(Clone, Debug, PartialEq)]
pub struct Distribution1D {
    /// Probability of each cell (sums to 1).
    pmf: Vec<f32>,
    /// `cdf[i]` = sum of the probabilities of cells `< i`; `cdf[n] = 1`.
    cdf: Vec<f32>,
    /// Sum of the (cleaned) weights.
    total: f64,
    /// Whether some cell has probability 0 (only then can the search land on one and must step off it).
    has_zero_cells: bool,
}

impl Distribution1D {
    /// The distribution of `weights`; `None` when `weights` is empty.
    #[must_use]
    pub fn new(weights: &[f32]) -> Option<Self> {
        if weights.is_empty() {
            return None;
        }
        let clean = |w: f32| {
            if w.is_finite() && w > 0.0 {
                f64::from(w)
            } else {
                0.0
            }
        };
        let total: f64 = weights.iter().map(|&w| clean(w)).sum();
        let n = weights.len();
        let pmf: Vec<f32> = if total > 0.0 && total.is_finite() {
            weights.iter().map(|&w| (clean(w) / total) as f32).collect()
        } else {
            vec![1.0 / n as f32; n]
        };
        let mut cdf = Vec::with_capacity(n + 1);
        let mut running = 0.0f64;
        cdf.push(0.0);
        for &p in &pmf {
            running += f64::from(p);
            cdf.push(running as f32);
        }
        // Exactly 1 at the end, whatever the rounding of the sum.
        cdf[n] = 1.0;
        let has_zero_cells = pmf.contains(&0.0);
        Some(Self {
            pmf,
            cdf,
            total: if total.is_finite() { total } else { 0.0 },
            has_zero_cells,
        })
    }

    /// Number of cells.
    #[inline]
    #[must_use]
    pub fn len(&self) -> usize {
        self.pmf.len()
    }

    /// Always false: a distribution has at least one cell.
    #[inline]
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.pmf.is_empty()
    }

    /// Sum of the weights it was built from (0: every weight was 0 and it samples uniformly).
    #[inline]
    #[must_use]
    pub fn total(&self) -> f64 {
        self.total
    }

    /// Probability of cell `index` (0 outside the range).
    #[inline]
    #[must_use]
    pub fn probability(&self, index: usize) -> f32 {
        self.pmf.get(index).copied().unwrap_or(0.0)
    }

    /// The cell `u ∈ [0, 1)` falls in, its probability, and `u` rescaled to `[0, 1)` within the cell (Mitsuba's
    /// `sample_reuse`), so one random number chooses the cell and stays usable afterwards. Cells of zero
    /// probability are never returned.
    #[inline]
    #[must_use]
    pub fn sample_discrete(&self, u: f32) -> (usize, f32, f32) {
        let n = self.pmf.len();
        // The last index with cdf[i] ≤ u, among 0..n, skipping zero-probability cells.
        let mut index = self.cdf[1..n].partition_point(|&c| c <= u).min(n - 1);
        // Without zero cells the search's cell is the answer: no loop, so no branch on whether it is the
        // first cell (a coin toss for a two-cell distribution such as a rectangle's two triangles).
        if self.has_zero_cells {
            while self.pmf[index] == 0.0 && index > 0 {
                index -= 1;
            }
            while self.pmf[index] == 0.0 && index + 1 < n {
                index += 1;
            }
        }
        let p = self.pmf[index];
        let remapped = ((u - self.cdf[index]) / p).clamp(0.0, 1.0 - f32::EPSILON * 0.5);
        (index, p, remapped)
    }

    /// A point of `[0, 1)` with density proportional to the weights of the `n` equal cells that divide it:
    /// `(x, density, cell)`.
    #[inline]
    #[must_use]
    pub fn sample_continuous(&self, u: f32) -> (f32, f32, usize) {
        let n = self.pmf.len();
        let (index, p, offset) = self.sample_discrete(u);
        let x = ((index as f32 + offset) / n as f32).min(1.0 - f32::EPSILON * 0.5);
        (x, p * n as f32, index)
    }

    /// Density of [`Self::sample_continuous`] at `x` (0 outside `[0, 1)`).
    #[inline]
    #[must_use]
    pub fn pdf_continuous(&self, x: f32) -> f32 {
        if !(0.0..1.0).contains(&x) {
            return 0.0;
        }
        let n = self.pmf.len();
        let index = ((x * n as f32) as usize).min(n - 1);
        self.pmf[index] * n as f32
    }
}

/// A piecewise-constant density on `[0, 1)²` over a `width × height` grid of cells (row-major, row 0 at
/// `v ∈ [0, 1/height)`): the row is drawn from the marginal, then the column from that row's conditional.
#[derive(Clone, Debug, PartialEq)]
pub struct Distribution2D {
    /// One distribution over the columns of each row.
    conditional: Vec<Distribution1D>,
    /// The distribution over the rows, by each row's total weight.
    marginal: Distribution1D,
}

impl Distribution2D {
    /// The distribution of `weights` (`width × height`, row-major); `None` when a side is 0 or the length does
    /// not match.
    #[must_use]
    pub fn new(weights: &[f32], width: usize, height: usize) -> Option<Self> {
        if width == 0 || height == 0 || weights.len() != width.checked_mul(height)? {
            return None;
        }
        let conditional: Vec<Distribution1D> = weights
            .chunks_exact(width)
            .map(Distribution1D::new)
            .collect::<Option<_>>()?;
        let row_totals: Vec<f32> = conditional.iter().map(|c| c.total() as f32).collect();
        let marginal = Distribution1D::new(&row_totals)?;
        Some(Self {
            conditional,
            marginal,
        })
    }

    /// Sum of all weights (0: every weight was 0, and the distribution is uniform).
    #[must_use]
    pub fn total(&self) -> f64 {
        self.marginal.total()
    }

    /// A point of `[0, 1)²` and its density with respect to area on the square.
    #[inline]
    #[must_use]
    pub fn sample(&self, u: Vec2) -> (Vec2, f32) {
        let (v, pdf_v, row) = self.marginal.sample_continuous(u.y);
        let (x, pdf_u, _) = self.conditional[row].sample_continuous(u.x);
        (Vec2::new(x, v), pdf_v * pdf_u)
    }

    /// Density of [`Self::sample`] at `p` (0 outside the square).
    #[inline]
    #[must_use]
    pub fn pdf(&self, p: Vec2) -> f32 {
        if !(0.0..1.0).contains(&p.y) || !(0.0..1.0).contains(&p.x) {
            return 0.0;
        }
        let height = self.conditional.len();
        let row = ((p.y * height as f32) as usize).min(height - 1);
        self.marginal.pdf_continuous(p.y) * self.conditional[row].pdf_continuous(p.x)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::sampling::Pcg32;

    #[test]
    fn discrete_sampling_follows_the_weights_and_skips_zero_cells() {
        let d = Distribution1D::new(&[1.0, 0.0, 3.0, f32::NAN, -2.0, 4.0]).expect("non-empty");
        assert_eq!(d.total(), 8.0);
        assert_eq!(d.probability(2), 3.0 / 8.0);
        assert_eq!(d.probability(1), 0.0);
        let mut counts = [0u32; 6];
        let mut rng = Pcg32::new(1, 1);
        let n = 80_000;
        for _ in 0..n {
            let (i, p, remapped) = d.sample_discrete(rng.next_f32());
            assert_eq!(p, d.probability(i));
            assert!((0.0..1.0).contains(&remapped));
            counts[i] += 1;
        }
        assert_eq!(counts[1] + counts[3] + counts[4], 0);
        for (i, &c) in counts.iter().enumerate() {
            let expected = f64::from(d.probability(i)) * f64::from(n);
            assert!((f64::from(c) - expected).abs() < 4.0 * expected.sqrt() + 1.0);
        }
        // The edges: u = 0 and u just below 1 land in non-zero cells.
        assert_eq!(d.sample_discrete(0.0).0, 0);
        assert_eq!(d.sample_discrete(1.0 - f32::EPSILON).0, 5);
        // All zero: uniform, total 0.
        let zero = Distribution1D::new(&[0.0, 0.0]).expect("non-empty");
        assert_eq!(zero.total(), 0.0);
        assert_eq!(zero.probability(1), 0.5);
        assert!(Distribution1D::new(&[]).is_none());
    }

    #[test]
    fn remapped_sample_is_uniform_within_the_cell() {
        let d = Distribution1D::new(&[1.0, 1.0]).expect("non-empty");
        let (i, _, r) = d.sample_discrete(0.75);
        assert_eq!(i, 1);
        assert!((r - 0.5).abs() < 1e-6);
    }

    #[test]
    fn two_dimensional_density_matches_sampling() {
        let weights = [0.0, 1.0, 2.0, 3.0, 0.0, 0.0, 5.0, 1.0, 1.0];
        let d = Distribution2D::new(&weights, 3, 3).expect("valid");
        let total: f32 = weights.iter().sum();
        let mut counts = [0u32; 9];
        let mut rng = Pcg32::new(2, 1);
        let n = 90_000;
        for _ in 0..n {
            let (p, pdf) = d.sample(rng.next_2d());
            assert!((pdf - d.pdf(p)).abs() <= 1e-4 * pdf);
            let cell = (p.y * 3.0) as usize * 3 + (p.x * 3.0) as usize;
            assert!((pdf - weights[cell] / total * 9.0).abs() < 1e-4);
            counts[cell] += 1;
        }
        for (cell, &c) in counts.iter().enumerate() {
            let expected = f64::from(weights[cell] / total) * f64::from(n);
            assert!((f64::from(c) - expected).abs() < 4.0 * expected.sqrt() + 1.0);
        }
        assert!(Distribution2D::new(&weights, 2, 3).is_none());
    }
}
