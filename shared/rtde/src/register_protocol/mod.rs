//! The register protocol between an RTDE client and the control program running on the
//! controller: ur_rtde's numbering, which LAVA's own control program speaks too, so one
//! simulator and one client serve both.
//!
//! This module owns every number of that protocol, for the client (`lava-controller`'s link),
//! the URScript template it fills and the simulator's emulation of the program:
//!
//! - `input_int_register_`[`COMMAND_REGISTER`] holds the command ([`cmd`]): 0 none, 11 servoj,
//!   16 servo stop, 35 set watchdog, 255 stop script;
//! - the command's arguments are in `input_double_register_0..`: servoj's layout is
//!   [`servoj`] (q 0..5, 6 speed, 7 acceleration, 8 t, 9 lookahead time, 10 gain); a one-shot
//!   command's single argument (stop deceleration, watchdog frequency) is
//!   [`ARGUMENT_REGISTER`];
//! - `output_int_register_`[`STATE_REGISTER`] is the program's answer ([`state`]): 1 ready,
//!   2 done with a one-shot command until the client writes 0; streaming commands leave it 1;
//! - [`ProgramHeader`]: the first line of LAVA's control program, which names it and carries
//!   the numbers it was generated with (the simulator recognises the program by it).
//!
//! Invariant: [`SERVO_INPUT_VARIABLES`] lists exactly the registers of this layout, command
//! first (tested), and [`ServoJ::to_values`] / [`ServoJ::from_doubles`] are inverse.

mod header;
mod servoj_command;

pub use header::{script_number, ProgramHeader, ProgramHeaderError, PROGRAM_MAGIC};
pub use servoj_command::{command_values, ServoJ};

/// `input_int_register_N` that holds the command.
pub const COMMAND_REGISTER: usize = 0;
/// `output_int_register_N` that holds the program's state.
pub const STATE_REGISTER: usize = 0;
/// `input_double_register_N` that holds a one-shot command's argument.
pub const ARGUMENT_REGISTER: usize = 0;

/// The servo input recipe: the command register, then the 11 double registers of servoj.
pub const SERVO_INPUT_VARIABLES: &str = "input_int_register_0,input_double_register_0,input_double_register_1,input_double_register_2,input_double_register_3,input_double_register_4,input_double_register_5,input_double_register_6,input_double_register_7,input_double_register_8,input_double_register_9,input_double_register_10";

/// Fields of the servo input recipe.
pub const SERVO_INPUT_FIELDS: usize = 1 + servoj::REGISTERS;

// The layout fits in its registers and the joints come before the other arguments.
const _: () = assert!(servoj::GAIN < servoj::REGISTERS && servoj::Q + 6 <= servoj::SPEED);

/// Command codes on the command register (ur_rtde's numbering).
pub mod cmd {
    /// No command (clear).
    pub const NONE: i32 = 0;
    /// servoj: streaming joint target.
    pub const SERVOJ: i32 = 11;
    /// Servo stop (argument: deceleration, rad/s^2).
    pub const SERVO_STOP: i32 = 16;
    /// Set the watchdog (argument: minimum frequency, Hz).
    pub const SET_WATCHDOG: i32 = 35;
    /// Stop the control program.
    pub const STOP_SCRIPT: i32 = 255;
    /// ur_rtde's real-time commands: they run on every pass and never signal done.
    pub const STREAMING: [i32; 15] = [6, 9, 10, 11, 24, 25, 26, 27, 38, 58, 66, 67, 68, 69, 70];
}

/// Values of the state register.
pub mod state {
    /// Ready for a command.
    pub const READY: i32 = 1;
    /// Done with a one-shot command (until the client writes [`super::cmd::NONE`]).
    pub const DONE: i32 = 2;
    /// LAVA's program has started and acts on no command until the client writes
    /// [`super::cmd::NONE`]: a command left in the register by an earlier session (a stop,
    /// a servoj target) is never carried out.
    pub const ARMING: i32 = 3;
}

/// servoj's arguments in `input_double_register_N`.
pub mod servoj {
    /// First of the six joint targets (registers `Q..Q + 6`).
    pub const Q: usize = 0;
    /// Speed (unused by servoj).
    pub const SPEED: usize = 6;
    /// Acceleration (unused by servoj).
    pub const ACCELERATION: usize = 7;
    /// `t`: how long the command controls the arm, s.
    pub const TIME: usize = 8;
    /// Lookahead time, s.
    pub const LOOKAHEAD: usize = 9;
    /// Gain.
    pub const GAIN: usize = 10;
    /// Double registers servoj uses.
    pub const REGISTERS: usize = 11;
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_servo_recipe_lists_the_layout_command_first() {
        let names: Vec<&str> = SERVO_INPUT_VARIABLES.split(',').collect();
        assert_eq!(names.len(), SERVO_INPUT_FIELDS);
        assert_eq!(
            names.first().copied(),
            Some(format!("input_int_register_{COMMAND_REGISTER}").as_str())
        );
        for (i, name) in names.iter().skip(1).enumerate() {
            assert_eq!(*name, format!("input_double_register_{i}"));
        }
        assert!(cmd::STREAMING.contains(&cmd::SERVOJ));
    }
}
