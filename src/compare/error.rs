//! Why two images could not be compared.

use std::fmt;

use thiserror::Error;

/// Which of the two images an error is about.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ImageRole {
    /// The image under test.
    Test,
    /// The reference image.
    Reference,
    /// The one image given to [`downsample`](fn@super::downsample).
    Input,
}

impl fmt::Display for ImageRole {
    fn fmt(&self, formatter: &mut fmt::Formatter<'_>) -> fmt::Result {
        formatter.write_str(match self {
            ImageRole::Test => "test",
            ImageRole::Reference => "reference",
            ImageRole::Input => "input",
        })
    }
}

/// An error from [`compare`](fn@super::compare), [`downsample`](fn@super::downsample) or
/// [`heatmap`](fn@super::heatmap).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum CompareError {
    /// The two images do not have the same width and height.
    #[error(
        "the images differ in size: the test image is {test_width}×{test_height} pixels, \
         the reference {reference_width}×{reference_height}"
    )]
    SizeMismatch {
        /// The test image's width.
        test_width: usize,
        /// The test image's height.
        test_height: usize,
        /// The reference image's width.
        reference_width: usize,
        /// The reference image's height.
        reference_height: usize,
    },

    /// An image's pixel list does not hold `width × height` pixels (only possible for an image built by
    /// hand, never for one read from a file).
    #[error("the {role} image holds {actual} pixels, but {width}×{height} needs {expected}")]
    PixelCountMismatch {
        /// Which image.
        role: ImageRole,
        /// Its width.
        width: usize,
        /// Its height.
        height: usize,
        /// The number of pixels it holds.
        actual: usize,
        /// `width × height` (saturating).
        expected: usize,
    },

    /// The downsampling factor is 0.
    #[error("the downsampling factor must be at least 1")]
    ZeroDownsampleFactor,

    /// The tolerance is negative, NaN or infinite.
    #[error("the tolerance must be a finite number ≥ 0, found {tolerance}")]
    InvalidTolerance {
        /// The tolerance given.
        tolerance: f64,
    },

    /// No pixel has finite R, G and B in both images (or the images are empty).
    #[error(
        "no pixel can be compared: none of the {pixels} pixels is finite in both images \
         ({excluded} have a non-finite value in one of them)"
    )]
    NoComparablePixels {
        /// The number of pixels in each image.
        pixels: usize,
        /// The pixels left out for a non-finite value.
        excluded: usize,
    },

    /// The error image is too large for a PNG (more than 2³² − 1 pixels on a side).
    #[error("the heatmap would be {width}×{height} pixels, larger than a PNG can hold")]
    HeatmapTooLarge {
        /// The error image's width.
        width: usize,
        /// The error image's height.
        height: usize,
    },
}
