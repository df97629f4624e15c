//! The demonstrated trajectory families.
//!
//! Owns [`TrajectoryFamily`]. Invariant: the serialised names
//! (`wall_guided_scoop`, `direct_scoop`) are the ones used in manifests,
//! library files and output file names; they never change meaning.

use serde::{Deserialize, Serialize};
use std::fmt;

/// One kind of kinesthetically demonstrated trajectory (paper, "Data Collection").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TrajectoryFamily {
    /// Push the target against the bowl wall and scoop up along it (wide primitive).
    WallGuidedScoop,
    /// Dip to the food depth and scoop straight through it (deep primitive).
    DirectScoop,
}

impl TrajectoryFamily {
    /// Every family, in a fixed order.
    pub const ALL: [TrajectoryFamily; 2] = [Self::WallGuidedScoop, Self::DirectScoop];

    /// The serialised name, also used in file names.
    pub fn name(self) -> &'static str {
        match self {
            Self::WallGuidedScoop => "wall_guided_scoop",
            Self::DirectScoop => "direct_scoop",
        }
    }
}

impl fmt::Display for TrajectoryFamily {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}
