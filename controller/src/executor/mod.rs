//! The executor: the feeding cycle as a step function, and the off-thread planning it uses.
//!
//! - [`machine`]: [`Executor`], `step(now, state, command) -> ExecutorOutput`: move to the
//!   observation pose, wait for a command, plan (off-thread), execute the trajectory, lift,
//!   move to the bite-transfer pose, hold, return, report done;
//! - [`mode`]: its modes;
//! - [`output`]: [`ExecutorOutput`] (servo target, hold, stop);
//! - [`handoff`]: [`PlanHandoff`], the wait-free request/outcome exchange and the two
//!   preallocated trajectory buffers;
//! - [`worker`]: [`PlanWorker`], the planner thread's side;
//! - [`carry`]: [`carry::CarryPlanner`], the lift and the level carry to the bite-transfer
//!   pose, planned as via moves after each trajectory.
//!
//! The executor never plans and never waits: it posts a request and polls for the outcome on
//! later ticks, holding the arm meanwhile. Tests drive it on a virtual clock and serve the
//! handoff themselves between steps.

pub mod carry;
pub mod handoff;
pub mod machine;
pub mod mode;
pub mod output;
pub mod worker;

pub use handoff::{PlanHandoff, Slot};
pub use machine::{Executor, ExecutorReport};
pub use mode::Mode;
pub use output::ExecutorOutput;
pub use worker::PlanWorker;
