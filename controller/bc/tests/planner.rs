//! The planner: limits always hold, failures name the sample and why.

mod common;

use lava_bc::generator::HOME_JOINTS;
use lava_bc::{
    align_angle, BowlPose, PlanError, PlannedTrajectory, Planner, PlannerConfig, Primitive,
    SampleFault, TrajectoryLibrary,
};
use lava_kinematics::{IkError, JointLimits};
use proptest::prelude::*;
use std::f64::consts::PI;
use std::sync::OnceLock;

fn library() -> &'static TrajectoryLibrary {
    static LIB: OnceLock<TrajectoryLibrary> = OnceLock::new();
    LIB.get_or_init(|| common::small_library(7, 21))
}

fn planner(cfg: PlannerConfig) -> Planner {
    Planner::new(library().clone(), cfg).unwrap()
}

/// Check the 500 Hz samples (and the exact bounds) against the limits.
fn assert_within_limits(traj: &PlannedTrajectory, cfg: &PlannerConfig) -> Result<(), String> {
    let (v, a) = traj.bounds();
    for j in 0..6 {
        if v[j] > cfg.joint_limits.max_velocity[j] * (1.0 + 1e-9) {
            return Err(format!("exact velocity bound joint {j}: {}", v[j]));
        }
        if a[j] > cfg.joint_limits.max_acceleration[j] * (1.0 + 1e-9) {
            return Err(format!("exact acceleration bound joint {j}: {}", a[j]));
        }
    }
    let dt = 0.002;
    let steps = (traj.duration() / dt).ceil() as usize + 2;
    let mut prev = traj.sample(0.0);
    for k in 1..steps {
        let s = traj.sample(k as f64 * dt);
        for j in 0..6 {
            if s.qd[j].abs() > cfg.joint_limits.max_velocity[j] * (1.0 + 1e-9) {
                return Err(format!(
                    "t = {}: joint {j} velocity {}",
                    k as f64 * dt,
                    s.qd[j]
                ));
            }
            if s.qdd[j].abs() > cfg.joint_limits.max_acceleration[j] * (1.0 + 1e-9) {
                return Err(format!(
                    "t = {}: joint {j} acceleration {}",
                    k as f64 * dt,
                    s.qdd[j]
                ));
            }
            // The reported velocity is consistent with the positions.
            let fd = (s.q[j] - prev.q[j]) / dt;
            if fd.abs() > cfg.joint_limits.max_velocity[j] * (1.0 + 1e-6) {
                return Err(format!(
                    "t = {}: joint {j} finite-difference velocity {fd}",
                    k as f64 * dt
                ));
            }
            if !cfg.joint_limits.contains(&s.q) {
                return Err(format!("t = {}: joint limits", k as f64 * dt));
            }
        }
        prev = s;
    }
    Ok(())
}

#[test]
fn plans_start_at_the_current_joints_and_end_at_rest() {
    let cfg = PlannerConfig::default();
    let p = planner(cfg);
    let start = [0.1, -1.4, 1.6, -1.8, -1.5, 0.3];
    let traj = p
        .plan(&Primitive::DirectScoop { depth: 0.04 }, &start)
        .unwrap();
    let s0 = traj.sample(0.0);
    assert_eq!(s0.q, start);
    let end = traj.sample(traj.duration());
    assert_eq!(end.qd, [0.0; 6]);
    assert_within_limits(&traj, &cfg).unwrap();
    // Sampling beyond the ends holds still.
    assert_eq!(traj.sample(-1.0).q, start);
    assert_eq!(traj.sample(traj.duration() + 5.0).q, end.q);
}

#[test]
fn align_angle_matches_the_paper() {
    // Target at +x of the centre: γ points back to the centre, i.e. −x.
    assert!((align_angle((0.03, 0.0), (0.0, 0.0)) - PI).abs() < 1e-12);
    assert!((align_angle((0.0, -0.02), (0.0, 0.0)) - PI / 2.0).abs() < 1e-12);
}

#[test]
fn most_scoop_headings_are_plannable() {
    // The dish works nearly level: at some headings the wrist passes its singularity and the
    // plan is refused (the policy then picks another target or heading). Count them.
    let p = planner(PlannerConfig::default());
    let start = HOME_JOINTS;
    let (mut ok, mut n) = (0, 0);
    for i in 0..72 {
        let gamma = -PI + i as f64 * PI / 36.0;
        for prim in [
            Primitive::WallGuidedScoop { delta: 0.0, gamma },
            Primitive::WallGuidedScoop { delta: 0.03, gamma },
            Primitive::Align {
                delta: 0.02,
                gamma,
                push_distance: 0.02,
            },
        ] {
            n += 1;
            if p.plan(&prim, &start).is_ok() {
                ok += 1;
            }
        }
    }
    let direct = [0.02, 0.04, 0.055]
        .iter()
        .filter(|&&depth| p.plan(&Primitive::DirectScoop { depth }, &start).is_ok())
        .count();
    println!("{ok} of {n} headings plannable; direct scoops {direct} of 3");
    assert_eq!(direct, 3);
    assert!(ok * 4 >= n * 3, "only {ok} of {n} headings plannable");
}

#[test]
fn a_heading_that_leaves_the_workspace_is_refused_naming_the_sample() {
    // The same scoop (γ = 0: heading γ + π = −x, away from the base) plans in the nominal
    // bowl and runs out of reach with the bowl at the edge of the workspace.
    assert!(planner(PlannerConfig::default())
        .plan(
            &Primitive::WallGuidedScoop {
                delta: 0.03,
                gamma: 0.0
            },
            &HOME_JOINTS
        )
        .is_ok());
    let cfg = PlannerConfig {
        bowl_pose: BowlPose {
            x: -1.0,
            ..BowlPose::default()
        },
        ..PlannerConfig::default()
    };
    let p = planner(cfg);
    let mut buf = p.new_buffer();
    let err = p
        .plan_into(
            &Primitive::WallGuidedScoop {
                delta: 0.03,
                gamma: 0.0,
            },
            &HOME_JOINTS,
            &mut buf,
        )
        .unwrap_err();
    match err {
        // Out of reach, or the arm's branch vanishing on the way there (a discontinuity).
        PlanError::Sample {
            index,
            fault:
                SampleFault::Unreachable(IkError::Unreachable { .. })
                | SampleFault::Discontinuity { .. },
        } => assert!(index > 0, "fails at the first sample already"),
        other => panic!("expected an unreachable sample, got {other}"),
    }
    assert!(err.to_string().starts_with("sample "), "{err}");
    assert!(buf.is_empty(), "a failed plan filled the buffer");
}

#[test]
fn a_jump_between_samples_is_a_discontinuity() {
    let cfg = PlannerConfig {
        max_joint_jump: 1e-4,
        ..PlannerConfig::default()
    };
    let err = planner(cfg)
        .plan(&Primitive::DirectScoop { depth: 0.04 }, &HOME_JOINTS)
        .unwrap_err();
    // The first samples of a minimum-jerk start move very little: the jump shows within the
    // first few.
    assert!(
        matches!(
            err,
            PlanError::Sample {
                index: 1..=3,
                fault: SampleFault::Discontinuity { .. }
            }
        ),
        "{err}"
    );
}

#[test]
fn tight_joint_limits_are_reported_as_joint_limit_faults() {
    let mut limits = PlannerConfig::default().joint_limits;
    // Wrist 3 may not turn past −0.5 rad; the scoop's heading needs more.
    limits.upper[5] = -2.0;
    limits.lower[5] = -2.6;
    let cfg = PlannerConfig {
        joint_limits: limits,
        ..PlannerConfig::default()
    };
    let start = [0.0, -1.57, 1.57, -1.57, -1.57, -2.3];
    let err = planner(cfg)
        .plan(
            &Primitive::WallGuidedScoop {
                delta: 0.03,
                gamma: PI,
            },
            &start,
        )
        .unwrap_err();
    assert!(
        matches!(
            err,
            PlanError::Sample {
                fault: SampleFault::JointLimit(_),
                ..
            }
        ),
        "{err}"
    );
}

#[test]
fn out_of_range_parameters_are_refused_by_name() {
    let p = planner(PlannerConfig::default());
    for (prim, name) in [
        (
            Primitive::WallGuidedScoop {
                delta: 0.2,
                gamma: 0.0,
            },
            "delta",
        ),
        (Primitive::DirectScoop { depth: -0.01 }, "depth"),
        (Primitive::DirectScoop { depth: f64::NAN }, "depth"),
        (
            Primitive::Align {
                delta: 0.05,
                gamma: 0.0,
                push_distance: 0.02,
            },
            "delta",
        ),
        (
            Primitive::Align {
                delta: 0.02,
                gamma: 0.0,
                push_distance: 0.5,
            },
            "push_distance",
        ),
    ] {
        match p.plan(&prim, &HOME_JOINTS) {
            Err(PlanError::InvalidParameter { name: n, .. }) => assert_eq!(n, name, "{prim:?}"),
            other => panic!("{prim:?}: expected InvalidParameter({name}), got {other:?}"),
        }
    }
}

#[test]
fn a_buffer_too_small_is_refused_without_growing() {
    let p = planner(PlannerConfig::default());
    let mut small = PlannedTrajectory::with_capacity(10);
    let err = p
        .plan_into(
            &Primitive::DirectScoop { depth: 0.04 },
            &HOME_JOINTS,
            &mut small,
        )
        .unwrap_err();
    assert!(
        matches!(err, PlanError::CapacityExceeded { capacity: 10, .. }),
        "{err}"
    );
    assert!(small.is_empty());
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn planned_trajectories_respect_velocity_and_acceleration_limits(
        kind in 0usize..3,
        delta in 0.0f64..0.03,
        gamma in -PI..PI,
        depth in 0.015f64..0.055,
        push in 0.005f64..0.03,
        vmax in 0.3f64..3.0,
        amax in 0.5f64..8.0,
        dq in proptest::array::uniform6(-0.3f64..0.3),
    ) {
        let default = PlannerConfig::default();
        let cfg = PlannerConfig {
            joint_limits: JointLimits {
                max_velocity: [vmax; 6],
                max_acceleration: [amax; 6],
                ..default.joint_limits
            },
            ..default
        };
        let prim = match kind {
            0 => Primitive::WallGuidedScoop { delta, gamma },
            1 => Primitive::DirectScoop { depth },
            _ => Primitive::Align { delta: delta.min(0.025), gamma, push_distance: push },
        };
        let mut start = HOME_JOINTS;
        for (s, d) in start.iter_mut().zip(dq) {
            *s += d;
        }
        // A pose the arm cannot reach on its branch (singular wrist, workspace edge) is a
        // refusal naming the sample, never a trajectory; every trajectory is within limits.
        match planner(cfg).plan(&prim, &start) {
            Ok(traj) => {
                prop_assert_eq!(traj.sample(0.0).q, start);
                assert_within_limits(&traj, &cfg).map_err(TestCaseError::fail)?;
            }
            Err(PlanError::Sample { .. }) => {}
            Err(e) => return Err(TestCaseError::fail(format!("{prim:?}: {e}"))),
        }
    }
}

#[test]
fn the_fixed_scoop_turns_the_dish_level_by_the_papers_angle_within_the_limits() {
    let cfg = PlannerConfig::default();
    let p = planner(cfg);
    let traj = p.plan(&Primitive::FixedScoop, &HOME_JOINTS).unwrap();
    assert_within_limits(&traj, &cfg).unwrap();
    let arm = lava_kinematics::Ur5e {
        tool: cfg.tool.to_isometry(),
        ..lava_kinematics::Ur5e::default()
    };
    let n = 400;
    let poses: Vec<_> = (0..=n)
        .map(|i| arm.tool_pose(&traj.sample(traj.duration() * i as f64 / n as f64).q))
        .collect();
    // The sweep is where the tip is at its fixed height (the descent comes down to it).
    let low = poses
        .iter()
        .map(|p| p.translation.z)
        .fold(f64::INFINITY, f64::min);
    let sweep: Vec<_> = poses
        .iter()
        .filter(|p| p.translation.z < low + 1e-3)
        .collect();
    assert!(
        sweep.len() > n / 4,
        "a sweep at one height: {} samples",
        sweep.len()
    );
    let (first, last) = (sweep[0], sweep[sweep.len() - 1]);
    let turned = (last.rotation * first.rotation.inverse()).angle();
    assert!(
        (turned - 0.6).abs() < 0.02,
        "the spoon turned by {turned} rad, not 0.6"
    );
    let dish_up = |p: &nalgebra::Isometry3<f64>| (p.rotation * nalgebra::Vector3::x()).z;
    assert!(dish_up(first) < 0.9, "it starts tilted: {}", dish_up(first));
    assert!(
        dish_up(last) > 0.97,
        "it ends with the dish up: {}",
        dish_up(last)
    );
    let advance = (last.translation.vector - first.translation.vector)
        .xy()
        .norm();
    assert!(
        (advance - 0.04).abs() < 0.003,
        "the tip advanced {advance} m"
    );
    // The same path whatever the food: no parameters at all.
    let again = p.plan(&Primitive::FixedScoop, &HOME_JOINTS).unwrap();
    assert_eq!(again.sample(1.3).q, traj.sample(1.3).q);
}

#[test]
fn a_shallow_direct_scoop_keeps_its_clearance_over_the_curved_floor() {
    use lava_bc::planner::path_transform::primitive_tip_path;
    let tip_lows = |sag: f64| {
        let mut cfg = PlannerConfig::default();
        cfg.bowl.floor_sag = sag;
        let (path, _) =
            primitive_tip_path(library(), &cfg, &Primitive::DirectScoop { depth: 0.0 }).unwrap();
        // The lowest tip over the floor (worst clearance) and the lowest tip near the axis.
        let over = path
            .iter()
            .map(|p| {
                let t = p.translation.vector;
                t.z - cfg.bowl.floor_z(t.x.hypot(t.y))
            })
            .fold(f64::INFINITY, f64::min);
        let centre = path
            .iter()
            .filter(|p| p.translation.vector.x.abs() < 0.01)
            .map(|p| p.translation.z)
            .fold(f64::INFINITY, f64::min);
        (over, centre, cfg.bowl.floor_clearance)
    };
    let (over, centre, clearance) = tip_lows(0.003);
    assert!(
        over >= clearance - 1e-9,
        "the tip came {over} m over the curved floor (clearance {clearance})"
    );
    // Near the axis the floor is 2.5 to 3 mm lower than at its edge: so is the tip.
    let (_, flat_centre, _) = tip_lows(0.0);
    assert!(
        centre < flat_centre - 0.002,
        "over the curved floor the tip's lowest at the centre is {centre}, flat {flat_centre}"
    );
}

#[test]
fn a_slowed_plan_stretches_the_primitive_not_the_transit_and_keeps_the_limits() {
    // The joint limits already slow this stroke's demonstrated timing 1.78 times: twice the
    // demonstrated timing makes it 12 % longer.
    let cfg = PlannerConfig::default();
    let p = planner(cfg);
    let prim = Primitive::WallGuidedScoop {
        delta: 0.03,
        gamma: 0.5,
    };
    let bowl = cfg.bowl_pose;
    let mut out = p.new_buffer();
    let plain = p
        .plan_into_bowl(&prim, &bowl, &HOME_JOINTS, &mut out)
        .unwrap();
    let slowed = p
        .plan_into_bowl_slowed(&prim, &bowl, &HOME_JOINTS, &mut out, 2.0)
        .unwrap();
    assert_within_limits(&out, &cfg).unwrap();
    let part = |s: &lava_bc::PlanSummary| s.duration - s.transit_duration;
    assert!((slowed.transit_duration - plain.transit_duration).abs() < 1e-9);
    assert!(
        part(&slowed) > 1.1 * part(&plain) && slowed.primitive_time_scale == 1.0,
        "primitive {} s slowed, {} s plain",
        part(&slowed),
        part(&plain)
    );
    for bad in [0.5, f64::NAN] {
        assert!(
            p.plan_into_bowl_slowed(&prim, &bowl, &HOME_JOINTS, &mut out, bad)
                .is_err(),
            "{bad}"
        );
    }
}
