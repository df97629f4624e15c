//! [`TickCore`]: the pure part of one control tick — executor step, then safety filter — and
//! the status it implies; [`TickRecord`], what each tick hands to the telemetry thread.
//!
//! Invariant: `TickCore::tick` allocates nothing, takes no lock, makes no system call and
//! cannot panic (it is the executor step plus the safety filter plus copies).

use crate::executor::Executor;
use crate::link::RobotState;
use crate::safety::{SafetyFilter, SafetyOutput};
use lava_msg::{ControllerState, ControllerStatus, FaultCode, PrimitiveCommand, TickTelemetry};

/// One tick's record for the telemetry thread.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct TickRecord {
    /// Timing and joints.
    pub telemetry: TickTelemetry,
    /// The status after the tick.
    pub status: ControllerStatus,
}

/// Executor plus safety filter.
#[derive(Debug)]
pub struct TickCore {
    /// The executor.
    pub executor: Executor,
    /// The safety filter.
    pub filter: SafetyFilter,
}

impl TickCore {
    /// A core from its parts.
    pub fn new(executor: Executor, filter: SafetyFilter) -> Self {
        TickCore { executor, filter }
    }

    /// One tick. `link_fault` is a fault the loop saw on the link (stale state, lost
    /// connection); it latches the filter before anything is streamed.
    pub fn tick(
        &mut self,
        now_ns: u64,
        state: &RobotState,
        command: Option<&PrimitiveCommand>,
        link_fault: Option<FaultCode>,
    ) -> SafetyOutput {
        if let Some(fault) = link_fault {
            self.filter.latch(fault);
        }
        let proposed = self.executor.step(now_ns, state, command);
        self.filter.filter(state, proposed)
    }

    /// The status (header left to the caller).
    pub fn fill_status(&self, status: &mut ControllerStatus) {
        self.executor.fill_status(status);
        status.fault = self.filter.fault() as u32;
        if self.filter.is_stopping() {
            status.state = ControllerState::Stopping as u32;
        } else if self.filter.is_faulted() {
            status.state = ControllerState::Faulted as u32;
            status.executing = 0;
        }
    }
}
