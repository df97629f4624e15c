//! Configuration of `lava-vision` (`config/vision*.toml`): the camera source, the live loop's
//! timing rules, the models, and the mid-level policy's thresholds.
//!
//! Invariants after validation: the source is one of [`SourceKind`] with what it needs (a
//! device index, a file or folder path, a service name); every duration is positive and
//! bounded; the policy's radii are ordered (centre region inside the wall band) and the clear
//! thresholds are non-negative.

use crate::check::{in_range, int_in_range};
use crate::error::FieldError;
use crate::load::Validate;
use serde::Deserialize;
use std::path::PathBuf;
use std::time::Duration;

/// Where frames come from.
#[derive(Debug, Clone, PartialEq)]
pub enum SourceKind {
    /// iceoryx2 `CameraFrame`s (the simulator, or a camera driver process).
    Iceoryx2 {
        /// The service name.
        service: String,
    },
    /// A V4L2 device through OpenCV videoio (the D435i colour stream is UVC).
    V4l2 {
        /// Device index (`/dev/videoN`).
        index: u32,
        /// Frames per second asked of the driver.
        fps: f64,
    },
    /// A video file, played once at its own frame rate.
    Video {
        /// The file.
        path: PathBuf,
    },
    /// A folder of images (PNG, JPEG), in name order, for replay.
    Folder {
        /// The folder.
        path: PathBuf,
    },
}

/// The file as written.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct VisionFile {
    /// `[camera]`.
    pub camera: CameraSourceRaw,
    /// `[loop]`.
    #[serde(rename = "loop")]
    pub live: LoopRaw,
    /// `[models]`.
    pub models: ModelsRaw,
    /// `[policy]`.
    pub policy: PolicyRaw,
}

/// `[camera]` as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CameraSourceRaw {
    /// `iceoryx2`, `v4l2`, `video` or `folder`.
    pub source: String,
    /// iceoryx2 service name.
    pub service: String,
    /// V4L2 device index.
    pub device: i64,
    /// V4L2 frame rate, Hz.
    pub fps: f64,
    /// Video file or image folder.
    pub path: String,
}

impl Default for CameraSourceRaw {
    fn default() -> Self {
        CameraSourceRaw {
            source: "iceoryx2".to_owned(),
            service: "lava/camera/colour".to_owned(),
            device: 0,
            fps: 30.0,
            path: String::new(),
        }
    }
}

/// `[loop]` as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LoopRaw {
    /// A frame older than this (capture to decision) is never used, s.
    pub max_frame_age_s: f64,
    /// Frames captured less than this after the arm reached the observation pose are not
    /// used (the arm and the food settle), s.
    pub settle_s: f64,
    /// Heartbeats to the controller while idle, every this many seconds.
    pub heartbeat_s: f64,
    /// No frame for this long: the camera counts as lost, s.
    pub camera_lost_after_s: f64,
    /// No controller status for this long: vision stops deciding, s.
    pub status_lost_after_s: f64,
    /// Largest joint motion (rad) between two statuses for the arm to count as still.
    pub still_tolerance: f64,
}

impl Default for LoopRaw {
    fn default() -> Self {
        LoopRaw {
            max_frame_age_s: 0.5,
            settle_s: 0.25,
            heartbeat_s: 0.2,
            camera_lost_after_s: 1.0,
            status_lost_after_s: 1.0,
            still_tolerance: 1e-3,
        }
    }
}

/// `[models]` as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ModelsRaw {
    /// The models folder (cards and ONNX files); empty: the shipped `vision/models`.
    pub dir: String,
    /// ONNX Runtime intra-op threads per model.
    pub threads: i64,
}

impl Default for ModelsRaw {
    fn default() -> Self {
        ModelsRaw {
            dir: String::new(),
            threads: 1,
        }
    }
}

/// `[policy]` as written: the mid-level policy's geometry and thresholds.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PolicyRaw {
    /// Heading (bowl frame, deg) from the bowl centre to the wall that wall-guided scoops
    /// push against: 0 is the bowl's +x, which is the image's right at the observation pose
    /// and the heading the trajectory library was demonstrated in.
    pub scoop_heading_deg: f64,
    /// Half-width of the sector around that heading in which a chunk at the wall is in R1, deg.
    pub r1_half_angle_deg: f64,
    /// R2: a chunk whose centroid lies within this distance of the bowl centre, m.
    pub centre_radius: f64,
    /// A chunk whose centroid lies within this distance of the floor's edge is at the wall, m.
    pub wall_band: f64,
    /// Height of a chunk's centroid above the bowl floor (the plane its pixels are put on), m.
    pub chunk_height: f64,
    /// Align pushes a chunk until its centroid is this far from the bowl centre, m.
    pub align_goal_radius: f64,
    /// Shortest push an align makes, m.
    pub min_push: f64,
    /// Smallest chunk or jelly region that counts as food, frame px.
    pub min_food_area_px: f64,
    /// Deep food: the bowl is clear when DepthNet's h is below this, m.
    pub deep_clear_depth: f64,
    /// Deep food: the shallowest depth a direct scoop is planned at, m.
    pub min_scoop_depth: f64,
    /// Fewest bowl mask pixels (frame px) for the bowl to count as found.
    pub min_bowl_area_px: f64,
    /// Deep food: TargetNet re-finds the bowl every this many decisions (1: every one).
    pub bowl_refresh_deep: i64,
    /// Wide food: the bowl is clear only when at least this share of its floor shows as bowl.
    pub clear_floor_visible: f64,
    /// Jelly: the same share for a bowl in which TargetNet named jelly (one 1 cm cube hides
    /// about 1 % of the floor).
    pub jelly_clear_floor_visible: f64,
    /// Deep food: once this share of the floor shows through it, the food left is a sparse
    /// last layer, scooped by wall-guided strokes along turning headings for the rest of the
    /// bowl.
    pub sparse_floor_visible: f64,
    /// Deep food: LAVA digs deeper than h when h has fallen less than `dig_min_drop` over this
    /// many direct scoops.
    pub dig_window: i64,
    /// Deep food: the fall in h over `dig_window` scoops that counts as progress, m.
    pub dig_min_drop: f64,
    /// Deep food: how much deeper each stall sends the direct scoops, m.
    pub dig_step: f64,
    /// Deep food: the deepest dig below h, m.
    pub dig_max: f64,
    /// Deep food: a direct scoop in a bowl filled to within this of its rim runs the
    /// difference higher (a shallower bite), m; 0: never.
    pub rim_freeboard: f64,
    /// Deep food: a direct scoop in a bowl filled to within this of its rim is flagged
    /// `FLAG_FRAGILE`, and the controller runs it slower (the stroke's wave along the far wall
    /// pushed droplets over the rim), m; 0: never.
    pub slow_freeboard: f64,
}

impl Default for PolicyRaw {
    fn default() -> Self {
        PolicyRaw {
            scoop_heading_deg: 0.0,
            r1_half_angle_deg: 60.0,
            centre_radius: 0.02,
            wall_band: 0.02,
            chunk_height: 0.0125,
            align_goal_radius: 0.01,
            min_push: 0.01,
            min_food_area_px: 150.0,
            deep_clear_depth: 0.008,
            min_scoop_depth: 0.012,
            min_bowl_area_px: 5000.0,
            bowl_refresh_deep: 3,
            clear_floor_visible: 0.95,
            jelly_clear_floor_visible: 0.985,
            sparse_floor_visible: 0.6,
            dig_window: 3,
            dig_min_drop: 0.002,
            dig_step: 0.005,
            dig_max: 0.03,
            rim_freeboard: 0.015,
            slow_freeboard: 0.02,
        }
    }
}

/// The checked live-loop timing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoopParams {
    /// Oldest frame used.
    pub max_frame_age: Duration,
    /// Settling time at the observation pose.
    pub settle: Duration,
    /// Heartbeat period.
    pub heartbeat: Duration,
    /// Camera-lost bound.
    pub camera_lost_after: Duration,
    /// Status-lost bound.
    pub status_lost_after: Duration,
    /// Stillness tolerance, rad.
    pub still_tolerance: f64,
}

/// The checked policy parameters (radians and metres).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PolicyParams {
    /// Scoop heading, rad.
    pub scoop_heading: f64,
    /// R1 half angle, rad.
    pub r1_half_angle: f64,
    /// R2 radius, m.
    pub centre_radius: f64,
    /// Wall band, m.
    pub wall_band: f64,
    /// Chunk centroid height above the floor, m.
    pub chunk_height: f64,
    /// Align goal radius, m.
    pub align_goal_radius: f64,
    /// Shortest push, m.
    pub min_push: f64,
    /// Smallest food area, frame px.
    pub min_food_area_px: f64,
    /// Deep clear depth, m.
    pub deep_clear_depth: f64,
    /// Shallowest direct-scoop depth, m.
    pub min_scoop_depth: f64,
    /// Smallest bowl area, frame px.
    pub min_bowl_area_px: f64,
    /// Deep food: decisions per TargetNet bowl refresh.
    pub bowl_refresh_deep: u32,
    /// Wide food: share of the floor that must show for the bowl to be clear.
    pub clear_floor_visible: f64,
    /// Jelly: share of the floor that must show for a jelly bowl to be clear.
    pub jelly_clear_floor_visible: f64,
    /// Deep food: share of the floor showing from which the food is a sparse last layer.
    pub sparse_floor_visible: f64,
    /// Deep food: direct scoops per progress check of h.
    pub dig_window: u32,
    /// Deep food: the fall in h that counts as progress, m.
    pub dig_min_drop: f64,
    /// Deep food: the dig's step, m.
    pub dig_step: f64,
    /// Deep food: the deepest dig, m.
    pub dig_max: f64,
    /// Deep food: the fill's distance below the rim under which direct scoops run higher, m.
    pub rim_freeboard: f64,
    /// Deep food: the fill's distance below the rim under which direct scoops run slower, m.
    pub slow_freeboard: f64,
}

impl Default for PolicyParams {
    fn default() -> Self {
        match PolicyRaw::default().validate() {
            Ok(p) => p,
            Err(e) => unreachable!("default policy invalid: {e:?}"),
        }
    }
}

/// The checked vision configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct VisionConfig {
    /// The camera source.
    pub source: SourceKind,
    /// The live loop.
    pub live: LoopParams,
    /// Models folder (`None`: the shipped one).
    pub models_dir: Option<PathBuf>,
    /// Intra-op threads.
    pub threads: usize,
    /// The policy.
    pub policy: PolicyParams,
}

impl Default for VisionConfig {
    fn default() -> Self {
        match VisionFile::default().validate() {
            Ok(c) => c,
            Err(e) => unreachable!("default vision config invalid: {e:?}"),
        }
    }
}

fn seconds(field: &str, v: f64, min: f64, max: f64) -> Result<Duration, FieldError> {
    Ok(Duration::from_secs_f64(in_range(field, v, min, max)?))
}

impl CameraSourceRaw {
    fn validate(self) -> Result<SourceKind, FieldError> {
        let need_path = |what: &str| {
            if self.path.is_empty() {
                Err(FieldError {
                    field: "camera.path".to_owned(),
                    value: "\"\"".to_owned(),
                    limit: format!("the {what} to read (camera.source = {:?})", self.source),
                })
            } else {
                Ok(PathBuf::from(&self.path))
            }
        };
        match self.source.as_str() {
            "iceoryx2" if !self.service.is_empty() => Ok(SourceKind::Iceoryx2 {
                service: self.service.clone(),
            }),
            "iceoryx2" => Err(FieldError {
                field: "camera.service".to_owned(),
                value: "\"\"".to_owned(),
                limit: "an iceoryx2 service name".to_owned(),
            }),
            "v4l2" => Ok(SourceKind::V4l2 {
                index: int_in_range("camera.device", self.device, 0, 63)? as u32,
                fps: in_range("camera.fps", self.fps, 1.0, 120.0)?,
            }),
            "video" => Ok(SourceKind::Video {
                path: need_path("video file")?,
            }),
            "folder" => Ok(SourceKind::Folder {
                path: need_path("image folder")?,
            }),
            other => Err(FieldError {
                field: "camera.source".to_owned(),
                value: format!("{other:?}"),
                limit: "one of iceoryx2, v4l2, video, folder".to_owned(),
            }),
        }
    }
}

impl LoopRaw {
    fn validate(self) -> Result<LoopParams, FieldError> {
        Ok(LoopParams {
            max_frame_age: seconds("loop.max_frame_age_s", self.max_frame_age_s, 0.01, 10.0)?,
            settle: seconds("loop.settle_s", self.settle_s, 0.0, 5.0)?,
            heartbeat: seconds("loop.heartbeat_s", self.heartbeat_s, 0.01, 1.0)?,
            camera_lost_after: seconds(
                "loop.camera_lost_after_s",
                self.camera_lost_after_s,
                0.05,
                30.0,
            )?,
            status_lost_after: seconds(
                "loop.status_lost_after_s",
                self.status_lost_after_s,
                0.05,
                30.0,
            )?,
            still_tolerance: in_range("loop.still_tolerance", self.still_tolerance, 0.0, 0.1)?,
        })
    }
}

impl PolicyRaw {
    /// Checks every bound.
    pub fn validate(self) -> Result<PolicyParams, FieldError> {
        let centre_radius = in_range("policy.centre_radius", self.centre_radius, 0.0, 0.1)?;
        let wall_band = in_range("policy.wall_band", self.wall_band, 0.001, 0.1)?;
        let min_scoop_depth = in_range("policy.min_scoop_depth", self.min_scoop_depth, 0.0, 0.1)?;
        let deep_clear = in_range("policy.deep_clear_depth", self.deep_clear_depth, 0.0, 0.1)?;
        if deep_clear > min_scoop_depth {
            return Err(FieldError {
                field: "policy.deep_clear_depth".to_owned(),
                value: deep_clear.to_string(),
                limit: format!("at most policy.min_scoop_depth = {min_scoop_depth}"),
            });
        }
        Ok(PolicyParams {
            scoop_heading: in_range(
                "policy.scoop_heading_deg",
                self.scoop_heading_deg,
                -360.0,
                360.0,
            )?
            .to_radians(),
            r1_half_angle: in_range(
                "policy.r1_half_angle_deg",
                self.r1_half_angle_deg,
                0.0,
                180.0,
            )?
            .to_radians(),
            centre_radius,
            wall_band,
            chunk_height: in_range("policy.chunk_height", self.chunk_height, 0.0, 0.05)?,
            align_goal_radius: in_range(
                "policy.align_goal_radius",
                self.align_goal_radius,
                0.0,
                0.1,
            )?,
            min_push: in_range("policy.min_push", self.min_push, 0.0, 0.1)?,
            min_food_area_px: in_range(
                "policy.min_food_area_px",
                self.min_food_area_px,
                0.0,
                100_000.0,
            )?,
            deep_clear_depth: deep_clear,
            min_scoop_depth,
            min_bowl_area_px: in_range(
                "policy.min_bowl_area_px",
                self.min_bowl_area_px,
                0.0,
                307_200.0,
            )?,
            bowl_refresh_deep: int_in_range(
                "policy.bowl_refresh_deep",
                self.bowl_refresh_deep,
                1,
                100,
            )? as u32,
            clear_floor_visible: in_range(
                "policy.clear_floor_visible",
                self.clear_floor_visible,
                0.0,
                1.0,
            )?,
            jelly_clear_floor_visible: in_range(
                "policy.jelly_clear_floor_visible",
                self.jelly_clear_floor_visible,
                0.0,
                1.0,
            )?,
            sparse_floor_visible: in_range(
                "policy.sparse_floor_visible",
                self.sparse_floor_visible,
                0.0,
                1.0,
            )?,
            dig_window: int_in_range("policy.dig_window", self.dig_window, 1, 15)? as u32,
            dig_min_drop: in_range("policy.dig_min_drop", self.dig_min_drop, 0.0, 0.05)?,
            dig_step: in_range("policy.dig_step", self.dig_step, 0.0, 0.05)?,
            dig_max: in_range("policy.dig_max", self.dig_max, 0.0, 0.06)?,
            rim_freeboard: in_range("policy.rim_freeboard", self.rim_freeboard, 0.0, 0.03)?,
            slow_freeboard: in_range("policy.slow_freeboard", self.slow_freeboard, 0.0, 0.06)?,
        })
    }
}

impl Validate for VisionFile {
    type Checked = VisionConfig;

    fn validate(self) -> Result<VisionConfig, FieldError> {
        let m = self.models;
        Ok(VisionConfig {
            source: self.camera.validate()?,
            live: self.live.validate()?,
            models_dir: (!m.dir.is_empty()).then(|| PathBuf::from(m.dir)),
            threads: int_in_range("models.threads", m.threads, 1, 16)? as usize,
            policy: self.policy.validate()?,
        })
    }
}
