//! OpenEXR's ZIP compression of scanline blocks, done here at a chosen deflate level and in parallel.
//!
//! The `exr` crate compresses ZIP blocks with `miniz_oxide` at level 4 alone, which at ~75 MB/s made
//! compression most of the time spent writing an image (64 ms of CPU for the 4.9 MB of a 640×480 RGBA float
//! image). Level 1 runs ~4× faster for files ~9 % larger, so prism compresses its blocks itself, reading
//! the framebuffer's planes in place ([`ChannelSamples`]), and hands the finished chunks to the crate's
//! chunk writer, which lays out the file (header, offset table).
//!
//! The block format is OpenEXR's (`ImfZip.cpp`, `Zip::compress`): the block's lines one after another,
//! in each line every channel's samples in the header's (alphabetical) channel order, little-endian; the
//! bytes then split into the even-indexed half followed by the odd-indexed half, each byte replaced by
//! its difference from the one before plus 128 (mod 256), and the result deflated as a zlib stream. A block
//! that does not shrink is stored as it is, which readers recognise by its uncompressed length.

use exr::block::chunk::{Chunk, CompressedBlock, CompressedScanLineBlock};
use exr::compression::Compression;
use exr::meta::attribute::SampleType;
use exr::prelude::f16;
use rayon::prelude::*;

/// The compression these chunks are in, for the header that goes with them (OpenEXR's `ZIP_COMPRESSION`).
pub const ZIP_COMPRESSION: Compression = Compression::ZIP16;

/// Scan lines per block of [`ZIP_COMPRESSION`], as the crate lays the file out.
pub const ZIP_LINES_PER_BLOCK: usize = ZIP_COMPRESSION.scan_lines_per_block();

/// Deflate level prism writes ZIP blocks at: `miniz_oxide`'s fastest (level 1, greedy matching).
/// Measured on scenes/whitted.toml at 640×480 (`R G B A` float): 15.7 ms and 2.37 MB against level 4's
/// 63.9 ms and 2.18 MB, one thread.
pub const DEFLATE_LEVEL: u8 = 1;

/// Largest finite half-precision value; half channels are clamped to ±this.
pub const HALF_MAX: f32 = 65504.0;

/// One channel's samples as the blocks read them, `width × height` row by row, borrowed from wherever
/// they are kept: no copy of a whole plane is made to write it.
#[derive(Clone, Copy, Debug)]
pub enum ChannelSamples<'a> {
    /// Written as 32-bit floats.
    Float(&'a [f32]),
    /// Written as half floats, clamped to ±[`HALF_MAX`] (converted block by block).
    Half(&'a [f32]),
    /// Written as 32-bit unsigned integers.
    Count(&'a [u32]),
}

impl ChannelSamples<'_> {
    /// The channel's type in the header.
    #[must_use]
    pub fn sample_type(&self) -> SampleType {
        match self {
            Self::Float(_) => SampleType::F32,
            Self::Half(_) => SampleType::F16,
            Self::Count(_) => SampleType::U32,
        }
    }

    /// Number of samples.
    #[must_use]
    pub fn len(&self) -> usize {
        match self {
            Self::Float(values) | Self::Half(values) => values.len(),
            Self::Count(values) => values.len(),
        }
    }

    /// Whether there are no samples.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// How many samples a half channel clamps to ±[`HALF_MAX`] (NaN is not clamped); 0 for other channels.
    #[must_use]
    pub fn clamped_to_half(&self) -> u64 {
        match self {
            Self::Half(values) => values.iter().filter(|v| v.abs() > HALF_MAX).count() as u64,
            Self::Float(_) | Self::Count(_) => 0,
        }
    }

    /// Bytes per sample in a block.
    fn bytes_per_sample(&self) -> usize {
        match self {
            Self::Half(_) => 2,
            Self::Float(_) | Self::Count(_) => 4,
        }
    }
}

/// The ZIP-compressed scanline chunks of one image part, in increasing `y`, for `exr`'s chunk writer:
/// `channels` in the header's channel order, each holding `width × height` samples row by row.
///
/// # Panics
///
/// If a channel does not hold `width × height` samples.
#[must_use]
pub fn zip_scanline_chunks(
    channels: &[ChannelSamples<'_>],
    width: usize,
    height: usize,
    level: u8,
) -> Vec<Chunk> {
    for samples in channels {
        assert_eq!(samples.len(), width * height, "a channel of the wrong size");
    }
    let block_count = height.div_ceil(ZIP_LINES_PER_BLOCK);
    (0..block_count)
        .into_par_iter()
        .map(|block| {
            let first_line = block * ZIP_LINES_PER_BLOCK;
            let lines = first_line..(first_line + ZIP_LINES_PER_BLOCK).min(height);
            let raw = block_bytes(channels, width, lines);
            let compressed = zip_compress(&raw, level);
            Chunk {
                layer_index: 0,
                compressed_block: CompressedBlock::ScanLine(CompressedScanLineBlock {
                    y_coordinate: first_line as i32,
                    // OpenEXR's rule: a block that does not shrink is stored uncompressed.
                    compressed_pixels_le: if compressed.len() < raw.len() {
                        compressed
                    } else {
                        raw
                    },
                }),
            }
        })
        .collect()
}

/// The uncompressed bytes of the block of `lines`: each line's channels one after another, little-endian.
fn block_bytes(
    channels: &[ChannelSamples<'_>],
    width: usize,
    lines: std::ops::Range<usize>,
) -> Vec<u8> {
    let bytes_per_pixel: usize = channels.iter().map(ChannelSamples::bytes_per_sample).sum();
    let mut bytes = Vec::with_capacity(bytes_per_pixel * width * lines.len());
    for line in lines {
        let row = line * width..(line + 1) * width;
        for samples in channels {
            match samples {
                ChannelSamples::Float(values) => {
                    bytes.extend(values[row.clone()].iter().flat_map(|v| v.to_le_bytes()));
                }
                ChannelSamples::Half(values) => {
                    bytes.extend(
                        values[row.clone()].iter().flat_map(|&v| {
                            f16::from_f32(v.clamp(-HALF_MAX, HALF_MAX)).to_le_bytes()
                        }),
                    );
                }
                ChannelSamples::Count(values) => {
                    bytes.extend(values[row.clone()].iter().flat_map(|v| v.to_le_bytes()));
                }
            }
        }
    }
    bytes
}

/// OpenEXR's ZIP block transform of `raw` (split into even- and odd-indexed bytes, then byte deltas
/// offset by 128), deflated as a zlib stream at `level`.
fn zip_compress(raw: &[u8], level: u8) -> Vec<u8> {
    let half = raw.len().div_ceil(2);
    let mut predicted = vec![0u8; raw.len()];
    let (even, odd) = predicted.split_at_mut(half);
    for (target, &byte) in even.iter_mut().zip(raw.iter().step_by(2)) {
        *target = byte;
    }
    for (target, &byte) in odd.iter_mut().zip(raw.iter().skip(1).step_by(2)) {
        *target = byte;
    }
    // Differences from the end backwards, so that each byte's predecessor is still the original.
    for index in (1..predicted.len()).rev() {
        predicted[index] = predicted[index]
            .wrapping_sub(predicted[index - 1])
            .wrapping_add(128);
    }
    miniz_oxide::deflate::compress_to_vec_zlib(&predicted, level)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The inverse of [`zip_compress`]'s transform after inflating, as a reader undoes it.
    fn zip_decompress(compressed: &[u8]) -> Vec<u8> {
        let mut predicted =
            miniz_oxide::inflate::decompress_to_vec_zlib(compressed).expect("a valid zlib stream");
        for index in 1..predicted.len() {
            predicted[index] = predicted[index]
                .wrapping_add(predicted[index - 1])
                .wrapping_sub(128);
        }
        let half = predicted.len().div_ceil(2);
        let (even, odd) = predicted.split_at(half);
        let mut raw = Vec::with_capacity(predicted.len());
        for index in 0..predicted.len() {
            raw.push(if index % 2 == 0 {
                even[index / 2]
            } else {
                odd[index / 2]
            });
        }
        raw
    }

    #[test]
    fn the_block_transform_round_trips_for_odd_and_even_lengths() {
        for length in [0usize, 1, 2, 3, 17, 1000, 1001] {
            let raw: Vec<u8> = (0..length).map(|i| (i * 37 % 251) as u8).collect();
            assert_eq!(
                zip_decompress(&zip_compress(&raw, DEFLATE_LEVEL)),
                raw,
                "length {length}"
            );
        }
    }

    #[test]
    fn blocks_hold_each_line_s_channels_in_order() {
        let red = [1.0f32, 2.0, 3.0, 4.0];
        let half = [0.5f32, 0.5, 1e6, -1e6];
        let count = [7u32, 8, 9, 10];
        let channels = [
            ChannelSamples::Half(&half),
            ChannelSamples::Float(&red),
            ChannelSamples::Count(&count),
        ];
        let bytes = block_bytes(&channels, 2, 1..2);
        let mut expected = Vec::new();
        // Half samples beyond the half range are clamped to it.
        expected.extend(f16::from_f32(HALF_MAX).to_le_bytes());
        expected.extend(f16::from_f32(-HALF_MAX).to_le_bytes());
        expected.extend(3.0f32.to_le_bytes());
        expected.extend(4.0f32.to_le_bytes());
        expected.extend(9u32.to_le_bytes());
        expected.extend(10u32.to_le_bytes());
        assert_eq!(bytes, expected);
    }

    #[test]
    fn incompressible_blocks_are_stored_raw_and_others_shrink() {
        let width = 64;
        let height = 40;
        // A xorshift's bits do not deflate; a smooth ramp does.
        let mut state = 0x9e37_79b9_u32;
        let noise: Vec<u32> = (0..width * height)
            .map(|_| {
                state ^= state << 13;
                state ^= state >> 17;
                state ^= state << 5;
                state
            })
            .collect();
        let ramp: Vec<f32> = (0..width * height).map(|i| i as f32 / 100.0).collect();
        let noise = ChannelSamples::Count(&noise);
        let ramp = ChannelSamples::Float(&ramp);
        let chunks = zip_scanline_chunks(&[noise], width, height, DEFLATE_LEVEL);
        assert_eq!(chunks.len(), 3);
        for (block, chunk) in chunks.iter().enumerate() {
            let CompressedBlock::ScanLine(scan_lines) = &chunk.compressed_block else {
                panic!("not a scanline block");
            };
            assert_eq!(
                scan_lines.y_coordinate,
                (block * ZIP_LINES_PER_BLOCK) as i32
            );
            let lines = (height - block * ZIP_LINES_PER_BLOCK).min(ZIP_LINES_PER_BLOCK);
            assert_eq!(
                scan_lines.compressed_pixels_le.len(),
                4 * width * lines,
                "stored raw"
            );
        }
        for chunk in zip_scanline_chunks(&[ramp], width, height, DEFLATE_LEVEL) {
            let CompressedBlock::ScanLine(scan_lines) = &chunk.compressed_block else {
                panic!("not a scanline block");
            };
            let first_line = scan_lines.y_coordinate as usize;
            let lines = (height - first_line).min(ZIP_LINES_PER_BLOCK);
            assert!(
                scan_lines.compressed_pixels_le.len() < 4 * width * lines,
                "compressed"
            );
            let raw = zip_decompress(&scan_lines.compressed_pixels_le);
            let first = first_line * width;
            let expected: Vec<u8> = (first..first + width * lines)
                .flat_map(|i| (i as f32 / 100.0).to_le_bytes())
                .collect();
            assert_eq!(raw, expected);
        }
    }
}
