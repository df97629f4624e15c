//! [`LoopTick`]: one whole control tick after the wake-up: poll the newest robot state, take
//! the newest command, [`TickCore::tick`], send the servo target (or servo stop), and build
//! the [`TickRecord`]. [`super::control_loop`] calls it at 500 Hz on the real link and the
//! iceoryx2 subscriber; tests call it on an in-memory link and measure it.
//!
//! Faults: a closed or failed connection latches `ConnectionLost`, a malformed package
//! `MalformedPackage` (both end all further I/O on the link), a stale state `StaleState`.
//! A servo package the socket does not take within the tick is a counted stall and starts
//! a controlled stop (`SendStalled`); stalls on `max_stalls` ticks in a row fault the filter
//! (the robot's own watchdog stops the program by then anyway).
//!
//! Operator commands ([`CommandPorts`]): pause and resume go to the executor, stop starts a
//! controlled stop (`OperatorStop`); each is acted on once, by its sequence number. Unlock
//! is not the tick's: `lava-controller run`'s supervisor ([`crate::supervisor`]) handles it.
//!
//! Invariant: a tick allocates nothing, takes no lock, logs nothing, makes no system call
//! but the RTDE send/recv, the iceoryx2 receive and the clock, and cannot panic.

use super::clock;
use super::tick::{TickCore, TickRecord};
use crate::link::{PollError, RtdeClient, SendError, ServoCommand};
use crate::safety::SafetyOutput;
use lava_config::ControllerConfig;
use lava_msg::operator::{OperatorAction, OperatorCommand};
use lava_msg::ports::IpcSubscriber;
use lava_msg::{ControllerStatus, FaultCode, Header, PrimitiveCommand, TickTelemetry};
use lava_rtde::register_protocol::cmd::SERVO_STOP;
use std::io::{Read, Write};
use std::time::{Duration, Instant};

/// Where the tick takes its newest command from.
pub trait CommandSource {
    /// Drains what arrived since the last call and returns the newest real command, or a
    /// heartbeat when only heartbeats came (one must not hide a command that came with it).
    fn newest(&mut self) -> Option<PrimitiveCommand>;

    /// Drains the operator's commands and returns the newest (none by default: a source
    /// without an operator port).
    fn newest_operator(&mut self) -> Option<OperatorCommand> {
        None
    }
}

/// The loop's two subscribers: vision's primitive commands and the operator's commands.
#[derive(Debug)]
pub struct CommandPorts {
    /// Primitive commands.
    pub commands: IpcSubscriber<PrimitiveCommand>,
    /// Operator commands (pause, resume, stop).
    pub operator: IpcSubscriber<OperatorCommand>,
}

impl CommandSource for CommandPorts {
    fn newest(&mut self) -> Option<PrimitiveCommand> {
        self.commands.newest()
    }

    fn newest_operator(&mut self) -> Option<OperatorCommand> {
        let mut newest = None;
        while let Ok(Some(sample)) = self.operator.receive() {
            newest = Some(*sample.payload());
        }
        newest
    }
}

impl CommandSource for IpcSubscriber<PrimitiveCommand> {
    fn newest(&mut self) -> Option<PrimitiveCommand> {
        let mut newest: Option<PrimitiveCommand> = None;
        while let Ok(Some(sample)) = self.receive() {
            let cmd = *sample.payload();
            let is_heartbeat = cmd.kind == lava_msg::command::HEARTBEAT;
            if !is_heartbeat || newest.is_none_or(|n| n.kind == lava_msg::command::HEARTBEAT) {
                newest = Some(cmd);
            }
        }
        newest
    }
}

/// What the loop keeps between ticks besides the link and the core.
#[derive(Debug, Clone)]
pub struct LoopTick {
    servo: ServoCommand,
    stop_deceleration: f64,
    stale_after: Duration,
    max_stalls: u32,
    link_down: bool,
    stalls_in_a_row: u32,
    last_operator: u64,
    status: ControllerStatus,
    /// Ticks run.
    pub ticks: u64,
    /// Ticks that woke after their next deadline (the caller counts them).
    pub overruns: u64,
    /// Servo packages the socket did not take in their tick.
    pub send_stalls: u64,
}

impl LoopTick {
    /// The loop's state for this configuration.
    pub fn new(cfg: &ControllerConfig) -> LoopTick {
        LoopTick {
            servo: ServoCommand {
                q: [0.0; 6],
                t: cfg.servo.period_s,
                lookahead: cfg.servo.lookahead_time,
                gain: cfg.servo.gain,
            },
            stop_deceleration: cfg.servo.stop_deceleration,
            stale_after: cfg.robot.stale_after,
            max_stalls: cfg.servo.watchdog_periods.max(1),
            link_down: false,
            stalls_in_a_row: 0,
            last_operator: 0,
            status: ControllerStatus::default(),
            ticks: 0,
            overruns: 0,
            send_stalls: 0,
        }
    }

    /// True once the link is given up (no more I/O on it).
    pub fn link_down(&self) -> bool {
        self.link_down
    }

    /// One tick: `deadline_ns` when it was due, `woke_ns` when it started.
    pub fn tick<S: Read + Write>(
        &mut self,
        link: &mut RtdeClient<S>,
        core: &mut TickCore,
        commands: &mut impl CommandSource,
        deadline_ns: u64,
        woke_ns: u64,
    ) -> TickRecord {
        let link_fault = if self.link_down {
            None
        } else {
            self.poll(link)
        };
        let newest = commands.newest();
        if let Some(op) = commands.newest_operator() {
            self.operator(core, &op);
        }
        let state = *link.state();
        let out = core.tick(woke_ns, &state, newest.as_ref(), link_fault);
        if matches!(
            link_fault,
            Some(FaultCode::ConnectionLost | FaultCode::MalformedPackage)
        ) {
            self.link_down = true;
        }
        let (target, streaming) = match out {
            SafetyOutput::Servo(q) => {
                self.send_servo(link, core, q);
                (q, 1)
            }
            SafetyOutput::Stop => {
                self.send_stop(link);
                (core.executor.target(), 0)
            }
        };
        let done = clock::now_ns();
        self.ticks = self.ticks.saturating_add(1);
        let before = self.status.state;
        core.fill_status(&mut self.status);
        if self.status.state != before || self.status.state_since_ns == 0 {
            self.status.state_since_ns = woke_ns;
        }
        self.status.actual_q = state.actual_q;
        self.status.overruns = self.overruns;
        self.status.header = Header {
            sequence: self.ticks,
            capture_ns: woke_ns,
            publish_ns: done,
        };
        let telemetry = TickTelemetry {
            header: Header {
                sequence: self.ticks,
                capture_ns: deadline_ns,
                publish_ns: done,
            },
            scheduled_ns: deadline_ns,
            woke_ns,
            compute_ns: done.saturating_sub(woke_ns),
            state: self.status.state,
            streaming,
            target_q: target,
            actual_q: state.actual_q,
            command: newest
                .filter(|c| c.kind != lava_msg::command::HEARTBEAT)
                .map_or(Header::default(), |c| c.header),
        };
        TickRecord {
            telemetry,
            status: self.status,
        }
    }

    /// Acts on an operator command once (by its sequence); an unknown action does nothing.
    fn operator(&mut self, core: &mut TickCore, op: &OperatorCommand) {
        if op.header.sequence <= self.last_operator && op.header.sequence != 0 {
            return;
        }
        self.last_operator = op.header.sequence;
        match OperatorAction::from_wire(op.action) {
            Some(OperatorAction::Pause) => core.executor.set_paused(true),
            Some(OperatorAction::Resume) => core.executor.set_paused(false),
            Some(OperatorAction::Stop) => core.filter.stop_controlled(FaultCode::OperatorStop),
            // Recovery is the supervisor's (off this thread: it ends this loop and starts
            // a new one); an unknown action does nothing.
            Some(OperatorAction::Unlock) | None => {}
        }
    }

    /// The newest state; a failed read or a stale stream is the fault it returns.
    fn poll<S: Read + Write>(&mut self, link: &mut RtdeClient<S>) -> Option<FaultCode> {
        match link.poll() {
            Err(PollError::Malformed(_)) => Some(FaultCode::MalformedPackage),
            Err(PollError::Closed | PollError::Io(_)) => Some(FaultCode::ConnectionLost),
            Ok(_) => link
                .check_fresh(Instant::now(), self.stale_after)
                .err()
                .map(|_| FaultCode::StaleState),
        }
    }

    fn send_servo<S: Read + Write>(
        &mut self,
        link: &mut RtdeClient<S>,
        core: &mut TickCore,
        q: [f64; 6],
    ) {
        if self.link_down {
            return;
        }
        self.servo.q = q;
        match link.send_servo(&self.servo) {
            Ok(()) => self.stalls_in_a_row = 0,
            Err(SendError::Stalled { .. }) => {
                self.send_stalls = self.send_stalls.saturating_add(1);
                self.stalls_in_a_row = self.stalls_in_a_row.saturating_add(1);
                if self.stalls_in_a_row >= self.max_stalls {
                    core.filter.latch(FaultCode::SendStalled);
                } else {
                    core.filter.stop_controlled(FaultCode::SendStalled);
                }
            }
            Err(_) => {
                self.link_down = true;
                core.filter.latch(FaultCode::ConnectionLost);
            }
        }
    }

    fn send_stop<S: Read + Write>(&mut self, link: &mut RtdeClient<S>) {
        if self.link_down {
            return;
        }
        match link.send_command(SERVO_STOP, self.stop_deceleration) {
            Ok(()) => {}
            // Tried again next tick.
            Err(SendError::Stalled { .. }) => {
                self.send_stalls = self.send_stalls.saturating_add(1);
            }
            Err(_) => self.link_down = true,
        }
    }
}
