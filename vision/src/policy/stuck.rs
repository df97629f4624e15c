//! Chunks LAVA has tried too often where they lie: the wide primitive's memory within a bowl.
//!
//! Owns [`StuckChunks`]. A wall-guided scoop that does not lift a chunk leaves it where it
//! was, and the mid level, seeing the same scene, asks for the same scoop again (measured on
//! the simulated fruit bowl of seed 20261221: a chunk in the floor's corner at the R1 wall,
//! 45 mm out, was scooped 120 times without moving while a chunk in R2 waited). After
//! [`STUCK_AFTER`] decisions in a row on a chunk within [`STUCK_RADIUS`] of one place, that
//! place is set aside for the bowl and the policy decides on the other chunks; a chunk that
//! moves away from a set-aside place counts again; [`StuckChunks::run`] counts the tries on a
//! place after it was set aside (the pipeline varies the stroke by it when no other chunk is
//! left: `decide::vary_stuck`). The paper does not say this.
//!
//! Invariants: at most [`MAX_STUCK`] places per bowl (the oldest is forgotten first); a scene
//! is never filtered to no chunk at all (then the whole scene is used, so the bowl is never
//! called done because of this memory); a new bowl forgets everything.

use super::scene::{Food, ObservedClass, Scene};
use glam::Vec2;

/// Decisions in a row on one place before it is set aside.
pub const STUCK_AFTER: u32 = 4;
/// A chunk within this of a place is at that place, m.
pub const STUCK_RADIUS: f32 = 0.008;
/// Places remembered per bowl.
pub const MAX_STUCK: usize = 8;

/// The places set aside this bowl and the current run of decisions on one place.
#[derive(Debug, Clone, Default)]
pub struct StuckChunks {
    set_aside: heapless::Vec<Vec2, MAX_STUCK>,
    last: Option<Vec2>,
    run: u32,
}

impl StuckChunks {
    /// Nothing set aside.
    pub fn new() -> StuckChunks {
        StuckChunks::default()
    }

    /// A new bowl: forgets every place.
    pub fn new_bowl(&mut self) {
        *self = StuckChunks::default();
    }

    /// The places set aside, oldest first.
    pub fn set_aside(&self) -> &[Vec2] {
        &self.set_aside
    }

    /// `scene` without the chunks at a set-aside place; `None` when nothing is left out or
    /// when every chunk would be (the whole scene is then the one to use).
    pub fn without_stuck(&self, scene: &Scene) -> Option<Scene> {
        let left_out = |f: &&Food| f.class == ObservedClass::Chunk && self.is_set_aside(f.centroid);
        let n_out = scene.food.iter().filter(left_out).count();
        let n_chunks = scene
            .food
            .iter()
            .filter(|f| f.class == ObservedClass::Chunk)
            .count();
        if n_out == 0 || n_out == n_chunks {
            return None;
        }
        Some(Scene {
            food: scene
                .food
                .iter()
                .filter(|f| !left_out(f))
                .copied()
                .collect(),
            ..scene.clone()
        })
    }

    /// Decisions in a row on the current place (counted again from 0 once it is set aside).
    pub fn run(&self) -> u32 {
        self.run
    }

    /// Whether a chunk at `at` (bowl frame) lies at a set-aside place.
    pub fn is_set_aside(&self, at: Vec2) -> bool {
        self.set_aside
            .iter()
            .any(|p| (at - *p).length() <= STUCK_RADIUS)
    }

    /// The policy decided on a chunk at `target` (bowl frame), or on no chunk (`None`).
    pub fn decided(&mut self, target: Option<Vec2>) {
        let Some(at) = target.filter(|t| t.is_finite()) else {
            self.last = None;
            self.run = 0;
            return;
        };
        let same = self.last.is_some_and(|l| (l - at).length() <= STUCK_RADIUS);
        self.run = if same { self.run + 1 } else { 1 };
        self.last = Some(at);
        if self.run >= STUCK_AFTER && !self.is_set_aside(at) {
            if self.set_aside.is_full() {
                self.set_aside.remove(0);
            }
            let _ = self.set_aside.push(at);
            self.last = None;
            self.run = 0;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::policy::scene::BowlEstimate;

    fn chunk(index: usize, x: f32, y: f32) -> Food {
        let centroid = Vec2::new(x, y);
        Food {
            index,
            class: ObservedClass::Chunk,
            centroid,
            delta: centroid.length(),
            extent: 0.01,
            area_px: 1000.0,
            outermost: centroid,
        }
    }

    fn scene(food: Vec<Food>) -> Scene {
        Scene {
            bowl: BowlEstimate {
                centre: Vec2::new(-0.49, -0.13),
                z: 0.05,
                yaw: 0.0,
                rim_radius: 0.08,
                inliers: 100,
            },
            food,
            floor_visible: Some(0.5),
            hidden: None,
        }
    }

    #[test]
    fn a_set_aside_chunk_is_left_out_but_never_the_last_one() {
        let mut s = StuckChunks::new();
        for _ in 0..STUCK_AFTER {
            s.decided(Some(Vec2::new(0.045, 0.0)));
        }
        let both = scene(vec![chunk(0, 0.046, 0.002), chunk(1, 0.0, 0.0)]);
        let others = s.without_stuck(&both).expect("the stuck chunk is left out");
        assert_eq!(others.food.len(), 1);
        assert_eq!(others.food[0].index, 1);
        let only = scene(vec![chunk(0, 0.046, 0.002)]);
        assert!(s.without_stuck(&only).is_none(), "the last chunk stays in");
        let moved = scene(vec![chunk(0, 0.03, 0.02), chunk(1, 0.0, 0.0)]);
        assert!(
            s.without_stuck(&moved).is_none(),
            "a chunk that moved counts again"
        );
    }

    #[test]
    fn a_place_is_set_aside_after_four_decisions_in_a_row_on_it() {
        let mut s = StuckChunks::new();
        for i in 0..3 {
            s.decided(Some(Vec2::new(0.045, 0.001 * i as f32)));
        }
        assert!(s.set_aside().is_empty());
        s.decided(Some(Vec2::new(0.044, 0.0)));
        assert_eq!(s.set_aside().len(), 1);
    }

    #[test]
    fn a_place_is_set_aside_once_and_the_tries_on_it_go_on_counting() {
        let mut s = StuckChunks::new();
        for _ in 0..2 * STUCK_AFTER {
            s.decided(Some(Vec2::new(0.045, 0.0)));
        }
        assert_eq!(s.set_aside().len(), 1);
        assert!(s.is_set_aside(Vec2::new(0.047, 0.001)));
        assert!(!s.is_set_aside(Vec2::new(0.03, 0.0)));
        assert_eq!(s.run(), STUCK_AFTER, "tries since it was set aside");
    }

    #[test]
    fn another_place_or_no_chunk_breaks_the_run() {
        let mut s = StuckChunks::new();
        for _ in 0..3 {
            s.decided(Some(Vec2::new(0.045, 0.0)));
        }
        s.decided(None);
        for _ in 0..3 {
            s.decided(Some(Vec2::new(0.045, 0.0)));
        }
        s.decided(Some(Vec2::new(0.0, 0.0)));
        assert!(s.set_aside().is_empty());
        s.new_bowl();
        assert!(s.set_aside().is_empty());
    }
}
