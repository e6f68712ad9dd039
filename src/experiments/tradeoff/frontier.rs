//! The Pareto frontier of accuracy against time, with the noise of both taken into account: at
//! a given time budget, which configurations are worth running.
//!
//! Both coordinates are noisy. A time is the median of repeated frames, its spread `s` their
//! median absolute deviation; an error is one frame's, its spread `d` the median absolute
//! deviation of the same error over the pattern turned to other frames (the tradeoff's
//! `error_frames`): the same configuration, another draw of its interleaved pattern. Two values
//! closer than the sum of their spreads cannot be told apart, and the frontier is built in two
//! steps, one for each kind of noise.
//!
//! **Times within noise: the more accurate wins.** `j` dominates `i` when `j` is at least as
//! accurate and not clearly slower,
//!
//! ```text
//!     e_j ≤ e_i   and   t_j ≤ t_i + s_i + s_j
//! ```
//!
//! and strictly better in one of the two (`e_j < e_i` or `t_j < t_i`). The points nothing
//! dominates, sorted by time, have strictly falling errors (a point slower than one of them and no
//! more accurate is dominated by it), and two neighbours among them are clearly apart in time
//! (otherwise the more accurate would dominate the other): a staircase. The one exception is a
//! tie: two points of exactly the same time and error dominate neither the other, and both stay.
//!
//! **Errors within noise: the faster wins.** Walking that staircase from its fastest step, a
//! step is kept only when it is clearly more accurate than the last step kept,
//!
//! ```text
//!     e_j < e_last − (d_last + d_j)
//! ```
//!
//! for a slower configuration whose error is within noise of a faster one buys nothing for its
//! time. What is kept is the frontier: sorted by time, each step clearly slower and clearly more
//! accurate than the one before it. With no error spread (`d = 0`) the second step keeps every
//! point of the first.
//!
//! Neither relation is transitive: `k` can dominate `j`, which dominates `i`, while `i` is
//! clearly faster than `k`. Such an `i` is off the frontier, although no frontier point
//! dominates it: something as good within noise exists, even if that too is beaten. The two
//! steps are not merged into one symmetric rule because that one can leave nothing: three
//! points can each be beaten by the next within one noise or the other, round a cycle.

/// A configuration as the frontier sees it: its median time and that time's spread, its error
/// and that error's spread.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Point {
    pub time: f64,
    pub spread: f64,
    pub error: f64,
    pub error_spread: f64,
}

impl Point {
    /// Whether `self` dominates `other` within the time's noise (the module's first step).
    pub fn dominates(&self, other: &Point) -> bool {
        let not_clearly_slower = self.time <= other.time + self.spread + other.spread;
        self.error <= other.error && not_clearly_slower && (self.error < other.error || self.time < other.time)
    }

    /// Whether `self` is more accurate than `other` by more than both errors' spreads.
    pub fn clearly_more_accurate_than(&self, other: &Point) -> bool {
        self.error < other.error - (self.error_spread + other.error_spread)
    }
}

/// For each point, whether it is on the frontier (the module's two steps).
pub fn frontier(points: &[Point]) -> Vec<bool> {
    let undominated: Vec<usize> = (0..points.len()).filter(|&i| !points.iter().any(|q| q.dominates(&points[i]))).collect();
    let mut by_time = undominated;
    by_time.sort_by(|&a, &b| points[a].time.total_cmp(&points[b].time).then(points[b].error.total_cmp(&points[a].error)));
    let mut on = vec![false; points.len()];
    let mut last: Option<usize> = None;
    for i in by_time {
        // Exact ties (same time, same error) stand together, as in the first step.
        let tied = last.is_some_and(|l| points[l].time == points[i].time && points[l].error == points[i].error);
        if last.is_none_or(|l| tied || points[i].clearly_more_accurate_than(&points[l])) {
            on[i] = true;
            last = Some(i);
        }
    }
    on
}

/// For each point, whether it is on the frontier of its group's points.
pub fn frontier_within<G: PartialEq>(points: &[Point], groups: &[G]) -> Vec<bool> {
    let mut on = vec![false; points.len()];
    for (i, g) in groups.iter().enumerate() {
        // Each group once, at its first point.
        if groups[..i].contains(g) {
            continue;
        }
        let members: Vec<usize> = (0..points.len()).filter(|&j| groups[j] == *g).collect();
        let member_points: Vec<Point> = members.iter().map(|&j| points[j]).collect();
        for (&j, o) in members.iter().zip(frontier(&member_points)) {
            on[j] = o;
        }
    }
    on
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// A point whose error has no spread: the time's noise alone.
    fn p(time: f64, spread: f64, error: f64) -> Point {
        Point { time, spread, error, error_spread: 0.0 }
    }

    fn noisy(time: f64, spread: f64, error: f64, error_spread: f64) -> Point {
        Point { time, spread, error, error_spread }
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

    #[test]
    fn an_error_within_noise_does_not_save_a_slower_point() {
        // The stored default-scene run's VO cross-polar k = 5 (18.36 ± 1.85 ms, 0.015110) beside
        // a configuration clearly slower (24.5 ± 1.0 ms) and "more accurate" by 5e-6: with the
        // error's noise the slower drops off; compared exactly, both stand.
        let pair = |d| [noisy(18.36, 1.85, 0.015110, d), noisy(24.5, 1.0, 0.015105, d)];
        assert_eq!(frontier(&pair(1e-4)), [true, false]);
        assert_eq!(frontier(&pair(0.0)), [true, true]);
    }

    #[test]
    fn errors_clearly_apart_keep_both_points() {
        // 0.010 apart against spreads summing to 0.002.
        assert_eq!(frontier(&[noisy(10.0, 1.0, 0.020, 0.001), noisy(20.0, 1.0, 0.010, 0.001)]), [true, true]);
        // Apart by just more than both spreads (0.0021 > 0.002), and by just less (0.0019).
        assert_eq!(frontier(&[noisy(10.0, 1.0, 0.0121, 0.001), noisy(20.0, 1.0, 0.0100, 0.001)]), [true, true]);
        assert_eq!(frontier(&[noisy(10.0, 1.0, 0.0119, 0.001), noisy(20.0, 1.0, 0.0100, 0.001)]), [true, false]);
    }

    #[test]
    fn a_step_is_weighed_against_the_last_step_kept() {
        // The second is within noise of the first (0.003 < 0.004) and drops off; the third is
        // within noise of the second (0.0015 < 0.0021) but clearly better than the first
        // (0.0045 > 0.0021), which is what a budget that affords it would otherwise run.
        let chain = [noisy(10.0, 1.0, 0.0200, 0.002), noisy(20.0, 1.0, 0.0170, 0.002), noisy(30.0, 1.0, 0.0155, 0.0001)];
        assert_eq!(frontier(&chain), [true, false, true]);
    }

    #[test]
    fn the_errors_noise_counts_within_a_group_too() {
        let points = [noisy(10.0, 0.0, 0.0150, 0.001), noisy(20.0, 0.0, 0.0149, 0.001), noisy(15.0, 0.0, 0.0100, 0.0)];
        assert_eq!(frontier_within(&points, &["a", "a", "b"]), [true, false, true]);
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]

        /// Whatever the points, the frontier is a staircase: sorted by time, each next point is
        /// clearly more accurate and clearly slower; it is never empty; the fastest of the points
        /// the time's noise leaves is on it, and each other one left off has a faster frontier
        /// point within both errors' spreads.
        #[test]
        fn the_frontier_is_a_staircase(raw in proptest::collection::vec((1.0f64..100.0, 0.0f64..5.0, 0.001f64..0.1, 0.0f64..0.01), 1..40)) {
            let points: Vec<Point> = raw.iter().map(|&(t, s, e, d)| noisy(t, s, e, d)).collect();
            let on = frontier(&points);
            let mut stairs: Vec<Point> = points.iter().zip(&on).filter(|(_, &o)| o).map(|(q, _)| *q).collect();
            prop_assert!(!stairs.is_empty());
            stairs.sort_by(|a, b| a.time.total_cmp(&b.time));
            for w in stairs.windows(2) {
                prop_assert!(w[1].error < w[0].error - (w[0].error_spread + w[1].error_spread), "errors must fall by more than both spreads: {:?}", w);
                prop_assert!(w[1].time > w[0].time + w[0].spread + w[1].spread, "neighbours must be clearly apart: {:?}", w);
            }
            let undominated: Vec<usize> = (0..points.len()).filter(|&i| !points.iter().any(|q| q.dominates(&points[i]))).collect();
            let fastest = undominated.iter().copied().min_by(|&a, &b| points[a].time.total_cmp(&points[b].time)).unwrap();
            prop_assert!(on[fastest]);
            for &i in undominated.iter().filter(|&&i| !on[i]) {
                let o = &points[i];
                prop_assert!(
                    stairs.iter().any(|f| f.time < o.time && o.error >= f.error - (f.error_spread + o.error_spread)),
                    "{:?} is off with nothing faster as accurate within noise", o
                );
            }
        }

        /// With no error spread the second step keeps everything the first does, and the most
        /// accurate point (the fastest of them) is on the frontier.
        #[test]
        fn without_error_noise_the_time_rule_alone_decides(raw in proptest::collection::vec((1.0f64..100.0, 0.0f64..5.0, 0.001f64..0.1), 1..40)) {
            let points: Vec<Point> = raw.iter().map(|&(t, s, e)| p(t, s, e)).collect();
            let on = frontier(&points);
            for (i, o) in on.iter().enumerate() {
                prop_assert_eq!(*o, !points.iter().any(|q| q.dominates(&points[i])));
            }
            let best = points.iter().enumerate().min_by(|a, b| a.1.error.total_cmp(&b.1.error).then(a.1.time.total_cmp(&b.1.time))).map(|(i, _)| i).unwrap();
            prop_assert!(on[best]);
        }
    }
}
