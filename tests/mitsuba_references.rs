//! The Mitsuba 3 cross-check for what prism renders today: scenes whose Mitsuba reference (made by
//! `tools/make-references`, recorded in `reference/MANIFEST.toml` with a variance image) prism's ray tree
//! computes exactly: `ray-tree-exact.xml` (delta lights, one diffuse plane, mirror, copper and glass,
//! Mitsuba's `max_depth` 3) and `shapes.xml` (every shape type under delta lights, direct lighting only).
//! The other Mitsuba scenes need the path tracer and are only checked to parse (`src/scene/mitsuba/tests.rs`).
//!
//! The test is statistical. After 2×2 box downsampling, the reference's own noise alone gives an expected
//! relMAE of `Σ sqrt(2/π · var/4) / Σ |r|` (the mean absolute value of a normal error with the reference's
//! variance of the mean, summed over pixels and channels). The bar is that noise floor, plus prism's own
//! sampling noise at the edges, bounded by 0.5 %.

use std::path::PathBuf;

use prism::accel::Traversal;
use prism::compare::{CompareOptions, compare, downsample};
use prism::integrators::Integrator;
use prism::output::exr_read::{LinearImage, read_rgba};
use prism::radiance::Rgb;
use prism::render::{RenderOptions, render};
use prism::scene::{build::build, load_description};

/// The Mitsuba scenes prism's ray tree renders exactly.
const RAY_TREE_EXACT: &[&str] = &["ray-tree-exact", "shapes"];
/// Samples per pixel for prism's side.
const SAMPLES_PER_PIXEL: u32 = 16;
/// Allowance for prism's own pixel-sampling noise at edges, on top of the reference's noise floor.
const ALLOWANCE: f64 = 0.005;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn render_with_prism(name: &str) -> LinearImage {
    let path = root().join(format!("scenes/mitsuba/{name}.xml"));
    let mut description = load_description(&path).unwrap_or_else(|e| panic!("{e}"));
    description.settings.samples_per_pixel = SAMPLES_PER_PIXEL;
    let scene = build(&description, Traversal::Bvh).expect("builds");
    let integrator = Integrator::for_scene(&scene);
    let options = RenderOptions {
        threads: None,
        progress: false,
        cancel: None,
    };
    let result = render::<Rgb>(&scene, &integrator, &options).expect("renders");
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
    LinearImage {
        width,
        height,
        pixels,
    }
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
fn prisms_ray_tree_matches_mitsuba_where_it_is_exact() {
    let options = CompareOptions {
        downsample: 2,
        ..CompareOptions::default()
    };
    for name in RAY_TREE_EXACT {
        let reference =
            read_rgba(&root().join(format!("reference/mitsuba/{name}.exr"))).expect("reference");
        let variance = read_rgba(&root().join(format!("reference/mitsuba/{name}.variance.exr")))
            .expect("variance");
        let test = render_with_prism(name);
        let comparison = compare(&test, &reference, &options).expect("comparable");
        let small_variance = downsample(&variance, 2).expect("downsamples");
        let small_reference = downsample(&reference, 2).expect("downsamples");
        let (mut noise, mut total) = (0.0f64, 0.0f64);
        for (v, r) in small_variance.pixels.iter().zip(&small_reference.pixels) {
            for c in 0..3 {
                // Downsampling averages 4 independent pixels: the variance of the block mean is var/4.
                noise += (2.0 / std::f64::consts::PI * f64::from(v[c].max(0.0)) / 4.0).sqrt();
                total += f64::from(r[c].abs());
            }
        }
        let floor = noise / total;
        let relmae = comparison.relative_mean_absolute_error;
        eprintln!("{name:<20} relMAE {relmae:.5}, reference noise floor {floor:.5}");
        assert!(
            relmae <= floor + ALLOWANCE,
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
