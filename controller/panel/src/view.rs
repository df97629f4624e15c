//! What the page shows, as JSON: [`Snapshot`] (the controller's state with a timeline of its
//! changes, vision's state, the meal's tally) built from the newest iceoryx2 messages, with
//! states, faults and vision errors in plain words.
//!
//! Invariant: every number a peer wrote is turned into words through the message crate's
//! `from_wire`; an unknown number shows as "unknown (N)", never as a guess.

use lava_msg::truth::REGION_EATEN;
use lava_msg::{
    ControllerState, ControllerStatus, FaultCode, SimTruth, VisionError, VisionState, VisionStatus,
};
use serde::Serialize;

/// State changes the timeline keeps.
const TIMELINE: usize = 24;

/// The controller as the page shows it.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct ControllerView {
    /// State name (`wait_command`, `execute`, ...).
    pub state: String,
    /// The phase of the feeding cycle the state belongs to (observe, plan, scoop, lift,
    /// transfer, return, paused, stopped).
    pub phase: &'static str,
    /// Fault in plain words ("" = none).
    pub fault: String,
    /// Whether the operator's Unlock recovers the fault (a protective or operator stop).
    pub unlockable: bool,
    /// Primitive executing (0 = none).
    pub executing: u64,
    /// Last primitive finished.
    pub last_finished: u64,
    /// Primitives completed.
    pub scoops: u64,
    /// Overruns of the 500 Hz loop.
    pub overruns: u64,
    /// The status's publish time, CLOCK_MONOTONIC ns.
    pub at_ns: u64,
}

/// One entry of the state timeline.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TimelineEntry {
    /// Phase.
    pub phase: &'static str,
    /// State name.
    pub state: String,
    /// When it began, CLOCK_MONOTONIC ns.
    pub since_ns: u64,
}

/// Vision as the page shows it.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct VisionView {
    /// State name.
    pub state: String,
    /// Last error in plain words ("" = none).
    pub error: String,
    /// Decisions published.
    pub decisions: u64,
    /// Capture -> publication of the last decision, ms.
    pub last_latency_ms: f64,
}

/// The meal's tally (on the simulator: its truth service).
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct MealView {
    /// Fraction of the food still in the bowl.
    pub food_left: f64,
    /// Chunks in the world.
    pub chunks: u32,
    /// Chunks eaten.
    pub chunks_eaten: u32,
}

/// Vision's newest decision as the page shows it (its picture travels separately).
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct DecisionView {
    /// The proposal's id (what an approval names).
    pub id: u64,
    /// `published` or `awaiting_approval`.
    pub status: &'static str,
    /// The primitive's name.
    pub primitive: &'static str,
    /// Its parameters.
    pub params: [f64; 3],
    /// The operator's chosen piece: `none`, `taken` or `not_found`.
    pub pick: &'static str,
    /// Frame capture -> decision, ms.
    pub latency_ms: f64,
}

impl From<&lava_msg::decision::DecisionMeta> for DecisionView {
    fn from(m: &lava_msg::decision::DecisionMeta) -> Self {
        use lava_msg::decision::{PICK_NOT_FOUND, PICK_TAKEN, STATUS_AWAITING_APPROVAL};
        use lava_msg::CommandKind;
        DecisionView {
            id: m.header.sequence,
            status: if m.status == STATUS_AWAITING_APPROVAL {
                "awaiting_approval"
            } else {
                "published"
            },
            primitive: match CommandKind::from_wire(m.kind) {
                Some(CommandKind::WallGuidedScoop) => "wall-guided scoop",
                Some(CommandKind::Align) => "align",
                Some(CommandKind::DirectScoop) => "direct scoop",
                Some(CommandKind::BowlDone) => "bowl done",
                Some(CommandKind::FixedScoop) => "fixed scoop",
                None => "unknown",
            },
            params: m.params,
            pick: match m.pick {
                PICK_TAKEN => "taken",
                PICK_NOT_FOUND => "not_found",
                _ => "none",
            },
            latency_ms: m.latency_ns as f64 / 1e6,
        }
    }
}

/// Everything the page shows besides the image.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Snapshot {
    /// The controller, once heard from.
    pub controller: Option<ControllerView>,
    /// The controller's recent state changes, oldest first.
    pub timeline: Vec<TimelineEntry>,
    /// Vision, once heard from.
    pub vision: Option<VisionView>,
    /// The meal's tally, where there is one.
    pub meal: Option<MealView>,
    /// Vision's newest decision.
    pub decision: Option<DecisionView>,
    /// "Ask before each bite" is on.
    pub ask: bool,
}

impl Snapshot {
    /// Takes a new controller status, extending the timeline on a state change.
    pub fn controller_status(&mut self, view: ControllerView, since_ns: u64) {
        let changed = self
            .controller
            .as_ref()
            .is_none_or(|c| c.state != view.state);
        if changed {
            if self.timeline.len() >= TIMELINE {
                self.timeline.remove(0);
            }
            self.timeline.push(TimelineEntry {
                phase: view.phase,
                state: view.state.clone(),
                since_ns,
            });
        }
        self.controller = Some(view);
    }
}

fn phase(s: Option<ControllerState>) -> &'static str {
    use ControllerState::*;
    match s {
        Some(Starting | MoveToObservation | WaitCommand | Done) => "observe",
        Some(Planning) => "plan",
        Some(Execute) => "scoop",
        Some(Lift) => "lift",
        Some(MoveToTransfer | Transfer) => "transfer",
        Some(Return) => "return",
        Some(Paused) => "paused",
        Some(Stopping | Faulted) | None => "stopped",
    }
}

/// A fault in words an operator acts on.
pub fn fault_words(code: u32) -> String {
    use FaultCode::*;
    let words = match FaultCode::from_wire(code) {
        Some(None) => return String::new(),
        Some(RobotNotRunning) => "The robot's program stopped (pendant, watchdog or power).",
        Some(ProtectiveStop) => {
            "Protective stop: check what the arm touched and clear it, then press Unlock."
        }
        Some(StaleState) => "The robot stopped sending its state.",
        Some(ConnectionLost) => "The connection to the robot was lost.",
        Some(SafetyLimit) => "A motion would have broken a safety limit; the arm was stopped.",
        Some(Planner) => "The planner did not deliver a trajectory in time.",
        Some(MalformedPackage) => "The robot sent data that is not RTDE; the link was dropped.",
        Some(SendStalled) => "The network did not take the servo targets in time.",
        Some(EmergencyStop) => {
            "Emergency stop: release the button, power on and release the brakes."
        }
        Some(OperatorStop) => "Stopped by the operator. Unlock to go on with the meal.",
        Option::None => return format!("unknown fault ({code})"),
    };
    words.to_owned()
}

fn vision_error_words(code: u32) -> String {
    use VisionError::*;
    let words = match VisionError::from_wire(code) {
        Some(None) => return String::new(),
        Some(BadFrame) => "A camera frame was unreadable.",
        Some(Inference) => "A network failed on a frame.",
        Some(NoBowl) => "No bowl in view.",
        Some(Refused) => "The controller refused the last bite.",
        Some(NoPose) => "The camera's pose is unknown.",
        Some(CameraFrozen) => "The camera image stopped changing.",
        Option::None => return format!("unknown error ({code})"),
    };
    words.to_owned()
}

impl From<&ControllerStatus> for ControllerView {
    fn from(s: &ControllerStatus) -> Self {
        let state = ControllerState::from_wire(s.state);
        ControllerView {
            state: state.map_or_else(|| format!("unknown ({})", s.state), |x| x.name().to_owned()),
            phase: phase(state),
            fault: fault_words(s.fault),
            unlockable: matches!(
                FaultCode::from_wire(s.fault),
                Some(FaultCode::ProtectiveStop | FaultCode::OperatorStop)
            ),
            executing: s.executing,
            last_finished: s.last_finished,
            scoops: s.scoops,
            overruns: s.overruns,
            at_ns: s.header.publish_ns,
        }
    }
}

impl From<&VisionStatus> for VisionView {
    fn from(s: &VisionStatus) -> Self {
        VisionView {
            state: VisionState::from_wire(s.state)
                .map_or_else(|| format!("unknown ({})", s.state), |x| x.name().to_owned()),
            error: vision_error_words(s.error),
            decisions: s.decisions,
            last_latency_ms: s.last_latency_ns as f64 / 1e6,
        }
    }
}

impl From<&SimTruth> for MealView {
    fn from(t: &SimTruth) -> Self {
        let listed = (t.chunk_count as usize).min(t.chunk_region.len());
        let eaten = t
            .chunk_region
            .iter()
            .take(listed)
            .filter(|r| **r == REGION_EATEN)
            .count();
        MealView {
            food_left: t.food_left,
            chunks: t.chunk_count,
            chunks_eaten: eaten as u32,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_fault_has_words_and_unknown_ones_say_so() {
        for code in 1..=10 {
            let w = fault_words(code);
            assert!(!w.is_empty() && !w.starts_with("unknown"), "{code}: {w}");
        }
        assert_eq!(fault_words(0), "");
        assert_eq!(fault_words(99), "unknown fault (99)");
    }

    #[test]
    fn the_timeline_grows_on_state_changes_only_and_stays_bounded() {
        let mut s = Snapshot::default();
        let mut status = ControllerStatus::default();
        for (i, state) in [2u32, 2, 3, 4, 4, 5].iter().enumerate() {
            status.state = *state;
            s.controller_status(ControllerView::from(&status), i as u64);
        }
        let phases: Vec<_> = s.timeline.iter().map(|e| e.phase).collect();
        assert_eq!(phases, ["observe", "plan", "scoop", "lift"]);
        for i in 0..100u32 {
            status.state = 2 + i % 3;
            s.controller_status(ControllerView::from(&status), u64::from(i));
        }
        assert_eq!(s.timeline.len(), TIMELINE);
    }
}
