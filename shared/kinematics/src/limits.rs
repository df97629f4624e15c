//! Joint limits, the target check every streamed target passes, and angle wrapping.
//!
//! Owns [`JointLimits`] (the one joint-limit type: position range, speed and acceleration of
//! each joint, used by the kinematics, the planner, the safety filter and the simulated arm),
//! [`JointLimits::check_target`] with its [`JointViolation`], and [`wrap_nearest`].
//! Invariants: a joint angle and the same angle plus any multiple of `2π` are the same arm
//! posture; of those we pick the representative nearest to a reference angle that lies
//! inside the limits (UR5e: ±2π on every joint). A target passes the check only if it is
//! finite, inside the position range, and the speed and acceleration it implies after the
//! previous target one period earlier are within the limits (with [`SLACK`] for round-off).

use std::f64::consts::{PI, TAU};

/// Relative slack on the speed and acceleration limits for floating-point round-off.
pub const SLACK: f64 = 1e-6;

/// Per-joint limits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointLimits {
    /// Lower position bounds, rad.
    pub lower: [f64; 6],
    /// Upper position bounds, rad.
    pub upper: [f64; 6],
    /// Speed limits, rad/s.
    pub max_velocity: [f64; 6],
    /// Acceleration limits, rad/s² (`f64::INFINITY`: not checked).
    pub max_acceleration: [f64; 6],
}

/// The first limit a target breaks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum JointViolation {
    /// A joint value is NaN or infinite.
    NotFinite {
        /// Joint.
        joint: usize,
    },
    /// A joint is outside its position range.
    Position {
        /// Joint.
        joint: usize,
        /// The target, rad.
        value: f64,
    },
    /// A joint would move faster than its limit.
    Velocity {
        /// Joint.
        joint: usize,
        /// The speed it would need, rad/s.
        value: f64,
    },
    /// A joint would accelerate harder than its limit.
    Acceleration {
        /// Joint.
        joint: usize,
        /// The acceleration it would need, rad/s².
        value: f64,
    },
}

impl std::fmt::Display for JointViolation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            JointViolation::NotFinite { joint } => write!(f, "joint {joint} target is not finite"),
            JointViolation::Position { joint, value } => {
                write!(f, "joint {joint} target {value:.4} rad is beyond its range")
            }
            JointViolation::Velocity { joint, value } => {
                write!(
                    f,
                    "joint {joint} target needs {value:.3} rad/s, above the limit"
                )
            }
            JointViolation::Acceleration { joint, value } => {
                write!(
                    f,
                    "joint {joint} target needs {value:.1} rad/s², above the limit"
                )
            }
        }
    }
}

impl JointLimits {
    /// The UR5e's: every joint ±360° and 180°/s (data sheet); the acceleration bound is the
    /// simulator's modelling choice, 40 rad/s² (UR publishes none).
    pub const UR5E: JointLimits = JointLimits {
        lower: [-TAU; 6],
        upper: [TAU; 6],
        max_velocity: [PI; 6],
        max_acceleration: [40.0; 6],
    };

    /// The same limits on every joint: `±position`, `velocity`, `acceleration`.
    pub const fn symmetric(position: f64, velocity: f64, acceleration: f64) -> JointLimits {
        JointLimits {
            lower: [-position; 6],
            upper: [position; 6],
            max_velocity: [velocity; 6],
            max_acceleration: [acceleration; 6],
        }
    }

    /// Whether every joint of `q` is inside the position limits (inclusive).
    pub fn contains(&self, q: &[f64; 6]) -> bool {
        self.first_violation(q).is_none()
    }

    /// The first joint outside the position limits, if any.
    pub fn first_violation(&self, q: &[f64; 6]) -> Option<usize> {
        (0..6).find(|&j| !(self.lower[j]..=self.upper[j]).contains(&q[j]))
    }

    /// Checks target `q` after `prev_q`, sent `dt` seconds earlier at speed `prev_v`;
    /// returns the speed `q` implies, or the first limit it breaks.
    pub fn check_target(
        &self,
        q: &[f64; 6],
        prev_q: &[f64; 6],
        prev_v: &[f64; 6],
        dt: f64,
    ) -> Result<[f64; 6], JointViolation> {
        let mut v = [0.0; 6];
        for joint in 0..6 {
            let x = q[joint];
            if !x.is_finite() {
                return Err(JointViolation::NotFinite { joint });
            }
            if x < self.lower[joint] || x > self.upper[joint] {
                return Err(JointViolation::Position { joint, value: x });
            }
            let vj = (x - prev_q[joint]) / dt;
            if vj.abs() > self.max_velocity[joint] * (1.0 + SLACK) {
                return Err(JointViolation::Velocity { joint, value: vj });
            }
            let aj = (vj - prev_v[joint]) / dt;
            if aj.abs() > self.max_acceleration[joint] * (1.0 + SLACK) {
                return Err(JointViolation::Acceleration { joint, value: aj });
            }
            v[joint] = vj;
        }
        Ok(v)
    }
}

impl Default for JointLimits {
    fn default() -> Self {
        Self::UR5E
    }
}

/// The angle `angle + 2πk` nearest to `reference` that lies in `[lower, upper]`.
///
/// Returns `None` when no representative lies inside the interval.
pub fn wrap_nearest(angle: f64, reference: f64, lower: f64, upper: f64) -> Option<f64> {
    if !angle.is_finite() || !reference.is_finite() {
        return None;
    }
    let k = ((reference - angle) / TAU).round();
    let best = angle + k * TAU;
    // The nearest representative may be just outside; try its neighbours,
    // nearest first.
    let mut candidates = [best, best - TAU, best + TAU];
    candidates.sort_by(|x, y| (x - reference).abs().total_cmp(&(y - reference).abs()));
    candidates.into_iter().find(|c| (lower..=upper).contains(c))
}
