//! [`VisionStatus`]: what `lava-vision` is doing, published on every change and a few times a
//! second (for the operator, the panel and tests).
//!
//! Invariants: fixed size, no pointer; `state` and `error` are plain integers (a reader
//! refuses values it does not know).

use crate::header::Header;
use iceoryx2::prelude::ZeroCopySend;

/// Vision's states, as the numbers in [`VisionStatus::state`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u32)]
pub enum VisionState {
    /// Loading models, opening ports.
    Starting = 0,
    /// Waiting for the arm to be still at the observation pose.
    WaitingForArm = 1,
    /// Deciding on a frame.
    Deciding = 2,
    /// A command is out; waiting for the controller to finish it.
    WaitingDone = 3,
    /// No frame for the camera-lost bound: retrying, no command.
    CameraLost = 4,
    /// No controller status for the status-lost bound: not deciding.
    ControllerLost = 5,
    /// The controller is faulted: not deciding.
    ControllerFaulted = 6,
    /// The bowl is done.
    BowlDone = 7,
    /// "Ask before each bite": a proposed bite waits for the operator's approval.
    AwaitingApproval = 8,
    /// Waiting for the operator to start a meal (`lava-vision run --wait-for-start`).
    WaitingForStart = 9,
}

impl VisionState {
    /// The state for a wire number.
    pub fn from_wire(v: u32) -> Option<VisionState> {
        use VisionState::*;
        [
            Starting,
            WaitingForArm,
            Deciding,
            WaitingDone,
            CameraLost,
            ControllerLost,
            ControllerFaulted,
            BowlDone,
            AwaitingApproval,
            WaitingForStart,
        ]
        .into_iter()
        .find(|s| *s as u32 == v)
    }

    /// A short name.
    pub fn name(self) -> &'static str {
        match self {
            VisionState::Starting => "starting",
            VisionState::WaitingForArm => "waiting_for_arm",
            VisionState::Deciding => "deciding",
            VisionState::WaitingDone => "waiting_done",
            VisionState::CameraLost => "camera_lost",
            VisionState::ControllerLost => "controller_lost",
            VisionState::ControllerFaulted => "controller_faulted",
            VisionState::BowlDone => "bowl_done",
            VisionState::AwaitingApproval => "awaiting_approval",
            VisionState::WaitingForStart => "waiting_for_start",
        }
    }
}

/// Vision's last error, as the numbers in [`VisionStatus::error`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u32)]
pub enum VisionError {
    /// None.
    None = 0,
    /// A frame of the wrong size or unreadable.
    BadFrame = 1,
    /// A network failed or gave a non-finite output.
    Inference = 2,
    /// No bowl in the frame.
    NoBowl = 3,
    /// The controller refused the command.
    Refused = 4,
    /// The camera pose could not be known.
    NoPose = 5,
    /// The camera's image stopped changing (frozen): treated as a lost camera.
    CameraFrozen = 6,
}

impl VisionError {
    /// The error for a wire number.
    pub fn from_wire(v: u32) -> Option<VisionError> {
        use VisionError::*;
        [
            None,
            BadFrame,
            Inference,
            NoBowl,
            Refused,
            NoPose,
            CameraFrozen,
        ]
        .into_iter()
        .find(|e| *e as u32 == v)
    }
}

/// Vision's status.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, ZeroCopySend)]
#[repr(C)]
pub struct VisionStatus {
    /// Sequence per publisher; capture = the last frame used; publish = when sent.
    pub header: Header,
    /// A [`VisionState`] number.
    pub state: u32,
    /// A [`VisionError`] number (the last one).
    pub error: u32,
    /// Frames received.
    pub frames: u64,
    /// Frames skipped as bad (wrong size, unreadable).
    pub bad_frames: u64,
    /// Decisions made (commands published).
    pub decisions: u64,
    /// Frames that gave no decision because of an error.
    pub errors: u64,
    /// Sequence of the last command published.
    pub last_command: u64,
    /// Capture of the frame the last command came from -> its publication, ns.
    pub last_latency_ns: u64,
}
