//! The crate-level error returned by the entry points the CLI calls.
//!
//! Owns [`BcError`]. Invariant: it only wraps the module errors (which name
//! files, lines and samples) and adds the path of outputs it failed to write.

use crate::demo_error::DemoError;
use crate::family::TrajectoryFamily;
use crate::library::LibraryError;
use crate::planner::PlanError;
use crate::weiszfeld::MedianError;
use lava_kinematics::IkError;
use std::io;
use std::path::PathBuf;
use thiserror::Error;

/// Anything `fit_library`, `plot_demos` or `generate_demos` can fail with.
#[derive(Debug, Error)]
pub enum BcError {
    /// Bad demonstration input.
    #[error(transparent)]
    Demo(#[from] DemoError),
    /// Bad or unwritable library.
    #[error(transparent)]
    Library(#[from] LibraryError),
    /// Planning failed.
    #[error(transparent)]
    Plan(#[from] PlanError),
    /// The median could not be computed.
    #[error("{family}: {source}")]
    Median {
        /// The family being fitted.
        family: TrajectoryFamily,
        /// Why.
        source: MedianError,
    },
    /// An output could not be written.
    #[error("{path}: {source}")]
    Io {
        /// The path.
        path: PathBuf,
        /// The OS error.
        source: io::Error,
    },
    /// A plot could not be drawn.
    #[error("{path}: plotting failed: {message}")]
    Plot {
        /// The output file.
        path: PathBuf,
        /// Backend message.
        message: String,
    },
    /// The generator produced a pose the arm cannot reach.
    #[error("generating {family} demo {demo}, sample {sample}: {source}")]
    Generate {
        /// Family.
        family: TrajectoryFamily,
        /// Demo index.
        demo: usize,
        /// Sample index.
        sample: usize,
        /// The IK failure.
        source: IkError,
    },
}
