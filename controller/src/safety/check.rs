//! One target against the limits: the shared joint check
//! ([`lava_kinematics::JointLimits::check_target`], the same one the simulated arm applies)
//! for position, speed and acceleration at the servo period, then the spoon tip inside the
//! workspace box.

use lava_config::SafetyLimits;
use lava_kinematics::{JointViolation, Ur5e};

pub use lava_kinematics::limits::SLACK;

/// The first limit a target breaks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Violation {
    /// A joint limit (position, speed, acceleration) or a non-finite value.
    Joint(JointViolation),
    /// The spoon tip would leave the workspace box.
    Workspace,
}

impl From<JointViolation> for Violation {
    fn from(v: JointViolation) -> Self {
        Violation::Joint(v)
    }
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
    let v = limits.joints.check_target(q, prev_q, prev_v, dt)?;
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
