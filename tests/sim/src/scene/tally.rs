//! The measurements taken from the physical state (defined in the docs of [`crate::scene`]).
//!
//! Owns [`Tally`], [`Bite`] and [`LiftTracker`]. Invariants: `in_spoon + in_bowl + spilled`
//! is the sum of the masses of all food bodies, which equals `initial` because food is never
//! created or destroyed; `attempts == bites.len()`.

use serde::Serialize;

/// One bite: the food in the spoon when a lift ended.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Bite {
    /// Simulated time of the end of the lift, s.
    pub time: f64,
    /// Food mass in the spoon, kg.
    pub mass: f64,
    /// Chunks with at least one body in the spoon.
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
    /// Food mass spilled now (neither in the spoon nor in the bowl), kg.
    pub spilled: f64,
    /// Chunks in the world.
    pub chunks: usize,
    /// Chunks that lost at least one joint.
    pub chunks_broken: usize,
    /// Bites taken, in order.
    pub bites: Vec<Bite>,
    /// Lifts out of the bowl (attempts).
    pub attempts: usize,
    /// Whether the bowl is cleared (food left at most the configured fraction).
    pub cleared: bool,
}

impl Tally {
    /// Food eaten so far: the sum of the bites, kg.
    pub fn eaten(&self) -> f64 {
        self.bites.iter().map(|b| b.mass).sum()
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
