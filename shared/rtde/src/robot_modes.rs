//! The controller's mode numbers as RTDE reports them (`robot_mode`, `safety_mode`,
//! `runtime_state`, `robot_status_bits`, `safety_status_bits`), defined once for the client
//! and the simulator. Values are the UR RTDE guide's.

/// `robot_mode` POWER_OFF: the arm has no power (after an emergency stop, until powered on).
pub const ROBOT_MODE_POWER_OFF: i32 = 3;
/// `robot_mode` IDLE: powered, brakes engaged.
pub const ROBOT_MODE_IDLE: i32 = 5;
/// `robot_mode` RUNNING: powered, brakes released, ready to move.
pub const ROBOT_MODE_RUNNING: i32 = 7;

/// `safety_mode` NORMAL.
pub const SAFETY_MODE_NORMAL: i32 = 1;
/// `safety_mode` PROTECTIVE_STOP.
pub const SAFETY_MODE_PROTECTIVE_STOP: i32 = 3;
/// `safety_mode` SYSTEM_EMERGENCY_STOP: an external emergency-stop input.
pub const SAFETY_MODE_SYSTEM_EMERGENCY_STOP: i32 = 6;
/// `safety_mode` ROBOT_EMERGENCY_STOP: the teach pendant's emergency-stop button.
pub const SAFETY_MODE_ROBOT_EMERGENCY_STOP: i32 = 7;

/// `runtime_state` STOPPED: no program runs.
pub const RUNTIME_STOPPED: u32 = 1;
/// `runtime_state` PLAYING: a program runs.
pub const RUNTIME_PLAYING: u32 = 2;

/// `robot_status_bits` bit 0: power on.
pub const ROBOT_STATUS_POWER_ON: u32 = 1 << 0;
/// `robot_status_bits` bit 1: a program is running (what ur_rtde's `isProgramRunning` reads).
pub const ROBOT_STATUS_PROGRAM_RUNNING: u32 = 1 << 1;

/// `safety_status_bits` bit 0: normal mode.
pub const SAFETY_STATUS_NORMAL: u32 = 1 << 0;
/// `safety_status_bits` bit 2: protective stopped.
pub const SAFETY_STATUS_PROTECTIVE_STOPPED: u32 = 1 << 2;
/// `safety_status_bits` bit 6: robot emergency stopped (the pendant's button).
pub const SAFETY_STATUS_ROBOT_EMERGENCY_STOPPED: u32 = 1 << 6;
/// `safety_status_bits` bit 7: emergency stopped (any source).
pub const SAFETY_STATUS_EMERGENCY_STOPPED: u32 = 1 << 7;
