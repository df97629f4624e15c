//! The 500 Hz control loop, run on its own thread.
//!
//! Before the loop, in this order: real-time set-up of this thread ([`super::setup`]), the
//! iceoryx2 node and the command subscriber (created and connected here, so the loop never
//! connects), the tick's state, and last the robot link ([`RobotLink::open`]). The link opens
//! on this thread, just before the first tick, because the control program's watchdog stops
//! the program when no command arrives for its timeout: nothing slow may sit between the
//! program becoming ready and the first tick (once, under load, the set-up above did). Each tick:
//! sleep to the absolute deadline, then [`LoopTick::tick`] (poll the newest robot state, take
//! the newest command, [`TickCore::tick`], send the servo target or servo stop), then push
//! its [`TickRecord`] to the ring. The tick allocates nothing, takes no lock, logs nothing,
//! makes no system call but the RTDE send/recv and the iceoryx2 receive, and cannot panic
//! (`controller/tests/no_alloc.rs` measures a whole tick).
//!
//! Deadlines are `start + k * period`. A tick that wakes after its next deadline counts as an
//! overrun and the deadlines it missed are skipped (the motion clock is the executor's and
//! advances one period per tick, so the arm slows rather than jumps).

use super::clock;
use super::loop_tick::{CommandPorts, LoopTick};
use super::ring::{RingProducer, RING_TICKS};
use super::setup::{self, RtReport, RtSetupError};
use super::tick::{TickCore, TickRecord};
use crate::link::{LinkError, RobotLink};
use iceoryx2::port::update_connections::UpdateConnections;
use lava_config::ControllerConfig;
use lava_msg::operator::OperatorCommand;
use lava_msg::ports::{self, PortOpenError};
use lava_msg::{FaultCode, PrimitiveCommand};
use std::sync::atomic::{AtomicBool, AtomicU32, Ordering};
use std::sync::Arc;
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
    /// The robot link did not open.
    #[error("robot link to {host}")]
    Link {
        /// The robot's address.
        host: std::net::Ipv4Addr,
        /// Why.
        source: LinkError,
    },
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
    /// Servo packages the socket did not take within their tick.
    pub send_stalls: u64,
    /// The fault the loop ended in (None = stopped on request).
    pub fault: Option<FaultCode>,
}

/// Everything the loop needs (it opens the robot link itself).
#[derive(Debug)]
pub struct LoopParts {
    /// Executor and safety filter.
    pub core: TickCore,
    /// The configuration.
    pub cfg: ControllerConfig,
    /// Set to end the loop.
    pub stop: Arc<AtomicBool>,
    /// Set by the loop once the link is open and ticks begin.
    pub started: Arc<AtomicBool>,
    /// The safety filter's fault code, stored by every tick (for the supervisor).
    pub fault: Arc<AtomicU32>,
    /// The command service's name.
    pub command_service: String,
    /// The operator command service's name.
    pub operator_service: String,
    /// Fail instead of warning when real-time set-up fails.
    pub require_rt: bool,
}

/// Runs the loop on the calling thread until `stop` is set, pushing one record per tick to
/// `ring` (borrowed, so that a next loop can have it); returns the link for closing.
pub fn run(
    parts: LoopParts,
    ring: &mut RingProducer<TickRecord, RING_TICKS>,
) -> Result<(RobotLink, LoopSummary), ControlLoopStartError> {
    let LoopParts {
        mut core,
        cfg,
        stop,
        started,
        fault: shared_fault,
        command_service,
        operator_service,
        require_rt,
    } = parts;
    let (rt, _hold) = setup::apply(&cfg.rt, require_rt)?;
    let node = ports::node()?;
    let commands = ports::subscriber::<PrimitiveCommand>(&node, &command_service)?;
    let operator = ports::subscriber::<OperatorCommand>(&node, &operator_service)?;
    let _ = commands.update_connections();
    let _ = operator.update_connections();
    let mut commands = CommandPorts { commands, operator };
    let period_ns = ((cfg.servo.period_s * 1e9) as u64).max(1);
    let mut tick = LoopTick::new(&cfg);
    let mut link = RobotLink::open(&cfg).map_err(|source| ControlLoopStartError::Link {
        host: cfg.robot.host,
        source,
    })?;
    tracing::info!("control program ready on {}", cfg.robot.host);
    started.store(true, Ordering::SeqCst);
    let start = clock::now_ns().saturating_add(period_ns);
    let mut k = 0u64;
    while !stop.load(Ordering::Relaxed) {
        let deadline = start.saturating_add(k.saturating_mul(period_ns));
        clock::sleep_until_ns(deadline);
        let woke = clock::now_ns();
        let behind = woke.saturating_sub(deadline) / period_ns;
        if behind > 0 {
            tick.overruns = tick.overruns.saturating_add(1);
        }
        k = k.saturating_add(behind).saturating_add(1);
        let record = tick.tick(&mut link.rtde, &mut core, &mut commands, deadline, woke);
        shared_fault.store(core.filter.fault() as u32, Ordering::Relaxed);
        ring.push(record);
    }
    let fault = core.filter.fault();
    let summary = LoopSummary {
        rt,
        ticks: tick.ticks,
        overruns: tick.overruns,
        send_stalls: tick.send_stalls,
        fault: (fault != FaultCode::None).then_some(fault),
    };
    Ok((link, summary))
}
