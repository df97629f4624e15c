//! [`ArmWatch`]: what vision knows of the arm from the controller's statuses: whether it waits
//! for a command, since when, whether it was still when a frame was captured, and its joints
//! at any recent instant (a real camera's pose at capture).
//!
//! Invariants: statuses are kept in capture order, at most [`HISTORY`] of them (a fixed ring:
//! no growth); a question about an instant outside the kept history gets no answer rather
//! than a guess; the arm counts as still at `t` only when statuses on both sides of `t`
//! (within [`STILL_WINDOW_NS`]) agree within the tolerance.

use lava_msg::{ControllerState, ControllerStatus, FaultCode};
use std::collections::VecDeque;

/// Statuses kept.
pub const HISTORY: usize = 256;
/// Statuses within this of an instant decide whether the arm was still then, ns.
pub const STILL_WINDOW_NS: u64 = 120_000_000;

/// What the controller is up to, as vision needs it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ArmPhase {
    /// No status yet.
    Unknown,
    /// Waiting for a command at the observation pose since `since_ns`.
    Waiting {
        /// When it entered the state, ns.
        since_ns: u64,
    },
    /// The bowl-done state (waiting, a bowl was declared clear) since `since_ns`.
    Done {
        /// When it entered the state, ns.
        since_ns: u64,
    },
    /// Busy with a command (planning, executing, moving).
    Busy,
    /// Faulted, stopping or not operational.
    Faulted(u32),
}

/// The controller's recent statuses.
#[derive(Debug, Clone, Default)]
pub struct ArmWatch {
    history: VecDeque<ControllerStatus>,
}

impl ArmWatch {
    /// Nothing seen yet.
    pub fn new() -> ArmWatch {
        ArmWatch {
            history: VecDeque::with_capacity(HISTORY),
        }
    }

    /// Adds a status (older ones than the newest kept are ignored).
    pub fn push(&mut self, status: ControllerStatus) {
        if self
            .history
            .back()
            .is_some_and(|b| b.header.capture_ns >= status.header.capture_ns)
        {
            return;
        }
        if self.history.len() == HISTORY {
            self.history.pop_front();
        }
        self.history.push_back(status);
    }

    /// The newest status.
    pub fn latest(&self) -> Option<&ControllerStatus> {
        self.history.back()
    }

    /// The phase of the newest status.
    pub fn phase(&self) -> ArmPhase {
        let Some(s) = self.latest() else {
            return ArmPhase::Unknown;
        };
        if s.fault != FaultCode::None as u32 {
            return ArmPhase::Faulted(s.fault);
        }
        match ControllerState::from_wire(s.state) {
            Some(ControllerState::WaitCommand) if s.executing == 0 => ArmPhase::Waiting {
                since_ns: s.state_since_ns,
            },
            Some(ControllerState::Done) => ArmPhase::Done {
                since_ns: s.state_since_ns,
            },
            Some(ControllerState::Stopping | ControllerState::Faulted) | None => {
                ArmPhase::Faulted(s.fault)
            }
            Some(_) => ArmPhase::Busy,
        }
    }

    /// Whether the arm was still at `t_ns`: the statuses within the window on both sides of
    /// `t_ns` agree within `tolerance` rad on every joint. `None` until statuses after `t_ns`
    /// have arrived.
    pub fn still_at(&self, t_ns: u64, tolerance: f64) -> Option<bool> {
        let lo = t_ns.saturating_sub(STILL_WINDOW_NS);
        let hi = t_ns.saturating_add(STILL_WINDOW_NS);
        let near: Vec<&ControllerStatus> = self
            .history
            .iter()
            .filter(|s| (lo..=hi).contains(&s.header.capture_ns))
            .collect();
        let before = near.iter().any(|s| s.header.capture_ns <= t_ns);
        let after = near.iter().any(|s| s.header.capture_ns >= t_ns);
        if !(before && after) {
            return None;
        }
        let first = near.first()?.actual_q;
        Some(near.iter().all(|s| {
            s.actual_q
                .iter()
                .zip(&first)
                .all(|(a, b)| (a - b).abs() <= tolerance)
        }))
    }

    /// The joints at `t_ns`, interpolated between the statuses around it; `None` outside the
    /// kept history.
    pub fn joints_at(&self, t_ns: u64) -> Option<[f64; 6]> {
        let after = self
            .history
            .iter()
            .position(|s| s.header.capture_ns >= t_ns)?;
        let b = &self.history[after];
        if after == 0 {
            return (b.header.capture_ns - t_ns <= STILL_WINDOW_NS).then_some(b.actual_q);
        }
        let a = &self.history[after - 1];
        let span = (b.header.capture_ns - a.header.capture_ns).max(1) as f64;
        let s = (t_ns - a.header.capture_ns) as f64 / span;
        let mut q = a.actual_q;
        for (qi, bi) in q.iter_mut().zip(&b.actual_q) {
            *qi += (bi - *qi) * s;
        }
        Some(q)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn status(t_ms: u64, state: ControllerState, since_ms: u64, q0: f64) -> ControllerStatus {
        let mut s = ControllerStatus::default();
        s.header.capture_ns = t_ms * 1_000_000;
        s.state = state as u32;
        s.state_since_ns = since_ms * 1_000_000;
        s.actual_q[0] = q0;
        s
    }

    #[test]
    fn waiting_still_and_joints_between_statuses() {
        let mut w = ArmWatch::new();
        assert_eq!(w.phase(), ArmPhase::Unknown);
        w.push(status(0, ControllerState::Return, 0, 0.5));
        w.push(status(50, ControllerState::Return, 0, 0.1));
        w.push(status(100, ControllerState::WaitCommand, 100, 0.0));
        w.push(status(150, ControllerState::WaitCommand, 100, 0.0));
        w.push(status(200, ControllerState::WaitCommand, 100, 0.0));
        w.push(status(250, ControllerState::WaitCommand, 100, 0.0));
        assert_eq!(
            w.phase(),
            ArmPhase::Waiting {
                since_ns: 100_000_000
            }
        );
        // Moving at 40 ms, still at 220 ms, unknown after the last status.
        assert_eq!(w.still_at(40_000_000, 1e-3), Some(false));
        assert_eq!(w.still_at(240_000_000, 1e-3), Some(true));
        assert_eq!(w.still_at(400_000_000, 1e-3), None);
        let q = w.joints_at(25_000_000).unwrap();
        assert!((q[0] - 0.3).abs() < 1e-12);
        assert!(w.joints_at(900_000_000).is_none());
    }

    #[test]
    fn a_fault_or_an_old_status_is_handled() {
        let mut w = ArmWatch::new();
        let mut s = status(10, ControllerState::WaitCommand, 5, 0.0);
        s.fault = FaultCode::ProtectiveStop as u32;
        w.push(s);
        assert_eq!(
            w.phase(),
            ArmPhase::Faulted(FaultCode::ProtectiveStop as u32)
        );
        w.push(status(5, ControllerState::WaitCommand, 5, 0.0));
        assert_eq!(w.latest().unwrap().header.capture_ns, 10_000_000);
    }
}
