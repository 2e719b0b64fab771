//! A false-colour picture of the per-pixel error: viridis from 0 to a chosen maximum, magenta where a pixel
//! was excluded.

use super::error::CompareError;
use super::metrics::ErrorImage;

/// The colour of pixels left out of the comparison (non-finite in either image); viridis never reaches it.
pub const EXCLUDED_COLOUR: [u8; 3] = [255, 0, 255];

/// Seventeen evenly spaced samples of matplotlib's viridis (van der Walt and Smith, CC0), as 8-bit sRGB:
/// entries `round(k · 255 / 16)` of its 256-entry table, k = 0 … 16. Linear interpolation between them
/// stays within 6/255 of the full table.
const VIRIDIS: [[u8; 3]; 17] = [
    [68, 1, 84],
    [72, 24, 106],
    [71, 45, 123],
    [66, 64, 134],
    [59, 82, 139],
    [51, 99, 141],
    [44, 114, 142],
    [38, 130, 142],
    [33, 145, 140],
    [31, 159, 136],
    [39, 173, 129],
    [61, 188, 116],
    [92, 200, 99],
    [129, 211, 77],
    [170, 220, 50],
    [213, 226, 26],
    [253, 231, 37],
];

/// The viridis colour (8-bit sRGB) at `position` in `[0, 1]`: dark purple at 0, through blue and green, to
/// yellow at 1; lightness rises monotonically. Positions outside `[0, 1]` are clamped and NaN counts as 0.
#[must_use]
pub fn viridis(position: f32) -> [u8; 3] {
    let position = if position.is_nan() {
        0.0
    } else {
        position.clamp(0.0, 1.0)
    };
    let last = VIRIDIS.len() - 1;
    let scaled = position * last as f32;
    let index = (scaled.floor() as usize).min(last - 1);
    let fraction = scaled - index as f32;
    let (low, high) = (VIRIDIS[index], VIRIDIS[index + 1]);
    std::array::from_fn(|channel| {
        let (low, high) = (f32::from(low[channel]), f32::from(high[channel]));
        (low + (high - low) * fraction).round() as u8
    })
}

/// Paints `errors` with [`viridis`], 0 at the bottom of the scale and `scale_maximum` (and anything above)
/// at the top; excluded (NaN) pixels get [`EXCLUDED_COLOUR`]. A `scale_maximum` that is not a positive
/// finite number paints every compared pixel with the bottom colour.
///
/// # Errors
///
/// [`CompareError::HeatmapTooLarge`] when a side does not fit a PNG's 32-bit dimensions.
pub fn heatmap(errors: &ErrorImage, scale_maximum: f32) -> Result<image::RgbImage, CompareError> {
    let too_large = || CompareError::HeatmapTooLarge {
        width: errors.width,
        height: errors.height,
    };
    let width = u32::try_from(errors.width).map_err(|_| too_large())?;
    let height = u32::try_from(errors.height).map_err(|_| too_large())?;
    let usable_scale = scale_maximum > 0.0 && scale_maximum.is_finite();
    Ok(image::RgbImage::from_fn(width, height, |x, y| {
        let index = y as usize * errors.width + x as usize;
        let value = errors.values.get(index).copied().unwrap_or(f32::NAN);
        image::Rgb(if value.is_nan() {
            EXCLUDED_COLOUR
        } else if usable_scale {
            viridis(value / scale_maximum)
        } else {
            viridis(0.0)
        })
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Relative luminance of an 8-bit sRGB colour (Rec. 709 weights on the decoded values).
    fn luminance(colour: [u8; 3]) -> f32 {
        let linear = colour.map(|value| {
            let encoded = f32::from(value) / 255.0;
            if encoded <= 0.04045 {
                encoded / 12.92
            } else {
                ((encoded + 0.055) / 1.055).powf(2.4)
            }
        });
        0.2126 * linear[0] + 0.7152 * linear[1] + 0.0722 * linear[2]
    }

    #[test]
    fn viridis_ends_and_middle() {
        assert_eq!(viridis(0.0), [68, 1, 84]);
        assert_eq!(viridis(0.5), [33, 145, 140]);
        assert_eq!(viridis(1.0), [253, 231, 37]);
        assert_eq!(viridis(-3.0), viridis(0.0));
        assert_eq!(viridis(7.0), viridis(1.0));
        assert_eq!(viridis(f32::NAN), viridis(0.0));
        // Halfway between the first two samples.
        assert_eq!(viridis(0.5 / 16.0), [70, 13, 95]);
    }

    #[test]
    fn viridis_gets_lighter_all_the_way() {
        for (index, pair) in VIRIDIS.windows(2).enumerate() {
            let (darker, lighter) = (luminance(pair[0]), luminance(pair[1]));
            assert!(lighter > darker, "sample {index}: {lighter} ≤ {darker}");
            assert_eq!(viridis(index as f32 / 16.0), pair[0]);
        }
    }

    #[test]
    fn heatmap_scales_and_marks_excluded_pixels() {
        let errors = ErrorImage {
            width: 2,
            height: 2,
            values: vec![0.0, 0.5, f32::NAN, 2.0],
        };
        let picture = heatmap(&errors, 1.0).expect("heatmap");
        assert_eq!(picture.dimensions(), (2, 2));
        assert_eq!(picture.get_pixel(0, 0).0, viridis(0.0));
        assert_eq!(picture.get_pixel(1, 0).0, viridis(0.5));
        assert_eq!(picture.get_pixel(0, 1).0, EXCLUDED_COLOUR);
        assert_eq!(picture.get_pixel(1, 1).0, viridis(1.0), "clamped");
        // Scaled to the image's maximum, 2 is the top of the scale.
        let picture = heatmap(&errors, errors.maximum()).expect("heatmap");
        assert_eq!(picture.get_pixel(1, 0).0, viridis(0.25));
        assert_eq!(picture.get_pixel(1, 1).0, viridis(1.0));
        // No usable scale (identical images): everything compared is the bottom colour.
        let picture = heatmap(&errors, 0.0).expect("heatmap");
        assert_eq!(picture.get_pixel(1, 1).0, viridis(0.0));
        assert_eq!(picture.get_pixel(0, 1).0, EXCLUDED_COLOUR);
    }
}
