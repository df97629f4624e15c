//! The Fixed Trajectory Scooping baseline's path (paper, Baselines: "the robot ... move[s] to
//! the bowl's location, adjusting to a predetermined height and orientation ... wrist 2 of the
//! robot arm is rotated by -0.6 radians to start the scooping action along a predefined
//! trajectory").
//!
//! Owns [`FixedScoopConfig`] and [`fixed_tip_path`]. The path: hover above the bowl centre,
//! descend in the predetermined orientation (the spoon tilted the wrist rotation short of
//! level, turned so that the rotation levels the dish: see `fixed_orientation`) to the fixed
//! height, then turn the spoon as wrist 2 (joint 4) turns it by the fixed angle, about the tip
//! (which advances `advance` the way the spoon points), so that the dish turns level inside
//! the food; the executor's lift follows. (Until stop 20 the spoon came down pointing straight
//! down and only wrist 2 moved: the dish swung edge-on through the food and out of it within
//! a third of the turn, and never held a bite.) Invariants: the same path for every food and every
//! level (it is the baseline that does not look); the path is tip poses, so the common
//! pipeline (IK at every sample, continuity and limit checks, time scaling) applies unchanged.

use super::error::{PlanError, SampleFault};
use crate::bowl::BowlPose;
use crate::spoon::spoon_orientation;
use lava_kinematics::Ur5e;
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use std::f64::consts::{FRAC_PI_2, PI};

/// The baseline's fixed numbers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FixedScoopConfig {
    /// Tip height above the inner bottom at the start of the sweep (m).
    pub height: f64,
    /// Hover height above the inner bottom before the descent (m).
    pub hover_height: f64,
    /// Wrist-2 rotation of the sweep (rad; the paper's -0.6).
    pub wrist_rotation: f64,
    /// How far the tip advances (horizontally, the way the spoon points) while the wrist
    /// turns (m).
    pub advance: f64,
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
            height: 0.015,
            hover_height: 0.10,
            wrist_rotation: -0.6,
            advance: 0.04,
            descent_duration: 1.0,
            sweep_duration: 1.5,
            samples: 200,
        }
    }
}

/// Headings tried for the fixed orientation (multiples of 45 degrees).
const HEADINGS: usize = 8;

/// The predetermined orientation and the joints at the end of the sweep: the spoon tilted
/// by the wrist rotation short of level (pitch pi/2 - |rotation|), turned about the vertical
/// to whichever of [`HEADINGS`] headings has the wrist rotation bring the dish level (its
/// normal, the tip's x axis, nearest straight up at the sweep's end). Only the arm decides it,
/// never the food: the same orientation for every bowl at this pose.
fn fixed_orientation(
    cfg: &FixedScoopConfig,
    arm: &Ur5e,
    base_t_bowl: &Isometry3<f64>,
    current: &[f64; 6],
) -> Result<(UnitQuaternion<f64>, [f64; 6]), PlanError> {
    let pitch = FRAC_PI_2 - cfg.wrist_rotation.abs();
    // (dish_up at the end, the orientation, the joints at the end)
    let mut best: Option<(f64, UnitQuaternion<f64>, [f64; 6])> = None;
    let mut last_error = None;
    for k in 0..HEADINGS {
        let tilt = spoon_orientation(k as f64 * 2.0 * PI / HEADINGS as f64, pitch);
        let start = Isometry3::from_parts(Translation3::new(0.0, 0.0, cfg.height), tilt);
        let q0 = match arm.inverse_tool(&(base_t_bowl * start), current) {
            Ok(q) => q,
            Err(e) => {
                last_error = Some(e);
                continue;
            }
        };
        let mut q_end = q0;
        q_end[4] += cfg.wrist_rotation;
        let dish_up = (arm.tool_pose(&q_end).rotation * Vector3::x()).z;
        if best.as_ref().is_none_or(|(up, _, _)| dish_up > *up) {
            best = Some((dish_up, tilt, q_end));
        }
    }
    match (best, last_error) {
        (Some((_, tilt, q_end)), _) => Ok((tilt, q_end)),
        (None, Some(e)) => Err(PlanError::Sample {
            index: 0,
            fault: SampleFault::from(e),
        }),
        (None, None) => Err(PlanError::InvalidParameter {
            name: "primitive",
            value: 0.0,
            why: "no heading for the fixed scoop",
        }),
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
    let (tilt, q_end) = fixed_orientation(cfg, arm, &base_t_bowl, current)?;
    // The wrist rotation as a rotation of the tip (bowl frame), applied about the tip itself so
    // that the dish turns in the food instead of swinging out of it.
    let end = (bowl_t_base * arm.tool_pose(&q_end)).rotation;
    let turn = end * tilt.inverse();
    let pointing = tilt * Vector3::z();
    let ahead = Vector3::new(pointing.x, pointing.y, 0.0)
        .try_normalize(1e-9)
        .unwrap_or_else(Vector3::x);
    let at = |z: f64| Isometry3::from_parts(Translation3::new(0.0, 0.0, z), tilt);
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
        let rotation = UnitQuaternion::identity().slerp(&turn, s) * tilt;
        let tip = Vector3::new(0.0, 0.0, cfg.height) + ahead * (cfg.advance * s);
        poses.push(Isometry3::from_parts(Translation3::from(tip), rotation));
    }
    Ok((poses, cfg.descent_duration + cfg.sweep_duration))
}
