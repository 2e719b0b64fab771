//! Statistical and geometric tests of the light samplers: chi-square goodness of fit of every sampler's
//! directions against its `pdf_li` (Mitsuba's `chi2.py` method: bins on the sphere of directions, expected
//! counts from integrating the density, low-expectation bins pooled), agreement of `sample_li` with
//! `pdf_li`, `radiance_leaving` and the traced direction, irradiance against closed forms and against an
//! independent cosine-sampled estimator, the environment map's orientation and luminance distribution, and
//! the light selection. Fixed seeds: every outcome is deterministic.

use std::f32::consts::PI;
use std::f64::consts::PI as PI64;

use glam::{DAffine3, DVec3, Vec2, Vec3};

use super::*;
use crate::math::sampling::Pcg32;
use crate::math::warp::square_to_cosine_hemisphere;
use crate::math::{Ray, Transform};
use crate::shapes::{Cuboid, Disc, Sphere, Triangle};

// ---------------------------------------------------------------------------------------------------------
// Chi-square machinery.

// The chi-square distribution is the BSDF tests' ([`crate::bsdf::chi_square::chi_square_survival`]).
use crate::bsdf::chi_square::chi_square_survival;

/// Bins of the sphere of directions in a frame with `axis` as z: equal-area rings in `z = cos θ` times equal
/// sectors in `φ`.
struct SphereBins {
    axis: Vec3,
    s: Vec3,
    t: Vec3,
    rings: usize,
    sectors: usize,
}

impl SphereBins {
    fn new(axis: Vec3, rings: usize, sectors: usize) -> Self {
        let axis = axis.normalize();
        let (s, t) = axis.any_orthonormal_pair();
        Self {
            axis,
            s,
            t,
            rings,
            sectors,
        }
    }

    fn index(&self, direction: Vec3) -> usize {
        let z = direction.dot(self.axis).clamp(-1.0, 1.0);
        let mut phi = direction.dot(self.t).atan2(direction.dot(self.s));
        if phi < 0.0 {
            phi += 2.0 * PI;
        }
        let ring = (((1.0 - z) * 0.5 * self.rings as f32) as usize).min(self.rings - 1);
        let sector = ((phi / (2.0 * PI) * self.sectors as f32) as usize).min(self.sectors - 1);
        ring * self.sectors + sector
    }

    /// The direction at fractional bin coordinates `(ring + a, sector + b)`.
    fn direction(&self, ring: f64, sector: f64) -> Vec3 {
        let z = 1.0 - 2.0 * ring / self.rings as f64;
        let r = (1.0 - z * z).max(0.0).sqrt();
        let phi = 2.0 * PI64 * sector / self.sectors as f64;
        let local = DVec3::new(r * phi.cos(), r * phi.sin(), z);
        (self.s.as_dvec3() * local.x + self.t.as_dvec3() * local.y + self.axis.as_dvec3() * local.z)
            .normalize()
            .as_vec3()
    }

    /// `∫ pdf dω` over every bin, adaptively. A first pass looks at 8 × 8 points per bin. Bins where the
    /// density holds both zero and non-zero values (the edge of a light's support), and their neighbours,
    /// are then split into 16 × 16 cells, each integrated by 4 × 4 midpoints and split in four again, down
    /// to 1/512 of a bin, while it shows an edge; bins where it varies by more than half (an edge between
    /// faces, a pole or cell boundary of the map) are split the same way from the whole bin down. Bins where `observed` has samples but nothing was found are integrated again at
    /// 256 × 256 (a light's corner clipping a bin).
    fn integrate(&self, pdf: &dyn Fn(Vec3) -> f64, observed: &[u64]) -> Vec<f64> {
        let bin_solid_angle = 4.0 * PI64 / (self.rings * self.sectors) as f64;
        fn cell(
            bins: &SphereBins,
            pdf: &dyn Fn(Vec3) -> f64,
            ring: f64,
            sector: f64,
            size: f64,
            depth: u32,
            forced: u32,
        ) -> f64 {
            let k = 4;
            let mut values = [0.0f64; 16];
            for a in 0..k {
                for b in 0..k {
                    values[a * k + b] = pdf(bins.direction(
                        ring + size * (a as f64 + 0.5) / k as f64,
                        sector + size * (b as f64 + 0.5) / k as f64,
                    ));
                }
            }
            let low = values.iter().copied().fold(f64::INFINITY, f64::min);
            let high = values.iter().copied().fold(0.0, f64::max);
            let edge = (low == 0.0 && high > 0.0) || high > 1.5 * low;
            if (edge || depth < forced) && depth < 9 {
                let half = size / 2.0;
                let next = depth + 1;
                cell(bins, pdf, ring, sector, half, next, forced)
                    + cell(bins, pdf, ring + half, sector, half, next, forced)
                    + cell(bins, pdf, ring, sector + half, half, next, forced)
                    + cell(bins, pdf, ring + half, sector + half, half, next, forced)
            } else {
                values.iter().sum::<f64>() / 16.0 * size * size
            }
        }
        let mut expected = vec![0.0; self.rings * self.sectors];
        // 2: the edge of the support (zero and non-zero); 1: a jump of the density.
        let mut edges = vec![0u8; expected.len()];
        for ring in 0..self.rings {
            for sector in 0..self.sectors {
                let index = ring * self.sectors + sector;
                let (mut low, mut high, mut sum) = (f64::INFINITY, 0.0f64, 0.0);
                for a in 0..8 {
                    for b in 0..8 {
                        let p = pdf(self.direction(
                            ring as f64 + (a as f64 + 0.5) / 8.0,
                            sector as f64 + (b as f64 + 0.5) / 8.0,
                        ));
                        low = low.min(p);
                        high = high.max(p);
                        sum += p;
                    }
                }
                edges[index] = if low == 0.0 && high > 0.0 {
                    2
                } else {
                    u8::from(high > 1.5 * low)
                };
                expected[index] = sum / 64.0;
            }
        }
        for ring in 0..self.rings {
            for sector in 0..self.sectors {
                let index = ring * self.sectors + sector;
                let near_support_edge = (-1i64..=1).any(|dr| {
                    (-1i64..=1).any(|ds| {
                        let r = ring as i64 + dr;
                        let s = (sector as i64 + ds).rem_euclid(self.sectors as i64);
                        (0..self.rings as i64).contains(&r)
                            && edges[r as usize * self.sectors + s as usize] == 2
                    })
                });
                let (ring_f, sector_f) = (ring as f64, sector as f64);
                let mut mass = if near_support_edge {
                    cell(self, pdf, ring_f, sector_f, 1.0, 0, 4)
                } else if edges[index] == 1 {
                    cell(self, pdf, ring_f, sector_f, 1.0, 0, 0)
                } else {
                    expected[index]
                };
                if mass == 0.0 && observed[index] > 0 {
                    let k = 256;
                    let mut sum = 0.0;
                    for a in 0..k {
                        for b in 0..k {
                            sum += pdf(self.direction(
                                ring as f64 + (a as f64 + 0.5) / k as f64,
                                sector as f64 + (b as f64 + 0.5) / k as f64,
                            ));
                        }
                    }
                    mass = sum / (k * k) as f64;
                }
                expected[index] = mass * bin_solid_angle;
            }
        }
        expected
    }
}

/// The outcome of a chi-square test.
#[derive(Debug)]
struct Chi2 {
    p_value: f64,
    statistic: f64,
    degrees_of_freedom: usize,
    /// Samples in bins whose expected count is 0.
    impossible: u64,
}

/// Pearson's chi-square of `observed` against `expected` counts, bins below 5 expected pooled (Mitsuba's
/// `chi2.py`).
fn chi2(observed: &[u64], expected: &[f64]) -> Chi2 {
    let mut order: Vec<usize> = (0..observed.len()).collect();
    order.sort_by(|&a, &b| expected[a].total_cmp(&expected[b]));
    let mut impossible = 0;
    let (mut pooled_observed, mut pooled_expected) = (0.0, 0.0);
    let (mut statistic, mut cells) = (0.0, 0usize);
    for index in order {
        let (o, e) = (observed[index] as f64, expected[index]);
        if e == 0.0 {
            impossible += observed[index];
            continue;
        }
        if e < 5.0 {
            pooled_observed += o;
            pooled_expected += e;
            if pooled_expected >= 5.0 {
                statistic += (pooled_observed - pooled_expected).powi(2) / pooled_expected;
                cells += 1;
                pooled_observed = 0.0;
                pooled_expected = 0.0;
            }
            continue;
        }
        statistic += (o - e).powi(2) / e;
        cells += 1;
    }
    if pooled_expected > 0.0 {
        statistic += (pooled_observed - pooled_expected).powi(2) / pooled_expected;
        cells += 1;
    }
    let degrees_of_freedom = cells.saturating_sub(1).max(1);
    Chi2 {
        p_value: chi_square_survival(degrees_of_freedom, statistic),
        statistic,
        degrees_of_freedom,
        impossible,
    }
}

/// The first hit of a ray from `reference` along `wi` on the primitives of `light` (an area light).
fn trace_to(light: &AreaLight, shapes: &[Shape], reference: Vec3, wi: Vec3) -> Option<EmitterHit> {
    let ray = Ray::new(reference, wi);
    let mut best: Option<(u32, crate::shapes::Candidate)> = None;
    for primitive in light.primitives.clone() {
        let limit = best.map_or(f32::INFINITY, |(_, c)| c.t);
        if let Some(c) = shapes[primitive as usize].intersect(&ray, limit) {
            best = Some((primitive, c));
        }
    }
    let (primitive, candidate) = best?;
    let hit = shapes[primitive as usize].surface(&ray, &candidate);
    Some(EmitterHit {
        primitive,
        point: hit.point,
        normal: hit.geometric_normal,
    })
}

/// `pdf_li` along `wi`, tracing to the light first when it is an area light.
fn pdf_along(light: &Light, shapes: &[Shape], reference: Vec3, wi: Vec3) -> f32 {
    match light {
        Light::Area(area) => {
            let hit = trace_to(area, shapes, reference, wi);
            light.pdf_li(reference, wi, hit.as_ref(), shapes)
        }
        _ => light.pdf_li(reference, wi, None, shapes),
    }
}

/// Histogram of `samples` directions of `light` seen from `reference`, and the chi-square test against
/// `density` (normally the light's own `pdf_li`).
fn light_chi2(
    light: &Light,
    shapes: &[Shape],
    reference: Vec3,
    axis: Vec3,
    samples: usize,
    density: &dyn Fn(Vec3) -> f64,
) -> Chi2 {
    let bins = SphereBins::new(axis, 32, 64);
    let mut observed = vec![0u64; bins.rings * bins.sectors];
    let mut rng = Pcg32::new(0x5eed, 7);
    for _ in 0..samples {
        if let Some(s) = light.sample_li(reference, rng.next_2d(), shapes) {
            observed[bins.index(s.wi)] += 1;
        }
    }
    let expected: Vec<f64> = bins
        .integrate(density, &observed)
        .into_iter()
        .map(|mass| mass * samples as f64)
        .collect();
    chi2(&observed, &expected)
}

/// The chi-square test of an ellipsoid light's directions with the expected counts integrated over its
/// surface instead of over directions: `∫ pdf_li · cos/d² dA` over the visible part of the surface whose
/// direction falls in each bin. Over directions `pdf_li` of a curved, area-sampled surface has an integrable
/// `1/cos` singularity at the silhouette that midpoint rules cannot integrate; over the surface it is the
/// bounded area density.
fn ellipsoid_chi2(light: &Light, shapes: &[Shape], reference: Vec3, samples: usize) -> Chi2 {
    let Shape::Sphere(sphere) = &shapes[0] else {
        unreachable!("an ellipsoid")
    };
    let transform = sphere
        .transform
        .as_ref()
        .expect("an ellipsoid has a transform");
    let bins = SphereBins::new(Vec3::Z, 32, 64);
    let mut observed = vec![0u64; bins.rings * bins.sectors];
    let mut rng = Pcg32::new(0x5eed, 7);
    for _ in 0..samples {
        if let Some(s) = light.sample_li(reference, rng.next_2d(), shapes) {
            observed[bins.index(s.wi)] += 1;
        }
    }
    let mut expected = vec![0.0f64; observed.len()];
    let (rows, columns) = (500usize, 1000usize);
    let m = transform.world_from_object.matrix3;
    for i in 0..rows {
        let theta = (i as f64 + 0.5) / rows as f64 * PI64;
        for j in 0..columns {
            let phi = (j as f64 + 0.5) / columns as f64 * 2.0 * PI64;
            let n = DVec3::new(
                theta.sin() * phi.cos(),
                theta.sin() * phi.sin(),
                theta.cos(),
            );
            let point = transform.point_to_world(sphere.center + n * sphere.radius);
            let normal = transform.normal_to_world(n);
            let offset = point - reference.as_dvec3();
            let d2 = offset.length_squared();
            let wi = offset / d2.sqrt();
            let cos = -wi.dot(normal);
            if cos <= 0.0 {
                continue;
            }
            // World area of the cell: the area scale times the object-sphere cell.
            let scale = m.determinant().abs()
                * transform
                    .object_from_world
                    .matrix3
                    .transpose()
                    .mul_vec3(n)
                    .length();
            let area = scale
                * sphere.radius
                * sphere.radius
                * theta.sin()
                * (PI64 / rows as f64)
                * (2.0 * PI64 / columns as f64);
            let hit = EmitterHit {
                primitive: 0,
                point: point.as_vec3(),
                normal: normal.as_vec3(),
            };
            let pdf = f64::from(light.pdf_li(reference, wi.as_vec3(), Some(&hit), shapes));
            expected[bins.index(wi.as_vec3())] += pdf * cos / d2 * area * samples as f64;
        }
    }
    chi2(&observed, &expected)
}

fn assert_fits(name: &str, result: &Chi2) {
    assert_eq!(
        result.impossible, 0,
        "{name}: samples where pdf_li is 0 ({result:?})"
    );
    assert!(
        result.p_value > 0.01,
        "{name}: chi-square rejects the sampler: χ² = {:.1} with {} degrees of freedom, p = {:e}",
        result.statistic,
        result.degrees_of_freedom,
        result.p_value
    );
}

// ---------------------------------------------------------------------------------------------------------
// Test scenes.

fn area(shapes: &[Shape], radiance: Rgb) -> Light {
    Light::Area(
        AreaLight::new(radiance.into(), 0, 0..shapes.len() as u32, shapes)
            .expect("an emitter shape"),
    )
}

fn sphere(center: DVec3, radius: f64) -> Shape {
    Shape::Sphere(Sphere::new(center, radius, &Transform::IDENTITY))
}

fn ellipsoid() -> Shape {
    let transform = Transform::from_world_from_object(
        DAffine3::from_translation(DVec3::new(0.0, 0.0, 3.0))
            * DAffine3::from_rotation_x(0.4)
            * DAffine3::from_scale(DVec3::new(2.0, 1.0, 0.5)),
    )
    .expect("invertible");
    Shape::Sphere(Sphere::new(DVec3::ZERO, 1.0, &transform))
}

fn disc(hole: f64) -> Shape {
    // Facing −z (toward the origin), 2 up, tilted a little, under a non-uniform scale.
    let transform =
        Transform::from_world_from_object(DAffine3::from_scale(DVec3::new(1.5, 1.0, 1.0)))
            .expect("invertible");
    Shape::Disc(Disc::new(
        DVec3::new(0.1, 0.0, 2.0),
        DVec3::new(0.2, 0.1, -1.0),
        1.0,
        hole,
        &transform,
    ))
}

fn triangle() -> Shape {
    Shape::Triangle(Triangle::new(
        [
            Vec3::new(-1.0, -1.0, 1.5),
            Vec3::new(1.5, -0.5, 1.5),
            Vec3::new(0.0, 1.0, 2.0),
        ],
        None,
        None,
    ))
    .flipped_to_face(Vec3::ZERO)
}

trait FaceReference {
    fn flipped_to_face(self, reference: Vec3) -> Self;
}

impl FaceReference for Shape {
    /// A triangle wound so that its front side faces `reference`.
    fn flipped_to_face(self, reference: Vec3) -> Self {
        match self {
            Self::Triangle(t) => {
                let [a, b, c] = t.vertices();
                if (b - a).cross(c - a).dot(reference - a) < 0.0 {
                    Self::Triangle(Triangle::new([a, c, b], t.normals(), t.uvs))
                } else {
                    Self::Triangle(t)
                }
            }
            other => other,
        }
    }
}

/// Two triangles of different areas forming a quadrilateral that faces the origin.
fn quad_mesh() -> Vec<Shape> {
    let (a, b, c, d) = (
        Vec3::new(-1.0, -1.0, 2.0),
        Vec3::new(2.0, -1.0, 2.0),
        Vec3::new(1.0, 1.0, 2.5),
        Vec3::new(-1.0, 0.5, 2.0),
    );
    [[a, b, c], [a, c, d]]
        .map(|vertices| {
            Shape::Triangle(Triangle::new(vertices, None, None)).flipped_to_face(Vec3::ZERO)
        })
        .to_vec()
}

fn cuboid() -> Shape {
    let transform = Transform::from_world_from_object(
        DAffine3::from_translation(DVec3::new(0.3, -0.2, 2.5))
            * DAffine3::from_rotation_y(0.5)
            * DAffine3::from_scale(DVec3::new(1.0, 0.6, 1.4)),
    )
    .expect("invertible");
    Shape::Cuboid(Cuboid::new(
        DVec3::splat(-0.5),
        DVec3::splat(0.5),
        &transform,
    ))
}

/// A synthetic 24 × 12 map: a smooth sky gradient, a warm bright sun and a dark band.
fn synthetic_map(to_world: Transform) -> EnvironmentMap {
    let (width, height) = (24, 12);
    let mut pixels = Vec::new();
    for y in 0..height {
        for x in 0..width {
            let v = y as f32 / (height - 1) as f32;
            let mut c = Rgb::new(0.2 + 0.8 * (1.0 - v), 0.3 + 0.5 * (1.0 - v), 0.9 - 0.5 * v);
            if (5..8).contains(&x) && (3..5).contains(&y) {
                c = Rgb::new(40.0, 30.0, 20.0);
            }
            if y == 8 {
                c = Rgb::BLACK;
            }
            pixels.push(c);
        }
    }
    EnvironmentMap::new(width, height, pixels, 1.5, to_world).expect("valid map")
}

fn rotated() -> Transform {
    Transform::from_world_from_object(
        DAffine3::from_rotation_y(0.7) * DAffine3::from_rotation_x(-0.3),
    )
    .expect("rotation")
}

// ---------------------------------------------------------------------------------------------------------
// Chi-square goodness of fit of every sampler.

#[test]
fn chi2_every_light_sampler_matches_its_pdf() {
    let reference = Vec3::ZERO;
    let cases: Vec<(&str, Vec<Shape>, Option<Light>)> = vec![
        (
            "sphere (cone)",
            vec![sphere(DVec3::new(0.3, 0.2, 1.6), 1.0)],
            None,
        ),
        ("ellipsoid (area)", vec![ellipsoid()], None),
        ("disc", vec![disc(0.0)], None),
        ("annulus", vec![disc(0.4)], None),
        ("triangle", vec![triangle()], None),
        ("two-triangle mesh", quad_mesh(), None),
        ("box", vec![cuboid()], None),
        (
            "constant environment",
            Vec::new(),
            Some(Light::Constant(ConstantEnvironment {
                radiance: Rgb::WHITE.into(),
            })),
        ),
        (
            "environment map",
            Vec::new(),
            Some(Light::EnvironmentMap(synthetic_map(Transform::IDENTITY))),
        ),
        (
            "rotated environment map",
            Vec::new(),
            Some(Light::EnvironmentMap(synthetic_map(rotated()))),
        ),
    ];
    for (name, shapes, light) in cases {
        let light = light.unwrap_or_else(|| area(&shapes, Rgb::WHITE));
        let axis = match &light {
            Light::Area(_) => Vec3::Z,
            _ => Vec3::X,
        };
        let density = |wi: Vec3| f64::from(pdf_along(&light, &shapes, reference, wi));
        let result = if name.starts_with("ellipsoid") {
            ellipsoid_chi2(&light, &shapes, reference, 300_000)
        } else {
            light_chi2(&light, &shapes, reference, axis, 300_000, &density)
        };
        assert_fits(name, &result);
    }
}

#[test]
fn chi2_rejects_a_mismatched_density() {
    // Cone samples of a sphere judged against the density of area sampling (same support, other shape):
    // the test must tell them apart.
    let shapes = vec![sphere(DVec3::new(0.0, 0.0, 1.5), 1.0)];
    let light = area(&shapes, Rgb::WHITE);
    let reference = Vec3::ZERO;
    let area_density = |wi: Vec3| {
        let Light::Area(a) = &light else {
            unreachable!()
        };
        trace_to(a, &shapes, reference, wi).map_or(0.0, |hit| {
            let d2 = f64::from((hit.point - reference).length_squared());
            let cos = f64::from(hit.normal.dot(-wi).abs());
            d2 / (cos * 4.0 * PI64)
        })
    };
    let result = light_chi2(&light, &shapes, reference, Vec3::Z, 300_000, &area_density);
    assert!(result.p_value < 1e-6, "{result:?}");
    // And an environment map's density without its sin θ Jacobian.
    let map = synthetic_map(Transform::IDENTITY);
    let light = Light::EnvironmentMap(map.clone());
    let wrong = |wi: Vec3| {
        let sin_theta = f64::from(wi.x.hypot(wi.z));
        f64::from(map.pdf(wi)) * sin_theta * PI64 / 2.0
    };
    let result = light_chi2(&light, &[], reference, Vec3::X, 300_000, &wrong);
    assert!(result.p_value < 1e-6, "{result:?}");
}

#[test]
fn chi2_p_values_of_known_statistics() {
    // χ² with 1 degree of freedom: P(X > 3.841) = 0.05; with 10: P(X > 18.307) = 0.05; with 500:
    // P(X > 553.127) = 0.05 (standard tables).
    for (x, dof) in [(3.841_458_8, 1), (18.307_038, 10), (553.126_8, 500)] {
        let p = chi_square_survival(dof, x);
        assert!((p - 0.05).abs() < 1e-4, "dof {dof}: {p}");
    }
}

// ---------------------------------------------------------------------------------------------------------
// sample_li against pdf_li, radiance_leaving and the traced direction.

#[test]
fn samples_agree_with_pdf_li_radiance_and_tracing() {
    let references = [Vec3::ZERO, Vec3::new(0.4, -0.3, 0.2)];
    let lights: Vec<(&str, Vec<Shape>)> = vec![
        ("sphere", vec![sphere(DVec3::new(0.3, 0.2, 1.6), 1.0)]),
        (
            "far sphere",
            vec![sphere(DVec3::new(0.0, 0.0, 1500.0), 1.0)],
        ),
        ("ellipsoid", vec![ellipsoid()]),
        ("disc", vec![disc(0.3)]),
        ("mesh", quad_mesh()),
        ("box", vec![cuboid()]),
    ];
    let radiance = Rgb::new(3.0, 2.0, 1.0);
    let mut rng = Pcg32::new(3, 9);
    for (name, shapes) in &lights {
        let light = area(shapes, radiance);
        let Light::Area(area_light) = &light else {
            unreachable!()
        };
        for &reference in &references {
            let mut accepted = 0;
            for _ in 0..2000 {
                let Some(s) = light.sample_li(reference, rng.next_2d(), shapes) else {
                    continue;
                };
                accepted += 1;
                assert!(!s.delta && s.casts_shadows);
                assert!((s.wi.length() - 1.0).abs() < 1e-5);
                assert_eq!(s.radiance, radiance);
                let target = s.target.expect("area samples have a target point");
                assert!(
                    ((target.point - reference).length() - s.distance).abs() <= 1e-5 * s.distance,
                    "{name}"
                );
                let hit = trace_to(area_light, shapes, reference, s.wi)
                    .unwrap_or_else(|| panic!("{name}: the sampled direction misses the light"));
                // The direction reaches the sampled point first (convex emitters).
                let traced = (hit.point - reference).length();
                assert!(
                    (traced - s.distance).abs() <= 2e-4 * s.distance.max(1.0),
                    "{name}: traced {traced}, sampled {}",
                    s.distance
                );
                assert_eq!(
                    light.radiance_leaving(hit.normal, -s.wi),
                    radiance,
                    "{name}"
                );
                let pdf = light.pdf_li(reference, s.wi, Some(&hit), shapes);
                // Near grazing, the f32 rounding of the traced point and normal is amplified by 1/cos.
                let cos = hit.normal.dot(-s.wi).abs();
                assert!(
                    (pdf - s.pdf).abs() <= (2e-3 + 2e-4 / cos) * s.pdf,
                    "{name}: pdf_li {pdf}, sample pdf {}, cos {cos}, target {:?}, hit {:?}, reference {reference}",
                    s.pdf,
                    target,
                    hit
                );
                // The back side neither emits nor has a density.
                assert_eq!(light.radiance_leaving(hit.normal, s.wi), Rgb::BLACK);
                let back = EmitterHit {
                    normal: -hit.normal,
                    ..hit
                };
                assert_eq!(light.pdf_li(reference, s.wi, Some(&back), shapes), 0.0);
            }
            assert!(accepted > 500, "{name}: only {accepted} samples");
        }
        // No density without a hit, nor for a primitive of another light.
        assert_eq!(light.pdf_li(Vec3::ZERO, Vec3::Z, None, shapes), 0.0);
    }
}

#[test]
fn environment_samples_agree_with_pdf_li_and_radiance() {
    let mut rng = Pcg32::new(4, 1);
    for light in [
        Light::Constant(ConstantEnvironment {
            radiance: Rgb::new(0.5, 1.0, 2.0).into(),
        }),
        Light::EnvironmentMap(synthetic_map(rotated())),
    ] {
        for _ in 0..5000 {
            let s = light
                .sample_li(Vec3::ZERO, rng.next_2d(), &[])
                .expect("environments always sample");
            assert!(s.distance.is_infinite() && !s.delta && s.target.is_none());
            let pdf = light.pdf_li(Vec3::new(5.0, 1.0, 0.0), s.wi, None, &[]);
            assert!((pdf - s.pdf).abs() <= 1e-3 * s.pdf, "{pdf} vs {}", s.pdf);
            let radiance = light.environment_radiance(s.wi);
            for (a, b) in [
                (radiance.r, s.radiance.r),
                (radiance.g, s.radiance.g),
                (radiance.b, s.radiance.b),
            ] {
                assert!((a - b).abs() <= 1e-4 * b.max(1e-3), "{a} vs {b}");
            }
        }
    }
}

#[test]
fn delta_lights_sample_with_unit_pdf_and_cannot_be_hit() {
    let point = Light::Point(PointLight {
        position: Vec3::new(0.0, 2.0, 0.0),
        intensity: Rgb::new(8.0, 8.0, 8.0).into(),
        attenuation: Attenuation::INVERSE_SQUARE,
        casts_shadows: true,
    });
    let s = point
        .sample_li(Vec3::ZERO, Vec2::splat(0.3), &[])
        .expect("lit");
    assert!(s.delta && s.pdf == 1.0 && s.target.is_none());
    assert_eq!(s.wi, Vec3::Y);
    assert_eq!(s.distance, 2.0);
    // The intensity, and its inverse-square falloff apart.
    assert_eq!(s.radiance, Rgb::new(8.0, 8.0, 8.0));
    assert_eq!(s.falloff, 0.25);
    assert_eq!(s.arriving(), Rgb::new(2.0, 2.0, 2.0));
    assert_eq!(point.pdf_li(Vec3::ZERO, Vec3::Y, None, &[]), 0.0);
    assert!(
        point
            .sample_li(Vec3::new(0.0, 2.0, 0.0), Vec2::ZERO, &[])
            .is_none()
    );
    let sun = Light::Directional(DirectionalLight {
        direction: -Vec3::Y,
        irradiance: Rgb::new(3.0, 3.0, 3.0).into(),
        casts_shadows: false,
        emitting_plane_point: None,
        attenuation: Attenuation::NONE,
    });
    let s = sun.sample_li(Vec3::ZERO, Vec2::ZERO, &[]).expect("lit");
    assert!(s.delta && !s.casts_shadows && s.distance.is_infinite());
    assert_eq!(s.arriving(), Rgb::new(3.0, 3.0, 3.0));
    assert_eq!(s.falloff, 1.0);
    assert_eq!(sun.environment_radiance(Vec3::Y), Rgb::BLACK);
    // Classic sampling: area and environment lights deliver nothing to the ray tree.
    let shapes = vec![sphere(DVec3::new(0.0, 0.0, 3.0), 1.0)];
    assert!(area(&shapes, Rgb::WHITE).sample(Vec3::ZERO).is_none());
    assert!(
        Light::Constant(ConstantEnvironment {
            radiance: Rgb::WHITE.into()
        })
        .sample(Vec3::ZERO)
        .is_none()
    );
}

// ---------------------------------------------------------------------------------------------------------
// Irradiance: closed forms and an independent estimator.

/// `E = ∫ L cos θ dω` at `reference` facing `normal`, by next-event samples.
fn irradiance_nee(
    light: &Light,
    shapes: &[Shape],
    reference: Vec3,
    normal: Vec3,
    n: usize,
) -> (f64, f64) {
    let mut rng = Pcg32::new(21, 5);
    let (mut sum, mut sum2) = (0.0f64, 0.0f64);
    for _ in 0..n {
        let value = light
            .sample_li(reference, rng.next_2d(), shapes)
            .map_or(0.0, |s| {
                f64::from(s.radiance.g * s.wi.dot(normal).max(0.0) / s.pdf)
            });
        sum += value;
        sum2 += value * value;
    }
    let mean = sum / n as f64;
    (mean, ((sum2 / n as f64 - mean * mean) / n as f64).sqrt())
}

/// The same irradiance by cosine-weighted directions traced to the light (a BSDF-sampling estimator).
fn irradiance_cosine(
    light: &AreaLight,
    shapes: &[Shape],
    reference: Vec3,
    normal: Vec3,
    n: usize,
) -> (f64, f64) {
    let mut rng = Pcg32::new(22, 5);
    let (mut sum, mut sum2) = (0.0f64, 0.0f64);
    for _ in 0..n {
        let local = square_to_cosine_hemisphere(rng.next_2d());
        let wi = crate::math::warp::to_world(normal, local);
        let value = trace_to(light, shapes, reference, wi).map_or(0.0, |hit| {
            f64::from(PI * light.radiance_leaving(hit.normal, -wi).g)
        });
        sum += value;
        sum2 += value * value;
    }
    let mean = sum / n as f64;
    (mean, ((sum2 / n as f64 - mean * mean) / n as f64).sqrt())
}

#[test]
fn irradiance_from_sphere_and_disc_matches_closed_forms() {
    let radiance = 2.0;
    let l = Rgb::new(radiance, radiance, radiance);
    // A sphere of radius r at distance d, seen head-on: E = π L (r/d)², for a near, a mid and a far
    // (small-angle branch) sphere.
    for (r, d) in [(1.0f64, 1.2f64), (1.0, 4.0), (1.0, 1000.0)] {
        let shapes = vec![sphere(DVec3::new(0.0, 0.0, d), r)];
        let light = area(&shapes, l);
        let (estimate, error) = irradiance_nee(&light, &shapes, Vec3::ZERO, Vec3::Z, 200_000);
        let exact = PI64 * f64::from(radiance) * (r / d).powi(2);
        assert!(
            (estimate - exact).abs() < 4.0 * error + 1e-4 * exact,
            "sphere at {d}: {estimate} ± {error}, exact {exact}"
        );
    }
    // A disc of radius R at height h on its axis, facing the point: E = π L R²/(R² + h²).
    let (big_r, h) = (1.5f64, 2.0f64);
    let shapes = vec![Shape::Disc(Disc::new(
        DVec3::new(0.0, 0.0, h),
        -DVec3::Z,
        big_r,
        0.0,
        &Transform::IDENTITY,
    ))];
    let light = area(&shapes, l);
    let (estimate, error) = irradiance_nee(&light, &shapes, Vec3::ZERO, Vec3::Z, 200_000);
    let exact = PI64 * f64::from(radiance) * big_r * big_r / (big_r * big_r + h * h);
    assert!(
        (estimate - exact).abs() < 4.0 * error,
        "disc: {estimate} ± {error}, exact {exact}"
    );
    // Facing away from the receiver the disc gives nothing.
    let away = vec![Shape::Disc(Disc::new(
        DVec3::new(0.0, 0.0, h),
        DVec3::Z,
        big_r,
        0.0,
        &Transform::IDENTITY,
    ))];
    let light = area(&away, l);
    assert_eq!(
        irradiance_nee(&light, &away, Vec3::ZERO, Vec3::Z, 1000).0,
        0.0
    );
}

#[test]
fn irradiance_by_light_sampling_matches_cosine_sampling() {
    let reference = Vec3::new(0.1, 0.0, 0.0);
    let normal = Vec3::new(0.2, 0.1, 1.0).normalize();
    for (name, shapes) in [
        ("ellipsoid", vec![ellipsoid()]),
        ("annulus", vec![disc(0.4)]),
        ("mesh", quad_mesh()),
        ("box", vec![cuboid()]),
        ("triangle", vec![triangle()]),
    ] {
        let light = area(&shapes, Rgb::WHITE);
        let Light::Area(area_light) = &light else {
            unreachable!()
        };
        let (nee, nee_error) = irradiance_nee(&light, &shapes, reference, normal, 200_000);
        let (cosine, cosine_error) =
            irradiance_cosine(area_light, &shapes, reference, normal, 400_000);
        let error = nee_error.hypot(cosine_error);
        assert!(
            (nee - cosine).abs() < 4.0 * error,
            "{name}: light sampling {nee} ± {nee_error}, cosine sampling {cosine} ± {cosine_error}"
        );
    }
}

#[test]
fn unit_constant_environment_gives_pi_over_the_cosine_hemisphere() {
    let light = Light::Constant(ConstantEnvironment {
        radiance: Rgb::WHITE.into(),
    });
    let normal = Vec3::new(0.3, -0.5, 0.8).normalize();
    let (estimate, error) = irradiance_nee(&light, &[], Vec3::ZERO, normal, 400_000);
    assert!(
        (estimate - PI64).abs() < 4.0 * error && error < 0.01,
        "{estimate} ± {error}"
    );
    // With cosine-weighted directions, every sample is exactly π.
    let mut rng = Pcg32::new(5, 5);
    for _ in 0..100 {
        let wi = crate::math::warp::to_world(normal, square_to_cosine_hemisphere(rng.next_2d()));
        let pdf = wi.dot(normal).max(1e-8) / PI;
        let value = light.environment_radiance(wi).g * wi.dot(normal) / pdf;
        assert!((value - PI).abs() < 1e-4);
    }
}

// ---------------------------------------------------------------------------------------------------------
// Sphere cone sampling.

#[test]
fn cone_sampling_covers_exactly_the_visible_cap() {
    let center = DVec3::new(0.5, -1.0, 3.0);
    let r = 1.25;
    let Shape::Sphere(s) = sphere(center, r) else {
        unreachable!()
    };
    let reference = Vec3::new(0.2, 0.1, -0.4);
    let to_center = center - reference.as_dvec3();
    let d = to_center.length();
    let cos_theta_max = (1.0 - (r / d).powi(2)).sqrt();
    // The cap visible from the reference: points whose normal makes at most acos(r/d) with the axis.
    let cos_alpha_max = r / d;
    let axis = -to_center / d;
    let mut rng = Pcg32::new(8, 8);
    let (mut widest_theta, mut widest_alpha) = (1.0f64, 1.0f64);
    let n = 100_000;
    for _ in 0..n {
        let sample = s.sample_cone(reference, rng.next_2d()).expect("outside");
        let wi = sample.wi.as_dvec3();
        let cos_theta = wi.dot(to_center / d);
        assert!(cos_theta >= cos_theta_max - 1e-6, "outside the cone");
        let normal = sample.surface.normal.as_dvec3();
        let cos_alpha = normal.dot(axis);
        assert!(cos_alpha >= cos_alpha_max - 1e-5, "beyond the visible cap");
        assert!(
            ((sample.surface.point.as_dvec3() - center).length() - r).abs() < 1e-5,
            "not on the sphere"
        );
        // The direction first meets the sphere at the sampled point.
        let hit = s
            .intersect(&Ray::new(reference, sample.wi), f32::INFINITY)
            .expect("every cone direction hits");
        assert!((f64::from(hit.t) - f64::from(sample.distance)).abs() < 1e-4 * d);
        widest_theta = widest_theta.min(cos_theta);
        widest_alpha = widest_alpha.min(cos_alpha);
    }
    // It reaches the rim of the cone and of the cap.
    assert!(
        widest_theta - cos_theta_max < 2e-4,
        "{widest_theta} vs {cos_theta_max}"
    );
    assert!(
        widest_alpha - cos_alpha_max < 2e-2,
        "{widest_alpha} vs {cos_alpha_max}"
    );
    // Uniform in solid angle: equal-probability bands of cos θ in [cos θ_max, 1] each get 1/10.
    let mut bands = [0u64; 10];
    let mut rng = Pcg32::new(9, 8);
    for _ in 0..n {
        let sample = s.sample_cone(reference, rng.next_2d()).expect("outside");
        let cos_theta = sample.wi.as_dvec3().dot(to_center / d);
        let band = ((1.0 - cos_theta) / (1.0 - cos_theta_max) * 10.0) as usize;
        bands[band.min(9)] += 1;
    }
    let expected = vec![n as f64 / 10.0; 10];
    let result = chi2(&bands, &expected);
    assert!(result.p_value > 0.01, "{result:?}");
    // pdf = 1/(2π(1 − cos θ_max)); from inside there is no cone.
    let pdf = f64::from(s.cone_pdf(reference).expect("outside"));
    assert!((pdf - 1.0 / (2.0 * PI64 * (1.0 - cos_theta_max))).abs() < 1e-4 * pdf);
    assert!(s.cone_pdf(center.as_vec3()).is_none());
}

// ---------------------------------------------------------------------------------------------------------
// The environment map: Mitsuba's orientation, bilinear lookup, luminance distribution.

#[test]
fn environment_map_follows_mitsubas_orientation() {
    // 4 × 3 map with a distinct value per pixel: pixel (x, y) = x + 10·y + 1.
    let (w, h) = (4usize, 3usize);
    let pixels: Vec<Rgb> = (0..h)
        .flat_map(|y| (0..w).map(move |x| (x + 10 * y + 1) as f32))
        .map(|v| Rgb::new(v, v, v))
        .collect();
    let map = EnvironmentMap::new(w, h, pixels.clone(), 2.0, Transform::IDENTITY).expect("valid");
    // uv ↔ direction: u = atan2(x, −z)/2π, v = acos(y)/π; +y is the top row, −z is u = 0, +x u = ¼, +z u = ½.
    // (At the poles u is arbitrary: only v is checked there.)
    let cases = [
        (Vec3::Y, Vec2::new(f32::NAN, 0.0)),
        (-Vec3::Z, Vec2::new(0.0, 0.5)),
        (Vec3::X, Vec2::new(0.25, 0.5)),
        (Vec3::Z, Vec2::new(0.5, 0.5)),
        (-Vec3::X, Vec2::new(-0.25, 0.5)),
        (-Vec3::Y, Vec2::new(f32::NAN, 1.0)),
    ];
    for (direction, uv) in cases {
        let got = EnvironmentMap::direction_to_uv(direction);
        assert!((got.y - uv.y).abs() < 1e-6, "{direction}: {got}");
        if uv.y > 0.0 && uv.y < 1.0 {
            assert!((got.x - uv.x).abs() < 1e-6, "{direction}: {got}");
            let back = EnvironmentMap::uv_to_direction(uv);
            assert!((back - direction).length() < 1e-6);
        }
    }
    // Texel centres: column i at u = (i + ½)/W, row j at v = j/(H − 1); the value there is the pixel × scale.
    for y in 0..h {
        for x in 0..w {
            let uv = Vec2::new((x as f32 + 0.5) / w as f32, y as f32 / (h - 1) as f32);
            let value = map.eval_uv(uv).g;
            assert!(
                (value - 2.0 * pixels[y * w + x].g).abs() < 1e-4,
                "pixel ({x}, {y})"
            );
        }
    }
    // Between columns 3 and 0 (u = 0, the −z direction) the lookup wraps: the mean of the two, on row 1.
    let wrapped = map.radiance(-Vec3::Z).g;
    assert!(
        (wrapped - 2.0 * (14.0 + 11.0) / 2.0).abs() < 1e-4,
        "{wrapped}"
    );
    // +z looks at the image centre: between columns 1 and 2 on the middle row.
    assert!((map.radiance(Vec3::Z).g - 2.0 * (12.0 + 13.0) / 2.0).abs() < 1e-4);
    // The top row is the +y pole whatever the azimuth... with row 0's mean of the bracketing columns.
    assert!(map.radiance(Vec3::Y).g >= 2.0 && map.radiance(Vec3::Y).g <= 8.0);
    // to_world rotates the map: a 90° turn about y takes emitter −z to world −x.
    let turn =
        Transform::from_world_from_object(DAffine3::from_rotation_y(PI64 / 2.0)).expect("rotation");
    let turned = EnvironmentMap::new(w, h, pixels, 2.0, turn).expect("valid");
    assert!((turned.radiance(-Vec3::X).g - wrapped).abs() < 1e-3);
    // Too small images are padded as Mitsuba pads: a 1 × 1 map is constant.
    let tiny = EnvironmentMap::new(
        1,
        1,
        vec![Rgb::new(0.5, 0.5, 0.5)],
        1.0,
        Transform::IDENTITY,
    )
    .expect("valid");
    assert_eq!(tiny.resolution(), (2, 3));
    let mut rng = Pcg32::new(1, 2);
    for _ in 0..100 {
        let d = crate::math::warp::square_to_uniform_sphere(rng.next_2d());
        assert!((tiny.radiance(d).g - 0.5).abs() < 1e-6);
    }
    assert!(EnvironmentMap::new(2, 2, vec![Rgb::WHITE; 3], 1.0, Transform::IDENTITY).is_err());
}

#[test]
fn environment_map_sampling_follows_its_luminance() {
    let map = synthetic_map(Transform::IDENTITY);
    let light = Light::EnvironmentMap(map.clone());
    // ∫ L dω by importance sampling (L/pdf nearly constant: low variance) and by fine quadrature of the
    // bilinear map agree.
    let mut rng = Pcg32::new(31, 1);
    let n = 200_000;
    let (mut sum, mut sum2, mut in_sun) = (0.0f64, 0.0f64, 0usize);
    for _ in 0..n {
        let s = light
            .sample_li(Vec3::ZERO, rng.next_2d(), &[])
            .expect("samples");
        let value = f64::from(luminance(s.radiance) / s.pdf);
        sum += value;
        sum2 += value * value;
        let uv = EnvironmentMap::direction_to_uv(s.wi);
        let (x, y) = ((uv.x.rem_euclid(1.0) * 24.0), uv.y * 11.0);
        if (4.5..8.5).contains(&x) && (2.0..5.0).contains(&y) {
            in_sun += 1;
        }
    }
    let mean = sum / n as f64;
    let error = ((sum2 / n as f64 - mean * mean) / n as f64).sqrt();
    let (rows, columns) = (600usize, 1200usize);
    let (mut quadrature, mut sun_quadrature) = (0.0f64, 0.0f64);
    for j in 0..rows {
        let theta = (j as f64 + 0.5) / rows as f64 * PI64;
        for i in 0..columns {
            let u = (i as f64 + 0.5) / columns as f64;
            let v = theta / PI64;
            let value = f64::from(luminance(map.eval_uv(Vec2::new(u as f32, v as f32))))
                * theta.sin()
                * (PI64 / rows as f64)
                * (2.0 * PI64 / columns as f64);
            quadrature += value;
            let (x, y) = (u * 24.0, v * 11.0);
            if (4.5..8.5).contains(&x) && (2.0..5.0).contains(&y) {
                sun_quadrature += value;
            }
        }
    }
    assert!(
        (mean - quadrature).abs() < 4.0 * error + 1e-3 * quadrature,
        "{mean} ± {error} vs {quadrature}"
    );
    // Importance sampling: the relative spread of L/pdf is small for this map.
    let spread = error * (n as f64).sqrt() / mean;
    assert!(spread < 1.5, "spread {spread}");
    // The share of samples in the sun's region is its share of ∫ L dω (within the piecewise-constant
    // approximation, a few per cent).
    let share = in_sun as f64 / n as f64;
    let expected = sun_quadrature / quadrature;
    assert!(
        (share - expected).abs() < 0.05 * expected,
        "{share} vs {expected}"
    );
    // The black band is never sampled where all four corners are black: row 8 is black but its cells
    // touch rows 7 and 9, so only exactly-black lookups have zero density.
    assert!(map.pdf(EnvironmentMap::uv_to_direction(Vec2::new(0.3, 0.3))) > 0.0);
}

// ---------------------------------------------------------------------------------------------------------
// Light selection.

#[test]
fn light_sampler_picks_by_its_distribution() {
    let uniform = LightSampler::uniform(4);
    assert_eq!(uniform.probability(2), 0.25);
    assert_eq!(uniform.probability(4), 0.0);
    let (index, probability, reused) = uniform.pick(0.6).expect("lights");
    assert_eq!((index, probability), (2, 0.25));
    assert!((reused - 0.4).abs() < 1e-5);
    let (index, probability, reused) = uniform.pick(0.99).expect("lights");
    assert_eq!((index, probability), (3, 0.25));
    assert!((reused - 0.96).abs() < 1e-5);
    assert!(LightSampler::uniform(0).pick(0.5).is_none());
    let weighted = LightSampler::from_weights(&[1.0, 3.0, 0.0]);
    let mut counts = [0u32; 3];
    let mut rng = Pcg32::new(6, 6);
    for _ in 0..40_000 {
        let (i, p, u) = weighted.pick(rng.next_f32()).expect("lights");
        assert_eq!(p, weighted.probability(i));
        assert!((0.0..1.0).contains(&u));
        counts[i] += 1;
    }
    assert_eq!(counts[2], 0);
    assert!((f64::from(counts[1]) / 40_000.0 - 0.75).abs() < 0.01);
    // All-zero weights fall back to uniform.
    assert_eq!(LightSampler::from_weights(&[0.0, 0.0]).probability(1), 0.5);
    // By power: a point light of intensity I has 4πI; an area light πAL.
    let shapes = vec![sphere(DVec3::ZERO, 1.0)];
    let lights = vec![
        Light::Point(PointLight {
            position: Vec3::ZERO,
            intensity: Rgb::WHITE.into(),
            attenuation: Attenuation::INVERSE_SQUARE,
            casts_shadows: true,
        }),
        area(&shapes, Rgb::WHITE),
    ];
    let by_power = LightSampler::by_power(&lights, 10.0);
    // 4π vs π·4π: 1 : π.
    assert!((by_power.probability(0) - 1.0 / (1.0 + PI)).abs() < 1e-4);
}

#[test]
fn area_lights_refuse_shapes_they_cannot_sample() {
    let shapes = vec![Shape::Plane(crate::shapes::Plane::new(
        DVec3::Y,
        0.0,
        &Transform::IDENTITY,
    ))];
    let error =
        AreaLight::new(Rgb::WHITE.into(), 0, 0..1, &shapes).expect_err("planes cannot emit");
    assert!(error.contains("plane"), "{error}");
    assert!(AreaLight::new(Rgb::WHITE.into(), 0, 0..2, &shapes).is_err());
    assert!(AreaLight::new(Rgb::WHITE.into(), 0, 0..0, &shapes).is_err());
}

#[test]
fn points_drawn_ahead_give_the_same_samples() {
    // Triangles draw their point ahead; a sphere's cone and a box fall back to sampling whole.
    let scenes = [
        quad_mesh(),
        vec![triangle()],
        vec![sphere(DVec3::new(0.0, 0.0, 3.0), 0.5)],
        vec![cuboid()],
    ];
    let mut rng = Pcg32::new(11, 5);
    for shapes in &scenes {
        let light = area(shapes, Rgb::new(1.0, 2.0, 3.0));
        for _ in 0..200 {
            let reference = Vec3::new(
                rng.next_f32() - 0.5,
                rng.next_f32() - 0.5,
                rng.next_f32() - 0.5,
            ) * 4.0;
            let u = rng.next_2d();
            let point = light.sample_point(u, shapes);
            assert_eq!(
                point.is_some(),
                matches!(shapes[0], Shape::Triangle(_)),
                "{shapes:?}"
            );
            let expected = light.sample_li(reference, u, shapes);
            let sample = light.sample_li_from(reference, u, point.as_ref(), shapes);
            // The same sample: every float equal (the shipped scenes check the rendered bits).
            assert_eq!(sample, expected, "{reference} {u}");
        }
    }
}
