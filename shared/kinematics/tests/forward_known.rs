//! Known forward-kinematics values of the UR5e.

use lava_kinematics::{forward, joint_frames, Ur5e, UR5E};
use nalgebra::Vector3;
use std::f64::consts::FRAC_PI_2;

#[test]
fn all_zero_joints_put_the_flange_at_the_published_point() {
    let pose = forward(&[0.0; 6]);
    let p = pose.translation.vector;
    assert!((p.x - -0.8172).abs() < 1e-12, "x = {}", p.x);
    assert!((p.y - -0.2329).abs() < 1e-12, "y = {}", p.y);
    assert!((p.z - 0.0628).abs() < 1e-12, "z = {}", p.z);
    // Flange z axis points along base -y, x axis along base -x... check z.
    let z = pose.rotation * Vector3::z();
    assert!(
        (z - Vector3::new(0.0, -1.0, 0.0)).norm() < 1e-12,
        "z axis {z}"
    );
}

#[test]
fn upright_arm_has_the_flange_on_top() {
    // Shoulder lift -90°: upper arm and forearm point straight up.
    let q = [0.0, -FRAC_PI_2, 0.0, -FRAC_PI_2, 0.0, 0.0];
    let p = forward(&q).translation.vector;
    let height = 0.1625 + 0.425 + 0.3922 + 0.0997;
    assert!(
        (p.z - height).abs() < 1e-12,
        "z = {} expected {height}",
        p.z
    );
}

#[test]
fn base_rotation_rotates_the_flange_about_z() {
    let q0 = [0.0, -1.0, 1.2, -0.3, 0.4, 0.5];
    let mut q1 = q0;
    q1[0] += 0.7;
    let p0 = forward(&q0).translation.vector;
    let p1 = forward(&q1).translation.vector;
    let rot = nalgebra::Rotation3::from_axis_angle(&Vector3::z_axis(), 0.7);
    assert!((rot * p0 - p1).norm() < 1e-12);
}

#[test]
fn joint_frames_end_at_the_flange_and_tool_adds_along_z() {
    let q = [0.3, -1.2, 1.1, -1.4, -1.6, 0.2];
    let frames = joint_frames(&UR5E, &q);
    let flange = forward(&q);
    assert!((frames[5].translation.vector - flange.translation.vector).norm() < 1e-12);
    let arm = Ur5e::with_tool_length(0.1);
    let tip = arm.tool_pose(&q).translation.vector;
    let expected = flange.translation.vector + flange.rotation * Vector3::new(0.0, 0.0, 0.1);
    assert!((tip - expected).norm() < 1e-12);
}
