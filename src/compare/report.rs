//! A [`Comparison`] as aligned text for people and as JSON for scripts.

use std::fmt::Write;

use crate::output::json_text::json_string;

use super::metrics::{CHANNEL_NAMES, Comparison, PIXEL_ERROR_FLOOR, RELATIVE_MSE_EPSILON};

/// The metrics as aligned `label  value` lines, each metric's definition beside it, ending in a newline.
/// `test_name` and `reference_name` (usually the file paths) head the report.
#[must_use]
pub fn text_report(comparison: &Comparison, test_name: &str, reference_name: &str) -> String {
    let c = comparison;
    let mut lines: Vec<(&str, String)> = vec![
        ("test", test_name.to_owned()),
        ("reference", reference_name.to_owned()),
    ];
    let compared = if c.downsample == 1 {
        format!("{}×{} pixels", c.width, c.height)
    } else {
        format!(
            "{}×{} pixels, {k}×{k} box-filtered from {}×{}",
            c.width,
            c.height,
            c.input_width,
            c.input_height,
            k = c.downsample
        )
    };
    lines.push((
        "compared",
        format!("{compared} ({} finite in both images)", c.compared_pixels),
    ));
    lines.push((
        "non-finite",
        format!(
            "test {}, reference {} pixels (at full resolution; {} left out of every metric)",
            c.non_finite.test, c.non_finite.reference, c.non_finite.excluded
        ),
    ));
    lines.push((
        "relMAE",
        format!(
            "{}  (mean|t − r| / mean|r|)",
            significant(c.relative_mean_absolute_error)
        ),
    ));
    lines.push(("RMSE", significant(c.root_mean_square_error)));
    lines.push((
        "relMSE",
        format!(
            "{}  (mean (t − r)² / (r² + ε), ε = {RELATIVE_MSE_EPSILON:e})",
            significant(c.relative_mean_square_error)
        ),
    ));
    lines.push((
        "relMSE p99",
        format!(
            "{}  (99th percentile of each pixel's relMSE over R, G, B)",
            significant(c.pixel_relative_mse_percentile_99)
        ),
    ));
    let ratios: Vec<String> = CHANNEL_NAMES
        .iter()
        .zip(&c.channel_mean_ratios)
        .map(|(name, ratio)| match ratio {
            Some(ratio) => format!("{name} {}", significant(*ratio)),
            None => format!("{name} undefined (reference mean 0)"),
        })
        .collect();
    lines.push((
        "mean ratio",
        format!("{}  (mean t / mean r)", ratios.join(", ")),
    ));
    let maximum = &c.maximum_error;
    lines.push((
        "max |t − r|",
        format!(
            "{} in {} at pixel ({}, {}): test {}, reference {}",
            significant(maximum.value),
            CHANNEL_NAMES.get(maximum.channel).unwrap_or(&"?"),
            maximum.x,
            maximum.y,
            maximum.test,
            maximum.reference
        ),
    ));
    lines.push((
        "pixel error",
        format!(
            "max {}; over {} at {} of {} pixels ({} %)  \
             (max over R, G, B of |t − r| / (|r| + {PIXEL_ERROR_FLOOR}))",
            significant(f64::from(c.pixel_errors.maximum())),
            significant(c.tolerance),
            c.pixels_over_tolerance,
            c.compared_pixels,
            significant(100.0 * c.fraction_over_tolerance)
        ),
    ));

    let mut text = String::new();
    for (label, value) in lines {
        let _ = writeln!(text, "{label:<13}{value}");
    }
    text
}

/// The metrics as one JSON object (ending in a newline), with the same definitions as [`text_report`].
/// Keys: `test`, `reference`, `input_width`, `input_height`, `downsample`, `width`, `height`,
/// `compared_pixels`, `non_finite` {`test`, `reference`, `excluded`}, `relmae`, `mean_absolute_error`,
/// `mean_absolute_reference`, `rmse`, `relmse`, `relmse_epsilon`, `relmse_p99`, `channel_mean_ratio` {`R`, `G`, `B`},
/// `max_absolute_error` {`value`, `x`, `y`, `channel`, `test`, `reference`}, `pixel_error_floor`,
/// `max_pixel_error`, `tolerance`, `pixels_over_tolerance`, `fraction_over_tolerance`. Numbers that are not
/// finite, and undefined ratios, are `null`.
#[must_use]
pub fn json_report(comparison: &Comparison, test_name: &str, reference_name: &str) -> String {
    let c = comparison;
    let maximum = &c.maximum_error;
    let ratios: Vec<String> = CHANNEL_NAMES
        .iter()
        .zip(&c.channel_mean_ratios)
        .map(|(name, ratio)| format!("\"{name}\": {}", json_number(ratio.unwrap_or(f64::NAN))))
        .collect();
    let fields = [
        ("test", json_string(test_name)),
        ("reference", json_string(reference_name)),
        ("input_width", c.input_width.to_string()),
        ("input_height", c.input_height.to_string()),
        ("downsample", c.downsample.to_string()),
        ("width", c.width.to_string()),
        ("height", c.height.to_string()),
        ("compared_pixels", c.compared_pixels.to_string()),
        (
            "non_finite",
            format!(
                "{{\"test\": {}, \"reference\": {}, \"excluded\": {}}}",
                c.non_finite.test, c.non_finite.reference, c.non_finite.excluded
            ),
        ),
        ("relmae", json_number(c.relative_mean_absolute_error)),
        ("mean_absolute_error", json_number(c.mean_absolute_error)),
        (
            "mean_absolute_reference",
            json_number(c.mean_absolute_reference),
        ),
        ("rmse", json_number(c.root_mean_square_error)),
        ("relmse", json_number(c.relative_mean_square_error)),
        ("relmse_epsilon", json_number(RELATIVE_MSE_EPSILON)),
        (
            "relmse_p99",
            json_number(c.pixel_relative_mse_percentile_99),
        ),
        ("channel_mean_ratio", format!("{{{}}}", ratios.join(", "))),
        (
            "max_absolute_error",
            format!(
                "{{\"value\": {}, \"x\": {}, \"y\": {}, \"channel\": {}, \"test\": {}, \"reference\": {}}}",
                json_number(maximum.value),
                maximum.x,
                maximum.y,
                json_string(CHANNEL_NAMES.get(maximum.channel).unwrap_or(&"?")),
                json_number_f32(maximum.test),
                json_number_f32(maximum.reference)
            ),
        ),
        ("pixel_error_floor", json_number(PIXEL_ERROR_FLOOR)),
        ("max_pixel_error", json_number_f32(c.pixel_errors.maximum())),
        ("tolerance", json_number(c.tolerance)),
        ("pixels_over_tolerance", c.pixels_over_tolerance.to_string()),
        (
            "fraction_over_tolerance",
            json_number(c.fraction_over_tolerance),
        ),
    ];
    let body: Vec<String> = fields
        .iter()
        .map(|(key, value)| format!("  \"{key}\": {value}"))
        .collect();
    format!("{{\n{}\n}}\n", body.join(",\n"))
}

/// `value` with six significant digits, trailing zeros dropped: fixed-point for magnitudes from 10⁻⁴ to
/// below 10⁶, scientific otherwise.
#[must_use]
pub fn significant(value: f64) -> String {
    if value == 0.0 || !value.is_finite() {
        return value.to_string();
    }
    let exponent = value.abs().log10().floor();
    if (-4.0..6.0).contains(&exponent) {
        let decimals = (5.0 - exponent).max(0.0) as usize;
        let text = format!("{value:.decimals$}");
        if text.contains('.') {
            text.trim_end_matches('0').trim_end_matches('.').to_owned()
        } else {
            text
        }
    } else {
        format!("{value:.5e}")
    }
}

/// A JSON number: the shortest text that reads back as `value`, or `null` when it is not finite.
fn json_number(value: f64) -> String {
    if value.is_finite() {
        value.to_string()
    } else {
        "null".to_owned()
    }
}

/// [`json_number`] for an `f32`, in the shortest text that reads back as that `f32`.
fn json_number_f32(value: f32) -> String {
    if value.is_finite() {
        value.to_string()
    } else {
        "null".to_owned()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::compare::{CompareOptions, compare};
    use crate::output::exr_read::LinearImage;

    fn grey(values: &[f32]) -> LinearImage {
        LinearImage {
            width: values.len(),
            height: 1,
            pixels: values.iter().map(|&v| [v, v, v, 1.0]).collect(),
        }
    }

    #[test]
    fn significant_digits() {
        assert_eq!(significant(0.0), "0");
        assert_eq!(significant(0.1), "0.1");
        assert_eq!(significant(1.0 / 3.0), "0.333333");
        assert_eq!(significant(123456.7), "123457");
        assert_eq!(significant(-2.5), "-2.5");
        assert_eq!(significant(1.5e-7), "1.50000e-7");
        assert_eq!(significant(f64::INFINITY), "inf");
    }

    #[test]
    fn json_escapes_and_nulls() {
        assert_eq!(json_string("a\"b\\c\n\u{1}"), "\"a\\\"b\\\\c\\n\\u0001\"");
        assert_eq!(json_number(0.1), "0.1");
        assert_eq!(json_number(f64::NAN), "null");
        assert_eq!(json_number(f64::INFINITY), "null");
        assert_eq!(json_number_f32(0.3), "0.3");
        assert_eq!(json_number_f32(f32::NAN), "null");
    }

    #[test]
    fn reports_name_every_metric_and_the_epsilon() {
        let reference = grey(&[10.0, 20.0, 0.0]);
        let mut test = grey(&[11.0, 22.0, 0.0]);
        test.pixels[2][0] = f32::NAN;
        let comparison = compare(&test, &reference, &CompareOptions::default()).expect("compare");
        let text = text_report(&comparison, "t.exr", "r.exr");
        for needle in [
            "test         t.exr",
            "relMAE       0.1  (mean|t − r| / mean|r|)",
            "ε = 1e-2",
            "R 1.1, G 1.1, B 1.1",
            "max |t − r|  2 in R at pixel (1, 0): test 22, reference 20",
            "test 1, reference 0 pixels",
            "over 0.05 at 2 of 2 pixels (100 %)",
        ] {
            assert!(text.contains(needle), "missing {needle:?} in\n{text}");
        }
        let json = json_report(&comparison, "t.exr", "r\"q.exr");
        for needle in [
            "\"relmae\": 0.1,",
            "\"relmse_epsilon\": 0.01,",
            "\"reference\": \"r\\\"q.exr\",",
            "\"channel_mean_ratio\": {\"R\": 1.1, \"G\": 1.1, \"B\": 1.1}",
            "\"non_finite\": {\"test\": 1, \"reference\": 0, \"excluded\": 1}",
            "\"channel\": \"R\"",
            "\"fraction_over_tolerance\": 1\n}",
        ] {
            assert!(json.contains(needle), "missing {needle:?} in\n{json}");
        }
        let black = grey(&[0.0]);
        let json = json_report(
            &compare(&grey(&[1.0]), &black, &CompareOptions::default()).expect("compare"),
            "t",
            "r",
        );
        assert!(json.contains("\"relmae\": null"), "{json}");
        assert!(json.contains("\"R\": null"), "{json}");
    }
}
