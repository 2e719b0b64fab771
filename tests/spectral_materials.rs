//! Tabulated material spectra through the whole pipeline (TOML scene → build → plan → render): a
//! Lambertian albedo and a dielectric's Beer–Lambert absorption coefficient given as `[nm, value]` tables
//! are evaluated per wavelength in spectral mode and as their RGB stand-in in RGB mode.
//!
//! - A flat table renders as its grey; a step table (0 below 550 nm, 1 above) is orange, redder than its
//!   (clamped) RGB stand-in, and under light with only short wavelengths it is black in spectral mode
//!   while its RGB stand-in still reflects.
//! - A constant absorption table matches the RGB coefficient; a table absorbing short wavelengths tints
//!   the light through a slab yellow, more saturated and brighter than its RGB stand-in does.
//!
//! Images are 16 × 16 at 16 samples per pixel (the scenes are uniform, so the image means are precise).

mod common;

use prism::accel::Traversal;
use prism::plan::{Effect, Plan, RadianceKind};
use prism::radiance::Rgb;
use prism::radiance_mode::RadianceMode;
use prism::scene::build::build;
use prism::scene::toml_format::parse;

/// A plane seen from above, lit straight down by a directional light (`light` is its colour or spectrum
/// line), with albedo `albedo`.
fn lit_plane(albedo: &str, light: &str) -> String {
    format!(
        r#"
[camera]
position = [0, 3, 0]
look_at = [0, 0, 0]
up = [0, 0, -1]
fov = 30
width = 16
height = 16

[render]
spp = 16

[material.floor.lambertian]
albedo = {albedo}

[[plane]]
normal = [0, 1, 0]
material = "floor"

[[directional_light]]
direction = [0, -1, 0]
{light}
intensity = 1
"#
    )
}

/// A camera facing `objects` (TOML tables) in front of a white background that fills the view.
fn before_white_background(objects: &str) -> String {
    format!(
        r#"
background = 1.0

[camera]
position = [0, 0, 3]
look_at = [0, 0, 0]
fov = 20
width = 16
height = 16

[render]
spp = 16
{objects}"#
    )
}

/// A clear slab 1 unit thick, index-matched (no refraction, no Fresnel loss), with absorption `absorption`,
/// in front of a white background that fills the view.
fn slab(absorption: &str) -> String {
    before_white_background(&format!(
        r#"
[material.glass.dielectric]
ior = 1.0
absorption = {absorption}

[[box]]
min = [-2, -2, -0.5]
max = [2, 2, 0.5]
material = "glass"
"#
    ))
}

/// The plan of a scene and its image mean rendered in `mode`.
fn render(text: &str, mode: Option<RadianceMode>) -> (Plan, Rgb) {
    let description =
        parse(text, std::path::Path::new("test.toml")).unwrap_or_else(|e| panic!("{e}"));
    let mut scene = build(&description, Traversal::Bvh).expect("scene builds");
    let plan = prism::plan::apply(&mut scene);
    let mode = mode.unwrap_or_else(|| RadianceMode::planned(&plan));
    let fb = common::render_scene(&scene, mode);
    let mut sum = [0.0f64; 3];
    for y in 0..fb.height {
        for x in 0..fb.width {
            for (s, c) in sum.iter_mut().zip(fb.radiance(x, y).to_array()) {
                *s += f64::from(c);
            }
        }
    }
    let n = (fb.width * fb.height) as f64;
    (plan, Rgb::from_array(sum.map(|s| (s / n) as f32)))
}

fn luminance(c: Rgb) -> f32 {
    0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b
}

fn assert_close(name: &str, a: Rgb, b: Rgb, tolerance: f32) {
    for (x, y) in a.to_array().into_iter().zip(b.to_array()) {
        assert!(
            (x - y).abs() <= tolerance * y.abs().max(1e-3),
            "{name}: {a:?} vs {b:?}"
        );
    }
}

const WHITE: &str = "color = [1, 1, 1]";
const FLAT: &str = "{ tabulated = [[360, 0.5], [500, 0.5], [830, 0.5]] }";
const STEP: &str = "{ tabulated = [[360, 0], [549, 0], [551, 1], [830, 1]] }";

#[test]
fn a_tabulated_albedo_plans_spectral_radiance_and_names_the_material() {
    let (plan, _) = render(&lit_plane(STEP, WHITE), Some(RadianceMode::Rgb));
    assert_eq!(plan.radiance, RadianceKind::Spectral, "{:?}", plan.reasons);
    let spectral: Vec<_> = plan
        .findings
        .iter()
        .filter(|f| f.effect == Effect::SpectralData)
        .collect();
    assert_eq!(spectral.len(), 1, "{spectral:?}");
    assert!(spectral[0].source.contains("floor"), "{spectral:?}");
    // The same plane with an RGB albedo stays RGB.
    let (plan, _) = render(
        &lit_plane("{ color = 0.5 }", WHITE),
        Some(RadianceMode::Rgb),
    );
    assert_eq!(plan.radiance, RadianceKind::Rgb, "{:?}", plan.reasons);
}

#[test]
fn a_flat_tabulated_albedo_renders_as_its_grey() {
    // Expected: 0.5/π ≈ 0.159 in every channel (measured: equal to the RGB albedo's render to 1e-3 in
    // spectral mode, and within 2e-3 in RGB mode, where the table's stand-in is its colour under D65).
    let expected = Rgb::new(0.5, 0.5, 0.5) * std::f32::consts::FRAC_1_PI;
    let (_, grey_spectral) = render(
        &lit_plane("{ color = 0.5 }", WHITE),
        Some(RadianceMode::Spectral),
    );
    let (plan, table_spectral) = render(&lit_plane(FLAT, WHITE), None);
    assert_eq!(plan.radiance, RadianceKind::Spectral);
    let (_, table_rgb) = render(&lit_plane(FLAT, WHITE), Some(RadianceMode::Rgb));
    eprintln!(
        "flat table: spectral {table_spectral:?}, RGB mode {table_rgb:?}, RGB albedo spectral {grey_spectral:?}"
    );
    assert_close(
        "spectral, table vs colour",
        table_spectral,
        grey_spectral,
        0.01,
    );
    assert_close("spectral, table vs 0.5/π", table_spectral, expected, 0.01);
    assert_close("RGB stand-in vs 0.5/π", table_rgb, expected, 0.005);
}

#[test]
fn a_step_albedo_is_orange_and_black_under_short_wavelength_light() {
    // Under white (D65) light the step reflects the long wavelengths: orange, r > g > b ≈ 0. A single
    // bounce of white light films the table's colour under D65, which is out of the Rec.709 gamut
    // (r ≈ 1.41, b < 0); the RGB stand-in is that colour clamped to [0, 1], so spectral mode is redder and
    // brighter than the stand-in's render and agrees with it in green (measured: spectral (0.449, 0.114,
    // −0.023) against (0.318, 0.115, 0) = (1, 0.361, 0)/π).
    let (_, spectral) = render(&lit_plane(STEP, WHITE), None);
    let (_, rgb) = render(&lit_plane(STEP, WHITE), Some(RadianceMode::Rgb));
    eprintln!("step under white light: spectral {spectral:?}, RGB stand-in {rgb:?}");
    assert!(
        spectral.r > 1.5 * spectral.g && spectral.g > 0.2 * spectral.r,
        "{spectral:?}"
    );
    assert!(spectral.b < 0.05 * spectral.r, "{spectral:?}");
    assert!(spectral.r > 1.25 * rgb.r, "{spectral:?} vs {rgb:?}");
    assert!(
        (spectral.g - rgb.g).abs() < 0.03 * rgb.g,
        "{spectral:?} vs {rgb:?}"
    );
    assert!(spectral.b < rgb.b + 1e-3, "{spectral:?} vs {rgb:?}");
    // Under light with no power above 530 nm, the step reflects nothing at any wavelength, so spectral mode
    // films black; the RGB stand-in (orange) times the light's (blue-green) colour is not black.
    let blue_light = "spectrum = { tabulated = [[380, 1], [530, 1], [531, 0], [830, 0]] }";
    let (plan, spectral) = render(&lit_plane(STEP, blue_light), None);
    assert_eq!(plan.radiance, RadianceKind::Spectral);
    let (_, rgb) = render(&lit_plane(STEP, blue_light), Some(RadianceMode::Rgb));
    eprintln!("step under light below 530 nm: spectral {spectral:?}, RGB stand-in {rgb:?}");
    assert!(
        spectral.to_array().iter().all(|c| c.abs() < 1e-6),
        "{spectral:?}"
    );
    // (measured: the stand-in's render is (−0.367, 0.151, 0): the light's colour has a negative red)
    assert!(rgb.g > 0.1, "{rgb:?}");
}

#[test]
fn tabulated_absorption_is_beer_lambert_per_wavelength() {
    // A constant σ = 1 table against the RGB coefficient 1: exp(−1) ≈ 0.368 through the 1-unit slab
    // (slightly less off-axis: the view is ±10°).
    let (plan, table) = render(&slab("{ tabulated = [[360, 1], [830, 1]] }"), None);
    assert_eq!(plan.radiance, RadianceKind::Spectral, "{:?}", plan.reasons);
    assert!(
        plan.findings
            .iter()
            .any(|f| f.effect == Effect::SpectralData && f.source.contains("glass")),
        "{:?}",
        plan.findings
    );
    assert!(
        plan.findings.iter().any(|f| f.effect == Effect::Absorption),
        "{:?}",
        plan.findings
    );
    let (plan, colour) = render(&slab("1.0"), Some(RadianceMode::Spectral));
    assert_eq!(plan.radiance, RadianceKind::Rgb);
    let (_, colour_rgb) = render(&slab("1.0"), Some(RadianceMode::Rgb));
    eprintln!(
        "σ = 1: table {table:?}, RGB coefficient spectral {colour:?}, RGB mode {colour_rgb:?}"
    );
    assert_close("table vs colour", table, colour, 0.01);
    assert_close("table vs RGB mode", table, colour_rgb, 0.01);
    for c in table.to_array() {
        assert!(c > 0.35 && c < (-1.0f32).exp() + 1e-3, "{table:?}");
    }

    // σ = 4 below 490 nm, 0 above 510 nm: the blue is absorbed, the rest passes: yellow, out of the
    // Rec.709 gamut (r > 1, b < 0; measured (1.098, 0.945, −0.087)). The RGB stand-in's coefficient
    // (the table's colour under D65, its negative red clamped to 0) passes all of the red and less in
    // all (measured (1, 0.930, 0.012)): spectral mode transmits more (luminance ×1.028) and is more
    // saturated.
    let short = "{ tabulated = [[360, 4], [490, 4], [510, 0], [830, 0]] }";
    let (_, spectral) = render(&slab(short), None);
    let (_, rgb) = render(&slab(short), Some(RadianceMode::Rgb));
    eprintln!("short-wavelength absorber: spectral {spectral:?}, RGB stand-in {rgb:?}");
    assert!(spectral.r > 0.9, "{spectral:?}");
    assert!(
        spectral.r > spectral.g && spectral.g > 2.0 * spectral.b,
        "{spectral:?}"
    );
    assert!(spectral.b < 0.3, "{spectral:?}");
    assert!(
        luminance(spectral) > 1.01 * luminance(rgb),
        "{spectral:?} vs {rgb:?}"
    );
    assert!(
        spectral.r > rgb.r + 0.05 && spectral.b < rgb.b,
        "{spectral:?} vs {rgb:?}"
    );
    assert!(
        spectral.r - spectral.b > rgb.r - rgb.b + 0.1,
        "{spectral:?} vs {rgb:?}"
    );
}

/// A mirror facing the camera, reflecting a white background that fills the view.
fn mirror(reflectance: &str) -> String {
    before_white_background(&format!(
        r#"
[material.mirror.mirror]
reflectance = {reflectance}

[[plane]]
normal = [0, 0, 1]
material = "mirror"
"#
    ))
}

#[test]
fn a_tabulated_mirror_reflects_its_table_per_wavelength() {
    // Flat 0.5: half the white background, as the RGB reflectance 0.5 gives. The step: orange, its red
    // beyond the clamped stand-in's (measured: spectral (1.41, 0.36, −0.07) against (1, 0.36, 0)).
    let (plan, flat) = render(&mirror(FLAT), None);
    assert_eq!(plan.radiance, RadianceKind::Spectral, "{:?}", plan.reasons);
    let (_, grey) = render(&mirror("0.5"), Some(RadianceMode::Spectral));
    eprintln!("flat mirror: {flat:?}, RGB reflectance 0.5: {grey:?}");
    assert_close("flat mirror vs 0.5", flat, grey, 0.01);
    assert_close(
        "flat mirror vs 0.5 exactly",
        flat,
        Rgb::new(0.5, 0.5, 0.5),
        0.01,
    );
    let (_, spectral) = render(&mirror(STEP), None);
    let (_, rgb) = render(&mirror(STEP), Some(RadianceMode::Rgb));
    eprintln!("step mirror: spectral {spectral:?}, RGB stand-in {rgb:?}");
    assert!(spectral.r > 1.25 * rgb.r, "{spectral:?} vs {rgb:?}");
    assert!(
        (spectral.g - rgb.g).abs() < 0.03 * rgb.g,
        "{spectral:?} vs {rgb:?}"
    );
    assert!(spectral.b < 0.05 * spectral.r, "{spectral:?}");
}
