//! [`CameraFrame`]: one wrist-camera colour image with its capture time, intrinsics and camera
//! pose, as one fixed-size zero-copy payload: exactly what a real camera (plus the arm's
//! joints at capture) gives. The simulator's ground truth travels separately
//! ([`crate::truth::SimTruth`]).
//!
//! Invariants: the image is always [`FRAME_WIDTH`] x [`FRAME_HEIGHT`] RGB, row-major, 3 bytes
//! per pixel, no padding (the D435i colour stream LAVA uses); `width`/`height` repeat the
//! size so that a reader can check it; the header's `capture_ns` is the camera's exposure time
//! on `CLOCK_MONOTONIC`.

use crate::header::Header;
use iceoryx2::prelude::ZeroCopySend;

/// Image width, px.
pub const FRAME_WIDTH: usize = 640;
/// Image height, px.
pub const FRAME_HEIGHT: usize = 480;
/// Bytes of one RGB image.
pub const FRAME_BYTES: usize = FRAME_WIDTH * FRAME_HEIGHT * 3;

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
        assert!(size - FRAME_BYTES <= 256, "{size}");
    }
}
