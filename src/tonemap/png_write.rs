//! Writing tonemapped images as sRGB-tagged PNG files, atomically.

use std::io::Write;
use std::path::{Path, PathBuf};

use super::LdrImage;
use crate::output::atomic_file::write_atomically;

/// An error while writing a PNG file with [`write_png`].
#[derive(Debug, thiserror::Error)]
pub enum PngWriteError {
    /// The image could not be encoded (for example it has zero width or
    /// height).
    #[error("could not encode PNG image for {}: {source}", .path.display())]
    Encode {
        /// The file that was to be written.
        path: PathBuf,
        /// The encoder's error.
        #[source]
        source: png::EncodingError,
    },

    /// A file-system operation failed; nothing was left at `path`'s temporary sibling, and a previous
    /// file at `path` is untouched.
    #[error("could not write PNG file {}: {source}", .path.display())]
    Io {
        /// The file that was to be written.
        path: PathBuf,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },

    /// The path does not name a file.
    #[error("cannot write PNG to {}: the path has no file name", .path.display())]
    NoFileName {
        /// The path that was given.
        path: PathBuf,
    },
}

/// Writes `image` as a PNG file at `path` (8 or 16 bits, RGB or RGBA) with
/// an `sRGB` chunk (perceptual intent) plus the matching fallback `gAMA` and
/// `cHRM` chunks.
///
/// The file is written atomically (see [`crate::output::atomic_file`]): the
/// PNG is encoded in memory, written to a temporary sibling, synced and
/// renamed to `path`, so `path` is either left untouched or replaced by the
/// complete file.
pub fn write_png(path: &Path, image: &LdrImage) -> Result<(), PngWriteError> {
    if path.file_name().is_none() {
        return Err(PngWriteError::NoFileName {
            path: path.to_path_buf(),
        });
    }
    let bytes = encode(image).map_err(|source| PngWriteError::Encode {
        path: path.to_path_buf(),
        source,
    })?;

    write_atomically(path, |writer| writer.write_all(&bytes)).map_err(|source| PngWriteError::Io {
        path: path.to_path_buf(),
        source,
    })
}

/// Encodes the image as a complete PNG file in memory.
fn encode(image: &LdrImage) -> Result<Vec<u8>, png::EncodingError> {
    let (width, height) = image.dimensions();
    let (color, depth, data): (png::ColorType, png::BitDepth, std::borrow::Cow<'_, [u8]>) =
        match image {
            LdrImage::Rgb8(buffer) => (
                png::ColorType::Rgb,
                png::BitDepth::Eight,
                buffer.as_raw().as_slice().into(),
            ),
            LdrImage::Rgba8(buffer) => (
                png::ColorType::Rgba,
                png::BitDepth::Eight,
                buffer.as_raw().as_slice().into(),
            ),
            LdrImage::Rgb16(buffer) => (
                png::ColorType::Rgb,
                png::BitDepth::Sixteen,
                big_endian(buffer.as_raw()).into(),
            ),
            LdrImage::Rgba16(buffer) => (
                png::ColorType::Rgba,
                png::BitDepth::Sixteen,
                big_endian(buffer.as_raw()).into(),
            ),
        };

    let mut bytes = Vec::new();
    let mut encoder = png::Encoder::new(&mut bytes, width, height);
    encoder.set_color(color);
    encoder.set_depth(depth);
    encoder.set_source_srgb(png::SrgbRenderingIntent::Perceptual);
    // The fallback values of PNG 3 §11.3.2.5, written only with these exact
    // values, for decoders that ignore the sRGB chunk.
    encoder.set_source_gamma(png::ScaledFloat::from_scaled(45455));
    encoder.set_source_chromaticities(png::SourceChromaticities {
        white: (
            png::ScaledFloat::from_scaled(31270),
            png::ScaledFloat::from_scaled(32900),
        ),
        red: (
            png::ScaledFloat::from_scaled(64000),
            png::ScaledFloat::from_scaled(33000),
        ),
        green: (
            png::ScaledFloat::from_scaled(30000),
            png::ScaledFloat::from_scaled(60000),
        ),
        blue: (
            png::ScaledFloat::from_scaled(15000),
            png::ScaledFloat::from_scaled(6000),
        ),
    });
    let mut writer = encoder.write_header()?;
    writer.write_image_data(&data)?;
    writer.finish()?;
    Ok(bytes)
}

/// 16-bit samples as PNG's big-endian bytes.
fn big_endian(samples: &[u16]) -> Vec<u8> {
    samples
        .iter()
        .flat_map(|sample| sample.to_be_bytes())
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A fresh, empty directory in the system temporary directory, removed when dropped.
    fn temporary_directory(name: &str) -> tempfile::TempDir {
        tempfile::Builder::new()
            .prefix(&format!("prism-png-write-test-{name}-"))
            .tempdir()
            .expect("create test directory")
    }

    fn directory_entries(directory: &Path) -> Vec<String> {
        let mut names: Vec<String> = std::fs::read_dir(directory)
            .expect("list directory")
            .map(|entry| {
                entry
                    .expect("directory entry")
                    .file_name()
                    .to_string_lossy()
                    .into_owned()
            })
            .collect();
        names.sort();
        names
    }

    fn srgb_chunk(path: &Path) -> Option<png::SrgbRenderingIntent> {
        let file = std::fs::File::open(path).expect("open PNG");
        let decoder = png::Decoder::new(std::io::BufReader::new(file));
        let reader = decoder.read_info().expect("read PNG header");
        reader.info().srgb
    }

    fn test_pattern_8(width: u32, height: u32, channels: usize) -> Vec<u8> {
        (0..width as usize * height as usize * channels)
            .map(|index| (index * 37 % 256) as u8)
            .collect()
    }

    fn test_pattern_16(width: u32, height: u32, channels: usize) -> Vec<u16> {
        (0..width as usize * height as usize * channels)
            .map(|index| (index * 7919 % 65536) as u16)
            .collect()
    }

    #[test]
    fn round_trips_8_bit_rgb_and_rgba() {
        let temporary = temporary_directory("eight");
        let directory = temporary.path();
        let (width, height) = (7, 5);

        let rgb = image::RgbImage::from_raw(width, height, test_pattern_8(width, height, 3))
            .expect("RGB buffer");
        let path = directory.join("rgb.png");
        write_png(&path, &LdrImage::Rgb8(rgb.clone())).expect("write RGB PNG");
        let read = image::open(&path).expect("read RGB PNG");
        assert_eq!(read.color(), image::ColorType::Rgb8);
        assert_eq!(read.to_rgb8(), rgb);
        assert_eq!(
            srgb_chunk(&path),
            Some(png::SrgbRenderingIntent::Perceptual)
        );

        let rgba = image::RgbaImage::from_raw(width, height, test_pattern_8(width, height, 4))
            .expect("RGBA buffer");
        let path = directory.join("rgba.png");
        write_png(&path, &LdrImage::Rgba8(rgba.clone())).expect("write RGBA PNG");
        let read = image::open(&path).expect("read RGBA PNG");
        assert_eq!(read.color(), image::ColorType::Rgba8);
        assert_eq!(read.to_rgba8(), rgba);
        assert!(srgb_chunk(&path).is_some());

        assert_eq!(directory_entries(directory), ["rgb.png", "rgba.png"]);
    }

    #[test]
    fn round_trips_16_bit_rgb_and_rgba() {
        let temporary = temporary_directory("sixteen");
        let directory = temporary.path();
        let (width, height) = (6, 4);

        let rgb = image::ImageBuffer::<image::Rgb<u16>, Vec<u16>>::from_raw(
            width,
            height,
            test_pattern_16(width, height, 3),
        )
        .expect("RGB16 buffer");
        let path = directory.join("rgb16.png");
        write_png(&path, &LdrImage::Rgb16(rgb.clone())).expect("write RGB16 PNG");
        let read = image::open(&path).expect("read RGB16 PNG");
        assert_eq!(read.color(), image::ColorType::Rgb16);
        assert_eq!(read.to_rgb16(), rgb);
        assert!(srgb_chunk(&path).is_some());

        let rgba = image::ImageBuffer::<image::Rgba<u16>, Vec<u16>>::from_raw(
            width,
            height,
            test_pattern_16(width, height, 4),
        )
        .expect("RGBA16 buffer");
        let path = directory.join("rgba16.png");
        write_png(&path, &LdrImage::Rgba16(rgba.clone())).expect("write RGBA16 PNG");
        let read = image::open(&path).expect("read RGBA16 PNG");
        assert_eq!(read.color(), image::ColorType::Rgba16);
        assert_eq!(read.to_rgba16(), rgba);
        assert!(srgb_chunk(&path).is_some());
    }

    #[test]
    fn writes_gamma_and_chromaticity_fallbacks() {
        let temporary = temporary_directory("fallbacks");
        let directory = temporary.path();
        let path = directory.join("fallbacks.png");
        write_png(&path, &LdrImage::Rgb8(image::RgbImage::new(2, 2))).expect("write PNG");
        let bytes = std::fs::read(&path).expect("read PNG bytes");
        for chunk in [b"sRGB", b"gAMA", b"cHRM"] {
            assert!(
                bytes.windows(4).any(|window| window == chunk),
                "missing {} chunk",
                String::from_utf8_lossy(chunk)
            );
        }
    }

    #[test]
    fn replaces_existing_file_and_leaves_no_temporary() {
        let temporary = temporary_directory("replace");
        let directory = temporary.path();
        let path = directory.join("out.png");
        std::fs::write(&path, b"old contents").expect("write old file");
        let image = image::RgbImage::from_pixel(3, 3, image::Rgb([10, 20, 30]));
        write_png(&path, &LdrImage::Rgb8(image.clone())).expect("replace PNG");
        assert_eq!(image::open(&path).expect("read PNG").to_rgb8(), image);
        assert_eq!(directory_entries(directory), ["out.png"]);
    }

    #[test]
    fn failed_write_leaves_nothing_behind() {
        let temporary = temporary_directory("failures");
        let directory = temporary.path();
        let image = LdrImage::Rgb8(image::RgbImage::new(2, 2));

        // Missing directory: creating the temporary fails.
        let missing = directory.join("missing").join("out.png");
        let error = write_png(&missing, &image).expect_err("missing directory");
        assert!(error.to_string().contains("out.png"), "{error}");

        // The target is a non-empty directory: the rename fails, and the
        // temporary must be removed.
        let blocked = directory.join("blocked.png");
        std::fs::create_dir_all(blocked.join("inside")).expect("create blocking directory");
        let error = write_png(&blocked, &image).expect_err("rename over directory");
        assert!(matches!(error, PngWriteError::Io { .. }), "{error}");

        // An image PNG cannot hold: encoding fails before any file exists.
        let empty = directory.join("empty.png");
        let error =
            write_png(&empty, &LdrImage::Rgb8(image::RgbImage::new(0, 3))).expect_err("zero width");
        assert!(matches!(error, PngWriteError::Encode { .. }), "{error}");

        // No file name at all.
        assert!(matches!(
            write_png(Path::new("/"), &image),
            Err(PngWriteError::NoFileName { .. })
        ));

        assert_eq!(directory_entries(directory), ["blocked.png"]);
    }
}
