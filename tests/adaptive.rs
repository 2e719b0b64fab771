//! Adaptive sampling (`prism render --target-error E`, `prism::adaptive`): flat regions stop at the minimum,
//! images do not depend on the thread count, the EXR carries the AOVs and attributes, bad values are
//! refused, and at equal measured error adaptive sampling takes fewer samples than uniform sampling on a
//! scene whose noise is uneven.

mod common;

use std::path::Path;

use common::{prism, render_to, scratch};

use prism::accel::Traversal;
use prism::adaptive::{AdaptiveSummary, ROUND_SAMPLES};
use prism::compare::{CompareOptions, compare};
use prism::integrators::Integrator;
use prism::output::exr_read::LinearImage;
use prism::radiance::Rgb;
use prism::render::{RenderOptions, RenderResult, render};
use prism::scene::{SceneDescription, build::build, load_description};

/// A sphere lit by a directional light over a black background, rendered by the ray tree: the background
/// is exactly constant, only the silhouette and the terminator vary inside a pixel.
const SPHERE_SCENE: &str = r#"
[camera]
position = [0.0, 0.0, 5.0]
look_at = [0.0, 0.0, 0.0]
fov = 30.0
width = 32
height = 32

[render]
spp = 4
max_depth = 1
integrator = "whitted"

[material.grey.lambertian]
albedo = { color = 0.5 }

[[sphere]]
center = [0.0, 0.0, 0.0]
radius = 0.8
material = "grey"

[[directional_light]]
direction = [-0.3, -0.4, -1.0]
intensity = 2.0
"#;

/// A path-traced floor under a small spherical area light with a box casting a soft shadow, and black sky
/// above the horizon: noise is high in the penumbra, moderate on the lit floor and absent in the sky.
const UNEVEN_NOISE_SCENE: &str = r#"
[camera]
position = [0.0, 1.2, 5.0]
look_at = [0.0, 0.7, 0.0]
fov = 40.0
width = 40
height = 30

[render]
spp = 16
max_depth = 3
integrator = "path"

[material.floor.lambertian]
albedo = { color = 0.6 }

[material.black.lambertian]
albedo = { color = 0.0 }

[[plane]]
normal = [0.0, 1.0, 0.0]
material = "floor"

[[box]]
min = [-0.5, 0.0, -0.5]
max = [0.5, 1.0, 0.5]
material = "floor"

[[sphere]]
center = [1.5, 2.5, 0.5]
radius = 0.3
material = "black"
emission = [20.0, 20.0, 20.0]
"#;

fn description(text: &str, name: &str) -> SceneDescription {
    let dir = scratch(name);
    let path = dir.join(name);
    std::fs::write(&path, text).expect("scene written");
    load_description(&path).expect("test scene loads")
}

fn render_with(description: &SceneDescription, threads: usize) -> RenderResult {
    let scene = build(description, Traversal::Bvh).expect("scene builds");
    let integrator = Integrator::for_scene(&scene);
    let options = RenderOptions {
        threads: Some(threads),
        progress: false,
        cancel: None,
        aovs: prism::film::aov_selection::AovSelection::ALL,
    };
    let result = render::<Rgb>(&scene, &integrator, &options).expect("render runs");
    assert!(result.stats.complete());
    result
}

fn adaptive(mut description: SceneDescription, target: f64, maximum: u32) -> SceneDescription {
    description.settings.target_error = Some(target);
    description.settings.samples_per_pixel = maximum;
    description
}

#[test]
fn flat_regions_stop_at_the_minimum_and_edges_take_more() {
    let description = adaptive(description(SPHERE_SCENE, "sphere.toml"), 0.02, 1024);
    let result = render_with(&description, 2);
    let fb = &result.framebuffer;
    let count = |x: usize, y: usize| fb.sample_counts[y * fb.width + x];
    // The corners see only the black background: no variance, one round.
    for (x, y) in [(0, 0), (31, 0), (0, 31), (31, 31), (2, 3)] {
        assert_eq!(count(x, y), ROUND_SAMPLES, "background pixel {x},{y}");
    }
    // Some pixel on the silhouette (the row through the centre, where the sphere's edge crosses it) needs
    // more than the minimum; none takes more than the maximum.
    let row: Vec<u32> = (0..32).map(|x| count(x, 16)).collect();
    assert!(row.iter().any(|&n| n > ROUND_SAMPLES), "row 16: {row:?}");
    assert!(fb.sample_counts.iter().all(|&n| n <= 1024));
    let summary = result.adaptive.expect("adaptive summary");
    // Every pixel reached the target before the maximum.
    assert_eq!(summary.pixels_at_maximum_above_target, 0, "{summary:?}");
    assert!(summary.maximum_error <= 0.02, "{summary:?}");
    assert_eq!(
        summary.samples_taken,
        fb.sample_counts.iter().map(|&n| u64::from(n)).sum::<u64>()
    );
    assert!(summary.samples_taken < summary.uniform_samples() / 10);
}

#[test]
fn every_pixel_takes_the_minimum_or_the_maximum_at_the_extremes() {
    let base = description(UNEVEN_NOISE_SCENE, "extremes.toml");
    let loose = render_with(&adaptive(base.clone(), 1e3, 64), 2);
    assert!(
        loose
            .framebuffer
            .sample_counts
            .iter()
            .all(|&n| n == ROUND_SAMPLES)
    );
    // A target no noisy pixel can reach: the noisy ones run to the maximum (a maximum of 40 is two full
    // rounds and a complete set of 8).
    let strict = render_with(&adaptive(base, 1e-9, 40), 2);
    let counts = &strict.framebuffer.sample_counts;
    assert!(counts.iter().all(|&n| n == ROUND_SAMPLES || n == 40));
    assert!(counts.iter().filter(|&&n| n == 40).count() > counts.len() / 2);
    let summary = strict.adaptive.expect("summary");
    assert_eq!(
        summary.pixels_at_maximum_above_target,
        counts.iter().filter(|&&n| n == 40).count() as u64
    );
}

#[test]
fn adaptive_images_are_identical_for_one_and_two_threads() {
    let description = adaptive(description(UNEVEN_NOISE_SCENE, "threads.toml"), 0.05, 256);
    let one = render_with(&description, 1);
    let two = render_with(&description, 2);
    assert_eq!(one.framebuffer, two.framebuffer);
    assert_eq!(one.adaptive, two.adaptive);
    // The counts really vary, so the decision was exercised.
    let counts = &one.framebuffer.sample_counts;
    assert!(counts.iter().min() < counts.iter().max());
}

fn linear_image(result: &RenderResult) -> LinearImage {
    let fb = &result.framebuffer;
    LinearImage {
        width: fb.width,
        height: fb.height,
        pixels: (0..fb.width * fb.height)
            .map(|i| [fb.red[i], fb.green[i], fb.blue[i], 1.0])
            .collect(),
    }
}

/// At equal measured error, against a 4096-spp render with another seed: the uniform render given at
/// least the adaptive render's samples (its mean spp, rounded up) is worse both in relMSE and, by far, in
/// the 99th percentile of the pixels' own relMSE, which the per-pixel target bounds. (The sky is black and
/// noiseless; the penumbra is noisy: the noise is uneven, which is where adaptive sampling pays.)
#[test]
fn at_equal_measured_error_adaptive_takes_fewer_samples_than_uniform() {
    let base = description(UNEVEN_NOISE_SCENE, "equal-error.toml");
    let mut reference_description = base.clone();
    reference_description.settings.samples_per_pixel = 4096;
    reference_description.settings.seed = 99;
    let reference = linear_image(&render_with(&reference_description, 2));
    let measure = |result: &RenderResult| {
        compare(
            &linear_image(result),
            &reference,
            &CompareOptions::default(),
        )
        .expect("same size")
    };

    let adaptive_result = render_with(&adaptive(base.clone(), 0.03, 1024), 2);
    let summary: AdaptiveSummary = adaptive_result.adaptive.clone().expect("summary");
    let adaptive_error = measure(&adaptive_result);

    let mut uniform = base;
    uniform.settings.samples_per_pixel = summary.mean_samples_per_pixel().ceil() as u32;
    let uniform_samples = u64::from(uniform.settings.samples_per_pixel)
        * u64::from(uniform.settings.width * uniform.settings.height);
    assert!(uniform_samples >= summary.samples_taken);
    let uniform_error = measure(&render_with(&uniform, 2));
    let describe = format!(
        "adaptive {} samples: relMSE {}, p99 {}; uniform {} spp ({uniform_samples} samples): relMSE {}, p99 {}",
        summary.samples_taken,
        adaptive_error.relative_mean_square_error,
        adaptive_error.pixel_relative_mse_percentile_99,
        uniform.settings.samples_per_pixel,
        uniform_error.relative_mean_square_error,
        uniform_error.pixel_relative_mse_percentile_99
    );
    assert!(
        uniform_error.relative_mean_square_error > adaptive_error.relative_mean_square_error,
        "{describe}"
    );
    assert!(
        uniform_error.pixel_relative_mse_percentile_99
            > 1.5 * adaptive_error.pixel_relative_mse_percentile_99,
        "{describe}"
    );
}

fn attributes(path: &Path) -> exr::meta::header::LayerAttributes {
    let image = exr::prelude::read_all_flat_layers_from_file(path).expect("EXR reads");
    image.layer_data[0].attributes.clone()
}

#[test]
fn target_error_output_has_the_aovs_and_attributes() {
    use exr::meta::attribute::{AttributeValue, Text};
    use exr::prelude::FlatSamples;

    let dir = scratch("cli");
    let scene = dir.join("cli.toml");
    std::fs::write(&scene, SPHERE_SCENE).expect("scene written");
    let output = dir.join("cli.exr");
    let run = render_to(
        &scene,
        &output,
        &["--target-error", "0.02", "--spp", "1024", "--threads", "2"],
    );
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(run.status.success(), "{stderr}");
    assert!(stderr.contains("adaptive: target error 0.02"), "{stderr}");
    assert!(stderr.contains("% of uniform 1024 spp"), "{stderr}");

    let image = exr::prelude::read_all_flat_layers_from_file(&output).expect("EXR reads");
    let layer = &image.layer_data[0];
    let names: Vec<String> = layer
        .channel_data
        .list
        .iter()
        .map(|c| c.name.to_string())
        .collect();
    for name in ["variance.R", "variance.G", "variance.B", "samples.count"] {
        assert!(names.contains(&name.to_owned()), "{name} in {names:?}");
    }
    let samples = layer
        .channel_data
        .list
        .iter()
        .find(|c| c.name.to_string() == "samples.count")
        .expect("samples channel");
    let FlatSamples::U32(counts) = &samples.sample_data else {
        panic!("samples.count holds unsigned integers");
    };
    let total: u64 = counts.iter().map(|&n| u64::from(n)).sum();
    let attribute = |name: &str| layer.attributes.other.get(&Text::from(name)).cloned();
    assert_eq!(
        attribute("prismTargetError"),
        Some(AttributeValue::F64(0.02))
    );
    assert_eq!(
        attribute("prismSamplesTaken"),
        Some(AttributeValue::Text(Text::from(total.to_string().as_str())))
    );
    assert_eq!(
        attribute("prismSamplesUniform"),
        Some(AttributeValue::Text(Text::from(
            (32u64 * 32 * 1024).to_string().as_str()
        )))
    );
    assert_eq!(
        attribute("samplesPerPixel"),
        Some(AttributeValue::I32(1024))
    );
    for name in [
        "prismAchievedErrorMean",
        "prismAchievedErrorP99",
        "prismAchievedErrorMax",
        "prismPredictedRelMSE",
    ] {
        match attribute(name) {
            Some(AttributeValue::F64(value)) => assert!(value.is_finite() && value >= 0.0),
            other => panic!("{name}: {other:?}"),
        }
    }
    match attribute("prismAchievedErrorP99") {
        Some(AttributeValue::F64(value)) => assert!(value <= 0.02),
        other => panic!("{other:?}"),
    }

    // A uniform render has neither the channel nor the attributes.
    let uniform = dir.join("uniform.exr");
    let run = render_to(&scene, &uniform, &["--quiet"]);
    assert!(run.status.success());
    let attributes = attributes(&uniform);
    assert!(
        !attributes
            .other
            .contains_key(&Text::from("prismTargetError"))
    );
}

#[test]
fn bad_target_errors_are_refused() {
    let dir = scratch("bad");
    let scene = dir.join("bad.toml");
    std::fs::write(&scene, SPHERE_SCENE).expect("scene written");
    let output = dir.join("bad.exr");
    let scene = scene.to_str().expect("utf-8");
    let out = output.to_str().expect("utf-8");
    for (args, message) in [
        (vec!["--target-error", "0"], "--target-error must be"),
        (vec!["--target-error=-0.1"], "--target-error must be"),
        (vec!["--target-error", "NaN"], "--target-error must be"),
        (vec!["--target-error", "inf"], "--target-error must be"),
        (vec!["--target-error", "lots"], "invalid value"),
        (
            vec!["--target-error", "0.1", "--spp", "8"],
            "must be at least 16",
        ),
    ] {
        let mut all = vec!["render", scene, "-o", out, "--quiet"];
        all.extend(&args);
        let run = prism(&all);
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert!(!run.status.success(), "{args:?} accepted");
        assert!(stderr.contains(message), "{args:?}: {stderr}");
        assert!(!stderr.contains("panicked"), "{stderr}");
        assert!(!output.exists(), "{args:?} left an output");
    }
}
