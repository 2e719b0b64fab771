//! The sweep as a CSV file (every number at full precision, one row per point) and as a Markdown report
//! (a table, the cheapest point reaching each target error, and the plot's axes).

use std::fmt::Write as _;

use super::ladder::{Sweep, SweepPoint};
use super::parameter::Parameter;
use super::pareto::cheapest_reaching;
use super::plot::PlotAxes;

/// The CSV header, in column order (`wavelengths` last: it came after the others, and older sweeps' files
/// are these columns without it).
pub const CSV_COLUMNS: [&str; 19] = [
    "scene",
    "parameter",
    "value",
    "spp",
    "max_depth",
    "cutoff",
    "cutoff_rule",
    "integrator",
    "radiance",
    "threads",
    "wall_seconds",
    "cpu_seconds",
    "rays",
    "relmse",
    "relmae",
    "rmse",
    "pareto",
    "reference",
    "wavelengths",
];

/// The relMSE targets the Markdown report gives the cheapest point for.
pub const RELATIVE_MSE_TARGETS: [f64; 3] = [1e-2, 1e-3, 1e-4];

/// A CSV field, quoted when it holds a comma, a quote or a line break.
fn csv_field(text: &str) -> String {
    if text.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", text.replace('"', "\"\""))
    } else {
        text.to_owned()
    }
}

/// The sweep as CSV: a header row ([`CSV_COLUMNS`]), then one row per point in ladder order. Empty
/// `cpu_seconds` or `rays` mean not measured; `pareto` is `true` or `false`.
#[must_use]
pub fn csv_text(sweep: &Sweep) -> String {
    let mut text = CSV_COLUMNS.join(",");
    text.push('\n');
    for (point, on_front) in sweep.points.iter().zip(&sweep.pareto) {
        let fields = [
            csv_field(&sweep.scene),
            sweep.parameter.name().to_owned(),
            point.value.to_string(),
            point.settings.samples_per_pixel.to_string(),
            point.settings.max_depth.to_string(),
            point.settings.cutoff.to_string(),
            point.settings.cutoff_rule.name().to_owned(),
            point.integrator.to_owned(),
            sweep.radiance_mode.to_owned(),
            sweep.threads.to_string(),
            point.wall_seconds.to_string(),
            point
                .cpu_seconds
                .map_or_else(String::new, |s| s.to_string()),
            point.rays.map_or_else(String::new, |r| r.to_string()),
            point.error.relative_mean_square_error.to_string(),
            point.error.relative_mean_absolute_error.to_string(),
            point.error.root_mean_square_error.to_string(),
            on_front.to_string(),
            csv_field(&sweep.reference),
            point.wavelengths_per_sample.to_string(),
        ];
        text.push_str(&fields.join(","));
        text.push('\n');
    }
    text
}

/// A value of the varied setting as the command line writes it.
fn value_text(parameter: Parameter, value: f64) -> String {
    match parameter {
        Parameter::SamplesPerPixel | Parameter::MaxDepth | Parameter::Wavelengths => {
            format!("{value:.0}")
        }
        Parameter::Cutoff => format!("{value}"),
    }
}

/// An error with three significant digits.
fn error_text(value: f64) -> String {
    if value == 0.0 || !value.is_finite() {
        value.to_string()
    } else {
        format!("{value:.2e}")
    }
}

/// Seconds with three decimals.
fn seconds_text(value: f64) -> String {
    format!("{value:.3}")
}

fn describe_point(sweep: &Sweep, point: &SweepPoint) -> String {
    format!(
        "{} {} ({} s {})",
        sweep.parameter.name(),
        value_text(sweep.parameter, point.value),
        seconds_text(point.seconds()),
        if sweep.times_are_cpu() { "CPU" } else { "wall" }
    )
}

/// The sweep as a Markdown report: what was rendered and against what, the table, the cheapest point for
/// each of [`RELATIVE_MSE_TARGETS`], and how to read `sweep.png` (`axes`, when the plot was drawn).
#[must_use]
pub fn markdown_text(sweep: &Sweep, axes: Option<&PlotAxes>) -> String {
    let mut text = String::new();
    let _ = writeln!(
        text,
        "# `{}` ladder on {}\n",
        sweep.parameter.name(),
        sweep.scene
    );
    let _ = writeln!(
        text,
        "{}×{} pixels, {} threads, {} radiance; each time is the shortest of {} render{} (the render call \
         only; CPU = this process's user + system time over it, all threads).\n",
        sweep.width,
        sweep.height,
        sweep.threads,
        sweep.radiance_mode,
        sweep.repeats,
        if sweep.repeats == 1 { "" } else { "s" }
    );
    if let Some(first) = sweep.points.first() {
        let s = &first.settings;
        let mut others = Vec::new();
        if sweep.parameter != Parameter::SamplesPerPixel {
            others.push(format!("{} spp", s.samples_per_pixel));
        }
        if sweep.parameter != Parameter::MaxDepth {
            others.push(format!("max depth {}", s.max_depth));
        }
        if sweep.parameter != Parameter::Cutoff {
            others.push(format!("cutoff {}", s.cutoff));
        }
        if sweep.parameter != Parameter::Wavelengths && first.wavelengths_per_sample > 0 {
            others.push(format!(
                "{} wavelengths per sample",
                first.wavelengths_per_sample
            ));
        }
        let _ = writeln!(
            text,
            "Other settings: {}; the cutoff is compared with the branch {}.\n",
            others.join(", "),
            match s.cutoff_rule {
                crate::scene::description::CutoffRule::Weight => "weight (POV-Ray's rule)",
                crate::scene::description::CutoffRule::Contribution => {
                    "weight times the bound of the radiance it can gather (the contribution rule)"
                }
            }
        );
    }
    if let Some(bound) = sweep.points.iter().find_map(|p| p.radiance_bound) {
        let _ = writeln!(
            text,
            "The ray tree's bound of the radiance any ray can return: {bound} (a pruned branch of weight w \
             changes its sample by less than w × this; see src/integrators/radiance_bound.rs).\n"
        );
    }
    let _ = writeln!(text, "Reference: {}.\n", sweep.reference);
    let _ = writeln!(
        text,
        "| {} | integrator | wall s | CPU s | rays | relMSE | relMAE | Pareto |",
        sweep.parameter.name()
    );
    let _ = writeln!(text, "|---:|---|---:|---:|---:|---:|---:|:---:|");
    for (point, on_front) in sweep.points.iter().zip(&sweep.pareto) {
        let _ = writeln!(
            text,
            "| {} | {} | {} | {} | {} | {} | {} | {} |",
            value_text(sweep.parameter, point.value),
            point.integrator,
            seconds_text(point.wall_seconds),
            point
                .cpu_seconds
                .map_or_else(|| "–".to_owned(), seconds_text),
            point.rays.map_or_else(|| "–".to_owned(), |r| r.to_string()),
            error_text(point.error.relative_mean_square_error),
            error_text(point.error.relative_mean_absolute_error),
            if *on_front { "●" } else { "" }
        );
    }
    text.push('\n');
    let coordinates: Vec<(f64, f64)> = sweep
        .points
        .iter()
        .map(|p| (p.seconds(), p.error.relative_mean_square_error))
        .collect();
    for target in RELATIVE_MSE_TARGETS {
        match cheapest_reaching(&coordinates, target) {
            Some(index) => {
                let _ = writeln!(
                    text,
                    "- relMSE ≤ {target:.0e}: {}",
                    describe_point(sweep, &sweep.points[index])
                );
            }
            None => {
                let _ = writeln!(text, "- relMSE ≤ {target:.0e}: no point of this ladder");
            }
        }
    }
    if let Some(axes) = axes {
        let _ = writeln!(
            text,
            "\n![relMSE against {} time, log–log](sweep.png)\n\n`sweep.png`: x = {} seconds from \
             1e{} to 1e{}, y = relMSE from 1e{} to 1e{}, a dark grid line per decade and light ones at 2…9 times each (the plot has no text); \
             filled dots joined by a line are the Pareto front, hollow dots the dominated points{}.",
            if sweep.times_are_cpu() { "CPU" } else { "wall" },
            if sweep.times_are_cpu() { "CPU" } else { "wall" },
            axes.x_decades.0,
            axes.x_decades.1,
            axes.y_decades.0,
            axes.y_decades.1,
            if axes.points_left_out > 0 {
                format!(
                    "; {} point(s) with relMSE 0 or a non-finite value are not drawn",
                    axes.points_left_out
                )
            } else {
                String::new()
            }
        );
    }
    text
}
