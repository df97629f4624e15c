//! Configuration of `lava-controller` (`config/controller*.toml`): the robot link, the servo
//! control program, and (in their own modules) `[limits]`, `[executor]` and `[rt]`.
//!
//! Checked bounds follow URScript's `servoj`: lookahead time 0.03..=0.2 s, gain 100..=2000; the
//! servo rate is 125 or 500 Hz (CB3 or e-Series).

use crate::check::{in_range, int_in_range, ipv4};
use crate::error::FieldError;
use crate::executor::{ExecutorParams, ExecutorRaw};
use crate::limits::{LimitsRaw, SafetyLimits};
use crate::load::Validate;
use crate::rt::{RtParams, RtRaw};
use crate::workcell::WorkcellConfig;
use serde::Deserialize;
use std::net::Ipv4Addr;
use std::time::Duration;

/// The file as written.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ControllerFile {
    /// `[robot]`.
    pub robot: RobotRaw,
    /// `[servo]`.
    pub servo: ServoRaw,
    /// `[limits]`.
    pub limits: LimitsRaw,
    /// `[executor]`.
    pub executor: ExecutorRaw,
    /// `[rt]`.
    pub rt: RtRaw,
}

/// `[robot]` as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RobotRaw {
    /// The robot's (or simulator's) address.
    pub host: String,
    /// RTDE port.
    pub rtde_port: u16,
    /// Dashboard port.
    pub dashboard_port: u16,
    /// Port the control program is uploaded to (30002 secondary or 30003 real-time).
    pub script_port: u16,
    /// Connect and request timeout, s.
    pub timeout_s: f64,
    /// The link counts as lost after this long without a state package, s.
    pub stale_after_s: f64,
}

impl Default for RobotRaw {
    fn default() -> Self {
        RobotRaw {
            host: "127.0.0.1".to_owned(),
            rtde_port: 30004,
            dashboard_port: 29999,
            script_port: 30002,
            timeout_s: 2.0,
            stale_after_s: 0.05,
        }
    }
}

/// `[servo]` as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ServoRaw {
    /// Servo rate, Hz (500 on e-Series).
    pub frequency_hz: f64,
    /// `servoj` lookahead time, s.
    pub lookahead_time: f64,
    /// `servoj` gain.
    pub gain: f64,
    /// The control program stops the arm after this many periods without fresh registers.
    pub watchdog_periods: i64,
    /// Joint deceleration of a stop, rad/s^2.
    pub stop_deceleration: f64,
}

impl Default for ServoRaw {
    fn default() -> Self {
        ServoRaw {
            frequency_hz: 500.0,
            lookahead_time: 0.1,
            gain: 300.0,
            watchdog_periods: 25,
            stop_deceleration: 4.0,
        }
    }
}

/// The checked robot link.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotLink {
    /// Address.
    pub host: Ipv4Addr,
    /// RTDE port.
    pub rtde_port: u16,
    /// Dashboard port.
    pub dashboard_port: u16,
    /// Script upload port.
    pub script_port: u16,
    /// Connect and request timeout.
    pub timeout: Duration,
    /// Staleness bound of the state stream.
    pub stale_after: Duration,
}

/// The checked servo parameters (the numbers the control program template is filled with).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ServoParams {
    /// Servo period, s.
    pub period_s: f64,
    /// Lookahead time, s.
    pub lookahead_time: f64,
    /// Gain.
    pub gain: f64,
    /// Watchdog periods.
    pub watchdog_periods: u32,
    /// Stop deceleration, rad/s^2.
    pub stop_deceleration: f64,
}

/// The checked controller configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct ControllerConfig {
    /// The robot link.
    pub robot: RobotLink,
    /// The servo parameters.
    pub servo: ServoParams,
    /// The safety filter's limits.
    pub limits: SafetyLimits,
    /// The feeding cycle's poses and timings.
    pub executor: ExecutorParams,
    /// Real-time settings of the control thread.
    pub rt: RtParams,
    /// The workcell (bowl, spoon, camera, observation pose).
    pub workcell: WorkcellConfig,
}

impl Default for ControllerConfig {
    fn default() -> Self {
        match ControllerFile::default().validate() {
            Ok(c) => c,
            Err(e) => unreachable!("default controller config invalid: {e:?}"),
        }
    }
}

impl Validate for ControllerFile {
    type Checked = ControllerConfig;

    /// With the default workcell.
    fn validate(self) -> Result<ControllerConfig, FieldError> {
        self.validate_in(&WorkcellConfig::default())
    }
}

/// Loads a controller file (or the defaults when `None`) in `workcell`.
pub fn load_controller(
    file: Option<&std::path::Path>,
    workcell: &WorkcellConfig,
) -> Result<ControllerConfig, crate::ConfigError> {
    let raw = match file {
        Some(path) => crate::load::read_raw::<ControllerFile>(path)?,
        None => ControllerFile::default(),
    };
    let name = file.unwrap_or(std::path::Path::new("(default controller)"));
    raw.validate_in(workcell).map_err(|e| e.in_file(name))
}

impl ControllerFile {
    /// Checks every bound; the observation pose and the spoon come from `workcell`.
    pub fn validate_in(self, workcell: &WorkcellConfig) -> Result<ControllerConfig, FieldError> {
        let r = self.robot;
        let s = self.servo;
        let frequency = in_range("servo.frequency_hz", s.frequency_hz, 125.0, 500.0)?;
        if frequency != 125.0 && frequency != 500.0 {
            return Err(FieldError {
                field: "servo.frequency_hz".to_owned(),
                value: frequency.to_string(),
                limit: "125 (CB3) or 500 (e-Series)".to_owned(),
            });
        }
        let limits = self.limits.validate(workcell.spoon.length)?;
        let executor = self.executor.validate(workcell)?;
        let rt = self.rt.validate()?;
        Ok(ControllerConfig {
            workcell: *workcell,
            limits,
            executor,
            rt,
            robot: RobotLink {
                host: ipv4("robot.host", &r.host)?,
                rtde_port: r.rtde_port,
                dashboard_port: r.dashboard_port,
                script_port: r.script_port,
                timeout: Duration::from_secs_f64(in_range(
                    "robot.timeout_s",
                    r.timeout_s,
                    0.01,
                    60.0,
                )?),
                stale_after: Duration::from_secs_f64(in_range(
                    "robot.stale_after_s",
                    r.stale_after_s,
                    0.004,
                    5.0,
                )?),
            },
            servo: ServoParams {
                period_s: 1.0 / frequency,
                lookahead_time: in_range("servo.lookahead_time", s.lookahead_time, 0.03, 0.2)?,
                gain: in_range("servo.gain", s.gain, 100.0, 2000.0)?,
                watchdog_periods: int_in_range(
                    "servo.watchdog_periods",
                    s.watchdog_periods,
                    1,
                    500,
                )? as u32,
                stop_deceleration: in_range(
                    "servo.stop_deceleration",
                    s.stop_deceleration,
                    0.1,
                    40.0,
                )?,
            },
        })
    }
}
