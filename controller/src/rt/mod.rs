//! Real-time support and the control loop.
//!
//! - [`clock`]: the monotonic clock and absolute-time sleeping;
//! - [`setup`]: mlockall, SCHED_FIFO for the control thread only, CPU affinity, PREEMPT_RT;
//! - [`ring`]: the wait-free ring carrying per-tick records off the real-time thread;
//! - [`tick`]: one tick's pure part (command, executor, safety) and its record;
//! - [`loop_tick`]: one whole tick (RTDE poll, command, pure part, RTDE send) and its faults;
//! - [`control_loop`]: the 500 Hz loop itself.

pub mod clock;
pub mod control_loop;
pub mod loop_tick;
pub mod ring;
pub mod setup;
pub mod tick;
