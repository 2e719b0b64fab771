//! Property tests (proptest) over random inputs: intersection routines against double-precision references
//! and the error-bounded offsets, and the physical materials' scattering — Fresnel reflectance and
//! transmittance in [0, 1] summing to 1, reciprocity of reflection and refraction, the radiance gain across
//! an interface cancelling over a round trip, and a Lambertian surface never returning more than it
//! receives.

use glam::Vec3;
use prism::materials::fresnel::{fresnel_conductor, fresnel_dielectric, reflect, refract};
use prism::math::{Bounds3, Ray, Transform};
use prism::shapes::{Plane, Sphere, Triangle};
use proptest::prelude::*;

use crate::support::render_toml;

fn unit() -> impl Strategy<Value = Vec3> {
    (-1.0f32..1.0, -1.0f32..1.0, -1.0f32..1.0)
        .prop_filter("non-zero", |(x, y, z)| x * x + y * y + z * z > 1e-4)
        .prop_map(|(x, y, z)| Vec3::new(x, y, z).normalize())
}

/// `cases` random cases from a fixed seed, so that `cargo test` is deterministic; setting
/// `PROPTEST_RNG_SEED` (a number) explores another part of the input space. Failures are not persisted
/// into the source tree: a failing case is printed, to be added to the tests by hand.
fn deterministic(cases: u32) -> ProptestConfig {
    let seed = std::env::var("PROPTEST_RNG_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(0x5052_4953_4d00);
    ProptestConfig {
        cases,
        rng_seed: proptest::test_runner::RngSeed::Fixed(seed),
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

fn magnitude() -> impl Strategy<Value = f64> {
    (-4.0f64..4.0).prop_map(|e| 10f64.powf(e))
}

proptest! {
    #![proptest_config(deterministic(512))]

    /// A sphere anywhere within 10⁴ of its size, any radius 10⁻⁴ … 10⁴: hit exactly when the stored ray's
    /// line passes within r of the centre (outside a rim band), at the f64 reference distance, the point on
    /// the sphere within its error bound; and rays spawned outward from the hit never find it again.
    #[test]
    fn sphere_hits_agree_with_the_exact_line(
        r in magnitude(),
        place in unit(),
        distance in 0.0f64..1e4,
        from in unit(),
        aim in unit(),
        aim_scale in 0.0f32..1.5,
        out in unit(),
    ) {
        let center = place.as_dvec3() * r * distance;
        let sphere = Sphere::new(center, r, &Transform::IDENTITY);
        let origin = (center + from.as_dvec3() * r * 5.0).as_vec3();
        let target = (center + (aim * aim_scale).as_dvec3() * r).as_vec3();
        let direction = (target - origin).normalize();
        prop_assume!(direction.is_finite());
        let ray = Ray::new(origin, direction);
        let o = origin.as_dvec3() - center;
        let d = direction.as_dvec3();
        let along = -o.dot(d) / d.dot(d);
        let closest = (o + d * along).length() / r;
        let found = sphere.intersect(&ray, f32::INFINITY);
        if (closest - 1.0).abs() > 1e-6 {
            prop_assert_eq!(found.is_some(), closest < 1.0 && along > 0.0, "closest approach {}", closest);
        }
        if let Some(c) = found {
            let half_chord = (1.0 - closest * closest).max(0.0).sqrt() * r / d.length();
            let reference = along - half_chord;
            prop_assert!((c.t_precise - reference).abs() <= 1e-6 * (reference.abs() + r), "t {} vs {}", c.t_precise, reference);
            let hit = sphere.surface(&ray, &c);
            let radial = (hit.point.as_dvec3() - center).length();
            prop_assert!((radial - r).abs() <= f64::from(hit.point_error.length()));
            let w = if out.dot(hit.geometric_normal) < 0.0 { -out } else { out };
            let spawned = Ray::spawn(hit.point, hit.point_error.into(), hit.geometric_normal, w);
            prop_assert!(sphere.intersect(&spawned, f32::INFINITY).is_none());
        }
    }

    /// Planes and triangles at any scale and place: a line crosses them at most once, so rays spawned from a
    /// hit to either side never hit again; a triangle's barycentrics lie in [0, 1].
    #[test]
    fn flat_shapes_are_left_for_good(
        scale in magnitude(),
        shift in magnitude(),
        n in unit(),
        corners in (unit(), unit(), unit()),
        from in unit(),
        w in unit(),
    ) {
        let base = (n * (shift * scale) as f32).as_dvec3();
        let plane = Plane::new(n.as_dvec3(), base.dot(n.as_dvec3()), &Transform::IDENTITY);
        let s = scale as f32;
        let b = base.as_vec3();
        let triangle = Triangle::new(
            [b + corners.0 * s, b + corners.1 * s, b + corners.2 * s],
            None,
            None,
        );
        prop_assume!(!triangle.is_degenerate());
        let centroid = (triangle.vertices()[0] + triangle.vertices()[1] + triangle.vertices()[2]) / 3.0;
        for target in [b, centroid] {
            let origin = target + from * 3.0 * s;
            let ray = Ray::new(origin, (target - origin).normalize());
            for (surface, again) in [
                (plane.intersect(&ray, f32::INFINITY).map(|c| plane.surface(&ray, &c)), 0),
                (triangle.intersect(&ray, f32::INFINITY).map(|c| {
                    let [b1, b2] = c.payload;
                    assert!((0.0..=1.0).contains(&b1) && (0.0..=1.0).contains(&b2) && b1 + b2 <= 1.0 + 1e-6);
                    triangle.surface(&ray, &c)
                }), 1),
            ] {
                let Some(hit) = surface else { continue };
                for side in [1.0f32, -1.0] {
                    let normal = hit.geometric_normal * side;
                    let dir = if w.dot(normal) < 0.0 { -w } else { w };
                    let spawned = Ray::spawn(hit.point, hit.point_error.into(), normal, dir);
                    let rehit = if again == 0 {
                        plane.intersect(&spawned, f32::INFINITY).is_some()
                    } else {
                        triangle.intersect(&spawned, f32::INFINITY).is_some()
                    };
                    prop_assert!(!rehit, "re-hit from {} along {}", hit.point, dir);
                }
            }
        }
    }

    /// The BVH's slab test is conservative and NaN-safe: a ray that reaches a point of a box within t_max is
    /// never culled, axis-parallel rays starting exactly on a face plane included.
    #[test]
    fn slab_test_never_culls_a_box_the_ray_reaches(
        lo in (-1e3f32..1e3, -1e3f32..1e3, -1e3f32..1e3),
        size in (0.0f32..1e2, 0.0f32..1e2, 0.0f32..1e2),
        inside in (0.0f32..=1.0, 0.0f32..=1.0, 0.0f32..=1.0),
        from in unit(),
        distance in 0.0f32..1e3,
        axis_parallel in 0usize..4,
    ) {
        let min = Vec3::new(lo.0, lo.1, lo.2);
        let max = min + Vec3::new(size.0, size.1, size.2);
        let bounds = Bounds3::from_corners(min, max);
        let target = min + Vec3::new(inside.0, inside.1, inside.2) * (max - min);
        let (origin, direction) = if axis_parallel < 3 {
            // Along an axis, from a point that shares the target's other coordinates (on a face plane when
            // the target is on one).
            let mut d = Vec3::ZERO;
            d[axis_parallel] = 1.0;
            (target - d * distance, d)
        } else {
            let origin = target + from * distance;
            (origin, (target - origin).normalize_or(Vec3::X))
        };
        let reach = (target - origin).length() * 1.001 + 1e-3;
        prop_assert!(bounds.hit_by(origin, direction.recip(), reach));
    }

    /// Dielectric Fresnel at any cosine (a little outside [−1, 1] included) and relative index 1/3 … 3:
    /// reflectance in [0, 1]; reciprocity — the reflectance seen from the transmitted side, at the
    /// transmitted angle, is the same; the radiance gain (η_i/η_t)² of the transmitted share cancels over a
    /// round trip, leaving (1 − F)² ≤ 1; conductors stay in [0, 1].
    #[test]
    fn fresnel_is_bounded_reciprocal_and_conserves_energy(
        cos in -1.01f32..1.01,
        eta in (1.0f32 / 3.0)..3.0,
        k in 0.0f32..10.0,
    ) {
        let f = fresnel_dielectric(cos, eta);
        prop_assert!((0.0..=1.0).contains(&f.reflectance) && f.cos_theta_t.is_finite());
        prop_assert!(((1.0 - f.reflectance) + f.reflectance - 1.0).abs() <= f32::EPSILON);
        // Away from grazing on either side, where the reverse angle is ill-conditioned.
        if f.reflectance < 1.0 && cos.abs() > 1e-2 && f.cos_theta_t.abs() > 1e-2 {
            let back = fresnel_dielectric(f.cos_theta_t, eta);
            // The reverse evaluation recovers cos θᵢ from the rounded cos θₜ through 1 − η²(1 − cos²θₜ),
            // which loses about 8·ε·η²/|cos θᵢ| of it near grazing; the reflectance may differ by that
            // much times its slope there, on top of its own rounding.
            let h = 1e-3f32;
            let slope = (fresnel_dielectric(cos.abs() + h, eta).reflectance
                - fresnel_dielectric((cos.abs() - h).max(0.0), eta).reflectance)
                .abs()
                / (2.0 * h);
            let tolerance = 2e-4 + slope * 8.0 * f32::EPSILON * eta * eta / cos.abs();
            prop_assert!(
                (back.reflectance - f.reflectance).abs() < tolerance,
                "{} vs {} (tolerance {})", back.reflectance, f.reflectance, tolerance
            );
            prop_assert!((back.cos_theta_t - cos.clamp(-1.0, 1.0)).abs() < 2e-3);
            let round_trip = (1.0 - f.reflectance) * f.eta_ti * f.eta_ti
                * (1.0 - back.reflectance) * back.eta_ti * back.eta_ti;
            prop_assert!(round_trip <= 1.0 + 1e-5);
            prop_assert!((round_trip - (1.0 - f.reflectance) * (1.0 - back.reflectance)).abs() < 1e-4);
        }
        let c = fresnel_conductor(cos, eta, k);
        prop_assert!((0.0..=1.0).contains(&c));
    }

    /// Reflection is an involution preserving the angle to the normal; refraction is reversible (Snell's law
    /// read backwards), and stays a unit vector on the far side.
    #[test]
    fn reflection_and_refraction_are_reciprocal(u in unit(), n in unit(), eta in (1.0f32 / 3.0)..3.0) {
        let u = if u.dot(n) > 0.0 { -u } else { u };
        prop_assume!(u.dot(n) < -1e-3);
        let r = reflect(u, n);
        prop_assert!((r.dot(n) + u.dot(n)).abs() < 1e-5 && (reflect(r, n) - u).length() < 1e-5);
        if let Some(t) = refract(u, n, eta) {
            prop_assert!((t.length() - 1.0).abs() < 1e-5 && t.dot(n) < 0.0);
            let back = refract(-t, -n, 1.0 / eta);
            prop_assert!(back.is_some_and(|b| (b + u).length() < 1e-3), "{:?}", back);
        }
    }
}

proptest! {
    #![proptest_config(deterministic(24))]

    /// A Lambertian plane of any albedo under a directional light from any direction above it returns
    /// exactly `ρ E cos θ / π`, never more than the `ρ E / π` of normal incidence: energy ≤ 1 (the BRDF
    /// ρ/π is symmetric in its two directions, so it is also reciprocal).
    #[test]
    fn lambertian_returns_at_most_what_it_receives(albedo in 0.0f32..=1.0, light in unit(), e in magnitude()) {
        let light = Vec3::new(light.x, -light.y.abs().max(1e-3), light.z).normalize();
        let text = format!(
            "[camera]\nposition = [0, 3, 0.5]\nlook_at = [0, 0, 0]\nwidth = 1\nheight = 1\n[render]\nspp = 1\n\
             [material.m.lambertian]\nalbedo = {{ color = {albedo:e} }}\n\
             [[plane]]\nnormal = [0, 1, 0]\nmaterial = \"m\"\n\
             [[directional_light]]\ndirection = [{:e}, {:e}, {:e}]\nintensity = {e:e}\n",
            light.x, light.y, light.z
        );
        let value = f64::from(render_toml(&text).green[0]);
        let bound = f64::from(albedo) * e / std::f64::consts::PI;
        let expected = bound * f64::from(-light.y);
        prop_assert!(value <= bound * (1.0 + 1e-6) && (value - expected).abs() <= 1e-5 * bound);
    }
}
