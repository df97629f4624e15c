//! Configuration of the simulated bowl world (`config/world*.toml`): the food in the bowl, the
//! physics step, the measurement thresholds and the camera's appearance ranges. The bowl, the
//! spoon and the camera's geometry are the workcell's ([`crate::workcell`]): a world is
//! validated *in* a workcell ([`WorldFile::validate_in`], [`load_world`]).
//!
//! Every field has a default (4 cm of cereal). Checked invariants: the fill depth is positive
//! and not deeper than the bowl; the food kind is one of [`FoodKind`]; the chunks fit on the
//! bowl's floor in one layer; every length is positive and bounded.

use crate::camera::{AppearanceRaw, CameraConfig};
use crate::check::{in_range, int_in_range};
use crate::error::FieldError;
use crate::load::Validate;
use crate::workcell::WorkcellConfig;
pub use crate::workcell::{BowlConfig, SpoonConfig};
use serde::Deserialize;

/// The food kinds the paper tests.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum FoodKind {
    /// Granular cereal: many small rough spheres.
    Cereal,
    /// Liquid water: small frictionless spheres.
    Water,
    /// Semi-solid yogurt: small sticky (high friction, damped) spheres.
    Yogurt,
    /// Jelly: diced soft cubes, filled to a depth.
    Jelly,
    /// Tofu chunks: cubes of rigid cells held by breakable joints.
    Tofu,
    /// Fruit chunks: rigid irregular convex pieces that roll.
    Fruit,
    /// Soup (water particles) with tofu chunks in it.
    SoupTofu,
}

impl FoodKind {
    /// Every kind, in a fixed order.
    pub const ALL: [FoodKind; 7] = [
        FoodKind::Cereal,
        FoodKind::Water,
        FoodKind::Yogurt,
        FoodKind::Jelly,
        FoodKind::Tofu,
        FoodKind::Fruit,
        FoodKind::SoupTofu,
    ];

    /// The name used in configuration files and labels.
    pub fn name(self) -> &'static str {
        match self {
            FoodKind::Cereal => "cereal",
            FoodKind::Water => "water",
            FoodKind::Yogurt => "yogurt",
            FoodKind::Jelly => "jelly",
            FoodKind::Tofu => "tofu",
            FoodKind::Fruit => "fruit",
            FoodKind::SoupTofu => "soup_tofu",
        }
    }

    /// Parses a configuration name.
    pub fn parse(name: &str) -> Option<FoodKind> {
        FoodKind::ALL.into_iter().find(|k| k.name() == name)
    }

    /// Whether the kind is filled to a depth (particles or diced cubes).
    pub fn has_depth(self) -> bool {
        !matches!(self, FoodKind::Tofu | FoodKind::Fruit)
    }

    /// Whether the kind has chunks (tofu or fruit pieces).
    pub fn has_chunks(self) -> bool {
        matches!(self, FoodKind::Tofu | FoodKind::Fruit | FoodKind::SoupTofu)
    }

    /// The paper's high-level primitive for this food: wide for chunks and jelly, deep for
    /// granular, liquid and semi-solid food.
    pub fn primitive(self) -> PrimitiveClass {
        match self {
            FoodKind::Cereal | FoodKind::Water | FoodKind::Yogurt => PrimitiveClass::Deep,
            _ => PrimitiveClass::Wide,
        }
    }
}

/// ScoopNet's classes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum PrimitiveClass {
    /// Wall-guided scooping / align (chunks, jelly).
    Wide,
    /// Direct scooping at a depth (granular, liquid, semi-solid).
    Deep,
}

impl PrimitiveClass {
    /// The label name.
    pub fn name(self) -> &'static str {
        match self {
            PrimitiveClass::Wide => "wide",
            PrimitiveClass::Deep => "deep",
        }
    }
}

/// The file as written.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct WorldFile {
    /// `[food]`.
    pub food: FoodRaw,
    /// `[physics]`.
    pub physics: PhysicsRaw,
    /// `[measure]`.
    pub measure: MeasureRaw,
    /// `[success]`.
    pub success: SuccessRaw,
    /// `[camera]`: the appearance ranges (the geometry is the workcell's).
    pub camera: AppearanceRaw,
}

/// `[success]` as written: the thresholds of a bowl's outcome (see [`SuccessThresholds`]).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SuccessRaw {
    /// Spillage up to this fraction of the food still counts as none. At 1 %: two to four
    /// grains or droplets of a 4 or 5.5 cm fill, but less than one of a 2 cm fill (one grain
    /// or droplet there is about 1.02 %), where any spill makes a bowl partial.
    pub spill_tolerance: f64,
    /// A cleared bowl with more spillage than this fraction is a failure, not a partial success.
    pub partial_spill_max: f64,
    /// Broken chunks a success may have.
    pub max_broken: i64,
}

impl Default for SuccessRaw {
    fn default() -> Self {
        SuccessRaw {
            spill_tolerance: 0.01,
            partial_spill_max: 0.25,
            max_broken: 0,
        }
    }
}

/// The checked outcome thresholds. The paper: success is "the successful scooping of food
/// items from a bowl without spillage and breakage and successful long-horizon food acquisition
/// by clearing the bowl"; "instances where some spillage occurs are considered partial
/// success". Here, with the bowl *cleared* when the food left in it (and in the spoon) is at
/// most `measure.cleared_fraction` of the initial food:
/// * success: cleared, spilled at most `spill_tolerance`, at most `max_broken` chunks broken;
/// * partial: cleared, spilled at most `partial_spill_max` (or more chunks broken);
/// * failure: not cleared within the budget, or cleared by spilling more than
///   `partial_spill_max` (spilled food never counts as cleared by bites).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SuccessThresholds {
    /// Spillage that counts as none, fraction of the food.
    pub spill_tolerance: f64,
    /// Most spillage of a partial success, fraction of the food.
    pub partial_spill_max: f64,
    /// Most broken chunks of a success.
    pub max_broken: usize,
}

impl SuccessRaw {
    fn validate(&self) -> Result<SuccessThresholds, FieldError> {
        let tol = in_range("success.spill_tolerance", self.spill_tolerance, 0.0, 1.0)?;
        Ok(SuccessThresholds {
            spill_tolerance: tol,
            partial_spill_max: in_range(
                "success.partial_spill_max",
                self.partial_spill_max,
                tol,
                1.0,
            )?,
            max_broken: int_in_range("success.max_broken", self.max_broken, 0, 100)? as usize,
        })
    }
}

/// `[food]` as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FoodRaw {
    /// One of `cereal`, `water`, `yogurt`, `jelly`, `tofu`, `fruit`, `soup_tofu`.
    pub kind: String,
    /// Fill depth above the inner bottom for kinds filled to a depth, m (the paper: 0.02,
    /// 0.04, 0.055).
    pub depth: f64,
    /// Number of chunks (tofu, fruit, soup_tofu).
    pub chunks: i64,
    /// Edge of a chunk, m.
    pub chunk_size: f64,
    /// Radius of one particle of granular, liquid or semi-solid food, m.
    pub particle_radius: f64,
    /// Force on one joint of a tofu chunk that breaks it, N.
    pub break_force: f64,
    /// Seed of the food's placement (jitter, chunk positions, fruit shapes).
    pub seed: u64,
    /// Optional explicit chunk centres in the bowl frame (x, y), m; otherwise seeded.
    pub chunk_positions: Vec<[f64; 2]>,
}

impl Default for FoodRaw {
    fn default() -> Self {
        FoodRaw {
            kind: "cereal".to_owned(),
            depth: 0.04,
            chunks: 4,
            chunk_size: 0.025,
            particle_radius: 0.006,
            break_force: 4.0,
            seed: 1,
            chunk_positions: Vec::new(),
        }
    }
}

/// `[physics]` as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PhysicsRaw {
    /// Physics step, s (one controller period by default).
    pub dt: f64,
    /// Solver iterations per step.
    pub solver_iterations: i64,
}

impl Default for PhysicsRaw {
    fn default() -> Self {
        PhysicsRaw {
            dt: 0.002,
            solver_iterations: 4,
        }
    }
}

/// `[measure]` as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MeasureRaw {
    /// The bowl counts as cleared when at most this fraction of the initial food is in it.
    pub cleared_fraction: f64,
    /// A lift (one attempt) ends when the spoon tip is this far above the rim, m.
    pub lift_height: f64,
    /// A bite is taken when the spoon tip comes this close to its position at the workcell's
    /// bite-transfer pose, m: what the spoon holds then is eaten and leaves the world.
    pub transfer_radius: f64,
}

impl Default for MeasureRaw {
    fn default() -> Self {
        MeasureRaw {
            cleared_fraction: 0.05,
            lift_height: 0.05,
            transfer_radius: 0.03,
        }
    }
}

/// The checked food.
#[derive(Debug, Clone, PartialEq)]
pub struct FoodConfig {
    /// The kind.
    pub kind: FoodKind,
    /// Fill depth, m (0 for kinds without depth).
    pub depth: f64,
    /// Number of chunks (0 for kinds without chunks).
    pub chunks: usize,
    /// Chunk edge, m.
    pub chunk_size: f64,
    /// Particle radius, m.
    pub particle_radius: f64,
    /// Joint breaking force, N.
    pub break_force: f64,
    /// Placement seed.
    pub seed: u64,
    /// Explicit chunk centres in the bowl frame, or empty.
    pub chunk_positions: Vec<[f64; 2]>,
}

/// The checked world.
#[derive(Debug, Clone, PartialEq)]
pub struct WorldConfig {
    /// The bowl.
    pub bowl: BowlConfig,
    /// The food.
    pub food: FoodConfig,
    /// The spoon.
    pub spoon: SpoonConfig,
    /// Physics step, s.
    pub dt: f64,
    /// Solver iterations.
    pub solver_iterations: usize,
    /// Cleared threshold (fraction of the initial food).
    pub cleared_fraction: f64,
    /// Lift height above the rim, m.
    pub lift_height: f64,
    /// The spoon tip's position at the bite-transfer pose (the workcell's), base frame, m.
    pub transfer_tip: [f64; 3],
    /// How close the tip comes to its transfer position for a bite, m.
    pub transfer_radius: f64,
    /// The outcome thresholds.
    pub success: SuccessThresholds,
    /// The wrist camera.
    pub camera: CameraConfig,
}

impl Default for WorldConfig {
    fn default() -> Self {
        // The defaults are within every bound (tested).
        match WorldFile::default().validate() {
            Ok(c) => c,
            Err(e) => unreachable!("default world config invalid: {e:?}"),
        }
    }
}

fn positive_fail(field: &str, value: String, limit: String) -> FieldError {
    FieldError {
        field: field.to_owned(),
        value,
        limit,
    }
}

/// Where chunks of edge `chunk_size` may be centred on the bowl's floor, one layer: a square
/// grid of pitch 1.5 chunk edges inside the floor less half a chunk, in the bowl frame (x, y).
/// The validation's capacity and the simulator's placement both use it.
pub fn chunk_slots(bowl: &BowlConfig, chunk_size: f64) -> Vec<[f64; 2]> {
    let pitch = chunk_size * 1.5;
    let usable = bowl.floor_radius - 0.5 * chunk_size;
    let mut slots = Vec::new();
    if usable <= 0.0 {
        return slots;
    }
    let k = (usable / pitch).floor() as i64;
    for i in -k..=k {
        for j in -k..=k {
            let (x, y) = (i as f64 * pitch, j as f64 * pitch);
            if x * x + y * y <= usable * usable {
                slots.push([x, y]);
            }
        }
    }
    slots
}

fn food(f: FoodRaw, bowl: &BowlConfig) -> Result<FoodConfig, FieldError> {
    let kind = FoodKind::parse(&f.kind).ok_or_else(|| {
        positive_fail(
            "food.kind",
            format!("{:?}", f.kind),
            format!("one of {}", FoodKind::ALL.map(FoodKind::name).join(", ")),
        )
    })?;
    let particle_radius = in_range("food.particle_radius", f.particle_radius, 0.001, 0.01)?;
    let chunk_size = in_range("food.chunk_size", f.chunk_size, 0.008, 0.05)?;
    let break_force = in_range("food.break_force", f.break_force, 0.01, 1000.0)?;
    let depth = if kind.has_depth() {
        if f.depth > bowl.depth {
            return Err(positive_fail(
                "food.depth",
                f.depth.to_string(),
                format!("at most the bowl's depth, bowl.depth = {}", bowl.depth),
            ));
        }
        in_range("food.depth", f.depth, 2.0 * particle_radius, bowl.depth)?
    } else {
        0.0
    };
    let chunks = if kind.has_chunks() {
        int_in_range("food.chunks", f.chunks, 0, 64)? as usize
    } else {
        in_range("food.chunks", f.chunks as f64, 0.0, 64.0)?;
        0
    };
    let capacity = chunk_slots(bowl, chunk_size).len();
    if chunks > capacity {
        return Err(positive_fail(
            "food.chunks",
            chunks.to_string(),
            format!(
                "at most {capacity} chunks of food.chunk_size = {chunk_size} fit on the floor of the bowl"
            ),
        ));
    }
    if !f.chunk_positions.is_empty() && f.chunk_positions.len() != chunks {
        return Err(positive_fail(
            "food.chunk_positions",
            format!("{} positions", f.chunk_positions.len()),
            format!("none, or one per chunk (food.chunks = {chunks})"),
        ));
    }
    for (i, p) in f.chunk_positions.iter().enumerate() {
        let r = (p[0] * p[0] + p[1] * p[1]).sqrt();
        let usable = bowl.floor_radius - 0.5 * chunk_size;
        in_range(
            &format!("food.chunk_positions[{i}]"),
            r,
            0.0,
            usable.max(0.0),
        )?;
    }
    Ok(FoodConfig {
        kind,
        depth,
        chunks,
        chunk_size,
        particle_radius,
        break_force,
        seed: f.seed,
        chunk_positions: f.chunk_positions,
    })
}

impl WorldFile {
    /// Checks every bound, with the bowl, spoon and camera geometry of `workcell`.
    pub fn validate_in(self, workcell: &WorkcellConfig) -> Result<WorldConfig, FieldError> {
        let bowl = workcell.bowl;
        let food = food(self.food, &bowl)?;
        Ok(WorldConfig {
            bowl,
            food,
            spoon: workcell.spoon,
            dt: in_range("physics.dt", self.physics.dt, 0.0005, 0.01)?,
            solver_iterations: int_in_range(
                "physics.solver_iterations",
                self.physics.solver_iterations,
                1,
                32,
            )? as usize,
            cleared_fraction: in_range(
                "measure.cleared_fraction",
                self.measure.cleared_fraction,
                0.0,
                1.0,
            )?,
            lift_height: in_range("measure.lift_height", self.measure.lift_height, 0.0, 0.5)?,
            transfer_tip: workcell.transfer.tip,
            transfer_radius: in_range(
                "measure.transfer_radius",
                self.measure.transfer_radius,
                0.005,
                0.2,
            )?,
            success: self.success.validate()?,
            camera: self.camera.validate(&workcell.camera)?,
        })
    }
}

impl Validate for WorldFile {
    type Checked = WorldConfig;

    /// With the default workcell.
    fn validate(self) -> Result<WorldConfig, FieldError> {
        self.validate_in(&WorkcellConfig::default())
    }
}

/// Loads a world file (or the defaults when `None`) with `workcell`'s geometry.
pub fn load_world(
    file: Option<&std::path::Path>,
    workcell: &WorkcellConfig,
) -> Result<WorldConfig, crate::ConfigError> {
    let raw = match file {
        Some(path) => crate::load::read_raw::<WorldFile>(path)?,
        None => WorldFile::default(),
    };
    let name = file.unwrap_or(std::path::Path::new("(default world)"));
    raw.validate_in(workcell).map_err(|e| e.in_file(name))
}
