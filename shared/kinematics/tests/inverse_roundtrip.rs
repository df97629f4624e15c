//! FK/IK round trips, nearest-solution selection and error reasons.

use lava_kinematics::{forward, inverse_all, IkError, Isometry3, Ur5e, UR5E};
use nalgebra::{Translation3, UnitQuaternion, Vector3};
use proptest::prelude::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::PI;

fn pose_error(a: &Isometry3<f64>, b: &Isometry3<f64>) -> (f64, f64) {
    let dp = (a.translation.vector - b.translation.vector).norm();
    let dr = a.rotation.angle_to(&b.rotation);
    (dp, dr)
}

fn random_joints(rng: &mut ChaCha8Rng) -> [f64; 6] {
    let mut q = [0.0; 6];
    for v in &mut q {
        *v = rng.gen_range(-PI..PI);
    }
    q
}

#[test]
fn every_solution_reproduces_the_pose_on_random_reachable_poses() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let mut checked = 0;
    let mut total_solutions = 0;
    while checked < 2000 {
        let q = random_joints(&mut rng);
        if q[4].sin().abs() < 1e-3 {
            continue;
        }
        let pose = forward(&q);
        let sols = inverse_all(&UR5E, &pose, 1e-6).expect("reachable by construction");
        assert!(!sols.is_empty());
        total_solutions += sols.len();
        let mut found_original = false;
        for s in sols.as_slice() {
            let (dp, dr) = pose_error(&forward(s), &pose);
            assert!(dp < 1e-9, "position error {dp} for {s:?} (from {q:?})");
            assert!(dr < 1e-9, "orientation error {dr} for {s:?} (from {q:?})");
            let same = s.iter().zip(&q).all(|(a, b)| {
                let d = (a - b).rem_euclid(2.0 * PI);
                d.min(2.0 * PI - d) < 1e-6
            });
            found_original |= same;
        }
        assert!(
            found_original,
            "original joints {q:?} not among {:?}",
            sols.as_slice()
        );
        checked += 1;
    }
    // Generic poses have 8 solutions; some random ones lose elbow branches.
    assert!(total_solutions as f64 / checked as f64 > 6.0);
}

#[test]
fn nearest_solution_is_the_current_joints_when_they_solve_the_pose() {
    let arm = Ur5e::with_tool_length(0.1);
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    for _ in 0..500 {
        let mut q = random_joints(&mut rng);
        if q[4].sin().abs() < 1e-3 {
            continue;
        }
        // Use the full ±2π range so wrapping matters.
        q[0] += 2.0 * PI * rng.gen_range(-1..=1) as f64 * 0.9f64.signum();
        if !arm.limits.contains(&q) {
            continue;
        }
        let tip = arm.tool_pose(&q);
        let got = arm.inverse_tool(&tip, &q).unwrap();
        for j in 0..6 {
            assert!(
                (got[j] - q[j]).abs() < 1e-7,
                "joint {j}: {} vs {}",
                got[j],
                q[j]
            );
        }
    }
}

#[test]
fn far_pose_is_unreachable() {
    let pose = Isometry3::from_parts(Translation3::new(2.0, 0.0, 0.5), UnitQuaternion::identity());
    match inverse_all(&UR5E, &pose, 1e-6) {
        Err(IkError::Unreachable { .. }) => {}
        other => panic!("expected Unreachable, got {other:?}"),
    }
}

#[test]
fn wrist_centre_on_base_axis_is_a_shoulder_singularity_or_unreachable() {
    // Wrist centre on the z axis: d4 > 0 makes it unreachable for UR arms.
    let pose = Isometry3::from_parts(
        Translation3::new(0.0, 0.0, 0.5 - 0.0996),
        UnitQuaternion::identity(),
    );
    assert!(inverse_all(&UR5E, &pose, 1e-6).is_err());
}

#[test]
fn zero_wrist_angle_is_a_wrist_singularity() {
    let q = [0.2, -1.0, 1.0, -1.0, 0.0, 0.3];
    let pose = forward(&q);
    let sols = inverse_all(&UR5E, &pose, 1e-6).unwrap();
    // Singular branches still reproduce the pose (θ4 absorbs θ6)...
    let mut singular = 0;
    for (i, s) in sols.as_slice().iter().enumerate() {
        let (dp, dr) = pose_error(&forward(s), &pose);
        assert!(dp < 1e-9 && dr < 1e-9, "solution {i} {s:?}: {dp} {dr}");
        singular += usize::from(sols.is_singular(i, 1e-6));
    }
    assert_eq!(singular, 4, "one shoulder branch is singular");
    // ...but the nearest one is refused with the reason.
    match Ur5e::default().inverse_flange(&pose, &q) {
        Err(IkError::WristSingularity { sin_theta5 }) => assert!(sin_theta5 < 1e-6),
        other => panic!("expected WristSingularity, got {other:?}"),
    }
}

#[test]
fn tight_limits_give_out_of_joint_limits() {
    let mut arm = Ur5e::default();
    arm.limits.lower[1] = 0.0;
    arm.limits.upper[1] = 0.1;
    let q = [0.2, -1.0, 1.0, -1.0, 1.0, 0.3];
    let pose = arm.flange_pose(&q);
    // Only shoulder-lift angles of about -1 or their elbow mirrors solve it.
    match arm.inverse_flange(&pose, &q) {
        Err(IkError::OutOfJointLimits { joint, .. }) => assert_eq!(joint, 1),
        other => panic!("expected OutOfJointLimits, got {other:?}"),
    }
}

#[test]
fn non_finite_pose_is_rejected() {
    let pose = Isometry3::from_parts(
        Translation3::new(f64::NAN, 0.0, 0.0),
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 0.0),
    );
    assert_eq!(inverse_all(&UR5E, &pose, 1e-6), Err(IkError::NonFinitePose));
}

proptest! {
    #[test]
    fn round_trip_through_the_nearest_solution(
        q0 in -PI..PI, q1 in -PI..PI, q2 in -PI..PI,
        q3 in -PI..PI, q4 in -PI..PI, q5 in -PI..PI,
        tool in 0.0f64..0.2,
    ) {
        prop_assume!(q4.sin().abs() > 1e-3);
        let q = [q0, q1, q2, q3, q4, q5];
        let arm = Ur5e::with_tool_length(tool);
        let target = arm.tool_pose(&q);
        let seed = [0.0, -1.5, 1.5, -1.5, -1.5, 0.0];
        let got = arm.inverse_tool(&target, &seed).unwrap();
        let (dp, dr) = pose_error(&arm.tool_pose(&got), &target);
        prop_assert!(dp < 1e-9, "position error {}", dp);
        prop_assert!(dr < 1e-9, "orientation error {}", dr);
        prop_assert!(arm.limits.contains(&got));
    }
}
