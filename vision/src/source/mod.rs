//! Camera sources behind one interface ([`FrameSource`]): iceoryx2 frames from `lava-sim` or a
//! camera driver ([`shm`]), a V4L2 device or a video file through OpenCV videoio
//! ([`capture`]), and a folder of images for replay ([`folder`]).
//!
//! Owns [`SourceFrame`], [`FrameSource`], [`SourceError`] and [`open`]. Invariants: a source
//! hands out its newest frame, never a queue of old ones; an iceoryx2 frame is borrowed in
//! place from shared memory (no copy); a frame that does not come with a camera pose (every
//! source but iceoryx2) gets `None`, and the live loop computes the pose from the arm's joints
//! at capture; capture times are `CLOCK_MONOTONIC` ns.

pub mod capture;
pub mod folder;
pub mod shm;

use crate::pipeline::FrameView;
use lava_config::vision::SourceKind;
use lava_msg::CameraFrame;
use std::path::PathBuf;
use thiserror::Error;

/// Why a source failed.
#[derive(Debug, Error)]
pub enum SourceError {
    /// The source cannot be opened.
    #[error("cannot open {what}: {message}")]
    Open {
        /// Which source.
        what: String,
        /// Why.
        message: String,
    },
    /// Reading failed (the camera was unplugged, the file is corrupt).
    #[error("cannot read from {what}: {message}")]
    Read {
        /// Which source.
        what: String,
        /// Why.
        message: String,
    },
    /// A file or folder source has played to its end.
    #[error("{0} has no more frames")]
    Ended(String),
}

/// One frame from a source.
pub enum SourceFrame {
    /// An iceoryx2 frame, in place in shared memory.
    Shm(shm::ShmSample),
    /// A frame read into memory (camera, file, folder).
    Owned {
        /// Sequence per source.
        sequence: u64,
        /// Capture time, ns.
        capture_ns: u64,
        /// Width, px.
        width: usize,
        /// Height, px.
        height: usize,
        /// RGB bytes.
        rgb: Vec<u8>,
    },
}

impl std::fmt::Debug for SourceFrame {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SourceFrame")
            .field("sequence", &self.sequence())
            .field("capture_ns", &self.capture_ns())
            .finish_non_exhaustive()
    }
}

impl SourceFrame {
    fn shm(&self) -> Option<&CameraFrame> {
        match self {
            SourceFrame::Shm(s) => Some(s.payload()),
            SourceFrame::Owned { .. } => None,
        }
    }

    /// Sequence number.
    pub fn sequence(&self) -> u64 {
        match self {
            SourceFrame::Shm(s) => s.payload().header.sequence,
            SourceFrame::Owned { sequence, .. } => *sequence,
        }
    }

    /// Capture time, ns.
    pub fn capture_ns(&self) -> u64 {
        match self {
            SourceFrame::Shm(s) => s.payload().header.capture_ns,
            SourceFrame::Owned { capture_ns, .. } => *capture_ns,
        }
    }

    /// The intrinsics the frame came with (iceoryx2 frames carry theirs).
    pub fn intrinsics(&self) -> Option<[f64; 4]> {
        self.shm().map(|f| f.intrinsics)
    }

    /// The camera pose the frame came with (iceoryx2 frames carry theirs).
    pub fn camera_pose(&self) -> Option<[f64; 16]> {
        self.shm().map(|f| f.camera_pose)
    }

    /// The RGB bytes.
    pub fn rgb(&self) -> &[u8] {
        match self {
            SourceFrame::Shm(s) => &s.payload().rgb,
            SourceFrame::Owned { rgb, .. } => rgb,
        }
    }

    /// A view for the pipeline, with the given intrinsics and pose.
    pub fn view(&self, intrinsics: [f64; 4], camera_pose: [f64; 16]) -> FrameView<'_> {
        match self {
            SourceFrame::Shm(s) => {
                let f = s.payload();
                FrameView {
                    sequence: f.header.sequence,
                    capture_ns: f.header.capture_ns,
                    width: f.width as usize,
                    height: f.height as usize,
                    rgb: &f.rgb,
                    intrinsics,
                    camera_pose,
                }
            }
            SourceFrame::Owned {
                sequence,
                capture_ns,
                width,
                height,
                rgb,
            } => FrameView {
                sequence: *sequence,
                capture_ns: *capture_ns,
                width: *width,
                height: *height,
                rgb,
                intrinsics,
                camera_pose,
            },
        }
    }
}

/// Something frames come from.
pub trait FrameSource {
    /// The newest frame since the last call, if any (never blocks for long).
    fn poll(&mut self) -> Result<Option<SourceFrame>, SourceError>;
    /// Opens the source again after a failure (a camera replugged).
    fn reopen(&mut self) -> Result<(), SourceError>;
    /// What it is, for messages.
    fn describe(&self) -> String;
    /// A live camera (its image must keep changing: see `live::freeze`), not a recording.
    fn live(&self) -> bool {
        true
    }
}

/// Opens the configured source; relative paths are taken from `base`.
pub fn open(
    kind: &SourceKind,
    base: &std::path::Path,
) -> Result<Box<dyn FrameSource>, SourceError> {
    let path = |p: &PathBuf| {
        if p.is_absolute() {
            p.clone()
        } else {
            base.join(p)
        }
    };
    Ok(match kind {
        SourceKind::Iceoryx2 { service } => Box::new(shm::ShmSource::open(service)?),
        SourceKind::V4l2 { index, fps } => Box::new(capture::CaptureSource::v4l2(*index, *fps)?),
        SourceKind::Video { path: p } => Box::new(capture::CaptureSource::video(&path(p))?),
        SourceKind::Folder { path: p } => Box::new(folder::FolderSource::open(&path(p), 10.0)?),
    })
}
