//! Forward kinematics: joint angles to the flange pose.
//!
//! Owns the composition of the six DH link transforms. Pure functions, no
//! allocation; [`forward()`] is the stable entry point other crates (the
//! simulator, the planner) rely on.

use crate::dh::{DhParameters, UR5E};
use nalgebra::Isometry3;

/// UR5e flange pose in the base frame for joints `q` (rad).
pub fn forward(q: &[f64; 6]) -> Isometry3<f64> {
    forward_with(&UR5E, q)
}

/// Flange pose in the base frame for joints `q` and an arbitrary DH table.
pub fn forward_with(dh: &DhParameters, q: &[f64; 6]) -> Isometry3<f64> {
    let mut pose = Isometry3::identity();
    for (i, &theta) in q.iter().enumerate() {
        pose *= dh.link(i, theta);
    }
    pose
}

/// Pose of every link frame 1..=6 in the base frame (the last one is the flange).
///
/// Useful to draw the arm or to place collision shapes in a simulator.
pub fn joint_frames(dh: &DhParameters, q: &[f64; 6]) -> [Isometry3<f64>; 6] {
    let mut frames = [Isometry3::identity(); 6];
    let mut pose = Isometry3::identity();
    for (i, (&theta, frame)) in q.iter().zip(frames.iter_mut()).enumerate() {
        pose *= dh.link(i, theta);
        *frame = pose;
    }
    frames
}
