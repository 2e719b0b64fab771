//! Extreme values: emitters and lights of 10¹⁰ and 10⁻¹⁰, albedo exactly 1 and 0, point lights at distance
//! 0 from a surface and inside a closed one (prism's only zero-area lights), and depth 1000 between parallel
//! mirrors. The framebuffer stays finite (checked by every render in `support`) and each result is the
//! closed form physics gives.

use glam::{DVec3, Vec3};
use prism::math::Transform;
use prism::radiance::Rgb;
use prism::shapes::Sphere;
use std::f32::consts::FRAC_1_PI;

use crate::support::{max_rel_error, num, pixel, render_scene, render_toml, scene};

/// A Lambertian floor and sphere under one point light, and a classic emitter, with the light intensity and
/// the emission multiplied by `k`.
fn lit_scene(k: f64) -> String {
    format!(
        r#"[camera]
position = [0, 1.5, 5]
look_at = [0, 0.5, 0]
width = 40
height = 30

[render]
spp = 1

[material.white.lambertian]
albedo = {{ color = 0.7 }}
[material.glow.classic]
pigment = {{ color = [1, 0.5, 0.25] }}
ambient = 0
diffuse = 0
emission = {emission}

[[plane]]
normal = [0, 1, 0]
material = "white"

[[sphere]]
center = [-0.6, 0.5, 0]
radius = 0.5
material = "white"

[[sphere]]
center = [0.8, 0.4, 0.3]
radius = 0.4
material = "glow"

[[point_light]]
position = [2, 4, 3]
intensity = {intensity}
"#,
        emission = num(k),
        intensity = num(30.0 * k)
    )
}

#[test]
fn huge_and_tiny_emitters_scale_the_image_linearly() {
    let reference = render_toml(&lit_scene(1.0));
    for k in [1e10, 1e-10, 1e20, 1e-20] {
        let mut image = render_toml(&lit_scene(k));
        for plane in [&mut image.red, &mut image.green, &mut image.blue] {
            for v in plane.iter_mut() {
                *v = (f64::from(*v) / k) as f32;
            }
        }
        let (worst, at) = max_rel_error(&image, &reference, 1e-6);
        assert!(worst < 1e-5, "×{k:e}: pixel {at} off by {worst:e}");
    }
}

/// A plane facing a directional light of irradiance E: Lambertian albedo 1 gives exactly E/π, albedo 0
/// exactly 0 (also under E = 10³⁰); a mirror of reflectance 1 returns the background exactly, 0 returns 0.
#[test]
fn albedo_exactly_one_and_zero() {
    let text = |material: &str, irradiance: f64| {
        format!(
            r#"background = [0.25, 0.5, 1]
[camera]
position = [0, 0, 3]
look_at = [0, 0, 0]
width = 8
height = 8
[render]
spp = 1
[material.m]
{material}
[[plane]]
normal = [0, 0, 1]
material = "m"
[[directional_light]]
direction = [0, 0, -1]
intensity = {irradiance}
"#,
            irradiance = num(irradiance)
        )
    };
    for e in [1.0, 1e30, 1e-30] {
        let white = render_toml(&text("lambertian = { albedo = { color = 1 } }", e));
        let expected = (e as f32) * FRAC_1_PI;
        assert!(
            white
                .green
                .iter()
                .all(|&g| (g - expected).abs() <= expected * 1e-6),
            "albedo 1 under E = {e:e}: {:?}, expected {expected:e}",
            white.green[0]
        );
        let black = render_toml(&text("lambertian = { albedo = { color = 0 } }", e));
        assert!(
            black
                .red
                .iter()
                .chain(&black.green)
                .chain(&black.blue)
                .all(|&v| v == 0.0)
        );
    }
    let mirror = render_toml(&text("mirror = { reflectance = 1 }", 1.0));
    assert!((0..64).all(|i| pixel(&mirror, i) == Rgb::new(0.25, 0.5, 1.0)));
    let absorber = render_toml(&text("mirror = { reflectance = 0 }", 1.0));
    assert!((0..64).all(|i| pixel(&absorber, i) == Rgb::BLACK));
}

/// A point light lying exactly on a plane: the plane receives it at grazing incidence (exactly 0), and a
/// sphere above is lit exactly as the closed form `ρ/π · I cos θ / d²` says — the plane through the light
/// must not shadow it (the shadow ray ends at the light, on the plane).
#[test]
fn point_light_exactly_on_a_plane() {
    let text = r#"[camera]
position = [0, 0.6, 4]
look_at = [0, 0.9, 0]
fov = 30
width = 48
height = 48
[render]
spp = 1
[material.white.lambertian]
albedo = { color = 0.5 }
[[plane]]
normal = [0, 1, 0]
material = "white"
[[sphere]]
center = [0, 1.5, 0]
radius = 0.5
material = "white"
[[point_light]]
position = [0.25, 0, 0.5]
intensity = 10
"#;
    let built = scene(text);
    let fb = render_scene(&built);
    let ball = Sphere::new(DVec3::new(0.0, 1.5, 0.0), 0.5, &Transform::IDENTITY);
    let light = Vec3::new(0.25, 0.0, 0.5);
    let (mut lit, mut wrong) = (0, Vec::new());
    for y in 0..48 {
        for x in 0..48 {
            let i = y * 48 + x;
            let ray = built.camera.generate_ray(x as f32 + 0.5, y as f32 + 0.5);
            let value = fb.green[i];
            let Some(c) = ball.intersect(&ray, f32::INFINITY) else {
                // The floor, lit only at grazing incidence.
                assert_eq!(value, 0.0, "floor pixel ({x}, {y})");
                continue;
            };
            let hit = ball.surface(&ray, &c);
            let to_light = light - hit.point;
            let cos = hit.geometric_normal.dot(to_light.normalize());
            let expected = if cos > 0.0 {
                0.5 * FRAC_1_PI * 10.0 * cos / to_light.length_squared()
            } else {
                0.0
            };
            lit += u32::from(expected > 0.0);
            if (value - expected).abs() > 1e-4 * expected + 1e-7 {
                wrong.push(format!("({x}, {y}): {value} vs {expected}"));
            }
        }
    }
    assert!(lit > 100, "the sphere's underside faces the light");
    assert!(
        wrong.is_empty(),
        "{} sphere pixels wrong: {:?}",
        wrong.len(),
        &wrong[..wrong.len().min(5)]
    );
}

/// A point light exactly on top of an opaque sphere resting above a floor shines only into the half-space
/// above the sphere's tangent plane: every line from the floor or the sphere to it passes through the
/// sphere, so the image is black; a point light at the centre of a closed sphere lights nothing outside it,
/// and its inside wall (seen from within) exactly `ρ/π · I / r²`.
#[test]
fn point_lights_on_and_inside_closed_surfaces() {
    let text = |camera: &str, light: &str| {
        format!(
            r#"[camera]
{camera}
width = 32
height = 32
[render]
spp = 1
[material.white.lambertian]
albedo = {{ color = 0.5 }}
[[plane]]
normal = [0, 1, 0]
material = "white"
[[sphere]]
center = [0, 1.5, 0]
radius = 0.5
material = "white"
[[point_light]]
position = {light}
intensity = 10
"#
        )
    };
    let outside = "position = [0, 2.5, 5]\nlook_at = [0, 0.5, 0]";
    for light in ["[0, 2, 0]", "[0, 1.5, 0]"] {
        let fb = render_toml(&text(outside, light));
        assert!(
            fb.green.iter().all(|&g| g == 0.0),
            "light at {light}: something outside is lit"
        );
    }
    let inside = render_toml(&text(
        "position = [0.1, 1.5, 0.1]\nlook_at = [0.1, 1.5, -1]\nfov = 60",
        "[0, 1.5, 0]",
    ));
    // The wall at distance r = 0.5 from the light, lit along its normal.
    let expected = 0.5 * FRAC_1_PI * 10.0 / 0.25;
    for &g in &inside.green {
        assert!(
            (g - expected).abs() <= 1e-5 * expected,
            "inside wall {g}, expected {expected}"
        );
    }
}

/// Two facing mirrors that also emit (classic `emission` E, `reflection` ρ = 0.999), the camera between them
/// looking straight at one: with 1000 interactions allowed and no cutoff, the pixel is the geometric series
/// `E (1 − ρ¹⁰⁰⁰)/(1 − ρ)` — deep recursion neither overflows the stack nor loses precision.
#[test]
fn depth_1000_between_parallel_mirrors() {
    assert_mirror_series(1000);
}

/// The same at 20 000 interactions: the render threads' stacks grow with the depth limit.
#[test]
fn depth_20000_between_parallel_mirrors() {
    assert_mirror_series(20_000);
}

fn assert_mirror_series(depth: u32) {
    let text = format!(
        r#"[camera]
position = [0, 0, 0]
look_at = [0, 0, -1]
fov = 0.01
width = 2
height = 2
[render]
spp = 1
max_depth = {depth}
cutoff = 0
[material.m.classic]
pigment = {{ color = 1 }}
ambient = 0
diffuse = 0
emission = 0.01
reflection = {{ max = 0.999 }}
[[plane]]
normal = [0, 0, 1]
offset = -1
material = "m"
[[plane]]
normal = [0, 0, -1]
offset = -1
material = "m"
"#
    );
    let fb = render_toml(&text);
    let rho = 0.999f64;
    let expected = 0.01 * (1.0 - rho.powi(depth as i32)) / (1.0 - rho);
    for &g in &fb.green {
        assert!(
            (f64::from(g) - expected).abs() < 1e-4 * expected,
            "depth {depth}: {g}, expected {expected}"
        );
    }
}
