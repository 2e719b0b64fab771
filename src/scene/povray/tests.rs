//! Parser tests: every construct of the subset, the error paths with their line and column, and a corpus
//! of malformed input that must be rejected without panicking.

use std::path::Path;

use glam::{DVec3, Vec3};

use super::parse;
use crate::camera::FovAxis;
use crate::lights::{Attenuation, Light};
use crate::materials::{InteriorAttenuation, Material, SurfaceColor, Texture};
use crate::radiance::Rgb;
use crate::scene::SceneError;
use crate::scene::description::{SceneDescription, ShapeDescription};

fn scene(text: &str) -> SceneDescription {
    parse(text, Path::new("t.pov")).unwrap_or_else(|e| panic!("{e}\n{text}"))
}

fn error(text: &str) -> (usize, usize, String) {
    match parse(text, Path::new("t.pov")) {
        Err(SceneError::Invalid {
            line,
            column,
            message,
            ..
        }) => (line, column, message),
        other => panic!("expected a located error for {text:?}, got {other:?}"),
    }
}

fn classic(s: &SceneDescription, object: usize) -> &crate::materials::ClassicMaterial {
    match &s.materials[s.objects[object].material].1 {
        Material::Classic(c) => c,
        other => panic!("{other:?}"),
    }
}

#[test]
fn declares_expressions_and_promotion() {
    let s = scene(
        "#version 3.7;
         #declare R = 2 * (1 + 0.5) - 1;   // 2
         #declare V = <1, 2, 3> * 2 + 1;   /* <3,5,7> */
         #declare W = -V / 2 + x;
         #declare P = pi;
         sphere { V, R }
         sphere { W + y * P, sqrt(4) / 2 }
         sphere { <0, 0, vlength(<3, 4, 0>)>, max(0.5, min(3, 1)) }",
    );
    let ShapeDescription::Sphere { center, radius, .. } = &s.objects[0].shape else {
        panic!()
    };
    // Object space is mirrored with the world (z negated), see `convert::mirror_shape`.
    assert_eq!((*center, *radius), (DVec3::new(3.0, 5.0, -7.0), 2.0));
    let ShapeDescription::Sphere { center, radius, .. } = &s.objects[1].shape else {
        panic!()
    };
    assert!((*center - DVec3::new(-0.5, -2.5 + std::f64::consts::PI, 3.5)).length() < 1e-12);
    assert_eq!(*radius, 1.0);
    let ShapeDescription::Sphere { center, radius, .. } = &s.objects[2].shape else {
        panic!()
    };
    assert_eq!((*center, *radius), (DVec3::new(0.0, 0.0, -5.0), 1.0));
}

#[test]
fn colours_in_every_spelling() {
    let s = scene(
        "#declare C = rgbft <0.1, 0.2, 0.3, 0.4, 0.5>;
         sphere { 0, 1 pigment { color rgb <1, 0.5, 0.25> } }
         sphere { 0, 1 pigment { rgbf <1, 1, 1, 0.9> } }
         sphere { 0, 1 pigment { color rgbt 0.5 } }
         sphere { 0, 1 pigment { C } }
         sphere { 0, 1 pigment { color red 1 green 0.5 transmit 0.2 } }
         sphere { 0, 1 pigment { color <0.2, 0.4, 0.6> filter 0.1 } }",
    );
    let solid = |i: usize| match &classic(&s, i).pigment {
        Texture::Solid(c) => *c,
        other => panic!("{other:?}"),
    };
    let c = |r, g, b, filter, transmit| SurfaceColor {
        rgb: Rgb::new(r, g, b),
        filter,
        transmit,
    };
    assert_eq!(solid(0), c(1.0, 0.5, 0.25, 0.0, 0.0));
    assert_eq!(solid(1), c(1.0, 1.0, 1.0, 0.9, 0.0));
    assert_eq!(solid(2), c(0.5, 0.5, 0.5, 0.0, 0.5));
    assert_eq!(solid(3), c(0.1, 0.2, 0.3, 0.4, 0.5));
    assert_eq!(solid(4), c(1.0, 0.5, 0.0, 0.0, 0.2));
    assert_eq!(solid(5), c(0.2, 0.4, 0.6, 0.1, 0.0));
}

#[test]
fn global_settings_background_and_defaults() {
    let s = scene(
        "global_settings { assumed_gamma 1.0 max_trace_level 3 adc_bailout 0.05 ambient_light rgb <0.5, 1, 2> }
         background { color rgbt <0.2, 0.4, 0.6, 0.5> }",
    );
    assert_eq!(s.settings.max_depth, 3);
    assert!((s.settings.cutoff - 0.05).abs() < 1e-7);
    assert_eq!(s.ambient_light, Rgb::new(0.5, 1.0, 2.0));
    // No alpha output: the background is composited over black.
    assert_eq!(s.background, Rgb::new(0.1, 0.2, 0.3));
    assert_eq!((s.settings.width, s.settings.height), (320, 240));
    let d = scene("");
    assert_eq!(d.settings.max_depth, 5);
    assert!((d.settings.cutoff - 1.0 / 255.0).abs() < 1e-9);
    assert_eq!(d.background, Rgb::BLACK);
    assert_eq!(d.ambient_light, Rgb::WHITE);
}

#[test]
fn camera_follows_povray_vector_rules() {
    // The default camera: at the origin looking along +z (−z in prism's world), right 1.33, up 1,
    // direction 1: horizontal half-angle atan(0.665).
    let d = scene("");
    assert_eq!(d.camera.position, Vec3::ZERO);
    assert_eq!(d.camera.look_at, Vec3::new(0.0, 0.0, -1.0));
    assert_eq!(d.camera.fov_axis, FovAxis::Horizontal);
    assert!((f64::from(d.camera.fov_degrees) - 2.0 * 0.665f64.atan().to_degrees()).abs() < 1e-4);
    assert!((d.camera.image_plane_aspect.expect("aspect") - 1.33).abs() < 1e-6);
    // angle is horizontal across right; look_at keeps lengths; z is negated.
    let s = scene("camera { location <0, 2, -5> look_at <0, 2, 0> right x*2 up y angle 60 }");
    assert_eq!(s.camera.position, Vec3::new(0.0, 2.0, 5.0));
    assert!((s.camera.look_at - Vec3::new(0.0, 2.0, 4.0)).length() < 1e-6);
    assert!((s.camera.fov_degrees - 60.0).abs() < 1e-4);
    assert!((s.camera.image_plane_aspect.expect("aspect") - 2.0).abs() < 1e-6);
    // sky tilts the up vector.
    let s = scene("camera { location 0 look_at z sky x }");
    assert!((s.camera.up - Vec3::X).length() < 1e-6, "{}", s.camera.up);
    // A mirrored (right-handed) camera is refused.
    let (line, column, message) = error("\ncamera { right -x*1.33 location 0 look_at z }");
    assert_eq!((line, column), (2, 1));
    assert!(message.contains("mirrored"), "{message}");
}

#[test]
fn lights_fade_shadowless_and_parallel() {
    let s = scene(
        "light_source { <1, 2, 3> color rgb <1, 0.5, 0.25> fade_distance 5 fade_power 2 }
         light_source { <0, 10, 0>, rgb 1 shadowless }
         light_source { <10, 10, 0> color rgb 1 parallel point_at <0, 0, 0> fade_distance 5 fade_power 1 }
         light_source { <0, 0, 0> color rgb 2 fade_distance 5 }",
    );
    let Light::Point(a) = &s.lights[0] else {
        panic!()
    };
    assert_eq!(a.position, Vec3::new(1.0, 2.0, -3.0));
    assert_eq!(a.intensity, Rgb::new(1.0, 0.5, 0.25).into());
    assert_eq!(
        a.attenuation,
        Attenuation::Fade {
            distance: 5.0,
            power: 2.0
        }
    );
    assert!(a.casts_shadows);
    let Light::Point(b) = &s.lights[1] else {
        panic!()
    };
    assert!(!b.casts_shadows);
    let Light::Directional(c) = &s.lights[2] else {
        panic!()
    };
    assert!((c.direction - Vec3::new(-1.0, -1.0, 0.0).normalize()).length() < 1e-6);
    assert_eq!(c.emitting_plane_point, Some(Vec3::new(10.0, 10.0, 0.0)));
    // fade_power 0 (the default) means no light fading at all.
    let Light::Point(d) = &s.lights[3] else {
        panic!()
    };
    assert_eq!(d.attenuation, Attenuation::NONE);
}

#[test]
fn every_object_kind_and_modifier() {
    let s = scene(
        "#declare Ball = sphere { 0, 1 }
         plane { <0, 2, 0>, 4 }
         plane { y, 1 inverse }
         box { <-1, -1, -1>, <1, 2, 3> translate x }
         triangle { <0,0,0>, <1,0,0>, <0,1,0> }
         smooth_triangle { <0,0,0>, <0,0,1>, <1,0,0>, <0,0,1>, <0,1,0>, <0,1,1> }
         mesh { triangle { <0,0,0>, <1,0,0>, <0,1,0> } triangle { <1,0,0>, <1,1,0>, <0,1,0> } }
         mesh2 { vertex_vectors { 3, <0,0,0>, <1,0,0>, <0,1,0> } normal_vectors { 3, z, z, z }
                 face_indices { 1, <0, 1, 2> } }
         disc { <0, 1, 0>, y, 2, 0.5 }
         cylinder { 0, y, 0.5 open }
         cone { 0, 1, 2*y, 0 }
         object { Ball scale 2 no_shadow }
         union { sphere { x, 1 } sphere { -x, 1 } rotate 90*y hollow }
         sphere { 0, 1 matrix <1,0,0, 0,1,0, 0,0,1, 5,0,0> }",
    );
    assert_eq!(s.objects.len(), 14);
    let ShapeDescription::Plane { normal, offset } = &s.objects[0].shape else {
        panic!()
    };
    // POV-Ray normalizes the normal but keeps the distance: plane { <0, 2, 0>, 4 } is y = 4.
    assert_eq!((*normal, *offset), (DVec3::Y, 4.0));
    let ShapeDescription::Plane { normal, offset } = &s.objects[1].shape else {
        panic!()
    };
    assert_eq!((*normal, *offset), (-DVec3::Y, -1.0));
    // Transforms are conjugated by the z flip: a translation along x stays one.
    let t = &s.objects[2].transform;
    assert_eq!(
        t.point_to_world(DVec3::new(0.0, 0.0, 1.0)),
        DVec3::new(1.0, 0.0, 1.0)
    );
    assert!(s.objects[0].transform.is_identity());
    let ShapeDescription::Mesh { triangles } = &s.objects[4].shape else {
        panic!()
    };
    assert!(triangles[0].normals().is_some());
    let ShapeDescription::Mesh { triangles } = &s.objects[5].shape else {
        panic!()
    };
    assert_eq!(triangles.len(), 2);
    let ShapeDescription::Mesh { triangles } = &s.objects[6].shape else {
        panic!()
    };
    // Three equal normals: POV-Ray makes the triangle flat.
    assert_eq!(triangles[0].normals(), None);
    assert!(matches!(
        s.objects[7].shape,
        ShapeDescription::Disc {
            radius: 2.0,
            hole_radius: 0.5,
            ..
        }
    ));
    assert!(matches!(
        s.objects[8].shape,
        ShapeDescription::Cylinder { open: true, .. }
    ));
    assert!(matches!(
        s.objects[9].shape,
        ShapeDescription::Cone {
            open: false,
            base_radius: 1.0,
            cap_radius: 0.0,
            ..
        }
    ));
    assert!(!s.objects[10].casts_shadows);
    assert_eq!(
        s.objects[10].transform.point_to_world(DVec3::X),
        DVec3::new(2.0, 0.0, 0.0)
    );
    // The union's rotation reaches both children: +x rotated 90° about y is −z in POV-Ray, +z here.
    let c = s.objects[11].transform.point_to_world(DVec3::ZERO);
    let ShapeDescription::Sphere { center, .. } = &s.objects[11].shape else {
        panic!()
    };
    let world = s.objects[11].transform.point_to_world(*center);
    assert!(
        (world - DVec3::new(0.0, 0.0, 1.0)).length() < 1e-12,
        "{world} {c}"
    );
    assert_eq!(
        s.objects[13].transform.point_to_world(DVec3::ZERO),
        DVec3::new(5.0, 0.0, 0.0)
    );
}

#[test]
fn textures_finishes_and_interiors() {
    let s = scene(
        "#declare F = finish { ambient 0.2 diffuse 0.7 phong 0.5 phong_size 20 }
         #declare P = pigment { checker rgb 1, rgb <1, 0, 0> scale 0.5 }
         #declare T = texture { pigment { P } finish { F specular 0.3 roughness 0.01 } }
         #declare I = interior { ior 1.5 fade_distance 2 fade_power 1001 fade_color rgb <1, 0.5, 0> }
         sphere { 0, 1 texture { T } interior { I } }
         sphere { 0, 1 finish { brilliance 2 metallic reflection { 0.1, 0.9 falloff 2 exponent 0.5 metallic 0.5 } conserve_energy emission 0.1 } }
         sphere { 0, 1 finish { reflection { rgb <0.8, 0.7, 0.6> fresnel on } } interior { ior 1.33 dispersion 1.02 dispersion_samples 9 } }
         sphere { 0, 1 finish { reflection 0.5 } interior { fade_distance 1 } }",
    );
    let a = classic(&s, 0);
    assert_eq!(
        (a.ambient, a.diffuse, a.phong, a.phong_size),
        (Rgb::new(0.2, 0.2, 0.2), 0.7, 0.5, 20.0)
    );
    assert_eq!((a.specular, a.roughness), (0.3, 0.01));
    let Texture::Checker {
        even,
        odd,
        pattern_from_object,
    } = &a.pigment
    else {
        panic!()
    };
    assert_eq!((even.rgb, odd.rgb), (Rgb::WHITE, Rgb::new(1.0, 0.0, 0.0)));
    let pattern = pattern_from_object.as_ref().expect("scaled pattern");
    // Object space is mirrored, pattern space is POV-Ray's: the map flips z back, then undoes scale 0.5.
    assert_eq!(
        pattern.point_to_world(DVec3::ONE),
        DVec3::new(2.0, 2.0, -2.0)
    );
    assert_eq!(a.interior.ior, 1.5);
    assert!(matches!(
        a.interior.attenuation,
        InteriorAttenuation::Exponential { .. }
    ));
    let b = classic(&s, 1);
    assert_eq!(
        (b.brilliance, b.metallic, b.conserve_energy),
        (2.0, 1.0, true)
    );
    assert_eq!(b.emission, Rgb::new(0.1, 0.1, 0.1));
    assert_eq!(
        (b.reflection.min, b.reflection.max),
        (Rgb::new(0.1, 0.1, 0.1), Rgb::new(0.9, 0.9, 0.9))
    );
    assert_eq!(
        (
            b.reflection.falloff,
            b.reflection.exponent,
            b.reflection.metallic
        ),
        (2.0, 0.5, 0.5)
    );
    // No texture: black pigment, POV-Ray's default finish.
    assert_eq!(b.pigment, Texture::Solid(SurfaceColor::opaque(Rgb::BLACK)));
    let c = classic(&s, 2);
    // fresnel with one colour: min 0, max that colour.
    assert!(c.reflection.fresnel);
    assert_eq!(
        (c.reflection.min, c.reflection.max),
        (Rgb::BLACK, Rgb::new(0.8, 0.7, 0.6))
    );
    assert_eq!(
        (c.interior.dispersion.clone(), c.interior.dispersion_samples),
        (
            Some(crate::materials::dispersion::Dispersion::PovRayRatio(1.02)),
            9
        )
    );
    let d = classic(&s, 3);
    assert_eq!(
        (d.reflection.min, d.reflection.max),
        (Rgb::new(0.5, 0.5, 0.5), Rgb::new(0.5, 0.5, 0.5))
    );
    // fade_distance with the default fade_power 0: POV-Ray's halving quirk.
    assert!(
        matches!(d.interior.attenuation, InteriorAttenuation::Fade { power, .. } if power == 0.0)
    );
}

#[test]
fn textures_follow_the_transforms_after_them() {
    // The texture is attached before the translate, so it moves with the object; the second sphere's
    // texture comes after and stays put (its pattern space is world space).
    let s = scene(
        "sphere { 0, 1 pigment { checker rgb 1, rgb 0 } translate <0.5, 0, 0> }
         sphere { 0, 1 translate <0.5, 0, 0> pigment { checker rgb 1, rgb 0 } }
         union { sphere { 0, 1 } sphere { x, 1 pigment { rgb <1, 0, 0> } } pigment { checker rgb 1, rgb 0 } scale 2 }",
    );
    let Texture::Checker {
        pattern_from_object,
        ..
    } = &classic(&s, 0).pigment
    else {
        panic!()
    };
    // Object space is mirrored, pattern space is POV-Ray's: the map flips z back.
    let p = pattern_from_object.as_ref().expect("mirror");
    assert_eq!(
        p.point_to_world(DVec3::new(0.0, 0.0, 1.0)),
        DVec3::new(0.0, 0.0, -1.0)
    );
    let Texture::Checker {
        pattern_from_object,
        ..
    } = &classic(&s, 1).pigment
    else {
        panic!()
    };
    let p = pattern_from_object.as_ref().expect("offset");
    assert_eq!(p.point_to_world(DVec3::ZERO), DVec3::new(0.5, 0.0, 0.0));
    // Union children without a texture inherit the union's; the others keep theirs.
    assert!(matches!(classic(&s, 2).pigment, Texture::Checker { .. }));
    assert!(matches!(classic(&s, 3).pigment, Texture::Solid(_)));
}

#[test]
fn errors_name_line_column_and_construct() {
    let cases: &[(&str, (usize, usize), &str)] = &[
        ("sphere { 0, 1 }\ntorus { 1, 0.5 }", (2, 1), "torus"),
        ("sphere { 0, -1 }", (1, 13), "radius must be positive"),
        ("sphere { 0, 1\n  normal { bumps } }", (2, 3), "normal"),
        ("#include \"colors.inc\"", (1, 1), "#include"),
        (
            "light_source { 0 color rgb 1 spotlight }",
            (1, 30),
            "spotlight",
        ),
        (
            "sphere { 0, 1 pigment { color White } }",
            (1, 31),
            "unknown identifier 'White'",
        ),
        (
            "global_settings { assumed_gamma 2.2 }",
            (1, 19),
            "assumed_gamma",
        ),
        ("global_settings { radiosity { } }", (1, 19), "radiosity"),
        ("sphere { <1, 2, 3> }", (1, 20), "expected a float"),
        ("plane { 0, 1 }", (1, 9), "normal"),
        ("sphere { 0, 1 pigment { wood } }", (1, 25), "wood"),
        (
            "sphere { 0, 1 finish { phong 1 irid { 0.3 } } }",
            (1, 32),
            "irid",
        ),
        ("sphere { 0, 1 interior { media { } } }", (1, 26), "media"),
        ("camera { orthographic }", (1, 10), "orthographic"),
        ("box { 0, 1 inverse }", (1, 12), "inverse"),
        ("#declare A = 1 / 0;", (1, 16), "division by zero"),
        ("sphere { 0, 1", (1, 14), "end of the file"),
        ("#macro M() #end", (1, 1), "#macro"),
        (
            "mesh2 { vertex_vectors { 1, 0 } face_indices { 1, <0, 1, 2> } }",
            (1, 33),
            "vertex 1 of 1",
        ),
        ("cylinder { 0, 0, 1 }", (1, 12), "base and cap must differ"),
        ("difference { sphere { 0, 1 } }", (1, 1), "difference"),
    ];
    let mut wrong = Vec::new();
    for (text, (line, column), needle) in cases {
        match parse(text, Path::new("t.pov")) {
            Err(SceneError::Invalid {
                line: l,
                column: c,
                message,
                ..
            }) if message.contains(needle) && (l, c) == (*line, *column) => {}
            other => wrong.push(format!("{text:?}: {other:?}")),
        }
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}

#[test]
fn cosmetic_statements_warn() {
    let s =
        scene("global_settings { charset utf8 assumed_gamma 1 } sphere { 0, 1 scale <1, 0, 1> }");
    assert!(
        s.warnings.iter().any(|w| w.contains("charset")),
        "{:?}",
        s.warnings
    );
    assert!(
        s.warnings.iter().any(|w| w.contains("scale y by 0")),
        "{:?}",
        s.warnings
    );
}

/// A file using most of the subset, for the truncation test.
const FULL: &str = r#"
#version 3.7;
global_settings { assumed_gamma 1.0 max_trace_level 6 adc_bailout 0.01 ambient_light rgb 1 }
background { color rgb <0.1, 0.2, 0.3> }
camera { perspective location <0, 1, -5> look_at <0, 1, 0> right x*4/3 up y angle 50 sky y }
light_source { <-5, 5, -5> color rgb <1, 0.9, 0.8> fade_distance 10 fade_power 2 }
light_source { <5, 5, -5> color rgb 0.5 shadowless parallel point_at 0 }
#declare Glass = texture { pigment { rgbf <1, 1, 1, 0.9> } finish { phong 0.8 reflection { 0, 1 fresnel on } } }
#declare Thing = union {
  sphere { <-1, 1, 0>, 1 texture { Glass } interior { ior 1.5 fade_distance 1 fade_power 1001 fade_color rgb <1, 0.5, 0.2> } }
  box { <0, 0, 0>, <1, 1, 1> rotate <10, 20, 30> pigment { checker rgb 1, rgb 0 scale 0.25 } }
  cylinder { 0, y, 0.3 open translate 2*x }
  cone { 0, 0.5, y, 0 translate -2*x }
  disc { <0, 0.01, 0>, y, 3, 1 }
  mesh2 { vertex_vectors { 3, <0,0,0>, <1,0,0>, <0,1,0> } face_indices { 1, <0, 1, 2> } }
  mesh { smooth_triangle { <0,0,0>, y, <1,0,0>, y, <0,0,1>, y } }
  no_shadow
}
object { Thing scale 1.5 }
plane { y, 0 pigment { checker color rgb 1, color rgb <0.5, 0, 0> } finish { ambient 0.1 diffuse 0.7 } }
"#;

#[test]
fn the_full_example_parses() {
    let s = scene(FULL);
    assert_eq!(s.objects.len(), 8);
    assert_eq!(s.lights.len(), 2);
}

#[test]
fn truncated_and_corrupted_files_fail_cleanly() {
    // Cut the file at every character and flip characters to symbols: parsing may succeed or fail, but
    // must never panic, and every failure must be a located error.
    let bytes: Vec<(usize, char)> = FULL.char_indices().collect();
    for &(i, _) in &bytes {
        let _ = parse(&FULL[..i], Path::new("t.pov"));
    }
    for &(i, c) in bytes.iter().step_by(3) {
        for replacement in ['{', '}', '<', '>', ',', '-', '#', '0', '"'] {
            let mut text = FULL.to_owned();
            text.replace_range(i..i + c.len_utf8(), &replacement.to_string());
            if let Err(e) = parse(&text, Path::new("t.pov")) {
                assert!(matches!(e, SceneError::Invalid { .. }), "{e}");
            }
        }
    }
}

#[test]
fn malformed_corpus_is_rejected() {
    let corpus = [
        "sphere",
        "sphere {",
        "sphere { }",
        "sphere { 0 }",
        "sphere { 0, }",
        "sphere { <0, 0, 0, 0, 0, 0>, 1 }",
        "sphere { <0>, 1 }",
        "sphere { 0, 1 } }",
        "{",
        "#declare",
        "#declare = 1;",
        "#declare x = 1;",
        "#declare A = ;",
        "#declare A = B;",
        "#local A = <1, 2",
        "camera { angle 200 }",
        "camera { location 0 look_at 0 }",
        "light_source { }",
        "light_source { 0 fade_distance -1 }",
        "box { 0 }",
        "triangle { 0, 1 }",
        "mesh { triangle { 0, x, y texture { } } }",
        "mesh2 { face_indices { 1, <0, 0, 0> } }",
        "mesh2 { vertex_vectors { -1 } }",
        "mesh2 { vertex_vectors { 1.5, 0 } }",
        "cone { 0, 0, y, 0 }",
        "disc { 0, 0, 1 }",
        "disc { 0, y, 1, 2 }",
        "sphere { 0, 1 pigment { checker rgb 1 rgb 0 rgb 2 } }",
        "sphere { 0, 1 finish { reflection { } } }",
        "sphere { 0, 1 interior { ior 0 } }",
        "sphere { 0, 1 interior { ior -1 } }",
        "sphere { 0, 1 texture { pigment { rgb 1 } } texture { pigment { rgb 0 } } }",
        "sphere { 0, sqrt(-1) }",
        "sphere { 0, acos(2) }",
        "sphere { 0, 1 scale 0 matrix <0,0,0, 0,0,0, 0,0,0, 0,0,0> }",
        "sphere { 0, 1 rotate }",
        "sphere { 0.x, 1 }",
        "sphere { <1, 2, 3>.q, 1 }",
        "\"just a string\"",
        "/* unterminated",
        "#",
        "sphere { 0, 1 } @",
        "global_settings { max_trace_level 0 }",
        "global_settings { adc_bailout 2 }",
        "sphere { 0, 1 finish { roughness -1 } }",
        "sphere { 0, 1e400 }",
        "light_source { 0 parallel point_at 0 }",
        "object { }",
        "#declare A = 1; object { A }",
        "union { sphere { 0, 1 } plane }",
    ];
    let accepted: Vec<&str> = corpus
        .into_iter()
        .filter(|text| !matches!(parse(text, Path::new("bad.pov")), Err(SceneError::Invalid { line, column, .. }) if line >= 1 && column >= 1))
        .collect();
    assert!(accepted.is_empty(), "accepted or not located: {accepted:?}");
    // Deep nesting is refused, not a stack overflow.
    let deep = format!(
        "#declare A = {}1{};",
        "(".repeat(10_000),
        ")".repeat(10_000)
    );
    assert!(parse(&deep, Path::new("deep.pov")).is_err());
    let unions = format!("{}{}", "union { ".repeat(5_000), "}".repeat(5_000));
    assert!(parse(&unions, Path::new("deep.pov")).is_err());
}

#[test]
fn review_findings_follow_povray() {
    // A bare float fills all five terms of a pigment colour; rgb keeps a vector's extra terms.
    let s = scene(
        "#version 3.7;
         #declare C = rgbft <0.1, 0.2, 0.3, 0.4, 0.5>;
         sphere { 0, 1 pigment { color 0.5 } }
         sphere { 0, 1 pigment { rgb <1, 0, 0, 0.5> } }
         sphere { 0, 1 pigment { rgb C } }
         sphere { 0, 1 finish { ambient 0.3 } }
         background { color 0.5 }",
    );
    let solid = |i: usize| match &classic(&s, i).pigment {
        Texture::Solid(c) => *c,
        other => panic!("{other:?}"),
    };
    assert_eq!((solid(0).filter, solid(0).transmit), (0.5, 0.5));
    assert_eq!(
        (solid(1).rgb, solid(1).filter),
        (Rgb::new(1.0, 0.0, 0.0), 0.5)
    );
    assert_eq!((solid(2).filter, solid(2).transmit), (0.4, 0.5));
    assert_eq!(classic(&s, 3).ambient, Rgb::new(0.3, 0.3, 0.3));
    // background { color 0.5 }: transmit 0.5 composited over black.
    assert_eq!(s.background, Rgb::new(0.25, 0.25, 0.25));
    // A light without a colour is black; a parallel light points at <0, 0, 1> by default.
    let s = scene(
        "#version 3.7; light_source { <0, 5, 0> } light_source { <0, 5, 0> color rgb 1 parallel }",
    );
    let Light::Point(a) = &s.lights[0] else {
        panic!()
    };
    assert_eq!(a.intensity, Rgb::BLACK.into());
    assert!(
        s.warnings.iter().any(|w| w.contains("without a colour")),
        "{:?}",
        s.warnings
    );
    let Light::Directional(b) = &s.lights[1] else {
        panic!()
    };
    // From <0, 5, 0> toward <0, 0, 1> in POV-Ray's frame, z negated.
    assert!(
        (b.direction - Vec3::new(0.0, -5.0, -1.0).normalize()).length() < 1e-6,
        "{}",
        b.direction
    );
    // roughness 0: a Blinn exponent of 0.
    let s = scene("#version 3.7; sphere { 0, 1 finish { specular 1 roughness 0 } }");
    assert_eq!(classic(&s, 0).roughness, f32::INFINITY);
    // Mesh triangles with three equal normals are flat.
    let s = scene(
        "#version 3.7; mesh { smooth_triangle { <0,0,0>, <0,1,1>, <1,0,0>, <0,1,1>, <0,1,0>, <0,1,1> }
                              smooth_triangle { <0,0,0>, y, <1,0,0>, x, <0,1,0>, z } }",
    );
    let ShapeDescription::Mesh { triangles } = &s.objects[0].shape else {
        panic!()
    };
    assert!(triangles[0].normals().is_none());
    assert!(triangles[1].normals().is_some());
    // A declared finish's fresnel does not clear the minimum of a new reflection block.
    let s = scene(
        "#version 3.7; #declare F = finish { reflection { 0.5 fresnel on } }
         sphere { 0, 1 finish { F reflection { 0.3 } } }",
    );
    let r = &classic(&s, 0).reflection;
    assert_eq!(
        (r.min, r.max),
        (Rgb::new(0.3, 0.3, 0.3), Rgb::new(0.3, 0.3, 0.3))
    );
    // t is the fourth axis; .t its component.
    let s = scene("#version 3.7; sphere { <1, 2, 3>, (<1, 2, 3, 4>).t + t.t }");
    let ShapeDescription::Sphere { radius, .. } = &s.objects[0].shape else {
        panic!()
    };
    assert_eq!(*radius, 5.0);
    // No #version: a warning; an older version: refused.
    assert!(
        scene("sphere { 0, 1 }")
            .warnings
            .iter()
            .any(|w| w.contains("#version"))
    );
    let (_, _, message) = error("#version 3.6; sphere { 0, 1 }");
    assert!(message.contains("3.7"), "{message}");
    for bad in [
        "#version 3.7; union { sphere { 0, 1 } texture { pigment { rgb 1 } } texture { pigment { rgb 0 } } }",
        "#version 3.7; sphere { 0, 1 pigment { rgb exp(1000) } }",
        "#version 3.7; sphere { 0, 1 pigment { rgb 1e39 } }",
        "#version 3.7; mesh { }",
        "#version 3.7; camera { angle 179.99999999 }",
        "#version 3.7; mesh2 { vertex_vectors { 3, 0, x, y } normal_vectors { 1, z } face_indices { 1, <0, 1, 2> } }",
    ] {
        let (line, column, _) = error(bad);
        assert!(line >= 1 && column >= 1);
    }
}
