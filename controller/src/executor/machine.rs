//! [`Executor`]: the feeding cycle as a step function of (now, robot state, newest command).
//!
//! Invariants:
//! - a step allocates nothing, takes no lock, makes no system call and cannot panic;
//! - motion time advances exactly one servo period per step, so a late tick delays the
//!   motion and never makes the target jump; wall time (`now_ns`) is used only for command
//!   ages, vision staleness and the planning timeout;
//! - every target is continuous with the previous one: each leg starts where the last ended;
//! - one command runs at a time: a valid command that arrives while another runs waits in a
//!   one-command queue (a newer one replaces it); an invalid one is refused at once;
//! - once the robot is seen not operational the executor stops for good.

use super::handoff::{PlanHandoff, PlanRequest, Slot};
use super::mode::Mode;
use super::output::ExecutorOutput;
use super::point_move::PointMove;
use crate::link::RobotState;
use lava_config::ExecutorParams;
use lava_msg::{
    validate_command, CommandKind, CommandLimits, CommandRefusal, ControllerState,
    ControllerStatus, PrimitiveCommand, ValidCommand,
};
use std::sync::Arc;

/// What the executor reports (copied into [`ControllerStatus`]).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct ExecutorReport {
    /// Sequence executing (0: none).
    pub executing: u64,
    /// Last sequence finished.
    pub last_finished: u64,
    /// Last sequence refused.
    pub last_refused: u64,
    /// Why it was refused.
    pub refusal: Option<CommandRefusal>,
    /// No command message for the staleness bound while waiting.
    pub vision_stale: bool,
    /// Primitives completed.
    pub scoops: u64,
}

/// The feeding-cycle executor.
#[derive(Debug)]
pub struct Executor {
    params: ExecutorParams,
    limits: CommandLimits,
    period_s: f64,
    handoff: Arc<PlanHandoff>,
    mode: Mode,
    motion_t: f64,
    target: [f64; 6],
    pending: Option<ValidCommand>,
    next_slot: Slot,
    last_sequence: u64,
    last_message_ns: Option<u64>,
    report: ExecutorReport,
}

impl Executor {
    /// An executor that plans through `handoff` (served by a [`super::PlanWorker`]).
    pub fn new(params: ExecutorParams, period_s: f64, handoff: Arc<PlanHandoff>) -> Self {
        let limits = CommandLimits {
            max_age_ns: params.command_max_age.as_nanos().min(u64::MAX as u128) as u64,
            ..CommandLimits::default()
        };
        Executor {
            params,
            limits,
            period_s,
            handoff,
            mode: Mode::Start,
            motion_t: 0.0,
            target: [0.0; 6],
            pending: None,
            next_slot: Slot::A,
            last_sequence: 0,
            last_message_ns: None,
            report: ExecutorReport::default(),
        }
    }

    /// The current state.
    pub fn state(&self) -> ControllerState {
        self.mode.state()
    }

    /// The mode (for tests and telemetry).
    pub fn mode(&self) -> &Mode {
        &self.mode
    }

    /// The report.
    pub fn report(&self) -> ExecutorReport {
        self.report
    }

    /// The last target.
    pub fn target(&self) -> [f64; 6] {
        self.target
    }

    /// Fills the executor's part of a status message.
    pub fn fill_status(&self, status: &mut ControllerStatus) {
        let r = &self.report;
        status.state = self.state() as u32;
        status.executing = r.executing;
        status.last_finished = r.last_finished;
        status.last_refused = r.last_refused;
        status.refusal = r.refusal.map_or(0, |x| x as u32);
        status.vision_stale = u32::from(r.vision_stale);
        status.scoops = r.scoops;
    }

    /// One tick: `now_ns` wall time (CLOCK_MONOTONIC), the newest robot state, the newest
    /// command received this tick (if any).
    pub fn step(
        &mut self,
        now_ns: u64,
        state: &RobotState,
        command: Option<&PrimitiveCommand>,
    ) -> ExecutorOutput {
        if matches!(self.mode, Mode::Stopped) {
            return ExecutorOutput::Stop;
        }
        if !state.is_operational() {
            self.mode = Mode::Stopped;
            self.report.executing = 0;
            return ExecutorOutput::Stop;
        }
        self.motion_t += self.period_s;
        self.accept(now_ns, command);
        let t = self.motion_t;
        loop {
            match self.mode {
                Mode::Start => {
                    self.target = state.actual_q;
                    let motion = PointMove::new(
                        state.actual_q,
                        self.params.observation_q,
                        self.params.move_velocity,
                        self.params.move_acceleration,
                    );
                    self.mode = Mode::ToObservation { motion, t0: t };
                }
                Mode::ToObservation { motion, t0 } => {
                    if motion.done(t - t0) {
                        self.target = motion.to;
                        self.mode = Mode::Wait { done: false };
                        continue;
                    }
                    self.target = motion.at(t - t0);
                    return ExecutorOutput::Servo(self.target);
                }
                Mode::Wait { done } => {
                    // An abandoned plan (timed out) may still come back: drop it.
                    let _ = self.handoff.take_outcome();
                    self.report.vision_stale = self.last_message_ns.is_some_and(|m| {
                        now_ns.saturating_sub(m) > self.params.vision_stale_after.as_nanos() as u64
                    });
                    let Some(cmd) = self.pending else {
                        let _ = done;
                        return ExecutorOutput::Hold(self.target);
                    };
                    if cmd.kind == CommandKind::BowlDone {
                        self.pending = None;
                        self.report.last_finished = cmd.sequence;
                        self.mode = Mode::Wait { done: true };
                        return ExecutorOutput::Hold(self.target);
                    }
                    let request = PlanRequest {
                        sequence: cmd.sequence,
                        kind: cmd.kind,
                        params: cmd.params,
                        start_q: self.target,
                        slot: self.next_slot,
                    };
                    if self.handoff.request(request) {
                        self.pending = None;
                        self.next_slot = self.next_slot.other();
                        self.report.executing = cmd.sequence;
                        self.mode = Mode::Planning {
                            sequence: cmd.sequence,
                            since_ns: now_ns,
                        };
                    }
                    return ExecutorOutput::Hold(self.target);
                }
                Mode::Planning { sequence, since_ns } => {
                    match self.handoff.take_outcome() {
                        Some(o) if o.sequence == sequence => match o.ready {
                            Some(ready) => {
                                self.mode = Mode::Execute {
                                    sequence,
                                    slot: o.slot,
                                    ready,
                                    t0: t,
                                };
                                continue;
                            }
                            None => self.refuse(sequence, CommandRefusal::PlanFailed),
                        },
                        Some(_) => {}
                        None => {
                            let waited = now_ns.saturating_sub(since_ns);
                            if waited > self.params.plan_timeout.as_nanos() as u64 {
                                self.refuse(sequence, CommandRefusal::PlanFailed);
                            }
                        }
                    }
                    return ExecutorOutput::Hold(self.target);
                }
                Mode::Execute {
                    sequence,
                    slot,
                    ready,
                    t0,
                } => {
                    let te = t - t0;
                    if te >= ready.duration {
                        self.target = ready.end_q;
                        self.start_move(sequence, ControllerState::Lift, ready.lift_q, t);
                        continue;
                    }
                    // SAFETY: the executor owns `slot`: it took the outcome that named it
                    // (phase back to Idle) and requests only ever name the other buffer
                    // while this one executes (`next_slot` alternates); the reference does
                    // not outlive this statement.
                    let sample = unsafe { self.handoff.trajectory(slot) }.sample(te);
                    self.target = sample.q;
                    return ExecutorOutput::Servo(self.target);
                }
                Mode::Move {
                    sequence,
                    stage,
                    motion,
                    t0,
                } => {
                    if !motion.done(t - t0) {
                        self.target = motion.at(t - t0);
                        return ExecutorOutput::Servo(self.target);
                    }
                    self.target = motion.to;
                    match stage {
                        ControllerState::Lift => {
                            let to = self.params.transfer_q;
                            self.start_move(sequence, ControllerState::MoveToTransfer, to, t);
                        }
                        ControllerState::MoveToTransfer => {
                            let hold = self.params.transfer_hold.as_secs_f64();
                            self.mode = Mode::Transfer {
                                sequence,
                                until: t + hold,
                            };
                        }
                        _ => {
                            self.report.last_finished = sequence;
                            self.report.executing = 0;
                            self.report.scoops += 1;
                            self.mode = Mode::Wait { done: false };
                        }
                    }
                }
                Mode::Transfer { sequence, until } => {
                    if t < until {
                        return ExecutorOutput::Hold(self.target);
                    }
                    let to = self.params.observation_q;
                    self.start_move(sequence, ControllerState::Return, to, t);
                }
                Mode::Stopped => return ExecutorOutput::Stop,
            }
        }
    }

    fn start_move(&mut self, sequence: u64, stage: ControllerState, to: [f64; 6], t: f64) {
        let motion = PointMove::new(
            self.target,
            to,
            self.params.move_velocity,
            self.params.move_acceleration,
        );
        self.mode = Mode::Move {
            sequence,
            stage,
            motion,
            t0: t,
        };
    }

    fn refuse(&mut self, sequence: u64, why: CommandRefusal) {
        self.report.last_refused = sequence;
        self.report.refusal = Some(why);
        if self.report.executing == sequence {
            self.report.executing = 0;
        }
        if matches!(self.mode, Mode::Planning { .. }) {
            self.mode = Mode::Wait { done: false };
        }
    }

    fn accept(&mut self, now_ns: u64, command: Option<&PrimitiveCommand>) {
        let Some(cmd) = command else {
            if self.last_message_ns.is_none() {
                self.last_message_ns = Some(now_ns);
            }
            return;
        };
        self.last_message_ns = Some(now_ns);
        self.report.vision_stale = false;
        if cmd.kind == lava_msg::command::HEARTBEAT {
            return;
        }
        match validate_command(cmd, now_ns, self.last_sequence, &self.limits) {
            Ok(valid) => {
                self.last_sequence = valid.sequence;
                self.pending = Some(valid);
            }
            Err(CommandRefusal::OldSequence) if cmd.header.sequence == self.last_sequence => {
                // The same message seen again (history on reconnect): not a new command.
            }
            Err(why) => {
                self.last_sequence = self.last_sequence.max(cmd.header.sequence);
                self.refuse(cmd.header.sequence, why);
            }
        }
    }
}
