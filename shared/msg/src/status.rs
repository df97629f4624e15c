//! The controller's status: what it is doing, what it finished, what went wrong.

use crate::header::Header;
use iceoryx2::prelude::ZeroCopySend;

/// Executor states, as the numbers in [`ControllerStatus::state`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u32)]
pub enum ControllerState {
    /// Connecting, not streaming yet.
    Starting = 0,
    /// Moving to the observation pose.
    MoveToObservation = 1,
    /// At the observation pose, waiting for a command.
    WaitCommand = 2,
    /// A command was accepted; its trajectory is being planned (arm holds).
    Planning = 3,
    /// Executing the primitive's trajectory.
    Execute = 4,
    /// Lifting the spoon out of the bowl.
    Lift = 5,
    /// Moving to the bite-transfer pose.
    MoveToTransfer = 6,
    /// Holding at the bite-transfer pose.
    Transfer = 7,
    /// Returning to the observation pose.
    Return = 8,
    /// The bowl is done: holding at the observation pose.
    Done = 9,
    /// Stopping (controlled deceleration) after a fault.
    Stopping = 10,
    /// Faulted: not streaming, waiting for an operator.
    Faulted = 11,
    /// Paused by the operator: holding at the observation pose, taking no command.
    Paused = 12,
}

impl ControllerState {
    /// The state for a wire number.
    pub fn from_wire(v: u32) -> Option<ControllerState> {
        use ControllerState::*;
        [
            Starting,
            MoveToObservation,
            WaitCommand,
            Planning,
            Execute,
            Lift,
            MoveToTransfer,
            Transfer,
            Return,
            Done,
            Stopping,
            Faulted,
            Paused,
        ]
        .into_iter()
        .find(|s| *s as u32 == v)
    }

    /// A short name (`wait_command`, `execute`, ...).
    pub fn name(self) -> &'static str {
        use ControllerState::*;
        match self {
            Starting => "starting",
            MoveToObservation => "move_to_observation",
            WaitCommand => "wait_command",
            Planning => "planning",
            Execute => "execute",
            Lift => "lift",
            MoveToTransfer => "move_to_transfer",
            Transfer => "transfer",
            Return => "return",
            Done => "done",
            Stopping => "stopping",
            Faulted => "faulted",
            Paused => "paused",
        }
    }
}

/// Fault codes, as the numbers in [`ControllerStatus::fault`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u32)]
pub enum FaultCode {
    /// No fault.
    None = 0,
    /// The robot is not running or its program stopped.
    RobotNotRunning = 1,
    /// The robot is in protective stop.
    ProtectiveStop = 2,
    /// No fresh robot state within the staleness bound.
    StaleState = 3,
    /// The RTDE connection failed.
    ConnectionLost = 4,
    /// A target broke a safety limit; the controller stopped the arm.
    SafetyLimit = 5,
    /// A planned trajectory was not ready in time or the planner died.
    Planner = 6,
    /// The robot sent a package that is not RTDE: the link cannot be trusted.
    MalformedPackage = 7,
    /// The RTDE socket did not take a servo package within its tick: controlled stop.
    SendStalled = 8,
    /// The robot is emergency stopped (the pendant's button or an external input).
    EmergencyStop = 9,
    /// The operator stopped the arm (controlled stop).
    OperatorStop = 10,
}

impl FaultCode {
    /// The fault for a wire number.
    pub fn from_wire(v: u32) -> Option<FaultCode> {
        use FaultCode::*;
        [
            None,
            RobotNotRunning,
            ProtectiveStop,
            StaleState,
            ConnectionLost,
            SafetyLimit,
            Planner,
            MalformedPackage,
            SendStalled,
            EmergencyStop,
            OperatorStop,
        ]
        .into_iter()
        .find(|s| *s as u32 == v)
    }
}

/// The controller's status, published every few ticks and on every change (of anything but
/// the header, the overrun count and the joints).
#[derive(Debug, Clone, Copy, Default, PartialEq, ZeroCopySend)]
#[repr(C)]
pub struct ControllerStatus {
    /// Sequence and timestamps (capture = the robot state the status reflects).
    pub header: Header,
    /// A [`ControllerState`] number.
    pub state: u32,
    /// A [`FaultCode`] number (0: none).
    pub fault: u32,
    /// Sequence number of the command being executed (0: none).
    pub executing: u64,
    /// Sequence number of the last command finished (0: none).
    pub last_finished: u64,
    /// Sequence number of the last command refused (0: none).
    pub last_refused: u64,
    /// Why the last refused command was refused (a [`crate::CommandRefusal`] number).
    pub refusal: u32,
    /// 1 when the command stream is stale (no command for the vision staleness bound while
    /// waiting), else 0.
    pub vision_stale: u32,
    /// Scoops (primitives) completed.
    pub scoops: u64,
    /// Ticks that woke after their next deadline.
    pub overruns: u64,
    /// When the controller entered `state` (the tick's wake-up, `CLOCK_MONOTONIC` ns).
    pub state_since_ns: u64,
    /// The robot's measured joints at `header.capture_ns`, rad (a real camera's pose at
    /// capture comes from these).
    pub actual_q: [f64; 6],
}
