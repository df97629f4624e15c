//! One dataset sample: a seeded scene (food kind, amount, chunk positions, bowl offset),
//! settled, seen from a seeded observation pose under a seeded appearance.
//!
//! Owns [`Sample`] and [`make`]. Invariants: everything is drawn from `(seed, index)` alone;
//! the food kinds and depths follow the task (ScoopNet: every kind; TargetNet: chunk kinds and
//! jelly; DepthNet: the deep kinds (cereal, water, yogurt) at the paper's 0.02, 0.04 and 0.055 m).

use crate::camera::{CameraModel, Frame, Randomisation};
use crate::dataset::Task;
use crate::scene::{BowlWorld, SceneError};
use lava_config::{FoodKind, WorldConfig};
use nalgebra::Point3;
use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The paper's fill depths, m.
pub const DEPTHS: [f64; 3] = [0.02, 0.04, 0.055];

/// Physics steps that settle a new scene before it is photographed.
pub const SETTLE_STEPS: usize = 100;

/// One rendered sample.
#[derive(Debug, Clone)]
pub struct Sample {
    /// The frame with its ground truth.
    pub frame: Frame,
    /// The configured fill depth, m (0 for chunk-only kinds).
    pub fill_depth: f64,
}

/// The seed of sample `index` of a dataset seeded `seed`.
pub fn sample_seed(seed: u64, index: u64) -> u64 {
    // SplitMix64 of the pair: well spread, independent of n.
    let mut z = seed ^ index.wrapping_mul(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Renders sample `index` of a `task` dataset seeded `seed` from the base configuration.
pub fn make(base: &WorldConfig, task: Task, seed: u64, index: u64) -> Result<Sample, SceneError> {
    let s = sample_seed(seed, index);
    let mut rng = ChaCha8Rng::seed_from_u64(s);
    let kinds: &[FoodKind] = match task {
        Task::ScoopNet => &FoodKind::ALL,
        Task::TargetNet => &[
            FoodKind::Tofu,
            FoodKind::Fruit,
            FoodKind::SoupTofu,
            FoodKind::Jelly,
        ],
        // DepthNet serves the deep primitive only (jelly is wide: TargetNet's).
        Task::DepthNet => &[FoodKind::Cereal, FoodKind::Water, FoodKind::Yogurt],
    };
    let mut cfg = base.clone();
    let kind = *kinds.choose(&mut rng).unwrap_or(&FoodKind::Cereal);
    cfg.food.kind = kind;
    cfg.food.seed = rng.gen();
    cfg.food.chunk_positions.clear();
    cfg.food.depth = if kind.has_depth() {
        let d = *DEPTHS.choose(&mut rng).unwrap_or(&0.04);
        // Soup must cover its tofu; jelly cubes fill to at most the bowl.
        d.min(cfg.bowl.depth)
    } else {
        0.0
    };
    cfg.food.chunks = if kind.has_chunks() {
        rng.gen_range(1..=5)
    } else {
        0
    };
    let look = Randomisation::draw(&cfg.camera, rng.gen());
    let mut world = BowlWorld::with_bowl_offset(&cfg, look.bowl_offset)?;
    world.settle(SETTLE_STEPS);
    let cam = CameraModel::new(&cfg.camera);
    // The observation pose: above the configured bowl position (the offset moves the bowl,
    // not the camera), a few centimetres of jitter in height and a small yaw.
    let [x, y, z, _] = cfg.bowl.pose;
    let height = rng.gen_range(0.28..0.36);
    let yaw = rng.gen_range(-0.3..0.3);
    let flange = cam.flange_looking_down(&Point3::new(x, y, z), height, yaw);
    Ok(Sample {
        frame: Frame::capture(&world, &cam, &flange, &look),
        fill_depth: cfg.food.depth,
    })
}
