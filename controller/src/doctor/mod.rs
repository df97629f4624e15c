//! `lava-controller doctor`: what the compute box lacks for real-time feeding, and how to fix
//! it. Each check reads the system (kernel, limits, CPU frequency governor, isolated cores,
//! the camera device, the robot's ports and remote-control mode) and says ok, warn or fail
//! with the reason and the fix, in plain words.
//!
//! Owns [`Check`], [`Level`] and [`run_checks`]. Invariants: a check only reads (files under
//! `/proc`, `/sys` and `/dev`, `getrlimit`, TCP connects with a timeout, one dashboard query);
//! nothing is changed; a check that cannot read its source says so instead of guessing.

mod checks;

pub use checks::run_checks;

/// How a check came out.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Level {
    /// As it should be.
    Ok,
    /// Works, but worse than it could (jitter, no camera configured).
    Warn,
    /// Feeding will not work or not safely until fixed.
    Fail,
}

impl Level {
    /// `ok`, `warn`, `FAIL`.
    pub fn word(self) -> &'static str {
        match self {
            Level::Ok => "ok",
            Level::Warn => "warn",
            Level::Fail => "FAIL",
        }
    }
}

/// One check's result.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Check {
    /// What was checked.
    pub name: &'static str,
    /// How it came out.
    pub level: Level,
    /// What was found.
    pub found: String,
    /// How to fix it (empty when ok).
    pub fix: String,
}

impl Check {
    fn new(
        name: &'static str,
        level: Level,
        found: impl Into<String>,
        fix: impl Into<String>,
    ) -> Check {
        Check {
            name,
            level,
            found: found.into(),
            fix: fix.into(),
        }
    }
}

/// The checks as a text table, worst first kept in check order.
pub fn render(checks: &[Check]) -> String {
    let mut out = String::new();
    for c in checks {
        out.push_str(&format!(
            "[{:>4}] {:<22} {}\n",
            c.level.word(),
            c.name,
            c.found
        ));
        if !c.fix.is_empty() {
            out.push_str(&format!("       {:<22} fix: {}\n", "", c.fix));
        }
    }
    out
}
