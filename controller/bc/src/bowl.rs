//! The bowl: where it is (pose in the robot base frame) and its shape.
//!
//! Owns [`BowlPose`] and [`BowlGeometry`]. Invariants of the bowl frame used
//! everywhere in this crate: origin at the centre of the inner bottom, z up
//! (parallel to the base z axis), x rotated by `yaw` from the base x axis.
//! Spoon-tip paths "in the bowl frame" are expressed in this frame.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

/// Pose of the bowl frame in the robot base frame: a translation plus a yaw.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BowlPose {
    /// Base-frame x of the bowl's inner bottom centre (m).
    pub x: f64,
    /// Base-frame y (m).
    pub y: f64,
    /// Base-frame z (m).
    pub z: f64,
    /// Rotation about the base z axis (rad).
    pub yaw: f64,
}

impl Default for BowlPose {
    /// Below the UR5e "tool down" home posture, on a table 0.05 m above the base.
    fn default() -> Self {
        Self {
            x: -0.49,
            y: -0.13,
            z: 0.05,
            yaw: 0.0,
        }
    }
}

impl BowlPose {
    /// `base_T_bowl`.
    pub fn to_isometry(&self) -> Isometry3<f64> {
        Isometry3::from_parts(
            Translation3::new(self.x, self.y, self.z),
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), self.yaw),
        )
    }

    /// Whether every field is finite.
    pub fn is_finite(&self) -> bool {
        [self.x, self.y, self.z, self.yaw]
            .iter()
            .all(|v| v.is_finite())
    }

    /// Largest position (m) or yaw (rad) difference to `other`.
    pub fn max_difference(&self, other: &BowlPose) -> f64 {
        [
            self.x - other.x,
            self.y - other.y,
            self.z - other.z,
            self.yaw - other.yaw,
        ]
        .iter()
        .fold(0.0, |m, v| m.max(v.abs()))
    }
}

/// Inner shape of the bowl, as the planner needs it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BowlGeometry {
    /// Radius of the inner floor (m): where the floor meets the wall.
    pub floor_radius: f64,
    /// How much lower the floor's centre is than its edge (m): the floor is a shallow cone
    /// (a real bowl's curved bottom; see [`BowlGeometry::floor_z`]).
    pub floor_sag: f64,
    /// Inner radius at the rim (m).
    pub rim_radius: f64,
    /// Rim height above the inner bottom (m).
    pub height: f64,
    /// Lowest the spoon tip may go above the inner bottom (m).
    pub floor_clearance: f64,
}

impl Default for BowlGeometry {
    /// A 15 cm bowl, 6 cm deep (the paper's glass bowl is of this size).
    fn default() -> Self {
        Self {
            floor_radius: 0.055,
            floor_sag: 0.003,
            rim_radius: 0.075,
            height: 0.06,
            floor_clearance: 0.004,
        }
    }
}

impl BowlGeometry {
    /// Height of the floor `r` (m) from the bowl's axis, relative to its edge (z = 0 of the
    /// bowl frame): `-floor_sag` on the axis, rising linearly to 0 at `floor_radius` and
    /// beyond (the same cone `lava-sim` builds from the workcell).
    pub fn floor_z(&self, r: f64) -> f64 {
        if self.floor_radius <= 0.0 {
            return 0.0;
        }
        -self.floor_sag * (1.0 - r / self.floor_radius).clamp(0.0, 1.0)
    }
}
