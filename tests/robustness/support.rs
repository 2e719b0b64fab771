//! What the robustness modules share: scenes written as TOML text, rendered through the library, and the
//! checks every rendered image must pass (no non-finite sample, no NaN or ∞ in the framebuffer).

use std::path::Path;

use prism::accel::Traversal;
use prism::film::FrameBuffer;
use prism::integrators::Integrator;
use prism::math::sampling::Pcg32;
use prism::radiance::Rgb;
use prism::render::{RenderOptions, render};
use prism::scene::{Scene, SceneDescription, build::build, toml_format};

/// A number as TOML accepts it, in scientific notation so that 1e-10 and 1e10 survive unchanged.
pub fn num(x: f64) -> String {
    format!("{x:e}")
}

/// `[x, y, z]` in TOML.
pub fn vec3(v: [f64; 3]) -> String {
    format!("[{}, {}, {}]", num(v[0]), num(v[1]), num(v[2]))
}

/// Parses a TOML scene (panicking with the text on error).
pub fn parse(text: &str) -> SceneDescription {
    toml_format::parse(text, Path::new("robustness.toml")).unwrap_or_else(|e| panic!("{e}\n{text}"))
}

/// Builds a TOML scene.
pub fn scene(text: &str) -> Scene {
    build(&parse(text), Traversal::Bvh).expect("scene builds")
}

/// Renders a built scene on two threads and checks that every sample and every framebuffer value is finite.
pub fn render_scene(scene: &Scene) -> FrameBuffer {
    let options = RenderOptions {
        threads: Some(2),
        progress: false,
        cancel: None,
        aovs: prism::film::aov_selection::AovSelection::ALL,
    };
    let result = render::<Rgb>(scene, &Integrator::for_scene(scene), &options).expect("renders");
    assert!(result.stats.complete());
    assert_eq!(
        result.stats.non_finite_samples, 0,
        "a sample was NaN or infinite"
    );
    assert_finite(&result.framebuffer);
    result.framebuffer
}

/// Renders a TOML scene (see [`render_scene`]).
pub fn render_toml(text: &str) -> FrameBuffer {
    render_scene(&scene(text))
}

/// Every channel of every pixel, AOVs included, is finite.
pub fn assert_finite(fb: &FrameBuffer) {
    let planes = [&fb.red, &fb.green, &fb.blue, &fb.alpha, &fb.depth]
        .into_iter()
        .chain(fb.albedo.iter())
        .chain(fb.normal.iter());
    for plane in planes {
        assert!(
            plane.iter().all(|v| v.is_finite()),
            "non-finite framebuffer value"
        );
    }
}

/// `Σ|a − b| / Σ|b|` over R, G and B (prism compare's relMAE).
pub fn rel_mae(a: &FrameBuffer, b: &FrameBuffer) -> f64 {
    let (mut num, mut den) = (0.0f64, 0.0f64);
    for (pa, pb) in [(&a.red, &b.red), (&a.green, &b.green), (&a.blue, &b.blue)] {
        for (x, y) in pa.iter().zip(pb.iter()) {
            num += f64::from((x - y).abs());
            den += f64::from(y.abs());
        }
    }
    num / den
}

/// Largest `|a − b| / (|b| + floor)` over pixels and channels, and the pixel where it occurs.
pub fn max_rel_error(a: &FrameBuffer, b: &FrameBuffer, floor: f32) -> (f32, usize) {
    let mut worst = (0.0f32, 0usize);
    for (pa, pb) in [(&a.red, &b.red), (&a.green, &b.green), (&a.blue, &b.blue)] {
        for (i, (x, y)) in pa.iter().zip(pb.iter()).enumerate() {
            let e = (x - y).abs() / (y.abs() + floor);
            if e > worst.0 {
                worst = (e, i);
            }
        }
    }
    worst
}

/// A uniformly distributed unit vector.
pub fn unit_vector(rng: &mut Pcg32) -> glam::Vec3 {
    let z = 1.0 - 2.0 * rng.next_f32();
    let phi = std::f32::consts::TAU * rng.next_f32();
    let r = (1.0 - z * z).max(0.0).sqrt();
    glam::Vec3::new(r * phi.cos(), r * phi.sin(), z)
}

/// `10^U(lo, hi)`.
pub fn log_uniform(rng: &mut Pcg32, lo: f64, hi: f64) -> f64 {
    10f64.powf(lo + (hi - lo) * f64::from(rng.next_f32()))
}

/// Radiance of pixel `i` (row-major).
pub fn pixel(fb: &FrameBuffer, i: usize) -> Rgb {
    Rgb::new(fb.red[i], fb.green[i], fb.blue[i])
}
