//! BVH build and traversal over a large triangle soup (a finely subdivided sphere), and the search of a
//! scene of a few spheres (scenes/whitted.toml's), which uses their bounding spheres instead of a BVH.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use glam::{DVec3, Vec3};
use prism::accel::{Aggregate, Traversal};
use prism::math::Ray;
use prism::math::Transform;
use prism::math::sampling::Pcg32;
use prism::shapes::{Plane, Shape, Sphere, Triangle};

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

/// scenes/whitted.toml's three spheres and floor, searched through the spheres (as every render of it
/// does) and by brute force, with camera-like rays and shadow-like queries toward its first light.
fn few_spheres(c: &mut Criterion) {
    let sphere = |x: f64, y: f64, z: f64, r: f64| {
        Shape::Sphere(Sphere::new(DVec3::new(x, y, z), r, &Transform::IDENTITY))
    };
    let shapes = vec![
        Shape::Plane(Plane::new(DVec3::Y, 0.0, &Transform::IDENTITY)),
        sphere(-1.3, 1.0, 0.3, 1.0),
        sphere(1.4, 1.0, -0.8, 1.0),
        sphere(0.5, 0.55, 1.7, 0.55),
    ];
    let mut rng = Pcg32::new(5, 1);
    let camera = Vec3::new(0.0, 1.6, 6.0);
    let light = Vec3::new(-4.0, 6.0, 5.0);
    let rays: Vec<(Ray, f32)> = (0..4096)
        .map(|k| {
            let target = Vec3::new(
                rng.next_f32() * 6.0 - 3.0,
                rng.next_f32() * 2.5,
                rng.next_f32() * 4.0 - 2.0,
            );
            if k % 2 == 0 {
                (
                    Ray::new(camera, (target - camera).normalize()),
                    f32::INFINITY,
                )
            } else {
                let floor = Vec3::new(target.x, 1e-4, target.z);
                (
                    Ray::new(floor, (light - floor).normalize()),
                    (light - floor).length(),
                )
            }
        })
        .collect();
    for traversal in [Traversal::Bvh, Traversal::BruteForce] {
        let aggregate = Aggregate::new(shapes.clone(), traversal);
        let search = match (traversal, aggregate.bounding_spheres()) {
            (Traversal::BruteForce, _) => "brute force",
            (Traversal::Bvh, Some(_)) => "bounding spheres",
            (Traversal::Bvh, None) => "BVH",
        };
        c.bench_function(
            &format!("closest hit, whitted's spheres and floor (4096 rays, {search})"),
            |b| {
                b.iter(|| {
                    rays.iter()
                        .filter(|(r, t_max)| {
                            aggregate
                                .closest_hit(black_box(r), *t_max, |_| true)
                                .is_some()
                        })
                        .count()
                })
            },
        );
    }
}

criterion_group!(benches, bvh, few_spheres);
criterion_main!(benches);
