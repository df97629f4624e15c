//! Control programs the simulator recognises, and the emulation of their register protocol.
//!
//! The simulator cannot run URScript. It recognises two programs by their text: ur_rtde's
//! `def rtde_control():` and LAVA's own (`# lava-control-program v1`, generated from a template
//! filled with numbers only), and emulates the register protocol they share:
//!
//! - `input_int_register_0` holds the command: 0 none, 11 servoj (`input_double_register_0..5`
//!   q, 6 speed, 7 acceleration, 8 t, 9 lookahead time, 10 gain), 16 servo stop (register 0:
//!   deceleration), 35 set watchdog (register 0: minimum frequency, Hz), 255 stop script.
//! - `output_int_register_0`: 1 ready; 2 done with a one-shot command, until the client writes 0.
//!   Streaming commands (servoj) leave it at 1.
//! - The watchdog (ur_rtde's `setWatchdog`, or LAVA's template value) stops the program when no
//!   input package holding `input_int_register_0` has arrived within its period.
//!
//! Anything else is refused with a reason; the robot's runtime state stays stopped.

/// Command codes on `input_int_register_0` (ur_rtde's numbering).
pub mod cmd {
    /// No command (clear).
    pub const NONE: i32 = 0;
    /// servoj: streaming joint target.
    pub const SERVOJ: i32 = 11;
    /// servo stop.
    pub const SERVO_STOP: i32 = 16;
    /// set watchdog.
    pub const SET_WATCHDOG: i32 = 35;
    /// stop script.
    pub const STOP_SCRIPT: i32 = 255;
    /// ur_rtde's real-time commands: they run on every pass and never signal done.
    pub const STREAMING: [i32; 15] = [6, 9, 10, 11, 24, 25, 26, 27, 38, 58, 66, 67, 68, 69, 70];
}

/// `output_int_register_0` values.
pub mod state {
    /// Ready for a command.
    pub const READY: i32 = 1;
    /// Done with a one-shot command.
    pub const DONE: i32 = 2;
}

/// The first line of every LAVA control program.
pub const LAVA_HEADER: &str = "# lava-control-program v1";

/// The numbers a LAVA control program was generated with.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LavaParams {
    /// Servo period, s.
    pub period: f64,
    /// Lookahead time, s.
    pub lookahead: f64,
    /// Gain.
    pub gain: f64,
    /// Watchdog: periods without a fresh command register before the program stops.
    pub watchdog_periods: u32,
    /// Deceleration of stops, rad/s^2.
    pub stop_deceleration: f64,
}

/// Which program runs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ProgramKind {
    /// ur_rtde's `rtde_control`.
    UrRtde,
    /// LAVA's control program.
    Lava(LavaParams),
}

impl ProgramKind {
    /// The program's name, as the dashboard reports it.
    pub fn name(&self) -> &'static str {
        match self {
            ProgramKind::UrRtde => "rtde_control",
            ProgramKind::Lava(_) => "lava_control",
        }
    }
}

/// Why an uploaded script is not run.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ScriptRefusal {
    /// Not a program this simulator can emulate.
    #[error("lava-sim runs only ur_rtde's rtde_control and LAVA's control program; refused a script starting {start:?}")]
    Unknown {
        /// The first line of the script.
        start: String,
    },
    /// A LAVA program with a missing or out-of-range number.
    #[error("LAVA control program: {field} {problem}")]
    BadParameter {
        /// The parameter.
        field: &'static str,
        /// What is wrong.
        problem: String,
    },
}

/// Recognises a complete uploaded script.
pub fn recognise(script: &str) -> Result<ProgramKind, ScriptRefusal> {
    let trimmed = script.trim_start();
    if trimmed.starts_with(LAVA_HEADER) {
        return parse_lava(script).map(ProgramKind::Lava);
    }
    if trimmed.starts_with("def rtde_control():") {
        return Ok(ProgramKind::UrRtde);
    }
    Err(ScriptRefusal::Unknown {
        start: trimmed
            .lines()
            .next()
            .unwrap_or("")
            .chars()
            .take(60)
            .collect(),
    })
}

/// True when `text` holds a whole program (its last non-empty line is `end` at column 0).
pub fn is_complete(text: &str) -> bool {
    text.lines()
        .rev()
        .find(|l| !l.trim().is_empty())
        .is_some_and(|l| l.trim_end() == "end")
}

fn parse_lava(script: &str) -> Result<LavaParams, ScriptRefusal> {
    let number = |field: &'static str, min: f64, max: f64| -> Result<f64, ScriptRefusal> {
        let key = format!("global {field} = ");
        let text = script
            .lines()
            .find_map(|l| l.trim().strip_prefix(key.as_str()))
            .ok_or(ScriptRefusal::BadParameter {
                field,
                problem: "is missing".to_owned(),
            })?;
        let value: f64 = text
            .trim()
            .parse()
            .map_err(|_| ScriptRefusal::BadParameter {
                field,
                problem: format!("is not a number: {text:?}"),
            })?;
        if value.is_finite() && (min..=max).contains(&value) {
            Ok(value)
        } else {
            Err(ScriptRefusal::BadParameter {
                field,
                problem: format!("= {value} is outside [{min}, {max}]"),
            })
        }
    };
    Ok(LavaParams {
        period: number("LAVA_PERIOD", 0.001, 0.01)?,
        lookahead: number("LAVA_LOOKAHEAD", 0.03, 0.2)?,
        gain: number("LAVA_GAIN", 100.0, 2000.0)?,
        watchdog_periods: number("LAVA_WATCHDOG_PERIODS", 1.0, 500.0)? as u32,
        stop_deceleration: number("LAVA_STOP_DECELERATION", 0.1, 40.0)?,
    })
}
