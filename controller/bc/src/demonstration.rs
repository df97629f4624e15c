//! One recorded demonstration in memory.
//!
//! Owns [`Demonstration`]. Invariants (established by the reader and the
//! writer, relied on by resampling): at least 2 samples, `times` strictly
//! increasing, every value finite, `times.len() == joints.len()`.

use crate::manifest::ManifestEntry;
use std::path::PathBuf;

/// A joint-space demonstration and where it came from.
#[derive(Debug, Clone, PartialEq)]
pub struct Demonstration {
    /// The CSV it was read from.
    pub path: PathBuf,
    /// Its manifest entry.
    pub entry: ManifestEntry,
    /// Sample times (s), strictly increasing.
    pub times: Vec<f64>,
    /// Joint positions (rad), one per time.
    pub joints: Vec<[f64; 6]>,
}

impl Demonstration {
    /// Duration from the first to the last sample (s).
    pub fn duration(&self) -> f64 {
        match (self.times.first(), self.times.last()) {
            (Some(a), Some(b)) => b - a,
            _ => 0.0,
        }
    }
}
