//! LAVA's robot-side controller.
//!
//! - [`link`]: the robot link (RTDE client, dashboard, URScript control program);
//! - [`executor`]: the feeding cycle as a step function, and off-thread planning;
//! - [`safety`]: the safety filter every target passes;
//! - [`rt`]: real-time clock and absolute sleeps;
//! - [`telemetry`]: the per-tick telemetry drain (CSV, iceoryx2) and its report;
//! - [`servo_test`]: the link check that streams a servo trajectory and counts late cycles.
//!
//! The 500 Hz real-time loop and primitive execution build on these (see the README).

pub mod executor;
pub mod link;
pub mod rt;
pub mod safety;
pub mod servo_test;
pub mod telemetry;
