//! Time scaling of a joint path so velocity and acceleration stay in limits.
//!
//! Owns [`hermite_tangents`] and [`scale_to_limits`]. A part (transit or
//! primitive) keeps its nominal (human) timing profile and is slowed
//! uniformly by the smallest factor `k ≥ 1` that satisfies the limits:
//! uniform scaling `t → k t` divides every tangent by `k`, hence velocity by
//! `k` and acceleration by `k²`, exactly. Invariants: parts start and end at
//! rest (zero tangents), so parts scale independently; the factor is computed
//! from the exact maxima of the cubic Hermite interpolant (not from samples),
//! so the interpolant — and every 500 Hz sample of it — respects the limits.

use super::trajectory::segment_bounds;

/// Finite-difference tangents with zero velocity at both ends.
pub fn hermite_tangents(times: &[f64], q: &[[f64; 6]], out: &mut Vec<[f64; 6]>) {
    out.clear();
    let n = times.len().min(q.len());
    for i in 0..n {
        let mut m = [0.0; 6];
        if i > 0 && i + 1 < n {
            if let (Some(&ta), Some(&tb), Some(&tc), Some(qa), Some(qb), Some(qc)) = (
                times.get(i - 1),
                times.get(i),
                times.get(i + 1),
                q.get(i - 1),
                q.get(i),
                q.get(i + 1),
            ) {
                for j in 0..6 {
                    m[j] = 0.5 * ((qb[j] - qa[j]) / (tb - ta) + (qc[j] - qb[j]) / (tc - tb));
                }
            }
        }
        out.push(m);
    }
}

/// Result of [`scale_to_limits`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeScale {
    /// Slow-down factor applied (`≥ 1`).
    pub factor: f64,
    /// Peak |q̇| / limit of the part before scaling (worst joint).
    pub velocity_ratio: f64,
    /// Peak |q̈| / limit of the part before scaling (worst joint).
    pub acceleration_ratio: f64,
}

/// Slow a part down uniformly until it satisfies the limits.
///
/// `times` are rescaled in place (`t → t₀ + k (t − t₀)`), `tangents` divided by `k`.
pub fn scale_to_limits(
    times: &mut [f64],
    q: &[[f64; 6]],
    tangents: &mut [[f64; 6]],
    max_velocity: &[f64; 6],
    max_acceleration: &[f64; 6],
) -> TimeScale {
    let mut ratio_v: f64 = 0.0;
    let mut ratio_a: f64 = 0.0;
    for i in 1..times.len().min(q.len()).min(tangents.len()) {
        let (Some(t0), Some(t1), Some(p0), Some(p1), Some(m0), Some(m1)) = (
            times.get(i - 1),
            times.get(i),
            q.get(i - 1),
            q.get(i),
            tangents.get(i - 1),
            tangents.get(i),
        ) else {
            continue;
        };
        let h = t1 - t0;
        for j in 0..6 {
            let (v, a) = segment_bounds(p0[j], p1[j], m0[j], m1[j], h);
            ratio_v = ratio_v.max(v / max_velocity[j]);
            ratio_a = ratio_a.max(a / max_acceleration[j]);
        }
    }
    // A hair of margin so rounding never lands a bound just above the limit.
    let k = 1.0f64.max(ratio_v.max(ratio_a.sqrt()) * (1.0 + 1e-9));
    if k > 1.0 {
        let t0 = times.first().copied().unwrap_or(0.0);
        for t in times.iter_mut() {
            *t = t0 + k * (*t - t0);
        }
        for m in tangents.iter_mut().flatten() {
            *m /= k;
        }
    }
    TimeScale {
        factor: k,
        velocity_ratio: ratio_v,
        acceleration_ratio: ratio_a,
    }
}
