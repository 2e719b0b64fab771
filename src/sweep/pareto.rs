//! The Pareto front of (time, error) points, and the cheapest point that reaches a target error.

/// Which of `points` (`(seconds, error)`) are on the Pareto front: no other point is at least as fast and
/// at least as accurate while strictly better in one of the two. Points with a non-finite coordinate are
/// never on the front and dominate nothing. Of exact duplicates, all are on the front.
#[must_use]
pub fn pareto_front(points: &[(f64, f64)]) -> Vec<bool> {
    let finite = |(t, e): (f64, f64)| t.is_finite() && e.is_finite();
    points
        .iter()
        .map(|&(time, error)| {
            finite((time, error))
                && !points.iter().any(|&(other_time, other_error)| {
                    finite((other_time, other_error))
                        && other_time <= time
                        && other_error <= error
                        && (other_time < time || other_error < error)
                })
        })
        .collect()
}

/// The index of the fastest point whose error is at most `target` (the first on a tie), if any.
#[must_use]
pub fn cheapest_reaching(points: &[(f64, f64)], target: f64) -> Option<usize> {
    points
        .iter()
        .enumerate()
        .filter(|(_, (time, error))| time.is_finite() && *error <= target)
        .min_by(|(_, a), (_, b)| a.0.total_cmp(&b.0))
        .map(|(index, _)| index)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dominated_points_are_off_the_front() {
        // (1, 0.5) and (4, 0.1) trade time for error; (2, 0.6) is slower and worse than (1, 0.5); (4, 0.2)
        // is as slow as (4, 0.1) and worse; (8, 0.01) is the most accurate.
        let points = [(1.0, 0.5), (2.0, 0.6), (4.0, 0.1), (4.0, 0.2), (8.0, 0.01)];
        assert_eq!(pareto_front(&points), [true, false, true, false, true]);
    }

    #[test]
    fn ties_duplicates_and_non_finite_points() {
        assert_eq!(pareto_front(&[(1.0, 1.0), (1.0, 1.0)]), [true, true]);
        assert_eq!(
            pareto_front(&[(1.0, f64::NAN), (2.0, 1.0), (f64::INFINITY, 0.0)]),
            [false, true, false]
        );
        assert_eq!(pareto_front(&[]), Vec::<bool>::new());
        // A single point is its own front.
        assert_eq!(pareto_front(&[(3.0, 0.2)]), [true]);
    }

    #[test]
    fn cheapest_point_reaching_a_target() {
        let points = [(1.0, 0.5), (2.0, 0.05), (4.0, 0.001), (3.0, 0.04)];
        assert_eq!(cheapest_reaching(&points, 0.1), Some(1));
        assert_eq!(cheapest_reaching(&points, 0.04), Some(3));
        assert_eq!(cheapest_reaching(&points, 0.001), Some(2));
        assert_eq!(cheapest_reaching(&points, 1e-6), None);
    }
}
