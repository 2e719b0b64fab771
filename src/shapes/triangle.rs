//! Triangles, with the watertight intersection of Woop, Benthin and Wald (JCGT 2013) as pbrt-v4 presents it:
//! no ray passes between two triangles that share an edge or a vertex.
//!
//! The parameterisation is Mitsuba 3's mesh (`src/render/mesh.cpp`, `compute_surface_interaction`): the
//! interpolated vertex texture coordinates when the triangle has them, with `∂p/∂u` from the change of
//! variables between barycentrics and uv; otherwise the barycentrics `uv = (b₁, b₂)` and `∂p/∂u = p₁ − p₀`.
//! Area sampling uses Mitsuba's `square_to_uniform_triangle`.

use glam::{DVec3, Vec2, Vec3};

use super::{AreaSample, Candidate, Lane16, SurfaceHit};
use crate::math::error_bounds::gamma;
use crate::math::warp::square_to_uniform_triangle;
use crate::math::{Bounds3, Ray};

/// A triangle in world space with optional per-vertex shading normals and texture coordinates.
///
/// The vertices are fixed at construction ([`Triangle::new`]), which derives from them, once, what every hit
/// and every area sample would otherwise recompute in double precision: the unit geometric normal and the
/// area density.
#[derive(Clone, Debug, PartialEq)]
pub struct Triangle {
    /// Vertices, counter-clockwise seen from the side the geometric normal points to.
    vertices: [Vec3; 3],
    /// Per-vertex unit shading normals (smooth triangles).
    normals: Option<[Vec3; 3]>,
    /// The shading normal of every hit when the three vertex normals are equal (a flat face, such as
    /// Mitsuba's `rectangle` and `cube`): their normalised common value on the geometric normal's side,
    /// what interpolating and normalising them gives up to rounding, without the square root and division
    /// per hit.
    flat_normal: Option<Vec3>,
    /// Per-vertex texture coordinates (kept for textured materials).
    pub uvs: Option<[Vec2; 3]>,
    /// Unit geometric normal: the double-precision `(p₁ − p₀) × (p₂ − p₀)`, normalised (`+z` when it is
    /// zero), rounded to `f32`.
    geometric_normal: Vec3,
    /// Density of [`Triangle::sample_area`] per unit area, `1/area` (area in double precision) rounded to
    /// `f32`.
    area_pdf: f32,
}

impl Triangle {
    /// A triangle with vertices counter-clockwise seen from the side its geometric normal points to, and
    /// optional per-vertex unit shading normals and texture coordinates.
    #[must_use]
    pub fn new(vertices: [Vec3; 3], normals: Option<[Vec3; 3]>, uvs: Option<[Vec2; 3]>) -> Self {
        let [p0, p1, p2] = vertices;
        // The cross product in double precision: thin triangles keep a usable normal.
        let cross: DVec3 = (p1 - p0).as_dvec3().cross((p2 - p0).as_dvec3());
        let geometric_normal = cross.normalize_or(DVec3::Z).as_vec3();
        let flat_normal = match normals {
            Some([n0, n1, n2]) if n0 == n1 && n0 == n2 => Some(on_side_of(
                n0.normalize_or(geometric_normal),
                geometric_normal,
            )),
            _ => None,
        };
        Self {
            vertices,
            normals,
            flat_normal,
            uvs,
            geometric_normal,
            area_pdf: (1.0 / (0.5 * cross.length())) as f32,
        }
    }

    /// The per-vertex shading normals, if the triangle has them.
    #[inline]
    #[must_use]
    pub fn normals(&self) -> Option<[Vec3; 3]> {
        self.normals
    }

    /// The shading normal of every hit where it does not depend on where the triangle is hit: the face's
    /// common vertex normal, or the geometric normal when there are no vertex normals; `None` for
    /// interpolated (smooth) normals.
    #[inline]
    #[must_use]
    pub fn uniform_shading_normal(&self) -> Option<Vec3> {
        match (self.flat_normal, self.normals) {
            (Some(flat), _) => Some(flat),
            (None, Some(_)) => None,
            (None, None) => Some(self.geometric_normal),
        }
    }

    /// Drops the per-vertex shading normals: the face is shaded with its geometric normal.
    pub fn clear_normals(&mut self) {
        self.normals = None;
        self.flat_normal = None;
    }

    /// The vertices, counter-clockwise seen from the side the geometric normal points to.
    #[inline]
    #[must_use]
    pub fn vertices(&self) -> [Vec3; 3] {
        self.vertices
    }

    /// The unit geometric normal (the side the vertices run counter-clockwise around).
    #[inline]
    #[must_use]
    pub fn geometric_normal(&self) -> Vec3 {
        self.geometric_normal
    }

    /// Density per unit area of [`Triangle::sample_area`], `1/area`.
    #[inline]
    #[must_use]
    pub fn area_pdf(&self) -> f32 {
        self.area_pdf
    }

    /// Whether the vertices span a non-zero area (degenerate triangles are dropped at load time).
    #[must_use]
    pub fn is_degenerate(&self) -> bool {
        let [p0, p1, p2] = self.vertices;
        let cross = (p1 - p0).as_dvec3().cross((p2 - p0).as_dvec3());
        !(cross.length_squared() > 0.0) || !cross.is_finite()
    }

    /// World-space bounds.
    #[must_use]
    pub fn bounds(&self) -> Bounds3 {
        let [p0, p1, p2] = self.vertices;
        Bounds3::from_corners(p0, p1).with_point(p2)
    }

    /// Watertight hit test; the payload holds barycentrics `(b1, b2)`.
    #[inline]
    #[must_use]
    pub fn intersect(&self, ray: &Ray, t_max: f32) -> Option<Candidate> {
        // Permute so that the ray's dominant axis becomes z, the other two following cyclically, which keeps
        // the handedness (pbrt-v4 §6.5.3). The choice is pbrt's `if |dx| > |dy| { if |dx| > |dz| {x} else
        // {z} } else if |dy| > |dz| {y} else {z}`, made by arithmetic on the comparisons rather than by
        // branches, which mispredict from ray to ray.
        let d_abs = ray.direction.abs();
        let x_dominant = (d_abs.x > d_abs.y) & (d_abs.x > d_abs.z);
        let y_dominant = !(d_abs.x > d_abs.y) & (d_abs.y > d_abs.z);
        let [kx, ky, kz] = CYCLIC_AXES[2 - 2 * usize::from(x_dominant) - usize::from(y_dominant)];
        // Components read in permuted order straight from the ray and the triangle.
        let permute = |v: &Vec3| {
            let components: &[f32; 3] = v.as_ref();
            Vec3::new(components[kx], components[ky], components[kz])
        };
        let d = permute(&ray.direction);
        // Translate the vertices to the ray origin (permuting first gives the same differences).
        let origin = permute(&ray.origin);
        let mut p0t = permute(&self.vertices[0]) - origin;
        let mut p1t = permute(&self.vertices[1]) - origin;
        let mut p2t = permute(&self.vertices[2]) - origin;
        // Shear so that the ray runs along +z.
        let shear_x = -d.x / d.z;
        let shear_y = -d.y / d.z;
        let shear_z = 1.0 / d.z;
        p0t.x += shear_x * p0t.z;
        p0t.y += shear_y * p0t.z;
        p1t.x += shear_x * p1t.z;
        p1t.y += shear_y * p1t.z;
        p2t.x += shear_x * p2t.z;
        p2t.y += shear_y * p2t.z;
        // Edge functions, each with exact products (so an edge the ray meets gives exactly zero on both
        // triangles sharing it: pbrt-v4 recomputes in double precision only then; here it always is).
        let e0 = difference_of_products(p1t.x, p2t.y, p1t.y, p2t.x);
        let e1 = difference_of_products(p2t.x, p0t.y, p2t.y, p0t.x);
        let e2 = difference_of_products(p0t.x, p1t.y, p0t.y, p1t.x);
        if (e0 < 0.0 || e1 < 0.0 || e2 < 0.0) && (e0 > 0.0 || e1 > 0.0 || e2 > 0.0) {
            return None;
        }
        let determinant = e0 + e1 + e2;
        if determinant == 0.0 {
            return None;
        }
        // Scaled hit distance, compared against t_max without dividing.
        p0t.z *= shear_z;
        p1t.z *= shear_z;
        p2t.z *= shear_z;
        let t_scaled = e0 * p0t.z + e1 * p1t.z + e2 * p2t.z;
        if determinant < 0.0 && (t_scaled >= 0.0 || t_scaled < t_max * determinant) {
            return None;
        }
        if determinant > 0.0 && (t_scaled <= 0.0 || t_scaled > t_max * determinant) {
            return None;
        }
        let inverse_determinant = 1.0 / determinant;
        let b1 = e1 * inverse_determinant;
        let b2 = e2 * inverse_determinant;
        let t = t_scaled * inverse_determinant;
        // Conservative bound on the error of t; reject hits that might lie behind the origin (pbrt-v4 §6.8.5).
        let max_z = Vec3::new(p0t.z, p1t.z, p2t.z).abs().max_element();
        let delta_z = gamma(3) * max_z;
        let max_x = Vec3::new(p0t.x, p1t.x, p2t.x).abs().max_element();
        let max_y = Vec3::new(p0t.y, p1t.y, p2t.y).abs().max_element();
        let delta_x = gamma(5) * (max_x + max_z);
        let delta_y = gamma(5) * (max_y + max_z);
        let delta_e = 2.0 * (gamma(2) * max_x * max_y + delta_y * max_x + delta_x * max_y);
        let max_e = Vec3::new(e0, e1, e2).abs().max_element();
        let delta_t = 3.0
            * (gamma(3) * max_e * max_z + delta_e * max_z + delta_z * max_e)
            * inverse_determinant.abs();
        if t <= delta_t || !t.is_finite() {
            return None;
        }
        Some(Candidate {
            t,
            t_precise: f64::from(t),
            payload: [b1, b2],
        })
    }

    /// Surface geometry: the point from barycentrics, with pbrt's γ₇ error bound, and Mitsuba's
    /// parameterisation (uv, `∂p/∂u`).
    #[must_use]
    pub fn surface(&self, ray: &Ray, candidate: &Candidate) -> SurfaceHit {
        let [b1, b2] = candidate.payload;
        let (uv, dpdu) = self.parameterisation(b1, b2);
        SurfaceHit {
            uv,
            dpdu,
            ..self.surface_geometry(ray, candidate)
        }
    }

    /// [`Self::surface`] without the parameterisation (`uv` and `dpdu` zero), for shading that does not
    /// read it: the parameterisation's division and uv interpolation are skipped.
    // Always inlined into `Scene::surface_at` (once per vertex; out of line it returned its record through
    // memory when the path tracer's loop went past the inliner's budget).
    #[inline(always)]
    #[must_use]
    pub fn surface_geometry(&self, _ray: &Ray, candidate: &Candidate) -> SurfaceHit {
        let [p0, p1, p2] = self.vertices;
        let [b1, b2] = candidate.payload;
        let b0 = (1.0 - b1 - b2).max(0.0);
        let point = b0 * p0 + b1 * p1 + b2 * p2;
        let point_error = gamma(7) * ((b0 * p0).abs() + (b1 * p1).abs() + (b2 * p2).abs());
        let geometric_normal = self.geometric_normal;
        let shading_normal = match (self.flat_normal, self.normals) {
            (Some(flat), _) => flat,
            (None, Some([n0, n1, n2])) => on_side_of(
                (b0 * n0 + b1 * n1 + b2 * n2).normalize_or(geometric_normal),
                geometric_normal,
            ),
            (None, None) => geometric_normal,
        };
        SurfaceHit {
            t: candidate.t,
            point,
            point_error: point_error.into(),
            geometric_normal,
            shading_normal: shading_normal.into(),
            uv: Vec2::ZERO,
            dpdu: Vec3::ZERO,
            _lane1: Lane16,
            _lane2: Lane16,
            _lane3: Lane16,
        }
    }

    /// Mitsuba's uv and `∂p/∂u` at barycentrics `(b₁, b₂)`.
    fn parameterisation(&self, b1: f32, b2: f32) -> (Vec2, Vec3) {
        let [p0, p1, p2] = self.vertices;
        let (e1, e2) = (p1 - p0, p2 - p0);
        match self.uvs {
            Some([uv0, uv1, uv2]) => {
                let (duv0, duv1) = (uv1 - uv0, uv2 - uv0);
                let uv = uv0 + duv0 * b1 + duv1 * b2;
                let determinant = duv0.x * duv1.y - duv0.y * duv1.x;
                let dpdu = if determinant != 0.0 && determinant.is_finite() {
                    (duv1.y * e1 - duv0.y * e2) / determinant
                } else {
                    Vec3::ZERO
                };
                (uv, dpdu)
            }
            // Mitsuba takes `∂p/∂u` of a triangle without texture coordinates from the frame of its
            // face normal (`coordinate_system(si.n)`), which the shading frame then projects onto the
            // tangent plane of the (interpolated) shading normal.
            None => (
                Vec2::new(b1, b2),
                crate::math::orthonormal_basis(self.geometric_normal).0,
            ),
        }
    }

    /// World-space area, `|e₁ × e₂|/2`, in double precision.
    #[must_use]
    pub fn area(&self) -> f64 {
        let [p0, p1, p2] = self.vertices;
        0.5 * (p1 - p0).as_dvec3().cross((p2 - p0).as_dvec3()).length()
    }

    /// A point uniform by area, with the error bound of a barycentric combination (γ₆ as pbrt-v4's
    /// `Triangle::Sample`). Inline, so that light sampling, which reads no uv, computes none.
    #[inline]
    #[must_use]
    pub fn sample_area(&self, u: Vec2) -> AreaSample {
        let [p0, p1, p2] = self.vertices;
        let b = square_to_uniform_triangle(u);
        let b0 = (1.0 - b.x - b.y).max(0.0);
        let point = b0 * p0 + b.x * p1 + b.y * p2;
        let point_error = gamma(6) * ((b0 * p0).abs() + (b.x * p1).abs() + (b.y * p2).abs());
        AreaSample {
            point,
            point_error,
            normal: self.geometric_normal,
            pdf: self.area_pdf,
            uv: self.parameterisation(b.x, b.y).0,
        }
    }
}

/// For each choice of the ray's dominant axis `z′`, the axes `(x′, y′, z′)` of the permuted frame: `x′`
/// and `y′` follow `z′` cyclically.
pub(super) const CYCLIC_AXES: [[usize; 3]; 3] = [[1, 2, 0], [2, 0, 1], [0, 1, 2]];

/// `a·b − c·d`, correctly rounded but for the double rounding f64 → f32: the products of two f32 are exact
/// in f64 (24 + 24 significant bits ≤ 53), so only the difference rounds (at 2⁻⁵³) before the final
/// rounding to f32. At least as accurate as Kahan's FMA algorithm (pbrt-v4 `DifferenceOfProducts`, 1.5 ulp),
/// and fast without a hardware FMA, which the baseline x86-64 target lacks (`f32::mul_add` then calls a
/// software routine).
#[inline]
#[must_use]
pub(super) fn difference_of_products(a: f32, b: f32, c: f32, d: f32) -> f32 {
    (f64::from(a) * f64::from(b) - f64::from(c) * f64::from(d)) as f32
}

/// The unit shading normal `n` on the side of the geometric normal the mesh author chose (negated if it
/// points away from it).
#[inline(always)]
fn on_side_of(n: Vec3, geometric_normal: Vec3) -> Vec3 {
    if n.dot(geometric_normal) < 0.0 { -n } else { n }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn triangle(a: Vec3, b: Vec3, c: Vec3) -> Triangle {
        Triangle::new([a, b, c], None, None)
    }

    #[test]
    fn hit_inside_and_miss_outside() {
        let tri = triangle(
            Vec3::new(-1.0, -1.0, 0.0),
            Vec3::new(1.0, -1.0, 0.0),
            Vec3::new(0.0, 1.0, 0.0),
        );
        let ray = Ray::new(Vec3::new(0.0, 0.0, -2.0), Vec3::Z);
        let c = tri.intersect(&ray, f32::INFINITY).expect("hit");
        assert!((c.t - 2.0).abs() < 1e-6);
        let hit = tri.surface(&ray, &c);
        assert!((hit.geometric_normal - Vec3::Z).length() < 1e-6);
        let miss = Ray::new(Vec3::new(2.0, 0.0, -2.0), Vec3::Z);
        assert!(tri.intersect(&miss, f32::INFINITY).is_none());
        assert!(tri.intersect(&ray, 1.0).is_none());
    }

    #[test]
    fn shared_edge_is_watertight() {
        // Two triangles sharing the diagonal of a unit square; rays aimed exactly at the diagonal must hit one.
        let a = triangle(
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::new(1.0, 1.0, 0.0),
        );
        let b = triangle(
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(1.0, 1.0, 0.0),
            Vec3::new(0.0, 1.0, 0.0),
        );
        // Interior points of the diagonal only: its end points are on the open boundary of the square.
        for k in 1..64 {
            let s = k as f32 / 64.0;
            let origin = Vec3::new(0.3, -0.2, -1.5);
            let target = Vec3::new(s, s, 0.0);
            let ray = Ray::new(origin, (target - origin).normalize());
            let hits = a.intersect(&ray, f32::INFINITY).is_some() as u32
                + b.intersect(&ray, f32::INFINITY).is_some() as u32;
            assert!(hits >= 1, "ray at the shared edge point {s} passed through");
        }
    }

    #[test]
    #[allow(clippy::excessive_precision)] // pbrt-v4's Triangle.BadCases values, verbatim
    fn degenerate_triangle_never_hits_or_produces_nan() {
        let tri = triangle(
            Vec3::new(-1113.45459, -79.049614, -56.2431908),
            Vec3::new(-1113.45459, -87.0922699, -56.2431908),
            Vec3::new(-1113.45459, -29.3315144, -56.2431908),
        );
        assert!(tri.is_degenerate());
        let ray = Ray::new(
            Vec3::new(-1081.47925, 99.9999542, 87.7701111),
            Vec3::new(-0.21, -0.7, -0.68).normalize(),
        );
        assert!(tri.intersect(&ray, f32::INFINITY).is_none());
    }

    #[test]
    fn spawned_rays_do_not_rehit_the_triangle() {
        use crate::math::sampling::Pcg32;
        let mut rng = Pcg32::new(3, 4);
        for exponent in [-4i32, 0, 4] {
            let s = 10f32.powi(exponent);
            let tri = triangle(
                Vec3::new(1.0, 0.2, 3.0) * s,
                Vec3::new(2.0, 0.5, 3.5) * s,
                Vec3::new(1.2, 1.9, 2.8) * s,
            );
            let origin = Vec3::new(-3.0, -2.0, -4.0) * s;
            for _ in 0..200 {
                let (b1, b2) = (rng.next_f32() * 0.5, rng.next_f32() * 0.5);
                let target =
                    (1.0 - b1 - b2) * tri.vertices[0] + b1 * tri.vertices[1] + b2 * tri.vertices[2];
                let ray = Ray::new(origin, (target - origin).normalize());
                let Some(c) = tri.intersect(&ray, f32::INFINITY) else {
                    continue;
                };
                let hit = tri.surface(&ray, &c);
                for _ in 0..10 {
                    let w = (Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) - 0.5)
                        .normalize_or(Vec3::Z);
                    let spawned =
                        Ray::spawn(hit.point, hit.point_error.into(), hit.geometric_normal, w);
                    assert!(
                        tri.intersect(&spawned, f32::INFINITY).is_none(),
                        "re-hit at scale {s}"
                    );
                }
            }
        }
    }

    /// The shading normal `triangle` gives at barycentrics `(b₁, b₂)`.
    fn shading_at(triangle: &Triangle, b1: f32, b2: f32) -> Vec3 {
        let candidate = Candidate {
            t: 1.0,
            t_precise: 1.0,
            payload: [b1, b2],
        };
        let ray = Ray::new(Vec3::new(0.5, 0.5, 2.0), Vec3::NEG_Z);
        Vec3::from(triangle.surface_geometry(&ray, &candidate).shading_normal)
    }

    /// The vertex normals interpolated at `(b₁, b₂)`, normalised and put on the side of `geometric`.
    fn interpolated(normals: [Vec3; 3], b1: f32, b2: f32, geometric: Vec3) -> Vec3 {
        let [n0, n1, n2] = normals;
        let b0 = (1.0 - b1 - b2).max(0.0);
        let n = (b0 * n0 + b1 * n1 + b2 * n2).normalize();
        if n.dot(geometric) < 0.0 { -n } else { n }
    }

    #[test]
    fn equal_vertex_normals_shade_with_their_normalised_value() {
        use crate::math::sampling::Pcg32;
        let vertices = [
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(2.0, 0.0, 0.1),
            Vec3::new(0.3, 1.5, -0.2),
        ];
        let geometric = Triangle::new(vertices, None, None).geometric_normal();
        let tilted = Vec3::new(0.2, -0.1, 1.0).normalize();
        // A face normal, a tilted one, one facing away from the geometric side (flipped onto it) and
        // one not quite unit: each the normalised interpolation of three copies of itself, to rounding.
        for normal in [geometric, tilted, -tilted, 1.5 * tilted] {
            let flat = Triangle::new(vertices, Some([normal; 3]), None);
            // The normal itself, normalised and put on the geometric side (at the first vertex the
            // interpolation is exactly the normal).
            let expected = interpolated([normal; 3], 0.0, 0.0, geometric);
            let mut rng = Pcg32::new(5, 1);
            for _ in 0..1_000 {
                let (b1, b2) = (rng.next_f32() * 0.5, rng.next_f32() * 0.5);
                let shading = shading_at(&flat, b1, b2);
                assert_eq!(shading, expected, "{normal:?} at ({b1}, {b2})");
                // What interpolating the three copies gives, to a few ulps.
                let interpolated = interpolated([normal; 3], b1, b2, geometric);
                assert!((shading - interpolated).abs().max_element() < 4e-7);
            }
            // Cleared, the face shades with its geometric normal.
            let mut cleared = flat.clone();
            cleared.clear_normals();
            assert_eq!(cleared.normals(), None);
            assert_eq!(shading_at(&cleared, 0.2, 0.3), geometric);
        }
        // Normals that differ, even in one vertex by one ulp, are still interpolated, bit for bit as the
        // formula gives.
        let bent = Vec3::from_array(tilted.to_array().map(|c| f32::from_bits(c.to_bits() + 1)));
        for normals in [[tilted, Vec3::Y, geometric], [tilted, tilted, bent]] {
            let smooth = Triangle::new(vertices, Some(normals), None);
            assert_eq!(
                shading_at(&smooth, 0.25, 0.5),
                interpolated(normals, 0.25, 0.5, geometric),
                "{normals:?}"
            );
        }
    }

    #[test]
    fn uv_is_barycentric_or_interpolated() {
        let mut tri = triangle(
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(2.0, 0.0, 0.0),
            Vec3::new(0.0, 4.0, 0.0),
        );
        let ray = Ray::new(Vec3::new(0.5, 1.0, 3.0), -Vec3::Z);
        let c = tri.intersect(&ray, f32::INFINITY).expect("hit");
        let hit = tri.surface(&ray, &c);
        // Without texture coordinates: (b₁, b₂) = (x/2, y/4), and ∂p/∂u the face normal's first tangent.
        assert!(
            (hit.uv - Vec2::new(0.25, 0.25)).length() < 1e-6,
            "{}",
            hit.uv
        );
        assert_eq!(hit.dpdu, crate::math::orthonormal_basis(Vec3::Z).0);
        // With texture coordinates: interpolated, and ∂p/∂u follows the map (here u = x/4 + 0.5, v = y/8).
        tri.uvs = Some([
            Vec2::new(0.5, 0.0),
            Vec2::new(1.0, 0.0),
            Vec2::new(0.5, 0.5),
        ]);
        let hit = tri.surface(&ray, &c);
        assert!(
            (hit.uv - Vec2::new(0.625, 0.125)).length() < 1e-6,
            "{}",
            hit.uv
        );
        assert!(
            (hit.dpdu - Vec3::new(4.0, 0.0, 0.0)).length() < 1e-5,
            "{}",
            hit.dpdu
        );
    }

    #[test]
    fn area_samples_are_uniform_inside() {
        let tri = triangle(
            Vec3::new(1.0, 0.2, 3.0),
            Vec3::new(2.0, 0.5, 3.5),
            Vec3::new(1.2, 1.9, 2.8),
        );
        let area = tri.area();
        let [p0, p1, p2] = tri.vertices;
        let n = 40_000;
        // The four triangles of the midpoint subdivision have equal areas.
        let mut parts = [0u32; 4];
        let mut rng = crate::math::sampling::Pcg32::new(9, 9);
        for _ in 0..n {
            let s = tri.sample_area(rng.next_2d());
            assert!((f64::from(s.pdf) - 1.0 / area).abs() < 1e-5 / area);
            let (b1, b2) = (s.uv.x, s.uv.y);
            let b0 = 1.0 - b1 - b2;
            assert!(b0 >= -1e-6 && b1 >= 0.0 && b2 >= 0.0);
            let point = b0 * p0 + b1 * p1 + b2 * p2;
            assert!((point - s.point).length() < 1e-5);
            assert!((s.point - p0).dot(s.normal).abs() < 1e-5);
            let part = if b1 > 0.5 {
                1
            } else if b2 > 0.5 {
                2
            } else if b0 > 0.5 {
                0
            } else {
                3
            };
            parts[part] += 1;
        }
        for count in parts {
            assert!(
                (f64::from(count) / f64::from(n) - 0.25).abs() < 0.012,
                "{parts:?}"
            );
        }
    }
}
