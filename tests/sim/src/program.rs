//! Control programs the simulator recognises, and which of them runs.
//!
//! The simulator cannot run URScript. It recognises two programs: ur_rtde's
//! `def rtde_control():` (by its first line) and LAVA's own, by its
//! [`ProgramHeader`](lava_rtde::register_protocol::ProgramHeader): the first line names the
//! program and carries the numbers it was generated with; the script's body is not read.
//! Both speak the register protocol of [`lava_rtde::register_protocol`], which
//! [`crate::robot`] emulates. Anything else is refused with a reason; the robot's runtime
//! state stays stopped.

use lava_rtde::register_protocol::{ProgramHeader, ProgramHeaderError, PROGRAM_MAGIC};

/// ur_rtde's control script's first line.
pub const UR_RTDE_START: &str = "def rtde_control():";

/// Which program runs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ProgramKind {
    /// ur_rtde's `rtde_control`: servo parameters come with each command.
    UrRtde,
    /// LAVA's control program, with the numbers of its header.
    Lava(ProgramHeader),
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
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ScriptRefusal {
    /// Not a program this simulator can emulate.
    #[error("lava-sim runs only ur_rtde's rtde_control and LAVA's control program; refused a script starting {start:?}")]
    Unknown {
        /// The first line of the script.
        start: String,
    },
    /// A LAVA program whose header is missing a number or has one out of range.
    #[error(transparent)]
    BadHeader(#[from] ProgramHeaderError),
    /// The robot is in protective stop.
    #[error("the robot is in protective stop: unlock it first")]
    ProtectiveStop,
    /// The robot is not running (powered off or idle after an emergency stop).
    #[error("the robot is not running (robot_mode {robot_mode}, safety_mode {safety_mode}): release the emergency stop, power on, release the brakes")]
    NotRunning {
        /// `robot_mode`.
        robot_mode: i32,
        /// `safety_mode`.
        safety_mode: i32,
    },
}

/// Recognises a complete uploaded script.
pub fn recognise(script: &str) -> Result<ProgramKind, ScriptRefusal> {
    let trimmed = script.trim_start();
    if trimmed.starts_with(PROGRAM_MAGIC) {
        return Ok(ProgramKind::Lava(ProgramHeader::parse(script)?));
    }
    if trimmed.starts_with(UR_RTDE_START) {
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
