//! Tests of the Mitsuba front-end: every construct, conversion, located errors, a malformed corpus.

use std::path::Path;

use glam::{DMat4, DVec3, Vec3};

use super::scene::{
    BsdfKind, ColorParam, Distribution, EmitterKind, FilterKind, FloatParam, FovAxis,
    IntegratorKind, MitsubaScene, ShapeKind, TextureKind,
};
use super::{parse, parse_tree};
use crate::bsdf::{Bsdf as BsdfModel, BsdfContext, FilterType, Texture2d, WrapMode};
use crate::lights::Light;
use crate::materials::{ConductorFresnel, Material};
use crate::radiance::Rgb;
use crate::radiance::spectral::SpectralCurve;
use crate::scene::SceneError;
use crate::scene::description::ShapeDescription;

/// Files named in the scenes resolve against this folder (the reference scenes' assets live there).
const PATH: &str = "scenes/mitsuba/test.xml";

fn tree(text: &str) -> MitsubaScene {
    parse_tree(text, Path::new(PATH), &[]).unwrap_or_else(|e| panic!("{e}"))
}

fn tree_error(text: &str) -> (usize, usize, String) {
    match parse_tree(text, Path::new(PATH), &[]) {
        Err(SceneError::Invalid {
            line,
            column,
            message,
            ..
        }) => (line, column, message),
        other => panic!("expected a located error, got {other:?}"),
    }
}

fn convert_error(text: &str) -> (usize, usize, String) {
    match parse(text, Path::new(PATH)) {
        Err(SceneError::Invalid {
            line,
            column,
            message,
            ..
        }) => (line, column, message),
        other => panic!("expected a located error, got {other:?}"),
    }
}

fn scene(body: &str) -> String {
    format!(
        "<scene version=\"3.0.0\">\n<sensor type=\"perspective\">\n<film type=\"hdrfilm\"><integer name=\"width\" value=\"32\"/><integer name=\"height\" value=\"16\"/><rfilter type=\"box\"/></film>\n</sensor>\n{body}\n</scene>\n"
    )
}

fn rgb(r: f32, g: f32, b: f32) -> ColorParam {
    ColorParam::Value(Rgb::new(r, g, b))
}

fn close(a: DVec3, b: DVec3) -> bool {
    (a - b).length() < 1e-9
}

#[test]
fn defaults_parameters_and_overrides() {
    let text = r#"<scene version="3.0.0">
        <default name="spp" value="16"/>
        <default name="spp_max" value="99"/>
        <default name="w" value="64"/>
        <sensor type="perspective">
            <sampler type="independent"><integer name="sample_count" value="$spp"/><integer name="seed" value="$spp_max"/></sampler>
            <film type="hdrfilm"><integer name="width" value="$w"/><integer name="height" value="3$w"/><rfilter type="box"/></film>
            <string name="fov_axis" value="\$y"/>
        </sensor>
    </scene>"#;
    // `\$y` is a literal dollar sign: the fov_axis "$y" is then unknown.
    let (_, _, message) = tree_error(text);
    assert!(message.contains("unknown fov_axis \"$y\""), "{message}");
    let text = text.replace(r#"<string name="fov_axis" value="\$y"/>"#, "");
    let s = tree(&text);
    let sensor = &s.sensors[0];
    assert_eq!(sensor.sampler.sample_count, 16);
    assert_eq!(
        sensor.sampler.seed, 99,
        "the longest parameter name is substituted first"
    );
    assert_eq!((sensor.film.width, sensor.film.height), (64, 364));
    let overridden = parse_tree(
        &text,
        Path::new(PATH),
        &[("spp".to_owned(), "7".to_owned())],
    )
    .expect("parses");
    assert_eq!(
        overridden.sensors[0].sampler.sample_count, 7,
        "a caller's value beats <default>"
    );
    let (line, column, message) = tree_error(&text.replace("$spp\"", "$nope\""));
    assert_eq!((line, column), (6, 70), "{message}");
    assert_eq!(message, "undefined parameter: $nope");
}

#[test]
fn property_types_and_transforms() {
    let s = tree(&scene(
        r#"<shape type="sphere" id="s">
            <point name="center" x="1" y="2" z="3"/>
            <float name="radius" value="2"/>
            <boolean name="flip_normals" value="FALSE"/>
            <transform name="to_world">
                <scale value="2"/>
                <rotate x="0" y="0" z="1" angle="90"/>
                <rotate value="1 0 0" angle="0"/>
                <translate value="1, 0, 0"/>
                <scale x="1" y="1" z="1"/>
                <matrix value="1 0 0 0  0 1 0 0  0 0 1 5  0 0 0 1"/>
                <matrix value="1 0 0 0 1 0 0 0 1"/>
            </transform>
        </shape>"#,
    ));
    let shape = &s.shapes[0];
    assert_eq!(
        shape.kind,
        ShapeKind::Sphere {
            center: DVec3::new(1.0, 2.0, 3.0),
            radius: 2.0
        }
    );
    assert_eq!(shape.id.as_deref(), Some("s"));
    // (1, 0, 0) → scale → (2, 0, 0) → rotate z 90° → (0, 2, 0) → translate → (1, 2, 0) → z + 5.
    let p = shape.to_world.transform_point3(DVec3::X);
    assert!(close(p, DVec3::new(1.0, 2.0, 5.0)), "{p}");
}

#[test]
fn spectra_blackbody_and_presets() {
    let s = tree(&scene(
        r#"<emitter type="point" id="bb">
            <spectrum type="blackbody" name="intensity"><float name="temperature" value="3000"/></spectrum>
        </emitter>
        <emitter type="point">
            <spectrum name="intensity" value="2"/>
            <vector name="position" value="1"/>
        </emitter>
        <emitter type="directional">
            <float name="irradiance" value="3"/>
            <transform name="to_world"><lookat origin="0 0 0" target="0 -1 0" up="0 0 1"/></transform>
        </emitter>
        <bsdf type="diffuse" id="list">
            <spectrum name="reflectance" value="400:0.1, 500:0.5, 600:0.9, 700:0.3"/>
        </bsdf>
        <bsdf type="conductor" id="gold"><string name="material" value="Au"/></bsdf>
        <bsdf type="dielectric" id="water"><string name="int_ior" value="water"/><float name="ext_ior" value="1"/></bsdf>
        <bsdf type="plastic" id="pl"/>"#,
    ));
    let EmitterKind::Point { intensity, .. } = &s.emitters[0].kind else {
        panic!("point")
    };
    // The blackbody stays a measured spectrum, with the colour Mitsuba's spectral renders record.
    let blackbody = intensity.as_measured().expect("a measured spectrum");
    assert!(matches!(
        blackbody.curve,
        crate::radiance::spectral::SpectralCurve::Blackbody(b) if b.temperature_k == 3000.0
    ));
    let intensity = intensity.rgb();
    assert!(
        intensity.r > intensity.b && intensity.b > 0.0,
        "{intensity:?}"
    );
    let EmitterKind::Point {
        intensity,
        position,
    } = &s.emitters[1].kind
    else {
        panic!("point")
    };
    let (intensity, position) = (intensity.rgb(), *position);
    // A uniform emitter spectrum is v · xyz_to_srgb(1, 1, 1) in Mitsuba's RGB variants.
    assert!(
        (intensity.r - 2.0 * 1.204_883).abs() < 1e-3,
        "{intensity:?}"
    );
    assert_eq!(position, DVec3::ONE);
    let EmitterKind::Directional {
        direction,
        irradiance,
    } = &s.emitters[2].kind
    else {
        panic!("directional")
    };
    assert!(close(*direction, -DVec3::Y));
    assert_eq!(
        irradiance.rgb(),
        Rgb::new(3.0, 3.0, 3.0),
        "a float emitter value is grey, not D65-corrected"
    );
    // A `λ:v` reflectance keeps its table for spectral mode, with Mitsuba's RGB colour as its stand-in.
    let BsdfKind::Diffuse {
        reflectance: ColorParam::Measured(m),
    } = &s.bsdfs[0].kind
    else {
        panic!("diffuse")
    };
    let c = m.rgb;
    assert!(
        (c.r - 0.854_798).abs() < 1e-4 && (c.b - 0.265_015).abs() < 1e-4,
        "{c:?}"
    );
    assert!(matches!(&m.curve, SpectralCurve::Tabulated(_)), "{m:?}");
    let BsdfKind::Conductor { eta, material, .. } = &s.bsdfs[1].kind else {
        panic!("conductor")
    };
    assert_eq!(material.as_deref(), Some("Au"));
    // A named conductor keeps its measured spectra, with Mitsuba's RGB values standing in for RGB mode.
    assert!(matches!(eta, ColorParam::Measured(m) if m.rgb.r < 0.2 && m.rgb.b > 1.0));
    assert_eq!(
        s.bsdfs[2].kind,
        BsdfKind::Dielectric {
            int_ior: 1.333,
            ext_ior: 1.0,
            specular_reflectance: rgb(1.0, 1.0, 1.0),
            specular_transmittance: rgb(1.0, 1.0, 1.0),
        }
    );
    let BsdfKind::Plastic {
        int_ior, ext_ior, ..
    } = s.bsdfs[3].kind
    else {
        panic!("plastic")
    };
    assert_eq!((int_ior, ext_ior), (1.49, 1.000_277));
}

#[test]
fn every_bsdf_with_its_parameters() {
    let s = tree(&scene(
        r#"<texture type="checkerboard" id="checks">
            <rgb name="color0" value="1 0 0"/>
            <transform name="to_uv"><scale x="4" y="2"/><translate x="0.5"/></transform>
        </texture>
        <bsdf type="roughconductor" id="rc">
            <string name="distribution" value="GGX"/>
            <float name="alpha_u" value="0.1"/><float name="alpha_v" value="0.3"/>
            <boolean name="sample_visible" value="false"/>
            <rgb name="eta" value="0.2 0.9 1.1"/><rgb name="k" value="3.9 2.4 2.2"/>
            <rgb name="specular_reflectance" value="0.9"/>
        </bsdf>
        <bsdf type="roughdielectric" id="rd"><float name="alpha" value="0.2"/><rgb name="specular_transmittance" value="0.5"/></bsdf>
        <bsdf type="thindielectric" id="td"><string name="int_ior" value="diamond"/></bsdf>
        <bsdf type="roughplastic" id="rp">
            <string name="distribution" value="beckmann"/><float name="alpha" value="0.3"/>
            <ref name="diffuse_reflectance" id="checks"/><boolean name="nonlinear" value="true"/>
        </bsdf>
        <bsdf type="twosided" id="ts"><bsdf type="diffuse"/><ref id="rc"/></bsdf>
        <bsdf type="diffuse" id="tex">
            <texture type="bitmap" name="reflectance">
                <string name="filename" value="textures/grid.png"/>
                <string name="filter_type" value="nearest"/><string name="wrap_mode" value="clamp"/>
                <boolean name="raw" value="true"/>
            </texture>
        </bsdf>"#,
    ));
    let TextureKind::Checkerboard {
        color0,
        color1,
        to_uv,
    } = &s.textures[0].kind
    else {
        panic!("checkerboard")
    };
    assert_eq!((color0, color1), (&rgb(1.0, 0.0, 0.0), &rgb(0.2, 0.2, 0.2)));
    let uv = to_uv.transform_point2(glam::DVec2::new(1.0, 1.0));
    assert_eq!(uv, glam::DVec2::new(4.5, 2.0));
    let BsdfKind::RoughConductor {
        roughness,
        specular_reflectance,
        material,
        ..
    } = &s.bsdfs[0].kind
    else {
        panic!("roughconductor")
    };
    assert_eq!(roughness.distribution, Distribution::Ggx);
    assert_eq!(
        (
            &roughness.alpha_u,
            &roughness.alpha_v,
            roughness.sample_visible
        ),
        (&FloatParam::Value(0.1), &FloatParam::Value(0.3), false)
    );
    assert_eq!(
        (specular_reflectance, material),
        (&rgb(0.9, 0.9, 0.9), &None)
    );
    let BsdfKind::RoughDielectric {
        roughness,
        int_ior,
        specular_transmittance,
        ..
    } = &s.bsdfs[1].kind
    else {
        panic!("roughdielectric")
    };
    assert_eq!(
        roughness.distribution,
        Distribution::Beckmann,
        "Mitsuba's default"
    );
    assert_eq!(
        (roughness.alpha_u.clone(), *int_ior),
        (FloatParam::Value(0.2), 1.5046)
    );
    assert_eq!(specular_transmittance, &rgb(0.5, 0.5, 0.5));
    assert!(
        matches!(s.bsdfs[2].kind, BsdfKind::ThinDielectric { int_ior, .. } if int_ior == 2.419)
    );
    let BsdfKind::RoughPlastic {
        diffuse_reflectance,
        nonlinear,
        roughness,
        ..
    } = &s.bsdfs[3].kind
    else {
        panic!("roughplastic")
    };
    assert!(
        matches!(diffuse_reflectance, ColorParam::Texture(t) if t.id.as_deref() == Some("checks"))
    );
    assert!(*nonlinear && roughness.alpha_u == roughness.alpha_v);
    let BsdfKind::TwoSided { front, back, .. } = &s.bsdfs[4].kind else {
        panic!("twosided")
    };
    assert!(matches!(front.kind, BsdfKind::Diffuse { .. }));
    assert!(matches!(
        back.as_deref().map(|b| &b.kind),
        Some(BsdfKind::RoughConductor { .. })
    ));
    let BsdfKind::Diffuse {
        reflectance: ColorParam::Texture(texture),
    } = &s.bsdfs[5].kind
    else {
        panic!("textured diffuse")
    };
    let TextureKind::Bitmap {
        filename,
        filter_type,
        wrap_mode,
        raw,
        ..
    } = &texture.kind
    else {
        panic!("bitmap")
    };
    assert!(
        filename.ends_with("scenes/mitsuba/textures/grid.png"),
        "{filename:?}"
    );
    assert_eq!(
        (filter_type.as_str(), wrap_mode.as_str(), *raw),
        ("nearest", "clamp", true)
    );
}

#[test]
fn sensors_films_samplers_integrators_and_emitters() {
    let s = tree(
        r#"<scene version="2.1">
        <integrator type="path"><integer name="max_depth" value="7"/><integer name="rr_depth" value="3"/><boolean name="hide_emitters" value="true"/></integrator>
        <sensor type="perspective">
            <float name="fov" value="60"/><string name="fov_axis" value="y"/>
            <film type="hdrfilm"><integer name="width" value="200"/><integer name="height" value="100"/>
                <rfilter type="gaussian"><float name="stddev" value="0.3"/></rfilter></film>
            <sampler type="stratified"><integer name="sample_count" value="9"/><boolean name="jitter" value="false"/></sampler>
        </sensor>
        <emitter type="constant"><rgb name="radiance" value="0.5"/></emitter>
        <emitter type="envmap"><string name="filename" value="textures/sky.exr"/><float name="scale" value="2"/></emitter>
        <shape type="disk"><emitter type="area"><rgb name="radiance" value="1 2 3"/></emitter></shape>
        <shape type="ply"><string name="filename" value="meshes/wedge.ply"/></shape>
        <shape type="obj"><string name="filename" value="../meshes/icosphere.obj"/><boolean name="face_normals" value="true"/></shape>
        </scene>"#,
    );
    let integrator = s.integrator.as_ref().expect("integrator");
    assert_eq!(
        (
            integrator.kind.clone(),
            integrator.max_depth,
            integrator.rr_depth,
            integrator.hide_emitters
        ),
        (IntegratorKind::Path, 7, 3, true)
    );
    let sensor = &s.sensors[0];
    assert_eq!(sensor.fov_axis, FovAxis::Y);
    // Mitsuba's parse_fov: x_fov = 2 atan(tan(30°) · 2).
    let expected = (2.0 * (30f64.to_radians().tan() * 2.0).atan()).to_degrees();
    assert!((sensor.x_fov_degrees - expected).abs() < 1e-9);
    assert_eq!(
        sensor.film.rfilter.kind,
        FilterKind::Gaussian { stddev: 0.3 }
    );
    assert_eq!(
        (sensor.sampler.kind.as_str(), sensor.sampler.jitter),
        ("stratified", false)
    );
    assert!(
        matches!(&s.emitters[0].kind, EmitterKind::Constant { radiance } if radiance.rgb() == Rgb::new(0.5, 0.5, 0.5))
    );
    assert!(matches!(&s.emitters[1].kind, EmitterKind::EnvMap { scale, .. } if *scale == 2.0));
    assert!(matches!(
        s.shapes[0].emitter.as_ref().map(|e| &e.kind),
        Some(EmitterKind::Area { radiance }) if *radiance == rgb(1.0, 2.0, 3.0)
    ));
    assert!(matches!(
        &s.shapes[1].kind,
        ShapeKind::Ply {
            flip_tex_coords: false,
            ..
        }
    ));
    assert!(matches!(
        &s.shapes[2].kind,
        ShapeKind::Obj {
            face_normals: true,
            flip_tex_coords: true,
            ..
        }
    ));
}

#[test]
fn fov_axes_follow_parse_fov() {
    use super::plugins::x_fov;
    let aspect = 2.0;
    assert_eq!(x_fov(40.0, FovAxis::X, aspect), 40.0);
    assert_eq!(x_fov(40.0, FovAxis::Larger, aspect), 40.0);
    assert_eq!(
        x_fov(40.0, FovAxis::Smaller, aspect),
        x_fov(40.0, FovAxis::Y, aspect)
    );
    assert_eq!(x_fov(40.0, FovAxis::Smaller, 0.5), 40.0);
    let diagonal = x_fov(40.0, FovAxis::Diagonal, aspect);
    let half_width = (0.5 * diagonal.to_radians()).tan();
    let half_diagonal = (20f64.to_radians()).tan();
    assert!((half_width * (1.0 + 0.25f64).sqrt() - half_diagonal).abs() < 1e-12);
    // No fov: a 50 mm lens on 36 × 24 mm film spans its diagonal.
    let s = tree(&scene(""));
    let expected = x_fov(
        2.0 * ((36.0f64 * 36.0 + 24.0 * 24.0).sqrt() / 100.0)
            .atan()
            .to_degrees(),
        FovAxis::Diagonal,
        2.0,
    );
    assert!((s.sensors[0].x_fov_degrees - expected).abs() < 1e-9);
}

#[test]
fn references_aliases_and_nesting() {
    let s = tree(&scene(
        r#"<shape type="cube"><ref id="later"/></shape>
        <bsdf type="diffuse" id="later"><rgb name="reflectance" value="0.25"/></bsdf>
        <alias id="later" as="other"/>
        <shape type="rectangle"><ref name="bsdf" id="other"/></shape>"#,
    ));
    for shape in &s.shapes {
        assert_eq!(
            shape.bsdf.as_ref().map(|b| &b.kind),
            Some(&BsdfKind::Diffuse {
                reflectance: rgb(0.25, 0.25, 0.25)
            })
        );
    }
    let (_, _, message) = tree_error(&scene(
        r#"<bsdf type="twosided" id="a"><ref id="a"/></bsdf>"#,
    ));
    assert!(message.contains("nest too deeply"), "{message}");
}

#[test]
fn conversion_to_the_description() {
    let text = scene(
        r#"<integrator type="path"><integer name="max_depth" value="5"/></integrator>
        <emitter type="point"><point name="position" x="1" y="2" z="3"/><rgb name="intensity" value="10"/></emitter>
        <emitter type="directional"><vector name="direction" x="0" y="-2" z="0"/></emitter>
        <shape type="rectangle"><bsdf type="diffuse"><rgb name="reflectance" value="0.2 0.4 0.6"/></bsdf></shape>
        <shape type="cube"><boolean name="flip_normals" value="true"/><bsdf type="conductor"><rgb name="specular_reflectance" value="0.9"/></bsdf></shape>
        <shape type="sphere"><bsdf type="conductor"><string name="material" value="Cu"/></bsdf></shape>
        <shape type="disk"><bsdf type="dielectric"><float name="int_ior" value="1.5"/><float name="ext_ior" value="1.25"/></bsdf></shape>
        <shape type="ply"><string name="filename" value="meshes/wedge.ply"/><bsdf type="twosided"><bsdf type="diffuse"/></bsdf></shape>
        <shape type="obj"><string name="filename" value="../meshes/icosphere.obj"/></shape>"#,
    );
    let d = parse(&text, Path::new(PATH)).expect("converts");
    assert_eq!(
        (d.settings.width, d.settings.height, d.settings.max_depth),
        (32, 16, 4)
    );
    assert_eq!((d.settings.samples_per_pixel, d.settings.cutoff), (4, 0.0));
    assert_eq!(d.lights.len(), 2);
    let Light::Point(point) = &d.lights[0] else {
        panic!("point")
    };
    assert_eq!(
        (point.position, point.intensity.clone()),
        (Vec3::new(1.0, 2.0, 3.0), Rgb::new(10.0, 10.0, 10.0).into())
    );
    assert_eq!(
        point.attenuation,
        crate::lights::Attenuation::INVERSE_SQUARE
    );
    let Light::Directional(directional) = &d.lights[1] else {
        panic!("directional")
    };
    assert_eq!(directional.direction, -Vec3::Y);
    assert_eq!(d.objects.len(), 6);
    let ShapeDescription::Mesh { triangles } = &d.objects[0].shape else {
        panic!("mesh")
    };
    assert_eq!(triangles.len(), 2);
    let ShapeDescription::Mesh { triangles } = &d.objects[1].shape else {
        panic!("mesh")
    };
    // flip_normals: inward normals.
    assert!(triangles.iter().all(|t| {
        let c = (t.vertices()[0] + t.vertices()[1] + t.vertices()[2]) / 3.0;
        t.normals().is_some_and(|n| n[0].dot(c) < 0.0)
    }));
    let material = |i: usize| &d.materials[d.objects[i].material].1;
    assert!(matches!(material(0), Material::Lambertian(_)));
    assert!(
        matches!(material(1), Material::Conductor(c) if c.fresnel == ConductorFresnel::Constant(Rgb::new(0.9, 0.9, 0.9)))
    );
    assert!(
        matches!(material(2), Material::Conductor(c) if matches!(c.fresnel, ConductorFresnel::Complex { .. }))
    );
    assert!(matches!(material(3), Material::Dielectric(g) if g.interior.ior == 1.2));
    assert!(matches!(d.objects[3].shape, ShapeDescription::Disc { radius, .. } if radius == 1.0));
    // twosided keeps Mitsuba's two-sided model (a plain diffuse is black from behind in the path tracer).
    assert!(
        matches!(material(4), Material::Bsdf(b) if matches!(b.as_ref(), BsdfModel::TwoSided(t) if t.front() == t.back()))
    );
    assert!(
        matches!(material(5), Material::Lambertian(_)),
        "no BSDF: Mitsuba's diffuse 0.5"
    );
    let ShapeDescription::Mesh { triangles } = &d.objects[4].shape else {
        panic!("ply")
    };
    assert_eq!(triangles.len(), 8);
}

#[test]
fn the_camera_keeps_mitsubas_image_orientation() {
    let text = scene(
        r#"<sensor type="perspective"/>"#,
    )
    .replace(
        "<sensor type=\"perspective\">\n",
        "<sensor type=\"perspective\"><float name=\"fov\" value=\"90\"/><transform name=\"to_world\"><lookat origin=\"1, 2, 3\" target=\"1, 2, 0\" up=\"0, 1, 0\"/></transform>\n",
    );
    let (_, _, message) = convert_error(&text);
    assert!(message.contains("second <sensor>"), "{message}");
    let text = text.replace("<sensor type=\"perspective\"/>", "");
    let d = parse(&text, Path::new(PATH)).expect("converts");
    let camera = &d.camera;
    assert_eq!(camera.position, Vec3::new(1.0, 2.0, 3.0));
    assert_eq!(camera.look_at, Vec3::new(1.0, 2.0, 2.0));
    assert_eq!(camera.up, Vec3::Y);
    assert_eq!(
        (camera.fov_degrees, camera.fov_axis),
        (90.0, crate::camera::FovAxis::Horizontal)
    );
    // Mitsuba's camera-space +x (left = up × dir = −x here) is the image's left edge; prism's right is
    // forward × up = +x: the same image.
    let built = crate::camera::Camera::look_at(
        camera.position,
        camera.look_at,
        camera.up,
        camera.fov_degrees,
        camera.fov_axis,
        32,
        16,
    )
    .expect("camera");
    let to_world = super::transforms::look_at(
        DVec3::new(1.0, 2.0, 3.0),
        DVec3::new(1.0, 2.0, 0.0),
        DVec3::Y,
    )
    .expect("lookat");
    assert_eq!(
        built.right.as_dvec3(),
        -to_world.transform_vector3(DVec3::X)
    );
    let scaled = text.replace(
        "target=\"1, 2, 0\" up=\"0, 1, 0\"/>",
        "target=\"1, 2, 0\" up=\"0, 1, 0\"/><scale value=\"2\"/>",
    );
    let (_, _, message) = convert_error(&scaled);
    assert!(message.contains("scale factors"), "{message}");
    let mirrored = text.replace(
        "target=\"1, 2, 0\" up=\"0, 1, 0\"/>",
        "target=\"1, 2, 0\" up=\"0, 1, 0\"/><scale x=\"-1\"/>",
    );
    let (_, _, message) = convert_error(&mirrored);
    assert!(
        message.contains("not supported yet: a mirrored camera"),
        "{message}"
    );
    let _ = DMat4::IDENTITY;
}

#[test]
fn what_the_description_cannot_hold_is_named_with_its_place() {
    let cases: &[(&str, &str)] = &[
        (
            r#"<shape type="rectangle"><emitter type="area"><texture name="radiance" type="checkerboard"/></emitter></shape>"#,
            "not supported yet: a textured or non-area emitter",
        ),
        (
            r#"<shape type="cube"><bsdf type="roughconductor"><texture name="alpha" type="checkerboard"/></bsdf></shape>"#,
            "not supported yet: a texture as alpha_u",
        ),
        (
            r#"<shape type="cube"><bsdf type="diffuse"><texture name="reflectance" type="checkerboard"><texture name="color0" type="checkerboard"/></texture></bsdf></shape>"#,
            "not supported yet: a texture as checkerboard color0",
        ),
        (
            r#"<shape type="cube"><bsdf type="conductor"><texture name="eta" type="checkerboard"/></bsdf></shape>"#,
            "not supported yet: a texture as eta",
        ),
        (
            r#"<integrator type="path"><integer name="max_depth" value="0"/></integrator>"#,
            "not supported yet: max_depth 0",
        ),
    ];
    for (body, expected) in cases {
        let text = scene(body);
        let (line, column, message) = convert_error(&text);
        assert!(message.contains(expected), "{body}: {message}");
        assert_eq!(line, 5, "{body}: {message}");
        assert!(column > 1 || body.starts_with('<'), "{column}");
    }
    // Reconstruction filters convert: the film's default is Mitsuba's Gaussian (σ 0.5), tent has radius 1.
    use crate::reconstruction_filter::ReconstructionFilter;
    let text = scene("").replace("<rfilter type=\"box\"/>", "");
    let description = parse(&text, Path::new("scenes/mitsuba/test.xml")).expect("converts");
    assert_eq!(description.settings.filter, ReconstructionFilter::GAUSSIAN);
    let text = scene("").replace("<rfilter type=\"box\"/>", "<rfilter type=\"tent\"/>");
    let description = parse(&text, Path::new("scenes/mitsuba/test.xml")).expect("converts");
    assert_eq!(description.settings.filter, ReconstructionFilter::TENT);
}

#[test]
fn errors_name_line_and_column() {
    let cases: &[(&str, (usize, usize), &str)] = &[
        ("<bogus/>", (5, 1), "unsupported XML element: <bogus>"),
        (
            "<shape type=\"cube\" colour=\"red\"/>",
            (5, 20),
            "unexpected attribute 'colour' in <shape>",
        ),
        (
            "<shape type=\"cube\"><float name=\"radius\" value=\"1\"/></shape>",
            (5, 20),
            "unexpected property 'radius' (a float) in <shape type=\"cube\">",
        ),
        (
            "<shape type=\"sphere\"><string name=\"radius\" value=\"1\"/></shape>",
            (5, 22),
            "wrong type: expected a float, found a string",
        ),
        (
            "<shape type=\"sphere\"><float name=\"radius\" value=\"one\"/></shape>",
            (5, 22),
            "could not parse floating point value \"one\"",
        ),
        (
            "<shape type=\"sphere\"><float name=\"radius\" value=\"inf\"/></shape>",
            (5, 22),
            "could not parse floating point value",
        ),
        (
            "<shape type=\"sphere\"><integer name=\"radius\" value=\"1.5\"/></shape>",
            (5, 22),
            "could not parse integer value",
        ),
        (
            "<shape type=\"cube\"><ref id=\"nothing\"/></shape>",
            (5, 20),
            "reference to an undefined id \"nothing\"",
        ),
        (
            "<bsdf type=\"diffuse\" id=\"a\"/><bsdf type=\"diffuse\" id=\"a\"/>",
            (5, 30),
            "duplicate id \"a\" (previous was at 5:1)",
        ),
        (
            "<translate x=\"1\"/>",
            (5, 1),
            "can only appear inside a <transform>",
        ),
        (
            "<shape type=\"cube\"><transform name=\"to_world\"><lookat origin=\"0 0 0\" target=\"0 0 0\"/></transform></shape>",
            (5, 47),
            "invalid lookat",
        ),
        (
            "<shape type=\"cube\"><transform name=\"to_world\"><rotate angle=\"10\"/></transform></shape>",
            (5, 47),
            "rotation axis cannot be zero",
        ),
        (
            "<shape type=\"cube\"><transform name=\"to_world\"><matrix value=\"1 2 3\"/></transform></shape>",
            (5, 47),
            "matrix must have 9 or 16 values, got 3",
        ),
        (
            "<shape type=\"cube\"><transform name=\"to_world\"><matrix value=\"1 0 0 0 0 1 0 0 0 0 1 0 0 0 1 1\"/></transform></shape>",
            (5, 20),
            "projective",
        ),
        (
            "<shape type=\"cube\"><transform name=\"to_world\"><shear/></transform></shape>",
            (5, 47),
            "unexpected <shear> element inside <transform>",
        ),
        (
            "<shape type=\"torus\"/>",
            (5, 1),
            "not supported yet: shape type \"torus\"",
        ),
        (
            "<bsdf type=\"principled\"/>",
            (5, 1),
            "not supported yet: bsdf type \"principled\"",
        ),
        (
            "<emitter type=\"spot\"/>",
            (5, 1),
            "not supported yet: emitter type \"spot\"",
        ),
        (
            "<shape type=\"ply\"><string name=\"filename\" value=\"missing.ply\"/></shape>",
            (5, 19),
            "not found",
        ),
        (
            "<bsdf type=\"diffuse\"><rgb name=\"reflectance\" value=\"2\"/></bsdf>",
            (5, 22),
            "must be in the range [0, 1]",
        ),
        (
            "<bsdf type=\"diffuse\"><rgb name=\"reflectance\" value=\"1 2\"/></bsdf>",
            (5, 22),
            "one or three values",
        ),
        (
            "<bsdf type=\"diffuse\"><spectrum name=\"reflectance\" value=\"500:1, 400:2\"/></bsdf>",
            (5, 22),
            "increasing order",
        ),
        (
            "<bsdf type=\"dielectric\"><string name=\"int_ior\" value=\"kryptonite\"/></bsdf>",
            (5, 25),
            "unable to find an IOR value for \"kryptonite\"",
        ),
        (
            "<bsdf type=\"conductor\"><string name=\"material\" value=\"Xx\"/></bsdf>",
            (5, 24),
            "unknown conductor material \"Xx\"",
        ),
        (
            "<bsdf type=\"conductor\"><string name=\"material\" value=\"Au\"/><rgb name=\"eta\" value=\"1\"/></bsdf>",
            (5, 24),
            "either (eta, k) or material",
        ),
        (
            "<bsdf type=\"roughconductor\"><float name=\"alpha_u\" value=\"0.1\"/></bsdf>",
            (5, 1),
            "both 'alpha_u' and 'alpha_v'",
        ),
        (
            "<bsdf type=\"roughconductor\"><string name=\"distribution\" value=\"phong\"/></bsdf>",
            (5, 29),
            "invalid distribution \"phong\"",
        ),
        (
            "<bsdf type=\"diffuse\"><spectrum type=\"blackbody\" name=\"reflectance\"><float name=\"temperature\" value=\"3000\"/></spectrum></bsdf>",
            (5, 22),
            "only makes sense for emission",
        ),
        (
            "<emitter type=\"point\"><point name=\"position\" value=\"0\"/><transform name=\"to_world\"/></emitter>",
            (5, 57),
            "only one of the parameters 'position' and 'to_world'",
        ),
        (
            "<emitter type=\"area\"/>",
            (5, 1),
            "must be attached to a <shape>",
        ),
        (
            "<emitter type=\"area\" id=\"l\"/><shape type=\"cube\"><ref id=\"l\"/></shape><shape type=\"sphere\"><ref id=\"l\"/></shape>",
            (5, 91),
            "already attached to another shape",
        ),
        (
            "<shape type=\"cube\"><emitter type=\"point\"/></shape>",
            (5, 20),
            "cannot be attached to a shape",
        ),
        (
            "<shape type=\"cube\"><bsdf type=\"diffuse\"/><bsdf type=\"diffuse\"/></shape>",
            (5, 42),
            "only one <bsdf>",
        ),
        (
            "<float name=\"x\" value=\"1\"><float name=\"y\" value=\"2\"/></float>",
            (5, 27),
            "cannot occur inside the property <float>",
        ),
        (
            "<include filename=\"other.xml\"/>",
            (5, 1),
            "not supported yet: <include>",
        ),
        (
            "<medium type=\"homogeneous\"/>",
            (5, 1),
            "not supported yet: <medium>",
        ),
        (
            "<shape type=\"cube\"><float name=\"x\" value=\"1\"/><float name=\"x\" value=\"2\"/></shape>",
            (5, 47),
            "property 'x' of <shape type=\"cube\"> was already set at 5:20",
        ),
        (
            "<spectrum name=\"x\" filename=\"a.spd\"/>",
            (5, 1),
            "not supported yet: <spectrum filename",
        ),
        (
            "<boolean name=\"x\" value=\"yes\"/>",
            (5, 1),
            "must be \"true\" or \"false\"",
        ),
        ("<shape/>", (5, 1), "<shape> needs the attribute 'type'"),
        (
            "<shape type=\"cube\" type=\"disk\"/>",
            (5, 1),
            "malformed XML",
        ),
    ];
    for (body, (line, column), expected) in cases {
        let text = scene(body);
        let (l, c, message) = tree_error(&text);
        assert!(message.contains(expected), "{body}: {message}");
        if !expected.starts_with("malformed") {
            assert_eq!((l, c), (*line, *column), "{body}: {message}");
        }
    }
}

#[test]
fn the_root_and_version_are_checked() {
    let (l, c, m) = tree_error("<bsdf type=\"diffuse\" version=\"3.0.0\"/>");
    assert_eq!((l, c), (1, 1));
    assert!(m.contains("root element must be <scene>"), "{m}");
    let (_, _, m) = tree_error("<scene/>");
    assert!(m.contains("needs the attribute 'version'"), "{m}");
    let (l, c, m) = tree_error("<scene version=\"0.6.0\"/>");
    assert_eq!((l, c), (1, 8));
    assert!(m.contains("version \"0.6.0\" is not supported"), "{m}");
    let (_, _, m) = tree_error("<scene version=\"three\"/>");
    assert!(m.contains("invalid version number"), "{m}");
    match parse("<scene version=\"3.0.0\"/>", Path::new(PATH)) {
        Err(SceneError::Scene { message, .. }) => assert!(message.contains("no <sensor>")),
        other => panic!("{other:?}"),
    }
}

#[test]
fn the_reference_scenes_parse() {
    for entry in std::fs::read_dir("scenes/mitsuba").expect("scenes/mitsuba") {
        let path = entry.expect("entry").path();
        if path.extension().is_some_and(|e| e == "xml") {
            let tree = super::load_tree(&path, &[]).unwrap_or_else(|e| panic!("{e}"));
            assert_eq!(
                tree.sensors[0].film.rfilter.kind,
                FilterKind::Box,
                "{path:?}"
            );
            assert!(tree.integrator.is_some(), "{path:?}: explicit integrator");
            // Conversion either succeeds or names what is not supported yet.
            match super::load_file(&path) {
                Ok(_) => {}
                Err(SceneError::Invalid { message, .. }) => {
                    assert!(
                        message.starts_with("not supported yet"),
                        "{path:?}: {message}"
                    );
                }
                Err(other) => panic!("{path:?}: {other}"),
            }
        }
    }
}

#[test]
fn a_malformed_corpus_never_panics() {
    let text = std::fs::read_to_string("scenes/mitsuba/cornell-box.xml").expect("scene");
    let path = Path::new("scenes/mitsuba/cornell-box.xml");
    // Every truncation.
    for cut in (0..text.len()).filter(|i| text.is_char_boundary(*i)) {
        let _ = parse_tree(&text[..cut], path, &[]);
    }
    // Deterministic byte corruption (a small LCG), kept valid UTF-8.
    let mut state = 0x2545_f491_u64;
    let bytes = text.as_bytes();
    for _ in 0..2000 {
        let mut corrupted = bytes.to_vec();
        for _ in 0..3 {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1);
            let at = (state >> 33) as usize % corrupted.len();
            let replacement = b"<>/=\"' $a1.-x\n"[(state >> 20) as usize % 14];
            corrupted[at] = replacement;
        }
        if let Ok(s) = std::str::from_utf8(&corrupted) {
            let _ = parse(s, path);
        }
    }
    for snippet in [
        "",
        "<",
        "<scene",
        "<scene version=\"3.0.0\">",
        "<scene version=\"3.0.0\"><shape type=\"obj\"><string name=\"filename\" value=\"/\"/></shape></scene>",
        "<scene version=\"3.0.0\"><default name=\"a\" value=\"$a\"/><float name=\"$a\" value=\"1\"/></scene>",
        "<scene version=\"3.0.0\"><texture type=\"checkerboard\" id=\"t\"><ref name=\"color0\" id=\"t\"/></texture><bsdf type=\"diffuse\"><ref name=\"reflectance\" id=\"t\"/></bsdf></scene>",
        "<!DOCTYPE scene><scene version=\"3.0.0\"/>",
        "<scene version=\"3.0.0\">&bogus;</scene>",
        "<scene version=\"3.0.0\"><rgb name=\"x\" value=\"nan\"/></scene>",
    ] {
        let _ = parse(snippet, path);
    }
}

#[test]
fn spheres_become_mitsubas_world_spheres() {
    let text = scene(
        r#"<shape type="sphere"><point name="center" x="1" y="0" z="0"/><float name="radius" value="0.5"/>
            <transform name="to_world"><rotate y="1" angle="90"/><scale value="2"/><translate y="3"/></transform></shape>
        <shape type="sphere"><transform name="to_world"><scale x="1" y="3" z="1"/></transform></shape>"#,
    );
    let d = parse(&text, Path::new(PATH)).expect("converts");
    // to_world · translate(center) · scale(radius): the centre (1, 0, 0) turns to (0, 0, −1), doubles and
    // rises by 3; the radius doubles.
    // A similarity stays the unit sphere under the whole map, so that the uv turns with it.
    let ShapeDescription::Sphere { center, radius, .. } = d.objects[0].shape else {
        panic!("sphere")
    };
    let transform = &d.objects[0].transform;
    let sphere = crate::shapes::Sphere::new(center, radius, transform);
    assert!(
        close(sphere.center, DVec3::new(0.0, 3.0, -2.0)),
        "{}",
        sphere.center
    );
    assert!((sphere.radius - 1.0).abs() < 1e-12);
    assert!(sphere.transform.is_none(), "a sphere, not an ellipsoid");
    // Mitsuba renders a sphere (and warns) where to_world is not a similarity.
    assert!(
        matches!(d.objects[1].shape, ShapeDescription::Sphere { radius, .. } if (radius - 1.0).abs() < 1e-12)
    );
    assert!(
        d.warnings.iter().any(|w| w.contains("non-uniform scale")),
        "{:?}",
        d.warnings
    );
    // Normals inward: flipped, or under a mirroring to_world (Mitsuba's sphere.cpp flips them where
    // the transform's scale is negative); both together cancel.
    let inward = |shape: &str| {
        let d = parse(&scene(shape), Path::new(PATH)).expect("converts");
        let ShapeDescription::Sphere { inward, .. } = d.objects[0].shape else {
            panic!("not a sphere: {:?}", d.objects[0].shape);
        };
        inward
    };
    let mirror = r#"<transform name="to_world"><scale x="-1"/></transform>"#;
    let flip = r#"<boolean name="flip_normals" value="true"/>"#;
    assert!(!inward(r#"<shape type="sphere"/>"#));
    assert!(inward(&format!(r#"<shape type="sphere">{flip}</shape>"#)));
    assert!(inward(&format!(r#"<shape type="sphere">{mirror}</shape>"#)));
    assert!(!inward(&format!(
        r#"<shape type="sphere">{mirror}{flip}</shape>"#
    )));
}

/// The converted material's BSDF (scene materials that are Mitsuba BSDFs).
fn bsdf_of(d: &crate::scene::description::SceneDescription, object: usize) -> &BsdfModel {
    match &d.materials[d.objects[object].material].1 {
        Material::Bsdf(bsdf) => bsdf,
        other => panic!("object {object}: expected a BSDF, got {other:?}"),
    }
}

#[test]
fn thin_dielectric_and_two_sided_convert() {
    let text = scene(
        r#"<shape type="rectangle"><bsdf type="thindielectric"><float name="int_ior" value="1.5"/><float name="ext_ior" value="1.0"/><rgb name="specular_transmittance" value="0.8"/></bsdf></shape>
        <shape type="rectangle"><bsdf type="thindielectric"/></shape>
        <shape type="rectangle"><bsdf type="twosided"><bsdf type="diffuse"><rgb name="reflectance" value="0.8, 0.3, 0.1"/></bsdf></bsdf></shape>
        <shape type="rectangle"><bsdf type="twosided"><bsdf type="diffuse"><rgb name="reflectance" value="0.1"/></bsdf><bsdf type="diffuse"><rgb name="reflectance" value="0.9"/></bsdf></bsdf></shape>
        <shape type="rectangle"><bsdf type="twosided"><boolean name="allow_transmission" value="true"/><bsdf type="dielectric"/><bsdf type="roughconductor"/></bsdf></shape>"#,
    );
    let d = parse(&text, Path::new(PATH)).expect("converts");
    let ctx = BsdfContext::default();
    let uv = glam::Vec2::ZERO;
    let BsdfModel::ThinDielectric(thin) = bsdf_of(&d, 0) else {
        panic!("thindielectric")
    };
    let p = thin.parameters();
    assert_eq!((p.int_ior, p.ext_ior), (1.5, 1.0));
    assert_eq!(p.specular_transmittance, Texture2d::grey(0.8));
    assert_eq!(p.specular_reflectance, Texture2d::grey(1.0));
    // Normal incidence: R = 0.04, the slab reflects R′ = 2R/(1 + R) and passes 1 − R′ straight through.
    let through: Rgb = bsdf_of(&d, 0).eval_null_transmission(Vec3::Z, uv, &());
    assert!(
        (through.r - 0.8 * (1.0 - 0.08 / 1.04)).abs() < 1e-6,
        "{through:?}"
    );
    // Mitsuba's defaults: bk7 in air.
    let BsdfModel::ThinDielectric(default) = bsdf_of(&d, 1) else {
        panic!("thindielectric")
    };
    assert_eq!(
        (default.parameters().int_ior, default.parameters().ext_ior),
        (1.5046, 1.000277)
    );
    // One nested BSDF: the same on both sides, seen from below through the mirrored frame.
    let BsdfModel::TwoSided(one) = bsdf_of(&d, 2) else {
        panic!("twosided")
    };
    assert_eq!(one.front(), one.back());
    let below = Vec3::new(0.3, 0.0, -0.9).normalize();
    let sample = bsdf_of(&d, 2)
        .sample::<Rgb>(&ctx, below, uv, 0.5, glam::Vec2::new(0.3, 0.6), &())
        .expect("reflects from behind");
    assert!(sample.wi.z < 0.0);
    assert_eq!(sample.weight, Rgb::new(0.8, 0.3, 0.1));
    // Two: the second from behind.
    let two = bsdf_of(&d, 3);
    let BsdfModel::TwoSided(sides) = two else {
        panic!("twosided")
    };
    assert_ne!(sides.front(), sides.back());
    assert!((two.eval_diffuse_reflectance(Vec3::Z, uv).r - 0.1).abs() < 1e-6);
    assert!((two.eval_diffuse_reflectance(-Vec3::Z, uv).r - 0.9).abs() < 1e-6);
    // allow_transmission lets a dielectric in (src/bsdfs/twosided.cpp refuses it otherwise).
    let BsdfModel::TwoSided(glass) = bsdf_of(&d, 4) else {
        panic!("twosided")
    };
    assert!(matches!(glass.front(), BsdfModel::Dielectric(_)));
    assert!(matches!(glass.back(), BsdfModel::RoughConductor(_)));
    let refused = scene(
        r#"<shape type="rectangle"><bsdf type="twosided"><bsdf type="diffuse"/><bsdf type="thindielectric"/></bsdf></shape>"#,
    );
    let (line, column, message) = convert_error(&refused);
    assert_eq!((line, column), (5, 25), "{message}");
    assert!(
        message.contains("twosided can only wrap materials without transmission (thindielectric"),
        "{message}"
    );
}

#[test]
fn textures_convert_into_bsdf_parameters() {
    let text = scene(
        r#"<texture type="bitmap" id="grid"><string name="filename" value="textures/grid.png"/><string name="filter_type" value="nearest"/></texture>
        <shape type="rectangle"><bsdf type="diffuse"><texture type="checkerboard" name="reflectance"><rgb name="color0" value="0.8, 0.8, 0.75"/><rgb name="color1" value="0.1, 0.1, 0.15"/><transform name="to_uv"><scale x="4" y="4"/></transform></texture></bsdf></shape>
        <shape type="rectangle"><bsdf type="diffuse"><ref name="reflectance" id="grid"/></bsdf></shape>
        <shape type="sphere"><bsdf type="plastic"><ref name="diffuse_reflectance" id="grid"/></bsdf></shape>
        <shape type="rectangle"><bsdf type="conductor"><string name="material" value="Au"/><texture type="checkerboard" name="specular_reflectance"/></bsdf></shape>
        <shape type="rectangle"><bsdf type="roughplastic"><texture type="bitmap" name="specular_reflectance"><string name="filename" value="textures/grid.png"/><boolean name="raw" value="true"/><string name="wrap_mode" value="mirror"/></texture></bsdf></shape>
        <shape type="rectangle"><bsdf type="dielectric"><rgb name="specular_transmittance" value="0.5"/></bsdf></shape>
        <shape type="rectangle"><bsdf type="thindielectric"><texture type="bitmap" name="specular_reflectance"><string name="filename" value="textures/sky.exr"/><string name="wrap_mode" value="clamp"/><transform name="to_uv"><translate x="0.5"/></transform></texture></bsdf></shape>"#,
    );
    let d = parse(&text, Path::new(PATH)).expect("converts");
    // Checkerboard (src/textures/checkerboard.cpp): color0 at uv (0, 0); to_uv = scale 4 makes 8×8 cells.
    let BsdfModel::Diffuse(floor) = bsdf_of(&d, 0) else {
        panic!("diffuse")
    };
    let checker = floor.reflectance();
    assert!(matches!(checker, Texture2d::Checkerboard { .. }));
    assert_eq!(
        checker.eval(glam::Vec2::new(0.05, 0.05)),
        Rgb::new(0.8, 0.8, 0.75)
    );
    assert_eq!(
        checker.eval(glam::Vec2::new(0.2, 0.05)),
        Rgb::new(0.1, 0.1, 0.15)
    );
    assert_eq!(
        checker.eval(glam::Vec2::new(0.2, 0.2)),
        Rgb::new(0.8, 0.8, 0.75)
    );
    // Bitmap: nearest, repeat by default, sRGB-decoded; the image's top row at v = 0 (the grid's white
    // marker is in its top-left corner).
    let BsdfModel::Diffuse(card) = bsdf_of(&d, 1) else {
        panic!("diffuse")
    };
    let Texture2d::Bitmap {
        image,
        filter,
        wrap,
        to_uv,
    } = card.reflectance()
    else {
        panic!("bitmap")
    };
    assert_eq!((image.width(), image.height()), (64, 64));
    assert_eq!(
        (*filter, *wrap, *to_uv),
        (
            FilterType::Nearest,
            WrapMode::Repeat,
            glam::Affine2::IDENTITY
        )
    );
    let marker = card.reflectance().eval(glam::Vec2::new(0.001, 0.001));
    assert_eq!(marker, image.texel(0, 0));
    assert!(
        marker.r > 0.9 && marker.g > 0.9 && marker.b > 0.9,
        "{marker:?}"
    );
    // The same file is read once and shared by the BSDFs that reference it.
    let BsdfModel::Plastic(plastic) = bsdf_of(&d, 2) else {
        panic!("plastic")
    };
    let Texture2d::Bitmap { image: shared, .. } = &plastic.parameters().diffuse_reflectance else {
        panic!("bitmap")
    };
    assert!(std::sync::Arc::ptr_eq(image, shared));
    // A preset conductor with a textured factor keeps both (conductor.cpp multiplies them).
    let BsdfModel::Conductor(gold) = bsdf_of(&d, 3) else {
        panic!("conductor")
    };
    assert_ne!(gold.parameters().eta.rgb(), Rgb::BLACK);
    assert!(matches!(
        gold.parameters().specular_reflectance,
        Texture2d::Checkerboard { color0, color1, .. }
            if color0 == Rgb::new(0.4, 0.4, 0.4) && color1 == Rgb::new(0.2, 0.2, 0.2)
    ));
    // raw: no sRGB decoding; its own (mirror) wrap mode.
    let BsdfModel::RoughPlastic(rough) = bsdf_of(&d, 4) else {
        panic!("roughplastic")
    };
    let Texture2d::Bitmap {
        image: raw,
        wrap,
        filter,
        ..
    } = &rough.parameters().plastic.specular_reflectance
    else {
        panic!("bitmap")
    };
    assert!(!std::sync::Arc::ptr_eq(image, raw), "raw is another image");
    assert_eq!((*wrap, *filter), (WrapMode::Mirror, FilterType::Bilinear));
    let middle = (image.texel(32, 32).g, raw.texel(32, 32).g);
    assert!(
        (middle.0 - srgb_to_linear(middle.1)).abs() < 1e-4,
        "{middle:?}"
    );
    // A dielectric with factors is Mitsuba's BSDF rather than prism's plain glass.
    let BsdfModel::Dielectric(glass) = bsdf_of(&d, 5) else {
        panic!("dielectric")
    };
    assert_eq!(
        glass.parameters().specular_transmittance,
        Texture2d::grey(0.5)
    );
    // An EXR texture is linear, with its to_uv and clamp.
    let BsdfModel::ThinDielectric(thin) = bsdf_of(&d, 6) else {
        panic!("thindielectric")
    };
    let Texture2d::Bitmap {
        image: sky,
        wrap,
        to_uv,
        ..
    } = &thin.parameters().specular_reflectance
    else {
        panic!("bitmap")
    };
    assert_eq!(
        (sky.width(), sky.height(), *wrap),
        (128, 64, WrapMode::Clamp)
    );
    assert_eq!(
        to_uv.transform_point2(glam::Vec2::ZERO),
        glam::Vec2::new(0.5, 0.0)
    );
}

/// The sRGB transfer function's inverse (IEC 61966-2-1).
fn srgb_to_linear(value: f32) -> f32 {
    if value <= 0.040_45 {
        value / 12.92
    } else {
        ((value + 0.055) / 1.055).powf(2.4)
    }
}

#[test]
fn texture_errors_name_the_texture() {
    let missing = scene(
        r#"<shape type="rectangle"><bsdf type="diffuse"><texture type="bitmap" name="reflectance"><string name="filename" value="textures/missing.png"/></texture></bsdf></shape>"#,
    );
    // A missing file is named at its filename; one that is no image at the texture.
    let (line, column, message) = convert_error(&missing);
    assert_eq!((line, column), (5, 88), "{message}");
    assert!(message.contains("missing.png"), "{message}");
    let not_an_image = missing.replace("textures/missing.png", "meshes/wedge.ply");
    let (line, column, message) = convert_error(&not_an_image);
    assert_eq!((line, column), (5, 46), "{message}");
    assert!(message.contains("unsupported texture format"), "{message}");
    let uint8 = scene(
        r#"<shape type="rectangle"><bsdf type="diffuse"><texture type="bitmap" name="reflectance"><string name="filename" value="textures/grid.png"/><string name="format" value="uint8"/></texture></bsdf></shape>"#,
    );
    let (line, _, message) = convert_error(&uint8);
    assert_eq!(line, 5);
    assert!(
        message.contains("not supported yet: a bitmap with format \"uint8\""),
        "{message}"
    );
    // Mitsuba's other storage formats only change rounding: accepted.
    for format in ["auto", "variant", "float16", "fp16"] {
        let text = uint8.replace("uint8", format);
        parse(&text, Path::new(PATH)).unwrap_or_else(|e| panic!("{format}: {e}"));
    }
}

#[test]
fn a_turned_sphere_turns_its_uv() {
    // rotate y 90° maps the object's +z pole to world +x: v = 0 there, v = ½ at world ±y.
    let text = scene(
        r#"<shape type="sphere"><float name="radius" value="0.5"/><transform name="to_world"><rotate y="1" angle="90"/><scale value="2"/><translate y="3"/></transform></shape>"#,
    );
    let d = parse(&text, Path::new(PATH)).expect("converts");
    let ShapeDescription::Sphere { center, radius, .. } = d.objects[0].shape else {
        panic!("sphere")
    };
    let sphere = crate::shapes::Sphere::new(center, radius, &d.objects[0].transform);
    let world_center = Vec3::new(0.0, 3.0, 0.0);
    let hit = |direction: Vec3| {
        let origin = world_center + direction * 10.0;
        let ray = crate::math::Ray::new(origin, -direction);
        let candidate = sphere.intersect(&ray, f32::INFINITY).expect("hits");
        sphere.surface(&ray, &candidate).uv
    };
    let pole = hit(Vec3::X);
    assert!(pole.y.abs() < 1e-4, "{pole}");
    let other_pole = hit(-Vec3::X);
    assert!((other_pole.y - 1.0).abs() < 1e-4, "{other_pole}");
    // Object +x is world −z (φ = 0), object +y stays +y (φ = ¼).
    let seam = hit(-Vec3::Z);
    assert!(seam.x.abs() < 1e-4 || (seam.x - 1.0).abs() < 1e-4, "{seam}");
    assert!((seam.y - 0.5).abs() < 1e-4, "{seam}");
    let quarter = hit(Vec3::Y);
    assert!(
        (quarter - glam::Vec2::new(0.25, 0.5)).length() < 1e-4,
        "{quarter}"
    );
}

#[test]
fn a_shape_without_a_bsdf_gets_mitsubas_default_black_when_it_emits() {
    // Mitsuba 3 (`Shape::Shape`, src/render/shape.cpp) gives a shape without a BSDF a diffuse of reflectance
    // 0.5, and of reflectance 0 when it carries an area emitter: its area lights reflect nothing. A grey
    // default there brightened every scene with a light that other lights shine on by 1–2 %.
    let text = scene(
        r#"<shape type="rectangle" id="lamp"><emitter type="area"><rgb name="radiance" value="1"/></emitter></shape>
        <shape type="sphere" id="ball"/>"#,
    );
    let d = parse(&text, Path::new(PATH)).expect("converts");
    let diffuse = |reflectance: f32| {
        Material::Lambertian(crate::materials::Lambertian::new(
            crate::materials::Texture::Solid(crate::materials::SurfaceColor::opaque(Rgb::new(
                reflectance,
                reflectance,
                reflectance,
            ))),
        ))
    };
    let material = |i: usize| &d.materials[d.objects[i].material].1;
    assert!(d.objects[0].emission.is_some());
    assert_eq!(
        material(0),
        &diffuse(0.0),
        "an emitter's default BSDF is black"
    );
    assert_eq!(
        material(1),
        &diffuse(0.5),
        "any other shape's is diffuse 0.5"
    );
}

#[test]
fn the_direct_integrator_is_the_path_tracer_at_direct_lighting_depth() {
    let text = scene(
        r#"<integrator type="direct"><integer name="emitter_samples" value="4"/></integrator>"#,
    );
    let d = parse(&text, Path::new(PATH)).expect("converts");
    assert_eq!(
        d.settings.integrator,
        crate::scene::description::IntegratorKind::Path
    );
    // Mitsuba's depth 2 (direct lighting) is prism's 1.
    assert_eq!(d.settings.max_depth, 1);
    let text = scene(
        r#"<integrator type="direct"><integer name="bsdf_samples" value="-1"/></integrator>"#,
    );
    let (line, _, message) = convert_error(&text);
    assert_eq!(line, 5, "{message}");
}

#[test]
fn max_depth_one_sees_only_the_emitters() {
    let text =
        scene(r#"<integrator type="path"><integer name="max_depth" value="1"/></integrator>"#);
    let d = parse(&text, Path::new(PATH)).expect("converts");
    assert_eq!(d.settings.max_depth, 0);
    // The path tracer then follows only the camera segment (Mitsuba's depth 1).
    let built = crate::scene::build::build(&d, crate::accel::Traversal::Bvh).expect("builds");
    let integrator = crate::integrators::Integrator::for_scene(&built);
    assert!(
        matches!(integrator, crate::integrators::Integrator::Path(ref p) if p.max_depth == Some(1)),
        "{integrator:?}"
    );
}

#[test]
fn a_mirror_with_a_tabulated_reflectance_stays_prisms_own_conductor() {
    // eta 0, k 1 (Mitsuba's defaults for a plain conductor) with a `λ:v` reflectance: the tabulated
    // mirror both integrators render, not the path-tracer-only Mitsuba BSDF.
    let text = scene(
        r#"<shape type="sphere"><bsdf type="conductor"><spectrum name="specular_reflectance" value="400:0.2, 700:0.9"/></bsdf></shape>"#,
    );
    let d = parse(&text, Path::new(PATH)).expect("converts");
    let material = &d.materials[d.objects[0].material].1;
    assert!(
        matches!(material, Material::Conductor(c) if matches!(c.fresnel, ConductorFresnel::Measured(_))),
        "{material:?}"
    );
}

#[test]
fn a_mesh_without_normals_gets_mitsubas_smooth_ones() {
    // A regular octahedron given by its faces alone: at each corner four faces meet at equal angles, so
    // the angle-weighted normal points straight out of the corner. With face_normals the faces stay flat.
    let directory = tempfile::tempdir().expect("scratch directory");
    let obj = "v 1 0 0\nv -1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nv 0 0 -1\n\
               f 1 3 5\nf 3 2 5\nf 2 4 5\nf 4 1 5\nf 3 1 6\nf 2 3 6\nf 4 2 6\nf 1 4 6\n";
    std::fs::write(directory.path().join("octahedron.obj"), obj).expect("obj");
    let text = scene(
        r#"<shape type="obj"><string name="filename" value="octahedron.obj"/></shape>
        <shape type="obj"><string name="filename" value="octahedron.obj"/><boolean name="face_normals" value="true"/></shape>"#,
    );
    let d =
        parse(&text, &directory.path().join("octahedron.xml")).unwrap_or_else(|e| panic!("{e}"));
    let ShapeDescription::Mesh { triangles } = &d.objects[0].shape else {
        panic!("mesh")
    };
    assert_eq!(triangles.len(), 8);
    for t in triangles {
        let normals = t.normals().expect("smooth normals");
        for (n, p) in normals.iter().zip(t.vertices()) {
            assert!((*n - p).length() < 1e-6, "normal {n} at corner {p}");
        }
    }
    let ShapeDescription::Mesh { triangles } = &d.objects[1].shape else {
        panic!("mesh")
    };
    assert!(triangles.iter().all(|t| t.normals().is_none()));
}

#[test]
fn a_shape_takes_an_area_emitter_declared_at_the_top_by_reference() {
    let d = parse(
        &scene(
            r#"<emitter type="area" id="light"><rgb name="radiance" value="2"/></emitter>
<shape type="rectangle"><ref id="light"/></shape>"#,
        ),
        Path::new(PATH),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(d.objects.len(), 1);
    assert!(
        d.objects[0].emission.is_some(),
        "the rectangle emits: {:?}",
        d.objects[0].emission
    );
}

#[test]
fn a_ply_without_normals_is_smoothed_only_where_faces_share_a_vertex() {
    // Two faces folded along the x axis, as a PLY (Mitsuba's loader keeps its vertices as given): with
    // the fold's two vertices shared, the normals there lean halfway; with them repeated per face, each
    // face stays flat.
    let ply = |vertices: &str, count: usize, faces: &str| {
        format!(
            "ply\nformat ascii 1.0\nelement vertex {count}\nproperty float x\nproperty float y\nproperty float z\n\
             element face 2\nproperty list uchar int vertex_indices\nend_header\n{vertices}{faces}"
        )
    };
    let directory = tempfile::tempdir().expect("scratch directory");
    let shared = ply("0 0 0\n1 0 0\n0 1 0\n0 0 1\n", 4, "3 0 1 2\n3 1 0 3\n");
    let repeated = ply(
        "0 0 0\n1 0 0\n0 1 0\n1 0 0\n0 0 0\n0 0 1\n",
        6,
        "3 0 1 2\n3 3 4 5\n",
    );
    std::fs::write(directory.path().join("shared.ply"), shared).expect("ply");
    std::fs::write(directory.path().join("repeated.ply"), repeated).expect("ply");
    let text = scene(
        r#"<shape type="ply"><string name="filename" value="shared.ply"/></shape>
        <shape type="ply"><string name="filename" value="repeated.ply"/></shape>"#,
    );
    let d = parse(&text, &directory.path().join("fold.xml")).unwrap_or_else(|e| panic!("{e}"));
    let normals_at_origin = |object: usize| {
        let ShapeDescription::Mesh { triangles } = &d.objects[object].shape else {
            panic!("mesh")
        };
        triangles
            .iter()
            .map(|t| {
                let corner = t
                    .vertices()
                    .iter()
                    .position(|p| *p == Vec3::ZERO)
                    .expect("origin");
                t.normals().expect("normals")[corner]
            })
            .collect::<Vec<_>>()
    };
    // Faces with normals +z and +y (as wound), each at a right angle at the origin: shared, the origin's
    // normal is their bisector.
    let bisector = Vec3::new(0.0, 1.0, 1.0).normalize();
    assert!(
        normals_at_origin(0)
            .iter()
            .all(|n| (*n - bisector).length() < 1e-6)
    );
    let flat = normals_at_origin(1);
    assert!(
        (flat[0] - Vec3::Z).length() < 1e-6 && (flat[1] - Vec3::Y).length() < 1e-6,
        "{flat:?}"
    );
}
