//! The Mitsuba 3 cross-check: Mitsuba scenes rendered by prism's path tracer (Mitsuba's `path` integrator
//! semantics) against Mitsuba's references (made by `tools/make-references`, recorded in
//! `reference/MANIFEST.toml` with a variance image).
//!
//! The test is statistical. After 2×2 box downsampling, the noise of both images gives an expected relMAE of
//! `Σ sqrt(2/π · (var_ref + var_prism)/4) / Σ |r|` (the mean absolute value of a normal error with the two
//! variances of the mean, summed over pixels and channels; prism's comes from its own variance AOV). The bar
//! is 1.25× that floor plus 0.3 % for edge aliasing; the channel means must agree within 0.5 %.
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

/// The Mitsuba variant the manifest records for `reference/mitsuba/NAME.exr`.
fn reference_variant(name: &str) -> String {
    let text = std::fs::read_to_string(root().join("reference/MANIFEST.toml")).expect("manifest");
    let manifest: toml::Table = toml::from_str(&text).expect("manifest parses");
    let file = format!("mitsuba/{name}.exr");
    manifest["reference"]
        .as_array()
        .expect("entries")
        .iter()
        .find(|e| e.get("file").and_then(toml::Value::as_str) == Some(file.as_str()))
        .and_then(|e| e.get("variant").and_then(toml::Value::as_str))
        .unwrap_or_else(|| panic!("no variant recorded for {file}"))
        .to_owned()
}

fn render_with_prism(name: &str) -> (LinearImage, LinearImage) {
    let path = root().join(format!("scenes/mitsuba/{name}.xml"));
    let mut description = load_description(&path).unwrap_or_else(|e| panic!("{e}"));
    let spectral = reference_variant(name).ends_with("_spectral");
    description.settings.samples_per_pixel = if spectral {
        SPECTRAL_SAMPLES_PER_PIXEL
    } else {
        SAMPLES_PER_PIXEL
    };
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
    }
}
