//! The measurements taken from the physical state (defined in the docs of [`crate::scene`]).
//!
//! Owns [`Tally`], [`Bite`], [`Outcome`] and [`LiftTracker`]. Invariants:
//! `in_spoon + in_bowl + spilled + eaten` is the sum of the masses of all food bodies, which
//! equals `initial` because food is never created or destroyed (a bite's food is marked eaten);
//! `eaten` is the sum of the bites' masses; a bowl cleared by spilling is never a success.

use lava_config::SuccessThresholds;
use serde::Serialize;

/// One bite: the food in the spoon when it reached the bite-transfer pose.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Bite {
    /// Simulated time the spoon reached the transfer pose, s.
    pub time: f64,
    /// Food mass in the spoon, kg.
    pub mass: f64,
    /// Whole chunks eaten.
    pub chunks: usize,
}

/// A snapshot of the measurements.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Tally {
    /// Simulated time since the world was built, s.
    pub time: f64,
    /// Food mass at the start, kg.
    pub initial: f64,
    /// Food mass in the spoon now, kg.
    pub in_spoon: f64,
    /// Food mass left in the bowl now, kg.
    pub in_bowl: f64,
    /// Food mass spilled now (neither in the spoon, nor in the bowl, nor eaten), kg.
    pub spilled: f64,
    /// Food mass eaten (the sum of the bites), kg.
    pub eaten: f64,
    /// Chunks in the world.
    pub chunks: usize,
    /// Chunks that lost at least one joint.
    pub chunks_broken: usize,
    /// Chunks eaten.
    pub chunks_eaten: usize,
    /// Bites taken, in order.
    pub bites: Vec<Bite>,
    /// Lifts out of the bowl (attempts).
    pub attempts: usize,
    /// Times a person turned the bowl (`sim rotate bowl`).
    pub interventions: usize,
    /// Whether the bowl is empty: food left in the bowl and the spoon at most
    /// `measure.cleared_fraction` of the initial food. Empty is not cleared: a bowl tipped onto
    /// the table is empty and a failure ([`Tally::outcome`]).
    pub bowl_empty: bool,
}

/// A bowl's outcome, as the paper defines it (thresholds: [`SuccessThresholds`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Outcome {
    /// Cleared by bites, no spillage (beyond `spill_tolerance` of the food), no breakage.
    Success,
    /// Cleared, with some spillage or breakage.
    Partial,
    /// Not cleared, or cleared by spilling.
    Failure,
}

impl Outcome {
    /// The lower-case name (`success`, `partial`, `failure`).
    pub fn name(self) -> &'static str {
        match self {
            Outcome::Success => "success",
            Outcome::Partial => "partial",
            Outcome::Failure => "failure",
        }
    }
}

impl Tally {
    /// Spilled fraction of the initial food.
    pub fn spill_fraction(&self) -> f64 {
        self.spilled / self.initial.max(1e-12)
    }

    /// Eaten fraction of the initial food.
    pub fn eaten_fraction(&self) -> f64 {
        self.eaten / self.initial.max(1e-12)
    }

    /// The outcome now (a bowl that is not empty yet is a failure; cleared means success or
    /// partial: emptied by bites, with at most `partial_spill_max` spilled).
    pub fn outcome(&self, t: &SuccessThresholds) -> Outcome {
        let spill = self.spill_fraction();
        if !self.bowl_empty || spill > t.partial_spill_max {
            Outcome::Failure
        } else if spill <= t.spill_tolerance && self.chunks_broken <= t.max_broken {
            Outcome::Success
        } else {
            Outcome::Partial
        }
    }
}

/// Detects lifts: the tip goes below the rim inside the bowl, then rises `lift_height` above.
#[derive(Debug, Clone, Default)]
pub struct LiftTracker {
    dipped: bool,
}

impl LiftTracker {
    /// Feeds one tip position (bowl frame); true when a lift ends at this step.
    pub fn update(
        &mut self,
        tip_in_bowl: [f64; 3],
        rim_radius: f64,
        depth: f64,
        lift: f64,
    ) -> bool {
        let [x, y, z] = tip_in_bowl;
        let inside = (x * x + y * y).sqrt() <= rim_radius;
        if inside && z < depth {
            self.dipped = true;
            false
        } else if self.dipped && z > depth + lift {
            self.dipped = false;
            true
        } else {
            false
        }
    }
}
