//! The classic model against values POV-Ray 3.7.0.10 itself rendered. Each case is a one-pixel scene; the
//! comment gives the POV-Ray scene (left-handed, so z is negated here) and the pixel POV-Ray wrote
//! (`povray -D -A +FP16 File_Gamma=1.0 +W1 +H1`, 16-bit linear, so values carry ±2e-5 of quantisation).

use std::path::Path;

use prism::accel::Traversal;
use prism::integrators::Integrator;
use prism::radiance::Rgb;
use prism::render::{RenderOptions, render};
use prism::scene::{build::build, toml_format};

/// Renders the centre ray of a 1×1 image of `scene` (TOML without the camera's size) at `max_depth`.
fn pixel(camera: &str, scene: &str, max_depth: u32) -> Rgb {
    // Top-level keys (the background) must precede the first table.
    let split = scene.find("\n[").map_or(0, |i| i + 1);
    let (top, tables) = if scene.starts_with('[') {
        ("", scene)
    } else {
        scene.split_at(split)
    };
    let text = format!(
        "{top}\n[camera]\n{camera}\nwidth = 1\nheight = 1\n\n[render]\nspp = 1\nmax_depth = {max_depth}\n\n{tables}"
    );
    let description =
        toml_format::parse(&text, Path::new("case.toml")).unwrap_or_else(|e| panic!("{e}\n{text}"));
    let scene = build(&description, Traversal::Bvh).expect("builds");
    let options = RenderOptions {
        threads: Some(1),
        progress: false,
        cancel: None,
        aovs: prism::film::aov_selection::AovSelection::ALL,
    };
    render::<Rgb>(&scene, &Integrator::for_scene(&scene), &options)
        .expect("renders")
        .framebuffer
        .radiance(0, 0)
}

fn assert_close(actual: Rgb, expected: [f32; 3], case: &str) {
    let e = Rgb::from_array(expected);
    let error = (actual - e).map(f32::abs).max_value();
    assert!(error < 1e-4, "{case}: prism {actual:?}, POV-Ray {e:?}");
}

const FACING: &str = "position = [0, 0, 3]\nlook_at = [0, 0, 0]";
const SKY: &str = "background = [0.2, 0.4, 0.6]";
const LIGHT: &str = "[[point_light]]\nposition = [0, 0, 10]\nattenuation = [1, 0, 0]";

#[test]
fn facing_mirrors_truncate_at_max_trace_level() {
    // tI: plane { -z, -1 } and plane { z, -5 }, pigment 1, finish { ambient 0.1 diffuse 0 reflection 0.5 }:
    // 0.19374 at the default max_trace_level 5, 0.10001 at max_trace_level 1 (tI1).
    let scene = "[material.m.classic]\npigment = { color = 1 }\nambient = 0.1\ndiffuse = 0\nreflection = { max = 0.5 }\n\n\
                 [[plane]]\nnormal = [0, 0, 1]\noffset = -1\nmaterial = \"m\"\n\n\
                 [[plane]]\nnormal = [0, 0, -1]\noffset = -5\nmaterial = \"m\"";
    let camera = "position = [0, 0, 0]\nlook_at = [0, 0, -1]";
    assert_close(pixel(camera, scene, 5), [0.19374; 3], "tI");
    assert_close(pixel(camera, scene, 1), [0.10001; 3], "tI1");
}

#[test]
fn reflection_amounts_fresnel_and_the_depth_limit_is_black() {
    let mirror = |finish: &str| {
        format!(
            "{SKY}\n[material.m.classic]\npigment = {{ color = 0 }}\nambient = 0\ndiffuse = 0\n{finish}\n\n[[plane]]\nnormal = [0, 0, 1]\nmaterial = \"m\""
        )
    };
    // tE: reflection 0.5 → half the background.
    assert_close(
        pixel(FACING, &mirror("reflection = { max = 0.5 }"), 5),
        [0.10001, 0.2, 0.30001],
        "tE",
    );
    // tF: reflection { 0, 1 fresnel on } with ior 1.5 → 0.04 · background at normal incidence.
    let fresnel =
        mirror("reflection = { min = 0, max = 1, fresnel = true }\ninterior = { ior = 1.5 }");
    assert_close(pixel(FACING, &fresnel, 5), [0.008, 0.01601, 0.024], "tF");
    // A single colour with fresnel is the maximum; the minimum is 0 (same as tF).
    let single = mirror("reflection = { max = 1, fresnel = true }\ninterior = { ior = 1.5 }");
    assert_close(
        pixel(FACING, &single, 5),
        [0.008, 0.01601, 0.024],
        "fresnel, one colour",
    );
    // tY: a perfect mirror at max_trace_level 1 is black, not the background.
    assert_close(
        pixel(FACING, &mirror("reflection = { max = 1 }"), 1),
        [0.0; 3],
        "tY",
    );
}

#[test]
fn glass_slab_transmission_has_no_fresnel_loss() {
    // tP: box { <-5,-5,0>, <5,5,1> pigment { rgbf <1,0.5,0.25,1> } finish { ambient 0 diffuse 0
    // reflection {0,1 fresnel} } interior { ior 1.5 } } → (0.21601, 0.12000, 0.06300).
    let scene = format!(
        "{SKY}\n[material.glass.classic]\npigment = {{ color = [1, 0.5, 0.25], filter = 1 }}\nambient = 0\ndiffuse = 0\n\
         reflection = {{ min = 0, max = 1, fresnel = true }}\ninterior = {{ ior = 1.5 }}\n\n\
         [[box]]\nmin = [-5, -5, -1]\nmax = [5, 5, 0]\nmaterial = \"glass\""
    );
    assert_close(pixel(FACING, &scene, 5), [0.21601, 0.12, 0.063], "tP");
}

#[test]
fn filter_transmit_lighting_and_filtered_shadows() {
    // tG: box { <-5,-5,0>, <5,5,1> pigment { rgbft <1,0.5,0.25,0.6,0.2> } finish { ambient 0.1 diffuse 0.6 } }
    // lit from the camera side → (0.36080, 0.19001, 0.11392).
    let scene = format!(
        "{SKY}\n{LIGHT}\n\n[material.m.classic]\npigment = {{ color = [1, 0.5, 0.25], filter = 0.6, transmit = 0.2 }}\n\
         ambient = 0.1\ndiffuse = 0.6\n\n[[box]]\nmin = [-5, -5, -1]\nmax = [5, 5, 0]\nmaterial = \"m\""
    );
    assert_close(pixel(FACING, &scene, 5), [0.3608, 0.19001, 0.11392], "tG");
    // tL: a white diffuse plane lit through a slab of rgbft <1,0.5,0.25,0.6,0.2> (two crossings), the slab
    // behind the camera → (0.63999, 0.25, 0.1225).
    let scene = format!(
        "{LIGHT}\n\n[material.white.classic]\npigment = {{ color = 1 }}\nambient = 0\ndiffuse = 1\n\n\
         [material.slab.classic]\npigment = {{ color = [1, 0.5, 0.25], filter = 0.6, transmit = 0.2 }}\n\n\
         [[plane]]\nnormal = [0, 0, 1]\nmaterial = \"white\"\n\n\
         [[box]]\nmin = [-50, -50, 5]\nmax = [50, 50, 6]\nmaterial = \"slab\""
    );
    assert_close(pixel(FACING, &scene, 5), [0.63999, 0.25, 0.1225], "tL");
    // tT2: default finish, head-on light: ambient 0.1 + diffuse 0.6.
    let scene = format!(
        "{LIGHT}\n\n[material.m.classic]\npigment = {{ color = 1 }}\n\n[[plane]]\nnormal = [0, 0, 1]\nmaterial = \"m\""
    );
    assert_close(pixel(FACING, &scene, 5), [0.70001; 3], "tT2");
}

#[test]
fn interior_fade() {
    // tH: box { <-5,-5,0>, <5,5,2> pigment { rgbt 1 } finish { ambient 0 diffuse 0 }
    // interior { fade_distance 1 fade_power 2 fade_color <0.5,0,0> } } → (0.12, 0.08, 0.12).
    let scene = format!(
        "{SKY}\n[material.m.classic]\npigment = {{ color = 1, transmit = 1 }}\nambient = 0\ndiffuse = 0\n\
         interior = {{ fade_distance = 1, fade_power = 2, fade_color = [0.5, 0, 0] }}\n\n\
         [[box]]\nmin = [-5, -5, -2]\nmax = [5, 5, 0]\nmaterial = \"m\""
    );
    assert_close(pixel(FACING, &scene, 5), [0.12, 0.08, 0.12], "tH");
}

#[test]
fn total_internal_reflection_is_unfiltered() {
    // tQ/tQ2: the camera inside plane { z, 1 } (rgbf <1,0,0,1>) looking at 45°: with ior 1.5 the ray is
    // totally reflected and sees the background unfiltered; with ior 1.3 it leaves, filtered red.
    let camera = "position = [0, 0, 0]\nlook_at = [1, 0, -1]";
    let scene = |ior: f32| {
        format!(
            "{SKY}\n[material.m.classic]\npigment = {{ color = [1, 0, 0], filter = 1 }}\nambient = 0\ndiffuse = 0\n\
             interior = {{ ior = {ior} }}\n\n[[plane]]\nnormal = [0, 0, -1]\noffset = 1\nmaterial = \"m\""
        )
    };
    assert_close(pixel(camera, &scene(1.5), 5), [0.2, 0.4, 0.6], "tQ");
    assert_close(pixel(camera, &scene(1.3), 5), [0.2, 0.0, 0.0], "tQ2");
}

#[test]
fn index_matched_surfaces_do_not_use_up_depth() {
    // tY6: three stacked rgbt 1 planes (ior 1) pass the background through at max_trace_level 5, and even
    // one such plane is black at max_trace_level 1.
    let planes = (0..3)
        .map(|k| {
            format!(
                "[[plane]]\nnormal = [0, 0, 1]\noffset = {}\nmaterial = \"clear\"\n",
                -k
            )
        })
        .collect::<String>();
    let scene = format!(
        "{SKY}\n[material.clear.classic]\npigment = {{ color = 1, transmit = 1 }}\nambient = 0\ndiffuse = 0\n\n{planes}"
    );
    assert_close(pixel(FACING, &scene, 5), [0.2, 0.4, 0.6], "tY6");
    assert_close(pixel(FACING, &scene, 2), [0.2, 0.4, 0.6], "tY6 at level 2");
    assert_close(pixel(FACING, &scene, 1), [0.0; 3], "tY6 at level 1");
}
