//! The wavelengths one camera sample carries: `N` hero wavelengths (Wilkie et al. 2014, "Hero Wavelength
//! Spectral Sampling"; four by default, [`WavelengthCount`] lists the counts prism renders with),
//! importance-sampled over the visible range with the density of Radziszewski, Boryczko and Alda 2009, "An
//! improved technique for full spectral rendering", as pbrt-v4 does, here in a tabulated form: its inverse
//! CDF at 256 equal steps of probability, linear in between, so the density drawn with is the analytic
//! one averaged over each step.

use std::sync::LazyLock;

use super::cie::{CIE_Y_INTEGRAL_NM, WAVELENGTH_MAX_NM, WAVELENGTH_MIN_NM, cie_xyz_and_white};

/// Wavelengths per sample of the default spectral variant, and so components of a
/// [`super::SampledSpectrum`] (and of [`SampledWavelengths`]).
pub const WAVELENGTH_SAMPLES: usize = 4;

/// How many hero wavelengths each camera sample of a spectral render carries: one of the counts the
/// render entry is compiled for (each is a monomorphized instance of the integrators, so the set is kept
/// small). More wavelengths per sample cost more per sample and give less colour noise per sample.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum WavelengthCount {
    /// One wavelength per sample (pure importance sampling, no stratification).
    One,
    /// Two wavelengths, half the range apart in primary sample space.
    Two,
    /// Four wavelengths (the default: pbrt-v4's `NSpectrumSamples`).
    #[default]
    Four,
    /// Eight wavelengths.
    Eight,
}

impl WavelengthCount {
    /// Every count, smallest first.
    pub const ALL: [Self; 4] = [Self::One, Self::Two, Self::Four, Self::Eight];

    /// The number of wavelengths.
    #[must_use]
    pub const fn count(self) -> usize {
        match self {
            Self::One => 1,
            Self::Two => 2,
            Self::Four => 4,
            Self::Eight => 8,
        }
    }

    /// The variant for `count` wavelengths, if prism renders with that many.
    #[must_use]
    pub fn from_count(count: usize) -> Option<Self> {
        Self::ALL.into_iter().find(|c| c.count() == count)
    }

    /// The counts, comma-separated (`1, 2, 4, 8`), for error messages.
    #[must_use]
    pub fn list() -> String {
        Self::ALL.map(|c| c.count().to_string()).join(", ")
    }
}

/// Centre of the visible-range density, nm (Radziszewski et al.: `sech²(a(λ − 538 nm))`).
const VISIBLE_CENTRE_NM: f64 = 538.0;
/// Its inverse width, 1/nm.
const VISIBLE_RATE_PER_NM: f64 = 0.0072;

/// Segments of equal probability in the tabulated inverse CDF (a power of two: the top bits of a
/// fixed-point fraction pick one).
const VISIBLE_SEGMENTS: usize = 256;
const _: () = assert!(VISIBLE_SEGMENTS.is_power_of_two());

/// One segment of the tabulated inverse CDF: `u ∈ [k/K, (k+1)/K)` maps linearly onto the segment's
/// span `[start_nm, next knot)` (its width is `inverse_pdf_nm / K`, exactly), so the density there is
/// the constant `1/(K · width)`.
#[derive(Clone, Copy, Debug)]
#[repr(C, align(16))]
struct VisibleSegment {
    start_nm: f32,
    /// `1/pdf_per_nm` (`K` times the segment's width), nm: the film's weight multiplies by it where it
    /// would divide.
    inverse_pdf_nm: f32,
    pdf_per_nm: f32,
    /// The longest wavelength the segment gives: just below the next knot (whose own density is the
    /// next segment's), 830 nm for the last.
    limit_nm: f32,
}

/// The visible-range density's inverse CDF, tabulated: wavelengths are drawn without a logarithm or a
/// division, and with the exact density of the draw (piecewise constant, from the same table).
struct VisibleTable {
    segments: [VisibleSegment; VISIBLE_SEGMENTS],
}

/// The analytic inverse CDF of Radziszewski et al.'s density `a·sech²(a(λ − μ))` restricted to
/// 360–830 nm, at `u ∈ [0, 1]`: `λ = μ + atanh(tanh(a(λ_min − μ)) + u·(tanh(a(λ_max − μ)) −
/// tanh(a(λ_min − μ))))/a` (the CDF is linear in `tanh(a(λ − μ))`). The table's knots, in `f64`.
fn analytic_inverse_cdf_nm(u: f64) -> f64 {
    let at = |wavelength_nm: f32| {
        (VISIBLE_RATE_PER_NM * (f64::from(wavelength_nm) - VISIBLE_CENTRE_NM)).tanh()
    };
    let (low, high) = (at(WAVELENGTH_MIN_NM), at(WAVELENGTH_MAX_NM));
    VISIBLE_CENTRE_NM + (low + u * (high - low)).atanh() / VISIBLE_RATE_PER_NM
}

static VISIBLE_TABLE: LazyLock<VisibleTable> = LazyLock::new(|| {
    let knot_nm = |k: usize| match k {
        0 => WAVELENGTH_MIN_NM,
        VISIBLE_SEGMENTS => WAVELENGTH_MAX_NM,
        _ => analytic_inverse_cdf_nm(k as f64 / VISIBLE_SEGMENTS as f64) as f32,
    };
    VisibleTable {
        segments: std::array::from_fn(|k| {
            let (start_nm, end_nm) = (knot_nm(k), knot_nm(k + 1));
            // Exact: adjacent knots are within a factor of two of each other, and K is a power of two.
            let inverse_pdf_nm = VISIBLE_SEGMENTS as f32 * (end_nm - start_nm);
            VisibleSegment {
                start_nm,
                inverse_pdf_nm,
                pdf_per_nm: 1.0 / inverse_pdf_nm,
                limit_nm: if k + 1 == VISIBLE_SEGMENTS {
                    end_nm
                } else {
                    end_nm.next_down()
                },
            }
        }),
    }
});

impl VisibleTable {
    /// The segment holding the 32-bit fixed-point fraction `u` (`u / 2³²` ∈ [0, 1)), and `u`'s fraction
    /// of the way through it: the top eight bits are the segment, the other 24 the fraction (exact in
    /// `f32`), so this needs no float-to-integer conversion (`fixed_point` makes the one a sample needs).
    #[inline(always)]
    fn locate(&self, u: u32) -> (&VisibleSegment, f32) {
        const FRACTION_BITS: u32 = 32 - VISIBLE_SEGMENTS.trailing_zeros();
        let index = (u >> FRACTION_BITS) as usize;
        let fraction =
            (u & ((1 << FRACTION_BITS) - 1)) as f32 * (1.0 / (1 << FRACTION_BITS) as f32);
        (&self.segments[index], fraction)
    }

    /// The wavelength drawn at the fixed-point fraction `u` ([`fixed_point`]), the density of the draw
    /// and its inverse, all from one table entry. The wavelength stays within its segment, so
    /// [`visible_wavelength_pdf`] of it is the density returned.
    #[inline(always)]
    fn sample(&self, u: u32) -> (f32, f32, f32) {
        let (segment, fraction) = self.locate(u);
        // `inverse_pdf_nm / K` is the segment's width, exactly.
        let width_nm = segment.inverse_pdf_nm * (1.0 / VISIBLE_SEGMENTS as f32);
        (
            (segment.start_nm + fraction * width_nm).min(segment.limit_nm),
            segment.pdf_per_nm,
            segment.inverse_pdf_nm,
        )
    }
}

/// `u ∈ [0, 1)` as a 32-bit fixed-point fraction, truncated (exact for `u ≥ 2⁻⁹`: an `f32` has 24
/// significant bits).
#[inline(always)]
fn fixed_point(u: f32) -> u32 {
    // Saturating: a `u` of 1 or more (never given) would be the last fraction.
    (f64::from(u) * 4_294_967_296.0) as u32
}

/// Density (per nm) of [`sample_visible_wavelength`] on 360–830 nm, zero outside: Radziszewski et al.'s
/// `a·sech²(a(λ − μ))`, normalised to the range, averaged over each of 256 segments of equal probability
/// (the density of drawing by the tabulated inverse CDF). Segments are ~1 nm wide near the centre, where
/// this is the analytic density to 0.2 % over 500–600 nm, and 15 nm at the red end, where it departs by up
/// to 12 %: the
/// draw stays exact for its own density, which still follows the product of the colour-matching
/// functions with a typical illuminant, so the film's estimate of XYZ keeps its low variance.
#[must_use]
pub fn visible_wavelength_pdf(wavelength_nm: f32) -> f32 {
    if !(WAVELENGTH_MIN_NM..=WAVELENGTH_MAX_NM).contains(&wavelength_nm) {
        return 0.0;
    }
    let segments = &VISIBLE_TABLE.segments;
    // The last segment starting at or before the wavelength.
    let index = segments
        .partition_point(|s| s.start_nm <= wavelength_nm)
        .saturating_sub(1);
    segments[index].pdf_per_nm
}

/// `1/(λ_max − λ_min)`, per nm: the scale of the upsampling polynomials' normalised wavelength.
const INVERSE_RANGE_PER_NM: f32 = 1.0 / (WAVELENGTH_MAX_NM - WAVELENGTH_MIN_NM);

/// A wavelength (nm) drawn from [`visible_wavelength_pdf`] at `u ∈ [0, 1)`, by its tabulated inverse CDF.
#[inline]
#[must_use]
pub fn sample_visible_wavelength(u: f32) -> f32 {
    VISIBLE_TABLE.sample(fixed_point(u)).0
}

/// The film's weight `x̄ȳz̄(λ) / (N p(λ) ∫ȳ)` of a wavelength drawn among `count` with density
/// `1/inverse_pdf_nm`.
#[inline(always)]
fn film_weight(matching: [f32; 3], inverse_pdf_nm: f32, count: usize) -> [f32; 3] {
    let scale = inverse_pdf_nm * (1.0 / (count as f32 * CIE_Y_INTEGRAL_NM));
    matching.map(|m| m * scale)
}

/// The `N` hero wavelengths of one sample and the density each was drawn with, plus what every spectral
/// evaluation of the sample needs at them, looked up once per sample rather than once per use.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HeroWavelengths<const N: usize> {
    wavelength_nm: [f32; N],
    pdf_per_nm: [f32; N],
    /// `(λ − 360 nm)/(470 nm)`, the variable of the RGB-upsampling polynomials.
    normalised: [f32; N],
    /// D65 of luminance 1 at each wavelength (white light).
    white_light: [f32; N],
    /// `x̄ȳz̄(λᵢ) / (N p(λᵢ) ∫ȳ)`: the film's Monte Carlo weight of each wavelength's value.
    film_weight: [[f32; 3]; N],
}

/// The wavelengths of the default spectral variant: [`WAVELENGTH_SAMPLES`] (four) per sample.
pub type SampledWavelengths = HeroWavelengths<WAVELENGTH_SAMPLES>;

impl<const N: usize> HeroWavelengths<N> {
    /// `N` wavelengths from one uniform number, as pbrt-v4's `SampledWavelengths::SampleVisible`: the first
    /// (the hero) is importance-sampled at `u`, the `i`-th at `u + i/N` (wrapped into [0, 1)), so they are
    /// stratified over the visible density (Wilkie et al.'s rotation in primary sample space). Each shifted
    /// number is uniform on its own, so each wavelength's density is [`visible_wavelength_pdf`] and the
    /// film's estimate `(1/N) Σᵢ L(λᵢ) x̄ȳz̄(λᵢ) / p(λᵢ)` is unbiased for every `N`.
    #[must_use]
    pub fn sample_visible(u: f32) -> Self {
        let mut wavelengths = Self {
            wavelength_nm: [0.0; N],
            pdf_per_nm: [0.0; N],
            normalised: [0.0; N],
            white_light: [0.0; N],
            film_weight: [[0.0; 3]; N],
        };
        // `u + i/N` wrapped into [0, 1) is a wrapping sum in fixed point, exact for the counts prism
        // renders with (N divides 2³²).
        let fixed = fixed_point(u);
        let stride = ((1u64 << 32) / N as u64) as u32;
        let table = &*VISIBLE_TABLE;
        for i in 0..N {
            let shifted = fixed.wrapping_add(stride.wrapping_mul(i as u32));
            let (wavelength_nm, pdf, inverse_pdf_nm) = table.sample(shifted);
            let (matching, white_light) = cie_xyz_and_white(wavelength_nm);
            wavelengths.wavelength_nm[i] = wavelength_nm;
            wavelengths.pdf_per_nm[i] = pdf;
            wavelengths.normalised[i] = (wavelength_nm - WAVELENGTH_MIN_NM) * INVERSE_RANGE_PER_NM;
            wavelengths.white_light[i] = white_light;
            wavelengths.film_weight[i] = film_weight(matching, inverse_pdf_nm, N);
        }
        wavelengths
    }

    /// Each wavelength as `(λ − 360 nm)/(470 nm)`.
    #[inline]
    #[must_use]
    pub fn normalised(&self) -> [f32; N] {
        self.normalised
    }

    /// White light, D65 of luminance 1, at each wavelength.
    #[inline]
    #[must_use]
    pub fn white_light(&self) -> [f32; N] {
        self.white_light
    }

    /// The film's weight of each wavelength's value: `x̄ȳz̄(λᵢ) / (N p(λᵢ) ∫ȳ)`, so that `Σᵢ Lᵢ wᵢ` is the
    /// sample's estimate of XYZ.
    #[inline]
    #[must_use]
    pub fn film_weight(&self) -> [[f32; 3]; N] {
        self.film_weight
    }

    /// The wavelengths, nm.
    #[inline]
    #[must_use]
    pub fn wavelength_nm(&self) -> [f32; N] {
        self.wavelength_nm
    }

    /// The density each wavelength was drawn with, per nm.
    #[inline]
    #[must_use]
    pub fn pdf_per_nm(&self) -> [f32; N] {
        self.pdf_per_nm
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::radiance::spectral::cie::cie_xyz;

    /// The analytic CDF, the inverse of [`analytic_inverse_cdf_nm`].
    fn analytic_cdf(wavelength_nm: f64) -> f64 {
        let at = |w: f64| (VISIBLE_RATE_PER_NM * (w - VISIBLE_CENTRE_NM)).tanh();
        let (low, high) = (
            at(f64::from(WAVELENGTH_MIN_NM)),
            at(f64::from(WAVELENGTH_MAX_NM)),
        );
        (at(wavelength_nm) - low) / (high - low)
    }

    #[test]
    fn the_table_holds_the_analytic_inverse_cdf_at_equal_steps_of_probability() {
        let segments = &VISIBLE_TABLE.segments;
        assert_eq!(segments[0].start_nm, WAVELENGTH_MIN_NM);
        let width = |s: &VisibleSegment| s.inverse_pdf_nm / VISIBLE_SEGMENTS as f32;
        let last = segments[VISIBLE_SEGMENTS - 1];
        assert_eq!(last.start_nm + width(&last), WAVELENGTH_MAX_NM);
        assert_eq!(last.limit_nm, WAVELENGTH_MAX_NM);
        for (k, segment) in segments.iter().enumerate() {
            let expected = k as f64 / VISIBLE_SEGMENTS as f64;
            assert!((analytic_cdf(f64::from(segment.start_nm)) - expected).abs() < 1e-6);
            // Each segment holds probability 1/K, and the inverse is the inverse.
            let probability = f64::from(segment.pdf_per_nm) * f64::from(width(segment));
            assert!((probability * VISIBLE_SEGMENTS as f64 - 1.0).abs() < 1e-6);
            assert!((segment.pdf_per_nm * segment.inverse_pdf_nm - 1.0).abs() < 1e-6);
            if k > 0 {
                let previous = segments[k - 1];
                assert_eq!(previous.start_nm + width(&previous), segment.start_nm);
                assert_eq!(previous.limit_nm, segment.start_nm.next_down());
            }
        }
    }

    #[test]
    fn a_draw_keeps_to_its_segment_and_its_density() {
        // The ends of every segment, the last fraction below the next knot included (which rounds onto
        // that knot without the limit): the wavelength's density is the segment's.
        for (k, segment) in VISIBLE_TABLE.segments.iter().enumerate() {
            let first = (k as u32) << 24;
            for u in [first, first + 1, first + 0x00FF_FFFF, first + 0x00FF_FFFE] {
                let (wavelength_nm, pdf, inverse_pdf_nm) = VISIBLE_TABLE.sample(u);
                assert!(wavelength_nm >= segment.start_nm && wavelength_nm <= segment.limit_nm);
                assert_eq!(pdf.to_bits(), segment.pdf_per_nm.to_bits());
                assert_eq!(inverse_pdf_nm.to_bits(), segment.inverse_pdf_nm.to_bits());
                assert_eq!(
                    visible_wavelength_pdf(wavelength_nm).to_bits(),
                    pdf.to_bits(),
                    "u {u:#x}"
                );
            }
            let below = (((k + 1) as f32) / VISIBLE_SEGMENTS as f32).next_down();
            let wavelength_nm = sample_visible_wavelength(below);
            assert_eq!(
                visible_wavelength_pdf(wavelength_nm),
                segment.pdf_per_nm,
                "segment {k}"
            );
        }
    }

    #[test]
    fn fixed_point_fractions_are_exact() {
        assert_eq!(fixed_point(0.0), 0);
        assert_eq!(fixed_point(0.5), 1 << 31);
        assert_eq!(fixed_point(0.75), 3 << 30);
        let below_one = 1.0f32.next_down();
        assert_eq!(fixed_point(below_one), u32::MAX - 0xFF);
        // The segment and the fraction within it are u's: u = (k + fraction)/K.
        for u in [0.0f32, 1e-7, 0.3, 0.5, 0.77, below_one] {
            let (segment, fraction) = VISIBLE_TABLE.locate(fixed_point(u));
            let index = VISIBLE_TABLE
                .segments
                .iter()
                .position(|s| std::ptr::eq(s, segment))
                .unwrap_or(usize::MAX);
            let rebuilt = (index as f64 + f64::from(fraction)) / VISIBLE_SEGMENTS as f64;
            let truncation = f64::from(u) - rebuilt;
            assert!((0.0..2f64.powi(-32)).contains(&truncation), "{u}");
        }
    }

    #[test]
    fn the_tabulated_density_follows_the_analytic_one() {
        // Near the centre the segments are ~1 nm wide and the density is the analytic one to 0.2 % over
        // 500–600 nm (0.16 % at 600 nm); at the red end, where a segment spans 15 nm, to 12 %.
        let analytic_pdf = |w: f64| {
            let step = 1e-3;
            (analytic_cdf(w + step) - analytic_cdf(w - step)) / (2.0 * step)
        };
        for (wavelength_nm, tolerance) in [
            (538.0, 1e-3),
            (500.0, 1e-3),
            (600.0, 2.5e-3),
            (380.0, 0.05),
            (820.0, 0.15),
        ] {
            let tabulated = f64::from(visible_wavelength_pdf(wavelength_nm));
            let analytic = analytic_pdf(f64::from(wavelength_nm));
            assert!(
                (tabulated / analytic - 1.0).abs() < tolerance,
                "{wavelength_nm} nm: {tabulated} vs {analytic}"
            );
        }
        assert_eq!(visible_wavelength_pdf(359.0), 0.0);
        assert_eq!(visible_wavelength_pdf(831.0), 0.0);
        assert_eq!(visible_wavelength_pdf(f32::NAN), 0.0);
    }

    #[test]
    fn the_visible_density_integrates_to_one() {
        let steps = 47_000;
        let step_nm = (WAVELENGTH_MAX_NM - WAVELENGTH_MIN_NM) / steps as f32;
        let total: f64 = (0..steps)
            .map(|i| {
                f64::from(visible_wavelength_pdf(
                    WAVELENGTH_MIN_NM + (i as f32 + 0.5) * step_nm,
                )) * f64::from(step_nm)
            })
            .sum();
        assert!((total - 1.0).abs() < 1e-4, "{total}");
    }

    #[test]
    fn sampling_inverts_the_cdf() {
        // The CDF at the sampled wavelength, integrated numerically, is the uniform number it came from.
        for u in [0.0, 0.1, 0.25, 0.5, 0.9, 0.999] {
            let wavelength_nm = sample_visible_wavelength(u);
            let steps = 20_000;
            let step_nm = (wavelength_nm - WAVELENGTH_MIN_NM) / steps as f32;
            let cdf: f64 = (0..steps)
                .map(|i| {
                    f64::from(visible_wavelength_pdf(
                        WAVELENGTH_MIN_NM + (i as f32 + 0.5) * step_nm,
                    )) * f64::from(step_nm)
                })
                .sum();
            assert!((cdf - f64::from(u)).abs() < 1e-4, "u {u}: cdf {cdf}");
        }
    }

    #[test]
    fn hero_wavelengths_are_stratified_and_in_range() {
        let w = SampledWavelengths::sample_visible(0.3);
        let expected = [0.3, 0.55, 0.8, 0.05].map(sample_visible_wavelength);
        for (a, b) in w.wavelength_nm().iter().zip(expected) {
            assert!((a - b).abs() < 1e-3);
            assert!((WAVELENGTH_MIN_NM..=WAVELENGTH_MAX_NM).contains(a));
        }
        assert!(w.pdf_per_nm().iter().all(|&p| p > 0.0));
    }

    fn check_phased<const N: usize>() {
        for k in 0..10_000 {
            let u = k as f32 / 10_000.0;
            let w = HeroWavelengths::<N>::sample_visible(u);
            for i in 0..N {
                // `u + i/N` wrapped, in fixed point; the float sum would round.
                let shifted =
                    fixed_point(u).wrapping_add(((i as u64) << 32).div_euclid(N as u64) as u32);
                let (wavelength_nm, _, _) = VISIBLE_TABLE.sample(shifted);
                assert_eq!(
                    w.wavelength_nm()[i].to_bits(),
                    wavelength_nm.to_bits(),
                    "u {u}"
                );
                assert!((WAVELENGTH_MIN_NM..=WAVELENGTH_MAX_NM).contains(&wavelength_nm));
                let pdf = w.pdf_per_nm()[i];
                assert_eq!(
                    pdf.to_bits(),
                    visible_wavelength_pdf(wavelength_nm).to_bits(),
                    "u {u}"
                );
                let normalised = (wavelength_nm - WAVELENGTH_MIN_NM) * INVERSE_RANGE_PER_NM;
                assert_eq!(w.normalised()[i].to_bits(), normalised.to_bits(), "u {u}");
                let (matching, white_light) = cie_xyz_and_white(wavelength_nm);
                assert_eq!(w.white_light()[i].to_bits(), white_light.to_bits(), "u {u}");
                let film = matching.map(|m| m / (N as f32 * pdf * CIE_Y_INTEGRAL_NM));
                for (a, b) in w.film_weight()[i].iter().zip(film) {
                    assert!((a - b).abs() <= 1e-6 * b.abs(), "u {u}");
                }
            }
        }
    }

    #[test]
    fn each_wavelength_of_a_sample_is_the_single_draw_with_its_own_density() {
        check_phased::<1>();
        check_phased::<2>();
        check_phased::<4>();
        check_phased::<8>();
    }

    fn check_stratification<const N: usize>(u: f32) {
        let w = HeroWavelengths::<N>::sample_visible(u);
        for i in 0..N {
            let shifted = (u + i as f32 / N as f32).fract();
            let expected = sample_visible_wavelength(shifted);
            assert!(
                (w.wavelength_nm()[i] - expected).abs() < 1e-3,
                "N = {N}, i = {i}"
            );
            let pdf = visible_wavelength_pdf(w.wavelength_nm()[i]);
            assert!(
                (w.pdf_per_nm()[i] - pdf).abs() < 1e-5 * pdf,
                "N = {N}, i = {i}"
            );
            let scale = 1.0 / (N as f32 * pdf * CIE_Y_INTEGRAL_NM);
            let film = cie_xyz(w.wavelength_nm()[i]).map(|m| m * scale);
            for (a, b) in w.film_weight()[i].iter().zip(film) {
                assert!((a - b).abs() <= 1e-4 * b.abs() + 1e-9, "N = {N}, i = {i}");
            }
        }
    }

    #[test]
    fn every_count_stratifies_at_equal_offsets_with_its_own_weights() {
        for u in [0.0, 0.3, 0.77] {
            check_stratification::<1>(u);
            check_stratification::<2>(u);
            check_stratification::<4>(u);
            check_stratification::<8>(u);
        }
        assert_eq!(WavelengthCount::default().count(), WAVELENGTH_SAMPLES);
        for count in WavelengthCount::ALL {
            assert_eq!(WavelengthCount::from_count(count.count()), Some(count));
        }
        assert_eq!(WavelengthCount::from_count(3), None);
        assert_eq!(WavelengthCount::list(), "1, 2, 4, 8");
    }
}
