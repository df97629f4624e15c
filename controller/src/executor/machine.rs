//! [`Executor`]: the feeding cycle as a step function of (now, robot state, newest command).
//!
//! [`Executor::step`] advances the motion clock, takes the command, then runs the current
//! mode's own step function (`start`, `moving_to_observation`, `wait`, `planning`, `execute`,
//! `moving`, `transfer`); a mode that ends hands over to the next within the same tick.
//!
//! Invariants:
//! - a step allocates nothing, takes no lock, makes no system call and cannot panic;
//! - motion time advances exactly one servo period per step, so a late tick delays the
//!   motion and never makes the target jump; wall time (`now_ns`) is used only for command
//!   ages, vision staleness and the planning timeout;
//! - every target is continuous with the previous one: each leg starts where the last ended;
//! - one command runs at a time: a valid command that arrives while another runs waits in a
//!   one-command queue (a newer one replaces it); an invalid one is refused at once;
//! - once the robot is seen not operational the executor stops for good;
//! - paused by the operator ([`Executor::set_paused`]), it finishes the primitive under way,
//!   returns to the observation pose and starts nothing until resumed (a command that waits
//!   there is refused as `Paused`: it came from a frame taken before the pause).

use super::handoff::{PlanHandoff, PlanReady, PlanRequest, Slot};
use super::mode::Mode;
use super::output::ExecutorOutput;
use crate::link::RobotState;
use lava_bc::min_jerk::MinJerkMove;
use lava_bc::via_move::ViaMove;
use lava_config::ExecutorParams;
use lava_msg::{
    validate_command, CommandKind, CommandLimits, CommandRefusal, ControllerState,
    ControllerStatus, PrimitiveCommand, ValidCommand,
};
use std::sync::Arc;

/// Shortest point move, s (keeps tiny moves gentle).
const MIN_MOVE_DURATION: f64 = 0.2;
/// Mode changes one step may pass through (the longest chain is planning -> execute ->
/// lift, or move done -> next move: well below this).
const MAX_HANDOVERS: usize = 8;

/// What a mode's step function decided.
enum Next {
    /// The mode changed: step the new mode in the same tick.
    Again,
    /// This tick's output.
    Out(ExecutorOutput),
}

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
    /// The carry to the bite-transfer pose, made after the lift.
    carry: ViaMove,
    /// The joint acceleration the lift and the carry keep, rad/s^2 ([`PlanReady`]).
    carry_acceleration: f64,
    pending: Option<ValidCommand>,
    next_slot: Slot,
    last_sequence: u64,
    last_message_ns: Option<u64>,
    report: ExecutorReport,
    paused: bool,
}

impl Executor {
    /// An executor that plans through `handoff` (served by a [`super::PlanWorker`]).
    pub fn new(params: ExecutorParams, period_s: f64, handoff: Arc<PlanHandoff>) -> Self {
        let region = params.bowl_region;
        let limits = CommandLimits {
            max_age_ns: params.command_max_age.as_nanos().min(u64::MAX as u128) as u64,
            bowl_region: [region.min[0], region.min[1], region.max[0], region.max[1]],
            bowl_plane: [region.z, region.z_tolerance],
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
            carry: ViaMove::straight(&MinJerkMove {
                from: [0.0; 6],
                to: [0.0; 6],
                duration: MIN_MOVE_DURATION,
            }),
            carry_acceleration: params.carry_acceleration,
            pending: None,
            next_slot: Slot::A,
            last_sequence: 0,
            last_message_ns: None,
            report: ExecutorReport::default(),
            paused: false,
        }
    }

    /// The current state (`Paused` while paused and holding at the observation pose).
    pub fn state(&self) -> ControllerState {
        if self.paused && matches!(self.mode, Mode::Wait { .. }) {
            return ControllerState::Paused;
        }
        self.mode.state()
    }

    /// Pauses (after the primitive under way) or resumes the meal.
    pub fn set_paused(&mut self, paused: bool) {
        self.paused = paused;
    }

    /// Whether the operator paused the meal.
    pub fn paused(&self) -> bool {
        self.paused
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
        // A mode that ends this tick hands over to the next one in the same tick.
        for _ in 0..MAX_HANDOVERS {
            let next = match self.mode {
                Mode::Start => self.start(state, t),
                Mode::ToObservation { motion, t0 } => self.moving_to_observation(motion, t - t0),
                Mode::Wait { .. } => self.wait(now_ns),
                Mode::Planning { sequence, since_ns } => {
                    self.planning(sequence, since_ns, now_ns, t)
                }
                Mode::Execute {
                    sequence,
                    slot,
                    ready,
                    t0,
                } => self.execute(sequence, slot, ready, t - t0, t),
                Mode::Move {
                    sequence,
                    stage,
                    motion,
                    t0,
                } => self.moving(sequence, stage, motion, t - t0, t),
                Mode::Transfer { sequence, until } => self.transfer(sequence, until, t),
                Mode::Stopped => Next::Out(ExecutorOutput::Stop),
            };
            if let Next::Out(out) = next {
                return out;
            }
        }
        ExecutorOutput::Hold(self.target)
    }

    /// Before the first step: move from where the arm is to the observation pose.
    fn start(&mut self, state: &RobotState, t: f64) -> Next {
        self.target = state.actual_q;
        let motion = self.point_move(state.actual_q, self.params.observation_q);
        self.mode = Mode::ToObservation { motion, t0: t };
        Next::Again
    }

    /// Moving to the observation pose; `te` is the time into the move.
    fn moving_to_observation(&mut self, motion: MinJerkMove, te: f64) -> Next {
        if motion.done(te) {
            self.target = motion.to;
            self.mode = Mode::Wait { done: false };
            return Next::Again;
        }
        self.target = motion.at(te);
        Next::Out(ExecutorOutput::Servo(self.target))
    }

    /// Holding at the observation pose: a pending command goes to the planner.
    fn wait(&mut self, now_ns: u64) -> Next {
        // An abandoned plan (timed out) may still come back: drop it.
        let _ = self.handoff.take_outcome();
        self.report.vision_stale = self.last_message_ns.is_some_and(|m| {
            now_ns.saturating_sub(m) > self.params.vision_stale_after.as_nanos() as u64
        });
        let hold = Next::Out(ExecutorOutput::Hold(self.target));
        let Some(cmd) = self.pending else {
            return hold;
        };
        if self.paused {
            self.pending = None;
            self.refuse(cmd.sequence, CommandRefusal::Paused);
            return hold;
        }
        if cmd.kind == CommandKind::BowlDone {
            self.pending = None;
            self.report.last_finished = cmd.sequence;
            self.mode = Mode::Wait { done: true };
            return hold;
        }
        let request = PlanRequest {
            sequence: cmd.sequence,
            kind: cmd.kind,
            params: cmd.params,
            bowl: cmd.bowl,
            loose_bite: cmd.loose_bite,
            fragile: cmd.fragile,
            gentle_carry: cmd.gentle_carry,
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
        hold
    }

    /// Holding while the worker plans `sequence` (requested at `since_ns`).
    fn planning(&mut self, sequence: u64, since_ns: u64, now_ns: u64, t: f64) -> Next {
        match self.handoff.take_outcome() {
            Some(o) if o.sequence == sequence => match o.ready {
                Some(ready) => {
                    self.mode = Mode::Execute {
                        sequence,
                        slot: o.slot,
                        ready,
                        t0: t,
                    };
                    return Next::Again;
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
        Next::Out(ExecutorOutput::Hold(self.target))
    }

    /// Sampling the planned trajectory in `slot`; `te` is the time into it.
    fn execute(&mut self, sequence: u64, slot: Slot, ready: PlanReady, te: f64, t: f64) -> Next {
        if te >= ready.duration {
            self.target = ready.end_q;
            self.carry = ready.carry;
            self.carry_acceleration = ready.carry_acceleration;
            self.start_via(sequence, ControllerState::Lift, ready.lift, t);
            return Next::Again;
        }
        // SAFETY: the executor owns `slot`: it took the outcome that named it (phase back to
        // Idle) and requests only ever name the other buffer while this one executes
        // (`next_slot` alternates); the reference does not outlive this statement.
        let sample = unsafe { self.handoff.trajectory(slot) }.sample(te);
        self.target = sample.q;
        Next::Out(ExecutorOutput::Servo(self.target))
    }

    /// Lifting, moving to the bite-transfer pose, or returning (`stage`); `te` into the move.
    fn moving(
        &mut self,
        sequence: u64,
        stage: ControllerState,
        motion: ViaMove,
        te: f64,
        t: f64,
    ) -> Next {
        if !motion.done(te) {
            self.target = motion.at(te);
            return Next::Out(ExecutorOutput::Servo(self.target));
        }
        self.target = motion.end();
        match stage {
            ControllerState::Lift => {
                let carry = self.carry;
                self.start_via(sequence, ControllerState::MoveToTransfer, carry, t);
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
        Next::Again
    }

    /// Holding at the bite-transfer pose until `until`, then returning.
    fn transfer(&mut self, sequence: u64, until: f64, t: f64) -> Next {
        if t < until {
            return Next::Out(ExecutorOutput::Hold(self.target));
        }
        let to = self.params.observation_q;
        self.start_move(sequence, ControllerState::Return, to, t);
        Next::Again
    }

    /// A point move from `from` to `to` within the configured move speed and the empty spoon's
    /// `move_acceleration`.
    fn point_move(&self, from: [f64; 6], to: [f64; 6]) -> MinJerkMove {
        self.point_move_at(from, to, self.params.move_acceleration)
    }

    /// A point move from `from` to `to` within the move speed and `acceleration`.
    fn point_move_at(&self, from: [f64; 6], to: [f64; 6], acceleration: f64) -> MinJerkMove {
        let v = [self.params.move_velocity; 6];
        let a = [acceleration; 6];
        MinJerkMove::new(from, to, &v, &a, MIN_MOVE_DURATION)
    }

    fn start_move(&mut self, sequence: u64, stage: ControllerState, to: [f64; 6], t: f64) {
        let motion = ViaMove::straight(&self.point_move(self.target, to));
        self.start_via(sequence, stage, motion, t);
    }

    /// Starts the planner's `motion`; one that does not start at the target (never, from the
    /// worker) is replaced by a straight move to its end, so the target stays continuous (the
    /// lift and the carry at the plan's carry acceleration: the spoon holds the bite).
    fn start_via(&mut self, sequence: u64, stage: ControllerState, motion: ViaMove, t: f64) {
        let motion = if motion.start() == self.target {
            motion
        } else {
            let a = match stage {
                ControllerState::Lift | ControllerState::MoveToTransfer => self.carry_acceleration,
                _ => self.params.move_acceleration,
            };
            ViaMove::straight(&self.point_move_at(self.target, motion.end(), a))
        };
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
