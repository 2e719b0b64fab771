//! The Mitsuba 3 cross-check: Mitsuba scenes rendered by prism's path tracer (Mitsuba's `path` integrator
//! semantics) against Mitsuba's references (made by `tools/make-references`, recorded in
//! `reference/MANIFEST.toml` with a variance image).
//!
//! The test is statistical. After 2×2 box downsampling, the noise of both images gives an expected relMAE of
//! `Σ sqrt(2/π · (var_ref + var_prism)/4) / Σ |r|` (the mean absolute value of a normal error with the two
//! variances of the mean, summed over pixels and channels; prism's comes from its own variance AOV). The bar
//! is 1.25× that floor plus 0.3 % for edge aliasing; the channel means must agree within 0.5 %; and every
//! 8×8 block must agree within its own noise (a z-test, Šidák-corrected over the blocks: see
//! [`worst_block`]), which finds a bias confined to one object that the image-wide figures average away.
//! docs/validation.md lists every Mitsuba scene's figures, including those not (yet) within the bar.
//!
//! Each scene renders in the radiance mode of its reference: spectral for references made with a spectral
//! Mitsuba variant (the manifest's `variant`, e.g. `scalar_spectral` for the measured conductors and
//! blackbody emitters), RGB for the RGB variants; the spectral ones are also the mode prism's plan picks.

use std::path::PathBuf;

use prism::accel::Traversal;
use prism::compare::{CompareOptions, compare, downsample};
use prism::integrators::Integrator;
use prism::output::exr_read::{LinearImage, read_rgba};
use prism::plan::{Plan, RadianceKind};
use prism::radiance_mode::RadianceMode;
use prism::render::RenderOptions;
use prism::scene::{build::build, load_description};

/// The Mitsuba scenes checked in `cargo test` (the others are listed with their figures in
/// docs/validation.md).
const CHECKED: &[&str] = &[
    "ray-tree-exact",
    "shapes",
    "cornell-box",
    "interreflection",
    "envmap",
    "glass",
    "textures",
    "soft-shadows",
    "rough-conductors",
    "rough-dielectrics",
    "plastic",
    "spectral-conductors",
    "blackbody",
    "spectral-reflectance",
    "inward-spheres",
];
/// Samples per pixel for prism's side.
const SAMPLES_PER_PIXEL: u32 = 32;
/// Samples per pixel for prism's side of a spectral reference: four hero wavelengths per sample add colour
/// noise, and at 32 spp the image mean of spectral-conductors is still 0.54 % off in blue (measured:
/// 0.9946 at 32 spp, 0.9971 at 64, 0.9980 at 256), over the 0.5 % bar by noise alone.
const SPECTRAL_SAMPLES_PER_PIXEL: u32 = 64;
/// Allowance for edge aliasing, on top of the noise floor.
const ALLOWANCE: f64 = 0.003;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The manifest's entry for `reference/mitsuba/NAME.exr`.
fn manifest_entry(name: &str) -> toml::Value {
    let text = std::fs::read_to_string(root().join("reference/MANIFEST.toml")).expect("manifest");
    let manifest: toml::Table = toml::from_str(&text).expect("manifest parses");
    let file = format!("mitsuba/{name}.exr");
    manifest["reference"]
        .as_array()
        .expect("entries")
        .iter()
        .find(|e| e.get("file").and_then(toml::Value::as_str) == Some(file.as_str()))
        .unwrap_or_else(|| panic!("{file} is not in the manifest"))
        .clone()
}

/// The Mitsuba variant the manifest records for `reference/mitsuba/NAME.exr`.
fn reference_variant(name: &str) -> String {
    manifest_entry(name)
        .get("variant")
        .and_then(toml::Value::as_str)
        .unwrap_or_else(|| panic!("no variant recorded for {name}"))
        .to_owned()
}

/// Samples per pixel of `reference/mitsuba/NAME.exr`, as the manifest records them.
fn reference_samples_per_pixel(name: &str) -> u32 {
    manifest_entry(name)
        .get("samples_per_pixel")
        .and_then(toml::Value::as_integer)
        .and_then(|n| u32::try_from(n).ok())
        .unwrap_or_else(|| panic!("no samples_per_pixel recorded for {name}"))
}

/// Samples per pixel prism renders `NAME` with.
fn prism_samples_per_pixel(name: &str) -> u32 {
    if reference_variant(name).ends_with("_spectral") {
        SPECTRAL_SAMPLES_PER_PIXEL
    } else {
        SAMPLES_PER_PIXEL
    }
}

fn render_with_prism(name: &str) -> (LinearImage, LinearImage) {
    let path = root().join(format!("scenes/mitsuba/{name}.xml"));
    let mut description = load_description(&path).unwrap_or_else(|e| panic!("{e}"));
    let spectral = reference_variant(name).ends_with("_spectral");
    description.settings.samples_per_pixel = prism_samples_per_pixel(name);
    let scene = build(&description, Traversal::Bvh).expect("builds");
    let integrator = Integrator::for_scene(&scene);
    let options = RenderOptions {
        threads: None,
        progress: false,
        cancel: None,
        aovs: prism::film::aov_selection::AovSelection::ALL,
    };
    let mode = if spectral {
        // A spectral reference: the plan must call for spectral radiance too.
        assert_eq!(
            Plan::for_scene(&scene).radiance,
            RadianceKind::Spectral,
            "{name}: the plan should find spectral data"
        );
        RadianceMode::Spectral
    } else {
        RadianceMode::Rgb
    };
    let result = mode.render(&scene, &integrator, &options).expect("renders");
    assert_eq!(result.stats.non_finite_samples, 0);
    let fb = result.framebuffer;
    let (width, height) = (
        scene.settings.width as usize,
        scene.settings.height as usize,
    );
    let pixels = (0..height)
        .flat_map(|y| (0..width).map(move |x| (x, y)))
        .map(|(x, y)| {
            let c = fb.radiance(x, y);
            [c.r, c.g, c.b, 1.0]
        })
        .collect();
    let variance = (0..width * height)
        .map(|i| [fb.variance[0][i], fb.variance[1][i], fb.variance[2][i], 0.0])
        .collect();
    (
        LinearImage {
            width,
            height,
            pixels,
        },
        LinearImage {
            width,
            height,
            pixels: variance,
        },
    )
}

#[test]
fn the_manifest_records_every_mitsuba_scene_with_its_variance() {
    let text = std::fs::read_to_string(root().join("reference/MANIFEST.toml")).expect("manifest");
    let manifest: toml::Table = toml::from_str(&text).expect("manifest parses");
    let entries = manifest["reference"].as_array().expect("entries");
    let mut scenes = 0;
    for entry in std::fs::read_dir(root().join("scenes/mitsuba")).expect("scenes") {
        let path = entry.expect("entry").path();
        if path.extension().is_none_or(|e| e != "xml") {
            continue;
        }
        scenes += 1;
        let name = path
            .file_stem()
            .expect("stem")
            .to_string_lossy()
            .into_owned();
        for file in [
            format!("mitsuba/{name}.exr"),
            format!("mitsuba/{name}.variance.exr"),
        ] {
            let entry = entries
                .iter()
                .find(|e| e.get("file").and_then(toml::Value::as_str) == Some(file.as_str()))
                .unwrap_or_else(|| panic!("no manifest entry for {file}"));
            assert_eq!(entry["renderer"].as_str(), Some("Mitsuba 3"));
            assert!(
                entry["samples_per_pixel"]
                    .as_integer()
                    .is_some_and(|s| s >= 1024)
            );
            assert!(root().join("reference").join(&file).is_file(), "{file}");
        }
    }
    assert!(
        scenes >= 10,
        "the issue asks for at least 10 Mitsuba scenes, found {scenes}"
    );
}

#[test]
fn prisms_path_tracer_matches_mitsuba() {
    let options = CompareOptions {
        downsample: 2,
        ..CompareOptions::default()
    };
    for name in CHECKED {
        let reference =
            read_rgba(&root().join(format!("reference/mitsuba/{name}.exr"))).expect("reference");
        let variance = read_rgba(&root().join(format!("reference/mitsuba/{name}.variance.exr")))
            .expect("variance");
        let (test, test_variance) = render_with_prism(name);
        let comparison = compare(&test, &reference, &options).expect("comparable");
        let small_variance = downsample(&variance, 2).expect("downsamples");
        let small_reference = downsample(&reference, 2).expect("downsamples");
        let small_test_variance = downsample(&test_variance, 2).expect("downsamples");
        let (mut noise, mut total) = (0.0f64, 0.0f64);
        for ((v, w), r) in small_variance
            .pixels
            .iter()
            .zip(&small_test_variance.pixels)
            .zip(&small_reference.pixels)
        {
            for c in 0..3 {
                // Downsampling averages 4 independent pixels: the variance of the block mean is var/4.
                let combined = f64::from(v[c].max(0.0)) + f64::from(w[c].max(0.0));
                noise += (2.0 / std::f64::consts::PI * combined / 4.0).sqrt();
                total += f64::from(r[c].abs());
            }
        }
        let floor = noise / total;
        let relmae = comparison.relative_mean_absolute_error;
        eprintln!("{name:<20} relMAE {relmae:.5}, noise floor {floor:.5}");
        assert!(
            relmae <= 1.25 * floor + ALLOWANCE,
            "{name}: relMAE {relmae} over the noise floor {floor} + {ALLOWANCE}"
        );
        for (channel, ratio) in comparison.channel_mean_ratios.iter().enumerate() {
            let ratio = ratio.expect("a lit image");
            assert!(
                (ratio - 1.0).abs() < 0.005,
                "{name}: channel {channel} mean ratio {ratio}"
            );
        }
        let reference_per_prism_sample =
            f64::from(reference_samples_per_pixel(name)) / f64::from(prism_samples_per_pixel(name));
        let worst = worst_block(
            (&test, &test_variance),
            (&reference, &variance),
            reference_per_prism_sample,
        );
        let bar = block_bar(worst.blocks);
        eprintln!(
            "{name:<20} worst {BLOCK}x{BLOCK} block z {:.2} at ({}, {}) channel {}, bar {bar:.2}",
            worst.z, worst.x, worst.y, worst.channel
        );
        assert!(
            worst.z.abs() <= bar,
            "{name}: the {BLOCK}x{BLOCK} block at pixel ({}, {}) differs in channel {} by z = {:.2} \
             (bar {bar:.2} for {} blocks)",
            worst.x,
            worst.y,
            worst.channel,
            worst.z,
            worst.blocks
        );
    }
}

/// Side in pixels of the blocks [`worst_block`] compares.
const BLOCK: usize = 8;
/// Relative allowance of a block's difference on top of its noise ([`worst_block`]): where both images
/// are almost noiseless (an emitter or the environment seen directly), rounding and the spectral
/// conversions' few tenths of a per cent must not count as a difference.
const BLOCK_ALLOWANCE: f64 = 0.005;
/// Family-wise false-alarm rate of the block test, Šidák-corrected over blocks and channels.
const BLOCK_ALPHA: f64 = 1e-3;

/// The most different block of a comparison.
struct WorstBlock {
    /// `Σ(p − r) / sqrt(Σ(var_p + var_r) + (BLOCK_ALLOWANCE · Σ|r|)²)` over the block's pixels.
    z: f64,
    /// Block's first pixel column and row, and the channel.
    x: usize,
    y: usize,
    channel: usize,
    /// How many block-channel pairs were tested.
    blocks: usize,
}

/// Every `BLOCK × BLOCK` block (whole blocks only) and channel: the difference of the block sums over
/// their noise, both images' variances of the mean summed (independent pixels, independent renders).
/// A whole-image relMAE averages a bias confined to one object away; this finds it.
///
/// prism's own variance estimate misses what its few samples did not find (a rare bright path: a
/// block of 32-spp pixels that all missed it reads as noiseless and black), so each pixel's is taken
/// as at least the reference's, scaled to prism's sample count (`reference_per_prism_sample`, the
/// ratio of the two renders' samples per pixel: both estimate the same integral).
fn worst_block(
    (test, test_variance): (&LinearImage, &LinearImage),
    (reference, reference_variance): (&LinearImage, &LinearImage),
    reference_per_prism_sample: f64,
) -> WorstBlock {
    let mut worst = WorstBlock {
        z: 0.0,
        x: 0,
        y: 0,
        channel: 0,
        blocks: 0,
    };
    for y0 in (0..test.height / BLOCK).map(|b| b * BLOCK) {
        for x0 in (0..test.width / BLOCK).map(|b| b * BLOCK) {
            for channel in 0..3 {
                let (mut difference, mut variance, mut magnitude) = (0.0f64, 0.0f64, 0.0f64);
                for y in y0..y0 + BLOCK {
                    for x in x0..x0 + BLOCK {
                        let i = y * test.width + x;
                        let (p, r) = (test.pixels[i][channel], reference.pixels[i][channel]);
                        difference += f64::from(p) - f64::from(r);
                        magnitude += f64::from(r.abs());
                        let reference_part =
                            f64::from(reference_variance.pixels[i][channel].max(0.0));
                        let test_part = f64::from(test_variance.pixels[i][channel].max(0.0))
                            .max(reference_part * reference_per_prism_sample);
                        variance += test_part + reference_part;
                    }
                }
                let spread = (variance + (BLOCK_ALLOWANCE * magnitude).powi(2)).sqrt();
                let z = if spread > 0.0 {
                    difference / spread
                } else {
                    0.0
                };
                worst.blocks += 1;
                if z.abs() > worst.z.abs() {
                    (worst.z, worst.x, worst.y, worst.channel) = (z, x0, y0, channel);
                }
            }
        }
    }
    worst
}

/// The two-sided normal quantile that `blocks` independent tests may all stay within with probability
/// `1 − BLOCK_ALPHA` (Šidák): `z` with `2·Q(z) = 1 − (1 − α)^(1/blocks)`, found by bisection.
fn block_bar(blocks: usize) -> f64 {
    let per_test = 1.0 - (1.0 - BLOCK_ALPHA).powf(1.0 / blocks.max(1) as f64);
    let (mut low, mut high) = (0.0f64, 40.0f64);
    for _ in 0..100 {
        let middle = 0.5 * (low + high);
        if two_sided_tail(middle) > per_test {
            low = middle;
        } else {
            high = middle;
        }
    }
    high
}

/// `P(|Z| > z)` for a standard normal `Z`: `erfc(z/√2)`, with erfc from Numerical Recipes' Chebyshev
/// fit (`erfcc`, fractional error below 1.2·10⁻⁷ everywhere).
fn two_sided_tail(z: f64) -> f64 {
    let x = z / std::f64::consts::SQRT_2;
    let t = 1.0 / (1.0 + 0.5 * x.abs());
    let polynomial = -x * x - 1.265_512_23
        + t * (1.000_023_68
            + t * (0.374_091_96
                + t * (0.096_784_18
                    + t * (-0.186_288_06
                        + t * (0.278_868_07
                            + t * (-1.135_203_98
                                + t * (1.488_515_87 + t * (-0.822_152_23 + t * 0.170_872_77))))))));
    let erfc = t * polynomial.exp();
    if x >= 0.0 { erfc } else { 2.0 - erfc }
}

#[test]
fn the_block_bar_is_the_sidak_normal_quantile() {
    // One test at α = 10⁻³: the familiar two-sided 3.29; the tail function at 1.96 is 5 %.
    assert!((block_bar(1) - 3.2905).abs() < 1e-3, "{}", block_bar(1));
    assert!((two_sided_tail(1.959_964) - 0.05).abs() < 1e-6);
    // More blocks raise the bar, slowly.
    assert!(
        block_bar(3000) > 4.8 && block_bar(3000) < 5.2,
        "{}",
        block_bar(3000)
    );
}
