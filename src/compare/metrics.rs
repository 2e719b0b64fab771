//! The error metrics of a test image against a reference: relMAE, RMSE, relMSE, channel mean ratios, the
//! largest absolute error and the fraction of pixels over a tolerance.

use std::borrow::Cow;

use super::downsample::{check_pixel_count, downsample};
use super::error::{CompareError, ImageRole};
use crate::output::exr_read::LinearImage;

/// The ε in relMSE's denominator `r² + ε` (Rousselle et al.'s convention, in linear radiance units squared).
pub const RELATIVE_MSE_EPSILON: f64 = 1e-2;

/// The floor added to `|r|` in the per-pixel relative error `|t − r| / (|r| + floor)`, so that near-black
/// reference pixels do not turn noise into huge relative errors.
pub const PIXEL_ERROR_FLOOR: f64 = 1e-2;

/// The default `tolerance` of [`CompareOptions`].
pub const DEFAULT_TOLERANCE: f64 = 0.05;

/// The channel names, in pixel order.
pub const CHANNEL_NAMES: [&str; 3] = ["R", "G", "B"];

/// How to compare two images.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CompareOptions {
    /// Box-filter both images over `downsample × downsample` blocks before comparing (1 = compare at full
    /// resolution); see [`downsample`].
    pub downsample: usize,
    /// A pixel counts as over the tolerance when its [pixel error](ErrorImage) exceeds this value.
    pub tolerance: f64,
}

impl Default for CompareOptions {
    fn default() -> Self {
        Self {
            downsample: 1,
            tolerance: DEFAULT_TOLERANCE,
        }
    }
}

/// Pixels with a non-finite R, G or B, counted at full resolution.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct NonFiniteCounts {
    /// Pixels non-finite in the test image.
    pub test: usize,
    /// Pixels non-finite in the reference image.
    pub reference: usize,
    /// Pixels non-finite in either image: all of them are left out of every metric.
    pub excluded: usize,
}

/// The largest absolute difference of one channel, and where it is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MaximumError {
    /// `|t − r|`.
    pub value: f64,
    /// Column of the pixel in the compared (possibly downsampled) image.
    pub x: usize,
    /// Row of the pixel in the compared image (0 is the top).
    pub y: usize,
    /// The channel: 0, 1, 2 for R, G, B (see [`CHANNEL_NAMES`]).
    pub channel: usize,
    /// The test image's value there.
    pub test: f32,
    /// The reference image's value there.
    pub reference: f32,
}

/// The per-pixel error `max over R, G, B of |t − r| / (|r| + PIXEL_ERROR_FLOOR)`, in the compared
/// (possibly downsampled) resolution, row-major with the top row first. Excluded pixels are NaN.
#[derive(Debug, Clone, PartialEq)]
pub struct ErrorImage {
    /// Width in pixels.
    pub width: usize,
    /// Height in pixels.
    pub height: usize,
    /// One error per pixel, `width × height` of them; NaN where a pixel was excluded.
    pub values: Vec<f32>,
}

impl ErrorImage {
    /// The largest finite error (0 when there is none).
    #[must_use]
    pub fn maximum(&self) -> f32 {
        self.values
            .iter()
            .copied()
            .filter(|value| value.is_finite())
            .fold(0.0, f32::max)
    }
}

/// The metrics of a test image against a reference, over the pixels finite in both.
///
/// In the field descriptions `t` is the test value and `r` the reference value of one channel of one
/// compared pixel; sums and means run over all compared pixels and their R, G and B channels (per channel
/// where a field says so).
#[derive(Debug, Clone, PartialEq)]
pub struct Comparison {
    /// The width of both input images.
    pub input_width: usize,
    /// The height of both input images.
    pub input_height: usize,
    /// The box-filter factor applied first (1 = none).
    pub downsample: usize,
    /// The width of the compared images (`⌈input_width / downsample⌉`).
    pub width: usize,
    /// The height of the compared images.
    pub height: usize,
    /// Compared pixels: those of the `width × height` that are finite in both images.
    pub compared_pixels: usize,
    /// Non-finite pixels of the inputs, at full resolution.
    pub non_finite: NonFiniteCounts,
    /// relMAE: `Σ|t − r| / Σ|r|`, that is `mean|t − r| / mean|r|`. 0 when both sums are 0, +∞ when only
    /// the reference's is.
    pub relative_mean_absolute_error: f64,
    /// `mean|t − r|`.
    pub mean_absolute_error: f64,
    /// `mean|r|`.
    pub mean_absolute_reference: f64,
    /// RMSE: `sqrt(mean (t − r)²)`.
    pub root_mean_square_error: f64,
    /// relMSE: `mean (t − r)² / (r² + ε)` with ε = [`RELATIVE_MSE_EPSILON`].
    pub relative_mean_square_error: f64,
    /// The 99th percentile (nearest rank) over compared pixels of each pixel's own relMSE (the mean of
    /// `(t − r)² / (r² + ε)` over its R, G and B): how bad the worst 1 % of pixels are, the measured
    /// counterpart of adaptive sampling's per-pixel error target (`prism render --target-error`).
    pub pixel_relative_mse_percentile_99: f64,
    /// `mean t` per channel (R, G, B).
    pub test_channel_means: [f64; 3],
    /// `mean r` per channel (R, G, B).
    pub reference_channel_means: [f64; 3],
    /// `mean t / mean r` per channel; `None` where the reference's mean is 0.
    pub channel_mean_ratios: [Option<f64>; 3],
    /// The largest `|t − r|` of any channel of any compared pixel (the first in reading order on a tie).
    pub maximum_error: MaximumError,
    /// The tolerance the pixel errors were held against.
    pub tolerance: f64,
    /// Compared pixels whose pixel error exceeds `tolerance`.
    pub pixels_over_tolerance: usize,
    /// `pixels_over_tolerance / compared_pixels`.
    pub fraction_over_tolerance: f64,
    /// Every compared pixel's error, for a [heatmap](fn@super::heatmap).
    pub pixel_errors: ErrorImage,
}

/// Compares `test` with `reference` (see [`Comparison`] for the metrics).
///
/// Only R, G and B take part; alpha is ignored and colour is compared as stored (premultiplied, by the
/// OpenEXR convention). A pixel with a non-finite R, G or B in either image is counted in
/// [`Comparison::non_finite`] and left out of both images before anything else, downsampling included.
///
/// # Errors
///
/// [`CompareError::SizeMismatch`] when the images differ in size, [`CompareError::ZeroDownsampleFactor`],
/// [`CompareError::InvalidTolerance`] for a negative or non-finite tolerance,
/// [`CompareError::PixelCountMismatch`] for an image whose pixel list does not match its size, and
/// [`CompareError::NoComparablePixels`] when no pixel is finite in both images.
pub fn compare(
    test: &LinearImage,
    reference: &LinearImage,
    options: &CompareOptions,
) -> Result<Comparison, CompareError> {
    if (test.width, test.height) != (reference.width, reference.height) {
        return Err(CompareError::SizeMismatch {
            test_width: test.width,
            test_height: test.height,
            reference_width: reference.width,
            reference_height: reference.height,
        });
    }
    check_pixel_count(test, ImageRole::Test)?;
    check_pixel_count(reference, ImageRole::Reference)?;
    if options.downsample == 0 {
        return Err(CompareError::ZeroDownsampleFactor);
    }
    if !(options.tolerance >= 0.0 && options.tolerance.is_finite()) {
        return Err(CompareError::InvalidTolerance {
            tolerance: options.tolerance,
        });
    }

    let (input_width, input_height) = (test.width, test.height);
    let non_finite = count_non_finite(test, reference);
    let pixels = test.pixels.len();
    if non_finite.excluded == pixels {
        return Err(CompareError::NoComparablePixels {
            pixels,
            excluded: non_finite.excluded,
        });
    }

    // Downsample with a pixel excluded from both images when it is non-finite in either, so that both
    // block averages cover the same pixels.
    let (test, reference) = if options.downsample == 1 {
        (Cow::Borrowed(test), Cow::Borrowed(reference))
    } else if non_finite.excluded == 0 {
        (
            Cow::Owned(downsample(test, options.downsample)?),
            Cow::Owned(downsample(reference, options.downsample)?),
        )
    } else {
        let mut test = test.clone();
        let mut reference = reference.clone();
        for (t, r) in test.pixels.iter_mut().zip(&mut reference.pixels) {
            if !(is_finite(t) && is_finite(r)) {
                *t = [f32::NAN; 4];
                *r = [f32::NAN; 4];
            }
        }
        (
            Cow::Owned(downsample(&test, options.downsample)?),
            Cow::Owned(downsample(&reference, options.downsample)?),
        )
    };

    let mut sums = Sums::default();
    let mut maximum: Option<MaximumError> = None;
    let mut pixels_over_tolerance = 0;
    let mut errors = Vec::with_capacity(test.pixels.len());
    let mut pixel_relative_square_errors = Vec::with_capacity(test.pixels.len());
    for (index, (t, r)) in test.pixels.iter().zip(&reference.pixels).enumerate() {
        if !(is_finite(t) && is_finite(r)) {
            errors.push(f32::NAN);
            continue;
        }
        sums.pixels += 1;
        let mut pixel_error = 0.0_f64;
        let mut pixel_relative_square_error = 0.0_f64;
        for channel in 0..3 {
            let t = t[channel];
            let r = r[channel];
            let (test_value, reference_value) = (f64::from(t), f64::from(r));
            let difference = test_value - reference_value;
            let absolute = difference.abs();
            sums.absolute_error += absolute;
            sums.absolute_reference += reference_value.abs();
            sums.square_error += difference * difference;
            let relative_square_error = difference * difference
                / (reference_value * reference_value + RELATIVE_MSE_EPSILON);
            sums.relative_square_error += relative_square_error;
            pixel_relative_square_error += relative_square_error / 3.0;
            sums.test[channel] += test_value;
            sums.reference[channel] += reference_value;
            pixel_error = pixel_error.max(absolute / (reference_value.abs() + PIXEL_ERROR_FLOOR));
            if maximum.is_none_or(|maximum| absolute > maximum.value) {
                maximum = Some(MaximumError {
                    value: absolute,
                    x: index % test.width,
                    y: index / test.width,
                    channel,
                    test: t,
                    reference: r,
                });
            }
        }
        if pixel_error > options.tolerance {
            pixels_over_tolerance += 1;
        }
        errors.push(pixel_error as f32);
        pixel_relative_square_errors.push(pixel_relative_square_error);
    }
    pixel_relative_square_errors.sort_unstable_by(f64::total_cmp);
    let rank = (0.99 * pixel_relative_square_errors.len() as f64).ceil() as usize;
    let pixel_relative_mse_percentile_99 = pixel_relative_square_errors
        .get(rank.clamp(1, pixel_relative_square_errors.len().max(1)) - 1)
        .copied()
        .unwrap_or(0.0);
    let Some(maximum_error) = maximum else {
        // Unreachable: some input pixel was finite in both, so the block that holds it is too.
        return Err(CompareError::NoComparablePixels {
            pixels,
            excluded: non_finite.excluded,
        });
    };

    let samples = (3 * sums.pixels) as f64;
    let relative_mean_absolute_error = if sums.absolute_reference > 0.0 {
        sums.absolute_error / sums.absolute_reference
    } else if sums.absolute_error == 0.0 {
        0.0
    } else {
        f64::INFINITY
    };
    let per_pixel = |sum: f64| sum / sums.pixels as f64;
    let channel_mean_ratios = std::array::from_fn(|channel| {
        let reference = sums.reference[channel];
        (reference != 0.0).then(|| sums.test[channel] / reference)
    });
    Ok(Comparison {
        input_width,
        input_height,
        downsample: options.downsample,
        width: test.width,
        height: test.height,
        compared_pixels: sums.pixels,
        non_finite,
        relative_mean_absolute_error,
        mean_absolute_error: sums.absolute_error / samples,
        mean_absolute_reference: sums.absolute_reference / samples,
        root_mean_square_error: (sums.square_error / samples).sqrt(),
        relative_mean_square_error: sums.relative_square_error / samples,
        pixel_relative_mse_percentile_99,
        test_channel_means: sums.test.map(per_pixel),
        reference_channel_means: sums.reference.map(per_pixel),
        channel_mean_ratios,
        maximum_error,
        tolerance: options.tolerance,
        pixels_over_tolerance,
        fraction_over_tolerance: pixels_over_tolerance as f64 / sums.pixels as f64,
        pixel_errors: ErrorImage {
            width: test.width,
            height: test.height,
            values: errors,
        },
    })
}

/// Running sums over the compared pixels (f64, so that millions of f32 values add up without drift).
#[derive(Default)]
struct Sums {
    pixels: usize,
    absolute_error: f64,
    absolute_reference: f64,
    square_error: f64,
    relative_square_error: f64,
    test: [f64; 3],
    reference: [f64; 3],
}

/// Whether R, G and B are all finite.
fn is_finite(pixel: &[f32; 4]) -> bool {
    pixel[..3].iter().all(|value| value.is_finite())
}

/// Counts the pixels with a non-finite R, G or B in each image and in either.
fn count_non_finite(test: &LinearImage, reference: &LinearImage) -> NonFiniteCounts {
    let mut counts = NonFiniteCounts::default();
    for (t, r) in test.pixels.iter().zip(&reference.pixels) {
        let (test_finite, reference_finite) = (is_finite(t), is_finite(r));
        counts.test += usize::from(!test_finite);
        counts.reference += usize::from(!reference_finite);
        counts.excluded += usize::from(!(test_finite && reference_finite));
    }
    counts
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A `width × height` image from per-pixel R, G, B values, with alpha 1.
    fn image(width: usize, height: usize, pixels: &[[f32; 3]]) -> LinearImage {
        assert_eq!(pixels.len(), width * height);
        LinearImage {
            width,
            height,
            pixels: pixels.iter().map(|&[r, g, b]| [r, g, b, 1.0]).collect(),
        }
    }

    fn grey(width: usize, height: usize, values: &[f32]) -> LinearImage {
        let pixels: Vec<[f32; 3]> = values.iter().map(|&v| [v; 3]).collect();
        image(width, height, &pixels)
    }

    fn default_compare(test: &LinearImage, reference: &LinearImage) -> Comparison {
        compare(test, reference, &CompareOptions::default()).expect("comparable")
    }

    #[test]
    fn identical_images_give_zero_error() {
        let reference = image(2, 1, &[[0.5, 1.0, 2.0], [0.0, 3.0, 0.25]]);
        let result = default_compare(&reference, &reference);
        assert_eq!(result.relative_mean_absolute_error, 0.0);
        assert_eq!(result.mean_absolute_error, 0.0);
        assert_eq!(result.root_mean_square_error, 0.0);
        assert_eq!(result.relative_mean_square_error, 0.0);
        assert_eq!(result.channel_mean_ratios, [Some(1.0); 3]);
        assert_eq!(result.maximum_error.value, 0.0);
        assert_eq!((result.maximum_error.x, result.maximum_error.y), (0, 0));
        assert_eq!(result.pixels_over_tolerance, 0);
        assert_eq!(result.fraction_over_tolerance, 0.0);
        assert_eq!(result.pixel_errors.values, [0.0, 0.0]);
        assert_eq!(result.pixel_errors.maximum(), 0.0);
        assert_eq!(result.non_finite, NonFiniteCounts::default());
        assert_eq!(result.compared_pixels, 2);
        assert_eq!((result.width, result.height), (2, 1));
        assert_eq!((result.input_width, result.input_height), (2, 1));
    }

    #[test]
    fn ten_percent_brighter_gives_relmae_exactly_one_tenth() {
        let reference = grey(2, 2, &[10.0, 20.0, 30.0, 40.0]);
        let test = grey(2, 2, &[11.0, 22.0, 33.0, 44.0]);
        let result = default_compare(&test, &reference);
        assert_eq!(result.relative_mean_absolute_error, 0.1);
        assert_eq!(result.channel_mean_ratios, [Some(1.1); 3]);
        assert_eq!(result.mean_absolute_error, 2.5);
        assert_eq!(result.mean_absolute_reference, 25.0);
        assert_eq!(result.test_channel_means, [27.5; 3]);
        assert_eq!(result.reference_channel_means, [25.0; 3]);
        assert_eq!(result.root_mean_square_error, 7.5_f64.sqrt());
        let expected_relative_mse = [10.0_f64, 20.0, 30.0, 40.0]
            .iter()
            .map(|r| (0.1 * r) * (0.1 * r) / (r * r + RELATIVE_MSE_EPSILON))
            .sum::<f64>()
            / 4.0;
        assert!((result.relative_mean_square_error - expected_relative_mse).abs() < 1e-15);
        // The largest difference is 4, first reached in R of the bottom-right pixel.
        assert_eq!(
            result.maximum_error,
            MaximumError {
                value: 4.0,
                x: 1,
                y: 1,
                channel: 0,
                test: 44.0,
                reference: 40.0
            }
        );
        // Every pixel's relative error is 0.1 · r / (r + 0.01), just under 0.1.
        assert_eq!(result.pixels_over_tolerance, 4);
        assert_eq!(result.fraction_over_tolerance, 1.0);
        let strict = compare(
            &test,
            &reference,
            &CompareOptions {
                tolerance: 0.1,
                ..CompareOptions::default()
            },
        )
        .expect("comparable");
        assert_eq!(strict.pixels_over_tolerance, 0);
        assert_eq!(
            strict.pixel_errors.values,
            [
                (1.0 / (10.0 + PIXEL_ERROR_FLOOR)) as f32,
                (2.0 / (20.0 + PIXEL_ERROR_FLOOR)) as f32,
                (3.0 / (30.0 + PIXEL_ERROR_FLOOR)) as f32,
                (4.0 / (40.0 + PIXEL_ERROR_FLOOR)) as f32,
            ]
        );
    }

    #[test]
    fn hand_computed_metrics_of_a_two_pixel_image() {
        let reference = image(1, 2, &[[1.0, 2.0, 0.0], [3.0, 0.0, 0.0]]);
        let test = image(1, 2, &[[1.5, 2.0, 0.0], [2.0, 0.0, 0.5]]);
        let result = default_compare(&test, &reference);
        // |t − r| = 0.5, 0, 0, 1, 0, 0.5 (sum 2); |r| sums to 6.
        assert_eq!(result.relative_mean_absolute_error, 2.0 / 6.0);
        assert_eq!(result.mean_absolute_error, 2.0 / 6.0);
        assert_eq!(result.root_mean_square_error, (1.5_f64 / 6.0).sqrt());
        let expected = (0.25 / (1.0 + 0.01) + 1.0 / (9.0 + 0.01) + 0.25 / 0.01) / 6.0;
        assert!((result.relative_mean_square_error - expected).abs() < 1e-15);
        // R: (1.5 + 2) / (1 + 3); G: 2 / 2; B: the reference mean is 0.
        assert_eq!(result.channel_mean_ratios, [Some(0.875), Some(1.0), None]);
        assert_eq!(result.maximum_error.value, 1.0);
        assert_eq!(
            (result.maximum_error.x, result.maximum_error.y),
            (0, 1),
            "the bottom pixel"
        );
        // Pixel errors: max(0.5 / 1.01, 0, 0) and max(1 / 3.01, 0, 0.5 / 0.01 = 50).
        assert_eq!(
            result.pixel_errors.values,
            [(0.5 / (1.0 + PIXEL_ERROR_FLOOR)) as f32, 50.0]
        );
        assert_eq!(result.pixel_errors.maximum(), 50.0);
        assert_eq!(result.pixels_over_tolerance, 2);
    }

    #[test]
    fn a_black_reference_gives_zero_or_infinite_relmae() {
        let black = grey(2, 1, &[0.0, 0.0]);
        assert_eq!(
            default_compare(&black, &black).relative_mean_absolute_error,
            0.0
        );
        let result = default_compare(&grey(2, 1, &[0.0, 1.0]), &black);
        assert_eq!(result.relative_mean_absolute_error, f64::INFINITY);
        assert_eq!(result.channel_mean_ratios, [None; 3]);
    }

    #[test]
    fn non_finite_pixels_are_counted_and_excluded() {
        let mut reference = grey(4, 1, &[1.0, 1.0, 1.0, 2.0]);
        let mut test = grey(4, 1, &[1.0, 1.0, 1.0, 2.2]);
        test.pixels[0][1] = f32::NAN;
        reference.pixels[0][2] = f32::INFINITY;
        reference.pixels[1][0] = f32::NEG_INFINITY;
        // A non-finite alpha does not matter.
        test.pixels[2][3] = f32::NAN;
        let result = default_compare(&test, &reference);
        assert_eq!(
            result.non_finite,
            NonFiniteCounts {
                test: 1,
                reference: 2,
                excluded: 2
            }
        );
        assert_eq!(result.compared_pixels, 2);
        let values = &result.pixel_errors.values;
        assert!(values[0].is_nan() && values[1].is_nan());
        assert_eq!(values[2], 0.0);
        // Only pixels 2 and 3 count: Σ|t − r| = 3 · 0.2, Σ|r| = 3 · 3.
        let expected = 3.0 * (2.2_f32 as f64 - 2.0) / 9.0;
        assert_eq!(result.relative_mean_absolute_error, expected);
        assert_eq!((result.maximum_error.x, result.maximum_error.y), (3, 0));

        let nowhere = grey(2, 1, &[f32::NAN, f32::NAN]);
        assert_eq!(
            compare(
                &nowhere,
                &grey(2, 1, &[1.0, 1.0]),
                &CompareOptions::default()
            ),
            Err(CompareError::NoComparablePixels {
                pixels: 2,
                excluded: 2
            })
        );
        let empty = grey(0, 0, &[]);
        assert_eq!(
            compare(&empty, &empty, &CompareOptions::default()),
            Err(CompareError::NoComparablePixels {
                pixels: 0,
                excluded: 0
            })
        );
    }

    #[test]
    fn downsampling_averages_blocks_first_and_drops_excluded_pixels_from_both() {
        // Reference 4×2 of ones except a bright pixel the test image lacks (NaN there); with the pixel
        // dropped from both images the 2×2 block averages agree.
        let mut reference = grey(4, 2, &[1.0; 8]);
        reference.pixels[0] = [100.0, 100.0, 100.0, 1.0];
        let mut test = grey(4, 2, &[1.0; 8]);
        test.pixels[0] = [f32::NAN; 4];
        let options = CompareOptions {
            downsample: 2,
            ..CompareOptions::default()
        };
        let result = compare(&test, &reference, &options).expect("comparable");
        assert_eq!((result.width, result.height), (2, 1));
        assert_eq!((result.input_width, result.input_height), (4, 2));
        assert_eq!(result.downsample, 2);
        assert_eq!(result.compared_pixels, 2);
        assert_eq!(result.non_finite.excluded, 1);
        assert_eq!(result.relative_mean_absolute_error, 0.0);

        // Noise that cancels within each block disappears when downsampled.
        let reference = grey(2, 2, &[1.0; 4]);
        let test = grey(2, 2, &[0.5, 1.5, 1.5, 0.5]);
        assert_eq!(
            default_compare(&test, &reference).relative_mean_absolute_error,
            0.5
        );
        let result = compare(&test, &reference, &options).expect("comparable");
        assert_eq!(result.relative_mean_absolute_error, 0.0);
        assert_eq!(result.pixel_errors.values, [0.0]);
    }

    #[test]
    fn invalid_inputs_are_errors() {
        let small = grey(2, 1, &[1.0, 1.0]);
        let large = grey(1, 3, &[1.0; 3]);
        let error = compare(&small, &large, &CompareOptions::default()).expect_err("sizes");
        assert_eq!(
            error.to_string(),
            "the images differ in size: the test image is 2×1 pixels, the reference 1×3"
        );
        let options = |downsample, tolerance| CompareOptions {
            downsample,
            tolerance,
        };
        assert_eq!(
            compare(&small, &small, &options(0, 0.05)),
            Err(CompareError::ZeroDownsampleFactor)
        );
        for tolerance in [-0.1, f64::NAN, f64::INFINITY] {
            assert!(matches!(
                compare(&small, &small, &options(1, tolerance)),
                Err(CompareError::InvalidTolerance { .. })
            ));
        }
        let short = LinearImage {
            pixels: vec![[1.0; 4]],
            ..small.clone()
        };
        let error = compare(&small, &short, &CompareOptions::default()).expect_err("short");
        assert_eq!(
            error.to_string(),
            "the reference image holds 1 pixels, but 2×1 needs 2"
        );
    }
}
