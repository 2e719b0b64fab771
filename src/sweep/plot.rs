//! The plot of error against time, log–log, with the Pareto front marked, drawn with `plotters` into an RGB
//! buffer (the bitmap backend, no font: `plotters` can draw text only through a system or embedded font,
//! so the plot has none; the Markdown report states the axes' ranges).

use plotters::prelude::*;

use super::error::SweepError;
use super::ladder::Sweep;

/// Plot width, pixels.
pub const PLOT_WIDTH: u32 = 640;
/// Plot height, pixels.
pub const PLOT_HEIGHT: u32 = 480;

/// The decades the plot spans (powers of ten at its edges) and the points it cannot draw.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PlotAxes {
    /// x runs from 10^`x_decades.0` to 10^`x_decades.1` seconds.
    pub x_decades: (i32, i32),
    /// y runs from 10^`y_decades.0` to 10^`y_decades.1` (relMSE).
    pub y_decades: (i32, i32),
    /// Points with a time or relMSE that is 0, negative or not finite: not drawn on log axes.
    pub points_left_out: usize,
}

/// The points as `(log10 seconds, log10 relMSE, on the Pareto front)`, those a log axis can show.
fn plotted_points(sweep: &Sweep) -> Vec<(f64, f64, bool)> {
    sweep
        .points
        .iter()
        .zip(&sweep.pareto)
        .filter_map(|(point, on_front)| {
            let (time, error) = (point.seconds(), point.error.relative_mean_square_error);
            (time > 0.0 && time.is_finite() && error > 0.0 && error.is_finite())
                .then(|| (time.log10(), error.log10(), *on_front))
        })
        .collect()
}

/// Whole decades around `values` (at least one decade wide).
fn decades(values: impl Iterator<Item = f64> + Clone) -> (i32, i32) {
    let low = values.clone().fold(f64::INFINITY, f64::min).floor();
    let high = values.fold(f64::NEG_INFINITY, f64::max).ceil();
    if !(low.is_finite() && high.is_finite()) {
        return (0, 1);
    }
    let (low, high) = (low as i32, high as i32);
    if high > low {
        (low, high)
    } else {
        (low, low + 1)
    }
}

impl PlotAxes {
    /// The axes of `sweep`'s plot.
    #[must_use]
    pub fn for_sweep(sweep: &Sweep) -> Self {
        let points = plotted_points(sweep);
        Self {
            x_decades: decades(points.iter().map(|p| p.0)),
            y_decades: decades(points.iter().map(|p| p.1)),
            points_left_out: sweep.points.len() - points.len(),
        }
    }
}

/// Draws relMSE against time (CPU seconds where measured), both on log axes with a grid line per decade;
/// Pareto points filled and joined in time order, dominated points hollow.
///
/// # Errors
///
/// [`SweepError::Plot`] when `plotters` fails to draw.
pub fn plot(sweep: &Sweep) -> Result<(image::RgbImage, PlotAxes), SweepError> {
    let axes = PlotAxes::for_sweep(sweep);
    let points = plotted_points(sweep);
    let mut buffer = vec![255u8; (PLOT_WIDTH * PLOT_HEIGHT * 3) as usize];
    {
        let fail = |error: &dyn std::fmt::Display| SweepError::Plot(error.to_string());
        let root =
            BitMapBackend::with_buffer(&mut buffer, (PLOT_WIDTH, PLOT_HEIGHT)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| fail(&e))?;
        let (x0, x1) = (f64::from(axes.x_decades.0), f64::from(axes.x_decades.1));
        let (y0, y1) = (f64::from(axes.y_decades.0), f64::from(axes.y_decades.1));
        let mut chart = ChartBuilder::on(&root)
            .margin(24)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(|e| fail(&e))?;
        // Minor grid lines at 2…9 times each power of ten, then the decades.
        let minor = RGBColor(238, 238, 238);
        for decade in axes.x_decades.0..axes.x_decades.1 {
            for k in 2..10 {
                let x = f64::from(decade) + f64::from(k).log10();
                chart
                    .draw_series(LineSeries::new([(x, y0), (x, y1)], minor))
                    .map_err(|e| fail(&e))?;
            }
        }
        for decade in axes.y_decades.0..axes.y_decades.1 {
            for k in 2..10 {
                let y = f64::from(decade) + f64::from(k).log10();
                chart
                    .draw_series(LineSeries::new([(x0, y), (x1, y)], minor))
                    .map_err(|e| fail(&e))?;
            }
        }
        let grid = RGBColor(190, 190, 190);
        for decade in axes.x_decades.0..=axes.x_decades.1 {
            let x = f64::from(decade);
            chart
                .draw_series(LineSeries::new([(x, y0), (x, y1)], grid))
                .map_err(|e| fail(&e))?;
        }
        for decade in axes.y_decades.0..=axes.y_decades.1 {
            let y = f64::from(decade);
            chart
                .draw_series(LineSeries::new([(x0, y), (x1, y)], grid))
                .map_err(|e| fail(&e))?;
        }
        chart
            .draw_series(std::iter::once(Rectangle::new(
                [(x0, y0), (x1, y1)],
                BLACK.stroke_width(1),
            )))
            .map_err(|e| fail(&e))?;
        let mut front: Vec<(f64, f64)> =
            points.iter().filter(|p| p.2).map(|p| (p.0, p.1)).collect();
        front.sort_by(|a, b| a.0.total_cmp(&b.0));
        let front_colour = RGBColor(200, 60, 20);
        chart
            .draw_series(LineSeries::new(front, front_colour.stroke_width(2)))
            .map_err(|e| fail(&e))?;
        let dominated = RGBColor(40, 90, 170);
        chart
            .draw_series(points.iter().map(|&(x, y, on_front)| {
                if on_front {
                    Circle::new((x, y), 5, front_colour.filled())
                } else {
                    Circle::new((x, y), 5, dominated.stroke_width(2))
                }
            }))
            .map_err(|e| fail(&e))?;
        root.present().map_err(|e| fail(&e))?;
    }
    let picture = image::RgbImage::from_raw(PLOT_WIDTH, PLOT_HEIGHT, buffer)
        .ok_or_else(|| SweepError::Plot("the plot buffer has the wrong size".to_owned()))?;
    Ok((picture, axes))
}
