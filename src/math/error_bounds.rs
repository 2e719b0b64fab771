//! Floating-point error bounds (Higham's γₙ) and the error-bounded ray-origin offset of pbrt-v4
//! (Pharr, Jakob, Humphreys, *Physically Based Rendering*, 4th ed., §6.8).

use glam::{DVec3, Vec3};

/// Unit roundoff of `f32`: half the distance from 1 to the next float.
pub const MACHINE_EPSILON: f32 = f32::EPSILON * 0.5;

/// Higham's bound γₙ = nε/(1 − nε) on the relative error of `n` successive rounded operations.
#[inline]
#[must_use]
pub const fn gamma(n: i32) -> f32 {
    let n_epsilon = n as f32 * MACHINE_EPSILON;
    n_epsilon / (1.0 - n_epsilon)
}

/// Move `point` off its surface along ±`normal` far enough that the rounding error `point_error` cannot put it
/// on the wrong side, on the side `direction` leaves towards, then one ulp further away from the surface.
#[inline(always)]
#[must_use]
pub fn offset_ray_origin(point: Vec3, point_error: Vec3, normal: Vec3, direction: Vec3) -> Vec3 {
    let mut offset = error_offset(point_error, normal);
    if direction.dot(normal) < 0.0 {
        offset = -offset;
    }
    moved_off_surface(point, offset)
}

/// The offset along `normal` that covers the error box `point_error`: the box's support in direction |n|,
/// times the normal (pbrt-v4 `OffsetRayOrigin`, §6.8.6).
#[inline(always)]
#[must_use]
fn error_offset(point_error: Vec3, normal: Vec3) -> Vec3 {
    normal.abs().dot(point_error) * normal
}

/// `point + offset`, then one ulp further in the direction of each component of `offset`, so that the
/// addition cannot round back onto the surface.
#[inline(always)]
#[must_use]
fn moved_off_surface(point: Vec3, offset: Vec3) -> Vec3 {
    let moved = point + offset;
    // One ulp in the direction of each component of the offset. For finite non-zero components (all but never
    // otherwise; a NaN offset makes its component NaN) that is a step of the bit pattern, taken without the
    // data-dependent branches below, which mispredict often (the signs of the components are close to coin
    // tosses).
    let special = |value: f32| (value.to_bits() & !SIGN_BIT).wrapping_sub(1) >= INFINITY_BITS - 1;
    if !(special(moved.x) | special(moved.y) | special(moved.z)) {
        return Vec3::new(
            step_finite_one_ulp(moved.x, offset.x),
            step_finite_one_ulp(moved.y, offset.y),
            step_finite_one_ulp(moved.z, offset.z),
        );
    }
    let away = |value: f32, step: f32| {
        if step > 0.0 {
            next_float_up(value)
        } else if step < 0.0 {
            -next_float_up(-value)
        } else {
            value
        }
    };
    Vec3::new(
        away(moved.x, offset.x),
        away(moved.y, offset.y),
        away(moved.z, offset.z),
    )
}

/// The ray origins [`offset_ray_origin`] gives at one surface point, for every ray that leaves it (a path
/// vertex spawns a shadow ray and a continuation from the same point): the error offset along the normal is
/// computed once, and so is the origin on the front side, the side most rays leave by (every reflection off
/// an opaque surface); the back side's is computed when a ray asks for it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpawnOrigins {
    /// The surface point.
    point: Vec3,
    /// The error offset along `+normal`.
    offset: Vec3,
    /// The origin for directions with `direction·normal ≥ 0` (and NaN): moved along `+normal`.
    front: Vec3,
    /// The surface normal the sides are told by.
    normal: Vec3,
}

impl SpawnOrigins {
    /// The origins at `point`, whose components are off by at most `point_error`, on a surface with unit
    /// normal `normal` (either orientation).
    #[inline(always)]
    #[must_use]
    pub fn new(point: Vec3, point_error: Vec3, normal: Vec3) -> Self {
        let offset = error_offset(point_error, normal);
        Self {
            point,
            offset,
            front: moved_off_surface(point, offset),
            normal,
        }
    }

    /// The origin of a ray leaving along `direction`: the same point as
    /// `offset_ray_origin(point, point_error, normal, direction)`.
    #[inline(always)]
    #[must_use]
    pub fn toward(&self, direction: Vec3) -> Vec3 {
        if direction.dot(self.normal) < 0.0 {
            moved_off_surface(self.point, -self.offset)
        } else {
            self.front
        }
    }

    /// The origin of a ray leaving along `direction` when the surface is told by the reversed normal (a
    /// transmitted ray, spawned with the normal pointing through the surface): the same point as
    /// `offset_ray_origin(point, point_error, -normal, direction)`. Negating the normal negates the error
    /// offset and `direction·normal` exactly, so that call moves along `+normal` exactly when
    /// `direction·normal > 0`; a direction in the tangent plane (or NaN) goes to the back side.
    #[inline(always)]
    #[must_use]
    pub fn toward_reversed(&self, direction: Vec3) -> Vec3 {
        if direction.dot(self.normal) > 0.0 {
            self.front
        } else {
            moved_off_surface(self.point, -self.offset)
        }
    }

    /// The unmoved surface point.
    #[inline(always)]
    #[must_use]
    pub fn point(&self) -> Vec3 {
        self.point
    }

    /// The surface normal the sides are told by.
    #[inline(always)]
    #[must_use]
    pub fn normal(&self) -> Vec3 {
        self.normal
    }
}

/// The sign bit of an `f32`.
const SIGN_BIT: u32 = 1 << 31;

/// Bit pattern of `f32::INFINITY`.
const INFINITY_BITS: u32 = 0x7f80_0000;

/// A finite, non-zero `value` moved one ulp in the direction of the sign of `step` (not NaN), unmoved for a
/// zero step (either sign): the results of [`next_float_up`] (positive step) and `−next_float_up(−value)` (negative step)
/// by integer arithmetic alone. In sign-magnitude order the pattern grows by one away from zero (`value`
/// has the step's sign) and shrinks by one toward it; the largest finite value steps to infinity.
#[inline(always)]
#[must_use]
fn step_finite_one_ulp(value: f32, step: f32) -> f32 {
    let (bits, step_bits) = (value.to_bits(), step.to_bits());
    let moves = u32::from(step_bits << 1 != 0);
    let differs = (bits ^ step_bits) >> 31;
    f32::from_bits(
        bits.wrapping_add(moves)
            .wrapping_sub((differs & moves) << 1),
    )
}

/// The next representable float above a finite `value` (pbrt-v4 `NextFloatUp`, by bit manipulation).
#[inline(always)]
#[must_use]
pub fn next_float_up(value: f32) -> f32 {
    if value.is_infinite() && value > 0.0 {
        return value;
    }
    // −0 and +0 both step to the smallest positive subnormal.
    let value = if value == -0.0 { 0.0 } else { value };
    let bits = value.to_bits();
    f32::from_bits(if value >= 0.0 { bits + 1 } else { bits - 1 })
}

/// The conservative error of a point obtained by rounding an exactly (double-precision) computed position to
/// `f32`, with room for a few more rounded operations: γ₃·|p| per component.
#[inline]
#[must_use]
pub fn rounding_error(point: Vec3) -> Vec3 {
    gamma(3) * point.abs()
}

/// Relative bound on the double-precision work behind a hit point (mapping the ray into object space,
/// solving, re-projecting, mapping back) and behind the next intersection test of a ray leaving it: a few
/// hundred f64 roundings, `2⁻⁴⁴`, far below one `f32` ulp of the terms involved.
pub const F64_WORK: f64 = 1.0 / (1u64 << 44) as f64;

/// The error bound of a hit point computed in double precision from terms whose magnitudes sum to
/// `magnitude` per component, then rounded to `f32`: the rounding (γ₃|p|) plus [`F64_WORK`] of the terms.
///
/// The second part matters where the point is small beside the terms that produced it — the top of a ground
/// sphere of radius 10⁶ centred at −10⁶, whose hit points lie near y = 0 while `center + r·n` and the next
/// test's `origin − center` carry absolute f64 errors of 10⁻¹⁰: γ₃|p| alone is then smaller than the error,
/// and offset rays start on the wrong side (pbrt-v4 carries the same terms through its transforms' error
/// bounds, §6.8.6).
#[inline]
#[must_use]
pub fn f64_point_error(point: Vec3, magnitude: DVec3) -> Vec3 {
    rounding_error(point) + (magnitude * F64_WORK).as_vec3()
}

/// Surface points for the ray-spawning tests here and in `math::ray`: `(point, error bound, normal)`, a
/// plain case, one with tiny and uneven error bounds and a tilted normal, and one with no error.
#[cfg(test)]
pub(crate) const SPAWN_TEST_SURFACES: [(Vec3, Vec3, Vec3); 3] = [
    (Vec3::new(1.0, 2.0, 3.0), Vec3::splat(1e-6), Vec3::Y),
    (
        Vec3::new(-0.3, 1e-8, 7.5),
        Vec3::new(1e-7, 1e-8, 2e-6),
        Vec3::new(0.6, -0.8, 0.0),
    ),
    (Vec3::new(0.5, 0.5, 0.5), Vec3::ZERO, Vec3::Z),
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gamma_grows_with_operation_count() {
        assert!(gamma(1) > MACHINE_EPSILON * 0.99);
        assert!(gamma(5) > gamma(3));
        assert!(gamma(3) < 2e-7);
    }

    #[test]
    fn offset_moves_to_the_side_of_the_direction() {
        let n = Vec3::Y;
        let p = Vec3::new(1.0, 2.0, 3.0);
        let error = Vec3::splat(1e-6);
        let above = offset_ray_origin(p, error, n, Vec3::new(0.0, 1.0, 0.0));
        let below = offset_ray_origin(p, error, n, Vec3::new(0.0, -1.0, 0.0));
        assert!(above.y > p.y + 1e-6);
        assert!(below.y < p.y - 1e-6);
        assert_eq!(above.x, p.x);
    }

    #[test]
    fn next_float_up_matches_the_standard_library() {
        for v in [
            0.0f32,
            -0.0,
            1.0,
            -1.0,
            1e-38,
            -1e-38,
            3.4e38,
            f32::MIN_POSITIVE,
            -f32::MIN_POSITIVE,
        ] {
            assert_eq!(next_float_up(v).to_bits(), v.next_up().to_bits(), "{v}");
            assert_eq!(
                (-next_float_up(-v)).to_bits(),
                v.next_down().to_bits(),
                "{v}"
            );
        }
    }

    #[test]
    fn integer_step_matches_next_float_up_and_its_mirror() {
        let values = [
            1.0f32,
            -1.0,
            1e-38,
            -1e-38,
            1e-45,
            -1e-45,
            f32::MAX,
            f32::MIN,
            f32::MIN_POSITIVE,
            -f32::MIN_POSITIVE,
            123.456,
            -0.001,
        ];
        for value in values {
            for step in [1.0f32, 1e-45, -1.0, -1e-45, 0.0, -0.0, f32::INFINITY] {
                let expected = if step > 0.0 {
                    next_float_up(value)
                } else if step < 0.0 {
                    -next_float_up(-value)
                } else {
                    value
                };
                assert_eq!(
                    step_finite_one_ulp(value, step).to_bits(),
                    expected.to_bits(),
                    "{value} by {step}"
                );
            }
        }
    }

    #[test]
    fn offsets_of_zero_and_infinite_components_take_the_general_path() {
        // A component that lands on ±0 steps to the smallest subnormal on the offset's side.
        let moved = offset_ray_origin(
            Vec3::new(1e-8, 0.5, 0.5),
            Vec3::splat(1e-8),
            Vec3::X,
            -Vec3::X,
        );
        assert_eq!(moved.x.to_bits(), (-1e-45f32).to_bits());
        let moved = offset_ray_origin(
            Vec3::new(f32::INFINITY, 0.5, 0.5),
            Vec3::ZERO,
            Vec3::X,
            Vec3::X,
        );
        assert_eq!(moved.x, f32::INFINITY);
    }

    #[test]
    fn spawn_origins_match_the_offset_of_each_direction() {
        let cases = SPAWN_TEST_SURFACES;
        let directions = [
            Vec3::X,
            -Vec3::X,
            Vec3::Y,
            -Vec3::Y,
            Vec3::Z,
            Vec3::new(0.3, -0.9, 0.1),
            Vec3::ZERO,
            Vec3::NAN,
        ];
        for (point, error, normal) in cases {
            let origins = SpawnOrigins::new(point, error, normal);
            for direction in directions {
                let expected = offset_ray_origin(point, error, normal, direction);
                let origin = origins.toward(direction);
                assert_eq!(
                    [origin.x.to_bits(), origin.y.to_bits(), origin.z.to_bits()],
                    [
                        expected.x.to_bits(),
                        expected.y.to_bits(),
                        expected.z.to_bits()
                    ],
                    "{point} {direction}"
                );
                let expected = offset_ray_origin(point, error, -normal, direction);
                let origin = origins.toward_reversed(direction);
                assert_eq!(
                    [origin.x.to_bits(), origin.y.to_bits(), origin.z.to_bits()],
                    [
                        expected.x.to_bits(),
                        expected.y.to_bits(),
                        expected.z.to_bits()
                    ],
                    "reversed: {point} {direction}"
                );
            }
        }
    }

    #[test]
    fn zero_error_still_moves_one_ulp() {
        let p = Vec3::new(0.5, 0.5, 0.5);
        let moved = offset_ray_origin(p, Vec3::ZERO, Vec3::Z, Vec3::Z);
        assert_eq!(moved, p);
        let moved = offset_ray_origin(p, Vec3::splat(1e-9), Vec3::Z, Vec3::Z);
        assert!(moved.z > p.z);
    }
}
