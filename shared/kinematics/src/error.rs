//! Why an inverse-kinematics query has no usable answer.
//!
//! Owns [`IkError`]. Invariant: every variant says *why* and carries the
//! number that decided it, so a caller can log it without re-deriving it.

use thiserror::Error;

/// Reasons the inverse kinematics returns no solution.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
pub enum IkError {
    /// The target lies outside the workspace; `reason` names the failed condition.
    #[error("pose unreachable: {reason} (value {value:.6})")]
    Unreachable {
        /// Which closed-form step failed.
        reason: &'static str,
        /// The offending quantity (e.g. a cosine beyond ±1).
        value: f64,
    },
    /// Wrist singularity: `sin θ5 ≈ 0`, joints 4 and 6 are not separable.
    #[error("wrist singularity: |sin θ5| = {sin_theta5:.3e} below tolerance")]
    WristSingularity {
        /// `|sin θ5|` of the best branch.
        sin_theta5: f64,
    },
    /// Shoulder singularity: the wrist centre is on the joint-1 axis.
    #[error("shoulder singularity: wrist centre {radius:.3e} m from the base axis")]
    ShoulderSingularity {
        /// Horizontal distance of the wrist centre from the base z axis.
        radius: f64,
    },
    /// Solutions exist but none has every joint inside the limits.
    #[error("out of joint limits: joint {joint} needs {angle:.4} rad")]
    OutOfJointLimits {
        /// The first offending joint of the nearest solution.
        joint: usize,
        /// The angle that joint would need.
        angle: f64,
    },
    /// The target pose itself contains NaN or infinity.
    #[error("pose contains a non-finite value")]
    NonFinitePose,
}
