//! Configuration of `lava-sim`, the simulated UR5e (`config/sim*.toml`).
//!
//! Every field has a default, so an empty file is a valid configuration of a UR5e at the
//! loopback address. Checked bounds: joint values within +-2 pi, speed within the UR5e's
//! +-180 deg/s, frequencies within 1..=500 Hz, the servo model's stop factor within 1..=1000
//! and its deviation bound within 0.01..=2 pi rad (the model is documented in `config/sim.toml`
//! and `lava_sim::arm`).

use crate::check::{in_range, int_in_range, ipv4, joints};
use crate::error::FieldError;
use crate::load::Validate;
use serde::Deserialize;
use std::f64::consts::{FRAC_PI_2, PI};
use std::net::Ipv4Addr;

/// The file as written.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SimFile {
    /// `[network]`.
    pub network: NetworkRaw,
    /// `[controller]`.
    pub controller: ControllerRaw,
    /// `[arm]`.
    pub arm: ArmRaw,
}

/// `[network]` as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct NetworkRaw {
    /// Address every server binds to.
    pub bind: String,
    /// RTDE port.
    pub rtde_port: u16,
    /// Dashboard port.
    pub dashboard_port: u16,
    /// Secondary (script) port.
    pub secondary_port: u16,
    /// Real-time (script) port.
    pub realtime_port: u16,
    /// Most RTDE clients served at once.
    pub max_rtde_clients: i64,
}

impl Default for NetworkRaw {
    fn default() -> Self {
        NetworkRaw {
            bind: "127.0.0.1".to_owned(),
            rtde_port: 30004,
            dashboard_port: 29999,
            secondary_port: 30002,
            realtime_port: 30003,
            max_rtde_clients: 8,
        }
    }
}

/// `[controller]` as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ControllerRaw {
    /// Controller software version reported by `v` (major > 3 means e-Series, 500 Hz).
    pub version: [u32; 4],
    /// Serial number the dashboard reports.
    pub serial_number: String,
    /// Output (and physics) rate in Hz.
    pub frequency_hz: f64,
    /// Highest RTDE protocol version the simulator accepts (1 or 2).
    pub max_protocol_version: i64,
}

impl Default for ControllerRaw {
    fn default() -> Self {
        ControllerRaw {
            version: [5, 11, 1, 108318],
            serial_number: "20255000001".to_owned(),
            frequency_hz: 500.0,
            max_protocol_version: 2,
        }
    }
}

/// `[arm]` as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ArmRaw {
    /// Joint positions at start, rad.
    pub home_q: [f64; 6],
    /// Joint position limit, rad (symmetric).
    pub joint_limit: f64,
    /// Joint speed limit, rad/s.
    pub max_speed: f64,
    /// Joint acceleration limit, rad/s^2.
    pub max_acceleration: f64,
    /// Control cycles between a servo target's arrival and the arm acting on it.
    pub servo_delay_cycles: i64,
    /// A target that would need more than this multiple of `max_speed` from the previous
    /// target (a jump the servo law cannot follow) is a protective stop.
    pub target_speed_factor: f64,
    /// A deviation between the newest servo target and the actual joints above this, rad, is
    /// a protective stop.
    pub max_deviation: f64,
}

impl Default for ArmRaw {
    fn default() -> Self {
        ArmRaw {
            home_q: [0.0, -FRAC_PI_2, FRAC_PI_2, -FRAC_PI_2, -FRAC_PI_2, 0.0],
            joint_limit: 2.0 * PI,
            max_speed: PI,
            max_acceleration: 40.0,
            servo_delay_cycles: 2,
            target_speed_factor: 30.0,
            max_deviation: 0.5,
        }
    }
}

/// The checked configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct SimConfig {
    /// Address every server binds to.
    pub bind: Ipv4Addr,
    /// RTDE port.
    pub rtde_port: u16,
    /// Dashboard port.
    pub dashboard_port: u16,
    /// Secondary (script) port.
    pub secondary_port: u16,
    /// Real-time (script) port.
    pub realtime_port: u16,
    /// Most RTDE clients served at once.
    pub max_rtde_clients: usize,
    /// Controller version reported by `v`.
    pub version: [u32; 4],
    /// Serial number.
    pub serial_number: String,
    /// Control period, s.
    pub period_s: f64,
    /// Highest protocol version accepted.
    pub max_protocol_version: u16,
    /// Joint positions at start.
    pub home_q: [f64; 6],
    /// Joint position limit.
    pub joint_limit: f64,
    /// Joint speed limit.
    pub max_speed: f64,
    /// Joint acceleration limit.
    pub max_acceleration: f64,
    /// Servo delay in cycles.
    pub servo_delay_cycles: usize,
    /// Protective stop on a target needing more than this multiple of `max_speed`.
    pub target_speed_factor: f64,
    /// Protective stop on a target-to-actual deviation above this, rad.
    pub max_deviation: f64,
}

impl Default for SimConfig {
    fn default() -> Self {
        // The defaults are within every bound (tested).
        match SimFile::default().validate() {
            Ok(c) => c,
            Err(e) => unreachable!("default sim config invalid: {e:?}"),
        }
    }
}

impl Validate for SimFile {
    type Checked = SimConfig;

    fn validate(self) -> Result<SimConfig, FieldError> {
        let n = self.network;
        let c = self.controller;
        let a = self.arm;
        let joint_limit = in_range("arm.joint_limit", a.joint_limit, 0.1, 2.0 * PI)?;
        Ok(SimConfig {
            bind: ipv4("network.bind", &n.bind)?,
            rtde_port: n.rtde_port,
            dashboard_port: n.dashboard_port,
            secondary_port: n.secondary_port,
            realtime_port: n.realtime_port,
            max_rtde_clients: int_in_range("network.max_rtde_clients", n.max_rtde_clients, 1, 64)?
                as usize,
            version: c.version,
            serial_number: c.serial_number,
            period_s: 1.0 / in_range("controller.frequency_hz", c.frequency_hz, 1.0, 500.0)?,
            max_protocol_version: int_in_range(
                "controller.max_protocol_version",
                c.max_protocol_version,
                1,
                2,
            )? as u16,
            home_q: joints("arm.home_q", a.home_q, joint_limit)?,
            joint_limit,
            max_speed: in_range("arm.max_speed", a.max_speed, 0.01, PI)?,
            max_acceleration: in_range("arm.max_acceleration", a.max_acceleration, 0.1, 200.0)?,
            servo_delay_cycles: int_in_range("arm.servo_delay_cycles", a.servo_delay_cycles, 0, 50)?
                as usize,
            target_speed_factor: in_range(
                "arm.target_speed_factor",
                a.target_speed_factor,
                1.0,
                1000.0,
            )?,
            max_deviation: in_range("arm.max_deviation", a.max_deviation, 0.01, 2.0 * PI)?,
        })
    }
}
