//! The demonstration manifest (TOML): which CSV files exist and what they show.
//!
//! Owns [`Manifest`], [`ManifestEntry`] and [`DemoMetadata`]. Invariants:
//! * `version` is [`MANIFEST_VERSION`]; other versions are refused on load;
//! * entry `file` paths are relative to the manifest's directory;
//! * the manifest is only ever replaced atomically (see [`crate::atomic_file`]).
//!
//! ```toml
//! version = 1
//! [[demo]]
//! file = "wall_guided_scoop_000.csv"
//! family = "wall_guided_scoop"
//! food = "tofu"
//! food_depth_m = 0.025
//! bowl_pose = { x = -0.49, y = -0.13, z = 0.05, yaw = 0.0 }
//! ```

use crate::atomic_file::write_atomic;
use crate::bowl::BowlPose;
use crate::demo_error::DemoError;
use crate::family::TrajectoryFamily;
use serde::{Deserialize, Serialize};
use std::fs;
use std::path::{Path, PathBuf};

/// Version of the manifest format written and read by this build.
pub const MANIFEST_VERSION: u32 = 1;

/// What a demonstration shows, as recorded alongside it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DemoMetadata {
    /// Trajectory family.
    pub family: TrajectoryFamily,
    /// Food in the bowl (free text: "tofu", "cereal", ...).
    pub food: String,
    /// Depth of the food in the bowl (m above the inner bottom).
    pub food_depth_m: f64,
    /// Bowl pose in the robot base frame during the demonstration.
    pub bowl_pose: BowlPose,
}

/// One manifest entry: a CSV file and its metadata.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ManifestEntry {
    /// CSV path relative to the manifest directory.
    pub file: PathBuf,
    /// Metadata.
    #[serde(flatten)]
    pub meta: DemoMetadata,
}

/// The whole manifest.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// Format version; must be [`MANIFEST_VERSION`].
    pub version: u32,
    /// Entries in recording order.
    #[serde(default, rename = "demo")]
    pub demos: Vec<ManifestEntry>,
}

impl Default for Manifest {
    fn default() -> Self {
        Self {
            version: MANIFEST_VERSION,
            demos: Vec::new(),
        }
    }
}

/// 1-based line of a byte offset in `text`.
fn line_of(text: &str, offset: usize) -> usize {
    text.get(..offset.min(text.len()))
        .map_or(0, |s| s.bytes().filter(|&b| b == b'\n').count() + 1)
}

impl Manifest {
    /// Parse and check a manifest file (version, finite metadata).
    pub fn load(path: &Path) -> Result<Self, DemoError> {
        let text = fs::read_to_string(path).map_err(|source| DemoError::Io {
            file: path.to_path_buf(),
            source,
        })?;
        let manifest: Manifest = toml::from_str(&text).map_err(|e| DemoError::ManifestSyntax {
            file: path.to_path_buf(),
            line: e.span().map_or(0, |s| line_of(&text, s.start)),
            message: e.message().to_string(),
        })?;
        if manifest.version != MANIFEST_VERSION {
            return Err(DemoError::UnsupportedManifestVersion {
                file: path.to_path_buf(),
                found: manifest.version,
                expected: MANIFEST_VERSION,
            });
        }
        let entry_lines = entry_header_lines(&text);
        for (i, entry) in manifest.demos.iter().enumerate() {
            let bad = |what: &str| DemoError::BadEntry {
                file: path.to_path_buf(),
                line: entry_lines.get(i).copied().unwrap_or(0),
                entry: i,
                what: what.to_string(),
            };
            if !entry.meta.bowl_pose.is_finite() {
                return Err(bad("bowl_pose is not finite"));
            }
            if !entry.meta.food_depth_m.is_finite() || entry.meta.food_depth_m < 0.0 {
                return Err(bad("food_depth_m must be finite and >= 0"));
            }
            if entry.file.as_os_str().is_empty() {
                return Err(bad("file is empty"));
            }
        }
        Ok(manifest)
    }

    /// Load `path` if it exists, else an empty manifest.
    pub fn load_or_default(path: &Path) -> Result<Self, DemoError> {
        if path.exists() {
            Self::load(path)
        } else {
            Ok(Self::default())
        }
    }

    /// Write the manifest atomically.
    pub fn save(&self, path: &Path) -> Result<(), DemoError> {
        let text = toml::to_string(self).map_err(|e| DemoError::ManifestSyntax {
            file: path.to_path_buf(),
            line: 0,
            message: e.to_string(),
        })?;
        write_atomic(path, text.as_bytes()).map_err(|source| DemoError::Io {
            file: path.to_path_buf(),
            source,
        })
    }

    /// Absolute (manifest-relative resolved) path of an entry's CSV.
    pub fn resolve(manifest_path: &Path, entry: &ManifestEntry) -> PathBuf {
        manifest_path
            .parent()
            .unwrap_or_else(|| Path::new("."))
            .join(&entry.file)
    }

    /// 1-based line of the `[[demo]]` header of entry `i` in `path` (0 if unknown).
    pub fn entry_line(path: &Path, i: usize) -> usize {
        fs::read_to_string(path)
            .ok()
            .and_then(|t| entry_header_lines(&t).get(i).copied())
            .unwrap_or(0)
    }
}

/// Lines (1-based) of every `[[demo]]` header, in order.
fn entry_header_lines(text: &str) -> Vec<usize> {
    text.lines()
        .enumerate()
        .filter(|(_, l)| l.trim() == "[[demo]]")
        .map(|(i, _)| i + 1)
        .collect()
}
