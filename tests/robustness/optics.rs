//! Optics at the edges of its formulas: Fresnel and Snell at cos θ = ±1, 0 and just outside [−1, 1] from
//! rounding (`materials::fresnel`, written after Mitsuba 3's `fresnel()` and pbrt-v4's `FrComplex`), total
//! internal reflection, an index-matched (IOR 1) object, nested and coincident dielectric interfaces and a
//! camera inside glass, each against the closed form.

use glam::Vec3;
use prism::materials::fresnel::{fresnel_conductor, fresnel_dielectric, reflect, refract};

use crate::support::{rel_mae, render_toml};

/// Unpolarised Fresnel reflectance in f64 from the textbook formulas, `n1` the index on the incident side.
fn fresnel_reference(cos_i: f64, n1: f64, n2: f64) -> f64 {
    let sin_t = n1 / n2 * (1.0 - cos_i * cos_i).sqrt();
    if sin_t >= 1.0 {
        return 1.0;
    }
    let cos_t = (1.0 - sin_t * sin_t).sqrt();
    let rs = (n1 * cos_i - n2 * cos_t) / (n1 * cos_i + n2 * cos_t);
    let rp = (n2 * cos_i - n1 * cos_t) / (n2 * cos_i + n1 * cos_t);
    0.5 * (rs * rs + rp * rp)
}

#[test]
fn fresnel_at_the_ends_of_the_cosine_range() {
    let eps = f32::EPSILON;
    for eta in [1.5f32, 1.0 / 1.5, 2.4, 1.0] {
        for (cos, at) in [
            (1.0 + eps, 1.0),
            (1.0 + 2.0 * eps, 1.0),
            (-1.0 - eps, -1.0),
            (-1.0 - 2.0 * eps, -1.0),
        ] {
            assert_eq!(
                fresnel_dielectric(cos, eta),
                fresnel_dielectric(at, eta),
                "η {eta}, cos {cos}"
            );
        }
        for cos in [1.0f32, -1.0, 0.0, -0.0, 1e-30, -1e-30] {
            let f = fresnel_dielectric(cos, eta);
            assert!(
                (0.0..=1.0).contains(&f.reflectance) && f.cos_theta_t.is_finite(),
                "η {eta}, cos {cos}"
            );
            assert!((-1.0..=1.0).contains(&f.cos_theta_t));
        }
        // Normal incidence: ((η − 1)/(η + 1))² from either side.
        let normal = ((eta - 1.0) / (eta + 1.0)).powi(2);
        assert!((fresnel_dielectric(1.0, eta).reflectance - normal).abs() < 1e-7);
        assert!((fresnel_dielectric(-1.0, eta).reflectance - normal).abs() < 1e-7);
        // Exactly grazing: everything is reflected, unless the interface is index-matched.
        let grazing = fresnel_dielectric(0.0, eta).reflectance;
        assert_eq!(grazing, if eta == 1.0 { 0.0 } else { 1.0 }, "η {eta}");
    }
    // Mitsuba 3 test_fresnel test01 values.
    let f = fresnel_dielectric(1.0, 1.5);
    assert!((f.reflectance - 0.04).abs() < 1e-7 && f.cos_theta_t == -1.0);
    assert!((f.eta_it - 1.5).abs() < 1e-7 && (f.eta_ti - 1.0 / 1.5).abs() < 1e-7);
    let f = fresnel_dielectric(-1.0, 1.5);
    assert!((f.reflectance - 0.04).abs() < 1e-7 && f.cos_theta_t == 1.0);
    let f = fresnel_dielectric(std::f32::consts::FRAC_1_SQRT_2, 1.0 / 1.5);
    assert_eq!((f.reflectance, f.cos_theta_t), (1.0, 0.0));
    // Conductors: finite and in [0, 1] at and beyond the ends, 1 at grazing.
    for (eta, k) in [(0.2f32, 3.0f32), (1.5, 0.0), (0.05, 0.0), (3.0, 1e-6)] {
        for cos in [0.0f32, -1e-7, 1.0, 1.0 + eps, 1e-30] {
            let r = fresnel_conductor(cos, eta, k);
            assert!((0.0..=1.0).contains(&r), "η {eta}, k {k}, cos {cos}: {r}");
        }
        assert_eq!(
            fresnel_conductor(1.0 + eps, eta, k),
            fresnel_conductor(1.0, eta, k)
        );
        assert!((fresnel_conductor(0.0, eta, k) - 1.0).abs() < 1e-6);
    }
}

#[test]
fn snell_and_the_dielectric_reflectance_agree_with_the_closed_form() {
    for k in 0..20 {
        let theta = (f64::from(k) + 0.5) * 4.5f64.to_radians();
        let u = Vec3::new(theta.sin() as f32, -(theta.cos() as f32), 0.0);
        for (eta_ti, n1, n2) in [(1.0 / 1.5, 1.0, 1.5), (1.5, 1.5, 1.0)] {
            let f = fresnel_dielectric(
                if n1 < n2 {
                    theta.cos() as f32
                } else {
                    -(theta.cos() as f32)
                },
                1.5,
            );
            let expected = fresnel_reference(theta.cos(), n1, n2);
            assert!(
                (f64::from(f.reflectance) - expected).abs() < 2e-6,
                "θ {theta}, n1 {n1}"
            );
            match refract(u, Vec3::Y, eta_ti) {
                Some(t) => {
                    assert!(expected < 1.0);
                    // Mitsuba test04_snell: sin θi − η sin θt = 0, and the refracted ray crosses the surface.
                    assert!((f64::from(u.x) * n1 - f64::from(t.x) * n2).abs() < 1e-5);
                    assert!(t.y < 0.0 && (t.length() - 1.0).abs() < 1e-6);
                    // Reversibility: refracting the reversed ray back gives the reversed incident ray.
                    let back =
                        refract(-t, -Vec3::Y, 1.0 / eta_ti).expect("the reverse path exists");
                    assert!((back + u).length() < 1e-5);
                }
                None => assert_eq!(expected, 1.0, "TIR only beyond the critical angle"),
            }
        }
    }
    // Mitsuba test_dielectric test05 at 80°: F = 0.387704354691473, θt = 41.03641052520335°.
    let f = fresnel_dielectric(80f32.to_radians().cos(), 1.5);
    assert!((f.reflectance - 0.387_704_35).abs() < 1e-5);
    assert!(((-f.cos_theta_t).acos().to_degrees() - 41.036_41).abs() < 1e-3);
    // A direction a hair longer than unit (cos = 1.0000001 by rounding) and one exactly in the surface.
    let long = Vec3::new(0.0, -1.0 - 2.0 * f32::EPSILON, 0.0);
    let t = refract(long, Vec3::Y, 1.0 / 1.5).expect("normal incidence refracts");
    assert!(t.is_finite() && (t + Vec3::Y).length() < 1e-6);
    assert!(refract(Vec3::X, Vec3::Y, 1.5).is_none());
    let grazing = refract(Vec3::X, Vec3::Y, 1.0 / 1.5).expect("entering glass at grazing");
    assert!(grazing.is_finite() && (grazing.x - 1.0 / 1.5).abs() < 1e-6);
    assert_eq!(reflect(long, Vec3::Y).y, 1.0 + 2.0 * f32::EPSILON);
}

/// A camera under a glass half-space (a dielectric plane, η = 1.5 below it) looking up at θ: below the
/// critical angle 41.8° the pixel is `(1 − F)·η²·B + F·B` (the refracted ray escapes to the background with
/// the radiance gain of leaving the denser medium, the reflected one stays in glass); beyond it, total
/// internal reflection returns exactly `B`.
#[test]
fn total_internal_reflection_under_a_glass_surface() {
    for theta in [0.0f64, 30.0, 41.0, 42.0, 60.0, 89.0] {
        let t = theta.to_radians();
        let text = format!(
            r#"background = 0.5
[camera]
position = [0, -1, 0]
look_at = [{x}, {y}, 0]
up = [0, 0, 1]
fov = 0.01
width = 1
height = 1
[render]
spp = 1
[material.glass.dielectric]
ior = 1.5
[[plane]]
normal = [0, 1, 0]
material = "glass"
"#,
            x = t.sin(),
            y = -1.0 + t.cos()
        );
        let value = f64::from(render_toml(&text).green[0]);
        let f = fresnel_reference(t.cos(), 1.5, 1.0);
        let expected = 0.5 * ((1.0 - f) * 2.25 + f);
        assert!(
            (value - expected).abs() < 1e-5 * expected,
            "θ {theta}: {value}, expected {expected}"
        );
        if theta > 41.9 {
            assert_eq!(value, 0.5, "θ {theta}: total internal reflection");
        }
    }
}

fn ior_one_scene(with_sphere: bool) -> String {
    let sphere = if with_sphere {
        "[[sphere]]\ncenter = [0, 0.8, 0]\nradius = 0.6\nmaterial = \"matched\"\n"
    } else {
        ""
    };
    format!(
        r#"background = [0.1, 0.2, 0.3]
[camera]
position = [0, 1.2, 4]
look_at = [0, 0.6, 0]
width = 40
height = 30
[render]
spp = 1
[material.floor.lambertian]
albedo = {{ checker = {{ even = 0.8, odd = 0.2 }} }}
[material.matched.dielectric]
ior = 1
[[plane]]
normal = [0, 1, 0]
material = "floor"
{sphere}
[[point_light]]
position = [1, 4, 1]
intensity = 30
"#
    )
}

/// An index-matched (IOR 1), clear sphere neither deflects, reflects nor shadows: the image equals the one
/// without it (Mitsuba's `index_matched` branch; prism passes such rays straight on).
#[test]
fn ior_one_sphere_renders_like_an_empty_scene() {
    let empty = render_toml(&ior_one_scene(false));
    let matched = render_toml(&ior_one_scene(true));
    let mae = rel_mae(&matched, &empty);
    let worst = (0..empty.red.len())
        .map(|i| (matched.green[i] - empty.green[i]).abs() / (empty.green[i] + 1e-3))
        .fold(0.0f32, f32::max);
    assert!(
        mae < 1e-6 && worst < 1e-5,
        "relMAE {mae:e}, largest pixel error {worst:e}"
    );
}

/// The camera at the centre of an absorbing glass sphere (η = 1.5, σ = 0.5, r = 1) under a uniform
/// background B: every ray meets the surface at normal incidence and its reflection returns through the
/// centre, so the pixel is `B (1 − R) η² τ / (1 − R τ²)` with R = 0.04 and τ = e^{−σr} — including the
/// absorption along the first segment, which starts inside the glass.
#[test]
fn camera_inside_an_absorbing_glass_sphere() {
    let text = r#"background = 1
[camera]
position = [0, 0, 0]
look_at = [0.3, 0.2, -1]
fov = 90
width = 8
height = 8
[render]
spp = 1
max_depth = 40
cutoff = 0
[material.glass.dielectric]
ior = 1.5
absorption = 0.5
[[sphere]]
center = [0, 0, 0]
radius = 1
material = "glass"
"#;
    let fb = render_toml(text);
    let (r, tau) = (0.04f64, (-0.5f64).exp());
    let expected = (1.0 - r) * 2.25 * tau / (1.0 - r * tau * tau);
    for &g in &fb.green {
        assert!(
            (f64::from(g) - expected).abs() < 1e-5,
            "{g}, expected {expected}"
        );
    }
}

/// Incoherent transmission through a stack of parallel interfaces with reflectances `r[i]` and layers of
/// transmittance `tau[i]` between them (the adding method): `T` and the reflectance seen from behind.
fn stack_transmission(r: &[f64], tau: &[f64]) -> f64 {
    let (mut t, mut back) = (1.0 - r[0], r[0]);
    for (ri, ti) in r[1..].iter().zip(tau) {
        let bounce = 1.0 - back * ti * ti * ri;
        let new_t = t * ti * (1.0 - ri) / bounce;
        back = ri + (1.0 - ri).powi(2) * ti * ti * back / bounce;
        t = new_t;
    }
    t
}

fn normal_reflectance(n1: f64, n2: f64) -> f64 {
    ((n1 - n2) / (n1 + n2)).powi(2)
}

/// An emitter of radiance 1 behind the objects, black elsewhere, seen along the axis at normal incidence.
fn axial_view(objects: &str, materials: &str) -> f64 {
    let text = format!(
        r#"[camera]
position = [0, 0, 6]
look_at = [0, 0, 0]
fov = 0.01
width = 2
height = 2
[render]
spp = 1
max_depth = 64
cutoff = 1e-10
[material.emitter.classic]
pigment = {{ color = 1 }}
ambient = 0
diffuse = 0
emission = 1
{materials}
[[plane]]
normal = [0, 0, 1]
offset = -5
material = "emitter"
{objects}
"#
    );
    let fb = render_toml(&text);
    f64::from(fb.green.iter().sum::<f32>()) / 4.0
}

const GLASS_AND_WATER: &str = "[material.glass.dielectric]\nior = 1.5\nabsorption = 0.2\n\
                               [material.water.dielectric]\nior = 1.33\nabsorption = 0.1\n";

/// A glass sphere (η 1.5, r 1) inside a water sphere (η 1.33, r 2): the inner interfaces are water–glass,
/// with reflectance ((1.5 − 1.33)/(1.5 + 1.33))², and the water absorbs on both sides of the glass.
#[test]
fn nested_dielectrics_use_the_relative_index_and_the_enclosing_medium() {
    let value = axial_view(
        "[[sphere]]\ncenter = [0, 0, 0]\nradius = 2\nmaterial = \"water\"\n\
         [[sphere]]\ncenter = [0, 0, 0]\nradius = 1\nmaterial = \"glass\"\n",
        GLASS_AND_WATER,
    );
    let (aw, wg) = (normal_reflectance(1.0, 1.33), normal_reflectance(1.33, 1.5));
    let (water, glass) = ((-0.1f64).exp(), (-0.2f64 * 2.0).exp());
    let expected = stack_transmission(&[aw, wg, wg, aw], &[water, glass, water]);
    assert!(
        (value - expected).abs() < 1e-5 * expected,
        "{value}, expected {expected}"
    );
}

/// Coincident interfaces: two glass boxes sharing a face are one slab of glass (the shared face is
/// index-matched: no reflection, no bending), and a glass box sharing a face with a water box has one
/// glass–water interface there.
#[test]
fn coincident_dielectric_interfaces_form_one_interface() {
    let boxes = |front: &str, back: &str| {
        format!(
            "[[box]]\nmin = [-3, -3, 0]\nmax = [3, 3, 1]\nmaterial = \"{front}\"\n\
             [[box]]\nmin = [-3, -3, -1]\nmax = [3, 3, 0]\nmaterial = \"{back}\"\n"
        )
    };
    let glass = (-0.2f64).exp();
    let water = (-0.1f64).exp();
    let (ag, aw, gw) = (
        normal_reflectance(1.0, 1.5),
        normal_reflectance(1.0, 1.33),
        normal_reflectance(1.5, 1.33),
    );
    let one_slab = axial_view(&boxes("glass", "glass"), GLASS_AND_WATER);
    let expected = stack_transmission(&[ag, ag], &[glass * glass]);
    assert!(
        (one_slab - expected).abs() < 1e-5 * expected,
        "glass|glass: {one_slab}, expected {expected}"
    );
    let glass_water = axial_view(&boxes("glass", "water"), GLASS_AND_WATER);
    let expected = stack_transmission(&[ag, gw, aw], &[glass, water]);
    assert!(
        (glass_water - expected).abs() < 1e-5 * expected,
        "glass|water: {glass_water}, expected {expected}"
    );
}
