//! Whole-pipeline checks through the library: closed-form radiance, BVH vs brute force, thread-count
//! determinism, and every bundled scene rendering finite images.

use std::path::Path;

use prism::accel::Traversal;
use prism::film::FrameBuffer;
use prism::film::aov_selection::AovSelection;
use prism::integrators::Integrator;
use prism::radiance::Rgb;
use prism::render::{RenderOptions, render};
use prism::scene::{SceneDescription, build::build, load_description};

fn scene_path(name: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenes")
        .join(name)
}

fn load(name: &str, width: u32, height: u32, spp: u32) -> SceneDescription {
    let mut description = load_description(&scene_path(name)).expect("bundled scene loads");
    description.settings.width = width;
    description.settings.height = height;
    description.settings.samples_per_pixel = spp;
    description
}

fn render_description(
    description: &SceneDescription,
    traversal: Traversal,
    threads: usize,
) -> FrameBuffer {
    render_selected(description, traversal, threads, AovSelection::ALL)
}

fn render_selected(
    description: &SceneDescription,
    traversal: Traversal,
    threads: usize,
    aovs: AovSelection,
) -> FrameBuffer {
    let scene = build(description, traversal).expect("scene builds");
    let integrator = Integrator::for_scene(&scene);
    let options = RenderOptions {
        threads: Some(threads),
        progress: false,
        cancel: None,
        aovs,
    };
    let result = render::<Rgb>(&scene, &integrator, &options).expect("render runs");
    assert!(result.stats.complete());
    assert_eq!(result.stats.non_finite_samples, 0);
    result.framebuffer
}

/// The camera of [`mitsuba_scene`]: looking at the origin from `origin` with `up`, `fov` degrees wide,
/// `extra` more sensor properties, `spp` independent samples a pixel on a `size`² film.
struct XmlCamera<'a> {
    fov: f32,
    origin: &'a str,
    up: &'a str,
    extra: &'a str,
    spp: u32,
    size: u32,
}

/// A Mitsuba 3 scene for these tests: the `integrator` element, the `camera`, then `body`.
fn mitsuba_scene(integrator: &str, camera: &XmlCamera, body: &str) -> String {
    let XmlCamera {
        fov,
        origin,
        up,
        extra,
        spp,
        size,
    } = camera;
    format!(
        r#"<scene version="3.0.0">
    {integrator}
    <sensor type="perspective">
        <float name="fov" value="{fov}"/>{extra}
        <transform name="to_world"><lookat origin="{origin}" target="0, 0, 0" up="{up}"/></transform>
        <sampler type="independent"><integer name="sample_count" value="{spp}"/></sampler>
        <film type="hdrfilm"><integer name="width" value="{size}"/><integer name="height" value="{size}"/></film>
    </sensor>
    {body}
</scene>"#
    )
}

/// Renders a Mitsuba scene's text with one thread.
fn render_mitsuba(text: &str) -> FrameBuffer {
    let description =
        prism::scene::mitsuba::parse(text, Path::new("test.xml")).unwrap_or_else(|e| panic!("{e}"));
    render_description(&description, Traversal::Bvh, 1)
}

#[test]
fn lambertian_sphere_centre_pixel_matches_closed_form() {
    let description = load("analytic-lambert.toml", 101, 101, 16);
    let fb = render_description(&description, Traversal::Bvh, 2);
    // ρ/π · I · cos θ / d², with ρ = 0.5, I = 10, cos θ = 1 at the centre, d = 4.
    let expected = 0.5 / std::f32::consts::PI * 10.0 / 16.0;
    let centre = fb.radiance(50, 50);
    for value in [centre.r, centre.g, centre.b] {
        // The pixel footprint spans a tiny range of cos θ and d: allow 0.1 %.
        assert!(
            (value - expected).abs() / expected < 1e-3,
            "centre pixel {value}, expected {expected}"
        );
    }
    // Off-centre, cos θ and d change together: check a pixel against the exact formula for its centre ray.
    let scene = build(&description, Traversal::Bvh).expect("builds");
    let ray = scene.camera.generate_ray(60.5, 50.5);
    let hit = prism::shapes::Sphere::new(glam::DVec3::ZERO, 1.0, &prism::math::Transform::IDENTITY)
        .intersect(&ray, f32::INFINITY)
        .expect("pixel 60 sees the sphere");
    let point = ray.at(hit.t);
    let to_light = glam::Vec3::new(0.0, 0.0, 5.0) - point;
    let cos = point.normalize().dot(to_light.normalize());
    let exact = 0.5 / std::f32::consts::PI * 10.0 * cos / to_light.length_squared();
    let value = fb.radiance(60, 50).g;
    assert!(
        (value - exact).abs() / exact < 5e-3,
        "pixel (60, 50) {value}, expected {exact}"
    );
    // The background corner is exactly zero and has zero coverage.
    assert_eq!(fb.radiance(0, 0), Rgb::BLACK);
    assert_eq!(fb.alpha[0], 0.0);
    assert_eq!(fb.alpha[50 * 101 + 50], 1.0);
}

#[test]
fn alpha_is_coverage_unless_escaping_camera_rays_show_a_background() {
    // A black background: alpha is the sphere's coverage, partial along its silhouette, and the colour
    // there is premultiplied (nothing from the background in it).
    let mut description = load("analytic-lambert.toml", 21, 21, 16);
    let coverage = render_description(&description, Traversal::Bvh, 1);
    assert_eq!(coverage.alpha[0], 0.0);
    assert_eq!(coverage.alpha[10 * 21 + 10], 1.0);
    assert!(
        coverage.alpha.iter().any(|&a| a > 0.0 && a < 1.0),
        "some silhouette pixel is partly covered"
    );
    // A coloured background is part of the image: every pixel is opaque and the corner shows it.
    description.background = Rgb::new(0.2, 0.3, 0.4);
    let opaque = render_description(&description, Traversal::Bvh, 1);
    assert!(opaque.alpha.iter().all(|&a| a == 1.0));
    assert_eq!(opaque.radiance(0, 0), Rgb::new(0.2, 0.3, 0.4));
    // The path tracer under a constant environment: opaque where camera rays see it, coverage where
    // `hide_emitters` leaves it out (Mitsuba's rule).
    let camera = XmlCamera {
        fov: 35.0,
        origin: "0, 0, 4",
        up: "0, 1, 0",
        extra: "",
        spp: 4,
        size: 12,
    };
    for (hide, corner_alpha) in [(false, 1.0), (true, 0.0)] {
        let fb = render_mitsuba(&mitsuba_scene(
            &format!(
                r#"<integrator type="path"><boolean name="hide_emitters" value="{hide}"/></integrator>"#
            ),
            &camera,
            r#"<emitter type="constant"><rgb name="radiance" value="1"/></emitter>
    <shape type="sphere"><bsdf type="diffuse"/></shape>"#,
        ));
        assert_eq!(fb.alpha[0], corner_alpha, "hide_emitters = {hide}");
        assert_eq!(fb.alpha[6 * 12 + 6], 1.0, "hide_emitters = {hide}");
    }
}

#[test]
fn hidden_emitters_are_transparent_to_camera_rays() {
    // An emitting sphere in front of a white wall it lights. Seen, the centre pixel is its radiance;
    // hidden (Mitsuba 3's `hide_emitters`), the camera ray goes through it to the wall behind, 5 units
    // away, which it lights.
    let render_xml = |hide: bool| {
        render_mitsuba(&mitsuba_scene(
            &format!(
                r#"<integrator type="path"><boolean name="hide_emitters" value="{hide}"/></integrator>"#
            ),
            &XmlCamera {
                fov: 30.0,
                origin: "0, 0, 4",
                up: "0, 1, 0",
                extra: "",
                spp: 16,
                size: 9,
            },
            r#"<shape type="sphere">
        <float name="radius" value="0.5"/>
        <emitter type="area"><rgb name="radiance" value="5"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="3"/><translate z="-1"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.8"/></bsdf>
    </shape>"#,
        ))
    };
    let centre = 4 * 9 + 4;
    let seen = render_xml(false);
    assert!(
        (seen.green[centre] - 5.0).abs() < 1e-3,
        "seen: {}",
        seen.green[centre]
    );
    assert!(
        (seen.depth[centre] - 3.5).abs() < 0.05,
        "seen: depth {}",
        seen.depth[centre]
    );
    let hidden = render_xml(true);
    assert!(
        hidden.green[centre] > 0.01 && hidden.green[centre] < 1.0,
        "hidden: the lit wall, {}",
        hidden.green[centre]
    );
    assert!(
        (hidden.depth[centre] - 5.0).abs() < 0.02,
        "hidden: depth {}",
        hidden.depth[centre]
    );
    assert_eq!(hidden.alpha[centre], 1.0);
}

#[test]
fn a_traced_shadow_ray_carries_its_lights_share_and_its_blockers_distance() {
    use prism::integrators::trace_record::NodeKind;
    // The closed-form sphere: one light, no ambient, so the light's share is all of the hit's local
    // light, and its contribution the pixel's.
    let description = load("analytic-lambert.toml", 101, 101, 1);
    let scene = build(&description, Traversal::Bvh).expect("builds");
    let integrator = Integrator::for_scene(&scene);
    let (tree, sample) = prism::render::trace_pixel::<Rgb>(&scene, &integrator, 50, 50, 0);
    let shadow = tree
        .nodes
        .iter()
        .find(|n| n.kind == NodeKind::Shadow)
        .expect("a shadow ray");
    let primary = &tree.nodes[shadow.parent.expect("a parent")];
    assert!((shadow.contribution.g - primary.local.g).abs() < 1e-6 * primary.local.g);
    assert!((shadow.contribution.g - sample.radiance.g).abs() < 1e-6 * sample.radiance.g);
    assert!(shadow.weight > 0.0 && shadow.weight < 1.0);
    // A blocker between the hit and the light: the shadow ray ends on it, not at the light.
    let text = r#"
[camera]
position = [5.0, 0.0, 0.0]
look_at = [0.0, 0.0, 0.0]
up = [0.0, 0.0, 1.0]
width = 11
height = 11

[material.grey.lambertian]
albedo = { color = 0.5 }

[[sphere]]
center = [0.0, 0.0, 0.0]
radius = 1.0
material = "grey"

[[sphere]]
center = [2.0, 0.0, 2.0]
radius = 0.5
material = "grey"

[[point_light]]
position = [3.0, 0.0, 4.0]
intensity = 10.0
"#;
    let description = prism::scene::toml_format::parse(text, Path::new("blocked.toml"))
        .unwrap_or_else(|e| panic!("{e}"));
    let scene = build(&description, Traversal::Bvh).expect("builds");
    let integrator = Integrator::for_scene(&scene);
    let (tree, _) = prism::render::trace_pixel::<Rgb>(&scene, &integrator, 5, 5, 0);
    let shadow = tree
        .nodes
        .iter()
        .find(|n| n.kind == NodeKind::Shadow)
        .expect("a shadow ray");
    // From (1, 0, 0) toward the light at (3, 0, 4), √20 away, through the small sphere's centre
    // halfway: its near side is √5 − 0.5 along (up to where in the pixel the one sample falls).
    assert!(shadow.hit.contains("blocked by"), "{}", shadow.hit);
    let expected = 5f32.sqrt() - 0.5;
    assert!(
        (shadow.distance - expected).abs() < 0.06,
        "{}",
        shadow.distance
    );
    assert_eq!(shadow.contribution, Rgb::BLACK);
}

#[test]
fn mitsuba_clip_planes_cut_what_the_camera_sees() {
    // Along the centre ray: an emitting sphere (radiance 2) from 3.5 to 4.5, an emitting wall
    // (radiance 1) at 5. A near plane past the sphere shows the wall; a far plane before the wall then
    // leaves nothing; Mitsuba's defaults (0.01, 10⁴) cut neither.
    let centre = |clip: &str| {
        let camera = XmlCamera {
            fov: 10.0,
            origin: "0, 0, 4",
            up: "0, 1, 0",
            extra: clip,
            spp: 4,
            size: 5,
        };
        render_mitsuba(&mitsuba_scene(
            r#"<integrator type="path"/>"#,
            &camera,
            r#"<shape type="sphere"><float name="radius" value="0.5"/><emitter type="area"><rgb name="radiance" value="2"/></emitter></shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="3"/><translate z="-1"/></transform>
        <emitter type="area"><rgb name="radiance" value="1"/></emitter>
    </shape>"#,
        ))
        .green[2 * 5 + 2]
    };
    assert!((centre("") - 2.0).abs() < 1e-3, "{}", centre(""));
    let near = r#"<float name="near_clip" value="4.6"/>"#;
    assert!((centre(near) - 1.0).abs() < 1e-3, "{}", centre(near));
    let both = r#"<float name="near_clip" value="4.6"/><float name="far_clip" value="4.9"/>"#;
    assert_eq!(centre(both), 0.0);
}

#[test]
fn a_flipped_disk_light_shines_the_other_way() {
    // A disk emitter faces +z; the camera below it, looking up, sees its back, which does not emit,
    // unless flip_normals turns it over (Mitsuba's flipped disk: the normal negated, the uv kept).
    let centre = |flip: bool| {
        let camera = XmlCamera {
            fov: 30.0,
            origin: "0, 0, -4",
            up: "0, 1, 0",
            extra: "",
            spp: 4,
            size: 9,
        };
        render_mitsuba(&mitsuba_scene(
            r#"<integrator type="path"/>"#,
            &camera,
            &format!(
                r#"<shape type="disk">
        <boolean name="flip_normals" value="{flip}"/>
        <emitter type="area"><rgb name="radiance" value="3"/></emitter>
    </shape>"#
            ),
        ))
        .green[4 * 9 + 4]
    };
    assert_eq!(centre(false), 0.0);
    assert!((centre(true) - 3.0).abs() < 1e-3, "{}", centre(true));
}

#[test]
fn anisotropic_roughness_turns_with_the_surface() {
    // A square rough conductor under a point light, its roughness 0.02 along u and 0.5 along v; turned a
    // quarter turn about its normal with the two swapped, it is the same surface (u now runs where v
    // did), so the image is the same. A shading frame built from the normal alone would not turn with it
    // and render a different highlight.
    let render_xml = |angle: f32, alpha_u: f32, alpha_v: f32| {
        let camera = XmlCamera {
            fov: 40.0,
            origin: "0, -2, 3",
            up: "0, 0, 1",
            extra: "",
            spp: 4,
            size: 32,
        };
        render_mitsuba(&mitsuba_scene(
            r#"<integrator type="path"><integer name="max_depth" value="2"/></integrator>"#,
            &camera,
            &format!(
                r#"<emitter type="point"><point name="position" x="0.5" y="1" z="2"/><rgb name="intensity" value="10"/></emitter>
    <shape type="rectangle">
        <transform name="to_world"><rotate z="1" angle="{angle}"/></transform>
        <bsdf type="roughconductor">
            <string name="distribution" value="ggx"/>
            <float name="alpha_u" value="{alpha_u}"/><float name="alpha_v" value="{alpha_v}"/>
        </bsdf>
    </shape>"#
            ),
        ))
    };
    let upright = render_xml(0.0, 0.02, 0.5);
    let turned = render_xml(90.0, 0.5, 0.02);
    let unswapped = render_xml(90.0, 0.02, 0.5);
    let difference = |a: &FrameBuffer, b: &FrameBuffer| {
        let total: f64 = a.green.iter().map(|&v| f64::from(v)).sum();
        let error: f64 = a
            .green
            .iter()
            .zip(&b.green)
            .map(|(x, y)| f64::from((x - y).abs()))
            .sum();
        error / total
    };
    assert!(
        upright.green.iter().any(|&v| v > 0.0),
        "the highlight is in the image"
    );
    let same = difference(&upright, &turned);
    assert!(
        same < 1e-4,
        "turned and swapped: relative difference {same:e}"
    );
    let other = difference(&upright, &unswapped);
    assert!(other > 0.05, "turned alone: relative difference {other:e}");
}

#[test]
fn bvh_and_brute_force_give_identical_images() {
    for name in [
        "whitted.toml",
        "mesh.toml",
        "physical.toml",
        "quadrics.toml",
    ] {
        let description = load(name, 96, 64, 2);
        let with_bvh = render_description(&description, Traversal::Bvh, 2);
        let brute = render_description(&description, Traversal::BruteForce, 2);
        assert_eq!(with_bvh, brute, "{name}: BVH and brute force differ");
    }
}

#[test]
fn image_is_bit_identical_for_any_thread_count() {
    let description = load("whitted.toml", 80, 60, 3);
    let one = render_description(&description, Traversal::Bvh, 1);
    let two = render_description(&description, Traversal::Bvh, 2);
    let five = render_description(&description, Traversal::Bvh, 5);
    assert_eq!(one, two);
    assert_eq!(one, five);
    // A different seed gives a different (jittered) image.
    let mut reseeded = description.clone();
    reseeded.settings.seed = 7;
    assert_ne!(render_description(&reseeded, Traversal::Bvh, 2), one);
}

#[test]
fn a_render_resolves_only_the_aov_planes_it_selects() {
    // The default scene has hits, misses and glass, so every AOV plane of a full render holds non-zero values.
    let description = load("whitted.toml", 40, 30, 2);
    let all = render_selected(&description, Traversal::Bvh, 2, AovSelection::ALL);
    let some = render_selected(
        &description,
        Traversal::Bvh,
        2,
        AovSelection::parse("depth,variance").expect("a selection"),
    );
    let none = render_selected(&description, Traversal::Bvh, 2, AovSelection::NONE);
    let nonzero = |plane: &[f32]| plane.iter().any(|&v| v != 0.0);
    for plane in all.albedo.iter().chain(&all.normal).chain(&all.variance) {
        assert!(nonzero(plane));
    }
    assert!(nonzero(&all.depth));
    // Beauty, alpha and sample counts never depend on the selection.
    for fb in [&some, &none] {
        assert_eq!(
            (&fb.red, &fb.green, &fb.blue, &fb.alpha, &fb.sample_counts),
            (
                &all.red,
                &all.green,
                &all.blue,
                &all.alpha,
                &all.sample_counts
            )
        );
    }
    // Selected planes are the full render's; the others stay zero.
    assert_eq!((&some.depth, &some.variance), (&all.depth, &all.variance));
    for plane in some.albedo.iter().chain(&some.normal) {
        assert!(!nonzero(plane));
    }
    for plane in none
        .albedo
        .iter()
        .chain(&none.normal)
        .chain(&none.variance)
        .chain(std::iter::once(&none.depth))
    {
        assert!(!nonzero(plane));
    }
    // Under a target error the variance planes hold the stratified estimates, and only where selected.
    let mut adaptive = load("whitted.toml", 24, 18, 32);
    adaptive.settings.target_error = Some(0.1);
    let with_variance = render_selected(&adaptive, Traversal::Bvh, 2, AovSelection::ALL);
    let without = render_selected(&adaptive, Traversal::Bvh, 2, AovSelection::NONE);
    assert!(with_variance.variance.iter().all(|plane| nonzero(plane)));
    assert!(without.variance.iter().all(|plane| !nonzero(plane)));
    assert_eq!(without.red, with_variance.red);
}

#[test]
fn a_cancelled_render_leaves_unreached_pixels_empty() {
    let description = load("whitted.toml", 40, 30, 2);
    let scene = build(&description, Traversal::Bvh).expect("scene builds");
    let integrator = Integrator::for_scene(&scene);
    let options = RenderOptions {
        threads: Some(2),
        progress: false,
        cancel: Some(std::sync::Arc::new(std::sync::atomic::AtomicBool::new(
            true,
        ))),
        aovs: AovSelection::ALL,
    };
    let result = render::<Rgb>(&scene, &integrator, &options).expect("render runs");
    assert!(!result.stats.complete());
    assert_eq!(result.stats.tiles_completed, 0);
    let fb = result.framebuffer;
    assert!(fb.sample_counts.iter().all(|&n| n == 0));
    assert!(
        fb.red
            .iter()
            .chain(&fb.alpha)
            .chain(&fb.depth)
            .all(|&v| v == 0.0)
    );
}

#[test]
fn every_bundled_scene_renders_finite_images() {
    let directory = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes");
    let mut names = Vec::new();
    for entry in std::fs::read_dir(&directory).expect("scenes/ exists") {
        let path = entry.expect("entry").path();
        if path.extension().and_then(|e| e.to_str()) != Some("toml") {
            continue;
        }
        let name = path
            .file_name()
            .and_then(|n| n.to_str())
            .expect("utf-8 name")
            .to_owned();
        let fb = render_description(&load(&name, 48, 32, 1), Traversal::Bvh, 2);
        let all = fb
            .red
            .iter()
            .chain(&fb.green)
            .chain(&fb.blue)
            .chain(&fb.depth);
        assert!(
            all.clone().all(|v| v.is_finite() && *v >= 0.0),
            "{name}: non-finite or negative pixel"
        );
        assert!(
            fb.red
                .iter()
                .chain(&fb.green)
                .chain(&fb.blue)
                .any(|&v| v > 0.0),
            "{name}: image is black"
        );
        names.push(name);
    }
    for expected in ["whitted.toml", "quadrics.toml", "mesh.toml"] {
        assert!(
            names.iter().any(|n| n == expected),
            "{expected} not among {names:?}"
        );
    }
    assert!(
        names.len() >= 7,
        "expected the bundled scenes, found {names:?}"
    );
}

#[test]
fn depth_limit_truncates_the_mirror_corridor() {
    // Deeper trees see more reflections of the lit sphere: the image gets brighter with depth and
    // stops changing once the cutoff prunes every branch.
    let mut description = load("mirrors.toml", 64, 36, 1);
    let mut sums = Vec::new();
    for depth in [1, 2, 4, 12] {
        description.settings.max_depth = depth;
        let fb = render_description(&description, Traversal::Bvh, 2);
        sums.push(fb.red.iter().map(|&v| f64::from(v)).sum::<f64>());
    }
    assert!(
        sums[0] < sums[1] && sums[1] < sums[2] && sums[2] < sums[3],
        "{sums:?}"
    );
}

#[test]
#[ignore = "slow tier: full-resolution default scene, run with `cargo test --release -- --ignored`"]
fn full_resolution_default_scene_bvh_matches_brute_force() {
    let description = load("whitted.toml", 640, 480, 1);
    let with_bvh = render_description(&description, Traversal::Bvh, 2);
    let brute = render_description(&description, Traversal::BruteForce, 2);
    assert_eq!(with_bvh, brute);
}

#[test]
fn bundled_icosphere_is_closed_and_faces_outward() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/meshes/icosphere.obj");
    let triangles = prism::scene::obj::load_file(&path).expect("mesh loads");
    assert_eq!(triangles.len(), 320);
    for t in &triangles {
        let [a, b, c] = t.vertices();
        let geometric = (b - a).cross(c - a);
        let normals = t.normals().expect("the file has vertex normals");
        assert!(
            normals.iter().all(|n| n.dot(geometric) > 0.0),
            "a face winds inward"
        );
    }
    // Watertight: rays from the centre toward every vertex (exactly at shared corners) all hit.
    let shapes: Vec<prism::shapes::Shape> = triangles
        .iter()
        .cloned()
        .map(prism::shapes::Shape::Triangle)
        .collect();
    let aggregate = prism::accel::Aggregate::new(shapes, Traversal::Bvh);
    for t in &triangles {
        for v in t.vertices() {
            let ray = prism::math::Ray::new(glam::Vec3::ZERO, v.normalize());
            assert!(
                aggregate
                    .closest_hit(&ray, f32::INFINITY, |_| true)
                    .is_some(),
                "ray through vertex {v} escaped"
            );
        }
    }
}

#[test]
fn wide_reconstruction_filters_normalise_and_stay_deterministic() {
    use prism::reconstruction_filter::ReconstructionFilter;
    // A scene that sees only its background: every filter must give exactly the background, borders
    // included (weights are normalised per pixel).
    let mut empty = load("whitted.toml", 37, 23, 4);
    empty.objects.clear();
    for filter in [ReconstructionFilter::TENT, ReconstructionFilter::GAUSSIAN] {
        empty.settings.filter = filter;
        let fb = render_description(&empty, Traversal::Bvh, 2);
        let background = empty.background;
        for y in 0..23 {
            for x in 0..37 {
                let c = fb.radiance(x, y);
                for (value, expected) in [
                    (c.r, background.r),
                    (c.g, background.g),
                    (c.b, background.b),
                ] {
                    assert!(
                        (value - expected).abs() < 1e-6,
                        "{filter:?} at ({x}, {y}): {c:?}"
                    );
                }
            }
        }
    }
    // Splatting across tile borders merges in a fixed order: thread counts give identical images, and the
    // Gaussian visibly differs from the box filter at edges.
    let mut scene = load("whitted.toml", 48, 36, 4);
    scene.settings.filter = ReconstructionFilter::GAUSSIAN;
    let one = render_description(&scene, Traversal::Bvh, 1);
    let three = render_description(&scene, Traversal::Bvh, 3);
    assert_eq!(one.red, three.red);
    assert_eq!(one.blue, three.blue);
    scene.settings.filter = ReconstructionFilter::Box;
    let boxed = render_description(&scene, Traversal::Bvh, 2);
    let differing = one
        .red
        .iter()
        .zip(&boxed.red)
        .filter(|(a, b)| (*a - *b).abs() > 1e-3)
        .count();
    assert!(differing > 100, "only {differing} pixels changed");
}

#[test]
fn ray_tree_sees_emitters_and_the_environment() {
    // An emissive black sphere under a constant environment: the ray tree shows the emitter's radiance
    // where it is seen and the environment (not the background) where rays escape; with no next-event
    // estimation toward either, the black sphere's own shading stays zero.
    let text = r#"
[camera]
position = [0, 0, 5]
look_at = [0, 0, 0]
width = 21
height = 21
fov = 40

[render]
spp = 1

[material.black.lambertian]
albedo = { color = 0 }

[[sphere]]
center = [0, 0, 0]
radius = 1
material = "black"
emission = [2, 3, 4]

[environment]
radiance = [0.1, 0.2, 0.3]
"#;
    let description =
        prism::scene::toml_format::parse(text, Path::new("emitters.toml")).expect("valid scene");
    let fb = render_description(&description, Traversal::Bvh, 1);
    assert_eq!(fb.radiance(10, 10), Rgb::new(2.0, 3.0, 4.0));
    assert_eq!(fb.radiance(0, 0), Rgb::new(0.1, 0.2, 0.3));
    // Seen from inside, the sphere's back faces do not emit (one-sided, as Mitsuba's area emitter).
    let mut inside = description.clone();
    inside.camera.position = glam::Vec3::new(0.0, 0.0, 0.5);
    let fb = render_description(&inside, Traversal::Bvh, 1);
    assert_eq!(fb.radiance(10, 10), Rgb::BLACK);
}

#[test]
fn path_tracer_matches_the_closed_form_lambert_pixel() {
    // One Lambertian sphere under one point light: nothing to interreflect, so the path tracer's
    // next-event estimate is exact, ρ/π · I · cos θ / d² at the centre, as for the ray tree.
    let mut description = load("analytic-lambert.toml", 101, 101, 16);
    description.settings.integrator = prism::scene::description::IntegratorKind::Path;
    let fb = render_description(&description, Traversal::Bvh, 2);
    let expected = 0.5 / std::f32::consts::PI * 10.0 / 16.0;
    let centre = fb.radiance(50, 50);
    for value in [centre.r, centre.g, centre.b] {
        assert!(
            (value - expected).abs() / expected < 1e-3,
            "centre pixel {value}, expected {expected}"
        );
    }
}

#[test]
fn filtered_shadows_through_a_few_spheres_in_one_pass_match_the_walk() {
    // Every kind of crossing a shadow ray can make through spheres and planes: a checkered filter, a fading interior,
    // a sphere inside another, an index-matched dielectric that absorbs, an opaque sphere inside a glass
    // one (its shadow rays leave a sphere they never entered), a light inside a sphere, and an opaque
    // sphere behind glass. The few-spheres search lists a shadow ray's crossings in one pass; brute force
    // walks them with one query from each crossing to the next. Both follow one line, from different
    // origins, so they may differ by rounding alone.
    let text = r#"
background = [0.1, 0.1, 0.1]
ambient_light = 0.2

[camera]
position = [0.0, 3.0, 9.0]
look_at = [0.0, 0.8, 0.0]
fov = 45.0
width = 96
height = 72

[render]
spp = 2
max_depth = 6

[material.floor.classic]
pigment = { checker = { even = [0.9, 0.9, 0.9], odd = [0.3, 0.5, 0.8] } }
diffuse = 0.8

[material.checkered_glass.classic]
pigment = { checker = { even = [1.0, 0.6, 0.3], odd = [0.4, 0.9, 1.0], transform = [{ scale = 0.4 }] }, filter = 0.7, transmit = 0.2 }
diffuse = 0.1
interior = { ior = 1.4 }

[material.fading_glass.classic]
pigment = { color = [1.0, 1.0, 1.0], filter = 0.9 }
diffuse = 0.05
interior = { ior = 1.5, fade_distance = 0.8, fade_power = 2.0, fade_color = [0.9, 0.4, 0.2] }

[material.clear_absorbing.dielectric]
ior = 1.0
absorption = [0.3, 0.1, 0.6]

[material.opaque.classic]
pigment = { color = [0.8, 0.3, 0.2] }
diffuse = 0.7
phong = 0.4

[material.window.classic]
pigment = { checker = { even = [1.0, 0.9, 0.6], odd = [0.6, 0.8, 1.0] }, filter = 0.6, transmit = 0.3 }
diffuse = 0.0
interior = { ior = 1.0 }

[[plane]]
normal = [0.0, 1.0, 0.0]
material = "floor"

# A filtered checkered plane between the spheres and the lights, its inside (above) holding both lights:
# shadow rays enter it and end inside.
[[plane]]
normal = [0.0, -1.0, 0.0]
offset = -3.7
material = "window"

[[sphere]]
center = [-2.0, 1.2, 0.0]
radius = 1.2
material = "checkered_glass"

[[sphere]]
center = [0.6, 1.3, -0.5]
radius = 1.3
material = "fading_glass"

[[sphere]]
center = [0.6, 1.3, -0.5]
radius = 0.5
material = "opaque"

[[sphere]]
center = [-2.0, 1.2, 0.0]
radius = 0.6
material = "fading_glass"

[[sphere]]
center = [2.6, 0.9, 1.2]
radius = 0.9
material = "clear_absorbing"

[[sphere]]
center = [2.0, 3.5, -2.5]
radius = 0.5
material = "opaque"

[[sphere]]
center = [-1.0, 5.0, 2.0]
radius = 1.0
material = "fading_glass"

[[point_light]]
position = [-1.0, 5.0, 2.0]
intensity = 0.8

[[point_light]]
position = [5.0, 6.0, -5.0]
intensity = 0.6
"#;
    let description = prism::scene::toml_format::parse(text, Path::new("spheres.toml"))
        .unwrap_or_else(|e| panic!("{e}"));
    let scene = build(&description, Traversal::Bvh).expect("builds");
    assert!(
        scene.aggregate.bounding_spheres().is_some(),
        "the scene is searched as a few spheres"
    );
    let one_pass = render_description(&description, Traversal::Bvh, 2);
    let walk = render_description(&description, Traversal::BruteForce, 2);
    let planes = |fb: &FrameBuffer| [fb.red.clone(), fb.green.clone(), fb.blue.clone()].concat();
    let (one_pass, walk) = (planes(&one_pass), planes(&walk));
    let largest = one_pass
        .iter()
        .zip(&walk)
        .map(|(a, b)| (a - b).abs() / b.abs().max(1e-3))
        .fold(0.0f32, f32::max);
    assert!(largest <= 1e-5, "one pass and walk differ by {largest:e}");
    // The transparent spheres' shadows are in the image: without them, it differs.
    let shadowless_text = text.replace(
        "material = \"checkered_glass\"",
        "material = \"checkered_glass\"\nshadows = false",
    );
    let shadowless =
        prism::scene::toml_format::parse(&shadowless_text, Path::new("shadowless.toml"))
            .unwrap_or_else(|e| panic!("{e}"));
    let shadowless = planes(&render_description(&shadowless, Traversal::Bvh, 2));
    let brighter = shadowless
        .iter()
        .zip(&one_pass)
        .filter(|(unshadowed, filtered)| **unshadowed > **filtered * 1.02)
        .count();
    assert!(
        brighter > 100,
        "{brighter} values lit more without the shadows"
    );
}
