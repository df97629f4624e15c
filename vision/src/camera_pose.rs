//! Where the camera was: `base_T_camera` from the arm's joints at capture, through the UR5e's
//! forward kinematics and the workcell's hand-eye transform. A real camera's frames get their
//! pose this way (the simulator's frames carry theirs).
//!
//! Owns [`camera_pose`] and [`hand_eye`]. Invariant: the same convention as the simulator's
//! renderer: `base_T_camera = base_T_flange * flange_T_camera`, the hand-eye rotation being
//! roll-pitch-yaw applied z-y-x; the result is row-major 4x4, as `CameraFrame` carries it.

use lava_config::workcell::CameraGeometry;
use nalgebra::{Isometry3, Translation3, UnitQuaternion};

/// `flange_T_camera` of the workcell's camera.
pub fn hand_eye(camera: &CameraGeometry) -> Isometry3<f64> {
    let [x, y, z] = camera.hand_eye_translation;
    let [r, p, w] = camera.hand_eye_rpy;
    Isometry3::from_parts(
        Translation3::new(x, y, z),
        UnitQuaternion::from_euler_angles(r, p, w),
    )
}

/// `base_T_camera`, row-major 4x4, for joints `q`.
pub fn camera_pose(q: &[f64; 6], camera: &CameraGeometry) -> [f64; 16] {
    let m = (lava_kinematics::forward(q) * hand_eye(camera)).to_homogeneous();
    let mut out = [0.0; 16];
    for (i, v) in out.iter_mut().enumerate() {
        *v = m[(i / 4, i % 4)];
    }
    out
}
