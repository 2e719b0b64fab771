//! Watertight triangles (Woop, Benthin and Wald, JCGT 2013, as pbrt-v4 `IntersectTriangle` writes it: the
//! ray's frame by translation, permutation and shear, edge functions by `difference_of_products`, a double
//! precision fallback when one is exactly 0): rays aimed at shared edges and vertices of a closed mesh never
//! pass through, and degenerate triangles never produce NaN.

use glam::{DAffine3, DVec3, Vec3};
use prism::accel::{Aggregate, Traversal};
use prism::math::Ray;
use prism::math::sampling::Pcg32;
use prism::scene::build::build;
use prism::scene::description::{ObjectDescription, ShapeDescription};
use prism::shapes::{Shape, Triangle};

use crate::support::{parse, render_scene, unit_vector};

fn triangle(vertices: [Vec3; 3]) -> Triangle {
    Triangle::new(vertices, None, None)
}

/// Mitsuba 3's `test10_embree_robust_flag`: two triangles sharing the diagonal of a square, rotated 90°
/// about (1, 1, 1); a 32×32 grid of rays aimed at the midpoint of the shared edge all hit one of them. Here
/// also at other rotations, sizes and distances.
#[test]
fn rays_at_a_shared_edge_midpoint_always_hit() {
    let mut rng = Pcg32::new(21, 2);
    for case in 0..12 {
        let (axis, angle) = if case == 0 {
            (DVec3::ONE.normalize(), std::f64::consts::FRAC_PI_2)
        } else {
            (
                unit_vector(&mut rng).as_dvec3(),
                f64::from(rng.next_f32()) * std::f64::consts::TAU,
            )
        };
        let scale = 10f64.powi(case % 5 - 2);
        let offset = unit_vector(&mut rng).as_dvec3() * scale * f64::from(case) * 10.0;
        let map = DAffine3::from_translation(offset)
            * DAffine3::from_axis_angle(axis, angle)
            * DAffine3::from_scale(DVec3::splat(scale));
        let p = |x: f64, y: f64| map.transform_point3(DVec3::new(x, y, 0.0)).as_vec3();
        let (a, b, c, d) = (p(-1.0, -1.0), p(1.0, -1.0), p(1.0, 1.0), p(-1.0, 1.0));
        let pair = [triangle([a, b, c]), triangle([a, c, d])];
        let midpoint = 0.5 * (a + c);
        let normal = map.transform_vector3(DVec3::Z).normalize().as_vec3();
        let (u, v) = normal.any_orthonormal_pair();
        for i in 0..32 {
            for j in 0..32 {
                let spread = (i as f32 / 31.0 - 0.5) * u + (j as f32 / 31.0 - 0.5) * v;
                let origin = midpoint + (normal + spread) * (3.0 * scale as f32);
                let ray = Ray::new(origin, (midpoint - origin).normalize());
                let hits = pair
                    .iter()
                    .filter(|t| t.intersect(&ray, f32::INFINITY).is_some())
                    .count();
                assert!(
                    hits >= 1,
                    "case {case}: ray {i},{j} passed through the shared edge"
                );
            }
        }
    }
}

/// A closed mesh: an icosahedron subdivided twice, its vertices pushed to random radii, every vertex shared
/// bit for bit by the triangles around it.
fn closed_mesh(rng: &mut Pcg32, center: Vec3, radius: f32) -> (Vec<Vec3>, Vec<[usize; 3]>) {
    let t = (1.0 + 5f32.sqrt()) / 2.0;
    let mut vertices: Vec<Vec3> = [
        (-1.0, t, 0.0),
        (1.0, t, 0.0),
        (-1.0, -t, 0.0),
        (1.0, -t, 0.0),
        (0.0, -1.0, t),
        (0.0, 1.0, t),
        (0.0, -1.0, -t),
        (0.0, 1.0, -t),
        (t, 0.0, -1.0),
        (t, 0.0, 1.0),
        (-t, 0.0, -1.0),
        (-t, 0.0, 1.0),
    ]
    .iter()
    .map(|&(x, y, z)| Vec3::new(x, y, z).normalize())
    .collect();
    let mut faces = vec![
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    for _ in 0..2 {
        let mut midpoints = std::collections::HashMap::new();
        let mut split = |a: usize, b: usize, vertices: &mut Vec<Vec3>| {
            *midpoints.entry((a.min(b), a.max(b))).or_insert_with(|| {
                vertices.push((0.5 * (vertices[a] + vertices[b])).normalize());
                vertices.len() - 1
            })
        };
        let mut next = Vec::new();
        for [a, b, c] in faces {
            let (ab, bc, ca) = (
                split(a, b, &mut vertices),
                split(b, c, &mut vertices),
                split(c, a, &mut vertices),
            );
            next.extend([[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]);
        }
        faces = next;
    }
    let vertices = vertices
        .iter()
        .map(|v| center + *v * radius * (0.8 + 0.4 * rng.next_f32()))
        .collect();
    (vertices, faces)
}

/// pbrt-v4's `Triangle.Watertight` (disabled there for flakiness; deterministic here): from a point inside a
/// closed mesh, rays in random directions and rays aimed exactly at every vertex and every edge midpoint all
/// hit it, through the BVH; and so do rays from outside through every vertex and edge midpoint toward the
/// centre.
#[test]
fn closed_mesh_has_no_cracks_at_edges_or_vertices() {
    let mut rng = Pcg32::new(3, 17);
    for (center, radius) in [
        (Vec3::ZERO, 1.0f32),
        (Vec3::new(1e3, -2e3, 5e2), 10.0),
        (Vec3::new(0.0, 0.0, 1e4), 1e-1),
        (Vec3::new(3e-4, 1e-4, -2e-4), 1e-3),
    ] {
        let (vertices, faces) = closed_mesh(&mut rng, center, radius);
        let shapes = faces
            .iter()
            .map(|&[a, b, c]| Shape::Triangle(triangle([vertices[a], vertices[b], vertices[c]])))
            .collect();
        let mesh = Aggregate::new(shapes, Traversal::Bvh);
        let inside = center + Vec3::new(0.1, -0.05, 0.07) * radius;
        let mut targets: Vec<Vec3> = vertices.clone();
        for &[a, b, c] in &faces {
            for (p, q) in [(a, b), (b, c), (c, a)] {
                targets.push(0.5 * (vertices[p] + vertices[q]));
            }
        }
        let mut missed = Vec::new();
        for target in &targets {
            let ray = Ray::new(inside, (*target - inside).normalize());
            if mesh.closest_hit(&ray, f32::INFINITY, |_| true).is_none() {
                missed.push(format!("from inside toward {target}"));
            }
        }
        for _ in 0..20_000 {
            let ray = Ray::new(inside, unit_vector(&mut rng));
            if mesh.closest_hit(&ray, f32::INFINITY, |_| true).is_none() {
                missed.push(format!("from inside along {}", ray.direction));
            }
        }
        // From outside, radially through every vertex and edge midpoint toward the centre: the mesh is
        // star-shaped about its centre, so such a line must cross it.
        for target in &targets {
            let origin = center + (*target - center).normalize() * (3.0 * radius);
            let ray = Ray::new(origin, (*target - origin).normalize());
            if mesh.closest_hit(&ray, f32::INFINITY, |_| true).is_none() {
                missed.push(format!("from outside through {target}"));
            }
        }
        assert!(
            missed.is_empty(),
            "mesh at {center} radius {radius}: {} rays passed through, first {}",
            missed.len(),
            missed[0]
        );
    }
}

/// Degenerate and nearly degenerate triangles (collinear vertices, repeated vertices, pbrt-v4's
/// `Triangle.BadCases` sliver, needles, vertices 10¹⁰ apart): no ray ever gets a NaN or infinite `t`,
/// barycentrics or hit geometry, and exactly degenerate ones are never hit.
#[test]
#[allow(clippy::excessive_precision)] // pbrt-v4's values, verbatim
fn degenerate_triangles_never_produce_nan() {
    let cases = [
        [Vec3::ZERO, Vec3::X, Vec3::X * 2.0],
        [Vec3::ONE, Vec3::ONE, Vec3::new(1.0, 2.0, 3.0)],
        [Vec3::splat(5.0); 3],
        [
            Vec3::new(-1113.45459, -79.049614, -56.2431908),
            Vec3::new(-1113.45459, -87.0922699, -56.2431908),
            Vec3::new(-1113.45459, -29.3315144, -56.2431908),
        ],
        [
            Vec3::ZERO,
            Vec3::new(1.0, 1e-30, 0.0),
            Vec3::new(2.0, 0.0, 1e-30),
        ],
        [
            Vec3::ZERO,
            Vec3::new(1e-20, 0.0, 0.0),
            Vec3::new(0.0, 1e-20, 0.0),
        ],
        [
            Vec3::ZERO,
            Vec3::new(1e10, 0.0, 0.0),
            Vec3::new(0.0, 1e-10, 0.0),
        ],
        [
            Vec3::new(0.0, 0.0, 1.0),
            Vec3::new(1.0, 0.0, 1.0 + 1e-7),
            Vec3::new(2.0, 0.0, 1.0),
        ],
    ];
    let mut rng = Pcg32::new(8, 8);
    for vertices in cases {
        let tri = triangle(vertices);
        let centre = (vertices[0] + vertices[1] + vertices[2]) / 3.0;
        for _ in 0..5000 {
            let origin = centre + unit_vector(&mut rng) * 3.0;
            let aim = centre + unit_vector(&mut rng) * 0.5 * rng.next_f32();
            let ray = Ray::new(origin, (aim - origin).normalize());
            let Some(c) = tri.intersect(&ray, f32::INFINITY) else {
                continue;
            };
            assert!(
                !tri.is_degenerate(),
                "a degenerate triangle {vertices:?} was hit"
            );
            assert!(c.t.is_finite() && c.t > 0.0 && c.payload.iter().all(|b| b.is_finite()));
            let hit = tri.surface(&ray, &c);
            assert!(hit.point.is_finite() && hit.point_error.is_finite());
            assert!(
                (hit.geometric_normal.length() - 1.0).abs() < 1e-5,
                "{vertices:?}"
            );
            assert!(hit.shading_normal.is_finite());
        }
    }
    // Through the whole pipeline: a mesh holding degenerate triangles builds (they are dropped) and renders
    // finite images (`support::render_scene` checks every sample).
    let mut description = parse(
        "[camera]\nposition = [0, 0, 5]\nlook_at = [0, 0, 0]\nwidth = 16\nheight = 16\n\
         [material.white.lambertian]\nalbedo = { color = 0.5 }\n\
         [[point_light]]\nposition = [0, 0, 5]\nintensity = 10\n",
    );
    description.objects.push(ObjectDescription {
        name: None,
        shape: ShapeDescription::Mesh {
            triangles: cases.iter().map(|&v| triangle(v)).collect(),
        },
        material: 0,
        transform: prism::math::Transform::IDENTITY,
        casts_shadows: true,
        emission: None,
    });
    let scene = build(&description, Traversal::Bvh).expect("builds");
    render_scene(&scene);
}
