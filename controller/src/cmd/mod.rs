//! The subcommands of `lava-controller`, one file each.

pub mod bc;
pub mod record_demo;
pub mod report;
pub mod run;
pub mod servo_test;
pub mod unlock;
