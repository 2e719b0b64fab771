//! The tonemapping stage: scene-referred linear images (usually read from
//! OpenEXR with [`crate::output::exr_read`]) to display-referred 8- or
//! 16-bit sRGB images written as PNG.
//!
//! This stage is separate from rendering: the renderer core writes linear
//! EXR and never calls it. The pipeline for each pixel is
//!
//! 1. non-finite values (NaN, ±∞) become 0 and are counted;
//! 2. colour is un-premultiplied by alpha (OpenEXR stores premultiplied
//!    colour, PNG stores straight colour); alpha is clamped to `[0, 1]`;
//! 3. exposure: multiply by `2^EV`, and with auto exposure also by the
//!    photographic exposure `1 / (1.2 · 2^EV100)` of the image;
//! 4. the [`Operator`] maps to linear `[0, 1]` ([`map_pixel`]);
//! 5. the sRGB transfer function (via `palette`);
//! 6. quantisation to 8 bits with triangular dither, or to 16 bits.
//!
//! Alpha stays linear and is written only when it is not 1 everywhere.

pub mod operators;
pub mod png_write;

pub use operators::{Operator, ParseOperatorError, luminance, map_pixel};
pub use png_write::{PngWriteError, write_png};

use std::fmt;
use std::str::FromStr;

use crate::output::exr_read::LinearImage;

/// The bit depth of the tonemapped image.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum BitDepth {
    /// 8 bits per channel, with optional triangular dither.
    #[default]
    Eight,
    /// 16 bits per channel, rounded without dither.
    Sixteen,
}

impl BitDepth {
    /// The number of bits per channel (8 or 16).
    pub fn bits(self) -> u8 {
        match self {
            BitDepth::Eight => 8,
            BitDepth::Sixteen => 16,
        }
    }
}

impl fmt::Display for BitDepth {
    fn fmt(&self, formatter: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(formatter, "{}", self.bits())
    }
}

/// The error for a bit depth other than `8` or `16`.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unsupported bit depth {text:?}; expected 8 or 16")]
pub struct ParseBitDepthError {
    /// The text that was not recognised.
    pub text: String,
}

impl FromStr for BitDepth {
    type Err = ParseBitDepthError;

    /// Parses `8` or `16`.
    fn from_str(text: &str) -> Result<Self, Self::Err> {
        match text.trim() {
            "8" => Ok(BitDepth::Eight),
            "16" => Ok(BitDepth::Sixteen),
            _ => Err(ParseBitDepthError {
                text: text.to_string(),
            }),
        }
    }
}

/// Settings of the tonemapping stage.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TonemapOptions {
    /// The tone-mapping operator.
    pub operator: Operator,
    /// Exposure adjustment in stops: colour is multiplied by `2^exposure_ev`
    /// (on top of auto exposure when that is on). NaN counts as 0.
    pub exposure_ev: f32,
    /// Photographic auto exposure from the image's log-average luminance
    /// (see [`auto_exposure_multiplier`]).
    pub auto_exposure: bool,
    /// Reinhard white point `Lw`: the exposed luminance that maps to white.
    /// `None` uses the maximum luminance of the exposed image. Ignored by the
    /// other operators.
    pub white_point: Option<f32>,
    /// 8 or 16 bits per channel.
    pub bit_depth: BitDepth,
    /// Triangular dither before 8-bit quantisation (ignored for 16 bits).
    pub dither: bool,
    /// Write the EXR's alpha into the PNG (straight alpha: colour is un-premultiplied). Off by default:
    /// the PNG then shows the rendered colour opaque, background included, as a preview should.
    pub keep_alpha: bool,
}

impl Default for TonemapOptions {
    /// AgX, no exposure change, no auto exposure, automatic white point,
    /// 8 bits with dither.
    fn default() -> Self {
        TonemapOptions {
            operator: Operator::Agx,
            exposure_ev: 0.0,
            auto_exposure: false,
            white_point: None,
            bit_depth: BitDepth::Eight,
            dither: true,
            keep_alpha: false,
        }
    }
}

/// A display-referred, sRGB-encoded image (alpha linear), ready for PNG.
#[derive(Debug, Clone, PartialEq)]
pub enum LdrImage {
    /// 8-bit RGB.
    Rgb8(image::RgbImage),
    /// 8-bit RGBA (straight alpha).
    Rgba8(image::RgbaImage),
    /// 16-bit RGB.
    Rgb16(image::ImageBuffer<image::Rgb<u16>, Vec<u16>>),
    /// 16-bit RGBA (straight alpha).
    Rgba16(image::ImageBuffer<image::Rgba<u16>, Vec<u16>>),
}

impl LdrImage {
    /// Width in pixels.
    pub fn width(&self) -> u32 {
        self.dimensions().0
    }

    /// Height in pixels.
    pub fn height(&self) -> u32 {
        self.dimensions().1
    }

    /// `(width, height)` in pixels.
    pub fn dimensions(&self) -> (u32, u32) {
        match self {
            LdrImage::Rgb8(image) => image.dimensions(),
            LdrImage::Rgba8(image) => image.dimensions(),
            LdrImage::Rgb16(image) => image.dimensions(),
            LdrImage::Rgba16(image) => image.dimensions(),
        }
    }

    /// Whether the image has an alpha channel.
    pub fn has_alpha(&self) -> bool {
        matches!(self, LdrImage::Rgba8(_) | LdrImage::Rgba16(_))
    }

    /// The bit depth per channel.
    pub fn bit_depth(&self) -> BitDepth {
        match self {
            LdrImage::Rgb8(_) | LdrImage::Rgba8(_) => BitDepth::Eight,
            LdrImage::Rgb16(_) | LdrImage::Rgba16(_) => BitDepth::Sixteen,
        }
    }
}

/// The outcome of [`tonemap`].
#[derive(Debug, Clone, PartialEq)]
pub struct TonemapResult {
    /// The tonemapped image.
    pub image: LdrImage,
    /// How many channel values (R, G, B or A) of the input were NaN or
    /// infinite and were replaced by 0.
    pub non_finite_count: usize,
    /// The total factor colour was multiplied by before the operator (auto
    /// exposure times `2^exposure_ev`).
    pub exposure_multiplier: f32,
}

/// The `δ` of the log-average luminance, which keeps black pixels from
/// sending the logarithm to −∞.
const LOG_AVERAGE_DELTA: f64 = 1e-4;

/// A pixel after removing non-finite values and un-premultiplying.
struct CleanPixel {
    /// Straight (un-premultiplied) linear colour, finite.
    rgb: [f32; 3],
    /// Alpha in `[0, 1]`.
    alpha: f32,
    /// How many of the four input values were non-finite.
    non_finite: usize,
}

impl CleanPixel {
    fn new(pixel: [f32; 4]) -> Self {
        let mut non_finite = 0;
        let clean = pixel.map(|value| {
            if value.is_finite() {
                value
            } else {
                non_finite += 1;
                0.0
            }
        });
        let alpha = clean[3].clamp(0.0, 1.0);
        let mut rgb = [clean[0], clean[1], clean[2]];
        if alpha > 0.0 && alpha < 1.0 {
            rgb = rgb.map(|value| value / alpha);
        }
        CleanPixel {
            rgb,
            alpha,
            non_finite,
        }
    }

    /// Whether the pixel takes part in image statistics (exposure and white
    /// point): not fully transparent.
    fn counts(&self) -> bool {
        self.alpha > 0.0
    }
}

/// The pixel at `(x, y)`, or opaque black if `pixels` is too short.
fn pixel_at(image: &LinearImage, x: u32, y: u32) -> [f32; 4] {
    (y as usize)
        .checked_mul(image.width)
        .and_then(|row| row.checked_add(x as usize))
        .and_then(|index| image.pixels.get(index))
        .copied()
        .unwrap_or([0.0, 0.0, 0.0, 1.0])
}

/// The log-average (geometric mean) luminance `exp(mean(ln(δ + L)))`,
/// `δ = 1e-4`, over the pixels whose colour is finite and whose alpha is not
/// 0 (colour un-premultiplied, negative luminance counted as 0). `None` when
/// no pixel qualifies.
pub fn log_average_luminance(image: &LinearImage) -> Option<f32> {
    log_average_of(&image.pixels)
}

/// [`log_average_luminance`] of a slice of pixels.
fn log_average_of(pixels: &[[f32; 4]]) -> Option<f32> {
    let mut sum = 0.0_f64;
    let mut count = 0_usize;
    for &pixel in pixels {
        let clean = CleanPixel::new(pixel);
        if clean.non_finite > 0 || !clean.counts() {
            continue;
        }
        let luminance = f64::from(luminance(clean.rgb)).max(0.0);
        if luminance.is_finite() {
            sum += (LOG_AVERAGE_DELTA + luminance).ln();
            count += 1;
        }
    }
    (count > 0).then(|| (sum / count as f64).exp() as f32)
}

/// The photographic exposure multiplier for a log-average luminance:
/// `EV100 = log2(Lavg · 100 / 12.5)`, multiplier `1 / (1.2 · 2^EV100)`
/// (maps the average to about 0.104, i.e. middle grey after a typical
/// camera's highlight headroom).
pub fn auto_exposure_multiplier(log_average_luminance: f32) -> f32 {
    let ev100 = (f64::from(log_average_luminance) * 100.0 / 12.5).log2();
    (1.0 / (1.2 * ev100.exp2())) as f32
}

/// Applies the sRGB transfer function (IEC 61966-2-1 piecewise curve) to
/// linear values, using `palette`, and clamps the result to `[0, 1]`.
///
/// The curve's end points are exact: linear values `>= 1` give exactly 1
/// (`1.055 − 0.055` rounds to just below 1 in `f32`) and values `<= 0` give 0.
pub fn encode_srgb(linear: [f32; 3]) -> [f32; 3] {
    let encoded =
        palette::Srgb::<f32>::from_linear(palette::LinSrgb::new(linear[0], linear[1], linear[2]));
    let (red, green, blue) = encoded.into_components();
    let mut result = [red, green, blue];
    for (value, &input) in result.iter_mut().zip(&linear) {
        *value = if input >= 1.0 {
            1.0
        } else if input > 0.0 {
            value.clamp(0.0, 1.0)
        } else {
            0.0
        };
    }
    result
}

/// Deterministic triangular (TPDF) dither noise in `[-1, 1)` LSB for pixel
/// `(x, y)` and channel `channel`: `u1 + u2 − 1` with `u1`, `u2` uniform in
/// `[0, 1)` from a SplitMix64 hash of the coordinates.
fn dither_noise(x: u32, y: u32, channel: u32) -> f32 {
    let mut state = (u64::from(x) | (u64::from(y) << 32))
        ^ u64::from(channel)
            .wrapping_add(1)
            .wrapping_mul(0x9E37_79B9_7F4A_7C15);
    state = (state ^ (state >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    state = (state ^ (state >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    state ^= state >> 31;
    const SCALE: f32 = 1.0 / (1u32 << 24) as f32;
    let first = (state >> 40) as f32 * SCALE;
    let second = ((state >> 16) & 0x00FF_FFFF) as f32 * SCALE;
    first + second - 1.0
}

/// Quantises an encoded value in `[0, 1]` to 8 bits:
/// `floor(255 v + 0.5 + n)` clamped to `[0, 255]`, with `n` the triangular
/// dither noise when `dither` is on. Exact 0 and 1 are not dithered, so pure
/// black and pure white stay exact.
fn quantize_eight(value: f32, x: u32, y: u32, channel: u32, dither: bool) -> u8 {
    let noise = if dither && value > 0.0 && value < 1.0 {
        dither_noise(x, y, channel)
    } else {
        0.0
    };
    (value * 255.0 + 0.5 + noise).floor().clamp(0.0, 255.0) as u8
}

/// Quantises a value in `[0, 1]` to 16 bits: `round(65535 v)`.
fn quantize_sixteen(value: f32) -> u16 {
    (value * 65535.0).round().clamp(0.0, 65535.0) as u16
}

/// Tonemaps a linear image to an sRGB-encoded 8- or 16-bit image.
///
/// See the [module documentation](self) for the pipeline. The output has
/// `image.width × image.height` pixels (saturated to `u32`); pixels missing
/// from a too-short `image.pixels` are opaque black. The output has alpha
/// exactly when some input alpha (non-finite → 0, clamped to `[0, 1]`) is not
/// 1. The same input and options always give the same output.
pub fn tonemap(image: &LinearImage, options: &TonemapOptions) -> TonemapResult {
    let opaque;
    let image = if options.keep_alpha {
        image
    } else {
        opaque = LinearImage {
            width: image.width,
            height: image.height,
            pixels: image
                .pixels
                .iter()
                .map(|p| [p[0], p[1], p[2], 1.0])
                .collect(),
        };
        &opaque
    };
    let width = u32::try_from(image.width).unwrap_or(u32::MAX);
    let height = u32::try_from(image.height).unwrap_or(u32::MAX);
    let pixel_count = image.width.saturating_mul(image.height);
    let pixels = image.pixels.get(..pixel_count).unwrap_or(&image.pixels);

    let mut non_finite_count = 0_usize;
    let mut has_alpha = false;
    for &pixel in pixels {
        let clean = CleanPixel::new(pixel);
        non_finite_count += clean.non_finite;
        has_alpha |= clean.alpha != 1.0;
    }

    let mut exposure_multiplier = if options.exposure_ev.is_nan() {
        1.0
    } else {
        options.exposure_ev.exp2()
    };
    if options.auto_exposure
        && let Some(average) = log_average_of(pixels)
    {
        exposure_multiplier *= auto_exposure_multiplier(average);
    }

    let exposed = |clean: &CleanPixel| clean.rgb.map(|value| value * exposure_multiplier);
    let white_luminance = match options.white_point {
        Some(white) => white,
        None => pixels
            .iter()
            .map(|&pixel| CleanPixel::new(pixel))
            .filter(CleanPixel::counts)
            .map(|clean| luminance(exposed(&clean)))
            .filter(|luminance| luminance.is_finite())
            .fold(0.0_f32, f32::max),
    };

    let display_pixel = |x: u32, y: u32| -> ([f32; 3], f32) {
        let clean = CleanPixel::new(pixel_at(image, x, y));
        let mapped = map_pixel(options.operator, exposed(&clean), white_luminance);
        (encode_srgb(mapped), clean.alpha)
    };
    let dither = options.dither;
    let eight = |x: u32, y: u32, values: &[f32]| -> [u8; 4] {
        let mut out = [0_u8; 4];
        for (channel, (slot, &value)) in out.iter_mut().zip(values).enumerate() {
            *slot = if channel < 3 {
                quantize_eight(value, x, y, channel as u32, dither)
            } else {
                quantize_eight(value, x, y, channel as u32, false)
            };
        }
        out
    };

    let ldr = match (options.bit_depth, has_alpha) {
        (BitDepth::Eight, false) => {
            LdrImage::Rgb8(image::RgbImage::from_fn(width, height, |x, y| {
                let (rgb, _) = display_pixel(x, y);
                let [r, g, b, _] = eight(x, y, &rgb);
                image::Rgb([r, g, b])
            }))
        }
        (BitDepth::Eight, true) => {
            LdrImage::Rgba8(image::RgbaImage::from_fn(width, height, |x, y| {
                let (rgb, alpha) = display_pixel(x, y);
                image::Rgba(eight(x, y, &[rgb[0], rgb[1], rgb[2], alpha]))
            }))
        }
        (BitDepth::Sixteen, false) => {
            LdrImage::Rgb16(image::ImageBuffer::from_fn(width, height, |x, y| {
                let (rgb, _) = display_pixel(x, y);
                image::Rgb(rgb.map(quantize_sixteen))
            }))
        }
        (BitDepth::Sixteen, true) => {
            LdrImage::Rgba16(image::ImageBuffer::from_fn(width, height, |x, y| {
                let (rgb, alpha) = display_pixel(x, y);
                image::Rgba([rgb[0], rgb[1], rgb[2], alpha].map(quantize_sixteen))
            }))
        }
    };

    TonemapResult {
        image: ldr,
        non_finite_count,
        exposure_multiplier,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn flat_image(width: usize, height: usize, pixel: [f32; 4]) -> LinearImage {
        LinearImage {
            width,
            height,
            pixels: vec![pixel; width * height],
        }
    }

    fn options(operator: Operator) -> TonemapOptions {
        TonemapOptions {
            operator,
            keep_alpha: true,
            ..TonemapOptions::default()
        }
    }

    #[test]
    fn without_keep_alpha_the_png_is_opaque_and_colour_is_as_rendered() {
        let mut image = flat_image(2, 1, [0.5, 0.5, 0.5, 1.0]);
        image.pixels[1] = [0.25, 0.25, 0.25, 0.0];
        let result = tonemap(
            &image,
            &TonemapOptions {
                operator: Operator::Clamp,
                dither: false,
                ..TonemapOptions::default()
            },
        );
        let LdrImage::Rgb8(buffer) = &result.image else {
            panic!("expected opaque RGB, got {:?}", result.image)
        };
        let grey = (encode_srgb([0.25; 3])[0] * 255.0).round() as u8;
        assert_eq!(buffer.get_pixel(1, 0).0, [grey, grey, grey]);
    }

    #[test]
    fn defaults() {
        let defaults = TonemapOptions::default();
        assert_eq!(defaults.operator, Operator::Agx);
        assert_eq!(defaults.exposure_ev, 0.0);
        assert!(!defaults.auto_exposure);
        assert_eq!(defaults.white_point, None);
        assert_eq!(defaults.bit_depth, BitDepth::Eight);
        assert!(defaults.dither);
        assert_eq!("16".parse::<BitDepth>(), Ok(BitDepth::Sixteen));
        assert_eq!(BitDepth::Eight.to_string(), "8");
        assert!("12".parse::<BitDepth>().is_err());
    }

    #[test]
    fn srgb_encoding() {
        let [value, _, _] = encode_srgb([0.18, 0.0, 1.0]);
        assert!((value - 0.461).abs() < 0.001, "{value}");
        assert_eq!(encode_srgb([0.0, 1.0, 0.002]), [0.0, 1.0, 0.002 * 12.92]);
        // Matches the piecewise formula above the linear segment.
        for linear in [0.0031309_f32, 0.01, 0.5, 0.9] {
            let expected = 1.055 * linear.powf(1.0 / 2.4) - 0.055;
            assert!((encode_srgb([linear; 3])[0] - expected).abs() < 1e-6);
        }
    }

    #[test]
    fn dither_is_triangular_and_deterministic() {
        let mut sum = 0.0_f64;
        let mut minimum = f32::MAX;
        let mut maximum = f32::MIN;
        let count = 256 * 256;
        for y in 0..256 {
            for x in 0..256 {
                let noise = dither_noise(x, y, 1);
                minimum = minimum.min(noise);
                maximum = maximum.max(noise);
                sum += f64::from(noise);
            }
        }
        assert!((sum / f64::from(count)).abs() < 0.01);
        assert!(minimum >= -1.0 && maximum < 1.0);
        assert!(minimum < -0.9 && maximum > 0.9);
        assert_eq!(dither_noise(3, 4, 0), dither_noise(3, 4, 0));
        assert_ne!(dither_noise(3, 4, 0), dither_noise(4, 3, 0));
        assert_ne!(dither_noise(3, 4, 0), dither_noise(3, 4, 1));
    }

    #[test]
    fn dither_keeps_flat_field_mean() {
        // Clamp + sRGB: choose the linear value whose encoding is 100.3 / 255.
        let encoded = 100.3_f32 / 255.0;
        let linear = ((encoded + 0.055) / 1.055).powf(2.4);
        let image = flat_image(128, 96, [linear, linear, linear, 1.0]);
        let result = tonemap(&image, &options(Operator::Clamp));
        let LdrImage::Rgb8(buffer) = &result.image else {
            panic!("expected 8-bit RGB");
        };
        for channel in 0..3 {
            let values: Vec<u8> = buffer.pixels().map(|pixel| pixel[channel]).collect();
            let mean =
                values.iter().map(|&value| f64::from(value)).sum::<f64>() / values.len() as f64;
            assert!((mean - 100.3).abs() < 0.5, "channel {channel}: mean {mean}");
            // Dither actually varies the output.
            assert!(values.iter().any(|&value| value != values[0]));
            assert!(values.iter().all(|&value| (99..=102).contains(&value)));
        }
        // Same image in, same image out.
        assert_eq!(tonemap(&image, &options(Operator::Clamp)), result);

        // Without dither the field is flat and rounded.
        let undithered = tonemap(
            &image,
            &TonemapOptions {
                dither: false,
                ..options(Operator::Clamp)
            },
        );
        let LdrImage::Rgb8(buffer) = &undithered.image else {
            panic!("expected 8-bit RGB");
        };
        assert!(buffer.pixels().all(|pixel| pixel.0 == [100, 100, 100]));
    }

    #[test]
    fn pure_black_and_white_are_exact() {
        let black = tonemap(
            &flat_image(8, 8, [0.0, 0.0, 0.0, 1.0]),
            &options(Operator::Clamp),
        );
        let LdrImage::Rgb8(buffer) = &black.image else {
            panic!("expected 8-bit RGB");
        };
        assert!(buffer.pixels().all(|pixel| pixel.0 == [0, 0, 0]));
        let white = tonemap(
            &flat_image(8, 8, [5.0, 5.0, 5.0, 1.0]),
            &options(Operator::Clamp),
        );
        let LdrImage::Rgb8(buffer) = &white.image else {
            panic!("expected 8-bit RGB");
        };
        assert!(buffer.pixels().all(|pixel| pixel.0 == [255, 255, 255]));
    }

    #[test]
    fn sixteen_bit_rounds_without_dither() {
        let image = flat_image(4, 3, [0.18, 1.0, 0.0, 1.0]);
        let result = tonemap(
            &image,
            &TonemapOptions {
                bit_depth: BitDepth::Sixteen,
                ..options(Operator::Clamp)
            },
        );
        let LdrImage::Rgb16(buffer) = &result.image else {
            panic!("expected 16-bit RGB");
        };
        let expected = (encode_srgb([0.18; 3])[0] * 65535.0).round() as u16;
        assert!(buffer.pixels().all(|pixel| pixel.0 == [expected, 65535, 0]));
        assert_eq!(result.image.bit_depth(), BitDepth::Sixteen);
    }

    #[test]
    fn alpha_decides_rgba_and_is_linear() {
        let opaque = tonemap(
            &flat_image(2, 2, [0.5, 0.5, 0.5, 1.0]),
            &options(Operator::Clamp),
        );
        assert!(matches!(opaque.image, LdrImage::Rgb8(_)));

        let mut image = flat_image(2, 2, [0.5, 0.5, 0.5, 1.0]);
        // Premultiplied 0.5 grey at 50 % coverage, and a transparent pixel.
        image.pixels[1] = [0.25, 0.25, 0.25, 0.5];
        image.pixels[2] = [0.0, 0.0, 0.0, 0.0];
        for bit_depth in [BitDepth::Eight, BitDepth::Sixteen] {
            let result = tonemap(
                &image,
                &TonemapOptions {
                    bit_depth,
                    dither: false,
                    ..options(Operator::Clamp)
                },
            );
            assert!(result.image.has_alpha());
            match &result.image {
                LdrImage::Rgba8(buffer) => {
                    let grey = (encode_srgb([0.5; 3])[0] * 255.0).round() as u8;
                    assert_eq!(buffer.get_pixel(0, 0).0, [grey, grey, grey, 255]);
                    // Un-premultiplied colour, linear alpha round(0.5 · 255).
                    assert_eq!(buffer.get_pixel(1, 0).0, [grey, grey, grey, 128]);
                    assert_eq!(buffer.get_pixel(0, 1).0[3], 0);
                }
                LdrImage::Rgba16(buffer) => {
                    assert_eq!(buffer.get_pixel(1, 0).0[3], 32768);
                    assert_eq!(buffer.get_pixel(0, 0).0[3], 65535);
                }
                other => panic!("expected RGBA, got {other:?}"),
            }
        }
    }

    #[test]
    fn non_finite_values_become_zero_and_are_counted() {
        let mut image = flat_image(3, 1, [0.5, 0.5, 0.5, 1.0]);
        image.pixels[0] = [f32::NAN, 0.5, 0.5, 1.0];
        image.pixels[1] = [f32::INFINITY, f32::NEG_INFINITY, 0.5, 1.0];
        for operator in Operator::ALL {
            let result = tonemap(
                &image,
                &TonemapOptions {
                    dither: false,
                    auto_exposure: true,
                    ..options(operator)
                },
            );
            assert_eq!(result.non_finite_count, 3, "{operator}");
            assert!(result.exposure_multiplier.is_finite());
            let LdrImage::Rgb8(buffer) = &result.image else {
                panic!("expected 8-bit RGB");
            };
            if operator == Operator::Clamp {
                assert_eq!(buffer.get_pixel(1, 0).0[0], 0);
                assert_eq!(buffer.get_pixel(1, 0).0[1], 0);
            }
        }
        let mut image = flat_image(2, 1, [0.5, 0.5, 0.5, 1.0]);
        image.pixels[0][3] = f32::NAN;
        let result = tonemap(&image, &options(Operator::Agx));
        assert_eq!(result.non_finite_count, 1);
        assert!(result.image.has_alpha());
    }

    #[test]
    fn exposure_and_auto_exposure() {
        let image = flat_image(4, 4, [0.25, 0.25, 0.25, 1.0]);
        let result = tonemap(
            &image,
            &TonemapOptions {
                exposure_ev: 1.0,
                ..options(Operator::Clamp)
            },
        );
        assert_eq!(result.exposure_multiplier, 2.0);

        // Log-average of a constant image is δ + L.
        let average = log_average_luminance(&image).expect("average");
        assert!((average - 0.2501).abs() < 1e-5, "{average}");
        // EV100 = log2(L · 8), multiplier = 1 / (1.2 · 8 L) = 1 / (9.6 L).
        let expected = 1.0 / (9.6 * average);
        assert!((auto_exposure_multiplier(average) - expected).abs() < 1e-5);
        let result = tonemap(
            &image,
            &TonemapOptions {
                auto_exposure: true,
                exposure_ev: -1.0,
                ..options(Operator::Clamp)
            },
        );
        assert!((result.exposure_multiplier - expected / 2.0).abs() < 1e-5);

        // Geometric mean of two luminances.
        let mut image = flat_image(2, 1, [1.0, 1.0, 1.0, 1.0]);
        image.pixels[1] = [4.0, 4.0, 4.0, 1.0];
        let average = log_average_luminance(&image).expect("average");
        let expected = ((1.0001_f64.ln() + 4.0001_f64.ln()) / 2.0).exp() as f32;
        assert!((average - expected).abs() < 1e-5);
        // Auto exposure makes the result independent of the input scale.
        let brighter = LinearImage {
            pixels: image
                .pixels
                .iter()
                .map(|p| [p[0] * 8.0, p[1] * 8.0, p[2] * 8.0, 1.0])
                .collect(),
            ..image.clone()
        };
        let auto = TonemapOptions {
            auto_exposure: true,
            ..options(Operator::Agx)
        };
        let first = tonemap(&image, &auto).image;
        let second = tonemap(&brighter, &auto).image;
        let (LdrImage::Rgb8(first), LdrImage::Rgb8(second)) = (first, second) else {
            panic!("expected 8-bit RGB");
        };
        for (a, b) in first.pixels().zip(second.pixels()) {
            for channel in 0..3 {
                assert!(a[channel].abs_diff(b[channel]) <= 1);
            }
        }
        assert_eq!(log_average_luminance(&flat_image(0, 0, [0.0; 4])), None);
    }

    #[test]
    fn reinhard_default_white_point_is_image_maximum() {
        let mut image = flat_image(2, 1, [0.5, 0.5, 0.5, 1.0]);
        image.pixels[1] = [8.0, 8.0, 8.0, 1.0];
        let no_dither = TonemapOptions {
            dither: false,
            ..options(Operator::Reinhard)
        };
        let result = tonemap(&image, &no_dither);
        let LdrImage::Rgb8(buffer) = &result.image else {
            panic!("expected 8-bit RGB");
        };
        // The brightest pixel maps to exactly white.
        assert_eq!(buffer.get_pixel(1, 0).0, [255, 255, 255]);
        let expected = map_pixel(Operator::Reinhard, [0.5; 3], 8.0);
        let expected = (encode_srgb(expected)[0] * 255.0).round() as u8;
        assert_eq!(buffer.get_pixel(0, 0).0[0], expected);

        // An explicit white point is used as given (in exposed units).
        let result = tonemap(
            &image,
            &TonemapOptions {
                white_point: Some(1e6),
                exposure_ev: 1.0,
                ..no_dither
            },
        );
        let LdrImage::Rgb8(buffer) = &result.image else {
            panic!("expected 8-bit RGB");
        };
        let expected = (encode_srgb([0.5; 3])[0] * 255.0).round() as u8; // 1 / (1 + 1)
        assert_eq!(buffer.get_pixel(0, 0).0[0], expected);
    }

    #[test]
    fn mismatched_and_empty_images_do_not_panic() {
        let short = LinearImage {
            width: 4,
            height: 4,
            pixels: vec![[1.0, 1.0, 1.0, 1.0]; 3],
        };
        let result = tonemap(&short, &options(Operator::Clamp));
        assert_eq!(result.image.dimensions(), (4, 4));
        let LdrImage::Rgb8(buffer) = &result.image else {
            panic!("expected 8-bit RGB");
        };
        assert_eq!(buffer.get_pixel(3, 3).0, [0, 0, 0]);
        let empty = tonemap(&flat_image(0, 5, [0.0; 4]), &TonemapOptions::default());
        assert_eq!(empty.image.dimensions(), (0, 5));
    }

    #[test]
    fn tonemapped_image_writes_and_reads_back() {
        let width = 16;
        let height = 8;
        let pixels = (0..width * height)
            .map(|index| {
                let value = (index as f32 / 16.0).exp2() * 0.01;
                [value, value * 0.5, value * 0.25, 1.0]
            })
            .collect();
        let image = LinearImage {
            width,
            height,
            pixels,
        };
        let result = tonemap(&image, &TonemapOptions::default());
        let directory = tempfile::Builder::new()
            .prefix("prism-tonemap-test-")
            .tempdir()
            .expect("create test directory");
        let path = directory.path().join("tonemapped.png");
        write_png(&path, &result.image).expect("write PNG");
        let LdrImage::Rgb8(buffer) = &result.image else {
            panic!("expected 8-bit RGB");
        };
        assert_eq!(&image::open(&path).expect("read PNG").to_rgb8(), buffer);
    }
}
