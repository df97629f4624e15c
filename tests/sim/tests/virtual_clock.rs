//! The simulated robot on a virtual clock: dynamics, limits, protective stop, the register
//! protocol and determinism, with no sockets and no wall clock.

use lava_config::SimConfig;
use lava_sim::arm::TargetViolation;
use lava_sim::program::{cmd, ProgramKind};
use lava_sim::robot::{
    ServoTarget, RUNTIME_PLAYING, RUNTIME_STOPPED, SAFETY_NORMAL, SAFETY_PROTECTIVE_STOP,
};
use lava_sim::Robot;
use proptest::prelude::*;

const LAVA_SCRIPT: &str = "# lava-control-program v1\ndef lava_control():\n  global LAVA_PERIOD = 0.002\n  global LAVA_LOOKAHEAD = 0.1\n  global LAVA_GAIN = 300\n  global LAVA_WATCHDOG_PERIODS = 25\n  global LAVA_STOP_DECELERATION = 4.0\nend\n";

fn running_robot() -> Robot {
    let mut r = Robot::new(SimConfig::default());
    assert!(matches!(
        r.load_script(LAVA_SCRIPT),
        Ok(ProgramKind::Lava(_))
    ));
    assert_eq!(r.runtime_state(), RUNTIME_PLAYING);
    r
}

/// One control period in which the client sends a servoj target.
fn servo_tick(r: &mut Robot, q: [f64; 6], lookahead: f64) {
    r.registers.input.int[0] = cmd::SERVOJ;
    r.note_command_written();
    r.queue_servo_target(ServoTarget {
        q,
        t: 0.002,
        lookahead,
        gain: 300.0,
    });
    r.step();
}

/// Streams a smooth ramp on joint 0 and returns (targets, actual) per tick.
fn ramp(r: &mut Robot, ticks: usize, lookahead: f64) -> (Vec<f64>, Vec<f64>) {
    let q0 = r.arm().q();
    let (mut targets, mut actual) = (Vec::new(), Vec::new());
    for k in 0..ticks {
        let t = k as f64 * 0.002;
        // Smooth start (0.5 rad/s^2), then constant speed 0.5 rad/s.
        let s = if t < 1.0 {
            0.25 * t * t
        } else {
            0.25 + 0.5 * (t - 1.0)
        };
        let mut q = q0;
        q[0] += s;
        servo_tick(r, q, lookahead);
        targets.push(q[0]);
        actual.push(r.arm().q()[0]);
    }
    (targets, actual)
}

/// The shift (in ticks) at which `actual` best matches `targets`: the arm's tracking lag.
fn lag_ticks(targets: &[f64], actual: &[f64], from: usize) -> usize {
    (0..200)
        .min_by(|&a, &b| {
            let err = |k: usize| -> f64 {
                (from..actual.len())
                    .map(|i| (actual[i] - targets[i - k]).powi(2))
                    .sum()
            };
            err(a).total_cmp(&err(b))
        })
        .unwrap()
}

#[test]
fn the_arm_lags_one_lookahead_time_plus_the_delay_cycles() {
    for lookahead in [0.05, 0.1, 0.2] {
        let mut r = running_robot();
        let (targets, actual) = ramp(&mut r, 2500, lookahead);
        let lag = lag_ticks(&targets, &actual, 1500);
        let expected = (lookahead / 0.002) as usize + SimConfig::default().servo_delay_cycles;
        assert!(
            lag.abs_diff(expected) <= 2,
            "lookahead {lookahead}: lag {lag} ticks, expected ~{expected}"
        );
        assert_eq!(r.counters().violations, 0);
    }
}

#[test]
fn a_target_needing_too_much_speed_protective_stops_and_only_unlock_clears_it() {
    let mut r = running_robot();
    let mut q = r.arm().q();
    q[1] += 0.01; // 5 rad/s in one period
    servo_tick(&mut r, q, 0.1);
    assert_eq!(r.safety_mode(), SAFETY_PROTECTIVE_STOP);
    assert_eq!(r.runtime_state(), RUNTIME_STOPPED);
    assert!(
        matches!(
            r.last_violation(),
            Some(TargetViolation::Speed { joint: 1, .. })
        ),
        "{:?}",
        r.last_violation()
    );
    assert!(r.safety_status_bits() & 0b100 != 0);
    for _ in 0..500 {
        r.step();
    }
    assert_eq!(
        r.safety_mode(),
        SAFETY_PROTECTIVE_STOP,
        "a protective stop never clears itself"
    );
    assert!(
        r.load_script(LAVA_SCRIPT).is_err(),
        "no program starts while protective-stopped"
    );
    r.unlock_protective_stop();
    assert_eq!(r.safety_mode(), SAFETY_NORMAL);
    assert!(r.load_script(LAVA_SCRIPT).is_ok());
}

#[test]
fn acceleration_nan_and_position_limits_are_checked_too() {
    let mut r = running_robot();
    let q0 = r.arm().q();
    // 1 rad/s from rest in one period: 500 rad/s^2.
    let mut q = q0;
    q[0] += 0.002;
    servo_tick(&mut r, q, 0.1);
    assert!(matches!(
        r.last_violation(),
        Some(TargetViolation::Acceleration { joint: 0, .. })
    ));

    let mut r = running_robot();
    let mut q = q0;
    q[4] = f64::NAN;
    servo_tick(&mut r, q, 0.1);
    assert!(matches!(
        r.last_violation(),
        Some(TargetViolation::NotFinite { joint: 4 })
    ));

    let cfg = SimConfig {
        home_q: [6.27, 0.0, 0.0, 0.0, 0.0, 0.0],
        ..SimConfig::default()
    };
    let mut r = Robot::new(cfg);
    r.load_script(LAVA_SCRIPT).unwrap();
    servo_tick(&mut r, [6.2834, 0.0, 0.0, 0.0, 0.0, 0.0], 0.1);
    assert!(matches!(
        r.last_violation(),
        Some(TargetViolation::Position { joint: 0, .. })
    ));
}

#[test]
fn one_shot_commands_signal_done_until_cleared_and_255_ends_the_program() {
    let mut r = running_robot();
    assert_eq!(r.registers.output.int[0], 1);
    r.registers.input.int[0] = cmd::SERVO_STOP;
    r.registers.input.double[0] = 10.0;
    r.note_command_written();
    r.step();
    assert_eq!(r.registers.output.int[0], 2);
    r.note_command_written();
    r.step();
    assert_eq!(
        r.registers.output.int[0], 2,
        "done stays until the client clears"
    );
    r.registers.input.int[0] = cmd::NONE;
    r.note_command_written();
    r.step();
    assert_eq!(r.registers.output.int[0], 1);
    r.registers.input.int[0] = cmd::STOP_SCRIPT;
    r.note_command_written();
    r.step();
    assert_eq!(r.runtime_state(), RUNTIME_STOPPED);
}

#[test]
fn the_watchdog_stops_a_program_whose_commands_stop() {
    let mut r = running_robot();
    for _ in 0..25 {
        r.step();
    }
    assert_eq!(r.runtime_state(), RUNTIME_PLAYING, "25 periods are allowed");
    for _ in 0..2 {
        r.step();
    }
    assert_eq!(r.runtime_state(), RUNTIME_STOPPED);
    assert_eq!(r.counters().watchdog_stops, 1);

    // ur_rtde's setWatchdog(10 Hz): 50 periods.
    let mut r = Robot::new(SimConfig::default());
    r.load_script("def rtde_control():\n  textmsg(1)\nend\n")
        .unwrap();
    r.registers.input.int[0] = cmd::SET_WATCHDOG;
    r.registers.input.double[0] = 10.0;
    r.note_command_written();
    r.step();
    for _ in 0..49 {
        r.step();
    }
    assert_eq!(r.runtime_state(), RUNTIME_PLAYING);
    for _ in 0..3 {
        r.step();
    }
    assert_eq!(r.runtime_state(), RUNTIME_STOPPED);
}

#[test]
fn scripts_are_recognised_or_refused_with_a_reason() {
    let mut r = Robot::new(SimConfig::default());
    let err = r
        .load_script("def wave():\n  movej([0,0,0,0,0,0])\nend\n")
        .unwrap_err();
    assert!(err.to_string().contains("def wave()"), "{err}");
    let bad = LAVA_SCRIPT.replace("LAVA_GAIN = 300", "LAVA_GAIN = 9000");
    let err = r.load_script(&bad).unwrap_err();
    assert!(
        err.to_string().contains("LAVA_GAIN") && err.to_string().contains("9000"),
        "{err}"
    );
    assert_eq!(r.runtime_state(), RUNTIME_STOPPED);
    assert_eq!(r.counters().scripts_refused, 2);
}

/// Tick, q, qd, safety mode, runtime state.
type Observation = (u64, [f64; 6], [f64; 6], i32, u32);

/// Runs a fixed scenario and returns every observable of every tick.
fn trace() -> Vec<Observation> {
    let mut r = running_robot();
    let mut out = Vec::new();
    let q0 = r.arm().q();
    for k in 0..1500 {
        let t = k as f64 * 0.002;
        let mut q = q0;
        for (j, x) in q.iter_mut().enumerate() {
            *x += 0.05 * (1.0 - (t * (1.0 + j as f64)).cos());
        }
        if k == 1200 {
            q[3] += 0.5; // a violation: protective stop
        }
        servo_tick(&mut r, q, 0.05);
        out.push((
            r.tick(),
            r.arm().q(),
            r.arm().qd(),
            r.safety_mode(),
            r.runtime_state(),
        ));
    }
    out
}

#[test]
fn same_inputs_same_trajectory_bit_for_bit() {
    let a = trace();
    let b = trace();
    assert_eq!(a.len(), b.len());
    for (x, y) in a.iter().zip(&b) {
        assert_eq!(x.0, y.0);
        for j in 0..6 {
            assert_eq!(x.1[j].to_bits(), y.1[j].to_bits());
            assert_eq!(x.2[j].to_bits(), y.2[j].to_bits());
        }
        assert_eq!((x.3, x.4), (y.3, y.4));
    }
    assert_eq!(a.last().unwrap().3, SAFETY_PROTECTIVE_STOP);
}

proptest! {
    /// Whatever targets arrive, the joints never exceed the speed or acceleration limits.
    #[test]
    fn joint_speed_and_acceleration_stay_within_limits(steps in prop::collection::vec(prop::array::uniform6(-0.004f64..0.004), 1..300)) {
        let cfg = SimConfig::default();
        let mut r = running_robot();
        let mut q = r.arm().q();
        for d in steps {
            for j in 0..6 { q[j] += d[j]; }
            servo_tick(&mut r, q, 0.03);
            if r.safety_mode() != SAFETY_NORMAL {
                r.unlock_protective_stop();
                r.load_script(LAVA_SCRIPT).unwrap();
                q = r.arm().q();
            }
            for j in 0..6 {
                prop_assert!(r.arm().qd()[j].abs() <= cfg.max_speed + 1e-12);
                prop_assert!(r.arm().qdd()[j].abs() <= cfg.max_acceleration + 1e-6);
            }
        }
    }
}
