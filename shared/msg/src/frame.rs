//! [`CameraFrame`]: one wrist-camera colour image with its capture time, camera pose and
//! (from the simulator) ground truth, as one fixed-size zero-copy payload.
//!
//! Invariants: the image is always [`FRAME_WIDTH`] x [`FRAME_HEIGHT`] RGB, row-major, 3 bytes
//! per pixel, no padding (the D435i colour stream LAVA uses); `width`/`height` repeat the
//! size so that a reader can check it; the header's `capture_ns` is the camera's exposure time
//! on `CLOCK_MONOTONIC`. Codes are plain integers: a reader refuses values it does not know.

use crate::header::Header;
use iceoryx2::prelude::ZeroCopySend;

/// Image width, px.
pub const FRAME_WIDTH: usize = 640;
/// Image height, px.
pub const FRAME_HEIGHT: usize = 480;
/// Bytes of one RGB image.
pub const FRAME_BYTES: usize = FRAME_WIDTH * FRAME_HEIGHT * 3;

/// `truth.primitive` when no ground truth is known (a real camera).
pub const PRIMITIVE_UNKNOWN: u32 = 0;
/// `truth.primitive` of food that takes the wide primitive (chunks, jelly).
pub const PRIMITIVE_WIDE: u32 = 1;
/// `truth.primitive` of food that takes the deep primitive (granular, liquid, semi-solid).
pub const PRIMITIVE_DEEP: u32 = 2;

/// Ground truth of a simulated frame (all zero from a real camera).
#[derive(Debug, Clone, Copy, Default, PartialEq, ZeroCopySend)]
#[repr(C)]
pub struct FrameTruth {
    /// 1 when the fields below are meaningful.
    pub valid: u32,
    /// Food kind: 1 + index in `lava_config::FoodKind::ALL` (0 unknown).
    pub food_kind: u32,
    /// [`PRIMITIVE_WIDE`], [`PRIMITIVE_DEEP`] or [`PRIMITIVE_UNKNOWN`].
    pub primitive: u32,
    /// Chunks in the bowl.
    pub chunks: u32,
    /// Food level above the bowl's inner bottom, m (the depth h DepthNet estimates).
    pub depth_h_m: f64,
    /// Fraction of the initial food still in the bowl.
    pub food_left: f64,
}

/// One colour image.
#[derive(ZeroCopySend)]
#[repr(C)]
pub struct CameraFrame {
    /// Sequence per publisher; capture = exposure; publish = when sent.
    pub header: Header,
    /// Image width, px (always [`FRAME_WIDTH`]).
    pub width: u32,
    /// Image height, px (always [`FRAME_HEIGHT`]).
    pub height: u32,
    /// Colour intrinsics fx, fy, cx, cy, px.
    pub intrinsics: [f64; 4],
    /// `base_T_camera` at capture, row-major 4x4 (x right, y down, z forward).
    pub camera_pose: [f64; 16],
    /// Ground truth (simulator only).
    pub truth: FrameTruth,
    /// RGB pixels, row-major.
    pub rgb: [u8; FRAME_BYTES],
}

impl CameraFrame {
    /// Whether the size fields say 640 x 480.
    pub fn has_expected_size(&self) -> bool {
        self.width as usize == FRAME_WIDTH && self.height as usize == FRAME_HEIGHT
    }
}

impl std::fmt::Debug for CameraFrame {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("CameraFrame")
            .field("header", &self.header)
            .field("width", &self.width)
            .field("height", &self.height)
            .field("truth", &self.truth)
            .finish_non_exhaustive()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_payload_is_the_image_plus_a_small_fixed_header() {
        let size = std::mem::size_of::<CameraFrame>();
        assert!(size >= FRAME_BYTES);
        assert!(size - FRAME_BYTES <= 512, "{size}");
    }
}
