//! Ray–shape intersection: the innermost loop of every render.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use glam::{DVec3, Vec3};
use prism::math::sampling::Pcg32;
use prism::math::{Ray, Transform};
use prism::shapes::{Cone, Cylinder, Disc, Plane, Sphere, Triangle};

fn rays(count: usize) -> Vec<Ray> {
    let mut rng = Pcg32::new(11, 12);
    (0..count)
        .map(|_| {
            let target = Vec3::new(rng.next_f32() * 3.0 - 1.5, rng.next_f32() * 3.0 - 1.5, 0.0);
            let origin = Vec3::new(0.0, 0.0, -5.0);
            Ray::new(origin, (target - origin).normalize())
        })
        .collect()
}

fn intersection(c: &mut Criterion) {
    let rays = rays(1024);
    let sphere = Sphere::new(DVec3::ZERO, 1.0, &Transform::IDENTITY);
    c.bench_function("ray-sphere (1024 rays, ~35% hit)", |b| {
        b.iter(|| {
            rays.iter()
                .filter(|r| sphere.intersect(black_box(r), f32::INFINITY).is_some())
                .count()
        })
    });
    let triangle = Triangle::new(
        [
            Vec3::new(-1.0, -1.0, 0.0),
            Vec3::new(1.0, -1.0, 0.0),
            Vec3::new(0.0, 1.0, 0.0),
        ],
        None,
        None,
    );
    c.bench_function("ray-triangle watertight (1024 rays)", |b| {
        b.iter(|| {
            rays.iter()
                .filter(|r| triangle.intersect(black_box(r), f32::INFINITY).is_some())
                .count()
        })
    });
    // Axis across the rays' view, so that both the side and (for oblique rays) the caps are hit.
    let cylinder = Cylinder::new(
        DVec3::new(0.0, -1.0, 0.0),
        DVec3::new(0.0, 1.0, 0.0),
        0.8,
        false,
        &Transform::IDENTITY,
    );
    c.bench_function("ray-cylinder closed (1024 rays)", |b| {
        b.iter(|| {
            rays.iter()
                .filter(|r| cylinder.intersect(black_box(r), f32::INFINITY).is_some())
                .count()
        })
    });
    let cone = Cone::new(
        DVec3::new(0.0, -1.0, 0.0),
        1.0,
        DVec3::new(0.0, 1.0, 0.0),
        0.3,
        false,
        &Transform::IDENTITY,
    );
    c.bench_function("ray-cone closed (1024 rays)", |b| {
        b.iter(|| {
            rays.iter()
                .filter(|r| cone.intersect(black_box(r), f32::INFINITY).is_some())
                .count()
        })
    });
    let disc = Disc::new(
        DVec3::ZERO,
        DVec3::new(0.0, 0.3, -1.0),
        1.0,
        0.3,
        &Transform::IDENTITY,
    );
    c.bench_function("ray-disc with hole (1024 rays)", |b| {
        b.iter(|| {
            rays.iter()
                .filter(|r| disc.intersect(black_box(r), f32::INFINITY).is_some())
                .count()
        })
    });
    let plane = Plane::new(DVec3::Z, 0.0, &Transform::IDENTITY);
    c.bench_function("ray-plane (1024 rays)", |b| {
        b.iter(|| {
            rays.iter()
                .filter(|r| plane.intersect(black_box(r), f32::INFINITY).is_some())
                .count()
        })
    });
}

criterion_group!(benches, intersection);
criterion_main!(benches);
