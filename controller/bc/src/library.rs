//! The versioned trajectory library written by `fit-bc` and read by the planner.
//!
//! Owns [`TrajectoryLibrary`], [`FamilyTrajectory`], [`TipPose`], [`FitStats`]
//! and [`LibraryError`]. Invariants checked on load (and guaranteed on save by
//! the fitter): `version == LIBRARY_VERSION`; every family has exactly
//! `samples ≥ 2` joint vectors and tip poses; all values finite; unit
//! quaternions. The file is JSON, replaced atomically.

use crate::atomic_file::write_atomic;
use crate::bowl::BowlPose;
use crate::family::TrajectoryFamily;
use crate::spoon::SpoonTool;
use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion};
use serde::{Deserialize, Serialize};
use std::fs;
use std::io;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// Version of the library format written and read by this build.
pub const LIBRARY_VERSION: u32 = 1;

/// A spoon-tip pose in the bowl frame.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TipPose {
    /// Tip position (m).
    pub position: [f64; 3],
    /// Tip orientation as a unit quaternion `[x, y, z, w]`.
    pub rotation_xyzw: [f64; 4],
}

impl TipPose {
    /// From an isometry.
    pub fn from_isometry(pose: &Isometry3<f64>) -> Self {
        let t = pose.translation.vector;
        let q = pose.rotation.quaternion();
        Self {
            position: [t.x, t.y, t.z],
            rotation_xyzw: [q.i, q.j, q.k, q.w],
        }
    }

    /// To an isometry (the quaternion is renormalised).
    pub fn to_isometry(&self) -> Isometry3<f64> {
        let [x, y, z] = self.position;
        let [qx, qy, qz, qw] = self.rotation_xyzw;
        Isometry3::from_parts(
            Translation3::new(x, y, z),
            UnitQuaternion::from_quaternion(Quaternion::new(qw, qx, qy, qz)),
        )
    }

    fn is_valid(&self) -> bool {
        let n: f64 = self.rotation_xyzw.iter().map(|v| v * v).sum();
        self.position
            .iter()
            .chain(&self.rotation_xyzw)
            .all(|v| v.is_finite())
            && (n.sqrt() - 1.0).abs() < 1e-6
    }
}

/// How the Weiszfeld fit of one family ended.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FitStats {
    /// Iterations performed.
    pub iterations: usize,
    /// Last step length (rad, in `R^(N×6)`).
    pub final_step: f64,
    /// Whether the step fell below ε.
    pub converged: bool,
    /// Summed distance of the median to the demos (rad).
    pub objective: f64,
    /// Iterations that used the Vardi–Zhang step.
    pub vardi_zhang_steps: usize,
    /// The ε used.
    pub epsilon: f64,
}

/// The nominal (median) trajectory of one family.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FamilyTrajectory {
    /// Which family.
    pub family: TrajectoryFamily,
    /// Demonstrations it was fitted on.
    pub demos: usize,
    /// Median duration of the (trimmed) demonstrations (s).
    pub duration_s: f64,
    /// Median food depth of the demonstrations (m).
    pub food_depth_m: f64,
    /// Bowl pose shared by the demonstrations.
    pub bowl_pose: BowlPose,
    /// Median joint trajectory, `samples` vectors on normalised time.
    pub joints: Vec<[f64; 6]>,
    /// The same trajectory as spoon-tip poses in the bowl frame.
    pub tip_in_bowl: Vec<TipPose>,
    /// Fit statistics.
    pub fit: FitStats,
}

/// All fitted families plus the tool they were computed for.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrajectoryLibrary {
    /// Format version; must be [`LIBRARY_VERSION`].
    pub version: u32,
    /// Samples per trajectory (normalised time `k / (samples − 1)`).
    pub samples: usize,
    /// Spoon tip used for `tip_in_bowl`.
    pub tool: SpoonTool,
    /// One entry per fitted family.
    pub families: Vec<FamilyTrajectory>,
}

/// Why a library file cannot be used.
#[derive(Debug, Error)]
pub enum LibraryError {
    /// Read or write failure.
    #[error("{file}: {source}")]
    Io {
        /// The file.
        file: PathBuf,
        /// The OS error.
        source: io::Error,
    },
    /// Not JSON of the expected shape.
    #[error("{file}:{line}: {message}")]
    Parse {
        /// The file.
        file: PathBuf,
        /// 1-based line.
        line: usize,
        /// Parser message.
        message: String,
    },
    /// A version this build does not read.
    #[error("{file}: library version {found}, this build reads version {expected}")]
    UnsupportedVersion {
        /// The file.
        file: PathBuf,
        /// Version found.
        found: u32,
        /// Version supported.
        expected: u32,
    },
    /// Shape or values violate the invariants.
    #[error("{file}: {what}")]
    Inconsistent {
        /// The file.
        file: PathBuf,
        /// What is wrong.
        what: String,
    },
}

#[derive(Deserialize)]
struct VersionProbe {
    version: u32,
}

impl TrajectoryLibrary {
    /// The family's trajectory, if fitted.
    pub fn family(&self, family: TrajectoryFamily) -> Option<&FamilyTrajectory> {
        self.families.iter().find(|f| f.family == family)
    }

    /// First invariant violation, if any.
    pub fn check(&self) -> Result<(), String> {
        if self.version != LIBRARY_VERSION {
            return Err(format!("version {} != {LIBRARY_VERSION}", self.version));
        }
        if self.samples < 2 {
            return Err(format!("samples = {} < 2", self.samples));
        }
        for f in &self.families {
            if f.joints.len() != self.samples || f.tip_in_bowl.len() != self.samples {
                return Err(format!(
                    "{}: {} joint vectors and {} tip poses, expected {}",
                    f.family,
                    f.joints.len(),
                    f.tip_in_bowl.len(),
                    self.samples
                ));
            }
            if f.joints.iter().flatten().any(|v| !v.is_finite()) {
                return Err(format!("{}: non-finite joint value", f.family));
            }
            if let Some(i) = f.tip_in_bowl.iter().position(|p| !p.is_valid()) {
                return Err(format!(
                    "{}: tip pose {i} is not finite or not unit",
                    f.family
                ));
            }
            if !(f.duration_s.is_finite() && f.duration_s > 0.0) {
                return Err(format!("{}: duration_s must be > 0", f.family));
            }
        }
        Ok(())
    }

    /// Read and validate a library file.
    pub fn load(path: &Path) -> Result<Self, LibraryError> {
        let file = || path.to_path_buf();
        let text = fs::read_to_string(path).map_err(|source| LibraryError::Io {
            file: file(),
            source,
        })?;
        let parse = |e: serde_json::Error| LibraryError::Parse {
            file: file(),
            line: e.line(),
            message: e.to_string(),
        };
        let probe: VersionProbe = serde_json::from_str(&text).map_err(parse)?;
        if probe.version != LIBRARY_VERSION {
            return Err(LibraryError::UnsupportedVersion {
                file: file(),
                found: probe.version,
                expected: LIBRARY_VERSION,
            });
        }
        let lib: TrajectoryLibrary = serde_json::from_str(&text).map_err(parse)?;
        lib.check()
            .map_err(|what| LibraryError::Inconsistent { file: file(), what })?;
        Ok(lib)
    }

    /// Validate and write the library atomically (pretty JSON).
    pub fn save(&self, path: &Path) -> Result<(), LibraryError> {
        let file = || path.to_path_buf();
        self.check()
            .map_err(|what| LibraryError::Inconsistent { file: file(), what })?;
        let text = serde_json::to_string_pretty(self).map_err(|e| LibraryError::Parse {
            file: file(),
            line: 0,
            message: e.to_string(),
        })?;
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            fs::create_dir_all(dir).map_err(|source| LibraryError::Io {
                file: dir.to_path_buf(),
                source,
            })?;
        }
        write_atomic(path, text.as_bytes()).map_err(|source| LibraryError::Io {
            file: file(),
            source,
        })
    }
}
