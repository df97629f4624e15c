//! The camera model: pinhole intrinsics (fx, fy, cx, cy) and the hand-eye transform.
//!
//! Owns [`CameraModel`]. Invariant: `pose(flange) = flange * hand_eye`, camera z forward.

use lava_config::CameraConfig;
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion};

/// Intrinsics and hand-eye transform.
#[derive(Debug, Clone, PartialEq)]
pub struct CameraModel {
    /// Image width, px.
    pub width: usize,
    /// Image height, px.
    pub height: usize,
    /// fx, fy, cx, cy, px.
    pub k: [f64; 4],
    /// `flange_T_camera`.
    pub hand_eye: Isometry3<f64>,
}

impl CameraModel {
    /// From the configuration.
    pub fn new(cfg: &CameraConfig) -> CameraModel {
        let [x, y, z] = cfg.hand_eye_translation;
        let [r, p, w] = cfg.hand_eye_rpy;
        CameraModel {
            width: cfg.width,
            height: cfg.height,
            k: cfg.intrinsics,
            hand_eye: Isometry3::from_parts(
                Translation3::new(x, y, z),
                UnitQuaternion::from_euler_angles(r, p, w),
            ),
        }
    }

    /// `base_T_camera` for a flange pose.
    pub fn pose(&self, flange: &Isometry3<f64>) -> Isometry3<f64> {
        flange * self.hand_eye
    }

    /// The flange pose that puts the camera `height` m above `target` (base frame), looking
    /// straight down, turned by `yaw` about the vertical.
    pub fn flange_looking_down(
        &self,
        target: &Point3<f64>,
        height: f64,
        yaw: f64,
    ) -> Isometry3<f64> {
        let camera = Isometry3::from_parts(
            Translation3::new(target.x, target.y, target.z + height),
            UnitQuaternion::from_axis_angle(&nalgebra::Vector3::z_axis(), yaw)
                * UnitQuaternion::from_axis_angle(
                    &nalgebra::Vector3::x_axis(),
                    std::f64::consts::PI,
                ),
        );
        camera * self.hand_eye.inverse()
    }

    /// Projects a camera-frame point to pixel coordinates (None behind the camera).
    pub fn project(&self, p: &Point3<f64>) -> Option<[f64; 2]> {
        (p.z > 1e-6).then(|| {
            let [fx, fy, cx, cy] = self.k;
            [fx * p.x / p.z + cx, fy * p.y / p.z + cy]
        })
    }
}
