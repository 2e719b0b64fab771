//! `prism export --to pov` round trip: a TOML scene exported to POV-Ray's language and imported again
//! renders the same image (up to rounding of the printed numbers, which can move a ray across an edge at a
//! handful of pixels); scenes POV-Ray cannot express are refused with a reason.

use std::path::{Path, PathBuf};

use prism::accel::Traversal;
use prism::film::FrameBuffer;
use prism::integrators::Integrator;
use prism::radiance::Rgb;
use prism::render::{RenderOptions, render};
use prism::scene::povray::export::to_povray;
use prism::scene::{SceneDescription, build::build, load_description, povray};

fn scene_path(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenes")
        .join(name)
}

fn render_small(description: &mut SceneDescription, width: u32, height: u32) -> FrameBuffer {
    description.settings.width = width;
    description.settings.height = height;
    description.settings.samples_per_pixel = 4;
    let scene = build(description, Traversal::Bvh).expect("builds");
    let integrator = Integrator::for_scene(&scene);
    let options = RenderOptions {
        threads: None,
        progress: false,
        cancel: None,
        aovs: prism::film::aov_selection::AovSelection::ALL,
    };
    render::<Rgb>(&scene, &integrator, &options)
        .expect("renders")
        .framebuffer
}

#[test]
fn exported_scenes_render_like_their_source() {
    for name in [
        "whitted.toml",
        "mirrors.toml",
        "shadows.toml",
        "quadrics.toml",
    ] {
        let mut original = load_description(&scene_path(name)).expect("loads");
        let text = to_povray(&original).unwrap_or_else(|e| panic!("{name}: {e}"));
        let mut imported = povray::parse(&text, Path::new("exported.pov"))
            .unwrap_or_else(|e| panic!("{name}: {e}\n{text}"));
        assert_eq!(imported.objects.len(), original.objects.len());
        assert_eq!(imported.lights.len(), original.lights.len());
        assert_eq!(imported.settings.max_depth, original.settings.max_depth);
        // Keep the scene's aspect ratio: POV-Ray's image plane does not follow the pixel grid.
        let (width, height) = (
            160,
            (160 * original.settings.height / original.settings.width).max(1),
        );
        let a = render_small(&mut original, width, height);
        let b = render_small(&mut imported, width, height);
        let (mut total, mut sum, mut differing) = (0.0f64, 0.0f64, 0usize);
        for y in 0..height as usize {
            for x in 0..width as usize {
                let (p, q) = (a.radiance(x, y), b.radiance(x, y));
                let d = (p.r - q.r).abs() + (p.g - q.g).abs() + (p.b - q.b).abs();
                total += f64::from(d);
                sum += f64::from(p.r + p.g + p.b);
                if d > 1e-3 {
                    differing += 1;
                }
            }
        }
        let relmae = total / sum;
        let fraction = differing as f64 / f64::from(width * height);
        assert!(relmae < 2e-4, "{name}: relMAE {relmae}");
        assert!(fraction < 2e-3, "{name}: {differing} pixels differ");
    }
}

#[test]
fn physical_scenes_are_refused_with_a_reason() {
    let description = load_description(&scene_path("physical.toml")).expect("loads");
    let message = to_povray(&description)
        .expect_err("physical materials and inverse-square lights")
        .to_string();
    assert!(message.contains("POV-Ray"), "{message}");
}
