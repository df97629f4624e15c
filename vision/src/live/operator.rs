//! The operator's side of the live loop: the newest [`VisionRequest`] (mode, approval, a
//! chosen piece) and the bite that waits for approval in "ask before each bite" mode.
//!
//! Invariants: a pick is handed to the pipeline once per pick sequence; a proposal keeps its
//! id while re-deciding on newer frames gives the same bite ([`same_bite`]), so an approval
//! always names the bite the operator saw; a different bite is a new proposal with a new id.

use lava_msg::operator::{BiteMode, VisionRequest};
use lava_msg::{CommandKind, PrimitiveCommand};

/// Distances (delta, push, depth) closer than this are the same bite, m.
const SAME_DISTANCE: f64 = 0.015;
/// Headings (gamma) closer than this are the same bite, rad (a chunk near the bowl's centre
/// has a heading that swings with each frame's mask).
const SAME_HEADING: f64 = 0.15;

/// What the operator asked for, as vision keeps it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OperatorState {
    /// How bites go out.
    pub mode: BiteMode,
    /// The newest proposal id the operator approved (0 = none).
    pub approved: u64,
    /// The newest meal start the operator asked for (a sequence; 0 = none).
    pub start_meal: u64,
    last_pick: u64,
}

impl Default for OperatorState {
    fn default() -> Self {
        OperatorState {
            mode: BiteMode::Autonomous,
            approved: 0,
            start_meal: 0,
            last_pick: 0,
        }
    }
}

impl OperatorState {
    /// Takes a request; returns the chosen point when it is a new pick.
    pub fn take(&mut self, r: &VisionRequest) -> Option<[f32; 2]> {
        if let Some(mode) = BiteMode::from_wire(r.mode) {
            self.mode = mode;
        }
        self.approved = self.approved.max(r.approve);
        self.start_meal = self.start_meal.max(r.start_meal);
        let new_pick = r.has_pick == 1
            && r.pick_sequence > self.last_pick
            && r.pick_u.is_finite()
            && r.pick_v.is_finite();
        if !new_pick {
            return None;
        }
        self.last_pick = r.pick_sequence;
        Some([r.pick_u, r.pick_v])
    }

    /// Whether bites wait for approval.
    pub fn asks(&self) -> bool {
        self.mode == BiteMode::AskBeforeEachBite
    }
}

/// A bite shown to the operator, waiting for approval.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Proposal {
    /// Its id (what an approval names).
    pub id: u64,
    /// The command as last decided.
    pub command: PrimitiveCommand,
    /// When it was last decided, CLOCK_MONOTONIC ns.
    pub decided_ns: u64,
}

/// Same kind, distances within [`SAME_DISTANCE`], the heading (parameter 1 of the scoops
/// and the align) within [`SAME_HEADING`].
pub fn same_bite(a: &PrimitiveCommand, b: &PrimitiveCommand) -> bool {
    let heading = matches!(
        CommandKind::from_wire(a.kind),
        Some(CommandKind::WallGuidedScoop | CommandKind::Align)
    );
    a.kind == b.kind
        && a.params
            .iter()
            .zip(&b.params)
            .enumerate()
            .all(|(i, (x, y))| {
                let d = (x - y).abs();
                if heading && i == 1 {
                    let wrapped = d.rem_euclid(std::f64::consts::TAU);
                    wrapped.min(std::f64::consts::TAU - wrapped) <= SAME_HEADING
                } else {
                    d <= SAME_DISTANCE
                }
            })
}

#[cfg(test)]
mod tests {
    use super::*;
    use lava_msg::Header;

    #[test]
    fn a_pick_is_taken_once_and_approvals_only_grow() {
        let mut s = OperatorState::default();
        let mut r = VisionRequest {
            mode: 1,
            has_pick: 1,
            pick_sequence: 3,
            pick_u: 100.0,
            pick_v: 200.0,
            approve: 5,
            ..VisionRequest::default()
        };
        assert_eq!(s.take(&r), Some([100.0, 200.0]));
        assert!(s.asks());
        assert_eq!(s.take(&r), None, "the same pick twice");
        r.approve = 2;
        r.mode = 9;
        s.take(&r);
        assert_eq!(s.approved, 5);
        assert!(s.asks(), "an unknown mode changes nothing");
        r.pick_sequence = 4;
        r.pick_u = f32::NAN;
        assert_eq!(s.take(&r), None, "a non-finite point");
    }

    #[test]
    fn same_bite_tolerates_small_changes_only() {
        let h = Header::default();
        let a = PrimitiveCommand::wall_guided_scoop(h, 0.05, 1.0);
        assert!(same_bite(
            &a,
            &PrimitiveCommand::wall_guided_scoop(h, 0.055, 1.005)
        ));
        assert!(!same_bite(
            &a,
            &PrimitiveCommand::wall_guided_scoop(h, 0.07, 1.0)
        ));
        assert!(!same_bite(&a, &PrimitiveCommand::direct_scoop(h, 0.05)));
    }
}
