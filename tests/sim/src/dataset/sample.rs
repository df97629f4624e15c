//! One dataset sample: a seeded scene (food kind, amount, chunk positions, bowl offset),
//! settled, seen from a seeded observation pose under a seeded appearance.
//!
//! Owns [`Sample`] and [`make`]. Invariants: everything is drawn from `(seed, index)` alone;
//! the food kinds and depths follow the task (ScoopNet: every kind; TargetNet: chunk kinds and
//! jelly; DepthNet: the deep kinds (cereal, water, yogurt) at the paper's 0.02, 0.04 and 0.055 m,
//! of which [`DEPLETED_SHARE`] are part-eaten: a few scoops taken out of the top, craters left as
//! a meal leaves them, so that DepthNet sees the levels a meal passes through, not only the
//! served ones).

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

/// The share of DepthNet's samples that are part-eaten bowls.
pub const DEPLETED_SHARE: f64 = 0.6;

/// Physics steps that settle a part-eaten bowl after its scoops.
pub const DEPLETED_SETTLE_STEPS: usize = 250;

/// One rendered sample.
#[derive(Debug, Clone)]
pub struct Sample {
    /// The frame with its ground truth.
    pub frame: Frame,
    /// The configured fill depth, m (0 for chunk-only kinds).
    pub fill_depth: f64,
    /// A DepthNet bowl part-eaten before its picture ([`DEPLETED_SHARE`] of them).
    pub part_eaten: bool,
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
    let part_eaten = task == Task::DepthNet && rng.gen_bool(DEPLETED_SHARE);
    if part_eaten {
        deplete(&mut world, &mut rng);
    }
    let flange = cam.flange_looking_down(&Point3::new(x, y, z), height, yaw);
    Ok(Sample {
        frame: Frame::capture(&world, &cam, &flange, &look),
        fill_depth: cfg.food.depth,
        part_eaten,
    })
}

/// Eats a bowl part-way: one to ten spoon-sized scoops out of the top of the food, each
/// somewhere over the floor and 0.8 to 4 cm deep, then runs the world on (what moves settles;
/// the sleeping bed keeps its craters, as in a meal).
fn deplete(world: &mut BowlWorld, rng: &mut ChaCha8Rng) {
    let floor = world.config().bowl.floor_radius;
    for _ in 0..rng.gen_range(1..=10) {
        let r = floor * 0.8 * rng.gen::<f64>().sqrt();
        let a = rng.gen_range(-std::f64::consts::PI..std::f64::consts::PI);
        let cut = rng.gen_range(0.008..0.04);
        let width = rng.gen_range(0.015..0.04);
        let level = world.food_level();
        world.scoop_out(r * a.cos(), r * a.sin(), width, level - cut);
    }
    world.settle(DEPLETED_SETTLE_STEPS);
}
