//! `prism sweep`: what accuracy costs in time. A ladder of renders that differ in one setting (samples per
//! pixel, depth, the ray tree's cutoff), each timed (wall and process CPU time) and measured against a
//! reference (an image from `reference/` or prism's own converged render) with the comparison stage's
//! relMSE and relMAE, written as CSV, a Markdown table and a log–log plot of error against time with the
//! Pareto front marked.
//!
//! One idea per file: [`parameter`] (what can vary and its values), [`ladder`] (rendering and timing the
//! ladder, the reference), [`cpu_time`], [`error_metrics`] (the errors, from [`crate::compare`]),
//! [`pareto`] (the front and the cheapest point reaching a target), [`table`] (CSV and Markdown),
//! [`plot`] (the PNG), [`outputs`] (writing the three files atomically), [`error`].
//!
//! An application layer above the renderer: it imports `scene`, `plan`, `integrators`, `radiance_mode`,
//! `render`, `compare`, `output` and `tonemap::png_write`; nothing in the renderer imports it.

pub mod cpu_time;
pub mod error;
pub mod error_metrics;
pub mod ladder;
pub mod outputs;
pub mod parameter;
pub mod pareto;
pub mod plot;
pub mod table;

pub use error::SweepError;
pub use error_metrics::PointError;
pub use ladder::{ReferenceSource, Sweep, SweepOptions, SweepPoint, run_sweep};
pub use outputs::{OUTPUT_FILES, write_sweep};
pub use parameter::{PARAMETER_NAMES, Parameter};
pub use pareto::{cheapest_reaching, pareto_front};
