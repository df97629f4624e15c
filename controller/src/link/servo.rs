//! The input recipes the client writes, and packing of servo commands (sans-IO).
//!
//! The layout is ur_rtde's servoJ recipe, so one simulator and one control-program protocol
//! serve both clients: `input_int_register_0` the command, `input_double_register_0..5` q,
//! 6 speed, 7 acceleration, 8 t, 9 lookahead time, 10 gain.

use lava_rtde::{EncodeError, Recipe, Value};

/// The servo recipe's variables.
pub const SERVO_VARIABLES: &str = "input_int_register_0,input_double_register_0,input_double_register_1,input_double_register_2,input_double_register_3,input_double_register_4,input_double_register_5,input_double_register_6,input_double_register_7,input_double_register_8,input_double_register_9,input_double_register_10";

/// Command codes on `input_int_register_0` (shared with ur_rtde).
pub mod command {
    /// Clear.
    pub const NONE: i32 = 0;
    /// servoj.
    pub const SERVOJ: i32 = 11;
    /// Servo stop.
    pub const SERVO_STOP: i32 = 16;
    /// Stop the control program.
    pub const STOP_SCRIPT: i32 = 255;
}

/// One servoj command.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ServoCommand {
    /// Joint target, rad.
    pub q: [f64; 6],
    /// servoj `t`, s (one period).
    pub t: f64,
    /// Lookahead time, s.
    pub lookahead: f64,
    /// Gain.
    pub gain: f64,
}

/// Packs a servoj command into `out`; returns the package length.
pub fn encode_servo(
    recipe: &Recipe,
    cmd: &ServoCommand,
    out: &mut [u8],
) -> Result<usize, EncodeError> {
    let q = cmd.q;
    let values = [
        Value::Int32(command::SERVOJ),
        Value::Double(q[0]),
        Value::Double(q[1]),
        Value::Double(q[2]),
        Value::Double(q[3]),
        Value::Double(q[4]),
        Value::Double(q[5]),
        Value::Double(0.0),
        Value::Double(0.0),
        Value::Double(cmd.t),
        Value::Double(cmd.lookahead),
        Value::Double(cmd.gain),
    ];
    recipe.encode(&values, out)
}

/// Packs a bare command (clear, servo stop, stop script) with the servo recipe; the double
/// registers carry the stop deceleration in register 0.
pub fn encode_command(
    recipe: &Recipe,
    code: i32,
    deceleration: f64,
    out: &mut [u8],
) -> Result<usize, EncodeError> {
    let mut values = [Value::Double(0.0); 12];
    values[0] = Value::Int32(code);
    values[1] = Value::Double(deceleration);
    recipe.encode(&values, out)
}
