//! The spoon: tip offset from the flange and the spoon-orientation convention.
//!
//! Owns [`SpoonTool`] and [`spoon_orientation`]. Invariants: the tip frame's z
//! axis points along the spoon from the flange to the tip; with yaw = pitch = 0
//! the spoon points straight down (tip z = bowl −z) and tip x = bowl x; a
//! positive pitch leans the tip forward along the stroke direction (+x of the
//! yawed frame). The paper's spoon is 10 cm long.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Tip of the spoon in the flange frame: `offset` m along x, y, z of the flange.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SpoonTool {
    /// Tip position in the flange frame (m).
    pub tip_offset: [f64; 3],
}

impl Default for SpoonTool {
    /// A straight 10 cm spoon along the flange z axis.
    fn default() -> Self {
        Self::straight(0.10)
    }
}

impl SpoonTool {
    /// A straight spoon of `length` m along the flange z axis.
    pub fn straight(length: f64) -> Self {
        Self {
            tip_offset: [0.0, 0.0, length],
        }
    }

    /// `flange_T_tip`.
    pub fn to_isometry(&self) -> Isometry3<f64> {
        let [x, y, z] = self.tip_offset;
        Isometry3::from_parts(Translation3::new(x, y, z), UnitQuaternion::identity())
    }
}

/// Tip orientation in the bowl frame for a stroke heading `yaw` and a `pitch`.
pub fn spoon_orientation(yaw: f64, pitch: f64) -> UnitQuaternion<f64> {
    UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw)
        * UnitQuaternion::from_axis_angle(&Vector3::y_axis(), -pitch)
        * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), PI)
}
