//! The render plan and the ray counters: the plan's effects and integrator on shipped scenes (through
//! `prism info --json`), that counted renders spawn only the ray kinds the plan lists (no refracted rays
//! without transmissive materials, no reflected rays without mirrors, no shadow rays when every light is
//! shadowless), that an unused material adds nothing, that forcing the ray tree on the Cornell box warns
//! naming its area light, and that where the ray tree is exact the plan's image matches forced path tracing.

mod common;

use std::path::{Path, PathBuf};

use common::{ScratchFile, prism, scratch};

use prism::accel::Traversal;
use prism::compare::{CompareOptions, compare};
use prism::integrators::{Integrator, RayCounts, RayKind};
use prism::output::exr_read::LinearImage;
use prism::plan::{Effect, Plan};
use prism::radiance::Rgb;
use prism::render::{RenderOptions, render, render_counted};
use prism::scene::build::build;
use prism::scene::description::{IntegratorChoice, IntegratorKind};
use prism::scene::{Scene, load_description};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// A scene built from a file, at `width × height` and `spp`, its plan applied.
fn scene_at(path: &Path, width: u32, height: u32, spp: u32) -> (Scene, Plan) {
    let mut description = load_description(path).unwrap_or_else(|e| panic!("{e}"));
    description.settings.width = width;
    description.settings.height = height;
    description.settings.samples_per_pixel = spp;
    let mut scene = build(&description, Traversal::Bvh).expect("builds");
    let plan = prism::plan::apply(&mut scene);
    (scene, plan)
}

/// A TOML scene from text, written to a scratch file (removed, with its directory, when dropped).
fn toml_scene(name: &str, text: &str) -> ScratchFile {
    let path = scratch(name).file(format!("{name}.toml"));
    std::fs::write(&path, text).expect("scene written");
    path
}

const OPTIONS: RenderOptions = RenderOptions {
    threads: Some(2),
    progress: false,
    cancel: None,
    aovs: prism::film::aov_selection::AovSelection::ALL,
};

fn counts(scene: &Scene) -> RayCounts {
    render_counted::<Rgb>(scene, &Integrator::for_scene(scene), &OPTIONS)
        .expect("renders")
        .1
}

/// Every kind the render spawned is one the plan lists.
fn assert_within_plan(plan: &Plan, counts: &RayCounts) {
    for kind in RayKind::ALL {
        if counts.get(kind) > 0 {
            assert!(
                plan.rays.contains(&kind),
                "{} rays spawned ({}) but the plan lists {:?}",
                kind.name(),
                counts.get(kind),
                plan.rays
            );
        }
    }
}

const LAMBERT_HEADER: &str = r#"
[camera]
position = [0.0, 1.0, 5.0]
look_at = [0.0, 0.5, 0.0]
fov = 40.0
width = 24
height = 18

[render]
spp = 1
max_depth = 4

[material.grey.lambertian]
albedo = { color = 0.5 }

[[sphere]]
name = "ball"
center = [0.0, 0.6, 0.0]
radius = 0.6
material = "grey"
"#;

#[test]
fn scenes_without_transmissive_materials_spawn_no_refracted_rays() {
    for scene_file in ["scenes/mirrors.toml", "scenes/mitsuba/cornell-box.xml"] {
        let (scene, plan) = scene_at(&root().join(scene_file), 24, 18, 2);
        assert!(!plan.rays.contains(&RayKind::Refracted), "{scene_file}");
        let counts = counts(&scene);
        assert_eq!(counts.refracted, 0, "{scene_file}");
        assert!(counts.primary == 24 * 18 * 2, "{scene_file}");
        assert!(counts.bvh_nodes_visited > 0, "{scene_file}");
        assert_within_plan(&plan, &counts);
    }
    // Glass does refract, in both integrators.
    let (scene, plan) = scene_at(&root().join("scenes/whitted.toml"), 24, 18, 1);
    assert!(counts(&scene).refracted > 0);
    assert!(plan.rays.contains(&RayKind::Refracted));
    let (scene, _) = scene_at(&root().join("scenes/mitsuba/glass.xml"), 24, 18, 2);
    assert_eq!(scene.settings.integrator, IntegratorKind::Path);
    assert!(counts(&scene).refracted > 0);
}

#[test]
fn a_mirror_spawns_reflected_rays_and_a_scene_without_one_none() {
    // At max_depth 2 the ball cannot light itself through the mirror (that takes 3), so the ray tree is
    // exact; at 4 the plan path traces for that interreflection.
    let header = LAMBERT_HEADER.replace("max_depth = 4", "max_depth = 2");
    let with_mirror = toml_scene(
        "mirror",
        &format!(
            "{header}
[material.mirror.mirror]

[[sphere]]
center = [1.4, 0.6, 0.0]
radius = 0.6
material = \"mirror\"

[[point_light]]
position = [0.0, 4.0, 4.0]
intensity = 10.0
"
        ),
    );
    let without = toml_scene(
        "no-mirror",
        &format!(
            "{LAMBERT_HEADER}
[[point_light]]
position = [0.0, 4.0, 4.0]
intensity = 10.0
"
        ),
    );
    let (scene, plan) = scene_at(&with_mirror, 24, 18, 1);
    assert_eq!(plan.integrator, IntegratorKind::RayTree);
    let mirrored = counts(&scene);
    assert!(mirrored.reflected > 0);
    assert_within_plan(&plan, &mirrored);
    let deep = toml_scene(
        "mirror-deep",
        &std::fs::read_to_string(&with_mirror)
            .expect("read")
            .replace("max_depth = 2", "max_depth = 4"),
    );
    let (_, deep_plan) = scene_at(&deep, 24, 18, 1);
    assert_eq!(deep_plan.integrator, IntegratorKind::Path);
    assert!(
        deep_plan
            .effects
            .iter()
            .any(|u| u.effect == Effect::GlobalIllumination)
    );
    let (scene, plan) = scene_at(&without, 24, 18, 1);
    let plain = counts(&scene);
    assert_eq!(plain.reflected, 0);
    assert_eq!(plain.refracted + plain.continued + plain.path_bounces, 0);
    assert!(!plan.rays.contains(&RayKind::Reflected));
    assert_within_plan(&plan, &plain);
}

#[test]
fn shadowless_lights_spawn_no_shadow_rays() {
    let lights = |shadows: bool| {
        format!(
            "{LAMBERT_HEADER}
[[plane]]
normal = [0.0, 1.0, 0.0]
material = \"grey\"

[[point_light]]
position = [0.0, 4.0, 4.0]
intensity = 10.0
shadows = {shadows}

[[directional_light]]
direction = [0.3, -1.0, -0.2]
intensity = 0.5
shadows = {shadows}
"
        )
    };
    // The plane and the ball light each other: whitted is forced, so the plan warns but the ray tree runs.
    for (integrator, name) in [
        (IntegratorKind::RayTree, "tree"),
        (IntegratorKind::Path, "path"),
    ] {
        let shadowless = toml_scene(&format!("shadowless-{name}"), &lights(false));
        let shadowed = toml_scene(&format!("shadowed-{name}"), &lights(true));
        let run = |path: &Path| {
            let mut description = load_description(path).expect("loads");
            description.settings.integrator = integrator;
            description.settings.integrator_choice = IntegratorChoice::CommandLine;
            let scene = build(&description, Traversal::Bvh).expect("builds");
            (counts(&scene), Plan::for_scene(&scene))
        };
        let (none, plan) = run(&shadowless);
        assert_eq!(none.shadow, 0, "{name}");
        assert!(!plan.rays.contains(&RayKind::Shadow), "{name}");
        assert!(!plan.effects.iter().any(|u| u.effect == Effect::Shadows));
        assert_within_plan(&plan, &none);
        let (some, plan) = run(&shadowed);
        assert!(some.shadow > 0, "{name}");
        assert!(plan.effects.iter().any(|u| u.effect == Effect::Shadows));
        assert_within_plan(&plan, &some);
        // Shadow-casting lights over objects that all have `shadows = false`: nothing to test a shadow ray
        // against, so none is spawned.
        let casters_off = toml_scene(
            &format!("no-casters-{name}"),
            &lights(true).replace(
                "material = \"grey\"",
                "material = \"grey\"\nshadows = false",
            ),
        );
        let mut description = load_description(&casters_off).expect("loads");
        description.settings.integrator = integrator;
        description.settings.integrator_choice = IntegratorChoice::CommandLine;
        let scene = build(&description, Traversal::Bvh).expect("builds");
        assert!(!scene.has_shadow_casters);
        let plan = Plan::for_scene(&scene);
        let counted = counts(&scene);
        assert_eq!(counted.shadow, 0, "{name}");
        assert!(!plan.rays.contains(&RayKind::Shadow), "{name}");
        assert_within_plan(&plan, &counted);
    }
}

#[test]
fn an_unused_material_adds_no_effect() {
    let lit = format!(
        "{LAMBERT_HEADER}
[[point_light]]
position = [0.0, 4.0, 4.0]
intensity = 10.0

[[point_light]]
position = [0.0, 4.0, -4.0]
intensity = 0.0
"
    );
    let plain = toml_scene("plain", &lit);
    let with_unused = toml_scene(
        "unused",
        &format!(
            "{lit}
[material.glass.dielectric]
ior = 1.5
absorption = [1.0, 0.5, 0.2]

[material.shiny.mirror]
"
        ),
    );
    let (_, plain_plan) = scene_at(&plain, 8, 6, 1);
    let (_, unused_plan) = scene_at(&with_unused, 8, 6, 1);
    assert_eq!(plain_plan.effects, unused_plan.effects);
    assert_eq!(plain_plan.rays, unused_plan.rays);
    assert!(
        !unused_plan
            .findings
            .iter()
            .any(|f| f.source.contains("glass") || f.source.contains("shiny"))
    );
    // The dark light adds nothing either: one point light is named.
    let point = unused_plan
        .effects
        .iter()
        .find(|u| u.effect == Effect::PointLights)
        .expect("point lights");
    assert_eq!(point.sources, ["point light 1"]);
}

fn info_json(scene_file: &str) -> String {
    let output = prism(&[
        "info",
        root().join(scene_file).to_str().expect("utf-8"),
        "--json",
    ]);
    assert!(output.status.success(), "{scene_file}: {output:?}");
    String::from_utf8(output.stdout).expect("utf-8")
}

/// The value of `"effects": [...]` as a list of names.
fn effect_names(json: &str) -> Vec<String> {
    let start = json.find("\"effects\": [").expect("effects") + "\"effects\": [".len();
    let end = start + json[start..].find(']').expect("end of effects");
    json[start..end]
        .split(',')
        .map(|name| name.trim().trim_matches('"').to_owned())
        .filter(|name| !name.is_empty())
        .collect()
}

#[test]
fn info_json_gives_the_expected_integrator_and_effects() {
    let cases: [(&str, &str, &[&str], &[&str]); 4] = [
        (
            "scenes/whitted.toml",
            "whitted",
            &[
                "point_lights",
                "shadows",
                "reflection",
                "refraction",
                "total_internal_reflection",
                "textures",
                "classic_materials",
            ],
            &["area_lights", "global_illumination", "spectral_data"],
        ),
        (
            "scenes/mitsuba/cornell-box.xml",
            "path",
            &[
                "area_lights",
                "soft_shadows",
                "diffuse",
                "global_illumination",
            ],
            &["refraction", "reflection", "point_lights"],
        ),
        (
            "scenes/whitted.pov",
            "whitted",
            &["point_lights", "shadows", "reflection", "refraction"],
            &["area_lights", "global_illumination"],
        ),
        (
            "scenes/mitsuba/ray-tree-exact.xml",
            "whitted",
            &[
                "point_lights",
                "directional_lights",
                "reflection",
                "refraction",
            ],
            &["global_illumination", "area_lights"],
        ),
    ];
    for (scene_file, integrator, present, absent) in cases {
        let json = info_json(scene_file);
        assert!(
            json.contains(&format!("\"integrator\": \"{integrator}\"")),
            "{scene_file}: {json}"
        );
        // ray-tree-exact's copper sphere is Mitsuba's measured "Cu" preset: spectral data.
        let radiance = if scene_file.ends_with("ray-tree-exact.xml") {
            "spectral"
        } else {
            "rgb"
        };
        assert!(
            json.contains(&format!("\"radiance\": \"{radiance}\"")),
            "{scene_file}"
        );
        assert!(json.contains("\"reasons\": ["), "{scene_file}");
        let names = effect_names(&json);
        for name in present {
            assert!(
                names.iter().any(|n| n == name),
                "{scene_file}: {name} in {names:?}"
            );
        }
        for name in absent {
            assert!(
                !names.iter().any(|n| n == name),
                "{scene_file}: no {name} in {names:?}"
            );
        }
    }
}

#[test]
fn forcing_whitted_on_the_cornell_box_warns_naming_area_lights() {
    let dir = scratch("forced");
    let output = dir.join("cornell.exr");
    let run = prism(&[
        "render",
        root()
            .join("scenes/mitsuba/cornell-box.xml")
            .to_str()
            .expect("utf-8"),
        "--integrator",
        "whitted",
        "--width",
        "8",
        "--height",
        "8",
        "--spp",
        "1",
        "--quiet",
        "-o",
        output.to_str().expect("utf-8"),
    ]);
    assert!(run.status.success(), "{run:?}");
    let stderr = String::from_utf8_lossy(&run.stderr);
    let warning = stderr
        .lines()
        .find(|l| l.contains("(area_lights)"))
        .unwrap_or_else(|| panic!("no area-light warning in {stderr}"));
    assert!(
        warning.starts_with("warning: --integrator whitted"),
        "{warning}"
    );
    assert!(warning.contains("area light of 'light'"), "{warning}");
    assert!(
        stderr.contains("soft shadows from area lights (soft_shadows)"),
        "{stderr}"
    );
    // The auto plan path traces and warns about nothing.
    let auto = prism(&[
        "render",
        root()
            .join("scenes/mitsuba/cornell-box.xml")
            .to_str()
            .expect("utf-8"),
        "--width",
        "8",
        "--height",
        "8",
        "--spp",
        "1",
        "--quiet",
        "--stats-json",
        dir.join("stats.json").to_str().expect("utf-8"),
        "-o",
        output.to_str().expect("utf-8"),
    ]);
    assert!(auto.status.success(), "{auto:?}");
    assert!(!String::from_utf8_lossy(&auto.stderr).contains("warning"));
    let stats = std::fs::read_to_string(dir.join("stats.json")).expect("stats written");
    for key in [
        "\"rays\": {\"primary\": 64,",
        "\"seconds\": {\"load\": ",
        "\"integrator\": \"path\"",
    ] {
        assert!(stats.contains(key), "{key} in {stats}");
    }
}

fn image(scene: &Scene) -> LinearImage {
    let result = render::<Rgb>(scene, &Integrator::for_scene(scene), &OPTIONS).expect("renders");
    let fb = &result.framebuffer;
    let (width, height) = (
        scene.settings.width as usize,
        scene.settings.height as usize,
    );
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

#[test]
fn the_auto_plan_matches_forced_path_tracing_where_the_ray_tree_is_exact() {
    let path = root().join("scenes/mitsuba/ray-tree-exact.xml");
    let (auto, plan) = scene_at(&path, 80, 60, 4);
    assert_eq!(plan.integrator, IntegratorKind::RayTree);
    assert!(plan.dropped.is_empty());
    let (mut forced, _) = scene_at(&path, 80, 60, 256);
    forced.settings.integrator = IntegratorKind::Path;
    let tree_image = image(&auto);
    let path_image = image(&forced);
    let options = CompareOptions {
        downsample: 4,
        ..CompareOptions::default()
    };
    let comparison = compare(&path_image, &tree_image, &options).expect("same size");
    for channel in 0..3 {
        let ratio =
            comparison.test_channel_means[channel] / comparison.reference_channel_means[channel];
        assert!(
            (ratio - 1.0).abs() < 0.02,
            "channel {channel}: mean ratio {ratio}"
        );
    }
    eprintln!(
        "ray tree (4 spp) vs path tracing (256 spp), 4x4 blocks: relMAE {:.4}, channel means {:?} vs {:?}",
        comparison.relative_mean_absolute_error,
        comparison.test_channel_means,
        comparison.reference_channel_means
    );
    assert!(
        comparison.relative_mean_absolute_error < 0.05,
        "relMAE {}",
        comparison.relative_mean_absolute_error
    );
}

#[test]
fn a_closed_shape_seen_from_inside_calls_for_global_illumination() {
    // A camera and a light inside a two-sided diffuse dome: every point of it sees the rest, so the ray
    // tree is not exact there (it missed the 1/(1 − 0.8) interreflection).
    let dome = |origin: &str| {
        format!(
            r#"<scene version="3.0.0">
    <integrator type="path"><integer name="max_depth" value="-1"/></integrator>
    <sensor type="perspective">
        <float name="fov" value="60"/>
        <transform name="to_world"><lookat origin="{origin}" target="0, 0, -1" up="0, 1, 0"/></transform>
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/></film>
    </sensor>
    <emitter type="point"><point name="position" x="0" y="0.5" z="0"/><rgb name="intensity" value="5"/></emitter>
    <shape type="sphere">
        <float name="radius" value="3"/>
        <bsdf type="twosided"><bsdf type="diffuse"><rgb name="reflectance" value="0.8"/></bsdf></bsdf>
    </shape>
</scene>"#
        )
    };
    let path = scratch("dome").file("dome.xml");
    std::fs::write(&path, dome("0, 0, 0")).expect("scene written");
    let (_, plan) = scene_at(&path, 8, 8, 1);
    assert!(
        plan.effects
            .iter()
            .any(|u| u.effect == Effect::GlobalIllumination),
        "{:?}",
        plan.effect_names()
    );
    assert_eq!(plan.integrator, IntegratorKind::Path);
}

#[test]
fn mitsuba_depth_one_shows_only_emitters_in_both_integrators() {
    // Mitsuba's max_depth 1 is prism's 0: no lighting at all, whichever integrator runs.
    let path = root().join("scenes/mitsuba/ray-tree-exact.xml");
    for kind in [IntegratorKind::RayTree, IntegratorKind::Path] {
        let mut description = load_description(&path).expect("loads");
        description.settings.max_depth = 0;
        description.settings.width = 32;
        description.settings.height = 24;
        description.settings.samples_per_pixel = 2;
        description.settings.integrator = kind;
        let scene = build(&description, Traversal::Bvh).expect("builds");
        let fb = render::<Rgb>(&scene, &Integrator::for_scene(&scene), &OPTIONS)
            .expect("renders")
            .framebuffer;
        let brightest = fb
            .red
            .iter()
            .chain(&fb.green)
            .chain(&fb.blue)
            .fold(0.0f32, |a, &b| a.max(b));
        assert_eq!(
            brightest, 0.0,
            "{kind:?}: a scene of delta lights shows nothing at depth 0"
        );
    }
}

#[test]
fn spectral_data_makes_the_plan_pick_spectral_radiance() {
    // Measured conductors (Mitsuba's presets) and blackbody/tabulated emitters are spectral data: the
    // plan names each material and light that holds some and picks spectral radiance; a scene without
    // any stays RGB (the cases above).
    for (scene_file, sources) in [
        ("scenes/mitsuba/spectral-conductors.xml", 8),
        ("scenes/mitsuba/rough-conductors.xml", 5),
        ("scenes/mitsuba/ray-tree-exact.xml", 1),
        ("scenes/mitsuba/blackbody.xml", 4),
    ] {
        let json = info_json(scene_file);
        assert!(
            json.contains("\"radiance\": \"spectral\""),
            "{scene_file}: {json}"
        );
        let names = effect_names(&json);
        assert!(
            names.iter().any(|n| n == "spectral_data"),
            "{scene_file}: {names:?}"
        );
        let path = root().join(scene_file);
        let description = prism::scene::load_description(&path).expect("loads");
        let scene =
            prism::scene::build::build(&description, prism::accel::Traversal::Bvh).expect("builds");
        let found = prism::plan::findings::spectral_sources(&scene);
        assert_eq!(found.len(), sources, "{scene_file}: {found:?}");
        assert!(
            found
                .iter()
                .all(|f| f.effect == Effect::SpectralData && f.support.path),
            "{found:?}"
        );
    }
}
