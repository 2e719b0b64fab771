//! The comparison stage: error metrics of a test image against a reference image, both linear (usually read
//! from OpenEXR with [`crate::output::exr_read`], from prism or any other renderer), behind
//! `prism compare`.
//!
//! With `t` a test value and `r` the reference value of the same channel of the same pixel, over every
//! compared pixel and its R, G and B channels:
//!
//! - relMAE = `Σ|t − r| / Σ|r|` (that is `mean|t − r| / mean|r|`);
//! - RMSE = `sqrt(mean (t − r)²)`;
//! - relMSE = `mean (t − r)² / (r² + ε)` with ε = [`RELATIVE_MSE_EPSILON`] = 10⁻²;
//! - mean ratio = `mean t / mean r`, per channel;
//! - max absolute error: the largest `|t − r|`, with its pixel and channel;
//! - pixel error = `max over R, G, B of |t − r| / (|r| + 0.01)` ([`PIXEL_ERROR_FLOOR`]): the fraction of
//!   pixels above a tolerance is reported, and the [`heatmap`](fn@heatmap) paints it.
//!
//! Alpha takes no part. A pixel whose R, G or B is NaN or infinite in either image is counted and left out
//! of everything, downsampling included. Optionally both images are first box-filtered over k×k blocks
//! ([`downsample`](fn@downsample)), which compares at a scale where per-pixel noise averages out.
//!
//! This layer imports only `output` (for [`LinearImage`](crate::output::exr_read::LinearImage)); the
//! binary writes the [`heatmap`](fn@heatmap) with the tonemap stage's PNG writer.

pub mod downsample;
pub mod error;
pub mod heatmap;
pub mod metrics;
pub mod report;

pub use downsample::downsample;
pub use error::{CompareError, ImageRole};
pub use heatmap::{EXCLUDED_COLOUR, heatmap, viridis};
pub use metrics::{
    CHANNEL_NAMES, CompareOptions, Comparison, DEFAULT_TOLERANCE, ErrorImage, MaximumError,
    NonFiniteCounts, PIXEL_ERROR_FLOOR, RELATIVE_MSE_EPSILON, compare,
};
pub use report::{json_report, text_report};
