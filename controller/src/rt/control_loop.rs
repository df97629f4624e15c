//! The 500 Hz control loop, run on its own thread.
//!
//! Before the loop: real-time set-up of this thread ([`super::setup`]), the iceoryx2 node and
//! the command subscriber (created and connected here, so the loop never connects). Each tick:
//! sleep to the absolute deadline, poll the newest robot state, take the newest command,
//! [`TickCore::tick`], send the servo target (or servo stop), push a [`TickRecord`] to the
//! ring. The tick allocates nothing, takes no lock, logs nothing, makes no system call but
//! the RTDE send/recv and the iceoryx2 receive, and cannot panic.
//!
//! Deadlines are `start + k * period`. A tick that wakes after its next deadline counts as an
//! overrun and the deadlines it missed are skipped (the motion clock is the executor's and
//! advances one period per tick, so the arm slows rather than jumps).

use super::clock;
use super::ring::TickRing;
use super::setup::{self, RtReport, RtSetupError};
use super::tick::{TickCore, TickRecord};
use crate::link::servo::command::SERVO_STOP;
use crate::link::{RobotLink, ServoCommand};
use crate::safety::SafetyOutput;
use iceoryx2::port::update_connections::UpdateConnections;
use lava_config::ControllerConfig;
use lava_msg::ports::{self, PortOpenError};
use lava_msg::{ControllerStatus, FaultCode, Header, PrimitiveCommand, TickTelemetry};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Instant;
use thiserror::Error;

/// Why the loop could not start.
#[derive(Debug, Error)]
pub enum ControlLoopStartError {
    /// Real-time set-up failed with `--require-rt`.
    #[error(transparent)]
    Rt(#[from] RtSetupError),
    /// The command subscriber could not be created.
    #[error(transparent)]
    Port(#[from] PortOpenError),
}

/// What the loop did.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct LoopSummary {
    /// Real-time set-up.
    pub rt: RtReport,
    /// Ticks run.
    pub ticks: u64,
    /// Ticks that woke after their next deadline.
    pub overruns: u64,
    /// The fault the loop ended in (None = stopped on request).
    pub fault: Option<FaultCode>,
}

/// Everything the loop needs.
#[derive(Debug)]
pub struct LoopParts {
    /// The robot link (returned when the loop ends).
    pub link: RobotLink,
    /// Executor and safety filter.
    pub core: TickCore,
    /// The configuration.
    pub cfg: ControllerConfig,
    /// Where tick records go.
    pub ring: Arc<TickRing<TickRecord>>,
    /// Set to end the loop.
    pub stop: Arc<AtomicBool>,
    /// The command service's name.
    pub command_service: String,
    /// Fail instead of warning when real-time set-up fails.
    pub require_rt: bool,
}

/// Runs the loop on the calling thread until `stop` is set; returns the link for closing.
pub fn run(parts: LoopParts) -> Result<(RobotLink, LoopSummary), ControlLoopStartError> {
    let LoopParts {
        mut link,
        mut core,
        cfg,
        ring,
        stop,
        command_service,
        require_rt,
    } = parts;
    let rt = setup::apply(&cfg.rt, require_rt)?;
    let node = ports::node()?;
    let commands = ports::subscriber::<PrimitiveCommand>(&node, &command_service)?;
    let _ = commands.update_connections();
    let period_ns = ((cfg.servo.period_s * 1e9) as u64).max(1);
    let servo = |q| ServoCommand {
        q,
        t: cfg.servo.period_s,
        lookahead: cfg.servo.lookahead_time,
        gain: cfg.servo.gain,
    };
    let mut summary = LoopSummary {
        rt,
        ..LoopSummary::default()
    };
    let mut status = ControllerStatus::default();
    let mut link_down = false;
    let start = clock::now_ns().saturating_add(period_ns);
    let mut k = 0u64;
    while !stop.load(Ordering::Relaxed) {
        let deadline = start.saturating_add(k.saturating_mul(period_ns));
        clock::sleep_until_ns(deadline);
        let woke = clock::now_ns();
        let behind = woke.saturating_sub(deadline) / period_ns;
        if behind > 0 {
            summary.overruns = summary.overruns.saturating_add(1);
        }
        k = k.saturating_add(behind).saturating_add(1);

        // Newest robot state; a failed read or a stale stream is a link fault.
        let mut link_fault = None;
        if !link_down {
            if link.rtde.poll().is_err() {
                link_fault = Some(FaultCode::ConnectionLost);
            } else if link
                .rtde
                .check_fresh(Instant::now(), cfg.robot.stale_after)
                .is_err()
            {
                link_fault = Some(FaultCode::StaleState);
            }
        }
        // Newest command: drain the subscriber, keep the last real command (a heartbeat only
        // when nothing else came: it must not hide a command that arrived with it).
        let mut newest: Option<PrimitiveCommand> = None;
        while let Ok(Some(sample)) = commands.receive() {
            let cmd = *sample.payload();
            let is_heartbeat = cmd.kind == lava_msg::command::HEARTBEAT;
            if !is_heartbeat || newest.is_none_or(|n| n.kind == lava_msg::command::HEARTBEAT) {
                newest = Some(cmd);
            }
        }
        let state = *link.rtde.state();
        let out = core.tick(woke, &state, newest.as_ref(), link_fault);
        if link_fault == Some(FaultCode::ConnectionLost) {
            link_down = true;
        }
        let (target, streaming) = match out {
            SafetyOutput::Servo(q) => {
                if !link_down && link.rtde.send_servo(&servo(q)).is_err() {
                    link_down = true;
                    core.filter.latch(FaultCode::ConnectionLost);
                }
                (q, 1)
            }
            SafetyOutput::Stop => {
                if !link_down
                    && link
                        .rtde
                        .send_command(SERVO_STOP, cfg.servo.stop_deceleration)
                        .is_err()
                {
                    link_down = true;
                }
                (core.executor.target(), 0)
            }
        };
        let done = clock::now_ns();
        summary.ticks = summary.ticks.saturating_add(1);
        core.fill_status(&mut status);
        status.overruns = summary.overruns;
        status.header = Header {
            sequence: summary.ticks,
            capture_ns: woke,
            publish_ns: done,
        };
        let telemetry = TickTelemetry {
            header: Header {
                sequence: summary.ticks,
                capture_ns: deadline,
                publish_ns: done,
            },
            scheduled_ns: deadline,
            woke_ns: woke,
            compute_ns: done.saturating_sub(woke),
            state: status.state,
            streaming,
            target_q: target,
            actual_q: state.actual_q,
        };
        ring.push(TickRecord { telemetry, status });
    }
    let fault = core.filter.fault();
    summary.fault = (fault != FaultCode::None).then_some(fault);
    Ok((link, summary))
}
