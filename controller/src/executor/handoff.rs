//! The wait-free handoff between the real-time thread (which asks for a plan and executes it)
//! and the planner thread (which plans): one request slot, one outcome slot and two
//! preallocated [`PlannedTrajectory`] buffers, owned in turn as one atomic phase says.
//!
//! Ownership protocol (the phase is the only synchronisation, no lock anywhere):
//! - [`Phase::Idle`] / [`Phase::Done`]: the *executor* (one thread) owns the request, the
//!   outcome and both buffers;
//! - [`Phase::Requested`]: the *worker* owns the request, the outcome and the buffer named in
//!   the request; the executor keeps the other buffer (the one it may be executing).
//!
//! The executor writes a request and publishes it with a `Release` store of `Requested`; the
//! worker's `Acquire` load sees the request, plans into its buffer, writes the outcome and
//! publishes with a `Release` store of `Done`; the executor's `Acquire` load of `Done` sees
//! the buffer and the outcome. Each side only ever waits by polling, so neither can block the
//! other. Only one [`Executor`](super::Executor) and one worker may use a handoff.

use lava_bc::via_move::ViaMove;
use lava_bc::PlannedTrajectory;
use lava_msg::CommandKind;
use std::cell::UnsafeCell;
use std::sync::atomic::{AtomicU32, Ordering};

/// Which of the two buffers.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Slot {
    /// Buffer 0.
    #[default]
    A,
    /// Buffer 1.
    B,
}

impl Slot {
    /// The other buffer.
    pub fn other(self) -> Slot {
        match self {
            Slot::A => Slot::B,
            Slot::B => Slot::A,
        }
    }
}

/// The handoff's phase.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u32)]
pub enum Phase {
    /// Nothing asked.
    Idle = 0,
    /// A request is out; the worker owns it.
    Requested = 1,
    /// The outcome is ready; the executor owns everything again.
    Done = 2,
}

/// What to plan.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanRequest {
    /// The command's sequence number.
    pub sequence: u64,
    /// Its kind (never `BowlDone`).
    pub kind: CommandKind,
    /// Its parameters.
    pub params: [f64; 3],
    /// The bowl pose it carried (x, y, z, yaw; `None`: the planner's nominal bowl).
    pub bowl: Option<[f64; 4]>,
    /// It was flagged a loose bite (how the carry tips it: `carry::Bite`).
    pub loose_bite: bool,
    /// It was flagged fragile (the primitive's demonstrated timing is stretched
    /// `executor.fragile_slow_down` times before the joint limits apply).
    pub fragile: bool,
    /// It was flagged for a gentle carry (the lift and the carry keep
    /// `executor.gentle_carry_acceleration`: `carry::CarryPace`).
    pub gentle_carry: bool,
    /// Joints the trajectory starts from.
    pub start_q: [f64; 6],
    /// The buffer to plan into.
    pub slot: Slot,
}

/// A successful plan.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanReady {
    /// Trajectory duration, s.
    pub duration: f64,
    /// Joints at its end.
    pub end_q: [f64; 6],
    /// The lift: from `end_q` straight up `lift_height` while the dish turns to the carry
    /// orientation (level, tip raised by `carry_tilt`), through joints solved along it.
    pub lift: ViaMove,
    /// The carry: from the lift's end to the bite-transfer pose, the dish level and tipped
    /// back all the way, through joints solved along the fastest of the carry planner's tip
    /// paths; the plain joint move where no level path is fast enough
    /// ([`CarryPlanner::plan`](super::carry::CarryPlanner::plan)).
    pub carry: ViaMove,
    /// The joint acceleration the lift and the carry keep, rad/s^2 (`carry_acceleration`, or
    /// `gentle_carry_acceleration` for a bite flagged for a gentle carry): a move the executor
    /// makes in their place keeps it too.
    pub carry_acceleration: f64,
}

/// What the worker answered.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanOutcome {
    /// The request's sequence number.
    pub sequence: u64,
    /// The buffer it was planned into.
    pub slot: Slot,
    /// The plan, or `None` when the planner refused it (the worker logs why).
    pub ready: Option<PlanReady>,
}

/// The shared handoff (see the module docs for who owns what when).
#[derive(Debug)]
pub struct PlanHandoff {
    phase: AtomicU32,
    request: UnsafeCell<Option<PlanRequest>>,
    outcome: UnsafeCell<Option<PlanOutcome>>,
    buffers: [UnsafeCell<PlannedTrajectory>; 2],
}

// SAFETY: every access to the `UnsafeCell`s follows the ownership protocol of the module docs:
// a cell is touched only by the side that owns it in the current phase, and ownership changes
// only through a Release store / Acquire load pair on `phase`, so no two threads ever access
// one cell concurrently. `PlannedTrajectory` is `Send`.
unsafe impl Sync for PlanHandoff {}

impl PlanHandoff {
    /// A handoff with two buffers of the planner's capacity.
    pub fn new(buffer_a: PlannedTrajectory, buffer_b: PlannedTrajectory) -> Self {
        PlanHandoff {
            phase: AtomicU32::new(Phase::Idle as u32),
            request: UnsafeCell::new(None),
            outcome: UnsafeCell::new(None),
            buffers: [UnsafeCell::new(buffer_a), UnsafeCell::new(buffer_b)],
        }
    }

    /// The current phase.
    pub fn phase(&self) -> Phase {
        match self.phase.load(Ordering::Acquire) {
            1 => Phase::Requested,
            2 => Phase::Done,
            _ => Phase::Idle,
        }
    }

    fn cell(&self, slot: Slot) -> &UnsafeCell<PlannedTrajectory> {
        let [a, b] = &self.buffers;
        match slot {
            Slot::A => a,
            Slot::B => b,
        }
    }

    // ----- executor side -----

    /// Executor: sends a request. Refused (returns false) unless the phase is `Idle`.
    pub fn request(&self, request: PlanRequest) -> bool {
        if self.phase() != Phase::Idle {
            return false;
        }
        // SAFETY: phase Idle: the executor owns the request cell (module docs), and only the
        // executor calls `request`.
        unsafe { *self.request.get() = Some(request) };
        self.phase.store(Phase::Requested as u32, Ordering::Release);
        true
    }

    /// Executor: takes the outcome if the worker is done, returning the phase to `Idle`.
    pub fn take_outcome(&self) -> Option<PlanOutcome> {
        if self.phase() != Phase::Done {
            return None;
        }
        // SAFETY: phase Done (seen with Acquire): the executor owns the outcome cell.
        let outcome = unsafe { (*self.outcome.get()).take() };
        self.phase.store(Phase::Idle as u32, Ordering::Release);
        outcome
    }

    /// Executor: the trajectory in `slot`.
    ///
    /// # Safety
    /// The caller must be the executor and must own `slot`: the phase is `Idle` or `Done`, or
    /// it is `Requested` and `slot` is not the requested buffer. The reference must not be
    /// held across a [`PlanHandoff::request`] that names `slot`.
    pub unsafe fn trajectory(&self, slot: Slot) -> &PlannedTrajectory {
        // SAFETY: by the caller's contract nobody writes this buffer while the reference lives.
        unsafe { &*self.cell(slot).get() }
    }

    /// For a new executor, once the one before it is gone (its thread joined): waits up to
    /// `patience` for the worker to finish a request still out, then drops any outcome, so
    /// that the handoff is `Idle`. False if the worker kept the request.
    pub fn reclaim(&self, patience: std::time::Duration) -> bool {
        let until = std::time::Instant::now() + patience;
        while self.phase() == Phase::Requested {
            if std::time::Instant::now() > until {
                return false;
            }
            std::thread::sleep(std::time::Duration::from_millis(2));
        }
        let _ = self.take_outcome();
        self.phase() == Phase::Idle
    }

    // ----- worker side -----

    /// Worker: if a request is out, calls `plan` with it and the buffer it names, stores the
    /// outcome and hands everything back. Returns whether it served one.
    pub fn serve(
        &self,
        plan: impl FnOnce(&PlanRequest, &mut PlannedTrajectory) -> Option<PlanReady>,
    ) -> bool {
        if self.phase() != Phase::Requested {
            return false;
        }
        // SAFETY: phase Requested (seen with Acquire): the worker owns the request cell, the
        // outcome cell and the requested buffer; only the worker calls `serve`.
        let served = unsafe {
            match *self.request.get() {
                Some(req) => {
                    let buffer = &mut *self.cell(req.slot).get();
                    let ready = plan(&req, buffer);
                    *self.outcome.get() = Some(PlanOutcome {
                        sequence: req.sequence,
                        slot: req.slot,
                        ready,
                    });
                    true
                }
                None => false,
            }
        };
        self.phase.store(Phase::Done as u32, Ordering::Release);
        served
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use lava_bc::min_jerk::MinJerkMove;

    fn still() -> ViaMove {
        ViaMove::straight(&MinJerkMove {
            from: [0.0; 6],
            to: [0.0; 6],
            duration: 0.2,
        })
    }

    fn request(sequence: u64, slot: Slot) -> PlanRequest {
        PlanRequest {
            sequence,
            kind: CommandKind::DirectScoop,
            params: [0.03, 0.0, 0.0],
            bowl: None,
            loose_bite: false,
            fragile: false,
            gentle_carry: false,
            start_q: [0.0; 6],
            slot,
        }
    }

    #[test]
    fn one_request_at_a_time_and_the_outcome_names_its_buffer() {
        let h = PlanHandoff::new(
            PlannedTrajectory::with_capacity(4),
            PlannedTrajectory::with_capacity(4),
        );
        assert_eq!(h.take_outcome(), None);
        assert!(!h.serve(|_, _| None), "nothing to serve while idle");
        assert!(h.request(request(1, Slot::B)));
        assert_eq!(h.phase(), Phase::Requested);
        assert!(
            !h.request(request(2, Slot::A)),
            "a second request while one is out"
        );
        assert_eq!(
            h.take_outcome(),
            None,
            "no outcome before the worker served"
        );
        let ready = PlanReady {
            duration: 1.5,
            end_q: [0.1; 6],
            lift: ViaMove::straight(&MinJerkMove {
                from: [0.1; 6],
                to: [0.2; 6],
                duration: 1.0,
            }),
            carry: ViaMove::straight(&MinJerkMove {
                from: [0.2; 6],
                to: [0.3; 6],
                duration: 2.0,
            }),
            carry_acceleration: 0.35,
        };
        assert!(h.serve(|req, buf| {
            assert_eq!((req.sequence, req.slot), (1, Slot::B));
            assert_eq!(buf.capacity(), 4);
            Some(ready)
        }));
        assert_eq!(h.phase(), Phase::Done);
        let outcome = h.take_outcome().unwrap();
        assert_eq!(outcome.sequence, 1);
        assert_eq!(outcome.slot, Slot::B);
        assert_eq!(outcome.ready, Some(ready));
        assert_eq!(h.phase(), Phase::Idle);
        assert!(h.request(request(2, Slot::A)));
    }

    #[test]
    fn works_across_threads() {
        let h = std::sync::Arc::new(PlanHandoff::new(
            PlannedTrajectory::with_capacity(4),
            PlannedTrajectory::with_capacity(4),
        ));
        let worker = h.clone();
        let stop = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
        let s = stop.clone();
        let t = std::thread::spawn(move || {
            while !s.load(Ordering::Relaxed) {
                worker.serve(|req, _| {
                    Some(PlanReady {
                        duration: req.sequence as f64,
                        end_q: [0.0; 6],
                        lift: still(),
                        carry: still(),
                        carry_acceleration: 0.35,
                    })
                });
                std::thread::yield_now();
            }
        });
        let mut slot = Slot::A;
        for seq in 1..=200u64 {
            while !h.request(request(seq, slot)) {
                std::thread::yield_now();
            }
            let outcome = loop {
                if let Some(o) = h.take_outcome() {
                    break o;
                }
                std::thread::yield_now();
            };
            assert_eq!(outcome.sequence, seq);
            assert_eq!(outcome.ready.map(|r| r.duration), Some(seq as f64));
            slot = slot.other();
        }
        stop.store(true, Ordering::Relaxed);
        t.join().unwrap();
    }
}
