//! The Pareto frontier of accuracy against time, with timing noise taken into account: at a
//! given time budget, which configurations are worth running.
//!
//! Two times closer than their spreads cannot be told apart, so a point is not saved by being
//! faster within noise. `j` dominates `i` when `j` is at least as accurate, not clearly slower,
//!
//! ```text
//!     e_j ≤ e_i   and   t_j ≤ t_i + s_i + s_j        (s: the median absolute deviation)
//! ```
//!
//! and strictly better in one of the two (`e_j < e_i` or `t_j < t_i`). The frontier is the set
//! of points nothing dominates. Sorted by time its errors strictly fall (a point slower than a
//! frontier point and no more accurate is dominated by it), and two neighbours on it are clearly
//! apart in time (otherwise the more accurate would dominate the other): a staircase. The one
//! exception is a tie: two points of exactly the same time and error dominate neither the
//! other, and both stay.
//!
//! The relation is not transitive: `k` can dominate `j`, which dominates `i`, while `i` is
//! clearly faster than `k`. Such an `i` is off the frontier, although no frontier point
//! dominates it: something as good within noise exists, even if that too is beaten.

/// A configuration as the frontier sees it: its median time, that time's spread, its error.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Point {
    pub time: f64,
    pub spread: f64,
    pub error: f64,
}

impl Point {
    /// Whether `self` dominates `other` (the module's rule).
    pub fn dominates(&self, other: &Point) -> bool {
        let not_clearly_slower = self.time <= other.time + self.spread + other.spread;
        self.error <= other.error && not_clearly_slower && (self.error < other.error || self.time < other.time)
    }
}

/// For each point, whether no other point dominates it.
pub fn frontier(points: &[Point]) -> Vec<bool> {
    points.iter().map(|p| !points.iter().any(|q| q.dominates(p))).collect()
}

/// For each point, whether no other point of its group dominates it.
pub fn frontier_within<G: PartialEq>(points: &[Point], groups: &[G]) -> Vec<bool> {
    points.iter().zip(groups).map(|(p, g)| !points.iter().zip(groups).any(|(q, h)| h == g && q.dominates(p))).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn p(time: f64, spread: f64, error: f64) -> Point {
        Point { time, spread, error }
    }

    #[test]
    fn equal_times_keep_only_the_more_accurate() {
        assert_eq!(frontier(&[p(10.0, 0.0, 0.05), p(10.0, 0.0, 0.01)]), [false, true]);
    }

    #[test]
    fn a_time_within_noise_does_not_save_a_worse_point() {
        // The worse point is faster, but by less than both spreads (0.37 < 1.3).
        assert_eq!(frontier(&[p(13.50, 0.7, 0.070), p(13.87, 0.6, 0.016)]), [false, true]);
        // The stored default-scene run's case: HBAO separable k = 21 at 23.97 ms with 0.0117
        // beside VO separable-polar k = 11 at 24.31 ms with 0.0038.
        assert_eq!(frontier(&[p(23.97, 3.2, 0.0117), p(24.31, 0.6, 0.0038)]), [false, true]);
        // And one faster by more than both spreads stays: 1.5 > 1.3.
        assert_eq!(frontier(&[p(12.37, 0.7, 0.070), p(13.87, 0.6, 0.016)]), [true, true]);
    }

    #[test]
    fn the_issues_first_pair_is_dominated() {
        // The stored run's GTAO single-axis k = 5 at 14.96 ms with 0.070, beside VO single-axis
        // k = 5 at 13.87 ms with 0.016: slower within noise and less accurate.
        assert_eq!(frontier(&[p(14.96, 0.7, 0.070), p(13.87, 0.6, 0.016)]), [false, true]);
    }

    #[test]
    fn a_clearly_faster_but_worse_point_stays() {
        assert_eq!(frontier(&[p(10.0, 1.0, 0.05), p(20.0, 1.0, 0.01)]), [true, true]);
    }

    #[test]
    fn a_chain_of_clearly_separated_points_is_all_frontier() {
        let chain = [p(10.0, 1.0, 0.04), p(20.0, 1.0, 0.02), p(40.0, 1.0, 0.01), p(80.0, 1.0, 0.005)];
        assert_eq!(frontier(&chain), [true; 4]);
        // A slower, worse point beside the chain is dominated, and a copy of a point does not
        // dominate its twin (strictly better in neither).
        let mut more = chain.to_vec();
        more.extend([p(30.0, 1.0, 0.03), p(20.0, 1.0, 0.02)]);
        assert_eq!(frontier(&more), [true, true, true, true, false, true]);
    }

    #[test]
    fn within_a_group_only_the_group_counts() {
        let points = [p(10.0, 0.0, 0.05), p(10.0, 0.0, 0.01), p(12.0, 0.0, 0.03)];
        assert_eq!(frontier_within(&points, &["a", "b", "a"]), [true, true, true]);
        assert_eq!(frontier(&points), [false, true, false]);
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]

        /// Whatever the points, the frontier is a staircase: sorted by time, each next point is
        /// more accurate and clearly slower; and it is never empty.
        #[test]
        fn the_frontier_is_a_staircase(raw in proptest::collection::vec((1.0f64..100.0, 0.0f64..5.0, 0.001f64..0.1), 1..40)) {
            let points: Vec<Point> = raw.iter().map(|&(t, s, e)| p(t, s, e)).collect();
            let on = frontier(&points);
            let mut stairs: Vec<Point> = points.iter().zip(&on).filter(|(_, &o)| o).map(|(q, _)| *q).collect();
            prop_assert!(!stairs.is_empty());
            stairs.sort_by(|a, b| a.time.total_cmp(&b.time));
            for w in stairs.windows(2) {
                prop_assert!(w[1].error < w[0].error, "errors must fall: {:?}", w);
                prop_assert!(w[1].time > w[0].time + w[0].spread + w[1].spread, "neighbours must be clearly apart: {:?}", w);
            }
            // The most accurate point (the fastest of them) is always on it.
            let best = points.iter().enumerate().min_by(|a, b| a.1.error.total_cmp(&b.1.error).then(a.1.time.total_cmp(&b.1.time))).map(|(i, _)| i).unwrap();
            prop_assert!(on[best]);
        }
    }
}
