//! Linear OpenEXR output: `R G B A` radiance plus `albedo.R/G/B`, `N.X/Y/Z`, `depth.Z` and `variance.R/G/B`
//! (variance of each pixel's mean) AOVs in one part (all by default, or those of an [`AovSelection`]), and for an adaptive render `samples.count` (samples
//! taken per pixel, unsigned integers) with the target and achieved errors among the attributes,
//! scanline ZIP compression, float32 or half, with header attributes recording what produced the image.

use std::io;
use std::path::{Path, PathBuf};

use exr::block::writer::ChunksWriter;
use exr::meta::attribute::{AttributeValue, ChannelDescription, Chromaticities, Text};
use exr::meta::header::Header;
use exr::meta::{BlockDescription, Headers};
use exr::prelude::*;
use glam::Mat4;
use thiserror::Error;

use super::atomic_file::write_atomically;
use super::exr_zip::{ChannelSamples, DEFLATE_LEVEL, ZIP_COMPRESSION, zip_scanline_chunks};
use crate::adaptive::AdaptiveSummary;
use crate::film::FrameBuffer;
use crate::film::aov_selection::{Aov, AovSelection};
use crate::radiance::color_space::ColorSpace;

pub use super::exr_zip::HALF_MAX;

/// Sample precision of the written channels.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Precision {
    /// 32-bit float (the default).
    #[default]
    Float,
    /// 16-bit half float; values beyond ±65504 are clamped and counted.
    Half,
}

/// What produced an image, written into the EXR header.
#[derive(Clone, Debug, PartialEq)]
pub struct ExrMetadata {
    /// Scene file the image was rendered from.
    pub scene_file: String,
    /// Samples per pixel requested.
    pub samples_per_pixel: u32,
    /// Maximum ray-tree depth.
    pub max_depth: u32,
    /// Contribution cutoff.
    pub cutoff: f32,
    /// Sampler seed.
    pub seed: u64,
    /// Pixel reconstruction filter name.
    pub filter: String,
    /// Integrator name.
    pub integrator: String,
    /// Radiance variant the image was rendered with (`rgb` or `spectral`,
    /// [`crate::radiance_mode::RadianceMode::name`]).
    pub radiance_mode: String,
    /// The primaries the colour channels (`R G B`, `albedo`, `variance`) are written in; the film's
    /// Rec.709 is converted on the way out and the `chromaticities` attribute states them.
    pub color_space: ColorSpace,
    /// Wall-clock render time.
    pub render_time_seconds: f64,
    /// Threads used.
    pub threads: usize,
    /// Whether every pixel received all its samples (false after an interrupt).
    pub complete: bool,
    /// Non-finite samples that were zeroed.
    pub non_finite_samples: u64,
    /// World-to-camera matrix (camera space: x right, y up, z forward, as OpenEXR specifies).
    pub world_to_camera: Mat4,
    /// World-to-NDC matrix.
    pub world_to_ndc: Mat4,
    /// Vertical field of view in degrees.
    pub vertical_fov_degrees: f32,
    /// Horizontal field of view in degrees.
    pub horizontal_fov_degrees: f32,
    /// What adaptive sampling achieved (`--target-error`): writes the `samples.count` channel and the
    /// `prismTargetError`, `prismAchievedError…`, `prismPredictedRelMSE` and `prismSamples…` attributes.
    pub adaptive: Option<AdaptiveSummary>,
    /// Further text attributes, written as they are (the render plan: `prismPlan`, `prismEffects`).
    pub text_attributes: Vec<(String, String)>,
    /// The AOV channel groups written beside `R G B A` (recorded as `prismAovs`).
    pub aovs: AovSelection,
}

/// Errors writing an EXR.
#[derive(Debug, Error)]
pub enum ExrWriteError {
    /// The encoder or the file system failed.
    #[error("cannot write EXR {path}: {source}")]
    Exr {
        /// Target file.
        path: PathBuf,
        /// Cause.
        source: exr::error::Error,
    },
}

/// Facts about a completed write.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct WriteReport {
    /// Values clamped to ±65504 for half output.
    pub clamped_to_half: u64,
}

/// Imath matrices multiply row vectors (`v·M`, translation in the last row): the transpose of glam's
/// column-vector matrix, whose column-major array is exactly that row-major layout.
fn imath_matrix(m: Mat4) -> [f32; 16] {
    m.to_cols_array()
}

/// One float channel of the file at `precision`, borrowing its samples (half samples are converted block
/// by block as they are compressed).
fn channel<'a>(precision: Precision, name: &str, values: &'a [f32]) -> (Text, ChannelSamples<'a>) {
    let samples = match precision {
        Precision::Float => ChannelSamples::Float(values),
        Precision::Half => ChannelSamples::Half(values),
    };
    (Text::from(name), samples)
}

/// The header of a one-part ZIP scanline file of `size` pixels holding `channels` (sorted by name): the
/// header the `exr` crate infers for an image of those channels and attributes, built without the image.
fn scanline_header(
    size: (usize, usize),
    channels: &[(Text, ChannelSamples<'_>)],
    layer_attributes: LayerAttributes,
    image_attributes: ImageAttributes,
) -> Header {
    let descriptions = channels
        .iter()
        .map(|(name, samples)| ChannelDescription {
            name: name.clone(),
            sample_type: samples.sample_type(),
            quantize_linearly: ChannelDescription::guess_quantization_linearity(name),
            sampling: Vec2(1, 1),
        })
        .collect();
    Header::new(Text::from(""), size, descriptions)
        .with_encoding(
            ZIP_COMPRESSION,
            BlockDescription::ScanLines,
            LineOrder::Increasing,
        )
        .with_attributes(layer_attributes)
        .with_shared_attributes(image_attributes)
}

/// Writes `framebuffer` to `path` atomically (temporary file, then rename).
pub fn write_exr(
    path: &Path,
    framebuffer: &FrameBuffer,
    metadata: &ExrMetadata,
    precision: Precision,
) -> std::result::Result<WriteReport, ExrWriteError> {
    // The channels borrow the framebuffer's planes (or their conversion to another colour space): the
    // blocks read them in place, and half samples are converted block by block.
    let fb = framebuffer;
    let space = metadata.color_space;
    let [red, green, blue] = converted(space, [&fb.red, &fb.green, &fb.blue], false);
    let aovs = metadata.aovs;
    let albedo = aovs
        .contains(Aov::Albedo)
        .then(|| converted(space, [&fb.albedo[0], &fb.albedo[1], &fb.albedo[2]], false));
    let variance = aovs.contains(Aov::Variance).then(|| {
        converted(
            space,
            [&fb.variance[0], &fb.variance[1], &fb.variance[2]],
            true,
        )
    });
    let mut channel_list = vec![
        channel(precision, "R", &red),
        channel(precision, "G", &green),
        channel(precision, "B", &blue),
        channel(precision, "A", &fb.alpha),
    ];
    if let Some(albedo) = &albedo {
        channel_list.extend([
            channel(precision, "albedo.R", &albedo[0]),
            channel(precision, "albedo.G", &albedo[1]),
            channel(precision, "albedo.B", &albedo[2]),
        ]);
    }
    if aovs.contains(Aov::Normal) {
        channel_list.extend([
            channel(precision, "N.X", &fb.normal[0]),
            channel(precision, "N.Y", &fb.normal[1]),
            channel(precision, "N.Z", &fb.normal[2]),
        ]);
    }
    if aovs.contains(Aov::Depth) {
        channel_list.push(channel(precision, "depth.Z", &fb.depth));
    }
    if let Some(variance) = &variance {
        channel_list.extend([
            channel(precision, "variance.R", &variance[0]),
            channel(precision, "variance.G", &variance[1]),
            channel(precision, "variance.B", &variance[2]),
        ]);
    }
    // Spectral channels in the layout of Fichet et al. 2021, "An OpenEXR Layout for Spectral Images"
    // (JCGT 10(3)): `S0.<wavelength>nm`, the decimal separator a comma.
    let spectral_names: Vec<String> = fb.spectral.as_ref().map_or_else(Vec::new, |bins| {
        (0..bins.channels.len())
            .map(|k| spectral_channel_name(bins.centre_nm(k)))
            .collect()
    });
    if let Some(bins) = &fb.spectral {
        for (name, values) in spectral_names.iter().zip(&bins.channels) {
            channel_list.push(channel(precision, name, values));
        }
    }
    if metadata.adaptive.is_some() {
        channel_list.push((
            Text::from("samples.count"),
            ChannelSamples::Count(&fb.sample_counts),
        ));
    }
    // OpenEXR lists channels sorted by name, and blocks hold them in that order.
    channel_list.sort_by(|a, b| a.0.cmp(&b.0));
    let text = |s: &str| AttributeValue::Text(Text::from(s));
    let other = [
        (
            "samplesPerPixel",
            AttributeValue::I32(metadata.samples_per_pixel as i32),
        ),
        (
            "renderTimeSeconds",
            AttributeValue::F64(metadata.render_time_seconds),
        ),
        ("prismSceneFile", text(&metadata.scene_file)),
        (
            "prismMaxDepth",
            AttributeValue::I32(metadata.max_depth as i32),
        ),
        ("prismCutoff", AttributeValue::F32(metadata.cutoff)),
        ("prismSeed", text(&metadata.seed.to_string())),
        ("prismFilter", text(&metadata.filter)),
        ("prismIntegrator", text(&metadata.integrator)),
        ("prismRadianceMode", text(&metadata.radiance_mode)),
        ("prismThreads", AttributeValue::I32(metadata.threads as i32)),
        (
            "prismComplete",
            AttributeValue::I32(i32::from(metadata.complete)),
        ),
        (
            "prismNonFiniteSamples",
            text(&metadata.non_finite_samples.to_string()),
        ),
        ("prismColorSpace", text(space.name())),
        ("prismAovs", text(&aovs.to_string())),
        (
            "prismSpectralChannels",
            AttributeValue::I32(fb.spectral.as_ref().map_or(0, |b| b.channels.len() as i32)),
        ),
        (
            "prismRadianceUnits",
            text(match space {
                ColorSpace::Rec709 => "linear Rec.709 radiance, scene-referred",
                ColorSpace::Rec2020 => "linear Rec.2020 radiance, scene-referred",
                ColorSpace::AcesCg => "linear ACEScg radiance, scene-referred",
            }),
        ),
    ]
    .into_iter()
    .chain(metadata.adaptive.iter().flat_map(adaptive_attributes))
    .chain(fb.spectral.iter().flat_map(|_| {
        [
            ("spectralLayoutVersion", text("1.0")),
            (
                "prismSpectralUnits",
                text("relative spectral radiance per nm: white (1, 1, 1) is D65 of luminance 1"),
            ),
        ]
    }))
    .map(|(name, value)| (Text::from(name), value))
    .chain(
        metadata
            .text_attributes
            .iter()
            .map(|(name, value)| (Text::from(name.as_str()), text(value))),
    )
    .collect();
    let layer_attributes = LayerAttributes {
        software_name: Some(Text::from(concat!("prism ", env!("CARGO_PKG_VERSION")))),
        world_to_camera: Some(imath_matrix(metadata.world_to_camera)),
        world_to_normalized_device: Some(imath_matrix(metadata.world_to_ndc)),
        vertical_field_of_view: Some(metadata.vertical_fov_degrees),
        horizontal_field_of_view: Some(metadata.horizontal_fov_degrees),
        other,
        ..LayerAttributes::default()
    };
    // The primaries and white of the channels, stated explicitly (Rec.709 and D65 by default).
    let c = space.chromaticities();
    let xy = |p: [f64; 2]| Vec2(p[0] as f32, p[1] as f32);
    let mut image_attributes = ImageAttributes::with_size((fb.width, fb.height));
    image_attributes.chromaticities = Some(Chromaticities {
        red: xy(c.red),
        green: xy(c.green),
        blue: xy(c.blue),
        white: xy(c.white),
    });
    // The header as the crate lays it out for one scanline part; the blocks compressed here (see
    // `exr_zip`) straight from the borrowed planes.
    let header = scanline_header(
        (fb.width, fb.height),
        &channel_list,
        layer_attributes,
        image_attributes,
    );
    let headers: Headers = std::iter::once(header).collect();
    let channel_samples: Vec<ChannelSamples<'_>> =
        channel_list.iter().map(|(_, samples)| *samples).collect();
    let chunks = zip_scanline_chunks(&channel_samples, fb.width, fb.height, DEFLATE_LEVEL);
    write_atomically(path, |writer| {
        exr::block::writer::write_chunks_with(writer, headers, true, |_, chunk_writer| {
            for (index, chunk) in chunks.into_iter().enumerate() {
                chunk_writer.write_chunk(index, chunk)?;
            }
            Ok(())
        })
        .map_err(WriteFailure::Exr)
    })
    .map_err(|failure| ExrWriteError::Exr {
        path: path.to_owned(),
        source: failure.into_exr(),
    })?;
    Ok(WriteReport {
        clamped_to_half: channel_samples
            .iter()
            .map(ChannelSamples::clamped_to_half)
            .sum(),
    })
}

/// The spectral layout's channel name for a bin centred at `wavelength_nm`: `S0.552,500000nm`.
#[must_use]
pub fn spectral_channel_name(wavelength_nm: f32) -> String {
    format!("S0.{wavelength_nm:.6}nm")
        .replace('.', ",")
        .replacen(',', ".", 1)
}

/// Three colour channels converted from the film's Rec.709 to `space` (borrowed as they are for Rec.709).
/// A variance is carried with the squared coefficients, which is exact for noise uncorrelated between
/// channels and an approximation otherwise.
fn converted<'a>(
    space: ColorSpace,
    channels: [&'a Vec<f32>; 3],
    variance: bool,
) -> [std::borrow::Cow<'a, [f32]>; 3] {
    use std::borrow::Cow;
    if space == ColorSpace::Rec709 {
        return channels.map(|c| Cow::Borrowed(c.as_slice()));
    }
    let mut m = space.from_rec709();
    if variance {
        m = glam::Mat3::from_cols_array(&m.to_cols_array().map(|v| v * v));
    }
    let n = channels[0].len();
    let mut out = [vec![0.0; n], vec![0.0; n], vec![0.0; n]];
    for i in 0..n {
        let v = m * glam::Vec3::new(channels[0][i], channels[1][i], channels[2][i]);
        out[0][i] = v.x;
        out[1][i] = v.y;
        out[2][i] = v.z;
    }
    out.map(Cow::Owned)
}

/// The attributes of an adaptive render: the target, the achieved per-pixel error estimates (mean, 99th
/// percentile, maximum), the relMSE they predict, and the samples taken against a uniform render at the
/// maximum. Sample totals are text, as 64-bit integers have no OpenEXR attribute type.
fn adaptive_attributes(summary: &AdaptiveSummary) -> Vec<(&'static str, AttributeValue)> {
    let text = |s: String| AttributeValue::Text(Text::from(s.as_str()));
    vec![
        (
            "prismTargetError",
            AttributeValue::F64(summary.target_error),
        ),
        (
            "prismAchievedErrorMean",
            AttributeValue::F64(summary.mean_error),
        ),
        (
            "prismAchievedErrorP99",
            AttributeValue::F64(summary.percentile_error),
        ),
        (
            "prismAchievedErrorMax",
            AttributeValue::F64(summary.maximum_error),
        ),
        (
            "prismPredictedRelMSE",
            AttributeValue::F64(summary.predicted_relative_mse),
        ),
        ("prismSamplesTaken", text(summary.samples_taken.to_string())),
        (
            "prismSamplesUniform",
            text(summary.uniform_samples().to_string()),
        ),
        (
            "prismSamplesMinimumPerPixel",
            AttributeValue::I32(crate::adaptive::ROUND_SAMPLES as i32),
        ),
        (
            "prismPixelsAtMaximumAboveTarget",
            text(summary.pixels_at_maximum_above_target.to_string()),
        ),
    ]
}

/// Internal error union for the atomic writer.
enum WriteFailure {
    Exr(exr::error::Error),
    Io(io::Error),
}

impl From<io::Error> for WriteFailure {
    fn from(e: io::Error) -> Self {
        Self::Io(e)
    }
}

impl WriteFailure {
    fn into_exr(self) -> exr::error::Error {
        match self {
            Self::Exr(e) => e,
            Self::Io(e) => exr::error::Error::from(e),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_built_header_is_the_one_the_crate_infers_for_the_same_image() {
        let (width, height) = (5usize, 3usize);
        let values: Vec<f32> = (0..width * height).map(|i| i as f32 * 0.25).collect();
        let counts: Vec<u32> = (0..(width * height) as u32).collect();
        let channels = vec![
            (Text::from("A"), ChannelSamples::Float(&values)),
            (Text::from("B"), ChannelSamples::Half(&values)),
            (Text::from("N.X"), ChannelSamples::Float(&values)),
            (Text::from("R"), ChannelSamples::Float(&values)),
            (Text::from("samples.count"), ChannelSamples::Count(&counts)),
        ];
        let layer_attributes = LayerAttributes {
            software_name: Some(Text::from("prism test")),
            vertical_field_of_view: Some(40.0),
            other: [(
                Text::from("prismSeed"),
                AttributeValue::Text(Text::from("7")),
            )]
            .into_iter()
            .collect(),
            ..LayerAttributes::default()
        };
        let mut image_attributes = ImageAttributes::with_size((width, height));
        image_attributes.chromaticities = Some(Chromaticities {
            red: Vec2(0.64, 0.33),
            green: Vec2(0.3, 0.6),
            blue: Vec2(0.15, 0.06),
            white: Vec2(0.3127, 0.329),
        });
        let built = scanline_header(
            (width, height),
            &channels,
            layer_attributes.clone(),
            image_attributes.clone(),
        );
        // The crate's own way: an image holding copies of the samples, its header inferred.
        let list = channels
            .iter()
            .map(|(name, samples)| {
                let data = match samples {
                    ChannelSamples::Float(v) => FlatSamples::F32(v.to_vec()),
                    ChannelSamples::Half(v) => {
                        FlatSamples::F16(v.iter().map(|&x| f16::from_f32(x)).collect())
                    }
                    ChannelSamples::Count(v) => FlatSamples::U32(v.to_vec()),
                };
                AnyChannel::new(name.clone(), data)
            })
            .collect();
        let encoding = Encoding {
            compression: ZIP_COMPRESSION,
            blocks: Blocks::ScanLines,
            line_order: LineOrder::Increasing,
        };
        let layer = Layer::new(
            (width, height),
            layer_attributes,
            encoding,
            AnyChannels::sort(list),
        );
        let mut image = Image::from_layer(layer);
        image.attributes = image_attributes;
        let inferred = image.write().infer_meta_data();
        assert_eq!(inferred.len(), 1);
        assert_eq!(built, inferred[0]);
    }

    #[test]
    fn half_channels_count_the_values_they_clamp_but_not_nan() {
        let values = [1.0f32, 65504.0, 65505.0, -1e9, f32::INFINITY, f32::NAN];
        let (name, samples) = channel(Precision::Half, "R", &values);
        assert_eq!(
            (name, samples.sample_type()),
            (Text::from("R"), SampleType::F16)
        );
        assert_eq!(samples.clamped_to_half(), 3);
        let (_, samples) = channel(Precision::Float, "G", &values);
        assert_eq!(samples.sample_type(), SampleType::F32);
        assert_eq!(samples.clamped_to_half(), 0);
    }
}
