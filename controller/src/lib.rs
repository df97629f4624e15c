//! LAVA's robot-side controller.
//!
//! - [`link`]: the robot link (RTDE client as socket glue over `lava_rtde::ClientSession`,
//!   dashboard, URScript control program filled from `lava_rtde::register_protocol`);
//! - [`doctor`]: what the compute box lacks for real-time feeding;
//! - [`executor`]: the feeding cycle as a step function, and off-thread planning;
//! - [`safety`]: the safety filter every target passes;
//! - [`rt`]: the 500 Hz control loop: real-time set-up, clock and absolute sleeps, one whole
//!   tick ([`rt::loop_tick`]), the telemetry ring;
//! - [`telemetry`]: the per-tick telemetry drain (CSV, iceoryx2) and its report;
//! - [`servo_test`]: the link check that streams a servo trajectory and counts late cycles;
//! - [`supervisor`]: `run`'s main-thread side: starts the loop's thread, and recovers a
//!   latched protective or operator stop when the operator unlocks;
//! - [`workcell`]: the planner's configuration from the workcell file.
//!
//! The binary (`lava-controller`) adds the commands: `run`, `servo-test`, `report`, and the
//! behaviour-cloning ones (`record-demo`, `gen-demos`, `fit-bc`, `plot-demos`).

pub mod doctor;
pub mod executor;
pub mod link;
pub mod rt;
pub mod safety;
pub mod servo_test;
pub mod supervisor;
pub mod telemetry;
pub mod workcell;
