//! Dispersion through the whole pipeline: a glass prism (scenes/meshes/prism.obj) refracts each hero
//! wavelength exactly as Snell's law on the glass's Sellmeier curve says, at the angle of minimum deviation
//! too; the ray tree splits a dispersive refraction into one branch per wavelength and the path tracer
//! keeps the hero wavelength alone; the plan picks spectral radiance for a dispersive scene and warns
//! when RGB is forced; a dispersive prism in white light makes colour where a non-dispersive one does not.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use common::{ScratchFile, scratch};
use glam::{DVec3, Vec3};
use prism::accel::Traversal;
use prism::integrators::trace_record::NodeKind;
use prism::integrators::{Integrator, TraceTree};
use prism::materials::dispersion::dispersion_preset;
use prism::math::Ray;
use prism::math::sampling::Pcg32;
use prism::plan::{Effect, Plan};
use prism::radiance::{Radiance, SampledSpectrum, SampledWavelengths};
use prism::radiance_mode::RadianceMode;
use prism::render::RenderOptions;
use prism::scene::{Scene, build::build, load_description};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// A scene with the prism mesh in `material`, written next to a copy of the mesh in a scratch directory
/// (removed when the returned file is dropped).
fn prism_scene(name: &str, material: &str, integrator: &str, extra: &str) -> ScratchFile {
    prism_scene_seen_from(name, material, integrator, extra, FRONT_CAMERA)
}

/// The camera of most tests: in front of the prism's base.
const FRONT_CAMERA: &str =
    "position = [0, 0.8, 6]\nlook_at = [0, 0.8, 0]\nfov = 30\nwidth = 48\nheight = 32";

/// Downstream of the minimum-deviation path for ~550 nm through dense flint: looking back into the
/// right face, through which the left face's view of the slit (see [`SLIT`]) comes out.
const EXIT_CAMERA: &str =
    "position = [5.34, 0.8, 3.09]\nlook_at = [0.3, 0.8, -0.17]\nfov = 12\nwidth = 48\nheight = 24";

fn prism_scene_seen_from(
    name: &str,
    material: &str,
    integrator: &str,
    extra: &str,
    camera: &str,
) -> ScratchFile {
    let dir = scratch(name);
    std::fs::copy(
        root().join("scenes/meshes/prism.obj"),
        dir.join("prism.obj"),
    )
    .expect("mesh copied");
    let text = format!(
        r#"
background = 0.0
[camera]
{camera}
[render]
spp = 16
max_depth = 8
cutoff = 0
integrator = "{integrator}"
[material.glass.dielectric]
{material}
[[mesh]]
file = "prism.obj"
smooth = false
material = "glass"
name = "prism"
{extra}
"#
    );
    let path = dir.file(format!("{name}.toml"));
    std::fs::write(&path, text).expect("scene written");
    path
}

fn built(path: &Path) -> (Scene, Plan) {
    let description = load_description(path).unwrap_or_else(|e| panic!("{e}"));
    let mut scene = build(&description, Traversal::Bvh).expect("builds");
    let plan = prism::plan::apply(&mut scene);
    (scene, plan)
}

/// Snell's law in vector form (f64): the refracted direction of unit `d` through a surface with unit
/// normal `n` facing the incoming ray, from index `n1` into `n2`.
fn snell(d: DVec3, n: DVec3, n1: f64, n2: f64) -> DVec3 {
    let eta = n1 / n2;
    let cos_i = -d.dot(n);
    let sin2_t = eta * eta * (1.0 - cos_i * cos_i);
    assert!(
        sin2_t < 1.0,
        "total internal reflection in the analytic path"
    );
    (d * eta + n * (eta * cos_i - (1.0 - sin2_t).sqrt())).normalize()
}

/// The prism's faces as the mesh gives them: the outward normals of the left (x < 0) and right faces.
fn prism_face_normals() -> (DVec3, DVec3) {
    let text = std::fs::read_to_string(root().join("scenes/meshes/prism.obj")).expect("mesh");
    let v: Vec<DVec3> = text
        .lines()
        .filter_map(|l| l.strip_prefix("v "))
        .map(|l| {
            let c: Vec<f64> = l
                .split_whitespace()
                .map(|x| x.parse().expect("number"))
                .collect();
            DVec3::new(c[0], c[1], c[2])
        })
        .collect();
    let (apex, left, right) = (v[0], v[1], v[2]);
    let up = DVec3::Y;
    let left_normal = (left - apex).cross(up).normalize();
    let right_normal = up.cross(right - apex).normalize();
    // Outward: away from the opposite vertex.
    let left_normal = if left_normal.dot(right - apex) > 0.0 {
        -left_normal
    } else {
        left_normal
    };
    let right_normal = if right_normal.dot(left - apex) > 0.0 {
        -right_normal
    } else {
        right_normal
    };
    (left_normal, right_normal)
}

/// The exit rays (refracted children of refracted rays) of one traced camera ray, with their wavelengths.
fn exit_rays(tree: &TraceTree) -> Vec<(f32, Vec3)> {
    tree.nodes
        .iter()
        .filter(|n| {
            n.kind == NodeKind::Refracted
                && n.parent
                    .is_some_and(|p| tree.nodes[p].kind == NodeKind::Refracted)
        })
        .map(|n| {
            (
                n.wavelength_nm
                    .expect("a split branch carries one wavelength"),
                n.direction,
            )
        })
        .collect()
}

#[test]
fn each_wavelength_leaves_the_prism_as_snells_law_on_the_sellmeier_curve_says() {
    let path = prism_scene("snell", r#"ior = "dense-flint""#, "whitted", "");
    let (scene, plan) = built(&path);
    assert!(plan.effects.iter().any(|u| u.effect == Effect::Dispersion));
    let sellmeier = dispersion_preset("dense-flint").expect("preset").sellmeier;
    let (left_normal, right_normal) = prism_face_normals();
    let apex_angle = std::f64::consts::PI - left_normal.angle_between(right_normal);
    assert!((apex_angle.to_degrees() - 60.0).abs() < 1e-4);
    let integrator = Integrator::for_scene(&scene);
    // A horizontal ray toward the left face, at the incidence of minimum deviation for 550 nm.
    let n_550 = f64::from(sellmeier.ior_at(550.0));
    let incidence = (n_550 * (apex_angle / 2.0).sin()).asin();
    // Rotate the inward normal (−left_normal) by the incidence angle about y, toward the apex side.
    let inward = -left_normal;
    let rotate = |v: DVec3, angle: f64| {
        DVec3::new(
            v.x * angle.cos() + v.z * angle.sin(),
            v.y,
            -v.x * angle.sin() + v.z * angle.cos(),
        )
    };
    let mut direction = rotate(inward, incidence);
    // Choose the rotation sense that bends toward the base: the ray must cross to the right face.
    if direction.z > inward.z {
        direction = rotate(inward, -incidence);
    }
    let target = DVec3::new(-0.3, 0.8, -0.17320);
    let origin = target - direction * 3.0;
    let ray = Ray::new(origin.as_vec3(), direction.as_vec3());
    let mut checked = 0;
    for u in [0.05f32, 0.3, 0.61, 0.9] {
        let wavelengths = SampledSpectrum::sample_wavelengths(u);
        let mut tree = TraceTree::default();
        let mut rng = Pcg32::new(1, 2);
        integrator.sample::<SampledSpectrum, TraceTree>(
            &scene,
            &ray,
            &wavelengths,
            &mut rng,
            &mut tree,
            &mut None,
        );
        let exits = exit_rays(&tree);
        assert_eq!(
            exits.len(),
            4,
            "one exit ray per wavelength:\n{}",
            tree.render_text()
        );
        for (wavelength_nm, exit) in exits {
            let n = f64::from(sellmeier.ior_at(wavelength_nm));
            let inside = snell(direction, left_normal, 1.0, n);
            let expected = snell(inside, -right_normal, n, 1.0);
            let error = exit.as_dvec3().angle_between(expected);
            assert!(
                error < 2e-6,
                "λ {wavelength_nm} nm: exit direction off by {error:e} rad"
            );
            let deviation = direction.angle_between(exit.as_dvec3());
            if (wavelength_nm - 550.0).abs() < 2.0 {
                // Near the design wavelength the deviation is the minimum, 2·asin(n·sin(A/2)) − A.
                let minimum = 2.0 * incidence - apex_angle;
                assert!(
                    (deviation - minimum).abs() < 1e-3,
                    "{deviation} vs {minimum}"
                );
            }
            // Every wavelength is deviated at least as much as the minimum deviation for its own index.
            let own_minimum = 2.0 * (n * (apex_angle / 2.0).sin()).asin() - apex_angle;
            assert!(deviation >= own_minimum - 1e-6);
            checked += 1;
        }
    }
    assert_eq!(checked, 16);
    // Blue bends more than red.
    let blue = f64::from(sellmeier.ior_at(450.0));
    let red = f64::from(sellmeier.ior_at(650.0));
    let deviation = |n: f64| {
        let inside = snell(direction, left_normal, 1.0, n);
        direction.angle_between(snell(inside, -right_normal, n, 1.0))
    };
    assert!(deviation(blue) > deviation(red) + 0.01);
}

#[test]
fn a_non_dispersive_glass_is_not_split() {
    let path = prism_scene("no-split", "ior = 1.5", "whitted", "");
    let (scene, plan) = built(&path);
    assert!(!plan.effects.iter().any(|u| u.effect == Effect::Dispersion));
    assert_eq!(RadianceMode::planned(&plan), RadianceMode::Rgb);
    let ray = Ray::new(
        Vec3::new(-3.0, 0.8, -0.5),
        Vec3::new(1.0, 0.0, 0.1).normalize(),
    );
    let wavelengths = SampledSpectrum::sample_wavelengths(0.2);
    let mut tree = TraceTree::default();
    Integrator::for_scene(&scene).sample::<SampledSpectrum, TraceTree>(
        &scene,
        &ray,
        &wavelengths,
        &mut Pcg32::new(1, 2),
        &mut tree,
        &mut None,
    );
    assert!(tree.nodes.iter().all(|n| n.wavelength_nm.is_none()));
}

/// Mean chroma of an image: how far pixels are from grey, `Σ (max − min) / Σ max` over pixels.
fn colourfulness(framebuffer: &prism::film::FrameBuffer) -> f64 {
    let (mut spread, mut total) = (0.0f64, 0.0f64);
    for y in 0..framebuffer.height {
        for x in 0..framebuffer.width {
            let c = framebuffer.radiance(x, y);
            let (max, min) = (c.r.max(c.g).max(c.b), c.r.min(c.g).min(c.b));
            spread += f64::from(max - min.max(0.0));
            total += f64::from(max);
        }
    }
    spread / total.max(1e-12)
}

/// A white slit light upstream of the prism's left face, on the minimum-deviation path: seen through the
/// prism (from [`EXIT_CAMERA`]), a dispersive glass spreads it into a spectrum.
const SLIT: &str = r#"
[[box]]
name = "white slit"
min = [-0.03, -0.7, -0.03]
max = [0.03, 2.3, 0.03]
transform = [{ translate = [-4.5, 0.0, 2.55] }]
material = "black"
emission = 4.0
[material.black.lambertian]
albedo = { color = 0.0 }
"#;

fn render_prism(name: &str, material: &str, integrator: &str, mode: RadianceMode) -> f64 {
    let path = prism_scene_seen_from(name, material, integrator, SLIT, EXIT_CAMERA);
    let (scene, _) = built(&path);
    let options = RenderOptions {
        threads: Some(2),
        progress: false,
        cancel: None,
        aovs: prism::film::aov_selection::AovSelection::ALL,
    };
    let result = mode
        .render(&scene, &Integrator::for_scene(&scene), &options)
        .expect("renders");
    assert_eq!(result.stats.non_finite_samples, 0);
    colourfulness(&result.framebuffer)
}

#[test]
fn a_dispersive_prism_makes_colour_in_both_integrators_and_a_plain_one_does_not() {
    for integrator in ["whitted", "path"] {
        let dispersive = render_prism(
            &format!("colour-{integrator}"),
            r#"ior = "dense-flint""#,
            integrator,
            RadianceMode::Spectral,
        );
        let plain = render_prism(
            &format!("grey-{integrator}"),
            "ior = 1.7847",
            integrator,
            RadianceMode::Spectral,
        );
        let rgb = render_prism(
            &format!("rgb-{integrator}"),
            r#"ior = "dense-flint""#,
            integrator,
            RadianceMode::Rgb,
        );
        assert!(
            dispersive > 3.0 * plain.max(0.02),
            "{integrator}: dispersive {dispersive} vs plain {plain}"
        );
        assert!(rgb < 0.05, "{integrator}: RGB cannot disperse, yet {rgb}");
    }
}

#[test]
fn forcing_rgb_on_a_dispersive_scene_warns_and_names_the_material() {
    let path = prism_scene("warn", r#"ior = "diamond""#, "whitted", "");
    let out = path.with_file_name("out.exr");
    let output = Command::new(env!("CARGO_BIN_EXE_prism"))
        .args(["render", path.to_str().expect("utf-8"), "-o"])
        .arg(&out)
        .args(["--spectral", "off", "--quiet", "--spp", "1"])
        .output()
        .expect("prism runs");
    assert!(output.status.success());
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(
        stderr.contains("does not simulate")
            && stderr.contains("dispersion")
            && stderr.contains("glass"),
        "{stderr}"
    );
    // Without forcing, the plan picks spectral radiance and records it.
    let (_, plan) = built(&path);
    assert_eq!(RadianceMode::planned(&plan), RadianceMode::Spectral);
    let json = prism::plan::plan_json(&plan);
    assert!(json.contains("\"radiance\": \"spectral\""), "{json}");
    assert!(json.contains("\"dispersion\""), "{json}");
}

#[test]
fn scene_errors_name_the_line_and_what_was_expected() {
    for (material, expected) in [
        (r#"ior = "unobtainium""#, "unknown medium"),
        ("ior = -1.5", "positive"),
        (
            r#"ior = "bk7"
dispersion = { abbe = 60 }"#,
            "already gives the index",
        ),
        ("dispersion = { abbe = 60 }", "needs ior"),
        (
            "ior = 1.5\ndispersion = { sellmeier = { b = [1.0], c_um2 = [0.01] } }",
            "leave out ior",
        ),
        (
            "dispersion = { sellmeier = { b = [1.0, 0.2], c_um2 = [0.01] } }",
            "same length",
        ),
        (
            "dispersion = { sellmeier = { b = [1.0], c_um2 = [0.25] } }",
            "resonance",
        ),
        ("dispersion = { wavelet = 3 }", "unknown variant"),
        ("absorption = 0.1", "needs ior"),
    ] {
        let path = prism_scene("errors", material, "whitted", "");
        let output = Command::new(env!("CARGO_BIN_EXE_prism"))
            .args(["info", path.to_str().expect("utf-8")])
            .output()
            .expect("prism runs");
        assert!(!output.status.success(), "{material}");
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert!(stderr.contains(expected), "{material}: {stderr}");
        assert!(stderr.contains("errors.toml:"), "{material}: {stderr}");
    }
}

#[test]
fn the_wavelengths_of_a_sample_are_what_the_tree_reports() {
    let w = SampledWavelengths::sample_visible(0.37);
    for i in 0..4 {
        assert_eq!(
            SampledSpectrum::wavelength_nm(&w, i),
            Some(w.wavelength_nm()[i])
        );
    }
    assert_eq!(
        SampledSpectrum::single_wavelength(2, 4.0).values,
        [0.0, 0.0, 4.0, 0.0]
    );
}
