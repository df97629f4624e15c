//! `[limits]` of `controller*.toml`: the safety filter's joint and workspace limits.
//!
//! The joint limits are validated into the one joint-limit type, `lava_kinematics::JointLimits`.
//! Invariants after validation: every bound is finite; `joint_min < joint_max` per joint,
//! velocities in (0, pi] rad/s (the UR5e's 180 deg/s), accelerations in (0, 40] rad/s^2, and
//! the spoon-tip box is non-empty.

use crate::check::{in_range, joints};
use crate::error::FieldError;
use lava_kinematics::JointLimits;
use serde::Deserialize;

/// `[limits]` as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LimitsRaw {
    /// Lower joint limits, rad.
    pub joint_min: [f64; 6],
    /// Upper joint limits, rad.
    pub joint_max: [f64; 6],
    /// Joint speed limits, rad/s.
    pub max_velocity: [f64; 6],
    /// Joint acceleration limits, rad/s^2 (also the controlled stop's deceleration).
    pub max_acceleration: [f64; 6],
    /// Spoon-tip workspace box, lower corner x, y, z in the base frame, m.
    pub tip_min: [f64; 3],
    /// Spoon-tip workspace box, upper corner, m.
    pub tip_max: [f64; 3],
}

impl Default for LimitsRaw {
    fn default() -> Self {
        let tau = std::f64::consts::TAU;
        LimitsRaw {
            joint_min: [-tau; 6],
            joint_max: [tau; 6],
            max_velocity: [1.5; 6],
            max_acceleration: [8.0; 6],
            tip_min: [-0.9, -0.9, 0.0],
            tip_max: [0.9, 0.9, 1.0],
        }
    }
}

/// The checked safety limits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SafetyLimits {
    /// Joint position range, speed and acceleration limits.
    pub joints: JointLimits,
    /// Spoon-tip box lower corner, m.
    pub tip_min: [f64; 3],
    /// Spoon-tip box upper corner, m.
    pub tip_max: [f64; 3],
    /// Spoon length, m (the workcell's `spoon.length`: the tip the box applies to).
    pub tool_length: f64,
}

impl LimitsRaw {
    /// Checks every bound; the box applies to a spoon tip `tool_length` m along the flange z.
    pub fn validate(self, tool_length: f64) -> Result<SafetyLimits, FieldError> {
        let tau = std::f64::consts::TAU;
        let lower = joints("limits.joint_min", self.joint_min, tau)?;
        let upper = joints("limits.joint_max", self.joint_max, tau)?;
        for i in 0..6 {
            if lower[i] >= upper[i] {
                return Err(FieldError {
                    field: format!("limits.joint_max[{i}]"),
                    value: upper[i].to_string(),
                    limit: format!("greater than limits.joint_min[{i}] = {}", lower[i]),
                });
            }
            in_range(
                &format!("limits.max_velocity[{i}]"),
                self.max_velocity[i],
                1e-3,
                std::f64::consts::PI,
            )?;
            in_range(
                &format!("limits.max_acceleration[{i}]"),
                self.max_acceleration[i],
                1e-3,
                40.0,
            )?;
        }
        for i in 0..3 {
            in_range(&format!("limits.tip_min[{i}]"), self.tip_min[i], -2.0, 2.0)?;
            in_range(&format!("limits.tip_max[{i}]"), self.tip_max[i], -2.0, 2.0)?;
            if self.tip_min[i] >= self.tip_max[i] {
                return Err(FieldError {
                    field: format!("limits.tip_max[{i}]"),
                    value: self.tip_max[i].to_string(),
                    limit: format!("greater than limits.tip_min[{i}] = {}", self.tip_min[i]),
                });
            }
        }
        Ok(SafetyLimits {
            joints: JointLimits {
                lower,
                upper,
                max_velocity: self.max_velocity,
                max_acceleration: self.max_acceleration,
            },
            tip_min: self.tip_min,
            tip_max: self.tip_max,
            tool_length,
        })
    }
}
