//! Why a primitive cannot be planned.
//!
//! Owns [`PlanError`] and [`SampleFault`]. Invariant: failures on the path
//! name the sample index (0-based, on the primitive's spoon-tip path) and why.

use crate::family::TrajectoryFamily;
use lava_kinematics::IkError;
use thiserror::Error;

/// What went wrong at one path sample.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
pub enum SampleFault {
    /// The pose is outside the arm's workspace.
    #[error("unreachable: {0}")]
    Unreachable(IkError),
    /// The nearest solution is at the wrist singularity.
    #[error("wrist singularity: {0}")]
    Singular(IkError),
    /// Every solution has a joint outside its limits.
    #[error("joint limit: {0}")]
    JointLimit(IkError),
    /// The nearest solution jumps too far from the previous sample's: the IK
    /// branch the arm was on vanished (workspace edge, singularity) and only
    /// a different elbow/wrist configuration reaches the pose.
    #[error("discontinuity: joint {joint} jumps {jump:.4} rad (limit {limit:.4})")]
    Discontinuity {
        /// Joint index.
        joint: usize,
        /// Jump size (rad).
        jump: f64,
        /// Configured maximum jump (rad).
        limit: f64,
    },
}

impl From<IkError> for SampleFault {
    fn from(e: IkError) -> Self {
        match e {
            IkError::WristSingularity { .. } | IkError::ShoulderSingularity { .. } => {
                Self::Singular(e)
            }
            IkError::OutOfJointLimits { .. } => Self::JointLimit(e),
            IkError::Unreachable { .. } | IkError::NonFinitePose => Self::Unreachable(e),
        }
    }
}

/// A primitive that cannot be turned into a trajectory.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum PlanError {
    /// A path sample failed.
    #[error("sample {index}: {fault}")]
    Sample {
        /// 0-based sample index on the primitive's path.
        index: usize,
        /// Why.
        fault: SampleFault,
    },
    /// The library has no trajectory of the needed family.
    #[error("the trajectory library has no {0} trajectory")]
    MissingFamily(TrajectoryFamily),
    /// A primitive parameter is outside its valid range.
    #[error("parameter {name} = {value}: {why}")]
    InvalidParameter {
        /// Parameter name.
        name: &'static str,
        /// Its value.
        value: f64,
        /// Why it is refused.
        why: &'static str,
    },
    /// The current joints are not finite or outside the limits.
    #[error("current joints invalid: {0}")]
    InvalidStart(&'static str),
    /// The trajectory needs more knots than the buffer holds.
    #[error("trajectory needs {needed} knots, buffer holds {capacity}")]
    CapacityExceeded {
        /// Knots needed.
        needed: usize,
        /// Buffer capacity.
        capacity: usize,
    },
    /// A limit in the configuration is not positive and finite.
    #[error("planner configuration: {0}")]
    BadConfig(&'static str),
}
