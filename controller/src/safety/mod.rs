//! The safety filter: the last word on every target before it goes to the robot.
//!
//! - [`filter`]: [`SafetyFilter`], which checks each target against joint position, speed
//!   and acceleration limits and a spoon-tip workspace box, turns a violation into a
//!   controlled stop, and latches faults (robot not running, protective stop, stale state,
//!   lost connection);
//! - [`check`]: the per-target limit checks ([`check_target`], [`Violation`]).
//!
//! Invariants: no target outside the limits is ever returned for sending; once faulted the
//! filter never streams motion again (only an operator restart clears it); it allocates
//! nothing and cannot panic.

pub mod check;
pub mod filter;

pub use check::{check_target, Violation};
pub use filter::{SafetyFilter, SafetyOutput};
