//! Why a sweep could not run or could not write its results.

use std::path::PathBuf;

use thiserror::Error;

use crate::compare::CompareError;
use crate::render::RenderError;
use crate::scene::SceneError;
use crate::tonemap::png_write::PngWriteError;

/// An error from [`run_sweep`](super::run_sweep) or [`write_sweep`](super::write_sweep).
#[derive(Debug, Error)]
pub enum SweepError {
    /// `--vary` named no setting prism knows.
    #[error("cannot vary '{name}': unknown setting; can vary: {can_vary}")]
    UnknownParameter {
        /// The name given.
        name: String,
        /// The names that can vary, comma-separated.
        can_vary: String,
    },

    /// A `wavelengths` ladder was asked for in RGB radiance (`--spectral off`), which carries no
    /// wavelengths.
    #[error(
        "cannot vary wavelengths in RGB radiance: a wavelengths ladder renders in spectral radiance; leave out --spectral off"
    )]
    WavelengthsNeedSpectral,

    /// A value of the ladder is not one the parameter takes.
    #[error("--values: '{value}' is not a valid {parameter}: expected {expected}")]
    BadValue {
        /// The parameter's name.
        parameter: &'static str,
        /// The value given.
        value: String,
        /// What the parameter takes.
        expected: &'static str,
    },

    /// The ladder is empty.
    #[error("--values: no {parameter} value given")]
    NoValues {
        /// The parameter's name.
        parameter: &'static str,
    },

    /// A value appears twice in the ladder.
    #[error("--values: {parameter} {value} appears twice")]
    RepeatedValue {
        /// The parameter's name.
        parameter: &'static str,
        /// The repeated value.
        value: String,
    },

    /// A count that must be at least 1 (repeats, converged samples per pixel) is 0.
    #[error("{what} must be at least 1")]
    ZeroCount {
        /// What was 0.
        what: &'static str,
    },

    /// The reference image's size is not the render's.
    #[error(
        "the reference {name} is {reference_width}×{reference_height} pixels but the sweep renders \
         {width}×{height}: render at the reference's size (--width {reference_width} --height \
         {reference_height}) or give a reference of this size"
    )]
    ReferenceSize {
        /// The reference's description.
        name: String,
        /// Its width.
        reference_width: usize,
        /// Its height.
        reference_height: usize,
        /// The render's width.
        width: u32,
        /// The render's height.
        height: u32,
    },

    /// The scene could not be built with one of the ladder's settings.
    #[error("cannot build the scene: {0}")]
    Scene(#[from] SceneError),

    /// A render could not start.
    #[error(transparent)]
    Render(#[from] RenderError),

    /// A render was interrupted; nothing was written.
    #[error("the sweep was interrupted; nothing was written")]
    Interrupted,

    /// A render could not be compared with the reference.
    #[error("cannot compare a render with the reference: {0}")]
    Compare(#[from] CompareError),

    /// The output directory or a file in it could not be written.
    #[error("cannot write {}: {source}", .path.display())]
    Io {
        /// The path.
        path: PathBuf,
        /// Cause.
        source: std::io::Error,
    },

    /// The plot could not be drawn.
    #[error("cannot draw the plot: {0}")]
    Plot(String),

    /// The plot could not be written.
    #[error(transparent)]
    Png(#[from] PngWriteError),
}
