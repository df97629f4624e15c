//! `lava-controller servo-test`: streams a smooth joint trajectory at the servo rate for a
//! given time and counts late and missed cycles — the link check a user runs first.
//!
//! The loop wakes at absolute deadlines; a cycle is *late* when it wakes more than half a
//! period after its deadline, and a deadline is *missed* when the loop wakes after the next
//! one. The trajectory's clock advances one period per target sent, never per deadline: after
//! a miss the motion is delayed, not made to jump, so the targets the arm sees always respect
//! the speed and acceleration of the planned motion.

use crate::link::{LinkError, RobotLink, ServoCommand};
use crate::rt::clock;
use lava_config::ControllerConfig;
use std::time::Duration;

/// Amplitude of the test motion on joints 0 and 5, rad.
pub const AMPLITUDE: f64 = 0.15;
/// Period of one back-and-forth of the test motion, s.
pub const MOTION_PERIOD: f64 = 4.0;

/// What a servo test measured.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ServoTestReport {
    /// Cycles run.
    pub cycles: u64,
    /// Cycles that woke more than half a period late.
    pub late: u64,
    /// Deadlines skipped because a cycle woke after the next one.
    pub missed: u64,
    /// Worst wake-up lateness, µs.
    pub worst_late_us: f64,
    /// State packages received.
    pub packages: u64,
    /// Largest |target - actual| over the stream's second half, rad.
    pub max_tracking_error: f64,
    /// Largest |actual - start| on joint 0, rad.
    pub moved: f64,
}

/// The test target at time `t` from the start pose `q0`: a smooth bump (zero speed at the
/// start) on joints 0 and 5.
pub fn target(q0: &[f64; 6], t: f64) -> [f64; 6] {
    let s = AMPLITUDE * 0.5 * (1.0 - (std::f64::consts::TAU * t / MOTION_PERIOD).cos());
    let mut q = *q0;
    q[0] += s;
    q[5] -= s;
    q
}

/// Opens the link, streams for `duration`, closes the program.
pub fn run(cfg: &ControllerConfig, duration: Duration) -> Result<ServoTestReport, LinkError> {
    let mut link = RobotLink::open(cfg)?;
    let report = stream(&mut link, cfg, duration)?;
    link.close(cfg.robot.timeout)?;
    Ok(report)
}

fn stream(
    link: &mut RobotLink,
    cfg: &ControllerConfig,
    duration: Duration,
) -> Result<ServoTestReport, LinkError> {
    let period_ns = (cfg.servo.period_s * 1e9) as u64;
    let total = (duration.as_secs_f64() / cfg.servo.period_s) as u64;
    let q0 = link.rtde.state().actual_q;
    let packages0 = link.rtde.packages();
    let mut report = ServoTestReport::default();
    let start = clock::now_ns() + period_ns;
    let mut k = 0u64;
    let mut cycle = 0u64;
    let lag_cycles = ((cfg.servo.lookahead_time / cfg.servo.period_s) as u64).max(1);
    while k < total {
        let deadline = start + cycle * period_ns;
        clock::sleep_until_ns(deadline);
        let woke = clock::now_ns();
        let late_ns = woke.saturating_sub(deadline);
        report.worst_late_us = report.worst_late_us.max(late_ns as f64 / 1e3);
        if late_ns > period_ns / 2 {
            report.late += 1;
        }
        let behind = late_ns / period_ns;
        report.missed += behind;
        cycle += behind + 1;
        link.rtde.poll()?;
        link.rtde
            .check_fresh(std::time::Instant::now(), cfg.robot.stale_after)?;
        let state = *link.rtde.state();
        if !state.is_operational() {
            return Err(LinkError::ProgramNotStarted {
                timeout: Duration::ZERO,
                reason: format!(
                    "the robot stopped mid-stream (safety_mode {}, runtime_state {})",
                    state.safety_mode, state.runtime_state
                ),
            });
        }
        let t = (k + 1) as f64 * cfg.servo.period_s;
        let q = target(&q0, t);
        link.rtde.send_servo(&ServoCommand {
            q,
            t: cfg.servo.period_s,
            lookahead: cfg.servo.lookahead_time,
            gain: cfg.servo.gain,
        })?;
        if k > total / 2 && k > lag_cycles {
            // Compare with the target the arm should be at after its lag.
            let lagged = target(&q0, t - cfg.servo.lookahead_time);
            for (want, got) in lagged.iter().zip(&state.actual_q) {
                report.max_tracking_error = report.max_tracking_error.max((want - got).abs());
            }
        }
        report.moved = report.moved.max((state.actual_q[0] - q0[0]).abs());
        report.cycles += 1;
        k += 1;
    }
    report.packages = link.rtde.packages() - packages0;
    Ok(report)
}
