//! Joint-space minimum-jerk point-to-point moves (to the observation, lift and bite-transfer
//! poses): closed form, no allocation, zero speed and acceleration at both ends.
//!
//! Invariant: the duration is chosen so that the peak joint speed (`1.875 d / T`) and peak
//! acceleration (`5.7735 d / T^2`) of the largest joint distance `d` stay within the limits.

/// Peak speed of a unit minimum-jerk move of unit duration.
const PEAK_SPEED: f64 = 1.875;
/// Peak acceleration of a unit minimum-jerk move of unit duration (`10 / sqrt(3)`).
const PEAK_ACCELERATION: f64 = 5.773_502_691_896_258;
/// Shortest move, s (keeps tiny moves gentle).
const MIN_DURATION: f64 = 0.2;

/// A move from `from` to `to` over `duration` seconds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointMove {
    /// Start joints, rad.
    pub from: [f64; 6],
    /// End joints, rad.
    pub to: [f64; 6],
    /// Duration, s.
    pub duration: f64,
}

impl PointMove {
    /// The fastest minimum-jerk move within `max_velocity` and `max_acceleration` (both > 0).
    pub fn new(from: [f64; 6], to: [f64; 6], max_velocity: f64, max_acceleration: f64) -> Self {
        let d = from
            .iter()
            .zip(&to)
            .map(|(a, b)| (b - a).abs())
            .fold(0.0, f64::max);
        let by_speed = PEAK_SPEED * d / max_velocity.max(1e-9);
        let by_acceleration = (PEAK_ACCELERATION * d / max_acceleration.max(1e-9)).sqrt();
        PointMove {
            from,
            to,
            duration: by_speed.max(by_acceleration).max(MIN_DURATION),
        }
    }

    /// Joints at `t` seconds after the start (clamped to the ends).
    pub fn at(&self, t: f64) -> [f64; 6] {
        let s = if t.is_nan() || t <= 0.0 {
            0.0
        } else if t >= self.duration {
            1.0
        } else {
            let x = t / self.duration;
            x * x * x * (10.0 - 15.0 * x + 6.0 * x * x)
        };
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
    fn ends_exactly_and_respects_limits() {
        let a = [0.0, -1.5, 1.5, -1.5, -1.5, 0.0];
        let b = [0.6, -1.4, 1.3, -1.5, -1.5, 0.2];
        let m = PointMove::new(a, b, 0.8, 2.0);
        assert_eq!(m.at(0.0), a);
        assert_eq!(m.at(m.duration + 1.0), b);
        let dt = 0.002;
        let mut prev = m.at(0.0);
        let mut prev_v = [0.0; 6];
        let mut t = dt;
        while t <= m.duration + dt {
            let q = m.at(t);
            for j in 0..6 {
                let v = (q[j] - prev[j]) / dt;
                assert!(v.abs() <= 0.8 + 1e-6, "speed {v} at {t}");
                assert!(((v - prev_v[j]) / dt).abs() <= 2.0 + 1e-2, "acc at {t}");
                prev_v[j] = v;
            }
            prev = q;
            t += dt;
        }
    }
}
