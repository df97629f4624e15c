//! [`ViaMove`]: a joint-space move through up to [`MAX_VIA_POINTS`] via points under one
//! minimum-jerk profile: it starts and ends at rest and never stops in between. The path is
//! the C¹ cubic (Catmull-Rom) spline through the points, so a planner that solves the points
//! along a Cartesian path (the executor's lift and carry: a level dish stays level) gets a
//! joint path that follows it; two points give the straight [`MinJerkMove`].
//!
//! Built off the real-time thread ([`ViaMove::new`] samples the path to find its duration);
//! sampled in closed form ([`ViaMove::at`]) without allocating or panicking.
//!
//! Invariants: a move holds 2..=[`MAX_VIA_POINTS`] finite points; it starts exactly at the
//! first and ends exactly at the last; its duration is the shortest (at least the minimum
//! asked) for which every joint's peak speed and acceleration, sampled at
//! [`DURATION_SAMPLES`] points and given [`DURATION_MARGIN`], stay within its limits.

use crate::min_jerk::{min_jerk, MinJerkMove};

/// Most via points a move holds (both ends included).
pub const MAX_VIA_POINTS: usize = 24;
/// Samples of the path [`ViaMove::new`] takes to find its peaks.
pub const DURATION_SAMPLES: usize = 600;
/// Factor on the sampled duration (a peak between samples stays within the limits).
pub const DURATION_MARGIN: f64 = 1.03;

/// Why a [`ViaMove`] could not be built.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum ViaMoveBuildError {
    /// Fewer than two points, or more than [`MAX_VIA_POINTS`].
    #[error("a via move takes 2..={max} points, not {count}")]
    PointCount {
        /// Points given.
        count: usize,
        /// The most allowed.
        max: usize,
    },
    /// A joint value is NaN or infinite.
    #[error("via point {point}, joint {joint} is {value} (not finite)")]
    NotFinite {
        /// Which point.
        point: usize,
        /// Which joint.
        joint: usize,
        /// The value.
        value: f64,
    },
}

/// A joint-space minimum-jerk move through via points (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ViaMove {
    points: [[f64; 6]; MAX_VIA_POINTS],
    len: usize,
    duration: f64,
}

impl ViaMove {
    /// The fastest move through `points` within each joint's speed and acceleration limit,
    /// lasting at least `min_duration` seconds.
    pub fn new(
        points: &[[f64; 6]],
        max_velocity: &[f64; 6],
        max_acceleration: &[f64; 6],
        min_duration: f64,
    ) -> Result<ViaMove, ViaMoveBuildError> {
        let mut stored = [[0.0; 6]; MAX_VIA_POINTS];
        if points.len() < 2 || points.len() > MAX_VIA_POINTS {
            return Err(ViaMoveBuildError::PointCount {
                count: points.len(),
                max: MAX_VIA_POINTS,
            });
        }
        for (i, (slot, p)) in stored.iter_mut().zip(points).enumerate() {
            if let Some(j) = p.iter().position(|v| !v.is_finite()) {
                let value = p.get(j).copied().unwrap_or(f64::NAN);
                return Err(ViaMoveBuildError::NotFinite {
                    point: i,
                    joint: j,
                    value,
                });
            }
            *slot = *p;
        }
        let mut m = ViaMove {
            points: stored,
            len: points.len(),
            duration: 1.0,
        };
        m.duration = m.shortest_duration(max_velocity, max_acceleration, min_duration);
        Ok(m)
    }

    /// The straight move `m` (its two ends, its duration).
    pub fn straight(m: &MinJerkMove) -> ViaMove {
        let mut points = [m.to; MAX_VIA_POINTS];
        points[0] = m.from;
        ViaMove {
            points,
            len: 2,
            duration: m.duration,
        }
    }

    /// Duration, s.
    pub fn duration(&self) -> f64 {
        self.duration
    }

    /// The via points, both ends included.
    pub fn points(&self) -> &[[f64; 6]] {
        self.points.get(..self.len).unwrap_or(&[])
    }

    /// Where the move starts.
    pub fn start(&self) -> [f64; 6] {
        self.points[0]
    }

    /// Where the move ends.
    pub fn end(&self) -> [f64; 6] {
        self.point(self.len.saturating_sub(1))
    }

    /// True once `t` has reached the end.
    pub fn done(&self, t: f64) -> bool {
        t >= self.duration
    }

    /// Joints at `t` seconds after the start (clamped to the ends; NaN reads the start).
    pub fn at(&self, t: f64) -> [f64; 6] {
        if t >= self.duration {
            return self.end();
        }
        let u = self.segments() as f64 * min_jerk(t / self.duration);
        self.path(u).0
    }

    fn segments(&self) -> usize {
        self.len.saturating_sub(1).max(1)
    }

    fn point(&self, i: usize) -> [f64; 6] {
        self.points.get(i).copied().unwrap_or(self.points[0])
    }

    /// The spline's tangent at point `i` (per unit of the path parameter).
    fn tangent(&self, i: usize) -> [f64; 6] {
        let last = self.len.saturating_sub(1);
        let (a, b, scale) = match i {
            0 => (0, 1, 1.0),
            _ if i >= last => (last.saturating_sub(1), last, 1.0),
            _ => (i - 1, i + 1, 0.5),
        };
        let (pa, pb) = (self.point(a), self.point(b));
        let mut m = [0.0; 6];
        for (mj, (x, y)) in m.iter_mut().zip(pa.iter().zip(&pb)) {
            *mj = (y - x) * scale;
        }
        m
    }

    /// Position, first and second derivative (per path parameter) at `u` in `[0, segments]`.
    fn path(&self, u: f64) -> ([f64; 6], [f64; 6], [f64; 6]) {
        let n = self.segments();
        let u = if u.is_nan() {
            0.0
        } else {
            u.clamp(0.0, n as f64)
        };
        let i = (u.floor() as usize).min(n - 1);
        let s = u - i as f64;
        let (p0, p1) = (self.point(i), self.point(i + 1));
        let (m0, m1) = (self.tangent(i), self.tangent(i + 1));
        let (s2, s3) = (s * s, s * s * s);
        let h = [
            2.0 * s3 - 3.0 * s2 + 1.0,
            s3 - 2.0 * s2 + s,
            -2.0 * s3 + 3.0 * s2,
            s3 - s2,
        ];
        let dh = [
            6.0 * s2 - 6.0 * s,
            3.0 * s2 - 4.0 * s + 1.0,
            -6.0 * s2 + 6.0 * s,
            3.0 * s2 - 2.0 * s,
        ];
        let ddh = [
            12.0 * s - 6.0,
            6.0 * s - 4.0,
            -12.0 * s + 6.0,
            6.0 * s - 2.0,
        ];
        let mut out = ([0.0; 6], [0.0; 6], [0.0; 6]);
        for j in 0..6 {
            let c = [p0[j], m0[j], p1[j], m1[j]];
            let dot = |w: &[f64; 4]| w.iter().zip(&c).map(|(a, b)| a * b).sum::<f64>();
            out.0[j] = dot(&h);
            out.1[j] = dot(&dh);
            out.2[j] = dot(&ddh);
        }
        out
    }

    /// Peak speed and acceleration of each joint over the move at duration 1 s.
    fn unit_peaks(&self) -> ([f64; 6], [f64; 6]) {
        let n = self.segments() as f64;
        let (mut v, mut a) = ([0.0f64; 6], [0.0f64; 6]);
        for k in 0..=DURATION_SAMPLES {
            let tau = k as f64 / DURATION_SAMPLES as f64;
            let (s, ds, dds) = min_jerk_derivatives(tau);
            let (_, dq, ddq) = self.path(n * s);
            for j in 0..6 {
                let vel = dq[j] * n * ds;
                let acc = ddq[j] * (n * ds) * (n * ds) + dq[j] * n * dds;
                v[j] = v[j].max(vel.abs());
                a[j] = a[j].max(acc.abs());
            }
        }
        (v, a)
    }

    fn shortest_duration(&self, max_v: &[f64; 6], max_a: &[f64; 6], min_duration: f64) -> f64 {
        let (v, a) = self.unit_peaks();
        let mut t = min_duration.max(1e-3);
        for j in 0..6 {
            let by_speed = v[j] / max_v[j].max(1e-9);
            let by_acceleration = (a[j] / max_a[j].max(1e-9)).sqrt();
            t = t
                .max(by_speed * DURATION_MARGIN)
                .max(by_acceleration * DURATION_MARGIN);
        }
        t
    }
}

/// `s(τ)`, `s'(τ)`, `s''(τ)` of the minimum-jerk profile.
fn min_jerk_derivatives(tau: f64) -> (f64, f64, f64) {
    let t = tau.clamp(0.0, 1.0);
    let (t2, t3) = (t * t, t * t * t);
    let ds = 30.0 * t2 - 60.0 * t3 + 30.0 * t2 * t2;
    let dds = 60.0 * t - 180.0 * t2 + 120.0 * t3;
    (min_jerk(t), ds, dds)
}

#[cfg(test)]
mod tests {
    use super::*;

    const V: [f64; 6] = [0.8; 6];
    const A: [f64; 6] = [0.7; 6];

    fn peaks(m: &ViaMove) -> ([f64; 6], [f64; 6]) {
        let dt = 0.002;
        let (mut v, mut a) = ([0.0f64; 6], [0.0f64; 6]);
        let mut prev = m.at(0.0);
        let mut prev_v = [0.0; 6];
        let mut t = dt;
        while t <= m.duration() + dt {
            let q = m.at(t);
            for j in 0..6 {
                let vel = (q[j] - prev[j]) / dt;
                v[j] = v[j].max(vel.abs());
                a[j] = a[j].max(((vel - prev_v[j]) / dt).abs());
                prev_v[j] = vel;
            }
            prev = q;
            t += dt;
        }
        (v, a)
    }

    #[test]
    fn two_points_make_the_straight_min_jerk_move() {
        let a = [0.0, -1.5, 1.5, -1.5, -1.5, 0.0];
        let b = [0.6, -1.4, 1.3, -1.5, -1.5, 0.2];
        let straight = MinJerkMove::new(a, b, &V, &A, 0.2);
        let via = ViaMove::new(&[a, b], &V, &A, 0.2).unwrap();
        let rel = (via.duration() - straight.duration).abs() / straight.duration;
        assert!(rel < 0.04, "{} vs {}", via.duration(), straight.duration);
        for k in 0..=10 {
            let f = k as f64 / 10.0;
            let (p, q) = (
                via.at(f * via.duration()),
                straight.at(f * straight.duration),
            );
            for j in 0..6 {
                assert!((p[j] - q[j]).abs() < 1e-9, "{k} {j}");
            }
        }
        assert_eq!(ViaMove::straight(&straight).at(straight.duration), b);
    }

    #[test]
    fn a_via_move_passes_its_points_ends_exactly_and_keeps_the_limits() {
        let pts: Vec<[f64; 6]> = (0..9)
            .map(|k| {
                let s = k as f64 / 8.0;
                let th = s * 2.0;
                [th.sin(), -1.5 + 0.3 * th.cos(), 1.2 * s, 0.0, -0.4 * s, 0.1]
            })
            .collect();
        let m = ViaMove::new(&pts, &V, &A, 0.2).unwrap();
        assert_eq!(m.at(0.0), pts[0]);
        assert_eq!(m.at(-1.0), pts[0]);
        assert_eq!(m.at(m.duration() + 1.0), pts[8]);
        assert_eq!(m.at(f64::NAN), pts[0]);
        // Each interior point is on the path (where the profile reaches its parameter).
        for (k, p) in pts.iter().enumerate() {
            let u = k as f64;
            let (q, _, _) = m.path(u);
            assert!(
                q.iter().zip(p).all(|(a, b)| (a - b).abs() < 1e-12),
                "point {k}"
            );
        }
        let (v, a) = peaks(&m);
        for j in 0..6 {
            assert!(v[j] <= V[j] * 1.001, "joint {j} speed {}", v[j]);
            assert!(a[j] <= A[j] * 1.01, "joint {j} acceleration {}", a[j]);
        }
        // Tight: some joint comes near its limit.
        assert!(
            v.iter().zip(&V).any(|(x, l)| *x > 0.8 * l)
                || a.iter().zip(&A).any(|(x, l)| *x > 0.8 * l)
        );
    }

    #[test]
    fn bad_points_are_refused_with_what_was_wrong() {
        let p = [0.0; 6];
        assert_eq!(
            ViaMove::new(&[p], &V, &A, 0.2),
            Err(ViaMoveBuildError::PointCount {
                count: 1,
                max: MAX_VIA_POINTS
            })
        );
        let many = [p; MAX_VIA_POINTS + 1];
        assert!(matches!(
            ViaMove::new(&many, &V, &A, 0.2),
            Err(ViaMoveBuildError::PointCount { count: 25, .. })
        ));
        let mut bad = [p; 3];
        bad[1][4] = f64::INFINITY;
        let e = ViaMove::new(&bad, &V, &A, 0.2).unwrap_err();
        assert_eq!(e.to_string(), "via point 1, joint 4 is inf (not finite)");
    }
}
