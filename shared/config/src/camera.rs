//! Configuration of the simulated wrist camera (`[camera]` of `config/world*.toml`): the
//! D435i colour intrinsics, the hand-eye transform (camera in the tool-flange frame) and the
//! domain-randomisation ranges.
//!
//! Invariants of the checked [`CameraConfig`]: the image is at most 1920x1080 and at least
//! 16x16; the principal point lies inside the image; focal lengths are positive; the camera's
//! optical frame is x right, y down, z forward (OpenCV/RealSense convention).

use crate::check::{in_range, int_in_range};
use crate::error::FieldError;
use serde::Deserialize;
use std::f64::consts::PI;

/// `[camera]` as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CameraRaw {
    /// Image width, px.
    pub width: i64,
    /// Image height, px.
    pub height: i64,
    /// Focal length along x, px.
    pub fx: f64,
    /// Focal length along y, px.
    pub fy: f64,
    /// Principal point x, px.
    pub cx: f64,
    /// Principal point y, px.
    pub cy: f64,
    /// Camera origin in the flange frame, m.
    pub hand_eye_translation: [f64; 3],
    /// Camera orientation in the flange frame as roll, pitch, yaw (rad, applied z-y-x).
    pub hand_eye_rpy: [f64; 3],
    /// Largest change of each colour channel under domain randomisation (0..1).
    pub colour_jitter: f64,
    /// Largest relative change of the light intensity.
    pub light_jitter: f64,
    /// Largest standard deviation of the additive pixel noise (0..255 scale).
    pub noise_sigma: f64,
    /// Largest Gaussian blur radius, px.
    pub blur_radius: f64,
    /// Largest bowl offset in x and y, m.
    pub bowl_offset: f64,
}

impl Default for CameraRaw {
    fn default() -> Self {
        CameraRaw {
            width: 640,
            height: 480,
            fx: 615.0,
            fy: 615.0,
            cx: 320.0,
            cy: 240.0,
            hand_eye_translation: [0.0, -0.07, 0.0],
            hand_eye_rpy: [-0.35, 0.0, 0.0],
            colour_jitter: 0.12,
            light_jitter: 0.3,
            noise_sigma: 4.0,
            blur_radius: 1.5,
            bowl_offset: 0.01,
        }
    }
}

/// The checked camera.
#[derive(Debug, Clone, PartialEq)]
pub struct CameraConfig {
    /// Image width, px.
    pub width: usize,
    /// Image height, px.
    pub height: usize,
    /// fx, fy, cx, cy in px.
    pub intrinsics: [f64; 4],
    /// Camera origin in the flange frame, m.
    pub hand_eye_translation: [f64; 3],
    /// Roll, pitch, yaw of the camera in the flange frame, rad.
    pub hand_eye_rpy: [f64; 3],
    /// Colour jitter.
    pub colour_jitter: f64,
    /// Light jitter.
    pub light_jitter: f64,
    /// Noise sigma.
    pub noise_sigma: f64,
    /// Blur radius, px.
    pub blur_radius: f64,
    /// Bowl offset, m.
    pub bowl_offset: f64,
}

impl CameraRaw {
    /// Checks every bound.
    pub fn validate(self) -> Result<CameraConfig, FieldError> {
        let width = int_in_range("camera.width", self.width, 16, 1920)? as usize;
        let height = int_in_range("camera.height", self.height, 16, 1080)? as usize;
        let fx = in_range("camera.fx", self.fx, 10.0, 5000.0)?;
        let fy = in_range("camera.fy", self.fy, 10.0, 5000.0)?;
        let cx = in_range("camera.cx", self.cx, 0.0, width as f64)?;
        let cy = in_range("camera.cy", self.cy, 0.0, height as f64)?;
        for (i, v) in self.hand_eye_translation.iter().enumerate() {
            in_range(&format!("camera.hand_eye_translation[{i}]"), *v, -0.5, 0.5)?;
        }
        for (i, v) in self.hand_eye_rpy.iter().enumerate() {
            in_range(&format!("camera.hand_eye_rpy[{i}]"), *v, -PI, PI)?;
        }
        Ok(CameraConfig {
            width,
            height,
            intrinsics: [fx, fy, cx, cy],
            hand_eye_translation: self.hand_eye_translation,
            hand_eye_rpy: self.hand_eye_rpy,
            colour_jitter: in_range("camera.colour_jitter", self.colour_jitter, 0.0, 0.5)?,
            light_jitter: in_range("camera.light_jitter", self.light_jitter, 0.0, 0.9)?,
            noise_sigma: in_range("camera.noise_sigma", self.noise_sigma, 0.0, 50.0)?,
            blur_radius: in_range("camera.blur_radius", self.blur_radius, 0.0, 5.0)?,
            bowl_offset: in_range("camera.bowl_offset", self.bowl_offset, 0.0, 0.05)?,
        })
    }
}
