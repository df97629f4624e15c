//! `lava-sim`: a simulated UR5e controller that speaks real RTDE.
//!
//! It stands in for the robot everywhere (tests, demo, benchmarks): the public ur_rtde client
//! and LAVA's own client both drive it. It serves RTDE on 30004 (several clients at once),
//! the dashboard on 29999 and script upload on 30002/30003, on a configurable loopback
//! address so that tests can run several simulators side by side (127.0.0.2, 127.0.0.3, ...).
//!
//! Modules: [`arm`] joint dynamics and the servo model (servoj's gain and lookahead law);
//! [`robot`] the controller as a deterministic step function (virtual clock) that emulates
//! the register protocol of `lava_rtde::register_protocol`; [`program`] recognition of
//! uploaded control programs; [`session`] one RTDE connection, sans-IO; [`outputs`] variable
//! sources; [`registers`] the RTDE registers; [`shared_robot`] what the connections share
//! (the robot and its inputs' owners); [`dashboard`] the dashboard language; [`server`]
//! sockets and threads; [`memory`] the server sessions behind in-memory pipes, for
//! socket-free tests; [`ticker`] the 500 Hz wall clock; [`scene`] the simulated bowl world
//! (food, spoon, physics, measurements); [`camera`] the simulated wrist camera; [`dataset`]
//! training datasets.

pub mod arm;
pub mod camera;
pub mod dashboard;
pub mod dataset;
pub mod fuzz;
pub mod meal;
pub mod memory;
pub mod outputs;
pub mod program;
pub mod registers;
pub mod robot;
pub mod scene;
pub mod server;
pub mod session;
pub mod shared_robot;
pub mod ticker;

pub use robot::Robot;
pub use server::Server;
