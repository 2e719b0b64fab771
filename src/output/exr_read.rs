//! Reading linear RGB(A) images from OpenEXR files.
//!
//! This is the input side of the separate tonemapping stage: it reads
//! prism's own EXR output as well as files written by other renderers
//! (POV-Ray, Mitsuba, Blender, …) so that they can be tonemapped and compared
//! with the same operators.
//!
//! Accepted files: any single- or multi-part, scan-line or tiled, non-deep
//! OpenEXR file with `f16`, `f32` or `u32` channels and any compression that
//! the `exr` crate supports. Channels are chosen in this order of preference:
//!
//! 1. the first layer (part) with unprefixed `R`, `G`, `B` channels (and `A`
//!    if present);
//! 2. otherwise the first layer with a channel group `PREFIX.R`, `PREFIX.G`,
//!    `PREFIX.B` (such as Blender's `Combined.R`), with `PREFIX.A` if present;
//! 3. otherwise the first layer with a single luminance channel `Y` (and `A`
//!    if present), which becomes a grey image.
//!
//! The image size is the size of the chosen layer's data window; the display
//! window and the data window's position are ignored. Colours are returned in
//! linear Rec.709: a file whose `chromaticities` attribute names other
//! primaries or another white (Rec.2020, ACEScg, …) is converted, adapting
//! the white with Bradford.

use std::path::{Path, PathBuf};

use exr::prelude::{AnyChannel, FlatSamples, Layer};

use crate::radiance::color_space::{Chromaticities, ColorSpace, conversion};

/// A linear (scene-referred) RGBA image as read from an OpenEXR file.
#[derive(Debug, Clone, PartialEq)]
pub struct LinearImage {
    /// Width in pixels (the width of the file's data window).
    pub width: usize,
    /// Height in pixels (the height of the file's data window).
    pub height: usize,
    /// Pixels as linear `[R, G, B, A]`, row-major with the top row first;
    /// `width * height` entries. `A` is 1 when the file has no alpha channel.
    /// Colour is stored as in the file, which by the OpenEXR convention is
    /// premultiplied by alpha.
    pub pixels: Vec<[f32; 4]>,
}

/// An error while reading an OpenEXR file with [`read_rgba`].
#[derive(Debug, thiserror::Error)]
pub enum ExrReadError {
    /// The file could not be opened, is not an OpenEXR file, is corrupt, or
    /// uses features the `exr` crate does not support (for example deep
    /// data).
    #[error("could not read OpenEXR file {}: {source}", .path.display())]
    Exr {
        /// The file that was being read.
        path: PathBuf,
        /// The underlying decoder or I/O error.
        #[source]
        source: exr::error::Error,
    },

    /// The OpenEXR decoder panicked; this only happens on corrupt files.
    #[error(
        "the OpenEXR decoder failed on {} (the file is probably corrupt): {message}",
        .path.display()
    )]
    DecoderPanicked {
        /// The file that was being read.
        path: PathBuf,
        /// The panic message, if it was a string.
        message: String,
    },

    /// No layer of the file has usable colour channels.
    #[error(
        "no R, G, B channels found in {} (channels present: {channels}); expected \
         R, G, B (and optionally A), a layer whose channels end in .R, .G, .B such as \
         Combined.R, or a single Y channel",
        .path.display()
    )]
    NoRgbChannels {
        /// The file that was read.
        path: PathBuf,
        /// The names of all channels in the file, layers separated by `;`.
        channels: String,
    },

    /// The file stores luminance/chroma (`Y`, `RY`, `BY`) channels, which
    /// are not supported.
    #[error(
        "{} stores luminance/chroma channels (Y, RY, BY), which are not supported; \
         expected R, G, B channels",
        .path.display()
    )]
    LuminanceChroma {
        /// The file that was read.
        path: PathBuf,
    },

    /// A chosen channel does not have one sample per pixel, for example a
    /// subsampled chroma channel.
    #[error(
        "channel {channel} in {} has {actual} samples but {expected} were expected \
         ({width} x {height} pixels, one sample per pixel); subsampled channels are \
         not supported",
        .path.display()
    )]
    SampleCountMismatch {
        /// The file that was read.
        path: PathBuf,
        /// The channel's full name.
        channel: String,
        /// The number of samples the channel holds.
        actual: usize,
        /// The number of samples expected (`width * height`).
        expected: usize,
        /// The data window's width.
        width: usize,
        /// The data window's height.
        height: usize,
    },

    /// The data window is too large to hold in memory.
    #[error("the image in {} is too large: {width} x {height} pixels", .path.display())]
    TooLarge {
        /// The file that was read.
        path: PathBuf,
        /// The data window's width.
        width: usize,
        /// The data window's height.
        height: usize,
    },
}

/// The layer and channel indices chosen for reading.
struct ChannelSelection {
    /// Index of the layer in the image.
    layer: usize,
    /// Indices of the red, green and blue channels; all equal for grey.
    colour: [usize; 3],
    /// Index of the alpha channel, if any.
    alpha: Option<usize>,
}

type FlatLayer = Layer<exr::prelude::AnyChannels<FlatSamples>>;

/// Reads the RGB(A) pixels of an OpenEXR file.
///
/// See the [module documentation](self) for which channels are chosen. The
/// result has the size of the chosen layer's data window; alpha is 1 when the
/// file has no alpha channel. Never panics on bad input: unreadable,
/// corrupt or unsuitable files give an [`ExrReadError`] naming `path`.
pub fn read_rgba(path: &Path) -> Result<LinearImage, ExrReadError> {
    // The decoder is not expected to panic, but a corrupt file must never
    // bring the program down, so any panic is turned into an error.
    let decoded = std::panic::catch_unwind(|| exr::prelude::read_all_flat_layers_from_file(path))
        .map_err(|payload| ExrReadError::DecoderPanicked {
            path: path.to_path_buf(),
            message: panic_message(payload.as_ref()),
        })?
        .map_err(|source| ExrReadError::Exr {
            path: path.to_path_buf(),
            source,
        })?;

    let layers: &[FlatLayer] = &decoded.layer_data;
    let selection = select_channels(layers).ok_or_else(|| {
        if layers.iter().any(is_luminance_chroma) {
            ExrReadError::LuminanceChroma {
                path: path.to_path_buf(),
            }
        } else {
            ExrReadError::NoRgbChannels {
                path: path.to_path_buf(),
                channels: describe_channels(layers),
            }
        }
    })?;
    let Some(layer) = layers.get(selection.layer) else {
        // Unreachable: the selection indexes the layers it was made from.
        return Err(ExrReadError::NoRgbChannels {
            path: path.to_path_buf(),
            channels: describe_channels(layers),
        });
    };

    let width = layer.size.width();
    let height = layer.size.height();
    let too_large = || ExrReadError::TooLarge {
        path: path.to_path_buf(),
        width,
        height,
    };
    let pixel_count = width.checked_mul(height).ok_or_else(too_large)?;

    let channel = |index: usize| -> Result<&AnyChannel<FlatSamples>, ExrReadError> {
        let channel =
            layer
                .channel_data
                .list
                .get(index)
                .ok_or_else(|| ExrReadError::NoRgbChannels {
                    path: path.to_path_buf(),
                    channels: describe_channels(layers),
                })?;
        let actual = channel.sample_data.len();
        if actual != pixel_count || channel.sampling.x() != 1 || channel.sampling.y() != 1 {
            return Err(ExrReadError::SampleCountMismatch {
                path: path.to_path_buf(),
                channel: channel.name.to_string(),
                actual,
                expected: pixel_count,
                width,
                height,
            });
        }
        Ok(channel)
    };
    let red = &channel(selection.colour[0])?.sample_data;
    let green = &channel(selection.colour[1])?.sample_data;
    let blue = &channel(selection.colour[2])?.sample_data;
    let alpha = match selection.alpha {
        Some(index) => Some(&channel(index)?.sample_data),
        None => None,
    };

    let mut pixels = Vec::new();
    pixels
        .try_reserve_exact(pixel_count)
        .map_err(|_| too_large())?;
    pixels.extend((0..pixel_count).map(|index| {
        [
            sample(red, index),
            sample(green, index),
            sample(blue, index),
            alpha.map_or(1.0, |alpha| sample(alpha, index)),
        ]
    }));
    // Colours in other primaries (the file's `chromaticities`: Rec.2020, ACEScg, …) become Rec.709.
    if let Some(c) = &decoded.attributes.chromaticities {
        let xy = |v: exr::math::Vec2<f32>| [f64::from(v.0), f64::from(v.1)];
        let file = Chromaticities {
            red: xy(c.red),
            green: xy(c.green),
            blue: xy(c.blue),
            white: xy(c.white),
        };
        let rec709 = ColorSpace::Rec709.chromaticities();
        let differs = [
            (file.red, rec709.red),
            (file.green, rec709.green),
            (file.blue, rec709.blue),
            (file.white, rec709.white),
        ]
        .iter()
        .any(|(a, b)| (a[0] - b[0]).abs() > 1e-4 || (a[1] - b[1]).abs() > 1e-4);
        let valid = [file.red, file.green, file.blue, file.white]
            .iter()
            .all(|p| p[0].is_finite() && p[1].is_finite() && p[1] > 0.0);
        if differs && valid {
            let m = conversion(&file, &rec709);
            if m.is_finite() {
                for p in &mut pixels {
                    let v = m * glam::Vec3::new(p[0], p[1], p[2]);
                    [p[0], p[1], p[2]] = v.to_array();
                }
            }
        }
    }

    Ok(LinearImage {
        width,
        height,
        pixels,
    })
}

/// Chooses the layer and channels to read, in the order of preference given
/// in the module documentation.
fn select_channels(layers: &[FlatLayer]) -> Option<ChannelSelection> {
    // 1. Unprefixed R, G, B.
    for (layer_index, layer) in layers.iter().enumerate() {
        let list = &layer.channel_data.list;
        if let (Some(red), Some(green), Some(blue)) = (
            find_channel(list, "R"),
            find_channel(list, "G"),
            find_channel(list, "B"),
        ) {
            return Some(ChannelSelection {
                layer: layer_index,
                colour: [red, green, blue],
                alpha: find_channel(list, "A"),
            });
        }
    }

    // 2. The first PREFIX.R / PREFIX.G / PREFIX.B group.
    for (layer_index, layer) in layers.iter().enumerate() {
        let list = &layer.channel_data.list;
        for (red, channel) in list.iter().enumerate() {
            let name = channel.name.to_string();
            let Some(prefix) = name.strip_suffix(".R") else {
                continue;
            };
            if prefix.is_empty() {
                continue;
            }
            if let (Some(green), Some(blue)) = (
                find_channel(list, &format!("{prefix}.G")),
                find_channel(list, &format!("{prefix}.B")),
            ) {
                return Some(ChannelSelection {
                    layer: layer_index,
                    colour: [red, green, blue],
                    alpha: find_channel(list, &format!("{prefix}.A")),
                });
            }
        }
    }

    // 3. A single luminance channel Y (but not luminance/chroma files).
    for (layer_index, layer) in layers.iter().enumerate() {
        if is_luminance_chroma(layer) {
            continue;
        }
        let list = &layer.channel_data.list;
        if let Some(grey) = find_channel(list, "Y") {
            return Some(ChannelSelection {
                layer: layer_index,
                colour: [grey; 3],
                alpha: find_channel(list, "A"),
            });
        }
    }

    None
}

/// The index of the channel called exactly `name`.
fn find_channel(list: &[AnyChannel<FlatSamples>], name: &str) -> Option<usize> {
    list.iter().position(|channel| channel.name.eq(name))
}

/// Whether the layer holds luminance/chroma (`Y`, `RY`, `BY`) channels.
fn is_luminance_chroma(layer: &FlatLayer) -> bool {
    let list = &layer.channel_data.list;
    find_channel(list, "Y").is_some()
        && (find_channel(list, "RY").is_some() || find_channel(list, "BY").is_some())
}

/// One sample as `f32`; 0 for an index out of range (never happens after the
/// sample counts have been checked).
fn sample(samples: &FlatSamples, index: usize) -> f32 {
    match samples {
        FlatSamples::F16(values) => values.get(index).map_or(0.0, |value| value.to_f32()),
        FlatSamples::F32(values) => values.get(index).copied().unwrap_or(0.0),
        FlatSamples::U32(values) => values.get(index).map_or(0.0, |&value| value as f32),
    }
}

/// All channel names, comma-separated within a layer and `;`-separated
/// between layers (prefixed by the layer name where there is one).
fn describe_channels(layers: &[FlatLayer]) -> String {
    let described: Vec<String> = layers
        .iter()
        .map(|layer| {
            let names: Vec<String> = layer
                .channel_data
                .list
                .iter()
                .map(|channel| channel.name.to_string())
                .collect();
            let names = if names.is_empty() {
                "none".to_string()
            } else {
                names.join(", ")
            };
            match &layer.attributes.layer_name {
                Some(layer_name) => format!("layer {layer_name}: {names}"),
                None => names,
            }
        })
        .collect();
    if described.is_empty() {
        "none".to_string()
    } else {
        described.join("; ")
    }
}

/// The text of a panic payload, if it is a string.
fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(message) = payload.downcast_ref::<&str>() {
        (*message).to_string()
    } else if let Some(message) = payload.downcast_ref::<String>() {
        message.clone()
    } else {
        "unknown panic".to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use exr::prelude::{
        AnyChannels, Blocks, Compression, Encoding, Image, ImageAttributes, IntegerBounds,
        LayerAttributes, LineOrder, SmallVec, Vec2, WritableImage, f16,
    };

    /// A fresh path in its own directory in the system temporary directory, for one test; the directory
    /// is removed when the returned guard is dropped.
    fn temporary_path(name: &str) -> (tempfile::TempDir, PathBuf) {
        let directory = tempfile::Builder::new()
            .prefix("prism-exr-read-test-")
            .tempdir()
            .expect("create test directory");
        let path = directory.path().join(name);
        (directory, path)
    }

    /// Test pattern value of channel `channel` at pixel `index`.
    fn pattern(index: usize, channel: usize) -> f32 {
        (index as f32) * 0.25 + (channel as f32) * 0.125 + 0.5
    }

    fn half_channel(name: &str, count: usize, channel: usize) -> AnyChannel<FlatSamples> {
        AnyChannel::new(
            name,
            FlatSamples::F16(
                (0..count)
                    .map(|i| f16::from_f32(pattern(i, channel)))
                    .collect(),
            ),
        )
    }

    fn float_channel(name: &str, count: usize, channel: usize) -> AnyChannel<FlatSamples> {
        AnyChannel::new(
            name,
            FlatSamples::F32((0..count).map(|i| pattern(i, channel)).collect()),
        )
    }

    fn write_channels(path: &Path, size: (usize, usize), channels: Vec<AnyChannel<FlatSamples>>) {
        let channels = AnyChannels::sort(SmallVec::from_vec(channels));
        Image::from_channels(size, channels)
            .write()
            .to_file(path)
            .expect("write test EXR");
    }

    fn assert_pattern(image: &LinearImage, size: (usize, usize), has_alpha: bool) {
        assert_eq!((image.width, image.height), size);
        assert_eq!(image.pixels.len(), size.0 * size.1);
        for (index, pixel) in image.pixels.iter().enumerate() {
            for (channel, &value) in pixel.iter().take(3).enumerate() {
                assert_eq!(value, pattern(index, channel), "pixel {index}");
            }
            let alpha = if has_alpha { pattern(index, 3) } else { 1.0 };
            assert_eq!(pixel[3], alpha, "pixel {index} alpha");
        }
    }

    #[test]
    fn reads_half_rgb() {
        let (_directory, path) = temporary_path("half-rgb.exr");
        let size = (3, 2);
        let count = size.0 * size.1;
        write_channels(
            &path,
            size,
            vec![
                half_channel("R", count, 0),
                half_channel("G", count, 1),
                half_channel("B", count, 2),
            ],
        );
        let image = read_rgba(&path).expect("read half RGB");
        assert_pattern(&image, size, false);
    }

    #[test]
    fn reads_half_rgba() {
        let (_directory, path) = temporary_path("half-rgba.exr");
        let size = (4, 3);
        let count = size.0 * size.1;
        write_channels(
            &path,
            size,
            vec![
                half_channel("R", count, 0),
                half_channel("G", count, 1),
                half_channel("B", count, 2),
                half_channel("A", count, 3),
            ],
        );
        let image = read_rgba(&path).expect("read half RGBA");
        assert_pattern(&image, size, true);
    }

    #[test]
    fn reads_float_rgb_and_rgba() {
        let size = (5, 2);
        let count = size.0 * size.1;
        let (_directory, path) = temporary_path("float-rgb.exr");
        write_channels(
            &path,
            size,
            vec![
                float_channel("R", count, 0),
                float_channel("G", count, 1),
                float_channel("B", count, 2),
            ],
        );
        assert_pattern(&read_rgba(&path).expect("read float RGB"), size, false);

        let (_directory, path) = temporary_path("float-rgba.exr");
        write_channels(
            &path,
            size,
            vec![
                float_channel("R", count, 0),
                float_channel("G", count, 1),
                float_channel("B", count, 2),
                float_channel("A", count, 3),
            ],
        );
        assert_pattern(&read_rgba(&path).expect("read float RGBA"), size, true);
    }

    #[test]
    fn reads_tiled_compressed_file() {
        let (_directory, path) = temporary_path("tiled-piz.exr");
        let size = (37, 21);
        let count = size.0 * size.1;
        let channels = AnyChannels::sort(SmallVec::from_vec(vec![
            float_channel("R", count, 0),
            float_channel("G", count, 1),
            float_channel("B", count, 2),
            half_channel("A", count, 3),
        ]));
        let encoding = Encoding {
            compression: Compression::PIZ,
            blocks: Blocks::Tiles(Vec2(16, 16)),
            line_order: LineOrder::Increasing,
        };
        let layer = Layer::new(size, LayerAttributes::default(), encoding, channels);
        Image::from_layer(layer)
            .write()
            .to_file(&path)
            .expect("write tiled EXR");
        let image = read_rgba(&path).expect("read tiled EXR");
        assert_pattern(&image, size, true);
    }

    #[test]
    fn uses_data_window_size() {
        let (_directory, path) = temporary_path("data-window.exr");
        let size = (3, 2);
        let count = size.0 * size.1;
        let channels = AnyChannels::sort(SmallVec::from_vec(vec![
            half_channel("R", count, 0),
            half_channel("G", count, 1),
            half_channel("B", count, 2),
        ]));
        let attributes = LayerAttributes {
            layer_position: Vec2(4, 5),
            ..LayerAttributes::default()
        };
        let layer = Layer::new(size, attributes, Encoding::SMALL_LOSSLESS, channels);
        let image = Image::new(
            ImageAttributes::new(IntegerBounds::new((0, 0), (16, 16))),
            layer,
        );
        image.write().to_file(&path).expect("write EXR with offset");
        let image = read_rgba(&path).expect("read EXR with offset");
        assert_pattern(&image, size, false);
    }

    #[test]
    fn reads_prefixed_layer() {
        let (_directory, path) = temporary_path("combined.exr");
        let size = (2, 2);
        let count = size.0 * size.1;
        write_channels(
            &path,
            size,
            vec![
                half_channel("Combined.R", count, 0),
                half_channel("Combined.G", count, 1),
                half_channel("Combined.B", count, 2),
                half_channel("Combined.A", count, 3),
                half_channel("Depth.V", count, 7),
            ],
        );
        let image = read_rgba(&path).expect("read Combined layer");
        assert_pattern(&image, size, true);
    }

    #[test]
    fn prefers_unprefixed_channels() {
        let (_directory, path) = temporary_path("unprefixed-and-prefixed.exr");
        let size = (2, 1);
        let count = size.0 * size.1;
        write_channels(
            &path,
            size,
            vec![
                half_channel("R", count, 0),
                half_channel("G", count, 1),
                half_channel("B", count, 2),
                half_channel("albedo.R", count, 5),
                half_channel("albedo.G", count, 5),
                half_channel("albedo.B", count, 5),
            ],
        );
        let image = read_rgba(&path).expect("read file with AOVs");
        assert_pattern(&image, size, false);
    }

    #[test]
    fn reads_grey_and_uint_channels() {
        let (_directory, path) = temporary_path("grey.exr");
        let size = (3, 1);
        let count = size.0 * size.1;
        write_channels(&path, size, vec![float_channel("Y", count, 0)]);
        let image = read_rgba(&path).expect("read grey EXR");
        for (index, pixel) in image.pixels.iter().enumerate() {
            let value = pattern(index, 0);
            assert_eq!(*pixel, [value, value, value, 1.0]);
        }

        let (_directory, path) = temporary_path("uint.exr");
        let channel = |name: &str, offset: u32| {
            AnyChannel::new(name, FlatSamples::U32((0..3).map(|i| i + offset).collect()))
        };
        write_channels(
            &path,
            size,
            vec![channel("R", 0), channel("G", 10), channel("B", 20)],
        );
        let image = read_rgba(&path).expect("read uint EXR");
        assert_eq!(image.pixels[2], [2.0, 12.0, 22.0, 1.0]);
    }

    #[test]
    fn file_without_rgb_is_an_error() {
        let (_directory, path) = temporary_path("no-rgb.exr");
        write_channels(
            &path,
            (2, 2),
            vec![half_channel("Z", 4, 0), half_channel("normal.X", 4, 1)],
        );
        let error = read_rgba(&path).expect_err("no RGB channels");
        let message = error.to_string();
        assert!(
            matches!(error, ExrReadError::NoRgbChannels { .. }),
            "{message}"
        );
        assert!(message.contains("no-rgb.exr"), "{message}");
        assert!(
            message.contains("Z") && message.contains("normal.X"),
            "{message}"
        );
    }

    #[test]
    fn garbage_file_is_an_error() {
        let (_directory, path) = temporary_path("garbage.exr");
        std::fs::write(&path, b"this is not an OpenEXR file at all").expect("write garbage");
        let error = read_rgba(&path).expect_err("garbage");
        assert!(matches!(error, ExrReadError::Exr { .. }), "{error}");
        assert!(error.to_string().contains("garbage.exr"));

        // A valid header followed by truncated pixel data.
        let (_valid_directory, valid) = temporary_path("to-truncate.exr");
        write_channels(
            &valid,
            (64, 64),
            vec![
                float_channel("R", 4096, 0),
                float_channel("G", 4096, 1),
                float_channel("B", 4096, 2),
            ],
        );
        let bytes = std::fs::read(&valid).expect("read valid EXR");
        let (_truncated_directory, truncated) = temporary_path("truncated.exr");
        for length in [4, 40, bytes.len() / 3, bytes.len() - 10] {
            std::fs::write(&truncated, &bytes[..length]).expect("write truncated EXR");
            assert!(read_rgba(&truncated).is_err(), "truncated to {length}");
        }
        // Corrupted bytes in the middle must not panic either.
        let mut corrupted = bytes.clone();
        for index in (bytes.len() / 2..bytes.len()).step_by(97) {
            corrupted[index] ^= 0x5a;
        }
        std::fs::write(&truncated, &corrupted).expect("write corrupted EXR");
        let _ = read_rgba(&truncated);
    }

    #[test]
    fn missing_file_is_an_error() {
        let (_directory, path) = temporary_path("does-not-exist.exr");
        let error = read_rgba(&path).expect_err("missing file");
        assert!(error.to_string().contains("does-not-exist.exr"), "{error}");
    }
}
