//! [`FolderSource`]: a folder of images (PNG, JPEG), played once in name order at a fixed
//! rate, for replaying a recorded meal.
//!
//! Invariants: the list of files is read once at open; an unreadable image is handed out as an
//! empty frame (0 x 0) so that the pipeline counts it as bad rather than the loop stalling.

use super::{FrameSource, SourceError, SourceFrame};
use crate::preprocess::Image;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// Images from a folder.
#[derive(Debug)]
pub struct FolderSource {
    folder: PathBuf,
    files: Vec<PathBuf>,
    next: usize,
    period: Duration,
    next_at: Instant,
}

impl FolderSource {
    /// The images of `folder`, `rate_hz` per second.
    pub fn open(folder: &Path, rate_hz: f64) -> Result<FolderSource, SourceError> {
        let open_err = |message: String| SourceError::Open {
            what: format!("image folder {}", folder.display()),
            message,
        };
        let entries = std::fs::read_dir(folder).map_err(|e| open_err(e.to_string()))?;
        let mut files: Vec<PathBuf> = entries
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| {
                p.extension().and_then(|e| e.to_str()).is_some_and(|e| {
                    matches!(e.to_ascii_lowercase().as_str(), "png" | "jpg" | "jpeg")
                })
            })
            .collect();
        files.sort();
        if files.is_empty() {
            return Err(open_err("no PNG or JPEG images".to_owned()));
        }
        Ok(FolderSource {
            folder: folder.to_owned(),
            files,
            next: 0,
            period: Duration::from_secs_f64(1.0 / rate_hz.clamp(0.1, 120.0)),
            next_at: Instant::now(),
        })
    }
}

impl FrameSource for FolderSource {
    fn live(&self) -> bool {
        false
    }

    fn poll(&mut self) -> Result<Option<SourceFrame>, SourceError> {
        let now = Instant::now();
        if now < self.next_at {
            return Ok(None);
        }
        let Some(path) = self.files.get(self.next) else {
            return Err(SourceError::Ended(self.describe()));
        };
        self.next += 1;
        self.next_at = now + self.period;
        let (width, height, rgb) = match Image::read(path) {
            Ok(img) => (
                lava_msg::frame::FRAME_WIDTH,
                lava_msg::frame::FRAME_HEIGHT,
                img.rgb().to_vec(),
            ),
            Err(e) => {
                tracing::warn!("{e}");
                (0, 0, Vec::new())
            }
        };
        Ok(Some(SourceFrame::Owned {
            sequence: self.next as u64,
            capture_ns: lava_msg::clock::now_ns(),
            width,
            height,
            rgb,
        }))
    }

    fn reopen(&mut self) -> Result<(), SourceError> {
        Ok(())
    }

    fn describe(&self) -> String {
        format!("image folder {}", self.folder.display())
    }
}
