//! Scale invariance: one scene with every shape kind, a mirror, glass, a point light with physical
//! inverse-square falloff and a directional light, scaled by 10⁻⁴ … 10⁴ about the origin, renders the same
//! image; translated by (10⁵, 10⁵, 10⁵) it renders without acne (shadowed == shadowless, since no object
//! shadows another from the lights) or holes (the same coverage as at the origin).

use prism::film::FrameBuffer;

use crate::support::{max_rel_error, num, rel_mae, render_toml, vec3};

/// The scene scaled by `s` about the origin, then translated by `offset`. A point light's intensity scales by
/// `s²` so that the irradiance `I/d²` it delivers, and with it the image, stays the same.
fn scene_text(s: f64, offset: f64, shadows: bool) -> String {
    let p = |v: [f64; 3]| vec3(v.map(|c| c * s + offset));
    let len = |x: f64| num(x * s);
    format!(
        r#"background = [0.10, 0.15, 0.20]

[camera]
position = {camera}
look_at = {look_at}
fov = 40
width = 64
height = 48

[render]
spp = 4
max_depth = 6
cutoff = 0

[material.white.lambertian]
albedo = {{ color = 0.8 }}
[material.red.lambertian]
albedo = {{ color = [0.8, 0.2, 0.1] }}
[material.mirror.mirror]
reflectance = 0.9
[material.glass.dielectric]
ior = 1.5

[[plane]]
normal = [0, 1, 0]
offset = {plane_offset}
material = "white"

[[sphere]]
center = {sphere}
radius = {sphere_r}
material = "red"

[[box]]
min = {box_min}
max = {box_max}
material = "white"

[[cylinder]]
base = {cyl_base}
cap = {cyl_cap}
radius = {cyl_r}
material = "red"

[[cone]]
base = {cone_base}
base_radius = {cone_r}
cap = {cone_cap}
cap_radius = 0
material = "white"

[[disc]]
center = {disc}
normal = [0, 0.3, 1]
radius = {disc_r}
material = "red"

[[triangle]]
vertices = [{t0}, {t1}, {t2}]
material = "white"

[[sphere]]
center = {mirror}
radius = {mirror_r}
material = "mirror"

[[sphere]]
center = {glass}
radius = {glass_r}
material = "glass"
shadows = false

[[point_light]]
position = {light}
intensity = {intensity}
shadows = {shadows}

[[directional_light]]
direction = [0.4, -1, -0.3]
intensity = 0.5
shadows = {shadows}
"#,
        camera = p([0.0, 2.0, 8.0]),
        look_at = p([0.0, 0.8, 0.0]),
        plane_offset = num(offset),
        sphere = p([-1.6, 0.6, 0.0]),
        sphere_r = len(0.6),
        box_min = p([0.3, 0.0, -0.9]),
        box_max = p([1.1, 0.8, -0.1]),
        cyl_base = p([1.9, 0.0, 0.6]),
        cyl_cap = p([1.9, 1.2, 0.6]),
        cyl_r = len(0.35),
        cone_base = p([-0.4, 0.0, 1.6]),
        cone_r = len(0.4),
        cone_cap = p([-0.4, 0.9, 1.6]),
        disc = p([0.0, 1.9, -2.0]),
        disc_r = len(0.6),
        t0 = p([0.6, 0.0, 1.8]),
        t1 = p([1.4, 0.0, 1.5]),
        t2 = p([1.0, 0.9, 1.7]),
        mirror = p([0.3, 1.4, -0.6]),
        mirror_r = len(0.35),
        glass = p([-0.9, 0.35, 0.9]),
        glass_r = len(0.35),
        light = p([-3.0, 6.0, 4.0]),
        intensity = num(60.0 * s * s),
    )
}

fn render(s: f64, offset: f64, shadows: bool) -> FrameBuffer {
    render_toml(&scene_text(s, offset, shadows))
}

#[test]
fn scaled_scenes_render_the_same_image() {
    let reference = render(1.0, 0.0, true);
    for exponent in [-4, -2, 2, 4] {
        let s = 10f64.powi(exponent);
        let scaled = render(s, 0.0, true);
        let mae = rel_mae(&scaled, &reference);
        let (worst, at) = max_rel_error(&scaled, &reference, 0.01);
        assert!(
            mae < 1e-6 && worst < 1e-4,
            "scale 1e{exponent}: relMAE {mae:e}, largest pixel error {worst:e} at pixel {at}"
        );
        assert_eq!(
            scaled.alpha, reference.alpha,
            "coverage at scale 1e{exponent}"
        );
    }
}

#[test]
fn scenes_far_from_the_origin_have_no_acne_and_no_holes() {
    let offset = 1e5;
    let reference = render(1.0, 0.0, true);
    let far = render(1.0, offset, true);
    // No object shadows another from either light except where the scene at the origin shows it: the
    // shadowless render differs from the shadowed one only there, and a self-shadowing speck (acne) would
    // add differences.
    let far_shadowless = render(1.0, offset, false);
    let near_shadowless = render(1.0, 0.0, false);
    let shadowed_pixels = |a: &FrameBuffer, b: &FrameBuffer| {
        (0..a.red.len())
            .filter(|&i| (a.green[i] - b.green[i]).abs() > 1e-3 * b.green[i].max(1e-3))
            .count()
    };
    let near_shadowed = shadowed_pixels(&reference, &near_shadowless);
    let far_shadowed = shadowed_pixels(&far, &far_shadowless);
    // At 1e5, f32 coordinates are quantised to 2⁻⁷; shadow edges move by at most a pixel.
    assert!(
        far_shadowed <= near_shadowed + near_shadowed / 10 + 4,
        "{far_shadowed} shadowed pixels far from the origin, {near_shadowed} at it"
    );
    // Holes: coverage is everywhere 1 (the ground plane fills the lower image, the background the rest), so
    // compare the images themselves: only silhouette pixels may differ noticeably.
    let mae = rel_mae(&far, &reference);
    let differing = (0..far.red.len())
        .filter(|&i| (far.green[i] - reference.green[i]).abs() > 0.05 * reference.green[i] + 1e-3)
        .count();
    assert!(
        mae < 5e-3 && differing * 50 < far.red.len(),
        "translated by 1e5: relMAE {mae:e}, {differing} pixels differ by more than 5 %"
    );
}
