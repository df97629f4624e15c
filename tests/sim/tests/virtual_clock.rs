//! The simulated robot on a virtual clock: the servo law (lag against lookahead and gain,
//! clamping at 180 deg/s, the protective-stop criterion), limits, the register protocol and
//! determinism, with no sockets and no wall clock.

use lava_config::SimConfig;
use lava_kinematics::JointViolation;
use lava_rtde::register_protocol::{cmd, state};
use lava_rtde::robot_modes::{
    RUNTIME_PLAYING, RUNTIME_STOPPED, SAFETY_MODE_NORMAL as SAFETY_NORMAL,
    SAFETY_MODE_PROTECTIVE_STOP as SAFETY_PROTECTIVE_STOP,
};
use lava_sim::arm::TargetViolation;
use lava_sim::program::ProgramKind;
use lava_sim::robot::ServoTarget;
use lava_sim::Robot;
use proptest::prelude::*;

/// A LAVA control program: its header is all the simulator reads.
const LAVA_SCRIPT: &str = "# lava-control-program v1 period=0.002000 lookahead=0.100000 gain=300.000000 watchdog_periods=25 stop_deceleration=4.000000\ndef lava_control():\nend\n";

fn running_robot() -> Robot {
    let mut r = Robot::new(SimConfig::default());
    assert!(matches!(
        r.load_script(LAVA_SCRIPT),
        Ok(ProgramKind::Lava(_))
    ));
    assert_eq!(r.runtime_state(), RUNTIME_PLAYING);
    assert_eq!(r.registers.output.int[0], state::ARMING);
    // The program arms on the first pass that sees "none" in the command register.
    r.registers.input.int[0] = cmd::NONE;
    r.note_command_written();
    r.step();
    assert_eq!(r.registers.output.int[0], state::READY);
    r
}

/// A robot running ur_rtde's control script, which servoes with each command's own gain and
/// lookahead time.
fn ur_rtde_robot() -> Robot {
    let mut r = Robot::new(SimConfig::default());
    assert_eq!(
        r.load_script("def rtde_control():\n  textmsg(1)\nend\n"),
        Ok(ProgramKind::UrRtde)
    );
    r
}

/// One control period in which the client sends a servoj target (gain 300).
fn servo_tick(r: &mut Robot, q: [f64; 6], lookahead: f64) {
    servo_tick_with(r, q, lookahead, 300.0);
}

/// One control period in which the client sends a servoj target.
fn servo_tick_with(r: &mut Robot, q: [f64; 6], lookahead: f64, gain: f64) {
    r.registers.input.int[0] = cmd::SERVOJ;
    r.note_command_written();
    r.queue_servo_target(ServoTarget {
        q,
        t: 0.002,
        lookahead,
        gain,
    });
    r.step();
}

/// `ticks` periods holding the target `q`.
fn hold(r: &mut Robot, q: [f64; 6], lookahead: f64, ticks: usize) {
    for _ in 0..ticks {
        servo_tick(r, q, lookahead);
    }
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
        let mut r = ur_rtde_robot();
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
fn a_jump_servoj_cannot_follow_protective_stops_and_only_unlock_clears_it() {
    let mut r = running_robot();
    let mut q = r.arm().q();
    q[1] += 1.5; // 750 rad/s in one period
    servo_tick(&mut r, q, 0.1);
    assert_eq!(r.safety_mode(), SAFETY_PROTECTIVE_STOP);
    assert_eq!(r.runtime_state(), RUNTIME_STOPPED);
    assert!(
        matches!(
            r.last_violation(),
            Some(TargetViolation::Refused(JointViolation::Velocity {
                joint: 1,
                ..
            }))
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
fn the_stop_criterion_is_the_jump_speed_factor_times_the_joint_speed_limit() {
    let cfg = SimConfig::default();
    let limit = cfg.max_speed * cfg.target_speed_factor * 0.002;
    for (jump, stops) in [(0.98 * limit, false), (1.02 * limit, true)] {
        let mut r = running_robot();
        let mut q = r.arm().q();
        q[2] += jump;
        servo_tick(&mut r, q, 0.1);
        assert_eq!(
            r.safety_mode() == SAFETY_PROTECTIVE_STOP,
            stops,
            "a jump of {jump:.4} rad (limit {limit:.4}): {:?}",
            r.last_violation()
        );
        if !stops {
            hold(&mut r, q, 0.1, 500);
            assert!((r.arm().q()[2] - q[2]).abs() < 1e-3, "the jump is followed");
        }
    }
}

#[test]
fn a_deviation_above_the_bound_protective_stops() {
    // A 4 rad/s ramp: the arm follows at 180 deg/s and falls further behind each period.
    let cfg = SimConfig::default();
    let mut r = running_robot();
    let q0 = r.arm().q();
    let mut stopped_at = None;
    for k in 1..=2000 {
        let mut q = q0;
        q[0] += 4.0 * 0.002 * k as f64;
        servo_tick(&mut r, q, 0.1);
        if r.safety_mode() == SAFETY_PROTECTIVE_STOP {
            stopped_at = Some((k, q[0] - r.arm().q()[0]));
            break;
        }
    }
    let (k, lag) = stopped_at.expect("no protective stop for a stream faster than the arm");
    assert!(
        matches!(
            r.last_violation(),
            Some(TargetViolation::Deviation { joint: 0, .. })
        ),
        "{:?}",
        r.last_violation()
    );
    assert!(
        (lag - cfg.max_deviation).abs() < 0.02,
        "stopped at tick {k} with a lag of {lag:.4} rad"
    );
}

#[test]
fn joint_speed_is_clamped_at_180_deg_per_s() {
    let cfg = SimConfig::default();
    let mut r = running_robot();
    let q0 = r.arm().q();
    let mut peak: f64 = 0.0;
    for k in 1..=150 {
        // A 3.5 rad/s ramp (above 180 deg/s) for 0.3 s: the arm runs at its limit.
        let mut q = q0;
        q[0] += 3.5 * 0.002 * k as f64;
        servo_tick(&mut r, q, 0.05);
        peak = peak.max(r.arm().qd()[0].abs());
    }
    assert_eq!(r.safety_mode(), SAFETY_NORMAL);
    assert_eq!(
        peak, cfg.max_speed,
        "the joint speed saturates at the limit"
    );
    assert!((r.arm().qd()[0] - std::f64::consts::PI).abs() < 1e-12);
}

/// ur_rtde's README servoj example: 0.001 rad per 2 ms period on joints 0 and 1, from rest.
#[test]
fn a_velocity_step_is_followed_one_lookahead_behind() {
    let mut r = running_robot();
    let q0 = r.arm().q();
    let mut lags = Vec::new();
    for k in 1..=1000 {
        let mut q = q0;
        q[0] += 0.001 * k as f64;
        q[1] += 0.001 * k as f64;
        servo_tick(&mut r, q, 0.1);
        lags.push(q[0] - r.arm().q()[0]);
    }
    assert_eq!(r.safety_mode(), SAFETY_NORMAL);
    assert_eq!(r.counters().violations, 0);
    let moved = r.arm().q()[1] - q0[1];
    assert!((0.9..=1.0).contains(&moved), "joint 1 moved {moved:.4} rad");
    // 0.5 rad/s times (lookahead + 2 delay cycles) = 0.052 rad.
    let lag = lags[lags.len() - 1];
    assert!((lag - 0.052).abs() < 0.003, "lag {lag:.4} rad");
}

/// A sine started at full speed (0.3 rad, 0.5 Hz: 0.94 rad/s at t = 0), then a held target.
#[test]
fn a_sine_started_at_full_speed_is_followed_and_a_held_target_settles() {
    let mut r = running_robot();
    let q0 = r.arm().q();
    let w = std::f64::consts::PI;
    let mut q = q0;
    for k in 1..=1500 {
        q = q0;
        q[0] += 0.3 * (w * 0.002 * k as f64).sin();
        servo_tick(&mut r, q, 0.1);
        assert_eq!(r.safety_mode(), SAFETY_NORMAL, "stopped at tick {k}");
    }
    hold(&mut r, q, 0.1, 500);
    assert!((r.arm().q()[0] - q[0]).abs() < 0.01);
}

/// Tracking error of the README servoj stream for a servo law.
fn tracking_error(gain: f64, lookahead: f64) -> f64 {
    let mut r = ur_rtde_robot();
    let q0 = r.arm().q();
    let mut worst: f64 = 0.0;
    for k in 1..=1000 {
        let mut q = q0;
        q[0] += 0.3 * (std::f64::consts::PI * 0.002 * k as f64).sin();
        servo_tick_with(&mut r, q, lookahead, gain);
        worst = worst.max((q[0] - r.arm().q()[0]).abs());
    }
    assert_eq!(r.safety_mode(), SAFETY_NORMAL);
    worst
}

#[test]
fn a_higher_gain_and_a_shorter_lookahead_track_closer() {
    let default = tracking_error(300.0, 0.1);
    let tight = tracking_error(1000.0, 0.05);
    assert!(
        tight < 0.6 * default,
        "gain 1000 / lookahead 0.05: {tight:.4} rad, defaults: {default:.4} rad"
    );
    // The gain alone matters too: the lag of a ramp is the lookahead, but the transient
    // of a velocity step settles faster with a higher gain.
    assert!(tracking_error(1000.0, 0.1) < tracking_error(300.0, 0.1));
}

#[test]
fn gain_and_lookahead_are_honoured_per_command_within_servoj_ranges() {
    let mut r = ur_rtde_robot();
    let q = r.arm().q();
    servo_tick_with(&mut r, q, 0.05, 1200.0);
    let law = r.arm().servo_law().unwrap();
    assert_eq!((law.gain, law.lookahead), (1200.0, 0.05));
    servo_tick_with(&mut r, q, 0.5, 5.0);
    let law = r.arm().servo_law().unwrap();
    assert_eq!((law.gain, law.lookahead), (100.0, 0.2));
}

#[test]
fn lavas_program_servoes_with_its_headers_numbers_whatever_the_registers_say() {
    let mut r = running_robot();
    let q = r.arm().q();
    servo_tick_with(&mut r, q, 0.05, 1200.0);
    let law = r.arm().servo_law().unwrap();
    assert_eq!((law.gain, law.lookahead), (300.0, 0.1));
}

#[test]
fn a_nan_or_a_target_beyond_the_joint_limit_is_refused() {
    let mut r = running_robot();
    let q0 = r.arm().q();
    let mut q = q0;
    q[4] = f64::NAN;
    servo_tick(&mut r, q, 0.1);
    assert!(matches!(
        r.last_violation(),
        Some(TargetViolation::Refused(JointViolation::NotFinite {
            joint: 4
        }))
    ));

    let cfg = SimConfig {
        home_q: [6.27, 0.0, 0.0, 0.0, 0.0, 0.0],
        ..SimConfig::default()
    };
    let mut r = Robot::new(cfg);
    r.load_script(LAVA_SCRIPT).unwrap();
    r.step(); // arms: the command register holds "none"
    servo_tick(&mut r, [6.2834, 0.0, 0.0, 0.0, 0.0, 0.0], 0.1);
    assert!(matches!(
        r.last_violation(),
        Some(TargetViolation::Refused(JointViolation::Position {
            joint: 0,
            ..
        }))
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
fn lavas_program_acts_on_no_command_left_from_an_earlier_session() {
    let mut r = Robot::new(SimConfig::default());
    // The previous controller's last words: stop the program, and a far servoj target.
    r.registers.input.int[0] = cmd::STOP_SCRIPT;
    r.load_script(LAVA_SCRIPT).unwrap();
    let q0 = r.arm().q();
    for _ in 0..10 {
        r.step();
    }
    assert_eq!(r.runtime_state(), RUNTIME_PLAYING, "a stale stop ended it");
    assert_eq!(r.registers.output.int[0], state::ARMING);
    let mut far = q0;
    far[0] += 0.3;
    hold(&mut r, far, 0.1, 50);
    assert_eq!(r.arm().q(), q0, "a stale servoj target moved the arm");
    assert_eq!(r.registers.output.int[0], state::ARMING);
    r.registers.input.int[0] = cmd::NONE;
    r.note_command_written();
    r.step();
    assert_eq!(r.registers.output.int[0], state::READY);
}

#[test]
fn the_watchdog_stops_a_program_whose_commands_stop() {
    let mut r = running_robot();
    r.note_command_written(); // the client's last write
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
    let bad = LAVA_SCRIPT.replace("gain=300.000000", "gain=9000");
    let err = r.load_script(&bad).unwrap_err();
    assert!(
        err.to_string().contains("gain") && err.to_string().contains("9000"),
        "{err}"
    );
    // The body is not read: only the header decides (numbers in the body are not parsed).
    let body_only =
        "# lava-control-program v1\ndef lava_control():\n  global LAVA_GAIN = 300\nend\n";
    let err = r.load_script(body_only).unwrap_err();
    assert!(err.to_string().contains("period is missing"), "{err}");
    assert_eq!(r.runtime_state(), RUNTIME_STOPPED);
    assert_eq!(r.counters().scripts_refused, 3);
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
