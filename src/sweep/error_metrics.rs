//! The error of one render of the ladder against the reference, measured by the comparison stage
//! ([`crate::compare`], the metrics `prism compare` prints).

use super::error::SweepError;
use crate::compare::{CompareOptions, compare};
use crate::film::FrameBuffer;
use crate::output::exr_read::LinearImage;

/// The errors of one render against the reference, over every pixel finite in both and its R, G and B.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointError {
    /// relMSE: `mean (t − r)² / (r² + ε)`, ε = [`crate::compare::RELATIVE_MSE_EPSILON`].
    pub relative_mean_square_error: f64,
    /// relMAE: `Σ|t − r| / Σ|r|`.
    pub relative_mean_absolute_error: f64,
    /// RMSE: `sqrt(mean (t − r)²)`.
    pub root_mean_square_error: f64,
    /// Pixels left out for a non-finite value in either image.
    pub excluded_pixels: usize,
}

/// The rendered radiance of `framebuffer` as the linear image the comparison stage reads (alpha as
/// rendered; the metrics ignore it).
#[must_use]
pub fn linear_image(framebuffer: &FrameBuffer) -> LinearImage {
    let pixels = (0..framebuffer.width * framebuffer.height)
        .map(|i| {
            [
                framebuffer.red[i],
                framebuffer.green[i],
                framebuffer.blue[i],
                framebuffer.alpha[i],
            ]
        })
        .collect();
    LinearImage {
        width: framebuffer.width,
        height: framebuffer.height,
        pixels,
    }
}

/// The errors of `test` against `reference`, at full resolution.
///
/// # Errors
///
/// [`SweepError::Compare`] when the sizes differ or no pixel can be compared.
pub fn measure(test: &LinearImage, reference: &LinearImage) -> Result<PointError, SweepError> {
    let comparison = compare(test, reference, &CompareOptions::default())?;
    Ok(PointError {
        relative_mean_square_error: comparison.relative_mean_square_error,
        relative_mean_absolute_error: comparison.relative_mean_absolute_error,
        root_mean_square_error: comparison.root_mean_square_error,
        excluded_pixels: comparison.non_finite.excluded,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn image(values: &[f32]) -> LinearImage {
        LinearImage {
            width: values.len(),
            height: 1,
            pixels: values.iter().map(|&v| [v, v, v, 1.0]).collect(),
        }
    }

    #[test]
    fn metrics_match_their_definitions() {
        let reference = image(&[1.0, 0.0]);
        let test = image(&[1.5, 0.1]);
        let error = measure(&test, &reference).expect("same size");
        // relMSE = mean over the six channel values of (t − r)² / (r² + 0.01).
        let expected = (0.25 / 1.01 + 0.01 / 0.01) / 2.0;
        assert!((error.relative_mean_square_error - expected).abs() < 1e-6);
        // relMAE = Σ|t − r| / Σ|r| = (0.5 + 0.1) / 1.
        assert!((error.relative_mean_absolute_error - 0.6).abs() < 1e-6);
        assert!((error.root_mean_square_error - ((0.25 + 0.01) / 2.0f64).sqrt()).abs() < 1e-6);
        let exact = measure(&reference, &reference).expect("same size");
        assert_eq!(exact.relative_mean_square_error, 0.0);
        assert_eq!(exact.relative_mean_absolute_error, 0.0);
    }

    #[test]
    fn a_size_mismatch_is_an_error() {
        assert!(measure(&image(&[1.0]), &image(&[1.0, 2.0])).is_err());
    }

    #[test]
    fn framebuffer_radiance_becomes_the_image() {
        let mut framebuffer = FrameBuffer::resolve(2, 1, &[Default::default(); 2]);
        framebuffer.red[1] = 2.0;
        framebuffer.blue[0] = 3.0;
        let image = linear_image(&framebuffer);
        assert_eq!((image.width, image.height), (2, 1));
        assert_eq!(image.pixels[1][0], 2.0);
        assert_eq!(image.pixels[0][2], 3.0);
    }
}
