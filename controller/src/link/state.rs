//! The robot state the controller reads, and its decoding from the output recipe.
//!
//! [`STATE_VARIABLES`] is the output recipe the client sets up; [`RobotState::decode`] fills a
//! state from one data package payload in place, with no allocation. The mode numbers are
//! [`lava_rtde::robot_modes`]'.

use lava_rtde::robot_modes::{ROBOT_MODE_RUNNING, RUNTIME_PLAYING, SAFETY_MODE_NORMAL};
use lava_rtde::{DecodeError, Recipe, Value};

/// The output variables, in recipe order.
pub const STATE_VARIABLES: [&str; 12] = [
    "timestamp",
    "actual_q",
    "actual_qd",
    "target_q",
    "robot_mode",
    "safety_mode",
    "runtime_state",
    "speed_scaling",
    "robot_status_bits",
    "safety_status_bits",
    "output_int_register_0",
    "actual_TCP_pose",
];

/// One state package from the robot.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct RobotState {
    /// Controller time, s.
    pub timestamp: f64,
    /// Joint positions, rad.
    pub actual_q: [f64; 6],
    /// Joint velocities, rad/s.
    pub actual_qd: [f64; 6],
    /// The controller's joint reference, rad.
    pub target_q: [f64; 6],
    /// 7 = running.
    pub robot_mode: i32,
    /// 1 = normal, 3 = protective stop.
    pub safety_mode: i32,
    /// 1 = stopped, 2 = playing.
    pub runtime_state: u32,
    /// Speed scaling, 0..1.
    pub speed_scaling: f64,
    /// Bit 0 power on, bit 1 program running.
    pub robot_status_bits: u32,
    /// Bit 0 normal, bit 2 protective stop.
    pub safety_status_bits: u32,
    /// The control program's state register (1 ready, 2 done).
    pub program_state: i32,
    /// Flange pose: x, y, z (m), rotation vector (rad).
    pub tcp_pose: [f64; 6],
}

impl RobotState {
    /// True when the arm can be driven: running, safety normal, the program playing.
    pub fn is_operational(&self) -> bool {
        self.robot_mode == ROBOT_MODE_RUNNING
            && self.safety_mode == SAFETY_MODE_NORMAL
            && self.runtime_state == RUNTIME_PLAYING
    }

    /// Fills the state from a data payload of the [`STATE_VARIABLES`] recipe.
    pub fn decode(&mut self, recipe: &Recipe, payload: &[u8]) -> Result<(), DecodeError> {
        recipe.check(payload)?;
        let v6 = |i| match recipe.read(payload, i) {
            Ok(Value::Vector6d(v)) => Ok(v),
            Ok(_) => Ok([0.0; 6]),
            Err(e) => Err(e),
        };
        let f = |i| recipe.read(payload, i).map(|v| v.as_f64().unwrap_or(0.0));
        let int = |i| recipe.read(payload, i).map(|v| v.as_i64().unwrap_or(0));
        self.timestamp = f(0)?;
        self.actual_q = v6(1)?;
        self.actual_qd = v6(2)?;
        self.target_q = v6(3)?;
        self.robot_mode = int(4)? as i32;
        self.safety_mode = int(5)? as i32;
        self.runtime_state = int(6)? as u32;
        self.speed_scaling = f(7)?;
        self.robot_status_bits = int(8)? as u32;
        self.safety_status_bits = int(9)? as u32;
        self.program_state = int(10)? as i32;
        self.tcp_pose = v6(11)?;
        Ok(())
    }
}
