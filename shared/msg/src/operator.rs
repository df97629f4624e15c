//! Operator messages: what a person asks for through the panel (`lava-panel`), as typed
//! payloads to the controller ([`OperatorCommand`]) and to vision ([`VisionRequest`]).
//!
//! Invariants: fixed size, no pointer; the action and mode are plain integers that a reader
//! refuses when it does not know them. Each message carries its own sequence number, from
//! [`next_sequence`] (the monotonic clock), so the numbers of every publisher on the machine
//! (the panel, `lava-controller unlock`, a restarted panel) grow together; a reader acts on a
//! sequence once (the newest sample wins, nothing is queued), so a repeated or replayed
//! message does nothing new, and a new request is never taken for an old one. Nothing here can carry a script, a joint target or
//! a primitive parameter: the panel can only ask for what these enums name.

use crate::header::Header;
use iceoryx2::prelude::ZeroCopySend;

/// What the operator asks the controller for, as the numbers in [`OperatorCommand::action`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u32)]
pub enum OperatorAction {
    /// Finish the current primitive, then hold at the observation pose.
    Pause = 1,
    /// Take commands again after a pause.
    Resume = 2,
    /// Controlled stop now (the arm decelerates at its limits; the controller latches).
    Stop = 3,
    /// Recover a latched protective stop or operator stop: the controller unlocks the
    /// protective stop on the robot's dashboard (off its real-time thread), arms a new
    /// control program, returns to the observation pose and waits for the next command. The
    /// panel sends it only after the operator confirmed; the tick itself ignores it.
    Unlock = 4,
}

impl OperatorAction {
    /// The action for a wire number, `None` if unknown.
    pub fn from_wire(v: u32) -> Option<OperatorAction> {
        [
            OperatorAction::Pause,
            OperatorAction::Resume,
            OperatorAction::Stop,
            OperatorAction::Unlock,
        ]
        .into_iter()
        .find(|a| *a as u32 == v)
    }

    /// The action for its name on the panel's API (`pause`, `resume`, `stop`, `unlock`).
    pub fn from_name(name: &str) -> Option<OperatorAction> {
        match name {
            "pause" => Some(OperatorAction::Pause),
            "resume" => Some(OperatorAction::Resume),
            "stop" => Some(OperatorAction::Stop),
            "unlock" => Some(OperatorAction::Unlock),
            _ => None,
        }
    }
}

/// An operator's request to the controller (panel -> controller).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, ZeroCopySend)]
#[repr(C)]
pub struct OperatorCommand {
    /// Sequence per publisher (acted on once); publish = when sent.
    pub header: Header,
    /// An [`OperatorAction`] number.
    pub action: u32,
    /// Zero.
    pub reserved: u32,
}

impl OperatorCommand {
    /// A command for `action` numbered `sequence`, published now.
    pub fn new(action: OperatorAction, sequence: u64) -> OperatorCommand {
        let now = crate::clock::now_ns();
        OperatorCommand {
            header: Header {
                sequence,
                capture_ns: now,
                publish_ns: now,
            },
            action: action as u32,
            reserved: 0,
        }
    }
}

/// The sequence number after `last`: the monotonic clock (ns) when it is larger, so that
/// numbers from every publisher on the machine grow together (see the module docs).
pub fn next_sequence(last: u64) -> u64 {
    last.saturating_add(1).max(crate::clock::now_ns())
}

/// How vision proceeds, as the numbers in [`VisionRequest::mode`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u32)]
pub enum BiteMode {
    /// Decide and publish every bite.
    Autonomous = 0,
    /// Show each proposed bite and publish it only when the operator approves it.
    AskBeforeEachBite = 1,
}

impl BiteMode {
    /// The mode for a wire number, `None` if unknown.
    pub fn from_wire(v: u32) -> Option<BiteMode> {
        match v {
            0 => Some(BiteMode::Autonomous),
            1 => Some(BiteMode::AskBeforeEachBite),
            _ => None,
        }
    }
}

/// An operator's request to vision (panel -> vision): the mode, an approval of a proposed
/// bite, a food piece chosen in the image, the start of a meal. The whole intent travels in
/// every message.
#[derive(Debug, Clone, Copy, Default, PartialEq, ZeroCopySend)]
#[repr(C)]
pub struct VisionRequest {
    /// Sequence per publisher; publish = when sent.
    pub header: Header,
    /// A [`BiteMode`] number.
    pub mode: u32,
    /// 1 when `pick_u`, `pick_v` hold a chosen point, else 0.
    pub has_pick: u32,
    /// The proposal being approved (its decision's sequence; 0 = none).
    pub approve: u64,
    /// Sequence of this pick (a new pick has a new number; 0 = none).
    pub pick_sequence: u64,
    /// The chosen point, pixels in the camera image (x right, y down).
    pub pick_u: f32,
    /// See `pick_u`.
    pub pick_v: f32,
    /// Meals the operator has started (a vision run with `--wait-for-start` begins a meal
    /// each time this grows; 0 = none).
    pub start_meal: u64,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_action_round_trips_by_wire_number_and_by_name() {
        for (name, a) in [
            ("pause", OperatorAction::Pause),
            ("resume", OperatorAction::Resume),
            ("stop", OperatorAction::Stop),
            ("unlock", OperatorAction::Unlock),
        ] {
            assert_eq!(OperatorAction::from_name(name), Some(a));
            assert_eq!(OperatorAction::from_wire(a as u32), Some(a));
        }
        assert_eq!(OperatorAction::from_wire(0), None);
        assert_eq!(OperatorAction::from_wire(5), None);
        assert_eq!(OperatorAction::from_name("servoj"), None);
    }

    #[test]
    fn sequences_grow_with_the_clock_across_publishers() {
        let counted_low = next_sequence(3);
        assert!(
            counted_low > 1_000,
            "a restarted publisher starts above the clock"
        );
        let a = next_sequence(counted_low);
        assert!(a > counted_low);
        assert_eq!(next_sequence(u64::MAX - 1), u64::MAX);
    }
}
