//! The body of the config-loader fuzz target (`tests/fuzz`, cargo-fuzz), kept here so that
//! the corpus replay in `scripts/test` runs the same code without libFuzzer.
//!
//! Invariant: any bytes are either refused with an error or validated into bounded values;
//! a panic is a bug.

use crate::{from_str, ControllerFile, EvalFile, SimFile, VisionFile, WorkcellFile, WorldFile};
use std::path::Path;

/// Every loader on `data` as a TOML file.
pub fn loaders(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let path = Path::new("fuzz.toml");
    let _ = from_str::<ControllerFile>(text, path);
    let _ = from_str::<WorldFile>(text, path);
    let _ = from_str::<WorkcellFile>(text, path);
    let _ = from_str::<SimFile>(text, path);
    let _ = from_str::<VisionFile>(text, path);
    let _ = from_str::<EvalFile>(text, path);
}
