//! A bowl's result row from the world's tally and what the run saw.
//!
//! Owns [`RunFacts`] and [`row`]. The outcome is the simulator's own
//! ([`lava_sim::scene::Outcome`], thresholds in `[success]` of `config/world.toml`, defined in
//! one place: [`lava_config::SuccessThresholds`]), so the harness and `sim tally` agree.

use crate::bowl::{BowlRow, BowlTask};
use lava_config::SuccessThresholds;
use lava_sim::scene::Tally;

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
pub fn row(
    task: &BowlTask,
    tally: &Tally,
    thresholds: &SuccessThresholds,
    f: &RunFacts,
) -> BowlRow {
    let outcome = tally.outcome(thresholds);
    let cleared = outcome != lava_sim::scene::Outcome::Failure;
    let outcome = outcome.name();
    let eaten = tally.eaten;
    let bites = tally.bites.len() as u32;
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
        eaten_fraction: tally.eaten_fraction(),
        spill_fraction: tally.spill_fraction(),
        chunks: tally.chunks as u32,
        broken: tally.chunks_broken as u32,
        interventions: tally.interventions as u32,
        decisions: f.decisions,
        vision_errors: f.vision_errors,
        refused: f.refused,
        violations: f.violations,
        policy_done: f.policy_done,
        ended: f.ended.to_owned(),
        wall_s: f.wall_s,
        phases: crate::phases::PhaseTimes::default(),
    }
}
