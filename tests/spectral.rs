//! Spectral transport through the whole pipeline: a non-dispersive scene renders the same in RGB and
//! spectral mode within noise (the ray tree on scenes/whitted.toml, the path tracer on a Mitsuba scene), a
//! spectral white furnace is 1 everywhere, and `prism render --spectral on` records its mode in the EXR.

mod common;

use std::path::{Path, PathBuf};

use prism::accel::Traversal;
use prism::compare::{CompareOptions, Comparison, compare};
use prism::film::FrameBuffer;
use prism::output::exr_read::LinearImage;
use prism::radiance::spectral::blackbody::planck_radiance;
use prism::radiance::spectral::cie::{CIE_Y_INTEGRAL_NM, cie_xyz};
use prism::radiance_mode::RadianceMode;
use prism::scene::{SceneDescription, build::build, load_description};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn load(path: &Path, width: u32, height: u32, spp: u32) -> SceneDescription {
    let mut description = load_description(path).unwrap_or_else(|e| panic!("{e}"));
    description.settings.width = width;
    description.settings.height = height;
    description.settings.samples_per_pixel = spp;
    description
}

fn render(description: &SceneDescription, mode: RadianceMode) -> FrameBuffer {
    let scene = build(description, Traversal::Bvh).expect("scene builds");
    common::render_scene(&scene, mode)
}

fn image(fb: &FrameBuffer) -> LinearImage {
    let (width, height) = (fb.width, fb.height);
    LinearImage {
        width,
        height,
        pixels: (0..height)
            .flat_map(|y| (0..width).map(move |x| (x, y)))
            .map(|(x, y)| {
                let c = fb.radiance(x, y);
                [c.r, c.g, c.b, 1.0]
            })
            .collect(),
    }
}

/// Spectral against RGB after 4×4 box downsampling (the spectral image's colour noise averages out).
fn spectral_against_rgb(description: &SceneDescription) -> Comparison {
    let rgb = image(&render(description, RadianceMode::Rgb));
    let spectral = image(&render(description, RadianceMode::Spectral));
    let options = CompareOptions {
        downsample: 4,
        ..CompareOptions::default()
    };
    compare(&spectral, &rgb, &options).expect("comparable")
}

fn assert_same_within_noise(name: &str, comparison: &Comparison, max_relmae: f64, max_bias: f64) {
    eprintln!(
        "{name}: spectral vs RGB relMAE {:.4}, channel ratios {:?}",
        comparison.relative_mean_absolute_error, comparison.channel_mean_ratios
    );
    assert!(
        comparison.relative_mean_absolute_error < max_relmae,
        "{name}: relMAE {}",
        comparison.relative_mean_absolute_error
    );
    for ratio in comparison.channel_mean_ratios {
        let ratio = ratio.expect("the RGB image is not black");
        assert!(
            (ratio - 1.0).abs() < max_bias,
            "{name}: channel ratios {:?}",
            comparison.channel_mean_ratios
        );
    }
}

#[test]
fn the_whitted_scene_renders_the_same_in_rgb_and_spectral_mode() {
    // Single-bounce colours (the red checker, the blue plastic) round-trip through upsampling to ~1e-3;
    // what is left is the four-wavelength colour noise (measured: relMAE 0.017, ratios within 0.4 %).
    let description = load(&root().join("scenes/whitted.toml"), 96, 72, 16);
    let comparison = spectral_against_rgb(&description);
    assert_same_within_noise("whitted", &comparison, 0.03, 0.01);
}

#[test]
fn a_mitsuba_scene_through_the_path_tracer_renders_the_same_in_both_modes() {
    // The Cornell box's colour bleeding multiplies reflectance spectra, which differs slightly from
    // multiplying their RGB (measured: relMAE 0.022 against 0.016 between two RGB seeds, ratios 0.991 to
    // 0.995); the bar allows that physical difference, not a tint.
    let description = load(&root().join("scenes/mitsuba/cornell-box.xml"), 64, 64, 64);
    let comparison = spectral_against_rgb(&description);
    assert_same_within_noise("cornell-box", &comparison, 0.035, 0.015);
}

#[test]
fn the_spectral_white_furnace_is_one_everywhere() {
    // An albedo-1 diffuse sphere under a uniform white environment: every pixel, sphere or sky, is 1 in
    // every channel (white light is D65 spectrally and films as (1, 1, 1); a grey reflectance is flat).
    // A tint would show in the mean (measured: within 1.2e-3 of 1 in every channel).
    let directory = common::scratch("furnace");
    let path = directory.join("furnace.xml");
    std::fs::write(
        &path,
        r#"<scene version="3.0.0">
    <integrator type="path"><integer name="max_depth" value="-1"/></integrator>
    <sensor type="perspective">
        <float name="fov" value="30"/>
        <transform name="to_world"><lookat origin="0, 0, 5" target="0, 0, 0" up="0, 1, 0"/></transform>
        <sampler type="independent"><integer name="sample_count" value="64"/></sampler>
        <film type="hdrfilm">
            <integer name="width" value="32"/><integer name="height" value="32"/>
            <rfilter type="box"/>
        </film>
    </sensor>
    <emitter type="constant"><rgb name="radiance" value="1, 1, 1"/></emitter>
    <shape type="sphere">
        <float name="radius" value="1"/>
        <bsdf type="diffuse"><rgb name="reflectance" value="1, 1, 1"/></bsdf>
    </shape>
</scene>
"#,
    )
    .expect("scene written");
    let description = load(&path, 32, 32, 256);
    drop(directory);
    let fb = render(&description, RadianceMode::Spectral);
    let mut sum = [0.0f64; 3];
    let mut worst = 0.0f32;
    for y in 0..32 {
        for x in 0..32 {
            let c = fb.radiance(x, y);
            for (s, v) in sum.iter_mut().zip(c.to_array()) {
                *s += f64::from(v);
                worst = worst.max((v - 1.0).abs());
            }
        }
    }
    let mean = sum.map(|s| s / 1024.0);
    eprintln!("furnace: mean {mean:?}, worst pixel |L − 1| {worst}");
    for m in mean {
        assert!((m - 1.0).abs() < 2e-3, "mean {mean:?}");
    }
    // Each sample's four wavelengths estimate the colour with noise (measured worst pixel at 256 spp: 0.14).
    assert!(worst < 0.2, "a pixel is {worst} from 1");
}

/// CIE 1976 L*a*b* of the chromaticity of `xyz` relative to the D65 white (x, y) = (0.3127, 0.3290).
fn lab_of_chromaticity(xyz: [f64; 3]) -> [f64; 3] {
    let white = [0.3127 / 0.3290, 1.0, (1.0 - 0.3127 - 0.3290) / 0.3290];
    prism::radiance::spectral::cie::lab_of_chromaticity(xyz, white)
}

#[test]
fn a_blackbody_emitter_films_on_the_planckian_locus() {
    // A Mitsuba blackbody area emitter seen head-on, rendered in spectral mode through the whole pipeline
    // (importer → measured spectrum → emission at the hero wavelengths → film XYZ → Rec.709): its
    // chromaticity lies on the Planckian locus, ΔE*ab < 0.5 (issue 6), against published CIE 1931
    // locus chromaticities. Rec.709 → XYZ is the BT.709 matrix (D65 white).
    let directory = common::scratch("blackbody");
    let published = [(2700.0, 0.4599, 0.4106), (6500.0, 0.3135, 0.3237)];
    for (temperature_k, x_locus, y_locus) in published {
        let path = directory.join(format!("blackbody-{temperature_k}.xml"));
        std::fs::write(
            &path,
            format!(
                r#"<scene version="3.0.0">
    <integrator type="path"><integer name="max_depth" value="1"/></integrator>
    <sensor type="perspective">
        <float name="fov" value="10"/>
        <transform name="to_world"><lookat origin="0, 0, 5" target="0, 0, 0" up="0, 1, 0"/></transform>
        <sampler type="independent"><integer name="sample_count" value="64"/></sampler>
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/></film>
    </sensor>
    <shape type="rectangle">
        <transform name="to_world"><scale value="2"/></transform>
        <emitter type="area">
            <spectrum type="blackbody" name="radiance"><float name="temperature" value="{temperature_k}"/></spectrum>
        </emitter>
    </shape>
</scene>
"#
            ),
        )
        .expect("scene written");
        let description = load(&path, 8, 8, 4096);
        let fb = render(&description, RadianceMode::Spectral);
        let mut rgb = [0.0f64; 3];
        for y in 0..8 {
            for x in 0..8 {
                for (s, v) in rgb.iter_mut().zip(fb.radiance(x, y).to_array()) {
                    *s += f64::from(v) / 64.0;
                }
            }
        }
        let m = [
            [0.412_456_4, 0.357_576_1, 0.180_437_5],
            [0.212_672_9, 0.715_152_2, 0.072_175_0],
            [0.019_333_9, 0.119_192_0, 0.950_304_1],
        ];
        let xyz: [f64; 3] = std::array::from_fn(|r| (0..3).map(|c| m[r][c] * rgb[c]).sum());
        let total: f64 = xyz.iter().sum();
        let (x, y) = (xyz[0] / total, xyz[1] / total);
        let locus = [x_locus / y_locus, 1.0, (1.0 - x_locus - y_locus) / y_locus];
        let (a, b) = (lab_of_chromaticity(xyz), lab_of_chromaticity(locus));
        let delta_e =
            ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt();
        eprintln!(
            "{temperature_k} K emitter: xy ({x:.5}, {y:.5}), ΔE*ab to the locus {delta_e:.3}"
        );
        assert!(
            delta_e < 0.5,
            "{temperature_k} K: ΔE {delta_e}, xy ({x}, {y})"
        );
        // Absolute units survive: Y is ∫ Planck · ȳ / ∫ ȳ (about 1.6e2 at 2700 K, 4.2e4 at 6500 K), here by
        // the trapezoidal rule at 1 nm.
        let expected_y = (0..=470)
            .map(|i| {
                let w = 360.0 + i as f32;
                let weight = if i == 0 || i == 470 { 0.5 } else { 1.0 };
                weight * f64::from(planck_radiance(w, temperature_k as f32) * cie_xyz(w)[1])
            })
            .sum::<f64>()
            / f64::from(CIE_Y_INTEGRAL_NM);
        eprintln!("  Y {:.1} (expected {expected_y:.1})", xyz[1]);
        assert!((xyz[1] / expected_y - 1.0).abs() < 0.01, "Y {}", xyz[1]);
    }
}

#[test]
fn the_exr_records_the_radiance_mode() {
    let directory = common::scratch("mode");
    for (flag, name) in [("on", "spectral"), ("off", "rgb")] {
        let output = directory.join(format!("{flag}.exr"));
        let status = std::process::Command::new(env!("CARGO_BIN_EXE_prism"))
            .args([
                "render", "--quiet", "--width", "16", "--height", "12", "--spp", "1",
            ])
            .arg(root().join("scenes/whitted.toml"))
            .args(["--spectral", flag, "-o"])
            .arg(&output)
            .status()
            .expect("prism runs");
        assert!(status.success());
        let bytes = std::fs::read(&output).expect("EXR written");
        let attribute = b"prismRadianceMode";
        let at = bytes
            .windows(attribute.len())
            .position(|w| w == attribute)
            .expect("the attribute is written");
        // name\0 type\0 size (i32) value: the value follows within a few dozen bytes.
        let tail = &bytes[at..(at + 64).min(bytes.len())];
        assert!(
            tail.windows(name.len()).any(|w| w == name.as_bytes()),
            "--spectral {flag}: {:?}",
            String::from_utf8_lossy(tail)
        );
    }
}

/// A white plane under one point light whose `spectrum` is given by shape (TOML), in a scratch directory
/// removed when the returned file is dropped.
fn lit_plane(spectrum: &str) -> common::ScratchFile {
    let name: String = spectrum
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
        .collect();
    scene_file(
        "light-spectrum",
        &format!("{name}.toml"),
        &format!(
            r#"
[camera]
position = [0, 0, 3]
look_at = [0, 0, 0]
fov = 20
width = 16
height = 16
[render]
spp = 64
[material.white.lambertian]
albedo = {{ color = 0.8 }}
[[plane]]
normal = [0, 0, 1]
material = "white"
[[point_light]]
position = [0, 0, 2]
{spectrum}
intensity = 4
"#
        ),
    )
}

/// `text` written as `file` in a fresh scratch directory for `directory`, removed when the returned file
/// is dropped.
fn scene_file(directory: &str, file: &str, text: &str) -> common::ScratchFile {
    let path = common::scratch(directory).file(file);
    std::fs::write(&path, text).expect("scene written");
    path
}

#[test]
fn light_spectra_by_shape_render_their_colour_in_both_modes_at_the_same_luminance() {
    let mut means = Vec::new();
    for spectrum in [
        r#"spectrum = { blackbody = 2700 }"#,
        r#"spectrum = "A""#,
        r#"spectrum = "D65""#,
        r#"spectrum = { tabulated = [[400, 0.2], [550, 1.0], [700, 0.2]] }"#,
    ] {
        let path = lit_plane(spectrum);
        let description = load(&path, 16, 16, 64);
        let scene = build(&description, Traversal::Bvh).expect("builds");
        let plan = prism::plan::Plan::for_scene(&scene);
        assert_eq!(
            RadianceMode::planned(&plan),
            RadianceMode::Spectral,
            "{spectrum}"
        );
        let rgb = render(&description, RadianceMode::Rgb);
        let spectral = render(&description, RadianceMode::Spectral);
        let mean = |fb: &FrameBuffer| {
            let mut sum = [0.0f64; 3];
            for y in 0..fb.height {
                for x in 0..fb.width {
                    for (s, c) in sum.iter_mut().zip(fb.radiance(x, y).to_array()) {
                        *s += f64::from(c);
                    }
                }
            }
            sum.map(|s| s / (fb.width * fb.height) as f64)
        };
        let (a, b) = (mean(&rgb), mean(&spectral));
        for (x, y) in a.iter().zip(b) {
            assert!(
                (x - y).abs() < 0.01 * a[1].max(1e-6) + 0.01 * x.abs(),
                "{spectrum}: {a:?} vs {b:?}"
            );
        }
        means.push(a);
    }
    // Unit luminance: every spectrum lights the plane equally brightly (Rec.709 Y).
    let luminance = |c: &[f64; 3]| 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
    for m in &means {
        assert!(
            (luminance(m) / luminance(&means[2]) - 1.0).abs() < 0.01,
            "{means:?}"
        );
    }
    // 2700 K and A are warm, D65 neutral.
    assert!(means[0][0] > 1.5 * means[0][2] && means[1][0] > 1.5 * means[1][2]);
    assert!((means[2][0] / means[2][2] - 1.0).abs() < 0.01);
}

#[test]
fn a_light_takes_a_colour_or_a_spectrum_not_both() {
    for (spectrum, expected) in [
        (
            "color = [1, 1, 1]\nspectrum = \"A\"",
            "either color or spectrum",
        ),
        ("spectrum = \"F11\"", "unknown spectrum"),
        (
            "spectrum = { tabulated = [[500, 1.0]] }",
            "bad tabulated spectrum",
        ),
    ] {
        let path = lit_plane(spectrum);
        match load_description(&path) {
            Err(error) => {
                let message = error.to_string();
                assert!(message.contains(expected), "{spectrum}: {message}");
                assert!(message.contains(".toml:"), "{message}");
            }
            Ok(_) => panic!("{spectrum}: accepted"),
        }
    }
}

#[test]
fn spectral_channels_hold_the_spectrum_the_colour_channels_summarise() {
    use exr::prelude::*;
    let scene = lit_plane(r#"spectrum = "D65""#);
    let out = scene.with_file_name("spectral-channels.exr");
    let status = std::process::Command::new(env!("CARGO_BIN_EXE_prism"))
        .args(["render", scene.to_str().expect("utf-8"), "-o"])
        .arg(&out)
        .args(["--spectral-channels", "47", "--spp", "256", "--quiet"])
        .status()
        .expect("prism runs");
    assert!(status.success());
    let image = read()
        .no_deep_data()
        .largest_resolution_level()
        .all_channels()
        .all_layers()
        .all_attributes()
        .from_file(&out)
        .expect("readable EXR");
    let layer = &image.layer_data[0];
    let mean_of = |name: &str| -> f64 {
        let channel = layer
            .channel_data
            .list
            .iter()
            .find(|c| c.name.to_string() == name)
            .unwrap_or_else(|| panic!("channel {name}"));
        let values: Vec<f32> = channel.sample_data.values_as_f32().collect();
        values.iter().map(|&v| f64::from(v)).sum::<f64>() / values.len() as f64
    };
    // 47 bins of 10 nm over 360–830 nm, named after the OpenEXR spectral layout.
    let names: Vec<String> = (0..47)
        .map(|k| format!("S0.{},000000nm", 365 + 10 * k))
        .collect();
    let bins: Vec<f64> = names.iter().map(|n| mean_of(n)).collect();
    assert_eq!(
        layer
            .attributes
            .other
            .get(&exr::meta::attribute::Text::from("spectralLayoutVersion")),
        Some(&exr::meta::attribute::AttributeValue::Text(
            exr::meta::attribute::Text::from("1.0")
        ))
    );
    // The bins integrate against ȳ to the luminance of the colour channels.
    let y_from_bins: f64 = bins
        .iter()
        .enumerate()
        .map(|(k, b)| b * f64::from(cie_xyz(365.0 + 10.0 * k as f32)[1]) * 10.0)
        .sum::<f64>()
        / f64::from(CIE_Y_INTEGRAL_NM);
    let (r, g, b) = (mean_of("R"), mean_of("G"), mean_of("B"));
    let y_from_rgb = 0.2126 * r + 0.7152 * g + 0.0722 * b;
    assert!(
        (y_from_bins / y_from_rgb - 1.0).abs() < 0.03,
        "{y_from_bins} vs {y_from_rgb}"
    );
    // Their shape is D65's: relative to 555 nm, at 455 and 655 nm.
    let d65 = prism::radiance::spectral::cie::d65;
    for (k, nm) in [(9usize, 455.0f32), (29, 655.0)] {
        let measured = bins[k] / bins[19];
        let expected = f64::from(d65(nm) / d65(555.0));
        assert!(
            (measured / expected - 1.0).abs() < 0.06,
            "{nm} nm: {measured} vs {expected}"
        );
    }
    // RGB cannot hold a spectrum.
    let refused = std::process::Command::new(env!("CARGO_BIN_EXE_prism"))
        .args(["render", scene.to_str().expect("utf-8"), "-o"])
        .arg(scene.with_file_name("refused.exr"))
        .args(["--spectral-channels", "8", "--spectral", "off", "--quiet"])
        .output()
        .expect("prism runs");
    assert!(!refused.status.success());
    assert!(String::from_utf8_lossy(&refused.stderr).contains("needs spectral radiance"));
    assert!(!scene.with_file_name("refused.exr").exists());
}

/// A coloured plane under one coloured point light 2 units above it, with inverse-square attenuation
/// scaled by `quadratic`, in a scratch directory removed when the returned file is dropped.
fn coloured_plane_under_a_falling_off_light(quadratic: f32) -> common::ScratchFile {
    scene_file(
        "light-falloff",
        &format!("falloff-{quadratic}.toml"),
        &format!(
            r#"
[camera]
position = [0, 0, 3]
look_at = [0, 0, 0]
fov = 40
width = 12
height = 12
[render]
spp = 4
[material.orange.lambertian]
albedo = {{ color = [0.7, 0.35, 0.1] }}
[[plane]]
normal = [0, 0, 1]
material = "orange"
[[point_light]]
position = [0, 0, 2]
color = [0.9, 0.5, 0.2]
intensity = 1
attenuation = [0, 0, {quadratic}]
"#
        ),
    )
}

#[test]
fn a_light_s_spectrum_keeps_its_shape_as_it_falls_off() {
    // The light's colour is upsampled and then attenuated: four times the falloff is a quarter of the
    // light at every wavelength, so the spectral image is a quarter, pixel by pixel (the same seed draws
    // the same wavelengths). Upsampling the attenuated colour instead fits a dimmer colour, whose
    // spectrum has another shape: against the plane's coloured reflectance it films differently.
    let near = coloured_plane_under_a_falling_off_light(1.0);
    let far = coloured_plane_under_a_falling_off_light(4.0);
    let near = render(&load(&near, 12, 12, 4), RadianceMode::Spectral);
    let far = render(&load(&far, 12, 12, 4), RadianceMode::Spectral);
    let mut compared = 0;
    for y in 0..12 {
        for x in 0..12 {
            let (a, b) = (near.radiance(x, y), far.radiance(x, y));
            for (a, b) in [(a.r, b.r), (a.g, b.g), (a.b, b.b)] {
                if a > 1e-4 {
                    assert!(
                        (b * 4.0 / a - 1.0).abs() < 1e-5,
                        "pixel ({x}, {y}): {a} against 4 × {b}"
                    );
                    compared += 1;
                }
            }
        }
    }
    assert!(compared > 300, "{compared} channels lit");
}
