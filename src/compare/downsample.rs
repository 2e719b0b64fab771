//! Box-filter downsampling of a linear image over k×k blocks.

use super::error::{CompareError, ImageRole};
use crate::output::exr_read::LinearImage;

/// Averages `image` over `factor`×`factor` blocks.
///
/// The result is `⌈width / factor⌉ × ⌈height / factor⌉` pixels; block `(x, y)` covers the source pixels
/// `x·factor .. (x+1)·factor` by `y·factor .. (y+1)·factor`, and a partial block at the right or bottom edge
/// averages only the pixels that exist. Pixels with a non-finite R, G or B are left out of their block's
/// average; a block with no finite pixel becomes NaN in all four channels. Alpha is averaged over the same
/// pixels as colour. A factor of 1 returns a copy.
///
/// # Errors
///
/// [`CompareError::ZeroDownsampleFactor`] for a factor of 0, and [`CompareError::PixelCountMismatch`]
/// when `image.pixels` does not hold `width × height` pixels.
pub fn downsample(image: &LinearImage, factor: usize) -> Result<LinearImage, CompareError> {
    check_pixel_count(image, ImageRole::Input)?;
    if factor == 0 {
        return Err(CompareError::ZeroDownsampleFactor);
    }
    if factor == 1 {
        return Ok(image.clone());
    }
    let width = image.width.div_ceil(factor);
    let height = image.height.div_ceil(factor);
    let mut pixels = Vec::with_capacity(width * height);
    // Per block of the current output row: the channel sums and how many pixels went into them.
    let mut sums = vec![([0.0_f64; 4], 0_usize); width];
    for block_row in image.pixels.chunks(image.width.max(1) * factor) {
        sums.fill(([0.0; 4], 0));
        for row in block_row.chunks(image.width.max(1)) {
            for (column, pixel) in row.iter().enumerate() {
                if !pixel[..3].iter().all(|value| value.is_finite()) {
                    continue;
                }
                if let Some((sum, count)) = sums.get_mut(column / factor) {
                    for (total, &value) in sum.iter_mut().zip(pixel) {
                        *total += f64::from(value);
                    }
                    *count += 1;
                }
            }
        }
        pixels.extend(sums.iter().map(|&(sum, count)| {
            if count == 0 {
                [f32::NAN; 4]
            } else {
                sum.map(|total| (total / count as f64) as f32)
            }
        }));
    }
    Ok(LinearImage {
        width,
        height,
        pixels,
    })
}

/// Checks that `image` holds exactly `width × height` pixels.
pub(super) fn check_pixel_count(image: &LinearImage, role: ImageRole) -> Result<(), CompareError> {
    let expected = image.width.saturating_mul(image.height);
    if image.pixels.len() == expected {
        Ok(())
    } else {
        Err(CompareError::PixelCountMismatch {
            role,
            width: image.width,
            height: image.height,
            actual: image.pixels.len(),
            expected,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An image whose pixel `(x, y)` is `value(x, y)` in R, G and B, with alpha 1.
    fn image(width: usize, height: usize, value: impl Fn(usize, usize) -> f32) -> LinearImage {
        let pixels = (0..height)
            .flat_map(|y| (0..width).map(move |x| (x, y)))
            .map(|(x, y)| {
                let v = value(x, y);
                [v, v, v, 1.0]
            })
            .collect();
        LinearImage {
            width,
            height,
            pixels,
        }
    }

    fn red(image: &LinearImage) -> Vec<f32> {
        image.pixels.iter().map(|pixel| pixel[0]).collect()
    }

    #[test]
    fn full_blocks_are_averaged() {
        // 4×2, values 0..8 row by row; 2×2 blocks: (0+1+4+5)/4 and (2+3+6+7)/4.
        let source = image(4, 2, |x, y| (y * 4 + x) as f32);
        let result = downsample(&source, 2).expect("downsample");
        assert_eq!((result.width, result.height), (2, 1));
        assert_eq!(red(&result), [2.5, 4.5]);
        assert!(result.pixels.iter().all(|pixel| pixel[3] == 1.0));
    }

    #[test]
    fn partial_edge_blocks_average_what_exists() {
        // 5×3 with 2×2 blocks → 3×2; the right column and bottom row are partial blocks.
        let source = image(5, 3, |x, y| (y * 5 + x) as f32);
        let result = downsample(&source, 2).expect("downsample");
        assert_eq!((result.width, result.height), (3, 2));
        assert_eq!(
            red(&result),
            [
                (0.0 + 1.0 + 5.0 + 6.0) / 4.0,
                (2.0 + 3.0 + 7.0 + 8.0) / 4.0,
                (4.0 + 9.0) / 2.0,
                (10.0 + 11.0) / 2.0,
                (12.0 + 13.0) / 2.0,
                14.0,
            ]
        );
        // A factor larger than the image is one block of everything.
        let whole = downsample(&source, 10).expect("downsample");
        assert_eq!((whole.width, whole.height), (1, 1));
        assert_eq!(red(&whole), [7.0]);
    }

    #[test]
    fn factor_one_copies_and_zero_is_an_error() {
        let source = image(3, 2, |x, y| (x + 10 * y) as f32);
        assert_eq!(downsample(&source, 1), Ok(source.clone()));
        assert_eq!(
            downsample(&source, 0),
            Err(CompareError::ZeroDownsampleFactor)
        );
    }

    #[test]
    fn non_finite_pixels_are_left_out_of_their_block() {
        let mut source = image(2, 2, |x, y| (1 + x + 2 * y) as f32);
        source.pixels[0][1] = f32::NAN;
        let result = downsample(&source, 2).expect("downsample");
        assert_eq!(red(&result), [(2.0 + 3.0 + 4.0) / 3.0]);
        for pixel in &mut source.pixels {
            pixel[2] = f32::INFINITY;
        }
        let result = downsample(&source, 2).expect("downsample");
        assert!(result.pixels[0].iter().all(|value| value.is_nan()));
    }

    #[test]
    fn empty_and_malformed_images() {
        let empty = image(0, 0, |_, _| 0.0);
        let result = downsample(&empty, 3).expect("downsample");
        assert_eq!(
            (result.width, result.height, result.pixels.len()),
            (0, 0, 0)
        );
        let short = LinearImage {
            width: 2,
            height: 2,
            pixels: vec![[0.0; 4]; 3],
        };
        assert!(matches!(
            downsample(&short, 2),
            Err(CompareError::PixelCountMismatch {
                actual: 3,
                expected: 4,
                ..
            })
        ));
    }
}
