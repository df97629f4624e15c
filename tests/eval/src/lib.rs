//! `lava-eval`, the evaluation harness: LAVA and the paper's two baselines (LAVA-low, FTS)
//! clear bowls of every set-up of the paper's grid, with the processes' own library code —
//! vision's networks and policy (`lava-vision`), the controller's executor, planner and safety
//! filter (`lava-controller`, `lava-bc`), the simulated arm, bowl world and camera renderer
//! (`lava-sim`) — in one process on a virtual clock: deterministic per seed, much faster than
//! real time.
//!
//! - [`setup`]: the 16 set-ups;
//! - [`rig`]: the controller's tick driving the arm and the world on the virtual clock;
//! - [`bowl`]: one bowl, vision in the loop;
//! - [`outcome`]: a bowl's row, success as the paper defines it;
//! - [`phases`]: where a bowl's wall time went, per phase of the meal (`timing.csv`);
//! - [`truth`]: the policy's decision on the simulator's truth, and agreement with it;
//! - [`decisions`]: vision's decisions against the truth's, frame by frame;
//! - [`grid`]: the tasks of a sweep, seeds and shards;
//! - [`results`]: rows to CSV, the summary per set-up and policy, merging shards;
//! - [`run_info`]: how a results folder was produced (`run.json`), for a merge's report;
//! - [`plots`], [`report`]: the paper's bar plots and `report.md`.

pub mod bowl;
pub mod decisions;
pub mod grid;
pub mod outcome;
pub mod phases;
pub mod plots;
pub mod report;
pub mod results;
pub mod rig;
pub mod run_info;
pub mod setup;
pub mod truth;
pub mod watch;
