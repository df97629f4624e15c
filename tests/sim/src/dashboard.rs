//! The dashboard server's command language (port 29999), sans-IO: one line in, one line out.
//!
//! Replies end in `\n` only (ur_rtde does not strip `\r`) and use the real controller's exact
//! words where clients compare them (`Stopped`, `Protective stop releasing`). Some commands
//! exist only in the simulator, for tests: `sim stats` (counters as `key=value` pairs),
//! `sim protective stop` (injects a protective stop), `sim emergency stop` / `sim release
//! emergency stop` (the pendant's button pressed and pulled out again; the operator then
//! sends `power on` and `brake release`), `sim pause state` / `sim resume state`
//! (the RTDE state stream stops and starts again, the socket open), `sim garble state` (the
//! next state package is replaced by bytes that are not RTDE), and the bowl world's `sim tally`,
//! `sim load NAME [SEED]` and `sim rotate bowl DEG` ([`crate::scene::commands`], answered by
//! the server outside the robot's lock).

use crate::shared_robot::{SharedRobot, StateFault};
use lava_rtde::robot_modes::{
    ROBOT_MODE_IDLE, ROBOT_MODE_POWER_OFF, RUNTIME_PLAYING, SAFETY_MODE_PROTECTIVE_STOP,
    SAFETY_MODE_ROBOT_EMERGENCY_STOP,
};

/// The greeting sent on connect.
pub const GREETING: &str = "Connected: Universal Robots Dashboard Server";

/// What to send back, and whether to close afterwards.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Reply {
    /// The reply line, without its `\n`.
    pub line: String,
    /// Close the connection after sending.
    pub close: bool,
}

fn line(text: impl Into<String>) -> Reply {
    Reply {
        line: text.into(),
        close: false,
    }
}

/// Answers one command line.
pub fn answer(command: &str, shared: &mut SharedRobot) -> Reply {
    let robot = &mut shared.robot;
    let [major, minor, bugfix, build] = robot.config().version;
    let cmd = command.trim();
    match cmd {
        "PolyscopeVersion" => line(format!(
            "URSoftware {major}.{minor}.{bugfix}.{build} (Mar 22 2021)"
        )),
        "version" => line(format!("Version: {major}.{minor}.{bugfix}.{build}")),
        "get serial number" => line(robot.config().serial_number.clone()),
        "get robot model" => line("UR5"),
        "is in remote control" => line("true"),
        "robotmode" => line(format!(
            "Robotmode: {}",
            match robot.robot_mode() {
                ROBOT_MODE_POWER_OFF => "POWER_OFF",
                ROBOT_MODE_IDLE => "IDLE",
                _ => "RUNNING",
            }
        )),
        "safetymode" | "safetystatus" => {
            let word = match robot.safety_mode() {
                SAFETY_MODE_PROTECTIVE_STOP => "PROTECTIVE_STOP",
                SAFETY_MODE_ROBOT_EMERGENCY_STOP => "ROBOT_EMERGENCY_STOP",
                _ => "NORMAL",
            };
            let prefix = if cmd == "safetymode" {
                "Safetymode"
            } else {
                "Safetystatus"
            };
            line(format!("{prefix}: {word}"))
        }
        "programState" => match robot.program() {
            Some(p) => line(format!("PLAYING {}", p.name())),
            None => line("STOPPED <unnamed>"),
        },
        "running" => line(format!(
            "Program running: {}",
            robot.runtime_state() == RUNTIME_PLAYING
        )),
        "get loaded program" => match robot.program() {
            Some(p) => line(format!("Loaded program: {}", p.name())),
            None => line("No program loaded"),
        },
        "stop" => {
            robot.stop_program();
            line("Stopped")
        }
        "pause" => line("Failed to execute: pause"),
        "play" => line("Failed to execute: play"),
        "unlock protective stop" => {
            if robot.unlock_protective_stop() {
                line("Protective stop releasing")
            } else {
                line("Cannot unlock protective stop: the robot is emergency stopped")
            }
        }
        "close safety popup" => line("closing safety popup"),
        "close popup" => line("closing popup"),
        "power on" => {
            if robot.power_on() || robot.robot_mode() != ROBOT_MODE_POWER_OFF {
                line("Powering on")
            } else {
                line("Failed to execute: power on (release the emergency stop first)")
            }
        }
        "power off" => line("Powering off"),
        "brake release" => {
            robot.brake_release();
            line("Brake releasing")
        }
        "quit" => Reply {
            line: "Disconnected".to_owned(),
            close: true,
        },
        "sim stats" => {
            let c = robot.counters();
            line(format!(
                "targets={} violations={} protective_stops={} emergency_stops={} watchdog_stops={} scripts_refused={} programs_started={} targets_dropped={} protocol_errors={} tick={} last_violation={}",
                c.targets, c.violations, c.protective_stops, c.emergency_stops, c.watchdog_stops, c.scripts_refused,
                c.programs_started, c.targets_dropped, c.protocol_errors, robot.tick(),
                robot.last_violation().map_or("none".to_owned(), |v| format!("{v:?}").replace(' ', ""))
            ))
        }
        "sim protective stop" => {
            robot.protective_stop(None);
            line("Protective stop injected")
        }
        "sim emergency stop" => {
            robot.emergency_stop();
            line("Emergency stop pressed")
        }
        "sim release emergency stop" => {
            robot.release_emergency_stop();
            line("Emergency stop released")
        }
        "sim pause state" => {
            shared.state_fault = StateFault::Paused;
            line("State stream paused")
        }
        "sim resume state" => {
            shared.state_fault = StateFault::None;
            line("State stream resumed")
        }
        "sim garble state" => {
            shared.state_fault = StateFault::GarbleOnce;
            line("Next state package garbled")
        }
        _ if cmd.starts_with("popup ") => line("showing popup"),
        _ => line(format!("could not understand: '{cmd}'")),
    }
}
