//! Operator messages: what a person asks for through the panel (`lava-panel`), as typed
//! payloads to the controller ([`OperatorCommand`]) and to vision ([`VisionRequest`]).
//!
//! Invariants: fixed size, no pointer; the action and mode are plain integers that a reader
//! refuses when it does not know them. Each message carries its own sequence number; a
//! reader acts on a sequence once (the newest sample wins, nothing is queued), so a repeated
//! or replayed message does nothing new. Nothing here can carry a script, a joint target or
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
}

impl OperatorAction {
    /// The action for a wire number, `None` if unknown.
    pub fn from_wire(v: u32) -> Option<OperatorAction> {
        [
            OperatorAction::Pause,
            OperatorAction::Resume,
            OperatorAction::Stop,
        ]
        .into_iter()
        .find(|a| *a as u32 == v)
    }

    /// The action for its name on the panel's API (`pause`, `resume`, `stop`).
    pub fn from_name(name: &str) -> Option<OperatorAction> {
        match name {
            "pause" => Some(OperatorAction::Pause),
            "resume" => Some(OperatorAction::Resume),
            "stop" => Some(OperatorAction::Stop),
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
/// bite, a food piece chosen in the image. The whole intent travels in every message.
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
}
