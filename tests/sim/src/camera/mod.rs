//! The simulated wrist camera: a software rasteriser that renders the bowl world from the
//! camera pose with the D435i colour intrinsics, under domain randomisation, with per-pixel
//! ground truth.
//!
//! Owns [`CameraModel`] (intrinsics and hand-eye transform), [`mesh`] (the world as triangles
//! and spheres), [`raster`] (z-buffer rasterisation into colour, depth and instance buffers),
//! [`Randomisation`] (seeded colours, light, noise, blur, bowl offset), [`Frame`] (the image
//! and its ground truth), [`png_io`] (PNG encoding, masks drawn over an image) and [`truth`]
//! (the simulator-only ground truth published beside each frame).
//!
//! Invariants: the camera frame is x right, y down, z forward (RealSense convention); the
//! camera pose is `flange * hand_eye`; a pixel's instance id names exactly one thing
//! ([`InstanceId`]): 0 nothing/table, 1 the bowl, 2 the spoon, 3 food that is not a chunk,
//! `4 + i` chunk `i`; the same world, pose and randomisation seed give the same image, bit for
//! bit (no clock, no unseeded RNG, one thread).

pub mod feed;
pub mod frame;
pub mod mesh;
pub mod model;
pub mod png_io;
pub mod randomise;
pub mod raster;
pub mod truth;

pub use frame::{Frame, GroundTruth, Instance, InstanceClass};
pub use model::CameraModel;
pub use randomise::Randomisation;

/// Instance id of a pixel.
pub type InstanceId = u16;
/// The table or nothing.
pub const ID_NONE: InstanceId = 0;
/// The bowl.
pub const ID_BOWL: InstanceId = 1;
/// The spoon.
pub const ID_SPOON: InstanceId = 2;
/// Food that is not a chunk (particles).
pub const ID_FOOD: InstanceId = 3;
/// Chunk `i` has id `ID_CHUNK0 + i`.
pub const ID_CHUNK0: InstanceId = 4;
