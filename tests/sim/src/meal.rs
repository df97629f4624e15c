//! Meals: the evaluation grid of the paper, 16 set-ups over the 7 foods, by name, and the
//! demo's short meal. `lava-sim serve --setup NAME`, the dashboard's `sim load NAME SEED` and
//! `lava-eval` build their bowls from here.
//!
//! Owns [`Setup`], [`all`] and [`Setup::world`]. Invariants: names are stable (they are the
//! rows of the results); the world of a set-up differs between bowls only by its seed
//! (placement of chunks and grains), never by policy.

use lava_config::{FoodKind, WorldConfig};

/// One set-up: a food, and its depth or chunk count.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Setup {
    /// The name (`cereal-2cm`, `tofu-4`, `fruit`, `soup-tofu`, ...).
    pub name: &'static str,
    /// The food.
    pub kind: FoodKind,
    /// Fill depth, m (0 for chunk foods).
    pub depth: f64,
    /// Chunks (0 for filled foods).
    pub chunks: usize,
}

impl Setup {
    /// The food family the paper groups results by.
    pub fn family(&self) -> &'static str {
        self.kind.name()
    }

    /// The world of one bowl of this set-up.
    pub fn world(&self, base: &WorldConfig, seed: u64) -> WorldConfig {
        let mut w = base.clone();
        w.food.kind = self.kind;
        w.food.depth = self.depth;
        w.food.chunks = self.chunks;
        w.food.chunk_positions = Vec::new();
        w.food.seed = seed;
        w
    }
}

const fn filled(name: &'static str, kind: FoodKind, depth: f64) -> Setup {
    Setup {
        name,
        kind,
        depth,
        chunks: 0,
    }
}

const fn chunks(name: &'static str, kind: FoodKind, chunks: usize, depth: f64) -> Setup {
    Setup {
        name,
        kind,
        depth,
        chunks,
    }
}

/// The 16 set-ups of the paper's grid.
pub const GRID: [Setup; 16] = [
    filled("cereal-2cm", FoodKind::Cereal, 0.02),
    filled("cereal-4cm", FoodKind::Cereal, 0.04),
    filled("cereal-5.5cm", FoodKind::Cereal, 0.055),
    filled("water-2cm", FoodKind::Water, 0.02),
    filled("water-4cm", FoodKind::Water, 0.04),
    filled("water-5.5cm", FoodKind::Water, 0.055),
    filled("yogurt-2cm", FoodKind::Yogurt, 0.02),
    filled("yogurt-4cm", FoodKind::Yogurt, 0.04),
    filled("yogurt-5.5cm", FoodKind::Yogurt, 0.055),
    filled("jelly-2cm", FoodKind::Jelly, 0.02),
    filled("jelly-4cm", FoodKind::Jelly, 0.04),
    filled("jelly-5.5cm", FoodKind::Jelly, 0.055),
    chunks("tofu-4", FoodKind::Tofu, 4, 0.0),
    chunks("tofu-5", FoodKind::Tofu, 5, 0.0),
    chunks("fruit", FoodKind::Fruit, 4, 0.0),
    chunks("soup-tofu", FoodKind::SoupTofu, 3, 0.03),
];

/// The demo's short meal.
pub const DEMO: Setup = chunks("tofu-3", FoodKind::Tofu, 3, 0.0);

/// Every set-up of the grid.
pub fn all() -> Vec<Setup> {
    GRID.to_vec()
}

/// A set-up by name (the grid's, or the demo's).
pub fn parse(name: &str) -> Option<Setup> {
    GRID.iter()
        .chain(std::iter::once(&DEMO))
        .find(|s| s.name == name)
        .copied()
}
