//! The POV-Ray cross-check: every POV-Ray reference recorded in `reference/MANIFEST.toml` (rendered by
//! POV-Ray 3.7 itself with `tools/make-references`) is rendered by prism from the same `.pov` file and
//! compared after 2×2 box downsampling. The bar is relMAE ≤ 2 % per scene, and every 8×8 block's sum
//! within 10 % of POV-Ray's (edges' aliasing largely cancels in a block's sum; a highlight or shadow
//! rendered wrongly in one place does not); docs/validation.md lists the measured figures.

use std::path::{Path, PathBuf};

use prism::accel::Traversal;
use prism::compare::{CompareOptions, compare};
use prism::integrators::Integrator;
use prism::output::exr_read::{LinearImage, read_rgba};
use prism::radiance::Rgb;
use prism::render::{RenderOptions, render};
use prism::scene::{build::build, load_description};

/// Samples per pixel for prism's side: enough that sampling noise at the edges stays well below the bar.
const SAMPLES_PER_PIXEL: u32 = 36;
/// The bar.
const MAX_RELATIVE_MEAN_ABSOLUTE_ERROR: f64 = 0.02;
/// Side of the blocks compared, in pixels.
const BLOCK: usize = 8;
/// Bar of a block's relative difference, `|Σt − Σr| / max(|Σr|, 0.02 · BLOCK²)` per channel (the floor
/// keeps dark blocks from dividing by nearly nothing). Measured 2026-12-25: at most 6.4 % (adc-bailout),
/// 5.2 % (whitted) and 4.7 % (fresnel), the others below 2.6 %; the three are the same column of pixels
/// left of the image centre, where a checker edge lies exactly on the pixel boundary (world x = 0):
/// POV-Ray's grid of pixel-corner samples puts samples on that line, which the checker assigns to the
/// other colour, so its pixels there hold ~3 % of it (0.076 against 0.053 in whitted's blue); prism's
/// samples fall inside the pixel, as a box filter means (the same at 256 spp).
const MAX_BLOCK_RELATIVE_DIFFERENCE: f64 = 0.10;

/// The largest block difference of `test` against `reference` ([`MAX_BLOCK_RELATIVE_DIFFERENCE`]'s
/// measure), with the block's first pixel and the channel.
fn worst_block(test: &LinearImage, reference: &LinearImage) -> (f64, usize, usize, usize) {
    let mut worst = (0.0f64, 0, 0, 0);
    for y0 in (0..reference.height / BLOCK).map(|b| b * BLOCK) {
        for x0 in (0..reference.width / BLOCK).map(|b| b * BLOCK) {
            for channel in 0..3 {
                let (mut t, mut r) = (0.0f64, 0.0f64);
                for y in y0..y0 + BLOCK {
                    for x in x0..x0 + BLOCK {
                        let i = y * reference.width + x;
                        t += f64::from(test.pixels[i][channel]);
                        r += f64::from(reference.pixels[i][channel]);
                    }
                }
                let difference = (t - r) / r.abs().max(0.02 * (BLOCK * BLOCK) as f64);
                if difference.abs() > worst.0.abs() {
                    worst = (difference, x0, y0, channel);
                }
            }
        }
    }
    worst
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// `(scene, reference)` of every POV-Ray entry in the manifest.
fn povray_references() -> Vec<(PathBuf, PathBuf)> {
    let text = std::fs::read_to_string(root().join("reference/MANIFEST.toml")).expect("manifest");
    let manifest: toml::Table = toml::from_str(&text).expect("manifest parses");
    let entries = manifest
        .get("reference")
        .and_then(toml::Value::as_array)
        .expect("[[reference]] entries");
    entries
        .iter()
        .filter(|e| e.get("renderer").and_then(toml::Value::as_str) == Some("POV-Ray"))
        .map(|e| {
            let field = |name: &str| {
                e.get(name)
                    .and_then(toml::Value::as_str)
                    .unwrap_or_else(|| panic!("{name} in {e}"))
            };
            (
                root().join(field("scene")),
                root().join("reference").join(field("file")),
            )
        })
        .collect()
}

fn render_with_prism(scene: &Path, width: usize, height: usize) -> LinearImage {
    let mut description = load_description(scene).unwrap_or_else(|e| panic!("{e}"));
    description.settings.width = width as u32;
    description.settings.height = height as u32;
    description.settings.samples_per_pixel = SAMPLES_PER_PIXEL;
    let scene = build(&description, Traversal::Bvh).expect("builds");
    let integrator = Integrator::for_scene(&scene);
    let options = RenderOptions {
        threads: None,
        progress: false,
        cancel: None,
        aovs: prism::film::aov_selection::AovSelection::ALL,
    };
    let result = render::<Rgb>(&scene, &integrator, &options).expect("renders");
    assert_eq!(result.stats.non_finite_samples, 0);
    let fb = result.framebuffer;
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
fn every_povray_reference_scene_matches_povray() {
    let references = povray_references();
    assert!(
        references.len() >= 12,
        "the issue asks for at least 12 reference scenes, found {}",
        references.len()
    );
    let mut failures = Vec::new();
    for (scene, reference_path) in &references {
        let reference = read_rgba(reference_path).unwrap_or_else(|e| panic!("{e}"));
        let test = render_with_prism(scene, reference.width, reference.height);
        let options = CompareOptions {
            downsample: 2,
            ..CompareOptions::default()
        };
        let comparison = compare(&test, &reference, &options).expect("comparable");
        let relmae = comparison.relative_mean_absolute_error;
        let (block, x, y, channel) = worst_block(&test, &reference);
        eprintln!(
            "{:<24} relMAE {relmae:.5}, worst {BLOCK}x{BLOCK} block {block:+.4} at ({x}, {y}) channel {channel}",
            scene
                .file_name()
                .map_or_else(String::new, |n| n.to_string_lossy().into_owned())
        );
        if !(relmae <= MAX_RELATIVE_MEAN_ABSOLUTE_ERROR) {
            failures.push(format!("{}: relMAE {relmae}", scene.display()));
        }
        if !(block.abs() <= MAX_BLOCK_RELATIVE_DIFFERENCE) {
            failures.push(format!(
                "{}: the block at ({x}, {y}) differs by {block:+.4} in channel {channel}",
                scene.display()
            ));
        }
    }
    assert!(
        failures.is_empty(),
        "over the 2 % relMAE or the 10 % block bar: {failures:?}"
    );
}
