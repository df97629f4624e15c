//! The simulated wrist camera's configuration: its geometry (intrinsics and hand-eye
//! transform) is the workcell's ([`crate::workcell::CameraGeometry`]); `[camera]` of
//! `config/world*.toml` holds only the domain-randomisation ranges ([`AppearanceRaw`]). The
//! checked [`CameraConfig`] joins the two for the renderer.
//!
//! Invariants of the checked [`CameraConfig`]: the image is at most 1920x1080 and at least
//! 16x16; the principal point lies inside the image; focal lengths are positive; the camera's
//! optical frame is x right, y down, z forward (OpenCV/RealSense convention); every range is
//! bounded.

use crate::check::in_range;
use crate::error::FieldError;
use crate::workcell::CameraGeometry;
use serde::Deserialize;

/// `[camera]` of a world file as written: the appearance ranges.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AppearanceRaw {
    /// Largest change of each colour channel under domain randomisation (0..1).
    pub colour_jitter: f64,
    /// Largest relative change of the light intensity.
    pub light_jitter: f64,
    /// Largest standard deviation of the additive pixel noise (0..255 scale).
    pub noise_sigma: f64,
    /// Largest Gaussian blur radius, px.
    pub blur_radius: f64,
    /// Largest bowl offset in x and y, m (datasets only: a live world keeps its bowl).
    pub bowl_offset: f64,
}

impl Default for AppearanceRaw {
    fn default() -> Self {
        AppearanceRaw {
            colour_jitter: 0.12,
            light_jitter: 0.3,
            noise_sigma: 4.0,
            blur_radius: 1.5,
            bowl_offset: 0.01,
        }
    }
}

/// The checked camera: the workcell's geometry and the world's appearance ranges.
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

impl AppearanceRaw {
    /// Checks every bound and joins the ranges to `geometry`.
    pub fn validate(self, geometry: &CameraGeometry) -> Result<CameraConfig, FieldError> {
        Ok(CameraConfig {
            width: geometry.width,
            height: geometry.height,
            intrinsics: geometry.intrinsics,
            hand_eye_translation: geometry.hand_eye_translation,
            hand_eye_rpy: geometry.hand_eye_rpy,
            colour_jitter: in_range("camera.colour_jitter", self.colour_jitter, 0.0, 0.5)?,
            light_jitter: in_range("camera.light_jitter", self.light_jitter, 0.0, 0.9)?,
            noise_sigma: in_range("camera.noise_sigma", self.noise_sigma, 0.0, 50.0)?,
            blur_radius: in_range("camera.blur_radius", self.blur_radius, 0.0, 5.0)?,
            bowl_offset: in_range("camera.bowl_offset", self.bowl_offset, 0.0, 0.05)?,
        })
    }
}
