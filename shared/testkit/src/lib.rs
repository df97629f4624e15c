//! LAVA's test and benchmark kit.
//!
//! - [`alloc`]: a counting global allocator, to prove that a code path allocates nothing;
//! - [`bench`]: timing helpers and the benchmark report format that `scripts/bench` collects
//!   (one JSON file per benchmark under `out/bench/`);
//! - [`fuzz`]: replays a committed fuzz corpus through a target's body.

pub mod alloc;
pub mod bench;
pub mod fuzz;

pub use alloc::{allocations, allocations_during, CountingAllocator};
