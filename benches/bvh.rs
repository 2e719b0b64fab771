//! BVH build and traversal over a large triangle soup (a finely subdivided sphere).

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use glam::Vec3;
use prism::accel::{Aggregate, Traversal};
use prism::math::Ray;
use prism::math::sampling::Pcg32;
use prism::shapes::{Shape, Triangle};

/// A UV sphere of `rings × segments × 2` triangles.
fn sphere_triangles(rings: usize, segments: usize) -> Vec<Shape> {
    let point = |ring: usize, segment: usize| {
        let theta = std::f32::consts::PI * ring as f32 / rings as f32;
        let phi = std::f32::consts::TAU * segment as f32 / segments as f32;
        Vec3::new(
            theta.sin() * phi.cos(),
            theta.cos(),
            theta.sin() * phi.sin(),
        )
    };
    let mut shapes = Vec::new();
    for ring in 0..rings {
        for segment in 0..segments {
            let (a, b, c, d) = (
                point(ring, segment),
                point(ring + 1, segment),
                point(ring + 1, segment + 1),
                point(ring, segment + 1),
            );
            for vertices in [[a, b, c], [a, c, d]] {
                let t = Triangle::new(vertices, None, None);
                if !t.is_degenerate() {
                    shapes.push(Shape::Triangle(t));
                }
            }
        }
    }
    shapes
}

fn bvh(c: &mut Criterion) {
    let shapes = sphere_triangles(200, 400);
    let count = shapes.len();
    c.bench_function(&format!("BVH build ({count} triangles)"), |b| {
        b.iter(|| Aggregate::new(black_box(shapes.clone()), Traversal::Bvh))
    });
    let aggregate = Aggregate::new(shapes, Traversal::Bvh);
    let mut rng = Pcg32::new(3, 9);
    let rays: Vec<Ray> = (0..4096)
        .map(|_| {
            let origin = (Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) - 0.5)
                .normalize_or(Vec3::X)
                * 4.0;
            let target = (Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) - 0.5) * 1.5;
            Ray::new(origin, (target - origin).normalize())
        })
        .collect();
    c.bench_function(
        &format!("BVH closest hit (4096 rays, {count} triangles)"),
        |b| {
            b.iter(|| {
                rays.iter()
                    .filter(|r| {
                        aggregate
                            .closest_hit(black_box(r), f32::INFINITY, |_| true)
                            .is_some()
                    })
                    .count()
            })
        },
    );
    c.bench_function(
        &format!("BVH any hit (4096 rays, {count} triangles)"),
        |b| {
            b.iter(|| {
                rays.iter()
                    .filter(|r| aggregate.any_hit(black_box(r), f32::INFINITY, |_| true))
                    .count()
            })
        },
    );
}

criterion_group!(benches, bvh);
criterion_main!(benches);
