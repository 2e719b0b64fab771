//! A small render of the default scene: the whole ray tree, shading and film, on all cores.

use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use prism::accel::Traversal;
use prism::integrators::Integrator;
use prism::radiance::Rgb;
use prism::render::{RenderOptions, render};
use prism::scene::{build::build, load_description};

fn small_render(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/whitted.toml");
    let mut description = load_description(&path).expect("default scene loads");
    description.settings.width = 160;
    description.settings.height = 120;
    description.settings.samples_per_pixel = 4;
    let scene = build(&description, Traversal::Bvh).expect("builds");
    let integrator = Integrator::for_scene(&scene);
    let options = RenderOptions::default();
    let mut group = c.benchmark_group("render");
    group.sample_size(20);
    group.bench_function("whitted 160x120, 4 spp", |b| {
        b.iter(|| render::<Rgb>(&scene, &integrator, &options).expect("renders"))
    });
    group.finish();
}

criterion_group!(benches, small_render);
criterion_main!(benches);
