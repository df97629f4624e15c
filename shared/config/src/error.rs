//! Configuration errors: every one names the file, and where it can the field, the value and
//! the limit it broke.

use std::path::PathBuf;
use thiserror::Error;

/// A configuration that cannot be used.
#[derive(Debug, Error)]
pub enum ConfigError {
    /// The file cannot be read.
    #[error("{file}: cannot read: {source}")]
    Read {
        /// The file.
        file: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The file is not valid TOML for this schema (unknown key, wrong type, bad syntax); the
    /// message from the TOML parser names the line and the key.
    #[error("{file}: {message}")]
    Parse {
        /// The file.
        file: PathBuf,
        /// The parser's message, with line and column.
        message: String,
    },
    /// A value outside its allowed range.
    #[error("{file}: {field} = {value} is out of range: {limit}")]
    OutOfRange {
        /// The file.
        file: PathBuf,
        /// The dotted field name, e.g. `servo.lookahead_time`.
        field: String,
        /// The offending value as written.
        value: String,
        /// The allowed range, in words.
        limit: String,
    },
}

/// A range violation found during validation, before the file name is attached.
#[derive(Debug, Clone, PartialEq)]
pub struct FieldError {
    /// The dotted field name.
    pub field: String,
    /// The offending value.
    pub value: String,
    /// The allowed range.
    pub limit: String,
}

impl FieldError {
    /// Attaches the file name.
    pub fn in_file(self, file: impl Into<PathBuf>) -> ConfigError {
        ConfigError::OutOfRange {
            file: file.into(),
            field: self.field,
            value: self.value,
            limit: self.limit,
        }
    }
}
