//! The robot link: everything the controller says to a UR controller (or `lava-sim`).
//!
//! - [`rtde_client`]: the RTDE client, socket glue over `lava_rtde::ClientSession` (set-up,
//!   non-blocking state reads, servo writes that never wait);
//! - [`dashboard`]: the dashboard client (port 29999);
//! - [`control_program`]: the URScript control program template and its upload;
//! - [`servo`]: the servo command and input recipe (the shared register protocol's);
//! - [`state`]: the robot state and its output recipe;
//! - [`tcp`]: opening the TCP connections;
//! - [`error`]: the link's error type, [`LinkError`].
//!
//! [`RobotLink::open`] does the whole start-up in order: RTDE set-up and start, dashboard,
//! control program upload, then waits until the program runs and reports ready.

pub mod control_program;
pub mod dashboard;
pub mod error;
pub mod rtde_client;
pub mod servo;
pub mod state;
pub mod tcp;

pub use dashboard::Dashboard;
pub use error::LinkError;
pub use rtde_client::{PollError, PollReport, RtdeClient, SendError, StaleState};
pub use servo::ServoCommand;
pub use state::RobotState;

use lava_config::ControllerConfig;
use lava_rtde::register_protocol as protocol;
use lava_rtde::robot_modes::{
    ROBOT_MODE_RUNNING, RUNTIME_PLAYING, SAFETY_MODE_NORMAL, SAFETY_MODE_PROTECTIVE_STOP,
};
use protocol::cmd;
use std::net::SocketAddr;
use std::time::Duration;

/// How long the control program may take to report ready after upload.
pub const PROGRAM_START_TIMEOUT: Duration = Duration::from_secs(5);

/// State packages in a row that must show the program playing and ready before the link is
/// open.
const ARMED_PACKAGES: u32 = 5;

/// A robot with LAVA's control program running.
#[derive(Debug)]
pub struct RobotLink {
    /// The RTDE client.
    pub rtde: RtdeClient,
    /// The dashboard client.
    pub dashboard: Dashboard,
}

/// Refuses a robot that cannot be driven, with what the operator should do.
fn check_ready(s: &RobotState) -> Result<(), LinkError> {
    let hint = if s.safety_mode == SAFETY_MODE_PROTECTIVE_STOP {
        "protective stop: find the cause, then unlock it on the pendant or the dashboard"
    } else if s.safety_mode != SAFETY_MODE_NORMAL {
        "emergency or safeguard stop: release it, then power on and release the brakes"
    } else if s.robot_mode != ROBOT_MODE_RUNNING {
        "power on and release the brakes (pendant, or dashboard `power on`, `brake release`)"
    } else {
        return Ok(());
    };
    Err(LinkError::RobotNotReady {
        robot_mode: s.robot_mode,
        safety_mode: s.safety_mode,
        hint,
    })
}

impl RobotLink {
    /// Connects, uploads the control program and waits until it is ready.
    pub fn open(cfg: &ControllerConfig) -> Result<RobotLink, LinkError> {
        let r = &cfg.robot;
        let addr = |port| SocketAddr::from((r.host, port));
        let frequency = 1.0 / cfg.servo.period_s;
        let mut rtde = RtdeClient::connect(addr(r.rtde_port), r.timeout, frequency)?;
        rtde.set_stop_deceleration(cfg.servo.stop_deceleration);
        let mut dashboard = Dashboard::connect(addr(r.dashboard_port), r.timeout)?;
        rtde.wait_for(r.timeout, "first state package", None, |_| true)?;
        check_ready(rtde.state())?;
        if rtde.state().runtime_state == RUNTIME_PLAYING {
            tracing::warn!("a program is already running on the robot: stopping it");
            dashboard.command(dashboard::DashboardCommand::Stop)?;
            rtde.wait_for(r.timeout, "program to stop", None, |s| {
                s.runtime_state != RUNTIME_PLAYING
            })?;
        }
        rtde.send_command(cmd::NONE, 0.0)?;
        let script = control_program::render(&cfg.servo);
        let mut upload = control_program::upload(addr(r.script_port), &script, r.timeout)?;
        let none = Some(cmd::NONE);
        // Ready in ARMED_PACKAGES state packages in a row while "none" is being sent: the
        // register can still show READY from an earlier program for a package or two after
        // this one starts (it writes ARMING first).
        let mut in_a_row = 0;
        let started = rtde.wait_for(PROGRAM_START_TIMEOUT, "control program ready", none, |s| {
            let ready =
                s.runtime_state == RUNTIME_PLAYING && s.program_state == protocol::state::READY;
            in_a_row = if ready { in_a_row + 1 } else { 0 };
            in_a_row >= ARMED_PACKAGES
        });
        match started {
            Ok(()) => Ok(RobotLink { rtde, dashboard }),
            Err(LinkError::Timeout { .. }) => Err(LinkError::ProgramNotStarted {
                timeout: PROGRAM_START_TIMEOUT,
                reason: upload.reply().unwrap_or_else(|| {
                    let s = rtde.state();
                    format!(
                        "runtime_state {}, safety_mode {}, program register {}",
                        s.runtime_state, s.safety_mode, s.program_state
                    )
                }),
            }),
            Err(e) => Err(e),
        }
    }

    /// Stops the control program: servo stop, then stop script; waits until it has ended.
    pub fn close(mut self, timeout: Duration) -> Result<(), LinkError> {
        use cmd::{NONE, SERVO_STOP, STOP_SCRIPT};
        self.rtde
            .wait_for(timeout, "servo stop done", Some(SERVO_STOP), |s| {
                s.program_state == protocol::state::DONE || !s.is_operational()
            })?;
        self.rtde.wait_for(timeout, "clear", Some(NONE), |s| {
            s.program_state == protocol::state::READY || !s.is_operational()
        })?;
        self.rtde
            .wait_for(timeout, "program end", Some(STOP_SCRIPT), |s| {
                s.runtime_state != RUNTIME_PLAYING
            })
    }
}
