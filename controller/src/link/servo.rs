//! The servo command and recipe, from the shared register protocol.
//!
//! The recipe, the command codes and the register layout are the shared register protocol's
//! ([`lava_rtde::register_protocol`]): ur_rtde's servoJ layout, so one simulator and one
//! control-program protocol serve both clients.

pub use lava_rtde::register_protocol::{cmd as command, SERVO_INPUT_VARIABLES as SERVO_VARIABLES};

/// One servoj command (the shared protocol's [`lava_rtde::register_protocol::ServoJ`]).
pub type ServoCommand = lava_rtde::register_protocol::ServoJ;
