//! [`CaptureSource`]: a V4L2 device (the D435i's colour node is a UVC device) or a video file,
//! through OpenCV videoio.
//!
//! Invariants: V4L2 devices are opened with the V4L2 backend named (a path would go to
//! GStreamer), asked for YUYV 640 x 480 at the configured rate, and what the driver granted is
//! logged; a video file is played once at its own frame rate (a frame is handed out when its
//! time has come, so a decision never sees a frame from its future); frames are converted from
//! OpenCV's BGR to RGB; a frame of another size is handed out as it is (the pipeline refuses
//! and counts it).

use super::{FrameSource, SourceError, SourceFrame};
use opencv::core::Mat;
use opencv::prelude::*;
use opencv::videoio::{self, VideoCapture};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// What is being captured.
#[derive(Debug, Clone)]
enum Target {
    Device { index: u32, fps: f64 },
    File { path: PathBuf },
}

/// Frames from OpenCV videoio.
pub struct CaptureSource {
    target: Target,
    capture: VideoCapture,
    period: Duration,
    next_at: Instant,
    sequence: u64,
    ended: bool,
}

impl std::fmt::Debug for CaptureSource {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("CaptureSource")
            .field("target", &self.target)
            .field("sequence", &self.sequence)
            .finish_non_exhaustive()
    }
}

fn open_error(what: String, message: String) -> SourceError {
    SourceError::Open { what, message }
}

fn open_capture(target: &Target) -> Result<(VideoCapture, f64), SourceError> {
    let what = describe(target);
    let cv = |e: opencv::Error| open_error(what.clone(), e.to_string());
    match target {
        Target::Device { index, fps } => {
            let mut cap = VideoCapture::new(*index as i32, videoio::CAP_V4L2).map_err(cv)?;
            if !cap.is_opened().map_err(cv)? {
                return Err(open_error(what, "the V4L2 device did not open".to_owned()));
            }
            let yuyv = videoio::VideoWriter::fourcc('Y', 'U', 'Y', 'V').map_err(cv)?;
            for (prop, v) in [
                (videoio::CAP_PROP_FOURCC, yuyv as f64),
                (videoio::CAP_PROP_FRAME_WIDTH, 640.0),
                (videoio::CAP_PROP_FRAME_HEIGHT, 480.0),
                (videoio::CAP_PROP_FPS, *fps),
            ] {
                cap.set(prop, v).map_err(cv)?;
            }
            let granted = |p| cap.get(p).unwrap_or(0.0);
            tracing::info!(
                device = index,
                width = granted(videoio::CAP_PROP_FRAME_WIDTH),
                height = granted(videoio::CAP_PROP_FRAME_HEIGHT),
                fps = granted(videoio::CAP_PROP_FPS),
                "V4L2 camera opened"
            );
            Ok((cap, *fps))
        }
        Target::File { path } => {
            if !path.is_file() {
                return Err(open_error(what, "no such file".to_owned()));
            }
            let cap = VideoCapture::from_file(path, videoio::CAP_ANY).map_err(cv)?;
            if !cap.is_opened().map_err(cv)? {
                return Err(open_error(what, "OpenCV cannot decode it".to_owned()));
            }
            let fps = cap.get(videoio::CAP_PROP_FPS).unwrap_or(0.0);
            Ok((cap, if fps > 0.0 && fps <= 240.0 { fps } else { 30.0 }))
        }
    }
}

fn describe(target: &Target) -> String {
    match target {
        Target::Device { index, .. } => format!("V4L2 device /dev/video{index}"),
        Target::File { path } => format!("video file {}", path.display()),
    }
}

impl CaptureSource {
    fn new(target: Target) -> Result<CaptureSource, SourceError> {
        let (capture, fps) = open_capture(&target)?;
        Ok(CaptureSource {
            target,
            capture,
            period: Duration::from_secs_f64(1.0 / fps),
            next_at: Instant::now(),
            sequence: 0,
            ended: false,
        })
    }

    /// A V4L2 device (`/dev/videoN`) at `fps`.
    pub fn v4l2(index: u32, fps: f64) -> Result<CaptureSource, SourceError> {
        CaptureSource::new(Target::Device { index, fps })
    }

    /// A video file, played once at its frame rate.
    pub fn video(path: &Path) -> Result<CaptureSource, SourceError> {
        CaptureSource::new(Target::File {
            path: path.to_owned(),
        })
    }

    fn read_one(&mut self) -> Result<Option<SourceFrame>, SourceError> {
        let what = describe(&self.target);
        let rd = |e: opencv::Error| SourceError::Read {
            what: what.clone(),
            message: e.to_string(),
        };
        let mut bgr = Mat::default();
        if !self.capture.read(&mut bgr).map_err(rd)? || bgr.empty() {
            return match self.target {
                Target::File { .. } => {
                    self.ended = true;
                    Err(SourceError::Ended(what))
                }
                Target::Device { .. } => Ok(None),
            };
        }
        let capture_ns = lava_msg::clock::now_ns();
        let mut rgb = Mat::default();
        opencv::imgproc::cvt_color_def(&bgr, &mut rgb, opencv::imgproc::COLOR_BGR2RGB)
            .map_err(rd)?;
        let bytes = rgb.data_bytes().map_err(rd)?.to_vec();
        self.sequence += 1;
        Ok(Some(SourceFrame::Owned {
            sequence: self.sequence,
            capture_ns,
            width: rgb.cols().max(0) as usize,
            height: rgb.rows().max(0) as usize,
            rgb: bytes,
        }))
    }
}

impl FrameSource for CaptureSource {
    fn poll(&mut self) -> Result<Option<SourceFrame>, SourceError> {
        if self.ended {
            return Err(SourceError::Ended(self.describe()));
        }
        match self.target {
            // A live camera: the driver paces it; grab blocks until the next frame.
            Target::Device { .. } => self.read_one(),
            Target::File { .. } => {
                let now = Instant::now();
                if now < self.next_at {
                    return Ok(None);
                }
                self.next_at = (self.next_at + self.period).max(now);
                self.read_one()
            }
        }
    }

    fn live(&self) -> bool {
        matches!(self.target, Target::Device { .. })
    }

    fn reopen(&mut self) -> Result<(), SourceError> {
        let (capture, _) = open_capture(&self.target)?;
        self.capture = capture;
        self.ended = false;
        Ok(())
    }

    fn describe(&self) -> String {
        describe(&self.target)
    }
}
