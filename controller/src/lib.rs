//! LAVA's robot-side controller.
//!
//! - [`link`]: the robot link (RTDE client, dashboard, URScript control program);
//! - [`rt`]: real-time clock and absolute sleeps;
//! - [`servo_test`]: the link check that streams a servo trajectory and counts late cycles.
//!
//! The 500 Hz real-time loop and primitive execution build on these (see the README).

pub mod link;
pub mod rt;
pub mod servo_test;
