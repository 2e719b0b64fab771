//! Mitsuba's built-in meshes in their object space, exactly as Mitsuba 3.9 builds them.

use glam::{Vec2, Vec3};

use crate::shapes::Triangle;

/// `rectangle` (src/shapes/rectangle.cpp): vertices v0 = (−1, −1, 0), v1 = (1, −1, 0), v2 = (−1, 1, 0),
/// v3 = (1, 1, 0), normal +z, uv = (x + 1)/2, (y + 1)/2; faces (v1, v2, v0) and (v1, v3, v2).
#[must_use]
pub fn rectangle() -> Vec<Triangle> {
    let p = [
        Vec3::new(-1.0, -1.0, 0.0),
        Vec3::new(1.0, -1.0, 0.0),
        Vec3::new(-1.0, 1.0, 0.0),
        Vec3::new(1.0, 1.0, 0.0),
    ];
    let uv = [
        Vec2::new(0.0, 0.0),
        Vec2::new(1.0, 0.0),
        Vec2::new(0.0, 1.0),
        Vec2::new(1.0, 1.0),
    ];
    [[1, 2, 0], [1, 3, 2]]
        .iter()
        .map(|&[a, b, c]| {
            Triangle::new(
                [p[a], p[b], p[c]],
                Some([Vec3::Z; 3]),
                Some([uv[a], uv[b], uv[c]]),
            )
        })
        .collect()
}

/// `cube` (src/shapes/cube.cpp): [−1, 1]³, four vertices per face with the face's outward normal and uv
/// (0, 1), (1, 1), (1, 0), (0, 0); faces (4s, 4s+1, 4s+2) and (4s+3, 4s, 4s+2) for the faces −y, +y, +x,
/// +z, −x, −z.
#[must_use]
pub fn cube() -> Vec<Triangle> {
    const VERTICES: [[f32; 3]; 24] = [
        [1.0, -1.0, -1.0],
        [1.0, -1.0, 1.0],
        [-1.0, -1.0, 1.0],
        [-1.0, -1.0, -1.0],
        [1.0, 1.0, -1.0],
        [-1.0, 1.0, -1.0],
        [-1.0, 1.0, 1.0],
        [1.0, 1.0, 1.0],
        [1.0, -1.0, -1.0],
        [1.0, 1.0, -1.0],
        [1.0, 1.0, 1.0],
        [1.0, -1.0, 1.0],
        [1.0, -1.0, 1.0],
        [1.0, 1.0, 1.0],
        [-1.0, 1.0, 1.0],
        [-1.0, -1.0, 1.0],
        [-1.0, -1.0, 1.0],
        [-1.0, 1.0, 1.0],
        [-1.0, 1.0, -1.0],
        [-1.0, -1.0, -1.0],
        [1.0, 1.0, -1.0],
        [1.0, -1.0, -1.0],
        [-1.0, -1.0, -1.0],
        [-1.0, 1.0, -1.0],
    ];
    const NORMALS: [[f32; 3]; 6] = [
        [0.0, -1.0, 0.0],
        [0.0, 1.0, 0.0],
        [1.0, 0.0, 0.0],
        [0.0, 0.0, 1.0],
        [-1.0, 0.0, 0.0],
        [0.0, 0.0, -1.0],
    ];
    const UVS: [[f32; 2]; 4] = [[0.0, 1.0], [1.0, 1.0], [1.0, 0.0], [0.0, 0.0]];
    let mut triangles = Vec::with_capacity(12);
    for (side, normal) in NORMALS.iter().enumerate() {
        let base = 4 * side;
        let n = Vec3::from_array(*normal);
        for corners in [[0, 1, 2], [3, 0, 2]] {
            triangles.push(Triangle::new(
                corners.map(|k| Vec3::from_array(VERTICES[base + k])),
                Some([n; 3]),
                Some(corners.map(|k| Vec2::from_array(UVS[k]))),
            ));
        }
    }
    triangles
}

/// The same triangles seen from the other side (Mitsuba's `flip_normals`): winding reversed and shading
/// normals negated, positions unchanged.
#[must_use]
pub fn flipped(triangles: Vec<Triangle>) -> Vec<Triangle> {
    triangles
        .into_iter()
        .map(|t| {
            let [a, b, c] = t.vertices();
            Triangle::new(
                [a, c, b],
                t.normals().map(|[na, nb, nc]| [-na, -nc, -nb]),
                t.uvs.map(|[ua, ub, uc]| [ua, uc, ub]),
            )
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn geometric_normal(t: &Triangle) -> Vec3 {
        let [a, b, c] = t.vertices();
        (b - a).cross(c - a).normalize()
    }

    #[test]
    fn winding_agrees_with_the_authored_normals() {
        for t in rectangle().iter().chain(&cube()) {
            let n = t.normals().expect("normals")[0];
            assert!((geometric_normal(t) - n).length() < 1e-6, "{t:?}");
        }
        for t in flipped(cube()) {
            let n = t.normals().expect("normals")[0];
            assert!((geometric_normal(&t) - n).length() < 1e-6);
        }
    }

    #[test]
    fn the_cube_is_closed_and_outward() {
        let triangles = cube();
        assert_eq!(triangles.len(), 12);
        for t in &triangles {
            let centroid = (t.vertices()[0] + t.vertices()[1] + t.vertices()[2]) / 3.0;
            assert!(geometric_normal(t).dot(centroid) > 0.0);
        }
        // Total area 6 faces × 4.
        let area: f32 = triangles
            .iter()
            .map(|t| {
                0.5 * (t.vertices()[1] - t.vertices()[0])
                    .cross(t.vertices()[2] - t.vertices()[0])
                    .length()
            })
            .sum();
        assert!((area - 24.0).abs() < 1e-5);
        let rect = rectangle();
        assert_eq!(rect[0].uvs.expect("uv")[0], Vec2::new(1.0, 0.0));
    }
}
