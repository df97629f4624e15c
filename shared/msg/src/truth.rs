//! [`SimTruth`]: the simulator's ground truth for one camera frame, on its own
//! simulator-only service ([`crate::service::SIM_TRUTH`]).
//!
//! Only evaluation and test tools read it; `lava-vision` never does (it sees what a real
//! camera gives: [`crate::CameraFrame`]). A truth message names its frame by the frame's
//! sequence number and capture time (the same `header.sequence` and `header.capture_ns`).
//!
//! Invariants: fixed size, no pointer; `chunk_count` is the number of chunks in the world,
//! of which the first `min(chunk_count, MAX_TRUTH_CHUNKS)` are listed; codes are plain
//! integers.

use crate::header::Header;
use iceoryx2::prelude::ZeroCopySend;

/// Chunks listed per truth message.
pub const MAX_TRUTH_CHUNKS: usize = 32;

/// `primitive` when no ground truth is known.
pub const PRIMITIVE_UNKNOWN: u32 = 0;
/// `primitive` of food that takes the wide primitive (chunks, jelly).
pub const PRIMITIVE_WIDE: u32 = 1;
/// `primitive` of food that takes the deep primitive (granular, liquid, semi-solid).
pub const PRIMITIVE_DEEP: u32 = 2;

/// `chunk_region` of a chunk in the bowl.
pub const REGION_BOWL: u8 = 1;
/// `chunk_region` of a chunk in the spoon.
pub const REGION_SPOON: u8 = 2;
/// `chunk_region` of a chunk out of the bowl (spilled or eaten).
pub const REGION_OUT: u8 = 3;
/// Chunk region: eaten (taken at the bite-transfer pose; it has left the world).
pub const REGION_EATEN: u8 = 4;

/// The ground truth of one simulated frame.
#[derive(Debug, Clone, Copy, PartialEq, ZeroCopySend)]
#[repr(C)]
pub struct SimTruth {
    /// The frame's sequence and capture time; publish = when sent.
    pub header: Header,
    /// Food kind: 1 + index in `lava_config::FoodKind::ALL` (0 unknown).
    pub food_kind: u32,
    /// [`PRIMITIVE_WIDE`], [`PRIMITIVE_DEEP`] or [`PRIMITIVE_UNKNOWN`].
    pub primitive: u32,
    /// Food level above the bowl's inner bottom, m (the depth h DepthNet estimates).
    pub depth_h_m: f64,
    /// Fraction of the initial food still in the bowl.
    pub food_left: f64,
    /// The bowl's pose in the base frame: x, y, z (inner bottom centre, m), yaw (rad).
    pub bowl: [f64; 4],
    /// Chunks in the world.
    pub chunk_count: u32,
    /// Padding (0).
    pub reserved: u32,
    /// Each listed chunk's centre in the base frame, m.
    pub chunk_centre: [[f64; 3]; MAX_TRUTH_CHUNKS],
    /// Each listed chunk's visible pixels in the frame.
    pub chunk_px: [u32; MAX_TRUTH_CHUNKS],
    /// Each listed chunk's place: [`REGION_BOWL`], [`REGION_SPOON`], [`REGION_OUT`],
    /// [`REGION_EATEN`].
    pub chunk_region: [u8; MAX_TRUTH_CHUNKS],
    /// 1 for each listed chunk that lost a joint.
    pub chunk_broken: [u8; MAX_TRUTH_CHUNKS],
}

impl Default for SimTruth {
    fn default() -> Self {
        SimTruth {
            header: Header::default(),
            food_kind: 0,
            primitive: PRIMITIVE_UNKNOWN,
            depth_h_m: 0.0,
            food_left: 0.0,
            bowl: [0.0; 4],
            chunk_count: 0,
            reserved: 0,
            chunk_centre: [[0.0; 3]; MAX_TRUTH_CHUNKS],
            chunk_px: [0; MAX_TRUTH_CHUNKS],
            chunk_region: [0; MAX_TRUTH_CHUNKS],
            chunk_broken: [0; MAX_TRUTH_CHUNKS],
        }
    }
}

impl SimTruth {
    /// The listed chunks.
    pub fn listed(&self) -> usize {
        (self.chunk_count as usize).min(MAX_TRUTH_CHUNKS)
    }
}
