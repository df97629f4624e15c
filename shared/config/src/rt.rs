//! `[rt]` of `controller*.toml`: real-time settings of the control thread.

use crate::check::int_in_range;
use crate::error::FieldError;
use serde::Deserialize;

/// `[rt]` as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RtRaw {
    /// SCHED_FIFO priority of the control thread (1..=99).
    pub priority: i64,
    /// CPU the control thread is pinned to (-1: not pinned).
    pub cpu: i64,
    /// Lock all memory (mlockall) before the loop.
    pub lock_memory: bool,
    /// Publish the status every this many ticks (and on every change).
    pub status_every_ticks: i64,
}

impl Default for RtRaw {
    fn default() -> Self {
        RtRaw {
            priority: 80,
            cpu: -1,
            lock_memory: true,
            status_every_ticks: 25,
        }
    }
}

/// The checked real-time settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RtParams {
    /// SCHED_FIFO priority.
    pub priority: i32,
    /// CPU to pin to, if any.
    pub cpu: Option<usize>,
    /// mlockall.
    pub lock_memory: bool,
    /// Status period in ticks.
    pub status_every_ticks: u32,
}

impl RtRaw {
    /// Checks every field.
    pub fn validate(self) -> Result<RtParams, FieldError> {
        let cpu = int_in_range("rt.cpu", self.cpu, -1, 1023)?;
        Ok(RtParams {
            priority: int_in_range("rt.priority", self.priority, 1, 99)? as i32,
            cpu: usize::try_from(cpu).ok(),
            lock_memory: self.lock_memory,
            status_every_ticks: int_in_range(
                "rt.status_every_ticks",
                self.status_every_ticks,
                1,
                10_000,
            )? as u32,
        })
    }
}
