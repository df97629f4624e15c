//! The Fixed Trajectory Scooping baseline's path (paper, Baselines: "the robot ... move[s] to
//! the bowl's location, adjusting to a predetermined height and orientation ... wrist 2 of the
//! robot arm is rotated by -0.6 radians to start the scooping action along a predefined
//! trajectory").
//!
//! Owns [`FixedScoopConfig`] and [`fixed_tip_path`]. The path: hover above the bowl centre,
//! descend with the spoon pointing down to the fixed height, then rotate wrist 2 (joint 4) by
//! the fixed angle with every other joint held, which swings the spoon's tip through the bowl
//! in an arc; the executor's lift follows. Invariants: the same path for every food and every
//! level (it is the baseline that does not look); the wrist sweep is expressed as tip poses by
//! forward kinematics of the swept joints, so the common pipeline (IK at every sample,
//! continuity and limit checks, time scaling) applies unchanged and recovers those joints.

use super::error::{PlanError, SampleFault};
use crate::bowl::BowlPose;
use crate::spoon::spoon_orientation;
use lava_kinematics::Ur5e;
use nalgebra::{Isometry3, Translation3};

/// The baseline's fixed numbers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FixedScoopConfig {
    /// Tip height above the inner bottom at the start of the sweep (m).
    pub height: f64,
    /// Hover height above the inner bottom before the descent (m).
    pub hover_height: f64,
    /// Wrist-2 rotation of the sweep (rad; the paper's -0.6).
    pub wrist_rotation: f64,
    /// Duration of the descent (s).
    pub descent_duration: f64,
    /// Duration of the sweep (s).
    pub sweep_duration: f64,
    /// Samples of the path.
    pub samples: usize,
}

impl Default for FixedScoopConfig {
    fn default() -> Self {
        Self {
            height: 0.03,
            hover_height: 0.10,
            wrist_rotation: -0.6,
            descent_duration: 1.0,
            sweep_duration: 1.5,
            samples: 200,
        }
    }
}

/// Tip poses (bowl frame) and the nominal duration of the fixed scoop, for an arm `arm`
/// (with its tool) over the bowl at `bowl`, starting from joints near `current`.
pub fn fixed_tip_path(
    cfg: &FixedScoopConfig,
    arm: &Ur5e,
    bowl: &BowlPose,
    current: &[f64; 6],
) -> Result<(Vec<Isometry3<f64>>, f64), PlanError> {
    let base_t_bowl = bowl.to_isometry();
    let bowl_t_base = base_t_bowl.inverse();
    let down = spoon_orientation(0.0, 0.0);
    let at = |z: f64| Isometry3::from_parts(Translation3::new(0.0, 0.0, z), down);
    let start = at(cfg.height);
    let q0 = arm
        .inverse_tool(&(base_t_bowl * start), current)
        .map_err(|e| PlanError::Sample {
            index: 0,
            fault: SampleFault::from(e),
        })?;
    let n = cfg.samples.max(4);
    let n_descent = n / 3;
    let n_sweep = n - n_descent;
    let mut poses = Vec::with_capacity(n);
    for i in 0..n_descent {
        let s = crate::waypoint_path::min_jerk(i as f64 / n_descent as f64);
        poses.push(at(cfg.hover_height + (cfg.height - cfg.hover_height) * s));
    }
    for i in 0..n_sweep {
        let s = crate::waypoint_path::min_jerk(i as f64 / (n_sweep - 1).max(1) as f64);
        let mut q = q0;
        q[4] += cfg.wrist_rotation * s;
        poses.push(bowl_t_base * arm.tool_pose(&q));
    }
    Ok((poses, cfg.descent_duration + cfg.sweep_duration))
}
