//! The minimum-jerk profile, the one the whole controller uses: the planner's transit, the
//! waypoint paths' strokes and the executor's point-to-point moves.
//!
//! Owns [`min_jerk`] (`s(τ) = 10τ³ − 15τ⁴ + 6τ⁵`, zero speed and acceleration at both ends;
//! Flash & Hogan 1985), its peaks ([`PEAK_SPEED`], [`PEAK_ACCELERATION`]) and
//! [`MinJerkMove`], a joint-space move sampled in closed form without allocating.
//!
//! Invariant: a [`MinJerkMove`]'s duration is the shortest for which every joint's peak
//! speed (`PEAK_SPEED d / T`) and peak acceleration (`PEAK_ACCELERATION d / T²`) stay within
//! its limits, and never below the move's minimum duration.

/// Peak of `s'(τ)`: a unit move of unit duration reaches this speed at `τ = 1/2`.
pub const PEAK_SPEED: f64 = 1.875;
/// Peak of `|s''(τ)|` (`10 / sqrt(3)`, at `τ = 1/2 ± sqrt(3)/6`).
pub const PEAK_ACCELERATION: f64 = 5.773_502_691_896_258;

/// The profile `10τ³ − 15τ⁴ + 6τ⁵`, clamped to `[0, 1]` (NaN reads 0).
pub fn min_jerk(tau: f64) -> f64 {
    let t = if tau.is_nan() {
        0.0
    } else {
        tau.clamp(0.0, 1.0)
    };
    t * t * t * (10.0 + t * (-15.0 + 6.0 * t))
}

/// The shortest duration of a minimum-jerk move over `distance` within the limits (both
/// > 0; non-positive limits count as tiny, so the move gets slow, never fast).
pub fn shortest_duration(distance: f64, max_velocity: f64, max_acceleration: f64) -> f64 {
    let d = distance.abs();
    let by_speed = PEAK_SPEED * d / max_velocity.max(1e-9);
    let by_acceleration = (PEAK_ACCELERATION * d / max_acceleration.max(1e-9)).sqrt();
    by_speed.max(by_acceleration)
}

/// A joint-space minimum-jerk move from `from` to `to` over `duration` seconds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MinJerkMove {
    /// Start joints, rad.
    pub from: [f64; 6],
    /// End joints, rad.
    pub to: [f64; 6],
    /// Duration, s.
    pub duration: f64,
}

impl MinJerkMove {
    /// The fastest move within each joint's speed and acceleration limit, lasting at least
    /// `min_duration` seconds.
    pub fn new(
        from: [f64; 6],
        to: [f64; 6],
        max_velocity: &[f64; 6],
        max_acceleration: &[f64; 6],
        min_duration: f64,
    ) -> MinJerkMove {
        let duration = from
            .iter()
            .zip(&to)
            .zip(max_velocity.iter().zip(max_acceleration))
            .map(|((a, b), (v, acc))| shortest_duration(b - a, *v, *acc))
            .fold(min_duration, f64::max);
        MinJerkMove { from, to, duration }
    }

    /// Joints at `t` seconds after the start (clamped to the ends).
    pub fn at(&self, t: f64) -> [f64; 6] {
        if t >= self.duration {
            return self.to;
        }
        let s = min_jerk(t / self.duration);
        let mut q = self.from;
        for (qi, (a, b)) in q.iter_mut().zip(self.from.iter().zip(&self.to)) {
            *qi = a + (b - a) * s;
        }
        q
    }

    /// True once `t` has reached the end.
    pub fn done(&self, t: f64) -> bool {
        t >= self.duration
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn profile_ends_and_peaks() {
        assert_eq!(
            (min_jerk(0.0), min_jerk(1.0), min_jerk(0.5)),
            (0.0, 1.0, 0.5)
        );
        assert_eq!(
            (min_jerk(-1.0), min_jerk(2.0), min_jerk(f64::NAN)),
            (0.0, 1.0, 0.0)
        );
        let h = 1e-6;
        let speed = (min_jerk(0.5 + h) - min_jerk(0.5 - h)) / (2.0 * h);
        assert!((speed - PEAK_SPEED).abs() < 1e-6);
        let x = 0.5 - 3f64.sqrt() / 6.0;
        let acc = (min_jerk(x + h) - 2.0 * min_jerk(x) + min_jerk(x - h)) / (h * h);
        assert!((acc - PEAK_ACCELERATION).abs() < 1e-3, "{acc}");
    }

    #[test]
    fn a_move_ends_exactly_and_respects_every_joints_limits() {
        let a = [0.0, -1.5, 1.5, -1.5, -1.5, 0.0];
        let b = [0.6, -1.4, 1.3, -1.5, -1.5, 0.2];
        let (v, acc) = ([0.8, 0.8, 0.8, 0.8, 0.8, 0.1], [2.0; 6]);
        let m = MinJerkMove::new(a, b, &v, &acc, 0.2);
        assert_eq!(m.at(0.0), a);
        assert_eq!(m.at(m.duration + 1.0), b);
        let dt = 0.002;
        let mut prev = m.at(0.0);
        let mut prev_v = [0.0; 6];
        let mut t = dt;
        while t <= m.duration + dt {
            let q = m.at(t);
            for j in 0..6 {
                let vj = (q[j] - prev[j]) / dt;
                assert!(vj.abs() <= v[j] + 1e-6, "joint {j} speed {vj} at {t}");
                assert!(((vj - prev_v[j]) / dt).abs() <= acc[j] + 1e-2, "acc at {t}");
                prev_v[j] = vj;
            }
            prev = q;
            t += dt;
        }
        // Joint 5 (0.2 rad at 0.1 rad/s) decides: 1.875 * 0.2 / 0.1 s.
        assert!((m.duration - 3.75).abs() < 1e-12);
        assert_eq!(MinJerkMove::new(a, a, &v, &acc, 0.2).duration, 0.2);
    }
}
