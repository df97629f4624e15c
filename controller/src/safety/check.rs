//! One target against the limits: positions, speed and acceleration by finite differences at
//! the servo period, and the spoon tip inside the workspace box.

use lava_config::SafetyLimits;
use lava_kinematics::Ur5e;

/// Relative slack on the speed and acceleration limits for floating-point round-off.
pub const SLACK: f64 = 1e-6;

/// The first limit a target breaks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Violation {
    /// A joint value is NaN or infinite.
    NotFinite {
        /// Joint.
        joint: usize,
    },
    /// A joint is outside its position limits.
    Position {
        /// Joint.
        joint: usize,
    },
    /// A joint would move too fast.
    Velocity {
        /// Joint.
        joint: usize,
    },
    /// A joint would accelerate too hard.
    Acceleration {
        /// Joint.
        joint: usize,
    },
    /// The spoon tip would leave the workspace box.
    Workspace,
}

/// Checks `q` after `prev_q` (sent one period `dt` earlier, at speed `prev_v`); returns the
/// speed it implies, or the first violation.
pub fn check_target(
    limits: &SafetyLimits,
    arm: &Ur5e,
    dt: f64,
    q: &[f64; 6],
    prev_q: &[f64; 6],
    prev_v: &[f64; 6],
) -> Result<[f64; 6], Violation> {
    let mut v = [0.0; 6];
    let joints = q
        .iter()
        .zip(prev_q)
        .zip(prev_v)
        .zip(limits.joint_min.iter().zip(&limits.joint_max))
        .zip(limits.max_velocity.iter().zip(&limits.max_acceleration))
        .zip(v.iter_mut());
    for (joint, (((((x, x0), v0), (lo, hi)), (vmax, amax)), out)) in joints.enumerate() {
        if !x.is_finite() {
            return Err(Violation::NotFinite { joint });
        }
        if x < lo || x > hi {
            return Err(Violation::Position { joint });
        }
        let vj = (x - x0) / dt;
        if vj.abs() > vmax * (1.0 + SLACK) {
            return Err(Violation::Velocity { joint });
        }
        if ((vj - v0) / dt).abs() > amax * (1.0 + SLACK) {
            return Err(Violation::Acceleration { joint });
        }
        *out = vj;
    }
    let tip = arm.tool_pose(q).translation.vector;
    let inside = tip
        .iter()
        .zip(limits.tip_min.iter().zip(&limits.tip_max))
        .all(|(p, (lo, hi))| *p >= *lo && *p <= *hi);
    if !inside {
        return Err(Violation::Workspace);
    }
    Ok(v)
}
