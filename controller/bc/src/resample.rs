//! Time alignment of demonstrations: trim the rest, resample on normalised time.
//!
//! Owns [`trim_rest`] and [`resample_normalised`]. Invariants: the output has
//! exactly `n ≥ 2` samples, the first and last equal the (trimmed) input's
//! first and last, and sample `k` is the linear interpolation at normalised
//! time `k / (n − 1)`.
//!
//! # Why normalised time suffices (and when DTW would be needed)
//!
//! Kinesthetic demonstrations of one family are the same sequence of phases
//! (approach, descend, stroke, lift) performed at different overall speeds.
//! Once the motionless head and tail of a recording are trimmed, a global
//! speed change is removed exactly by normalising time, and what is left is a
//! mild, smooth phase drift between demos. The geometric median tolerates
//! that drift: a drifted demo is simply a point a little further from the
//! centre, and the median is robust to the few demos that drift most (unlike
//! the mean, which blurs them in). The generator's timing variation (global
//! scale, ±15 % per phase) stays within this regime; the fitted median
//! reproduces the phases crisply (see the plots from `plot_demos`).
//!
//! Dynamic time warping would be needed if demonstrations paused mid-motion
//! for varying lengths, or if phase durations varied by much more than ±30 %
//! (e.g. a hesitant push lasting twice as long in some demos): then equal
//! normalised times would pair different phases and the median would cut
//! corners. DTW also needs a reference and makes the fit non-convex, so it is
//! not used while the data stay in the regime above.

/// Range of samples left after dropping the motionless head and tail.
///
/// A sample is "moving" when its joint speed (Euclidean, rad/s, over a
/// `window`-sample difference) exceeds `max(min_speed, fraction · peak)`.
/// Returns the whole range when nothing qualifies or fewer than 2 samples
/// would remain.
pub fn trim_rest(
    times: &[f64],
    joints: &[[f64; 6]],
    window: usize,
    min_speed: f64,
    fraction: f64,
) -> std::ops::Range<usize> {
    let n = times.len().min(joints.len());
    let window = window.max(1);
    if n <= window + 1 {
        return 0..n;
    }
    let speed = |i: usize| -> f64 {
        let (a, b) = (
            i.saturating_sub(window / 2),
            (i + window.div_ceil(2)).min(n - 1),
        );
        let (Some(ta), Some(tb), Some(qa), Some(qb)) =
            (times.get(a), times.get(b), joints.get(a), joints.get(b))
        else {
            return 0.0;
        };
        let dt = tb - ta;
        if dt <= 0.0 {
            return 0.0;
        }
        qa.iter()
            .zip(qb)
            .map(|(x, y)| (y - x) * (y - x))
            .sum::<f64>()
            .sqrt()
            / dt
    };
    let peak = (0..n).map(speed).fold(0.0, f64::max);
    let threshold = min_speed.max(fraction * peak);
    let first = (0..n).find(|&i| speed(i) > threshold);
    let last = (0..n).rev().find(|&i| speed(i) > threshold);
    match (first, last) {
        (Some(a), Some(b)) if b > a => a..b + 1,
        _ => 0..n,
    }
}

/// Resample `joints` (at `times`) to `n` samples on normalised time.
///
/// `times` must be strictly increasing with at least 2 entries and as many
/// entries as `joints` (the [`crate::Demonstration`] invariants); otherwise
/// the result repeats the first sample.
pub fn resample_normalised(times: &[f64], joints: &[[f64; 6]], n: usize) -> Vec<[f64; 6]> {
    let n = n.max(2);
    let m = times.len().min(joints.len());
    let (Some(&t0), Some(&t1)) = (times.first(), times.get(m.wrapping_sub(1))) else {
        return vec![[0.0; 6]; n];
    };
    let span = t1 - t0;
    let mut out = Vec::with_capacity(n);
    let mut seg = 0usize;
    for k in 0..n {
        let t = t0 + span * k as f64 / (n - 1) as f64;
        while seg + 2 < m && times.get(seg + 1).is_some_and(|&ts| ts < t) {
            seg += 1;
        }
        let (Some(&ta), Some(&tb), Some(qa), Some(qb)) = (
            times.get(seg),
            times.get(seg + 1),
            joints.get(seg),
            joints.get(seg + 1),
        ) else {
            out.push(joints.first().copied().unwrap_or([0.0; 6]));
            continue;
        };
        let u = if tb > ta {
            ((t - ta) / (tb - ta)).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let mut q = [0.0; 6];
        for ((o, a), b) in q.iter_mut().zip(qa).zip(qb) {
            *o = a + (b - a) * u;
        }
        out.push(q);
    }
    out
}
