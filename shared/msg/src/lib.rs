//! LAVA's inter-process messages: the payloads that `lava-vision`, `lava-controller` and the
//! tools exchange over iceoryx2, and the names of their services.
//!
//! - [`header`]: [`Header`], the sequence number and timestamps every payload starts with;
//! - [`command`]: [`PrimitiveCommand`] (vision -> controller);
//! - [`status`]: [`ControllerStatus`] (controller -> everyone);
//! - [`telemetry`]: [`TickTelemetry`], one per control tick;
//! - [`frame`]: [`CameraFrame`], one wrist-camera image (simulator or camera -> vision);
//! - [`truth`]: [`SimTruth`], the simulator's ground truth of a frame (simulator -> tests and
//!   evaluation only);
//! - [`vision_status`]: [`VisionStatus`], what vision is doing (vision -> everyone);
//! - [`decision`]: `DecisionPicture`, a decision drawn over its frame (vision -> panel);
//! - [`operator`]: the operator's requests, `OperatorCommand` (panel -> controller: pause,
//!   resume, stop) and `VisionRequest` (panel -> vision);
//! - [`clock`]: `CLOCK_MONOTONIC` nanoseconds;
//! - [`validate`]: [`validate_command`] and the typed refusal reasons [`CommandRefusal`];
//! - [`service`]: the service names;
//! - [`ports`]: opening publishers and subscribers with one set of service settings.
//!
//! Invariants: every payload is `#[repr(C)]`, fixed-size and holds no pointer, so it can live
//! in shared memory ([`iceoryx2::prelude::ZeroCopySend`]). Fields a peer process writes that
//! select a variant are plain integers, never Rust enums: an unknown value must be
//! representable so that it can be refused, not be undefined behaviour. Timestamps are
//! `CLOCK_MONOTONIC` nanoseconds (the processes share one machine).

pub mod clock;
pub mod command;
pub mod decision;
pub mod frame;
pub mod header;
pub mod operator;
pub mod orphan;
pub mod ports;
pub mod service;
pub mod status;
pub mod telemetry;
pub mod truth;
pub mod validate;
pub mod vision_status;

pub use command::{CommandKind, PrimitiveCommand};
pub use frame::CameraFrame;
pub use header::Header;
pub use status::{ControllerState, ControllerStatus, FaultCode};
pub use telemetry::TickTelemetry;
pub use truth::SimTruth;
pub use validate::{validate_command, CommandLimits, CommandRefusal, ValidCommand};
pub use vision_status::{VisionError, VisionState, VisionStatus};
