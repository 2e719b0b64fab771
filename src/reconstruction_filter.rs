//! Pixel reconstruction filters, with Mitsuba 3's definitions (`src/rfilters/{box,tent,gaussian}.cpp`):
//! a sample at film position `p` adds `w(p − c)·L` and `w(p − c)` to every pixel whose centre `c` lies
//! within the filter's radius, and a pixel's value is the ratio of the two sums. The 2D weight is separable,
//! `w(dx, dy) = w₁(dx)·w₁(dy)`.

/// A separable reconstruction filter.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub enum ReconstructionFilter {
    /// Each sample counts for the pixel it falls in (radius ½): a plain per-pixel average.
    #[default]
    Box,
    /// `w₁(x) = max(0, 1 − |x|/radius)`; Mitsuba's default radius is 1.
    Tent {
        /// Radius in pixels.
        radius: f32,
    },
    /// A truncated Gaussian, `w₁(x) = max(0, exp(−x²/2σ²) − exp(−r²/2σ²))` with `r = 4σ`; Mitsuba's default
    /// σ is 0.5 (radius 2).
    Gaussian {
        /// Standard deviation in pixels.
        stddev: f32,
    },
}

impl ReconstructionFilter {
    /// Mitsuba's `tent` with its default radius.
    pub const TENT: Self = Self::Tent { radius: 1.0 };
    /// Mitsuba's `gaussian` with its default standard deviation.
    pub const GAUSSIAN: Self = Self::Gaussian { stddev: 0.5 };

    /// Half-width of the support, in pixels.
    #[must_use]
    pub fn radius(&self) -> f32 {
        match *self {
            Self::Box => 0.5,
            Self::Tent { radius } => radius,
            Self::Gaussian { stddev } => 4.0 * stddev,
        }
    }

    /// The one-dimensional weight at offset `x` from a pixel centre.
    #[inline]
    #[must_use]
    pub fn weight_1d(&self, x: f32) -> f32 {
        match *self {
            Self::Box => {
                if x.abs() <= 0.5 {
                    1.0
                } else {
                    0.0
                }
            }
            Self::Tent { radius } => (1.0 - x.abs() / radius).max(0.0),
            Self::Gaussian { stddev } => {
                let alpha = -1.0 / (2.0 * stddev * stddev);
                let radius = 4.0 * stddev;
                ((alpha * x * x).exp() - (alpha * radius * radius).exp()).max(0.0)
            }
        }
    }

    /// The separable 2D weight.
    #[inline]
    #[must_use]
    pub fn weight(&self, dx: f32, dy: f32) -> f32 {
        self.weight_1d(dx) * self.weight_1d(dy)
    }

    /// Whether samples only ever count for their own pixel (then the film needs no splatting).
    #[must_use]
    pub fn is_box(&self) -> bool {
        matches!(self, Self::Box)
    }

    /// Short name, as Mitsuba spells it (recorded in the EXR header).
    #[must_use]
    pub fn name(&self) -> &'static str {
        match self {
            Self::Box => "box",
            Self::Tent { .. } => "tent",
            Self::Gaussian { .. } => "gaussian",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weights_follow_mitsuba() {
        let tent = ReconstructionFilter::TENT;
        assert_eq!(tent.weight_1d(0.0), 1.0);
        assert_eq!(tent.weight_1d(0.5), 0.5);
        assert_eq!(tent.weight_1d(1.5), 0.0);
        let gaussian = ReconstructionFilter::GAUSSIAN;
        assert_eq!(gaussian.radius(), 2.0);
        let expected = 1.0 - (-8.0f32).exp();
        assert!((gaussian.weight_1d(0.0) - expected).abs() < 1e-6);
        assert_eq!(gaussian.weight_1d(2.0), 0.0);
        assert!(gaussian.weight_1d(1.0) > gaussian.weight_1d(1.5));
        assert_eq!(ReconstructionFilter::Box.weight(0.4, -0.5), 1.0);
        assert_eq!(ReconstructionFilter::Box.weight(0.6, 0.0), 0.0);
    }
}
