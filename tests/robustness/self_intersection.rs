//! Self-intersection (pbrt-v4's `*.Reintersect` tests, `src/pbrt/shapes_test.cpp`): rays spawned from a hit
//! with `Ray::spawn` (the error-bounded `offset_ray_origin`) never find their own surface again.
//!
//! Every shape kind, at sizes 10⁻⁴ … 10⁴, under a random rotation (and a non-uniform scale where the kind
//! allows it) and a translation of up to 10⁴ times its size. From every hit of rays arriving from outside
//! (and, for closed solids, from inside), the mirror direction, the refracted direction, a shadow ray toward
//! a point and random directions over both hemispheres are spawned:
//!
//! - toward the side the ray arrived from, nothing may be hit (the solids are convex, flat shapes are hit
//!   once per line);
//! - into a closed solid, the first hit must exist (no hole) and be an exit (the ray reaches the far side,
//!   not the surface it started on);
//! - through a flat shape, nothing may be hit.
//!
//! Hits within rounding of a box edge or of a cylinder's or cone's rim are the hard ones: the offset along
//! one face's normal can carry the origin out through the neighbouring face (`shapes::edge_margin` keeps
//! hit points far enough inside their face's edges).

use glam::{DAffine3, DVec3, Vec3};
use prism::materials::fresnel::{reflect, refract};
use prism::math::sampling::Pcg32;
use prism::math::{Ray, Transform};
use prism::shapes::{Cone, Cuboid, Cylinder, Disc, Plane, Shape, Sphere, Triangle};

use crate::support::{log_uniform, num, render_toml, unit_vector, vec3};

/// A shape kind and whether it is a closed convex solid (otherwise flat).
#[derive(Clone, Copy, Debug)]
enum Kind {
    Sphere,
    Ellipsoid,
    Plane,
    Box,
    Triangle,
    Disc,
    Cylinder,
    Cone,
}

impl Kind {
    const ALL: [Self; 8] = [
        Self::Sphere,
        Self::Ellipsoid,
        Self::Plane,
        Self::Box,
        Self::Triangle,
        Self::Disc,
        Self::Cylinder,
        Self::Cone,
    ];

    fn solid(self) -> bool {
        !matches!(self, Self::Plane | Self::Triangle | Self::Disc)
    }
}

/// A random placement of an object of size `size`: rotation, optional non-uniform scale, translation of up to
/// 10⁴ sizes. Returns the transform and the world position of the object-space origin.
fn placement(rng: &mut Pcg32, size: f64, non_uniform: bool) -> (Transform, DVec3) {
    let axis = unit_vector(rng).as_dvec3();
    let angle = f64::from(rng.next_f32()) * std::f64::consts::TAU;
    let stretch = if non_uniform {
        DVec3::new(
            0.5 + 1.5 * f64::from(rng.next_f32()),
            0.5 + 1.5 * f64::from(rng.next_f32()),
            0.5 + 1.5 * f64::from(rng.next_f32()),
        )
    } else {
        DVec3::ONE
    };
    let translation = unit_vector(rng).as_dvec3() * size * log_uniform(rng, 0.0, 4.0);
    let map = DAffine3::from_translation(translation)
        * DAffine3::from_axis_angle(axis, angle)
        * DAffine3::from_scale(stretch * size);
    (
        Transform::from_world_from_object(map).expect("invertible"),
        translation,
    )
}

/// A random shape of the kind with unit object-space size under a placement of `size`.
fn make(kind: Kind, rng: &mut Pcg32, size: f64) -> (Shape, DVec3) {
    let (transform, centre) = placement(rng, size, matches!(kind, Kind::Ellipsoid | Kind::Box));
    let shape = match kind {
        Kind::Sphere | Kind::Ellipsoid => Shape::Sphere(Sphere::new(DVec3::ZERO, 1.0, &transform)),
        Kind::Plane => Shape::Plane(Plane::new(DVec3::Z, 0.0, &transform)),
        Kind::Box => Shape::Cuboid(Cuboid::new(-DVec3::ONE, DVec3::ONE, &transform)),
        Kind::Triangle => {
            let corner = |rng: &mut Pcg32| {
                transform
                    .point_to_world(unit_vector(rng).as_dvec3())
                    .as_vec3()
            };
            Shape::Triangle(Triangle::new(
                [corner(rng), corner(rng), corner(rng)],
                None,
                None,
            ))
        }
        Kind::Disc => Shape::Disc(Disc::new(DVec3::ZERO, DVec3::Z, 1.0, 0.3, &transform)),
        Kind::Cylinder => {
            Shape::Cylinder(Cylinder::new(-DVec3::Z, DVec3::Z, 0.8, false, &transform))
        }
        Kind::Cone => Shape::Cone(Cone::new(-DVec3::Z, 1.0, DVec3::Z, 0.25, false, &transform)),
    };
    (shape, centre)
}

/// A unit vector in the hemisphere around `n`.
fn hemisphere(rng: &mut Pcg32, n: Vec3) -> Vec3 {
    let v = unit_vector(rng);
    if v.dot(n) < 0.0 { -v } else { v }
}

#[derive(Default, Debug)]
struct Tally {
    hits: u32,
    spawned: u32,
    rehits: u32,
    holes: u32,
    first_failure: Option<String>,
}

impl Tally {
    fn fail(&mut self, what: String) {
        self.first_failure.get_or_insert(what);
    }
}

/// Spawns the test rays from one hit of `ray` on `shape`.
fn check_hit(shape: &Shape, solid: bool, ray: &Ray, rng: &mut Pcg32, size: f64, tally: &mut Tally) {
    let Some(candidate) = shape.intersect(ray, f32::INFINITY) else {
        return;
    };
    let hit = shape.surface(ray, &candidate);
    tally.hits += 1;
    let outward = hit.geometric_normal;
    let from_outside = ray.direction.dot(outward) < 0.0;
    // The normal on the side the ray arrived from, as the ray tree orients it.
    let n = if from_outside { outward } else { -outward };
    let mut same_side = vec![reflect(ray.direction, n).normalize()];
    let mut other_side = Vec::new();
    for eta_ti in [1.0 / 1.5, 1.5] {
        if let Some(t) = refract(ray.direction, n, eta_ti) {
            other_side.push(t);
        }
    }
    for _ in 0..6 {
        same_side.push(hemisphere(rng, n));
        other_side.push(hemisphere(rng, -n));
    }
    // Shadow rays toward points 10⁻² … 10² sizes away on the arrival side, ending at the point. The point
    // must lie clearly off the surface: at least 10³ error bounds above its tangent plane (a target within
    // rounding of the surface may lie on either side of it).
    let mut shadow_targets = Vec::new();
    let clearance = 1e3 * hit.point_error.length();
    for _ in 0..3 {
        let w = hemisphere(rng, n);
        let height = (size * log_uniform(rng, -2.0, 2.0)) as f32 * w.dot(n);
        shadow_targets.push(hit.point + w * (height.max(clearance) / w.dot(n)));
    }
    let describe = |what: &str, spawned: &Ray, found: f32| {
        format!(
            "{} {what}: from {:?} (error {:?}, normal {:?}) along {:?}, hit at t = {found:e}",
            shape.kind_name(),
            hit.point,
            hit.point_error,
            n,
            spawned.direction
        )
    };
    // Toward the arrival side: nothing, for convex solids arrived at from outside and for flat shapes. From
    // inside a solid, the arrival side is the interior: the ray must reach the far side.
    let inward_of_solid = |side_is_arrival: bool| solid && (side_is_arrival != from_outside);
    for (directions, side_is_arrival, normal) in [(&same_side, true, n), (&other_side, false, -n)] {
        for &direction in directions {
            let spawned = Ray::spawn(hit.point, hit.point_error.into(), normal, direction);
            tally.spawned += 1;
            let found = shape.intersect(&spawned, f32::INFINITY);
            if inward_of_solid(side_is_arrival) {
                match found {
                    None => {
                        tally.holes += 1;
                        tally.fail(describe("escaped the solid", &spawned, f32::NAN));
                    }
                    Some(c) => {
                        let exit = shape.surface(&spawned, &c);
                        if direction.dot(exit.geometric_normal) <= 0.0 {
                            tally.rehits += 1;
                            tally.fail(describe("re-entered", &spawned, c.t));
                        }
                    }
                }
            } else if let Some(c) = found {
                tally.rehits += 1;
                tally.fail(describe("re-hit", &spawned, c.t));
            }
        }
    }
    if !inward_of_solid(true) {
        for target in shadow_targets {
            let origin = prism::math::error_bounds::offset_ray_origin(
                hit.point,
                hit.point_error.into(),
                n,
                target - hit.point,
            );
            let to_target = target - origin;
            let distance = to_target.length();
            if !(distance > 0.0) {
                continue;
            }
            let spawned = Ray::new(origin, to_target / distance);
            tally.spawned += 1;
            if let Some(c) = shape.intersect(&spawned, distance) {
                tally.rehits += 1;
                tally.fail(describe("shadow ray re-hit", &spawned, c.t));
            }
        }
    }
}

#[test]
fn spawned_rays_never_rehit_their_own_surface() {
    reintersect(4, 64);
}

/// The same experiment, 32 times larger (slow tier: `cargo test --release -- --ignored`).
#[test]
#[ignore = "slow tier: run with `cargo test --release -- --ignored`"]
fn spawned_rays_never_rehit_their_own_surface_at_length() {
    for seed in 100..108 {
        reintersect(seed, 256);
    }
}

/// `instances` random shapes of every kind at every size, 24 rays at each (and 24 from inside solids).
fn reintersect(seed: u64, instances: usize) {
    let mut rng = Pcg32::new(seed, 11);
    let mut failures = Vec::new();
    for kind in Kind::ALL {
        for exponent in [-4, -2, 0, 2, 4] {
            let size = 10f64.powi(exponent);
            let mut tally = Tally::default();
            for _ in 0..instances {
                let (shape, centre) = make(kind, &mut rng, size);
                let bounds = shape.bounds();
                let aim = |rng: &mut Pcg32| match bounds {
                    Some(b) => {
                        let u = Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32());
                        b.min + u * (b.max - b.min)
                    }
                    None => (centre
                        + unit_vector(rng).as_dvec3() * size * f64::from(rng.next_f32()))
                    .as_vec3(),
                };
                for _ in 0..24 {
                    let target = aim(&mut rng);
                    let distance = (size * log_uniform(&mut rng, 0.7, 2.0)) as f32;
                    let origin = target - unit_vector(&mut rng) * distance;
                    let ray = Ray::new(origin, (target - origin).normalize());
                    check_hit(&shape, kind.solid(), &ray, &mut rng, size, &mut tally);
                    if kind.solid() {
                        let inside = Ray::new(centre.as_vec3(), unit_vector(&mut rng));
                        check_hit(&shape, true, &inside, &mut rng, size, &mut tally);
                    }
                }
            }
            assert!(
                tally.hits > 4 * instances as u32,
                "{kind:?} at 1e{exponent}: only {} hits",
                tally.hits
            );
            if tally.rehits + tally.holes > 0 {
                failures.push(format!(
                    "{kind:?} at size 1e{exponent}: {} re-hits, {} holes of {} spawned rays; first: {}",
                    tally.rehits,
                    tally.holes,
                    tally.spawned,
                    tally.first_failure.unwrap_or_default()
                ));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// No shadow acne on a plane lit at grazing angles, tilted and far from the origin: shadowed and shadowless
/// renders are identical (nothing but the plane itself could shadow it) and equal the closed form
/// `ρ E sin(elevation) / π`.
#[test]
fn no_shadow_acne_on_a_plane_lit_at_grazing_angles() {
    for (offset, elevation_degrees) in [(0.0f64, 5.0f64), (0.0, 0.1), (1e4, 1.0), (1e4, 0.01)] {
        let e = elevation_degrees.to_radians();
        // The plane's normal is (0.6, 0.8, 0); the light arrives `e` above it, in the plane's tangent
        // direction (−0.8, 0.6, 0) rotated toward the normal.
        let (n, t) = ([0.6, 0.8, 0.0f64], [-0.8, 0.6, 0.0f64]);
        let direction = [0, 1, 2].map(|i| -(n[i] * e.sin() + t[i] * e.cos()));
        let centre = [offset, offset, offset];
        let text = |shadows: bool| {
            format!(
                "[camera]\nposition = {eye}\nlook_at = {centre}\nfov = 50\nwidth = 32\nheight = 32\n\
                 [render]\nspp = 1\n[material.m.lambertian]\nalbedo = {{ color = 0.8 }}\n\
                 [[plane]]\nnormal = [0.6, 0.8, 0]\noffset = {plane_offset}\nmaterial = \"m\"\n\
                 [[directional_light]]\ndirection = {direction}\nintensity = 2\nshadows = {shadows}\n",
                eye = vec3([0, 1, 2].map(|i| centre[i] + 3.0 * n[i] + [0.0, 0.0, 2.0][i])),
                centre = vec3(centre),
                plane_offset = num(centre[0] * 0.6 + centre[1] * 0.8),
                direction = vec3(direction),
            )
        };
        let shadowed = render_toml(&text(true));
        let shadowless = render_toml(&text(false));
        let acne = (0..shadowed.green.len())
            .filter(|&i| shadowed.green[i] != shadowless.green[i])
            .count();
        assert_eq!(
            acne, 0,
            "{acne} pixels of acne at offset {offset}, elevation {elevation_degrees}°"
        );
        let full = (0.8 * 2.0 / std::f64::consts::PI) as f32;
        let expected = full * e.sin() as f32;
        // cos θ = n·l in f32 cancels at grazing: allow its rounding, ~10⁻⁷ of the unit vectors' products.
        for &g in &shadowed.green {
            assert!(
                (g - expected).abs() <= 1e-5 * expected + 1e-6 * full,
                "{g}, expected {expected}"
            );
        }
    }
}

/// A glass slab 10⁻⁴ thick (η 1.5, casting no shadow) in front of a lit Lambertian backdrop, seen at
/// incidence angles up to 70°: every refracted ray enters, crosses the thin slab and exits (an offset larger
/// than the thickness, or on the wrong side, would lose it), so each pixel is the backdrop's radiance times
/// the slab's incoherent transmittance `(1 − R)/(1 + R)` with R the Fresnel reflectance at the pixel's angle.
#[test]
fn refracted_rays_cross_a_thin_glass_slab() {
    for (offset, angle_degrees) in [(0.0f64, 0.0f64), (0.0, 40.0), (0.0, 70.0), (30.0, 40.0)] {
        let a = angle_degrees.to_radians();
        let c = [offset; 3];
        let text = format!(
            "[camera]\nposition = {eye}\nlook_at = {look}\nfov = 2\nwidth = 8\nheight = 8\n\
             [render]\nspp = 1\nmax_depth = 64\ncutoff = 0\n\
             [material.glass.dielectric]\nior = 1.5\n[material.wall.lambertian]\nalbedo = {{ color = 0.8 }}\n\
             [[box]]\nmin = {lo}\nmax = {hi}\nmaterial = \"glass\"\nshadows = false\n\
             [[plane]]\nnormal = [0, 0, 1]\noffset = {wall}\nmaterial = \"wall\"\n\
             [[directional_light]]\ndirection = [0, 0, -1]\nintensity = 1\n",
            eye = vec3([c[0], c[1] + 3.0 * a.sin(), c[2] + 3.0 * a.cos()]),
            look = vec3(c),
            lo = vec3([c[0] - 5.0, c[1] - 5.0, c[2] - 1e-4]),
            hi = vec3([c[0] + 5.0, c[1] + 5.0, c[2]]),
            wall = num(c[2] - 2.0),
        );
        let built = crate::support::scene(&text);
        let fb = crate::support::render_scene(&built);
        let backdrop = 0.8 / std::f64::consts::PI;
        for (i, &g) in fb.green.iter().enumerate() {
            let ray = built
                .camera
                .generate_ray((i % 8) as f32 + 0.5, (i / 8) as f32 + 0.5);
            let cos = f64::from(ray.direction.z.abs());
            let sin_t = (1.0 - cos * cos).sqrt() / 1.5;
            let cos_t = (1.0 - sin_t * sin_t).sqrt();
            let rs = (cos - 1.5 * cos_t) / (cos + 1.5 * cos_t);
            let rp = (1.5 * cos - cos_t) / (1.5 * cos + cos_t);
            let r = 0.5 * (rs * rs + rp * rp);
            let expected = backdrop * (1.0 - r) / (1.0 + r);
            assert!(
                (f64::from(g) - expected).abs() < 1e-5 * expected,
                "offset {offset}, {angle_degrees}°: pixel {i} {g}, expected {expected}"
            );
        }
    }
}
