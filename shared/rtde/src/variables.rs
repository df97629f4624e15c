//! The controller's variable table: every name the real UR controller (e-Series, 5.x) accepts
//! in a recipe, with its wire type.
//!
//! Generated at build time from `rtde-variable-types.json` (see `build.rs`); sorted by name, so
//! a look-up is a binary search and allocates nothing.

use crate::field::FieldType;

include!(concat!(env!("OUT_DIR"), "/variables_table.rs"));

/// What the controller knows of one variable.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub struct VariableInfo {
    /// Its wire type.
    pub ty: FieldType,
    /// Whether a client may write it through an input recipe.
    pub writable: bool,
}

/// Looks a variable up by name.
pub fn lookup(name: &str) -> Option<VariableInfo> {
    VARIABLES
        .binary_search_by(|(n, _, _)| (*n).cmp(name))
        .ok()
        .and_then(|i| VARIABLES.get(i))
        .map(|&(_, ty, writable)| VariableInfo { ty, writable })
}

/// Every variable, sorted by name.
pub fn all() -> impl Iterator<Item = (&'static str, VariableInfo)> {
    VARIABLES
        .iter()
        .map(|&(n, ty, writable)| (n, VariableInfo { ty, writable }))
}
