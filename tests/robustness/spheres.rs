//! Spheres that are hard for the textbook quadratic: tiny and far (r = 10⁻³ at 10⁴), huge as a ground
//! (r = 10⁶), rays tangent to the silhouette, origins on or inside the surface. `Sphere::intersect` forms the
//! discriminant as `a(r + |v|)(r − |v|)` (Hearn–Baker, pbrt-v4 `Sphere::BasicIntersect`) and the roots as
//! `q/a`, `c/q` in double precision; `Sphere::surface` re-projects the hit onto the sphere.

use glam::{DVec3, Vec3};
use prism::math::sampling::Pcg32;
use prism::math::{Ray, Transform};
use prism::shapes::Sphere;

use crate::support::{render_toml, unit_vector};

fn sphere(center: DVec3, radius: f64) -> Sphere {
    Sphere::new(center, radius, &Transform::IDENTITY)
}

/// Squared distance, relative to r², between the line of `ray` (exactly as stored, in f64) and the centre:
/// the reference the hit/miss decision must agree with away from the rim.
fn relative_miss_distance(s: &Sphere, ray: &Ray) -> f64 {
    let o = ray.origin.as_dvec3() - s.center;
    let d = ray.direction.as_dvec3();
    let closest = o - d * (o.dot(d) / d.dot(d));
    closest.length_squared() / (s.radius * s.radius)
}

/// Mitsuba 3's `test03` silhouette grid (21×21 there, 41×41 here): parallel rays over 1.2 r around the
/// centre hit exactly when they pass inside the disk, except in a rim band of relative width 10⁻⁸.
#[test]
fn silhouette_grid_hits_exactly_inside_the_disk() {
    let cases = [
        (DVec3::ZERO, 1.0),
        (DVec3::ZERO, 3.0),
        (DVec3::new(0.0, 0.0, 1e4), 1e-3),
        (DVec3::new(0.0, -1e6, 0.0), 1e6),
        (DVec3::new(1e4, -2e4, 3e4), 1e-2),
    ];
    for (center, r) in cases {
        let s = sphere(center, r);
        let n = 41;
        let mut inside = 0;
        for i in 0..n {
            for j in 0..n {
                let u = (f64::from(i) / f64::from(n - 1) * 2.0 - 1.0) * 1.2 * r;
                let v = (f64::from(j) / f64::from(n - 1) * 2.0 - 1.0) * 1.2 * r;
                let origin = (center + DVec3::new(u, v, -10.0 * r)).as_vec3();
                let ray = Ray::new(origin, Vec3::Z);
                let rho2 = relative_miss_distance(&s, &ray);
                let hit = s.intersect(&ray, f32::INFINITY);
                if (rho2 - 1.0).abs() > 1e-8 {
                    assert_eq!(
                        hit.is_some(),
                        rho2 < 1.0,
                        "r {r} at {center}: ray at ({u}, {v}), ρ²/r² = {rho2}"
                    );
                }
                inside += u32::from(rho2 < 1.0);
            }
        }
        assert!(inside > 800, "the grid covers the disk");
    }
}

/// Rays from the origin aimed at a tiny sphere 10⁴ away: at that distance a float direction only resolves
/// 6·10⁻⁴ laterally, so the reference is the line the stored ray really describes.
#[test]
fn tiny_far_sphere_agrees_with_the_exact_line_and_its_hits_lie_on_it() {
    let mut rng = Pcg32::new(7, 1);
    for center in [
        DVec3::new(0.0, 0.0, 1e4),
        DVec3::new(7e3, -5e3, 5e3),
        DVec3::new(1e4, 1e4, 1e4),
    ] {
        let s = sphere(center, 1e-3);
        let (mut hits, mut misses) = (0, 0);
        for _ in 0..4000 {
            let target = center + (unit_vector(&mut rng) * 1.3e-3 * rng.next_f32()).as_dvec3();
            let ray = Ray::new(Vec3::ZERO, target.as_vec3().normalize());
            let rho2 = relative_miss_distance(&s, &ray);
            let found = s.intersect(&ray, f32::INFINITY);
            if (rho2 - 1.0).abs() > 1e-6 {
                assert_eq!(found.is_some(), rho2 < 1.0, "ρ²/r² = {rho2}");
            }
            let Some(c) = found else {
                misses += 1;
                continue;
            };
            hits += 1;
            let hit = s.surface(&ray, &c);
            // The rounded point lies on the sphere within its own error bound (pbrt-v4: the re-projected
            // point's error is γ₅|p|), and the normal is the unit radial direction.
            let radial = (hit.point.as_dvec3() - center).length();
            let bound = f64::from(hit.point_error.length());
            assert!(
                (radial - 1e-3).abs() <= bound,
                "|p − c| = {radial}, bound {bound}"
            );
            assert!(bound < 1e-2);
            assert!((hit.geometric_normal.length() - 1.0).abs() < 1e-6);
        }
        assert!(hits > 100 && misses > 100, "{hits} hits, {misses} misses");
    }
}

/// Rays tangent to the silhouette (closest approach exactly r in real arithmetic, within rounding in the
/// stored ray) never give NaN: they miss, or touch at a point on the sphere near the tangent point.
#[test]
fn tangent_rays_touch_or_miss_but_never_give_nan() {
    let mut rng = Pcg32::new(9, 3);
    for (center, r) in [
        (DVec3::ZERO, 1.0),
        (DVec3::new(0.0, 0.0, 1e4), 1e-3),
        (DVec3::new(0.0, -1e6, 0.0), 1e6),
        (DVec3::new(-3e2, 2e2, 1e2), 1e2),
    ] {
        let s = sphere(center, r);
        for _ in 0..2000 {
            // A tangent point and a tangent direction at it; the origin 3r back along the tangent.
            let normal = unit_vector(&mut rng).as_dvec3();
            let tangent = normal.any_orthonormal_vector();
            let tangent_point = center + normal * r;
            let origin = tangent_point - tangent * 3.0 * r;
            let ray = Ray::new(origin.as_vec3(), tangent.as_vec3());
            if let Some(c) = s.intersect(&ray, f32::INFINITY) {
                assert!(c.t.is_finite() && c.t > 0.0 && c.t_precise.is_finite());
                let hit = s.surface(&ray, &c);
                assert!(hit.point.is_finite() && hit.geometric_normal.is_finite());
                let radial = (hit.point.as_dvec3() - center).length();
                assert!(
                    (radial - r).abs() <= f64::from(hit.point_error.length()),
                    "tangent hit off the sphere"
                );
            }
        }
    }
}

/// Origins exactly on the surface (Pythagorean points, exact in f32) and inside it: a ray pointing inward
/// reaches the far side at exactly the chord length, one pointing outward finds nothing, and a ray from the
/// centre meets the sphere at t = r.
#[test]
fn origins_on_and_inside_the_surface() {
    for scale in [1.0 / 1024.0, 1.0, 1024.0] {
        let r = 5.0 * scale;
        let s = sphere(DVec3::ZERO, r);
        let on = Vec3::new(3.0, 4.0, 0.0) * scale as f32;
        // Inward along −x: the chord from (3, 4) to (−3, 4) has length 6.
        let inward = s
            .intersect(&Ray::new(on, -Vec3::X), f32::INFINITY)
            .expect("inward ray from the surface reaches the far side");
        assert!((inward.t_precise - 6.0 * scale).abs() <= 1e-12 * scale);
        assert!(
            s.intersect(&Ray::new(on, Vec3::X), f32::INFINITY).is_none(),
            "outward ray from the surface"
        );
        assert!(
            s.intersect(&Ray::new(on, Vec3::Y), f32::INFINITY).is_none(),
            "outward ray from the surface"
        );
        // Through the centre: the diameter.
        let through = s
            .intersect(&Ray::new(on, -on.normalize()), f32::INFINITY)
            .expect("diameter");
        assert!((through.t_precise - 2.0 * r).abs() <= 1e-6 * r);
        let from_centre = s
            .intersect(
                &Ray::new(Vec3::ZERO, Vec3::new(0.6, 0.0, 0.8)),
                f32::INFINITY,
            )
            .expect("from the centre");
        assert!((from_centre.t_precise - r).abs() <= 1e-7 * r);
    }
}

/// A sphere of radius 10⁶ used as the ground, lit at grazing angles: its hit points lie within 10⁻⁶ of
/// y = 0 where f64 sums with the centre at −10⁶ carry absolute errors of 10⁻¹⁰, so the error bound must
/// cover the double-precision work as well as the rounding to f32. Rendered with and without shadow rays,
/// the images must be identical: nothing shadows the ground but the ground itself (acne).
#[test]
fn huge_ground_sphere_has_no_acne() {
    for elevation_degrees in [30.0f64, 2.0, 0.2] {
        let e = elevation_degrees.to_radians();
        let text = |shadows: bool| {
            format!(
                r#"[camera]
position = [0, 1.7, 0]
look_at = [0, 0, -4]
fov = 60
width = 48
height = 36

[render]
spp = 1

[material.ground.lambertian]
albedo = {{ color = 0.8 }}

[[sphere]]
center = [0, -1e6, 0]
radius = 1e6
material = "ground"

[[directional_light]]
direction = [{x}, {y}, {z}]
intensity = 1
shadows = {shadows}
"#,
                x = 0.6 * e.cos(),
                y = -e.sin(),
                z = -0.8 * e.cos()
            )
        };
        let shadowed = render_toml(&text(true));
        let shadowless = render_toml(&text(false));
        let dark = (0..shadowed.red.len())
            .filter(|&i| shadowed.green[i] != shadowless.green[i])
            .count();
        assert_eq!(
            dark, 0,
            "{dark} pixels of the ground sphere shadow themselves at elevation {elevation_degrees}°"
        );
        assert!(shadowless.green.iter().filter(|&&g| g > 0.0).count() > 600);
    }
}

/// The same ground sphere at the ray level: reflected rays and rays toward a light from every hit of a fan of
/// camera rays, grazing ones included, never find the sphere again.
#[test]
fn huge_ground_sphere_rays_leave_it() {
    let ground = sphere(DVec3::new(0.0, -1e6, 0.0), 1e6);
    let mut rng = Pcg32::new(5, 5);
    let mut rehits = 0;
    let mut hits = 0;
    for _ in 0..20_000 {
        let down = 10f32.powf(-4.0 * rng.next_f32());
        let azimuth = std::f32::consts::TAU * rng.next_f32();
        let direction = Vec3::new(azimuth.cos(), -down, azimuth.sin()).normalize();
        let ray = Ray::new(Vec3::new(0.0, 1.7, 0.0), direction);
        let Some(c) = ground.intersect(&ray, f32::INFINITY) else {
            continue;
        };
        hits += 1;
        let hit = ground.surface(&ray, &c);
        let n = hit.geometric_normal;
        for w in [
            prism::materials::fresnel::reflect(direction, n).normalize(),
            (Vec3::new(0.6, 10f32.powf(-4.0 * rng.next_f32()), -0.8)).normalize(),
            n,
        ] {
            if w.dot(n) <= 0.0 {
                continue;
            }
            let spawned = Ray::spawn(hit.point, hit.point_error.into(), n, w);
            rehits += u32::from(ground.intersect(&spawned, f32::INFINITY).is_some());
        }
    }
    assert!(hits > 10_000);
    assert_eq!(rehits, 0, "{rehits} re-hits of the ground sphere");
}
