//! 2D textures for BSDF parameters, looked up by surface `uv` exactly as Mitsuba 3 does
//! (`src/textures/checkerboard.cpp`, `src/textures/bitmap.cpp` over Dr.Jit's `Texture`):
//!
//! - every texture first maps `uv` through its `to_uv` transform;
//! - `checkerboard`: `color0` where the fractional parts of u and v are both above ½ or both at most ½,
//!   `color1` elsewhere (so a unit square holds 2×2 cells);
//! - `bitmap`: texel `(x, y)` covers `[x/w, (x+1)/w) × [y/h, (y+1)/h)` with `y` counted from the **top** row
//!   of the image file: v is *not* flipped (Mitsuba's OBJ loader flips v instead, `v ← 1 − v`). Bilinear
//!   filtering interpolates between texel centres (`p = uv·size − ½`); wrap modes act on texel indices.
//!
//! PNG files are sRGB-decoded unless `raw`, EXR files are linear (Mitsuba's defaults); alpha is dropped and
//! grey images are replicated into RGB.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use glam::{Affine2, Vec2};

use crate::radiance::{MeasuredSpectrum, Radiance, Rgb};

/// How a bitmap is interpolated (Mitsuba's `filter_type`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum FilterType {
    /// Bilinear interpolation between the four nearest texel centres (the default).
    #[default]
    Bilinear,
    /// The texel containing the point.
    Nearest,
}

impl FilterType {
    /// From Mitsuba's name (`bilinear`, `nearest`).
    #[must_use]
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "bilinear" => Some(Self::Bilinear),
            "nearest" => Some(Self::Nearest),
            _ => None,
        }
    }
}

/// What a bitmap does outside `[0, 1]²` (Mitsuba's `wrap_mode`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum WrapMode {
    /// Tile (the default).
    #[default]
    Repeat,
    /// Tile, mirroring every other copy.
    Mirror,
    /// Extend the edge texels.
    Clamp,
}

impl WrapMode {
    /// From Mitsuba's name (`repeat`, `mirror`, `clamp`).
    #[must_use]
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "repeat" => Some(Self::Repeat),
            "mirror" => Some(Self::Mirror),
            "clamp" => Some(Self::Clamp),
            _ => None,
        }
    }
}

/// A linear RGB image, rows from the top of the picture down.
#[derive(Clone, Debug, PartialEq)]
pub struct RgbImage {
    width: usize,
    height: usize,
    pixels: Vec<Rgb>,
    mean_luminance: f32,
}

/// Why a texture image could not be made or read.
#[derive(Debug, thiserror::Error)]
pub enum TextureError {
    /// The pixel count does not match the size, or the size is zero or too large.
    #[error("a {width}×{height} texture needs {} pixels, got {pixels}", width * height)]
    Size {
        /// Width in pixels.
        width: usize,
        /// Height in pixels.
        height: usize,
        /// Number of pixels given.
        pixels: usize,
    },
    /// A PNG (or other `image`-crate) file could not be read or decoded.
    #[error("could not read texture {}: {source}", .path.display())]
    Image {
        /// The file.
        path: PathBuf,
        /// The decoder's error.
        #[source]
        source: image::ImageError,
    },
    /// An OpenEXR file could not be read (or has no R, G, B channels).
    #[error("could not read OpenEXR texture {}: {source}", .path.display())]
    Exr {
        /// The file.
        path: PathBuf,
        /// The decoder's error.
        #[source]
        source: exr::error::Error,
    },
    /// The file extension is neither `.png` nor `.exr`.
    #[error("unsupported texture format {} (expected .png or .exr)", .path.display())]
    UnsupportedFormat {
        /// The file.
        path: PathBuf,
    },
}

/// Largest texture side, matching the renderer's resolution limit.
const MAX_SIDE: usize = 32_768;

impl RgbImage {
    /// An image from its pixels (row-major, top row first).
    ///
    /// # Errors
    /// [`TextureError::Size`] when `pixels.len() != width·height` or a side is 0 or above 32768.
    pub fn new(width: usize, height: usize, pixels: Vec<Rgb>) -> Result<Self, TextureError> {
        if width == 0
            || height == 0
            || width > MAX_SIDE
            || height > MAX_SIDE
            || pixels.len() != width * height
        {
            return Err(TextureError::Size {
                width,
                height,
                pixels: pixels.len(),
            });
        }
        // Mitsuba's `mean()` of an RGB bitmap: the average luminance (used to weight plastic's lobes).
        let sum: f64 = pixels.iter().map(|p| f64::from(luminance(*p))).sum();
        let mean_luminance = (sum / pixels.len() as f64) as f32;
        Ok(Self {
            width,
            height,
            pixels,
            mean_luminance,
        })
    }

    /// Reads a PNG (sRGB-decoded to linear unless `raw`) or an OpenEXR file (linear; `raw` has no effect),
    /// chosen by the extension.
    ///
    /// # Errors
    /// When the file cannot be read or decoded, or has another extension.
    pub fn load(path: &Path, raw: bool) -> Result<Self, TextureError> {
        let extension = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        match extension.as_deref() {
            Some("png") => Self::load_png(path, raw),
            Some("exr") => Self::load_exr(path),
            _ => Err(TextureError::UnsupportedFormat {
                path: path.to_path_buf(),
            }),
        }
    }

    fn load_png(path: &Path, raw: bool) -> Result<Self, TextureError> {
        let image_error = |source| TextureError::Image {
            path: path.to_path_buf(),
            source,
        };
        let decoded = image::ImageReader::open(path)
            .map_err(|e| image_error(image::ImageError::IoError(e)))?
            .with_guessed_format()
            .map_err(|e| image_error(image::ImageError::IoError(e)))?
            .decode()
            .map_err(image_error)?;
        // 8- and 16-bit values over their full range, as Mitsuba's loader normalises them.
        let rgb = decoded.into_rgb32f();
        let (width, height) = (rgb.width() as usize, rgb.height() as usize);
        let pixels = rgb
            .pixels()
            .map(|p| {
                let [r, g, b] = p.0;
                if raw {
                    Rgb::new(r, g, b)
                } else {
                    let linear: palette::LinSrgb<f32> = palette::Srgb::new(r, g, b).into_linear();
                    Rgb::new(linear.red, linear.green, linear.blue)
                }
            })
            .collect();
        Self::new(width, height, pixels)
    }

    fn load_exr(path: &Path) -> Result<Self, TextureError> {
        let image = exr::prelude::read_first_rgba_layer_from_file(
            path,
            |resolution, _| {
                (
                    resolution.width(),
                    vec![Rgb::BLACK; resolution.width() * resolution.height()],
                )
            },
            |(width, pixels): &mut (usize, Vec<Rgb>),
             position,
             (r, g, b, _a): (f32, f32, f32, f32)| {
                pixels[position.y() * *width + position.x()] = Rgb::new(r, g, b);
            },
        )
        .map_err(|source| TextureError::Exr {
            path: path.to_path_buf(),
            source,
        })?;
        let size = image.layer_data.size;
        let (_, pixels) = image.layer_data.channel_data.pixels;
        Self::new(size.width(), size.height(), pixels)
    }

    /// Width in pixels.
    #[must_use]
    pub fn width(&self) -> usize {
        self.width
    }

    /// Height in pixels.
    #[must_use]
    pub fn height(&self) -> usize {
        self.height
    }

    /// The texel in column `x`, row `y` (from the top).
    ///
    /// # Panics
    /// When `x ≥ width` or `y ≥ height`.
    #[inline]
    #[must_use]
    pub fn texel(&self, x: usize, y: usize) -> Rgb {
        self.pixels[y * self.width + x]
    }

    /// Average luminance over all texels.
    #[must_use]
    pub fn mean_luminance(&self) -> f32 {
        self.mean_luminance
    }
}

/// Where a BSDF parameter's colour comes from.
#[derive(Clone, Debug, PartialEq)]
pub enum Texture2d {
    /// One colour everywhere.
    Constant(Rgb),
    /// One measured spectrum everywhere (a tabulated reflectance): evaluated per wavelength in spectral
    /// mode ([`Texture2d::eval_radiance`]); its RGB stand-in ([`MeasuredSpectrum::rgb`]) is the colour
    /// [`Texture2d::eval`] returns, which RGB mode, the albedo AOV, cutoff and sampling weights use.
    Measured(Arc<MeasuredSpectrum>),
    /// Mitsuba's `checkerboard` (defaults: `color0` 0.4, `color1` 0.2, identity `to_uv`).
    Checkerboard {
        /// Colour where the fractional parts of u and v are on the same side of ½.
        color0: Rgb,
        /// The other cells.
        color1: Rgb,
        /// Map applied to the surface `uv` first.
        to_uv: Affine2,
    },
    /// Mitsuba's `bitmap`.
    Bitmap {
        /// The texels (shared between copies of the BSDF).
        image: Arc<RgbImage>,
        /// Interpolation.
        filter: FilterType,
        /// Behaviour outside the unit square.
        wrap: WrapMode,
        /// Map applied to the surface `uv` first.
        to_uv: Affine2,
    },
}

impl Texture2d {
    /// Whether the texture is the same at every uv (a constant colour or measured spectrum), so evaluating
    /// it reads no uv.
    #[inline]
    #[must_use]
    pub fn is_uniform(&self) -> bool {
        matches!(self, Self::Constant(_) | Self::Measured(_))
    }

    /// A constant grey.
    #[must_use]
    pub const fn grey(value: f32) -> Self {
        Self::Constant(Rgb::new(value, value, value))
    }

    /// A bitmap with Mitsuba's defaults (bilinear, repeat, identity `to_uv`).
    #[must_use]
    pub fn bitmap(image: Arc<RgbImage>) -> Self {
        Self::Bitmap {
            image,
            filter: FilterType::Bilinear,
            wrap: WrapMode::Repeat,
            to_uv: Affine2::IDENTITY,
        }
    }

    /// The colour at surface coordinates `uv`.
    #[inline]
    #[must_use]
    pub fn eval(&self, uv: Vec2) -> Rgb {
        match self {
            Self::Constant(c) => *c,
            Self::Measured(m) => m.rgb,
            Self::Checkerboard {
                color0,
                color1,
                to_uv,
            } => {
                let p = to_uv.transform_point2(uv);
                let fraction = p - p.floor();
                if (fraction.x > 0.5) == (fraction.y > 0.5) {
                    *color0
                } else {
                    *color1
                }
            }
            Self::Bitmap {
                image,
                filter,
                wrap,
                to_uv,
            } => lookup(image, *filter, *wrap, to_uv.transform_point2(uv)),
        }
    }

    /// The value at `uv` in the radiance variant: [`Radiance::from_rgb`] of [`Texture2d::eval`], except for a
    /// measured spectrum, which is [`Radiance::from_measured`] (its stand-in in RGB mode, so RGB renders
    /// are the same as when it was an RGB constant; the curve at the sample's wavelengths in spectral mode).
    #[inline]
    #[must_use]
    pub fn eval_radiance<R: Radiance>(&self, uv: Vec2, wavelengths: &R::Wavelengths) -> R {
        match self {
            // A constant's colour read straight from the texture: through `eval`, whose arms meet in one
            // value, it was copied to the stack as 8 + 4 bytes and read back by the spectral conversion
            // as 4 + 8 (a store-forwarding stall, 8 % of a portable build's spectral Cornell box).
            Self::Constant(rgb) => R::from_rgb(*rgb, wavelengths),
            Self::Measured(m) => R::from_measured(m, wavelengths),
            _ => R::from_rgb(self.eval(uv), wavelengths),
        }
    }

    /// `eval(uv) × scale` in the radiance variant: the colour scaled before [`Radiance::from_rgb`] (as the
    /// BSDFs have always computed it), a measured spectrum's curve scaled after evaluation. In RGB mode
    /// both are the same numbers as `eval(uv) × scale`.
    #[inline]
    #[must_use]
    pub fn eval_scaled<R: Radiance>(
        &self,
        uv: Vec2,
        scale: f32,
        wavelengths: &R::Wavelengths,
    ) -> R {
        match self {
            // Read straight from the texture, as in `eval_radiance`.
            Self::Constant(rgb) => R::from_rgb(*rgb * scale, wavelengths),
            Self::Measured(m) => R::from_measured(m, wavelengths) * scale,
            _ => R::from_rgb(self.eval(uv) * scale, wavelengths),
        }
    }

    /// The measured spectrum, for a [`Texture2d::Measured`].
    #[must_use]
    pub fn measured(&self) -> Option<&MeasuredSpectrum> {
        match self {
            Self::Measured(m) => Some(m),
            _ => None,
        }
    }

    /// Mitsuba's `Texture::mean()`: the channel average of a constant, the mean of a checkerboard's two
    /// colours, a bitmap's average luminance.
    #[must_use]
    pub fn mean(&self) -> f32 {
        let channel_mean = |c: &Rgb| (c.r + c.g + c.b) / 3.0;
        match self {
            Self::Constant(c) => channel_mean(c),
            Self::Measured(m) => channel_mean(&m.rgb),
            Self::Checkerboard { color0, color1, .. } => {
                0.5 * (channel_mean(color0) + channel_mean(color1))
            }
            Self::Bitmap { image, .. } => image.mean_luminance(),
        }
    }
}

impl Default for Texture2d {
    fn default() -> Self {
        Self::Constant(Rgb::WHITE)
    }
}

impl From<Rgb> for Texture2d {
    fn from(c: Rgb) -> Self {
        Self::Constant(c)
    }
}

/// Rec.709 luminance (Mitsuba's `luminance`).
#[inline]
fn luminance(c: Rgb) -> f32 {
    c.r * 0.212_671 + c.g * 0.715_160 + c.b * 0.072_169
}

fn lookup(image: &RgbImage, filter: FilterType, wrap: WrapMode, uv: Vec2) -> Rgb {
    let size = Vec2::new(image.width as f32, image.height as f32);
    let texel = |x: i32, y: i32| {
        let x = wrap_index(x, image.width as i32, wrap);
        let y = wrap_index(y, image.height as i32, wrap);
        image.texel(x as usize, y as usize)
    };
    match filter {
        FilterType::Nearest => {
            let p = (uv * size).floor();
            texel(p.x as i32, p.y as i32)
        }
        FilterType::Bilinear => {
            let p = uv * size - 0.5;
            let i = p.floor();
            let w1 = p - i;
            let w0 = Vec2::ONE - w1;
            let (x, y) = (i.x as i32, i.y as i32);
            texel(x, y) * (w0.x * w0.y)
                + texel(x.saturating_add(1), y) * (w1.x * w0.y)
                + texel(x, y.saturating_add(1)) * (w0.x * w1.y)
                + texel(x.saturating_add(1), y.saturating_add(1)) * (w1.x * w1.y)
        }
    }
}

/// Dr.Jit's `Texture::wrap` on one integer texel coordinate.
fn wrap_index(position: i32, resolution: i32, wrap: WrapMode) -> i32 {
    match wrap {
        WrapMode::Clamp => position.clamp(0, resolution - 1),
        WrapMode::Repeat | WrapMode::Mirror => {
            // Truncating division of the coordinate shifted by one for negatives: `div` counts whole
            // copies toward zero.
            let shifted = if position < 0 { position + 1 } else { position };
            let div = shifted / resolution;
            let mut modulo = position - div * resolution;
            if modulo < 0 {
                modulo += resolution;
            }
            if wrap == WrapMode::Mirror && (((div & 1) == 0) == (position < 0)) {
                // Every other copy mirrored: odd copies to the right, even ones to the left.
                resolution - 1 - modulo
            } else {
                modulo
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ramp(width: usize, height: usize) -> Arc<RgbImage> {
        let pixels = (0..height)
            .flat_map(|y| (0..width).map(move |x| Rgb::new(x as f32, y as f32, 1.0)))
            .collect();
        Arc::new(RgbImage::new(width, height, pixels).expect("valid size"))
    }

    #[test]
    fn checkerboard_follows_mitsuba() {
        let checker = Texture2d::Checkerboard {
            color0: Rgb::new(0.4, 0.4, 0.4),
            color1: Rgb::new(0.2, 0.2, 0.2),
            to_uv: Affine2::IDENTITY,
        };
        assert_eq!(checker.eval(Vec2::new(0.25, 0.25)).r, 0.4);
        assert_eq!(checker.eval(Vec2::new(0.75, 0.75)).r, 0.4);
        assert_eq!(checker.eval(Vec2::new(0.75, 0.25)).r, 0.2);
        assert_eq!(checker.eval(Vec2::new(0.25, 0.75)).r, 0.2);
        // Exactly ½ belongs to the lower half, and the pattern repeats with period 1.
        assert_eq!(checker.eval(Vec2::new(0.5, 0.25)).r, 0.4);
        assert_eq!(checker.eval(Vec2::new(-0.25, 1.25)).r, 0.2);
        assert!((checker.mean() - 0.3).abs() < 1e-6);
        let scaled = Texture2d::Checkerboard {
            color0: Rgb::WHITE,
            color1: Rgb::BLACK,
            to_uv: Affine2::from_scale(Vec2::splat(4.0)),
        };
        assert_eq!(scaled.eval(Vec2::new(0.2, 0.05)), Rgb::BLACK);
        assert_eq!(scaled.eval(Vec2::new(0.05, 0.05)), Rgb::WHITE);
    }

    #[test]
    fn bitmap_lookup_is_top_down_without_flip() {
        let image = ramp(4, 2);
        let nearest = Texture2d::Bitmap {
            image: image.clone(),
            filter: FilterType::Nearest,
            wrap: WrapMode::Repeat,
            to_uv: Affine2::IDENTITY,
        };
        // v = 0.1 is in the first (top) row; u = 0.6 in column 2.
        assert_eq!(nearest.eval(Vec2::new(0.6, 0.1)), Rgb::new(2.0, 0.0, 1.0));
        assert_eq!(nearest.eval(Vec2::new(0.6, 0.9)), Rgb::new(2.0, 1.0, 1.0));
        assert_eq!(nearest.eval(Vec2::new(1.6, -0.1)), Rgb::new(2.0, 1.0, 1.0));
        // Bilinear: at a texel centre the texel itself; between centres the average.
        let bilinear = Texture2d::bitmap(image.clone());
        let centre = bilinear.eval(Vec2::new(2.5 / 4.0, 0.25));
        assert!((centre.r - 2.0).abs() < 1e-6 && centre.g.abs() < 1e-6);
        let between = bilinear.eval(Vec2::new(0.5, 0.5));
        assert!((between.r - 1.5).abs() < 1e-6 && (between.g - 0.5).abs() < 1e-6);
        // Repeat wraps the left neighbour of column 0 to column 3.
        let edge = bilinear.eval(Vec2::new(0.0, 0.25));
        assert!((edge.r - 1.5).abs() < 1e-6, "{edge:?}");
        let clamp = Texture2d::Bitmap {
            image: image.clone(),
            filter: FilterType::Bilinear,
            wrap: WrapMode::Clamp,
            to_uv: Affine2::IDENTITY,
        };
        assert!(clamp.eval(Vec2::new(0.0, 0.25)).r.abs() < 1e-6);
        let mirror = Texture2d::Bitmap {
            image,
            filter: FilterType::Nearest,
            wrap: WrapMode::Mirror,
            to_uv: Affine2::IDENTITY,
        };
        assert_eq!(mirror.eval(Vec2::new(-0.1, 0.1)).r, 0.0);
        assert_eq!(mirror.eval(Vec2::new(1.1, 0.1)).r, 3.0);
        assert_eq!(mirror.eval(Vec2::new(-1.1, 0.1)).r, 3.0);
    }

    #[test]
    fn a_measured_reflectance_is_its_table_per_wavelength_and_its_stand_in_in_rgb() {
        use crate::radiance::SampledSpectrum;
        use crate::radiance::spectral::TabulatedSpectrum;
        use crate::radiance::spectral::reflectance_spectrum::measured_reflectance;
        let nodes = [(400.0f32, 0.1f32), (500.0, 0.5), (600.0, 0.9), (700.0, 0.3)];
        let (wavelengths, values): (Vec<f32>, Vec<f32>) = nodes.iter().copied().unzip();
        let table = TabulatedSpectrum::new(&wavelengths, &values).expect("valid");
        let measured = Arc::new(measured_reflectance(table));
        let texture = Texture2d::Measured(Arc::clone(&measured));
        let uv = Vec2::new(0.3, 0.7);
        // The table's linear interpolation, written out independently: zero outside it.
        let interpolated = |nm: f32| {
            nodes
                .windows(2)
                .find(|pair| nm >= pair[0].0 && nm <= pair[1].0)
                .map_or(0.0, |pair| {
                    let t = (nm - pair[0].0) / (pair[1].0 - pair[0].0);
                    pair[0].1 * (1.0 - t) + pair[1].1 * t
                })
        };
        let mut inside = 0;
        for i in 0..256 {
            let wavelengths = SampledSpectrum::sample_wavelengths((i as f32 + 0.5) / 256.0);
            let spectral: SampledSpectrum = texture.eval_radiance(uv, &wavelengths);
            let scaled: SampledSpectrum = texture.eval_scaled(uv, 0.25, &wavelengths);
            for ((v, s), nm) in spectral
                .values
                .iter()
                .zip(scaled.values)
                .zip(wavelengths.wavelength_nm())
            {
                let expected = interpolated(nm);
                assert!((v - expected).abs() < 1e-6, "{nm} nm: {v} vs {expected}");
                assert!((s - 0.25 * expected).abs() < 1e-6, "{nm} nm: {s}");
                inside += usize::from((400.0..=700.0).contains(&nm));
            }
        }
        assert!(
            inside > 500,
            "the samples cover the table ({inside} inside)"
        );
        // RGB mode (and the albedo, means and weights) use the stand-in colour, exactly.
        let rgb: Rgb = texture.eval_radiance(uv, &());
        assert_eq!(rgb, measured.rgb);
        assert_eq!(texture.eval(uv), measured.rgb);
        let scaled: Rgb = texture.eval_scaled(uv, 0.25, &());
        assert_eq!(scaled, measured.rgb * 0.25);
        assert!(measured.rgb.r > measured.rgb.b, "{:?}", measured.rgb);
        // Through the diffuse BSDF: f·cos = ρ(λ)·cos/π per wavelength.
        let diffuse = crate::bsdf::Bsdf::Diffuse(crate::bsdf::Diffuse::new(texture));
        let ctx = crate::bsdf::BsdfContext::new(crate::bsdf::TransportMode::Radiance);
        let (wo, wi) = (glam::Vec3::Z, glam::Vec3::new(0.6, 0.0, 0.8));
        let wavelengths = SampledSpectrum::sample_wavelengths(0.37);
        let f: SampledSpectrum = diffuse.eval(&ctx, wo, wi, uv, &wavelengths);
        for (v, nm) in f.values.iter().zip(wavelengths.wavelength_nm()) {
            let expected = interpolated(nm) * 0.8 * std::f32::consts::FRAC_1_PI;
            assert!((v - expected).abs() < 1e-6, "{nm} nm: {v} vs {expected}");
        }
        let f: Rgb = diffuse.eval(&ctx, wo, wi, uv, &());
        assert_eq!(f, measured.rgb * (std::f32::consts::FRAC_1_PI * 0.8));
    }

    #[test]
    fn wrap_index_matches_dr_jit() {
        let repeat: Vec<i32> = (-6..6)
            .map(|p| wrap_index(p, 4, WrapMode::Repeat))
            .collect();
        assert_eq!(repeat, [2, 3, 0, 1, 2, 3, 0, 1, 2, 3, 0, 1]);
        let mirror: Vec<i32> = (-6..10)
            .map(|p| wrap_index(p, 4, WrapMode::Mirror))
            .collect();
        assert_eq!(mirror, [2, 3, 3, 2, 1, 0, 0, 1, 2, 3, 3, 2, 1, 0, 0, 1]);
        let clamp: Vec<i32> = (-2..6).map(|p| wrap_index(p, 4, WrapMode::Clamp)).collect();
        assert_eq!(clamp, [0, 0, 0, 1, 2, 3, 3, 3]);
    }

    #[test]
    fn png_and_exr_round_trip_through_the_loader() {
        let temporary = tempfile::Builder::new()
            .prefix("prism-bsdf-texture-")
            .tempdir()
            .expect("temporary directory");
        let dir = temporary.path();
        let png_path = dir.join("t.png");
        let buffer = image::RgbImage::from_fn(2, 1, |x, _| {
            if x == 0 {
                image::Rgb([255, 128, 0])
            } else {
                image::Rgb([0, 0, 255])
            }
        });
        buffer.save(&png_path).expect("write PNG");
        let decoded = RgbImage::load(&png_path, false).expect("read PNG");
        assert_eq!((decoded.width(), decoded.height()), (2, 1));
        let half = decoded.texel(0, 0).g;
        assert!((half - 0.215_861).abs() < 1e-4, "sRGB 128 → {half}");
        let raw = RgbImage::load(&png_path, true).expect("read PNG");
        assert!((raw.texel(0, 0).g - 128.0 / 255.0).abs() < 1e-6);

        let exr_path = dir.join("t.exr");
        exr::prelude::write_rgb_file(&exr_path, 3, 2, |x, y| (x as f32, y as f32, 2.5))
            .expect("write EXR");
        let exr = RgbImage::load(&exr_path, false).expect("read EXR");
        assert_eq!(exr.texel(2, 1), Rgb::new(2.0, 1.0, 2.5));

        assert!(matches!(
            RgbImage::load(&dir.join("t.jpg"), false),
            Err(TextureError::UnsupportedFormat { .. })
        ));
        assert!(matches!(
            RgbImage::load(&dir.join("missing.png"), false),
            Err(TextureError::Image { .. })
        ));
    }

    #[test]
    fn image_size_is_checked_and_mean_is_luminance() {
        assert!(RgbImage::new(2, 2, vec![Rgb::WHITE; 3]).is_err());
        assert!(RgbImage::new(0, 0, Vec::new()).is_err());
        let image = RgbImage::new(1, 2, vec![Rgb::new(1.0, 0.0, 0.0), Rgb::new(0.0, 0.0, 1.0)])
            .expect("valid size");
        assert!((image.mean_luminance() - 0.5 * (0.212_671 + 0.072_169)).abs() < 1e-6);
    }
}
