//! The fault matrix's rows: every fault test reports what it injected, when, how the system
//! reacted, the state it ended in, how long that took and the limit violations the simulator
//! counted. `scripts/faults` collects them into its table.
//!
//! A row is printed on the test's stdout and, when `$LAVA_FAULTS_OUT` names a folder, appended
//! as one JSON line to `rows.jsonl` there (one `write` per row, so rows from parallel tests do
//! not interleave).

use std::io::Write;
use std::time::Instant;

/// One row of the fault matrix.
#[derive(Debug, Clone)]
pub struct FaultRow {
    /// What was injected.
    pub fault: &'static str,
    /// When (what the system was doing).
    pub when: &'static str,
    /// How it reacted.
    pub reaction: String,
    /// The state it ended in.
    pub final_state: String,
    /// Injection to the safe state, s.
    pub time_to_safe_s: f64,
    /// Targets outside the limits, as the simulator counted them.
    pub violations: u64,
}

impl FaultRow {
    /// A row whose time to safe is the time since `injected`.
    pub fn since(
        fault: &'static str,
        when: &'static str,
        injected: Instant,
        reaction: impl Into<String>,
        final_state: impl Into<String>,
        violations: u64,
    ) -> FaultRow {
        FaultRow {
            fault,
            when,
            reaction: reaction.into(),
            final_state: final_state.into(),
            time_to_safe_s: injected.elapsed().as_secs_f64(),
            violations,
        }
    }

    /// Prints the row and appends it to `$LAVA_FAULTS_OUT/rows.jsonl` when that is set.
    pub fn record(&self) {
        let json = serde_json::json!({
            "fault": self.fault,
            "when": self.when,
            "reaction": self.reaction,
            "final_state": self.final_state,
            "time_to_safe_s": (self.time_to_safe_s * 1000.0).round() / 1000.0,
            "violations": self.violations,
        });
        println!("fault row: {json}");
        if let Some(dir) = std::env::var_os("LAVA_FAULTS_OUT") {
            let path = std::path::Path::new(&dir).join("rows.jsonl");
            let line = format!("{json}\n");
            let file = std::fs::OpenOptions::new()
                .create(true)
                .append(true)
                .open(&path);
            match file {
                Ok(mut f) => {
                    if let Err(e) = f.write_all(line.as_bytes()) {
                        eprintln!("fault row: cannot write {}: {e}", path.display());
                    }
                }
                Err(e) => eprintln!("fault row: cannot open {}: {e}", path.display()),
            }
        }
    }
}
