//! The EXR writer: values and attributes survive a round trip, half output clamps and counts, the
//! reader used by `prism tonemap` sees the same pixels, and a failed write never clobbers a previous file.

mod common;

use exr::meta::attribute::{AttributeValue, Text};
use exr::prelude::*;
use glam::{Mat4, Vec3};

use prism::film::FrameBuffer;
use prism::output::exr_read::read_rgba;
use prism::output::exr_write::{ExrMetadata, Precision, write_exr};

fn framebuffer(values: &[f32]) -> FrameBuffer {
    let n = values.len();
    FrameBuffer {
        width: n,
        height: 1,
        red: values.to_vec(),
        green: values.iter().map(|v| v * 0.5).collect(),
        blue: vec![0.25; n],
        alpha: vec![1.0; n],
        albedo: [vec![0.1; n], vec![0.2; n], vec![0.3; n]],
        normal: [vec![0.0; n], vec![1.0; n], vec![0.0; n]],
        depth: vec![7.5; n],
        variance: [vec![0.01; n], vec![0.02; n], vec![0.03; n]],
        sample_counts: vec![4; n],
        spectral: None,
    }
}

fn metadata() -> ExrMetadata {
    ExrMetadata {
        scene_file: "scenes/test.toml".to_owned(),
        samples_per_pixel: 4,
        max_depth: 8,
        cutoff: 1.0 / 255.0,
        seed: 42,
        filter: "box".to_owned(),
        integrator: "ray_tree".to_owned(),
        radiance_mode: "rgb".to_owned(),
        color_space: prism::radiance::color_space::ColorSpace::Rec709,
        render_time_seconds: 1.25,
        threads: 2,
        complete: true,
        non_finite_samples: 0,
        world_to_camera: Mat4::from_translation(Vec3::new(0.0, 0.0, -5.0))
            * Mat4::from_rotation_y(0.3),
        world_to_ndc: Mat4::IDENTITY,
        vertical_fov_degrees: 40.0,
        horizontal_fov_degrees: 51.0,
        adaptive: None,
        text_attributes: Vec::new(),
        aovs: prism::film::aov_selection::AovSelection::ALL,
    }
}

/// `name` in a fresh scratch directory, removed when the returned file is dropped.
fn path(name: &str) -> common::ScratchFile {
    common::scratch(name).file(name)
}

fn read_image(path: &std::path::Path) -> Image<Layers<AnyChannels<FlatSamples>>> {
    read()
        .no_deep_data()
        .largest_resolution_level()
        .all_channels()
        .all_layers()
        .all_attributes()
        .from_file(path)
        .expect("readable EXR")
}

fn channel<'a>(image: &'a Image<Layers<AnyChannels<FlatSamples>>>, name: &str) -> &'a FlatSamples {
    &image.layer_data[0]
        .channel_data
        .list
        .iter()
        .find(|c| c.name.to_string() == name)
        .unwrap_or_else(|| panic!("channel {name}"))
        .sample_data
}

#[test]
fn float_round_trip_keeps_values_channels_and_attributes() {
    let target = path("float.exr");
    let values = [0.0, 1e-6, 0.5, 3.0, 1e5];
    let report = write_exr(
        &target,
        &framebuffer(&values),
        &metadata(),
        Precision::Float,
    )
    .expect("write");
    assert_eq!(report.clamped_to_half, 0);
    let image = read_image(&target);
    let layer = &image.layer_data[0];
    let names: Vec<String> = layer
        .channel_data
        .list
        .iter()
        .map(|c| c.name.to_string())
        .collect();
    for expected in [
        "A",
        "B",
        "G",
        "R",
        "albedo.B",
        "albedo.G",
        "albedo.R",
        "N.X",
        "N.Y",
        "N.Z",
        "depth.Z",
        "variance.R",
        "variance.G",
        "variance.B",
    ] {
        assert!(
            names.contains(&expected.to_owned()),
            "missing {expected} in {names:?}"
        );
    }
    match channel(&image, "R") {
        FlatSamples::F32(r) => assert_eq!(r, &values.to_vec()),
        other => panic!("R should be f32, got {other:?}"),
    }
    assert_eq!(layer.encoding.compression, Compression::ZIP16);
    let attributes = &layer.attributes;
    assert!(
        attributes
            .software_name
            .as_ref()
            .is_some_and(|s| s.to_string().starts_with("prism "))
    );
    let other = &attributes.other;
    assert_eq!(
        other.get(&Text::from("samplesPerPixel")),
        Some(&AttributeValue::I32(4))
    );
    assert_eq!(
        other.get(&Text::from("prismMaxDepth")),
        Some(&AttributeValue::I32(8))
    );
    assert_eq!(
        other.get(&Text::from("prismSeed")),
        Some(&AttributeValue::Text(Text::from("42")))
    );
    assert_eq!(
        other.get(&Text::from("prismSceneFile")),
        Some(&AttributeValue::Text(Text::from("scenes/test.toml")))
    );
    assert_eq!(
        other.get(&Text::from("renderTimeSeconds")),
        Some(&AttributeValue::F64(1.25))
    );
    assert_eq!(
        other.get(&Text::from("prismComplete")),
        Some(&AttributeValue::I32(1))
    );
    let world_to_camera = attributes.world_to_camera.expect("worldToCamera");
    assert_eq!(world_to_camera, metadata().world_to_camera.to_cols_array());
    assert!(image.attributes.chromaticities.is_some());
    // The tonemap stage's reader sees the same radiance.
    let linear = read_rgba(&target).expect("reader");
    assert_eq!(linear.width, 5);
    assert_eq!(linear.pixels[3], [3.0, 1.5, 0.25, 1.0]);
}

#[test]
fn half_output_clamps_to_65504_and_counts() {
    let target = path("half.exr");
    let values = [1.0, 1e5, 65519.99, 65504.0];
    let report =
        write_exr(&target, &framebuffer(&values), &metadata(), Precision::Half).expect("write");
    // 1e5 and 65519.99 in R; G holds half of each (5e4 and 32760 fit).
    assert_eq!(report.clamped_to_half, 2);
    let image = read_image(&target);
    match channel(&image, "R") {
        FlatSamples::F16(r) => {
            let r: Vec<f32> = r.iter().map(|h| h.to_f32()).collect();
            assert_eq!(r, vec![1.0, 65504.0, 65504.0, 65504.0]);
        }
        other => panic!("R should be f16, got {other:?}"),
    }
}

#[test]
fn failed_write_keeps_the_previous_file() {
    let target = path("keep.exr");
    write_exr(&target, &framebuffer(&[1.0]), &metadata(), Precision::Float).expect("first write");
    let before = std::fs::read(&target).expect("exists");
    // A directory in the way of the temporary file makes the write fail.
    let blocked = target
        .parent()
        .expect("dir")
        .join(format!(".keep.exr.tmp-{}", std::process::id()));
    std::fs::create_dir_all(&blocked).expect("block");
    let result = write_exr(&target, &framebuffer(&[2.0]), &metadata(), Precision::Float);
    std::fs::remove_dir_all(&blocked).expect("unblock");
    assert!(result.is_err());
    assert_eq!(std::fs::read(&target).expect("still there"), before);
}

#[test]
fn other_colour_spaces_are_written_with_their_chromaticities_and_read_back_as_rec709() {
    use prism::radiance::color_space::ColorSpace;
    let values = [0.2f32, 1.0, 3.5, 0.0];
    let fb = framebuffer(&values);
    for space in [ColorSpace::Rec2020, ColorSpace::AcesCg] {
        let file = path(&format!("space-{}.exr", space.name()));
        let metadata = ExrMetadata {
            color_space: space,
            ..metadata()
        };
        write_exr(&file, &fb, &metadata, Precision::Float).expect("written");
        let image = read_image(&file);
        // The header names the primaries and the space.
        let c = image.attributes.chromaticities.expect("chromaticities");
        let expected = space.chromaticities();
        assert!((f64::from(c.red.0) - expected.red[0]).abs() < 1e-6);
        assert!((f64::from(c.white.1) - expected.white[1]).abs() < 1e-6);
        let attributes = &image.layer_data[0].attributes.other;
        assert_eq!(
            attributes.get(&Text::from("prismColorSpace")),
            Some(&AttributeValue::Text(Text::from(space.name())))
        );
        // The stored channels are the film's Rec.709 converted by the space's matrix.
        let m = space.from_rec709();
        let red = channel(&image, "R").values_as_f32().collect::<Vec<f32>>();
        let albedo_blue = channel(&image, "albedo.B")
            .values_as_f32()
            .collect::<Vec<f32>>();
        for (i, value) in red.iter().enumerate() {
            let expected = m * Vec3::new(fb.red[i], fb.green[i], fb.blue[i]);
            assert!(
                (value - expected.x).abs() < 1e-5,
                "{space:?}: {value} vs {}",
                expected.x
            );
            let expected = m * Vec3::new(fb.albedo[0][i], fb.albedo[1][i], fb.albedo[2][i]);
            assert!((albedo_blue[i] - expected.z).abs() < 1e-5);
        }
        assert!(
            (red[2] - fb.red[2]).abs() > 1e-3,
            "the space changes the numbers"
        );
        // Reading converts back to Rec.709 (what `prism tonemap` and `prism compare` work in).
        let back = read_rgba(&file).expect("readable");
        for (i, p) in back.pixels.iter().enumerate() {
            for (got, want) in p[..3].iter().zip([fb.red[i], fb.green[i], fb.blue[i]]) {
                assert!(
                    (got - want).abs() < 1e-5 * want.abs().max(1.0),
                    "{space:?}: {got} vs {want}"
                );
            }
        }
    }
}

#[test]
fn an_aov_selection_writes_only_its_channels_and_records_them() {
    use prism::film::aov_selection::AovSelection;
    let values = [0.5f32, 2.0];
    for (text, expected) in [
        ("none", vec!["A", "B", "G", "R"]),
        (
            "depth,albedo",
            vec![
                "A", "B", "G", "R", "albedo.B", "albedo.G", "albedo.R", "depth.Z",
            ],
        ),
    ] {
        let file = path(&format!("aovs-{}.exr", text.replace(',', "-")));
        let metadata = ExrMetadata {
            aovs: AovSelection::parse(text).expect("a selection"),
            ..metadata()
        };
        write_exr(&file, &framebuffer(&values), &metadata, Precision::Float).expect("written");
        let image = read_image(&file);
        let layer = &image.layer_data[0];
        let mut names: Vec<String> = layer
            .channel_data
            .list
            .iter()
            .map(|c| c.name.to_string())
            .collect();
        names.sort();
        let mut expected: Vec<String> = expected.into_iter().map(str::to_owned).collect();
        expected.sort();
        assert_eq!(names, expected, "--aovs {text}");
        let recorded = if text == "none" {
            "none"
        } else {
            "albedo,depth"
        };
        assert_eq!(
            layer.attributes.other.get(&Text::from("prismAovs")),
            Some(&AttributeValue::Text(Text::from(recorded)))
        );
        // The beauty channels are the same as with every AOV.
        assert_eq!(read_rgba(&file).expect("readable").width, values.len());
    }
}
