//! `<transform>` operations with Mitsuba 3's definitions (src/core/parser.cpp, `parse_transform_node`;
//! include/mitsuba/core/transform.h): each operation is applied after the ones before it, i.e. the matrix is
//! left-multiplied (`M ← op · M`), so `<scale/><rotate/><translate/>` scales first. Matrices act on column
//! vectors in Mitsuba's right-handed world; prism's world is right-handed too, so no axis changes.

use glam::{DMat3, DMat4, DVec3, DVec4};

/// `translate`.
#[must_use]
pub fn translate(offset: DVec3) -> DMat4 {
    DMat4::from_translation(offset)
}

/// `scale` (per axis).
#[must_use]
pub fn scale(factors: DVec3) -> DMat4 {
    DMat4::from_scale(factors)
}

/// `rotate`: a right-handed rotation by `degrees` about `axis`, Mitsuba's `Transform::rotate` (Dr.Jit's
/// `rotate`, Rodrigues' formula `cos θ·I + sin θ·[a]× + (1 − cos θ)·a·aᵀ`). Like Mitsuba it takes the axis
/// as written: an axis that is not a unit vector gives a matrix that also scales and shears, as the
/// same file does in Mitsuba.
#[must_use]
pub fn rotate(axis: DVec3, degrees: f64) -> DMat4 {
    let (s, c) = degrees.to_radians().sin_cos();
    let cm = 1.0 - c;
    let a = axis;
    DMat4::from_mat3(DMat3::from_cols(
        DVec3::new(
            c + cm * a.x * a.x,
            cm * a.x * a.y + s * a.z,
            cm * a.x * a.z - s * a.y,
        ),
        DVec3::new(
            cm * a.x * a.y - s * a.z,
            c + cm * a.y * a.y,
            cm * a.y * a.z + s * a.x,
        ),
        DVec3::new(
            cm * a.x * a.z + s * a.y,
            cm * a.y * a.z - s * a.x,
            c + cm * a.z * a.z,
        ),
    ))
}

/// `lookat`: Mitsuba's `Transform::look_at`. The local frame is `x = left = normalize(up × dir)`,
/// `y = dir × left`, `z = dir = normalize(target − origin)`, placed at `origin`. A zero `up` is replaced by
/// a vector perpendicular to `dir` (Mitsuba's `coordinate_system(dir)`). `None` when the frame is
/// degenerate (origin = target, or `up` parallel to the view direction), where Mitsuba reports "invalid
/// lookat transformation".
#[must_use]
pub fn look_at(origin: DVec3, target: DVec3, up: DVec3) -> Option<DMat4> {
    let dir = (target - origin).normalize();
    let up = if up == DVec3::ZERO {
        coordinate_system(dir)?
    } else {
        up
    };
    let left = up.cross(dir).normalize();
    let new_up = dir.cross(left);
    let m = DMat4::from_cols(
        left.extend(0.0),
        new_up.extend(0.0),
        dir.extend(0.0),
        origin.extend(1.0),
    );
    m.is_finite().then_some(m)
}

/// The first tangent of Mitsuba's `coordinate_system(n)` (Duff et al. 2017).
fn coordinate_system(n: DVec3) -> Option<DVec3> {
    if !n.is_finite() {
        return None;
    }
    let sign = 1.0f64.copysign(n.z);
    let a = -1.0 / (sign + n.z);
    let b = n.x * n.y * a;
    Some(DVec3::new(
        n.x * n.x * a * sign + 1.0,
        b * sign,
        -sign * n.x,
    ))
}

/// `matrix value="…"`: 16 numbers, row-major (`m(i, j) = values[4 i + j]`), or 9 for the linear part.
#[must_use]
pub fn matrix(values: &[f64]) -> Option<DMat4> {
    match values.len() {
        16 => Some(DMat4::from_cols_array(&[
            values[0], values[4], values[8], values[12], values[1], values[5], values[9],
            values[13], values[2], values[6], values[10], values[14], values[3], values[7],
            values[11], values[15],
        ])),
        9 => Some(DMat4::from_mat3(DMat3::from_cols_array(&[
            values[0], values[3], values[6], values[1], values[4], values[7], values[2], values[5],
            values[8],
        ]))),
        _ => None,
    }
}

/// Whether the matrix is affine (bottom row `0 0 0 1`).
#[must_use]
pub fn is_affine(m: &DMat4) -> bool {
    m.row(3) == DVec4::new(0.0, 0.0, 0.0, 1.0)
}

/// The 2-D affine map of a `to_uv` transform as Mitsuba's `ScalarAffineTransform3f` property reads a 4×4
/// one: the upper-left 2×2 block and the x/y translation.
#[must_use]
pub fn to_uv(m: &DMat4) -> DMat3 {
    DMat3::from_cols(
        DVec3::new(m.x_axis.x, m.x_axis.y, 0.0),
        DVec3::new(m.y_axis.x, m.y_axis.y, 0.0),
        DVec3::new(m.w_axis.x, m.w_axis.y, 1.0),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: DVec3, b: DVec3) -> bool {
        (a - b).length() < 1e-12
    }

    #[test]
    fn operations_compose_in_document_order() {
        // scale 2, then rotate 90° about z, then translate x by 1: (1, 0, 0) → (2, 0, 0) → (0, 2, 0) → (1, 2, 0)
        let mut m = DMat4::IDENTITY;
        for op in [
            scale(DVec3::splat(2.0)),
            rotate(DVec3::Z, 90.0),
            translate(DVec3::X),
        ] {
            m = op * m;
        }
        assert!(close(
            m.transform_point3(DVec3::X),
            DVec3::new(1.0, 2.0, 0.0)
        ));
    }

    #[test]
    fn rotate_is_mitsubas_for_any_axis() {
        // A unit axis: the rotation glam makes too.
        let axis = DVec3::new(1.0, 2.0, -0.5).normalize();
        let expected = DMat4::from_axis_angle(axis, 40f64.to_radians());
        assert!(rotate(axis, 40.0).abs_diff_eq(expected, 1e-12));
        // An axis as written, (1, 1, 0) by 33°: Mitsuba 3.9.1's own matrix, printed (row by row) by
        // `mi.ScalarTransform4f().rotate([1, 1, 0], 33)`, not a rotation; given here column by column.
        let mitsuba = DMat4::from_cols_array_2d(&[
            [1.0, 0.161329, -0.544639, 0.0],
            [0.161329, 1.0, 0.544639, 0.0],
            [0.544639, -0.544639, 0.838671, 0.0],
            [0.0, 0.0, 0.0, 1.0],
        ]);
        assert!(rotate(DVec3::new(1.0, 1.0, 0.0), 33.0).abs_diff_eq(mitsuba, 1e-6));
    }

    #[test]
    fn look_at_puts_z_on_the_view_direction_and_x_to_the_left() {
        let m = look_at(DVec3::new(0.0, 0.0, 5.0), DVec3::ZERO, DVec3::Y).expect("valid");
        assert!(close(m.transform_vector3(DVec3::Z), -DVec3::Z));
        assert!(close(m.transform_vector3(DVec3::Y), DVec3::Y));
        // Looking down −z with +y up, the left of the image is −x.
        assert!(close(m.transform_vector3(DVec3::X), -DVec3::X));
        assert!(close(
            m.transform_point3(DVec3::ZERO),
            DVec3::new(0.0, 0.0, 5.0)
        ));
        assert!(look_at(DVec3::ZERO, DVec3::ZERO, DVec3::Y).is_none());
        assert!(look_at(DVec3::ZERO, DVec3::Y, DVec3::Y).is_none());
        let generated = look_at(DVec3::ZERO, DVec3::Y, DVec3::ZERO).expect("generated up");
        assert!(close(generated.transform_vector3(DVec3::Z), DVec3::Y));
    }

    #[test]
    fn matrices_are_row_major() {
        let values: Vec<f64> = [1, 0, 0, 3, 0, 1, 0, 4, 0, 0, 1, 5, 0, 0, 0, 1]
            .iter()
            .map(|&v| f64::from(v))
            .collect();
        let m = matrix(&values).expect("16 values");
        assert!(close(
            m.transform_point3(DVec3::ZERO),
            DVec3::new(3.0, 4.0, 5.0)
        ));
        assert!(is_affine(&m));
        let r = matrix(&[0.0, -1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0]).expect("9 values");
        assert!(close(r.transform_vector3(DVec3::X), DVec3::Y));
        assert!(matrix(&[1.0; 4]).is_none());
    }
}
