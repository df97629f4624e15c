//! Reading a TOML file into a raw schema struct and validating it into its checked form.

use crate::error::{ConfigError, FieldError};
use serde::de::DeserializeOwned;
use std::path::Path;

/// A raw schema that validates into a checked configuration.
pub trait Validate: DeserializeOwned {
    /// The checked configuration.
    type Checked;
    /// Checks every bound; the first violation is returned.
    fn validate(self) -> Result<Self::Checked, FieldError>;
}

/// Parses TOML text (from `file`, for messages) into its raw schema, unvalidated.
pub fn parse_raw<T: DeserializeOwned>(text: &str, file: &Path) -> Result<T, ConfigError> {
    toml::from_str(text).map_err(|e| ConfigError::Parse {
        file: file.to_path_buf(),
        message: e.to_string().trim_end().to_owned(),
    })
}

/// Reads and parses a file into its raw schema, unvalidated.
pub fn read_raw<T: DeserializeOwned>(file: &Path) -> Result<T, ConfigError> {
    let text = std::fs::read_to_string(file).map_err(|source| ConfigError::Read {
        file: file.to_path_buf(),
        source,
    })?;
    parse_raw(&text, file)
}

/// Parses TOML text (from `file`, for messages) and validates it.
pub fn from_str<T: Validate>(text: &str, file: &Path) -> Result<T::Checked, ConfigError> {
    parse_raw::<T>(text, file)?
        .validate()
        .map_err(|e| e.in_file(file))
}

/// Reads, parses and validates a file.
pub fn from_file<T: Validate>(file: &Path) -> Result<T::Checked, ConfigError> {
    read_raw::<T>(file)?.validate().map_err(|e| e.in_file(file))
}

/// Reads and validates a file, or validates the defaults when `file` is `None`.
pub fn from_file_or_default<T: Validate + Default>(
    file: Option<&Path>,
) -> Result<T::Checked, ConfigError> {
    match file {
        Some(f) => from_file::<T>(f),
        None => T::default()
            .validate()
            .map_err(|e| e.in_file(Path::new("(defaults)"))),
    }
}
