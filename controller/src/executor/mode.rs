//! The executor's modes and the data each carries.

use super::handoff::{PlanReady, Slot};
use lava_bc::min_jerk::MinJerkMove;
use lava_bc::via_move::ViaMove;
use lava_msg::ControllerState;

/// Where the executor is in the feeding cycle. Times are motion-clock seconds.
// The executing and moving modes carry their via moves inline (a few kB): the mode lives in
// the executor, made once, and boxing it would allocate on the real-time thread.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Mode {
    /// Before the first step.
    Start,
    /// Moving to the observation pose.
    ToObservation {
        /// The move.
        motion: MinJerkMove,
        /// Motion time it started.
        t0: f64,
    },
    /// Holding at the observation pose for a command (`done`: the bowl is done).
    Wait {
        /// Whether the last command was bowl-done.
        done: bool,
    },
    /// Holding while the worker plans `sequence`.
    Planning {
        /// Command sequence.
        sequence: u64,
        /// Wall time the request went out, ns.
        since_ns: u64,
    },
    /// Sampling the planned trajectory.
    Execute {
        /// Command sequence.
        sequence: u64,
        /// The buffer it lives in.
        slot: Slot,
        /// The plan's summary.
        ready: PlanReady,
        /// Motion time it started.
        t0: f64,
    },
    /// Lifting the spoon, then to the bite-transfer pose, then back (`stage` says which).
    Move {
        /// Command sequence.
        sequence: u64,
        /// Which leg of the cycle.
        stage: ControllerState,
        /// The move (the lift and the carry are the planner's via moves; the return is a
        /// straight one).
        motion: ViaMove,
        /// Motion time it started.
        t0: f64,
    },
    /// Holding at the bite-transfer pose.
    Transfer {
        /// Command sequence.
        sequence: u64,
        /// Motion time the hold ends.
        until: f64,
    },
    /// The robot stopped being operational: the executor never resumes.
    Stopped,
}

impl Mode {
    /// The status state number of this mode.
    pub fn state(&self) -> ControllerState {
        match self {
            Mode::Start => ControllerState::Starting,
            Mode::ToObservation { .. } => ControllerState::MoveToObservation,
            Mode::Wait { done: false } => ControllerState::WaitCommand,
            Mode::Wait { done: true } => ControllerState::Done,
            Mode::Planning { .. } => ControllerState::Planning,
            Mode::Execute { .. } => ControllerState::Execute,
            Mode::Move { stage, .. } => *stage,
            Mode::Transfer { .. } => ControllerState::Transfer,
            Mode::Stopped => ControllerState::Faulted,
        }
    }
}
