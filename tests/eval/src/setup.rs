//! The evaluation grid: the simulator's set-ups ([`lava_sim::meal`]), so that `lava-eval` and
//! `lava-sim serve --setup` build the same bowls.

pub use lava_sim::meal::*;
