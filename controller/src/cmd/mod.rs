//! The subcommands of `lava-controller`, one file each.

pub mod bc;
pub mod record_demo;
pub mod servo_test;
