//! A bowl's result row from the world's tally and what the run saw.
//!
//! Owns [`RunFacts`] and [`row`]. Success as the paper defines it: "the successful scooping of
//! food items from a bowl without spillage and breakage and successful long-horizon food
//! acquisition by clearing the bowl efficiently. Instances where some spillage occurs are
//! considered partial success." Here: success = cleared, spillage at most
//! [`SPILL_TOLERANCE`] of the food and no chunk broken; partial = cleared with more spillage or
//! a broken chunk; failure = not cleared within the budget.

use crate::bowl::{BowlRow, BowlTask};
use lava_sim::scene::Tally;

/// Spillage below this fraction of the food counts as none (a stray grain).
pub const SPILL_TOLERANCE: f64 = 0.01;

/// What the run itself saw.
#[derive(Debug, Clone, Copy)]
pub struct RunFacts {
    /// When the world first said the bowl was clear, s.
    pub cleared_at: Option<f64>,
    /// Simulated time at the end, s.
    pub time_s: f64,
    /// Primitives executed.
    pub attempts: u32,
    /// Commands published.
    pub decisions: u32,
    /// Frames without a decision.
    pub vision_errors: u32,
    /// Commands refused.
    pub refused: u32,
    /// Limit violations.
    pub violations: u64,
    /// The policy declared the bowl done.
    pub policy_done: bool,
    /// Why the run ended.
    pub ended: &'static str,
    /// Wall time, s.
    pub wall_s: f64,
}

/// The row of one bowl.
pub fn row(task: &BowlTask, tally: &Tally, f: &RunFacts) -> BowlRow {
    let initial = tally.initial.max(1e-12);
    let spill = tally.spilled / initial;
    let eaten: f64 = tally.bites.iter().map(|b| b.mass).sum();
    let cleared = f.cleared_at.is_some() || tally.cleared;
    let outcome = if !cleared {
        "failure"
    } else if spill <= SPILL_TOLERANCE && tally.chunks_broken == 0 {
        "success"
    } else {
        "partial"
    };
    let bites = tally.bites.iter().filter(|b| b.mass > 0.0).count() as u32;
    BowlRow {
        policy: task.policy.name().to_owned(),
        setup: task.setup.name.to_owned(),
        family: task.setup.family().to_owned(),
        bowl: task.bowl,
        seed: task.seed,
        outcome: outcome.to_owned(),
        cleared,
        time_s: f.cleared_at.unwrap_or(f.time_s),
        attempts: f.attempts,
        bites,
        mean_bite_g: if bites > 0 {
            eaten * 1e3 / bites as f64
        } else {
            0.0
        },
        eaten_fraction: eaten / initial,
        spill_fraction: spill,
        chunks: tally.chunks as u32,
        broken: tally.chunks_broken as u32,
        interventions: 0,
        decisions: f.decisions,
        vision_errors: f.vision_errors,
        refused: f.refused,
        violations: f.violations,
        policy_done: f.policy_done,
        ended: f.ended.to_owned(),
        wall_s: f.wall_s,
    }
}
