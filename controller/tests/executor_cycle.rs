//! The executor, the plan worker and the safety filter together on a virtual clock, against
//! the simulator's own arm model and target check (`lava_sim::arm::Arm`).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use common::Rig;
use lava_bc::PlannerConfig;
use lava_config::{ControllerConfig, TransferHeading};
use lava_controller::executor::carry::heading;
use lava_controller::executor::{ExecutorOutput, Mode};
use lava_controller::safety::{SafetyFilter, SafetyOutput, Violation};
use lava_kinematics::{JointViolation, Ur5e, Vector3};
use lava_msg::{CommandRefusal, ControllerState, FaultCode, PrimitiveCommand};
use std::f64::consts::TAU;

const MAX_TICKS: u64 = 60 * 500;

fn dist(a: &[f64; 6], b: &[f64; 6]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// Until the executor waits at the observation pose and the arm (which follows servoj with a
/// lag) has settled there.
fn to_wait(rig: &mut Rig) {
    assert!(rig.run_until(MAX_TICKS, |r| r.executor.state()
        == ControllerState::WaitCommand
        && dist(&r.arm.q(), &r.cfg.executor.observation_q) < 1e-4));
}

/// How the dish is carried from the lift to the bite transfer: the least and most tilt of its
/// open side off the vertical, the least rise of its tip (rad), and the target tip at the end.
#[derive(Debug)]
struct Carry {
    tilt: (f64, f64),
    tip_rise: f64,
    end_tip: [f64; 3],
    end_yaw: f64,
}

fn carried(arm: &Ur5e, q: &[f64; 6], carry: &mut Carry) {
    let pose = arm.tool_pose(q);
    let dish_up = (pose.rotation * Vector3::x()).z.clamp(-1.0, 1.0);
    let tilt = dish_up.acos();
    carry.tilt = (carry.tilt.0.min(tilt), carry.tilt.1.max(tilt));
    carry.tip_rise = carry.tip_rise.min((pose.rotation * Vector3::z()).z.asin());
    let p = pose.translation.vector;
    carry.end_tip = [p.x, p.y, p.z];
    carry.end_yaw = heading(&pose.rotation).unwrap_or(f64::NAN);
}

fn cycle_carrying(rig: &mut Rig, cmd: PrimitiveCommand) -> ((Vec<ControllerState>, f64), Carry) {
    let arm = Ur5e {
        tool: PlannerConfig::default().tool.to_isometry(),
        ..Ur5e::default()
    };
    let mut carry = Carry {
        tilt: (f64::INFINITY, 0.0),
        tip_rise: f64::INFINITY,
        end_tip: [0.0; 3],
        end_yaw: f64::NAN,
    };
    let seq = cmd.header.sequence;
    let mut states = vec![rig.executor.state()];
    let mut end_q: Option<[f64; 6]> = None;
    let mut closest = f64::INFINITY;
    rig.tick(Some(&cmd));
    for _ in 0..MAX_TICKS {
        let s = rig.executor.state();
        if states.last() != Some(&s) {
            states.push(s);
        }
        if s == ControllerState::MoveToTransfer {
            carried(&arm, &rig.executor.target(), &mut carry);
        }
        if let Mode::Execute { ready, .. } = rig.executor.mode() {
            end_q = Some(ready.end_q);
        }
        if let Some(q) = end_q {
            closest = closest.min(dist(&rig.arm.q(), &q));
        }
        if rig.executor.report().last_finished == seq && s == ControllerState::WaitCommand {
            break;
        }
        let hb = rig
            .ticks
            .is_multiple_of(50)
            .then(|| PrimitiveCommand::heartbeat(rig.header(0)));
        rig.tick(hb.as_ref());
    }
    ((states, closest), carry)
}

/// A full cycle of `cmd` with the spoon pointing `heading` at the bite transfer;
/// `level_carry`: the planner found a carry that keeps the dish level (turning from the direct
/// scoop's heading to the taught one, every such path passes a wrist singularity: plain moves).
fn check_full_cycle(
    cmd: fn(&Rig) -> PrimitiveCommand,
    heading: TransferHeading,
    level_carry: bool,
) {
    check_cycle_of_bite(cmd, heading, level_carry, false);
}

/// [`check_full_cycle`], the command flagged a loose bite when `loose` (the carry then tipped
/// back by `loose_carry_tilt`).
fn check_cycle_of_bite(
    cmd: fn(&Rig) -> PrimitiveCommand,
    heading: TransferHeading,
    level_carry: bool,
    loose: bool,
) {
    let mut cfg = ControllerConfig::default();
    cfg.executor.transfer.heading = heading;
    let mut rig = Rig::with_config(cfg);
    to_wait(&mut rig);
    assert!(dist(&rig.arm.q(), &rig.cfg.executor.observation_q) < 1e-3);
    let c = if loose {
        cmd(&rig).loose_bite()
    } else {
        cmd(&rig)
    };
    let ((states, closest), carry) = cycle_carrying(&mut rig, c);
    use ControllerState::*;
    assert_eq!(
        states,
        vec![
            WaitCommand,
            Planning,
            Execute,
            Lift,
            MoveToTransfer,
            Transfer,
            Return,
            WaitCommand
        ],
        "refusal {:?}",
        rig.executor.report().refusal
    );
    let report = rig.executor.report();
    assert_eq!(report.last_finished, c.header.sequence);
    assert_eq!(report.scoops, 1);
    assert_eq!(report.refusal, None);
    assert!(
        closest < 0.01,
        "arm came within {closest} rad of the planned end pose"
    );
    // The carry keeps the dish level and tipped back (carry_tilt, or loose_carry_tilt) the
    // whole way, within a degree between the via points, and ends at the bite-transfer tip.
    let tilt = if loose {
        rig.cfg.executor.loose_carry_tilt
    } else {
        rig.cfg.executor.carry_tilt
    };
    let degree = 1f64.to_radians();
    let level = carry.tilt.0 > tilt - degree && carry.tilt.1 < tilt + degree;
    assert_eq!(level, level_carry, "{carry:?}");
    assert_eq!(carry.tip_rise > tilt - degree, level_carry, "{carry:?}");
    let want = rig.cfg.executor.transfer.tip;
    if heading == TransferHeading::Taught && level_carry {
        let yaw = (carry.end_yaw - rig.cfg.executor.transfer.yaw).rem_euclid(TAU);
        assert!(
            yaw.min(TAU - yaw) < 1e-6,
            "arrives at heading {}",
            carry.end_yaw
        );
    }
    let off = (0..3)
        .map(|i| (carry.end_tip[i] - want[i]).abs())
        .fold(0.0, f64::max);
    assert!(
        off < 1e-4,
        "carry ends {off} m off the transfer tip: {carry:?}"
    );
    assert_eq!(rig.sim_violations, 0);
    assert_eq!(
        rig.filter.fault(),
        FaultCode::None,
        "{:?}",
        rig.filter.violation()
    );
    // Settle: the arm ends at the observation pose.
    rig.run_until(200, |_| false);
    assert!(dist(&rig.arm.q(), &rig.cfg.executor.observation_q) < 1e-3);
}

#[test]
fn a_loose_bite_is_carried_tipped_back_further() {
    let cmd = |r: &Rig| PrimitiveCommand::wall_guided_scoop(r.header(1), 0.03, 0.5);
    let exec = ControllerConfig::default().executor;
    assert!(exec.loose_carry_tilt > exec.carry_tilt + 2f64.to_radians());
    check_cycle_of_bite(cmd, TransferHeading::Taught, true, true);
    check_cycle_of_bite(cmd, TransferHeading::Scoop, true, true);
}

/// Ticks `cmd`'s primitive runs (in Execute) from the observation pose.
fn execute_ticks(cmd: fn(&Rig) -> PrimitiveCommand, fragile: bool) -> u64 {
    let mut rig = Rig::new();
    to_wait(&mut rig);
    let c = if fragile {
        cmd(&rig).fragile()
    } else {
        cmd(&rig)
    };
    rig.tick(Some(&c));
    let mut ticks = 0;
    for _ in 0..MAX_TICKS {
        match rig.executor.state() {
            ControllerState::Execute => ticks += 1,
            ControllerState::Lift => break,
            _ => {}
        }
        let hb = rig
            .ticks
            .is_multiple_of(50)
            .then(|| PrimitiveCommand::heartbeat(rig.header(0)));
        rig.tick(hb.as_ref());
    }
    ticks
}

#[test]
fn a_fragile_primitive_runs_slower() {
    let slow = ControllerConfig::default().executor.fragile_slow_down;
    assert!(slow >= 1.5, "{slow}");
    let cmd = |r: &Rig| PrimitiveCommand::wall_guided_scoop(r.header(1), 0.03, 0.5);
    let (plain, fragile) = (execute_ticks(cmd, false), execute_ticks(cmd, true));
    assert!(plain > 100, "{plain}");
    // The demonstrated timing is slowed before the joint limits, which slow this stroke
    // already, and the transit is not: 12 % longer in all here.
    assert!(
        fragile as f64 > 1.1 * plain as f64,
        "fragile {fragile} ticks, plain {plain}"
    );
}

#[test]
fn wall_guided_scoop_runs_a_full_cycle() {
    let cmd = |r: &Rig| PrimitiveCommand::wall_guided_scoop(r.header(1), 0.03, 0.5);
    check_full_cycle(cmd, TransferHeading::Scoop, true);
    check_full_cycle(cmd, TransferHeading::Taught, true);
}

/// A stroke toward the wall at 135 degrees to the scoop heading (a sparse last layer's, a
/// jelly bowl's turned heading) is still carried level: from its heading the level carry takes
/// 2.6 times the plain moves, within `carry::MAX_CARRY_SLOWDOWN`.
#[test]
fn a_stroke_at_a_turned_heading_is_still_carried_level() {
    let cmd = |r: &Rig| PrimitiveCommand::wall_guided_scoop(r.header(1), 0.0, -0.785);
    check_full_cycle(cmd, TransferHeading::Scoop, true);
}

#[test]
fn align_runs_a_full_cycle() {
    let cmd = |r: &Rig| PrimitiveCommand::align(r.header(1), 0.03, 1.0, 0.02);
    check_full_cycle(cmd, TransferHeading::Scoop, true);
    check_full_cycle(cmd, TransferHeading::Taught, true);
}

#[test]
fn direct_scoop_runs_a_full_cycle() {
    let cmd = |r: &Rig| PrimitiveCommand::direct_scoop(r.header(1), 0.03);
    check_full_cycle(cmd, TransferHeading::Scoop, true);
    check_full_cycle(cmd, TransferHeading::Taught, false);
}

#[test]
fn a_command_during_execution_waits_its_turn() {
    let mut rig = Rig::new();
    to_wait(&mut rig);
    let a = PrimitiveCommand::direct_scoop(rig.header(1), 0.03);
    rig.tick(Some(&a));
    assert!(rig.run_until(MAX_TICKS, |r| r.executor.state()
        == ControllerState::Execute));
    let b = PrimitiveCommand::direct_scoop(rig.header(2), 0.02);
    rig.tick(Some(&b));
    assert_eq!(rig.executor.report().executing, 1);
    assert!(rig.run_until(MAX_TICKS, |r| r.executor.report().executing == 2));
    assert_eq!(rig.executor.report().last_finished, 1);
    assert!(rig.run_until(MAX_TICKS, |r| r.executor.report().last_finished == 2));
    assert_eq!(rig.executor.report().scoops, 2);
    assert_eq!(rig.sim_violations, 0);
}

#[test]
fn invalid_commands_are_refused_with_their_reason() {
    let mut rig = Rig::new();
    to_wait(&mut rig);
    let mut unknown = PrimitiveCommand::bowl_done(rig.header(3));
    unknown.kind = 42;
    let mut stale = PrimitiveCommand::direct_scoop(rig.header(4), 0.03);
    stale.header.capture_ns -= 10_000_000_000;
    let cases = [
        (
            PrimitiveCommand::wall_guided_scoop(rig.header(1), f64::NAN, 0.5),
            CommandRefusal::NotFinite,
        ),
        (
            PrimitiveCommand::direct_scoop(rig.header(2), 3.0),
            CommandRefusal::OutOfRange,
        ),
        (unknown, CommandRefusal::UnknownKind),
        (stale, CommandRefusal::Stale),
    ];
    for (cmd, why) in cases {
        rig.tick(Some(&cmd));
        let r = rig.executor.report();
        assert_eq!(
            (r.last_refused, r.refusal),
            (cmd.header.sequence, Some(why))
        );
        assert_eq!(rig.executor.state(), ControllerState::WaitCommand);
    }
    // A parameter the message check allows but the planner cannot reach.
    let unreachable = PrimitiveCommand::wall_guided_scoop(rig.header(5), 0.09, 0.5);
    rig.tick(Some(&unreachable));
    assert!(rig.run_until(500, |r| r.executor.report().last_refused == 5));
    assert_eq!(
        rig.executor.report().refusal,
        Some(CommandRefusal::PlanFailed)
    );
    assert_eq!(rig.executor.state(), ControllerState::WaitCommand);
    assert_eq!(rig.executor.report().scoops, 0);
    assert_eq!(rig.sim_violations, 0);
}

#[test]
fn bowl_done_is_reported_done() {
    let mut rig = Rig::new();
    to_wait(&mut rig);
    rig.tick(Some(&PrimitiveCommand::bowl_done(rig.header(9))));
    assert_eq!(rig.executor.state(), ControllerState::Done);
    assert_eq!(rig.executor.report().last_finished, 9);
}

#[test]
fn silence_while_waiting_is_reported_as_vision_stale_and_the_arm_holds() {
    let mut rig = Rig::new();
    to_wait(&mut rig);
    let hold = rig.executor.target();
    for _ in 0..600 {
        let out = rig.tick(None);
        assert_eq!(out, SafetyOutput::Servo(hold));
    }
    assert!(rig.executor.report().vision_stale);
    rig.tick(Some(&PrimitiveCommand::heartbeat(rig.header(1))));
    assert!(!rig.executor.report().vision_stale);
}

#[test]
fn a_committed_trajectory_completes_without_vision() {
    let mut rig = Rig::new();
    to_wait(&mut rig);
    rig.tick(Some(&PrimitiveCommand::direct_scoop(rig.header(1), 0.03)));
    for _ in 0..MAX_TICKS {
        if rig.executor.report().last_finished == 1 {
            break;
        }
        rig.tick(None);
    }
    assert_eq!(rig.executor.report().last_finished, 1);
    assert_eq!(rig.sim_violations, 0);
}

#[test]
fn a_protective_stop_mid_trajectory_stops_for_good() {
    let mut rig = Rig::new();
    to_wait(&mut rig);
    rig.tick(Some(&PrimitiveCommand::direct_scoop(rig.header(1), 0.03)));
    assert!(rig.run_until(MAX_TICKS, |r| r.executor.state()
        == ControllerState::Execute));
    rig.run_until(100, |_| false);
    let out = rig.executor.step(
        rig.now_ns,
        &{
            let mut s = rig.state;
            s.safety_mode = 3;
            s
        },
        None,
    );
    assert_eq!(out, ExecutorOutput::Stop);
    let mut s = rig.state;
    s.safety_mode = 3;
    assert_eq!(rig.filter.filter(&s, out), SafetyOutput::Stop);
    assert_eq!(rig.filter.fault(), FaultCode::ProtectiveStop);
    // Back to normal: neither resumes.
    for _ in 0..100 {
        assert_eq!(rig.tick(None), SafetyOutput::Stop);
    }
    assert_eq!(rig.executor.state(), ControllerState::Faulted);
    assert_eq!(rig.sim_violations, 0);
}

#[test]
fn a_violating_target_becomes_a_controlled_stop_within_limits() {
    let mut rig = Rig::new();
    to_wait(&mut rig);
    rig.tick(Some(&PrimitiveCommand::direct_scoop(rig.header(1), 0.03)));
    assert!(rig.run_until(MAX_TICKS, |r| r.executor.state()
        == ControllerState::Execute));
    rig.run_until(300, |_| false);
    let state = rig.state;
    let filter: &mut SafetyFilter = &mut rig.filter;
    let mut jump = rig.executor.target();
    jump[0] += 0.05;
    let first = filter.filter(&state, ExecutorOutput::Servo(jump));
    assert!(filter.is_stopping());
    assert!(
        matches!(
            filter.violation(),
            Some(Violation::Joint(JointViolation::Velocity { joint: 0, .. }))
        ),
        "{:?}",
        filter.violation()
    );
    assert_ne!(first, SafetyOutput::Servo(jump));
    // The stop's own targets pass the simulator's check, and it ends faulted.
    let mut out = first;
    let mut ticks = 0;
    while let SafetyOutput::Servo(q) = out {
        assert!(rig.arm.check_target(&q, 0.002).is_ok());
        rig.arm.servo(q, lava_sim::arm::ServoLaw::new(300.0, 0.1));
        assert!(rig.arm.step().is_ok());
        out = rig.filter.filter(&state, ExecutorOutput::Servo(jump));
        ticks += 1;
        assert!(ticks < 1000);
    }
    assert!(rig.filter.is_faulted());
    assert_eq!(rig.filter.fault(), FaultCode::SafetyLimit);
    assert_eq!(
        rig.filter.filter(&state, ExecutorOutput::Hold(jump)),
        SafetyOutput::Stop
    );
}

#[test]
fn a_target_outside_the_workspace_box_is_refused() {
    let mut cfg = lava_config::ControllerConfig::default();
    cfg.limits.tip_max[2] = 0.2; // the observation pose's tip is higher than this
    let mut rig = Rig::with_config(cfg);
    rig.run_until(MAX_TICKS, |r| r.filter.is_faulted());
    assert_eq!(rig.filter.violation(), Some(Violation::Workspace));
    assert_eq!(rig.sim_violations, 0);
}

/// Largest joint acceleration along `m`, by second differences at 2 ms.
fn peak_acceleration(m: &lava_bc::via_move::ViaMove) -> f64 {
    let dt = 0.002;
    let steps = (m.duration() / dt) as usize;
    (1..steps)
        .map(|i| {
            let t = i as f64 * dt;
            let (a, b, c) = (m.at(t - dt), m.at(t), m.at(t + dt));
            (0..6)
                .map(|j| ((a[j] - 2.0 * b[j] + c[j]) / (dt * dt)).abs())
                .fold(0.0, f64::max)
        })
        .fold(0.0, f64::max)
}

#[test]
fn the_lift_and_the_carry_keep_the_carry_acceleration_not_the_move_acceleration() {
    use lava_controller::executor::carry::{Bite, CarryPace};
    let plan = |move_acc: f64, carry_acc: f64| {
        let mut cfg = ControllerConfig::default();
        cfg.executor.move_acceleration = move_acc;
        cfg.executor.carry_acceleration = carry_acc;
        let rig = Rig::with_config(cfg);
        let from = rig.cfg.executor.observation_q;
        rig.worker
            .plan_lift_and_carry(&from, Bite::Settled, CarryPace::Normal)
            .expect("a lift and a carry from the observation pose")
    };
    let (lift, carry) = plan(0.7, 0.7);
    let (lift_m, carry_m) = plan(2.0, 0.7);
    assert_eq!(
        lift_m.duration(),
        lift.duration(),
        "move_acceleration changed the lift"
    );
    assert_eq!(
        carry_m.duration(),
        carry.duration(),
        "move_acceleration changed the carry"
    );
    let (lift_c, carry_c) = plan(0.7, 0.35);
    assert_slower_within((&lift, &carry), (&lift_c, &carry_c), 0.35);
}

/// The `slow` lift and carry each take longer than the `fast` ones, and keep `limit` (rad/s^2).
fn assert_slower_within(
    fast: (&lava_bc::via_move::ViaMove, &lava_bc::via_move::ViaMove),
    slow: (&lava_bc::via_move::ViaMove, &lava_bc::via_move::ViaMove),
    limit: f64,
) {
    for (leg, f, s) in [("lift", fast.0, slow.0), ("carry", fast.1, slow.1)] {
        assert!(s.duration() > f.duration(), "{leg}: {} s", s.duration());
        let peak = peak_acceleration(s);
        assert!(peak <= limit * 1.05, "{leg}: {peak} rad/s^2");
    }
}

#[test]
fn a_bite_flagged_for_a_gentle_carry_keeps_the_gentle_carry_acceleration() {
    use lava_controller::executor::carry::{Bite, CarryPace};
    let rig = Rig::with_config(ControllerConfig::default());
    let exec = rig.cfg.executor;
    assert!(exec.gentle_carry_acceleration < exec.carry_acceleration);
    let from = exec.observation_q;
    let plan = |pace| {
        rig.worker
            .plan_lift_and_carry(&from, Bite::Settled, pace)
            .expect("a lift and a carry from the observation pose")
    };
    let (lift, carry) = plan(CarryPace::Normal);
    let (lift_g, carry_g) = plan(CarryPace::Gentle);
    assert_slower_within(
        (&lift, &carry),
        (&lift_g, &carry_g),
        exec.gentle_carry_acceleration,
    );
}

/// The straight lift the executor makes in place of a planned `lift` displaced 0.1 rad off the
/// trajectory's end (never from the worker) for a bite flagged `gentle` or not.
fn replaced_lift(gentle: bool) -> lava_bc::via_move::ViaMove {
    use lava_bc::min_jerk::MinJerkMove;
    use lava_bc::via_move::ViaMove;
    let mut rig = Rig::new();
    to_wait(&mut rig);
    let cmd = PrimitiveCommand::wall_guided_scoop(rig.header(1), 0.03, 0.5);
    let cmd = if gentle { cmd.gentle_carry() } else { cmd };
    rig.tick_with(Some(&cmd), false);
    let worker = rig.worker.clone();
    assert!(rig.handoff.serve(|req, buffer| {
        let mut ready = worker.plan(req, buffer)?;
        let mut from = ready.end_q;
        from[0] += 0.1;
        ready.lift = ViaMove::straight(&MinJerkMove {
            from,
            to: ready.lift.end(),
            duration: 0.2,
        });
        Some(ready)
    }));
    for _ in 0..MAX_TICKS {
        if let Mode::Move {
            stage: ControllerState::Lift,
            motion,
            ..
        } = rig.executor.mode()
        {
            return *motion;
        }
        let hb = rig
            .ticks
            .is_multiple_of(50)
            .then(|| PrimitiveCommand::heartbeat(rig.header(0)));
        rig.tick_with(hb.as_ref(), false);
    }
    panic!("never lifted: {:?}", rig.executor.state());
}

#[test]
fn a_lift_the_executor_replaces_keeps_the_bites_carry_acceleration() {
    let exec = ControllerConfig::default().executor;
    let (normal, gentle) = (replaced_lift(false), replaced_lift(true));
    for m in [&normal, &gentle] {
        assert!(m.duration() > 0.2, "the displaced 0.2 s lift was kept");
    }
    assert!(peak_acceleration(&normal) <= exec.carry_acceleration * 1.05);
    let peak = peak_acceleration(&gentle);
    assert!(
        peak <= exec.gentle_carry_acceleration * 1.05,
        "{peak} rad/s^2"
    );
    assert!(gentle.duration() > normal.duration());
}
