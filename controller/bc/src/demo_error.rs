//! Errors of reading and writing demonstrations and manifests.
//!
//! Owns [`DemoError`]. Invariant: every variant names the file, and the
//! 1-based line where one exists, so a user can open the file at the fault.

use crate::family::TrajectoryFamily;
use std::io;
use std::path::PathBuf;
use thiserror::Error;

/// What is wrong with a demonstration file or a manifest.
#[derive(Debug, Error)]
pub enum DemoError {
    /// The file could not be read or written.
    #[error("{file}: {source}")]
    Io {
        /// The file.
        file: PathBuf,
        /// The OS error.
        source: io::Error,
    },
    /// The first line is not `t,q0,q1,q2,q3,q4,q5`.
    #[error("{file}:{line}: header must be `t,q0,q1,q2,q3,q4,q5`, found `{found}`")]
    BadHeader {
        /// The file.
        file: PathBuf,
        /// Line (always 1).
        line: usize,
        /// What was there.
        found: String,
    },
    /// A row does not have 7 columns.
    #[error("{file}:{line}: expected {expected} columns, found {found}")]
    WrongColumnCount {
        /// The file.
        file: PathBuf,
        /// 1-based line.
        line: usize,
        /// Always 7.
        expected: usize,
        /// Columns found.
        found: usize,
    },
    /// A cell is not a number.
    #[error("{file}:{line}: column {column} is not a number: `{text}`")]
    NotANumber {
        /// The file.
        file: PathBuf,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// The cell text.
        text: String,
    },
    /// A cell is NaN or infinite.
    #[error("{file}:{line}: column {column} is not finite ({value})")]
    NonFinite {
        /// The file.
        file: PathBuf,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// The value.
        value: f64,
    },
    /// Time does not strictly increase.
    #[error("{file}:{line}: time goes backwards or repeats ({t} after {previous})")]
    TimeNotIncreasing {
        /// The file.
        file: PathBuf,
        /// 1-based line.
        line: usize,
        /// The time on this line.
        t: f64,
        /// The time on the previous sample.
        previous: f64,
    },
    /// Too few samples to make a trajectory.
    #[error("{file}: {found} samples, at least {min} needed")]
    TooFewSamples {
        /// The file.
        file: PathBuf,
        /// Samples found.
        found: usize,
        /// Minimum.
        min: usize,
    },
    /// The manifest is not valid TOML of the expected shape.
    #[error("{file}:{line}: manifest: {message}")]
    ManifestSyntax {
        /// The manifest.
        file: PathBuf,
        /// 1-based line (0 when the parser gave no position).
        line: usize,
        /// Parser message.
        message: String,
    },
    /// The manifest has a version this code does not read.
    #[error("{file}: manifest version {found}, this build reads version {expected}")]
    UnsupportedManifestVersion {
        /// The manifest.
        file: PathBuf,
        /// Version found.
        found: u32,
        /// Version supported.
        expected: u32,
    },
    /// A manifest entry has unusable metadata.
    #[error("{file}:{line}: demo entry {entry}: {what}")]
    BadEntry {
        /// The manifest.
        file: PathBuf,
        /// 1-based line of the entry's `[[demo]]` header.
        line: usize,
        /// 0-based entry index.
        entry: usize,
        /// What is wrong.
        what: String,
    },
    /// A family has fewer demonstrations than a median needs.
    #[error("{file}: family {family} has {found} demonstrations, at least {min} needed")]
    TooFewDemos {
        /// The manifest.
        file: PathBuf,
        /// The family.
        family: TrajectoryFamily,
        /// Count found.
        found: usize,
        /// Minimum.
        min: usize,
    },
    /// The manifest lists no demonstration at all.
    #[error("{file}: manifest lists no demonstrations")]
    EmptyManifest {
        /// The manifest.
        file: PathBuf,
    },
    /// A writer was used after a failed sample, or finished twice.
    #[error("{file}: writer already failed at line {line}")]
    WriterPoisoned {
        /// The demo file being written.
        file: PathBuf,
        /// Line of the first failure.
        line: usize,
    },
}
