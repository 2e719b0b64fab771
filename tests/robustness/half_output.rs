//! Half-float output (`output::exr_write`, `Precision::Half`): values beyond the largest half, 65504, are
//! clamped to it and counted (pbrt-v4 `RGBFilm::GetImage` does the same) instead of becoming ±∞ — the half
//! conversion rounds everything from 65520 up to infinity, and 65519.99 just below the rounding boundary
//! would still round to 65504. Read back through the reader `prism tonemap` and `prism compare` use.

use glam::Mat4;
use prism::film::FrameBuffer;
use prism::output::exr_read::read_rgba;
use prism::output::exr_write::{ExrMetadata, HALF_MAX, Precision, write_exr};

#[test]
fn values_beyond_the_largest_half_read_back_as_65504_with_a_count() {
    let values = [
        1e5f32,
        65519.99,
        65520.0,
        f32::INFINITY,
        -1e5,
        f32::MAX,
        65504.0,
        65472.0,
        1.0,
    ];
    let n = values.len();
    let zeros = vec![0.0f32; n];
    let framebuffer = FrameBuffer {
        width: n,
        height: 1,
        red: values.to_vec(),
        green: zeros.clone(),
        blue: zeros.clone(),
        alpha: vec![1.0; n],
        albedo: [zeros.clone(), zeros.clone(), zeros.clone()],
        normal: [zeros.clone(), zeros.clone(), zeros.clone()],
        variance: [zeros.clone(), zeros.clone(), zeros.clone()],
        depth: zeros,
        sample_counts: vec![1; n],
        spectral: None,
    };
    let metadata = ExrMetadata {
        scene_file: "robustness.toml".to_owned(),
        samples_per_pixel: 1,
        max_depth: 1,
        cutoff: 0.0,
        seed: 0,
        filter: "box".to_owned(),
        integrator: "ray_tree".to_owned(),
        radiance_mode: "rgb".to_owned(),
        color_space: prism::radiance::color_space::ColorSpace::Rec709,
        render_time_seconds: 0.0,
        threads: 1,
        complete: true,
        non_finite_samples: 0,
        world_to_camera: Mat4::IDENTITY,
        world_to_ndc: Mat4::IDENTITY,
        vertical_fov_degrees: 45.0,
        horizontal_fov_degrees: 45.0,
        adaptive: None,
        text_attributes: Vec::new(),
        aovs: prism::film::aov_selection::AovSelection::ALL,
    };
    // Removed when dropped, at the end of the test whether it passes or panics.
    let dir = tempfile::Builder::new()
        .prefix("prism-robustness-half-")
        .tempdir()
        .expect("temp dir");
    let path = dir.path().join("half.exr");
    let report = write_exr(&path, &framebuffer, &metadata, Precision::Half).expect("writes");
    let image = read_rgba(&path).expect("reads back");
    assert_eq!(
        report.clamped_to_half, 6,
        "1e5, 65519.99, 65520, ∞, −1e5 and f32::MAX"
    );
    let red: Vec<f32> = image.pixels.iter().map(|p| p[0]).collect();
    assert_eq!(
        red,
        [
            HALF_MAX, HALF_MAX, HALF_MAX, HALF_MAX, -HALF_MAX, HALF_MAX, HALF_MAX, 65472.0, 1.0
        ]
    );
    assert!(image.pixels.iter().all(|p| p.iter().all(|v| v.is_finite())));
}
