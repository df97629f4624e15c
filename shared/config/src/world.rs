//! Configuration of the simulated bowl world (`config/world*.toml`): the bowl, the food in it,
//! the spoon, the physics step and the measurement thresholds. The wrist camera has its own
//! section ([`crate::camera`]).
//!
//! Every field has a default (a 15 cm bowl, 6 cm deep, at `lava-bc`'s default bowl pose, with
//! 4 cm of cereal). Checked invariants: the bowl's floor is narrower than its rim; the fill
//! depth is positive and not deeper than the bowl; the food kind is one of [`FoodKind`]; the
//! chunks fit on the bowl's floor in one layer; every length is positive and bounded.

use crate::camera::{CameraConfig, CameraRaw};
use crate::check::{in_range, int_in_range};
use crate::error::FieldError;
use crate::load::Validate;
use serde::Deserialize;
use std::f64::consts::PI;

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
    /// `[bowl]`.
    pub bowl: BowlRaw,
    /// `[food]`.
    pub food: FoodRaw,
    /// `[spoon]`.
    pub spoon: SpoonRaw,
    /// `[physics]`.
    pub physics: PhysicsRaw,
    /// `[measure]`.
    pub measure: MeasureRaw,
    /// `[camera]`.
    pub camera: CameraRaw,
}

/// `[bowl]` as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct BowlRaw {
    /// Inner diameter at the rim, m.
    pub diameter: f64,
    /// Inner diameter of the flat floor, m.
    pub floor_diameter: f64,
    /// Inner depth (rim above the inner bottom), m.
    pub depth: f64,
    /// Wall thickness, m.
    pub wall: f64,
    /// Pose of the inner bottom centre in the robot base frame: x, y, z (m), yaw (rad).
    pub pose: [f64; 4],
}

impl Default for BowlRaw {
    fn default() -> Self {
        BowlRaw {
            diameter: 0.15,
            floor_diameter: 0.11,
            depth: 0.06,
            wall: 0.005,
            pose: [-0.49, -0.13, 0.05, 0.0],
        }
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

/// `[spoon]` as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SpoonRaw {
    /// Spoon length from the flange to the tip, m (the paper: 0.10).
    pub length: f64,
    /// Length of the spoon's dish along the spoon, m.
    pub dish_length: f64,
    /// Width of the dish, m.
    pub dish_width: f64,
    /// Height of the dish's rim, m.
    pub dish_rim: f64,
}

impl Default for SpoonRaw {
    fn default() -> Self {
        SpoonRaw {
            length: 0.10,
            dish_length: 0.05,
            dish_width: 0.035,
            dish_rim: 0.012,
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
    /// A lift ends (and its bite is taken) when the spoon tip is this far above the rim, m.
    pub lift_height: f64,
}

impl Default for MeasureRaw {
    fn default() -> Self {
        MeasureRaw {
            cleared_fraction: 0.05,
            lift_height: 0.05,
        }
    }
}

/// The checked bowl.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BowlConfig {
    /// Inner rim radius, m.
    pub rim_radius: f64,
    /// Inner floor radius, m.
    pub floor_radius: f64,
    /// Inner depth, m.
    pub depth: f64,
    /// Wall thickness, m.
    pub wall: f64,
    /// Base-frame x, y, z of the inner bottom centre (m) and yaw (rad).
    pub pose: [f64; 4],
}

impl BowlConfig {
    /// Inner radius at height `z` above the inner bottom (linear flare).
    pub fn radius_at(&self, z: f64) -> f64 {
        let s = (z / self.depth).clamp(0.0, 1.0);
        self.floor_radius + (self.rim_radius - self.floor_radius) * s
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

/// The checked spoon.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpoonConfig {
    /// Flange to tip, m.
    pub length: f64,
    /// Dish length, m.
    pub dish_length: f64,
    /// Dish width, m.
    pub dish_width: f64,
    /// Dish rim height, m.
    pub dish_rim: f64,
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

fn bowl(b: BowlRaw) -> Result<BowlConfig, FieldError> {
    let diameter = in_range("bowl.diameter", b.diameter, 0.05, 0.40)?;
    let floor = in_range("bowl.floor_diameter", b.floor_diameter, 0.02, diameter)?;
    let depth = in_range("bowl.depth", b.depth, 0.01, 0.20)?;
    let wall = in_range("bowl.wall", b.wall, 0.002, 0.03)?;
    for (i, (v, lim)) in b.pose.iter().zip([2.0, 2.0, 2.0, 2.0 * PI]).enumerate() {
        in_range(&format!("bowl.pose[{i}]"), *v, -lim, lim)?;
    }
    Ok(BowlConfig {
        rim_radius: diameter / 2.0,
        floor_radius: floor / 2.0,
        depth,
        wall,
        pose: b.pose,
    })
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

impl Validate for WorldFile {
    type Checked = WorldConfig;

    fn validate(self) -> Result<WorldConfig, FieldError> {
        let bowl = bowl(self.bowl)?;
        let food = food(self.food, &bowl)?;
        let s = self.spoon;
        let spoon = SpoonConfig {
            length: in_range("spoon.length", s.length, 0.03, 0.30)?,
            dish_length: in_range("spoon.dish_length", s.dish_length, 0.01, 0.10)?,
            dish_width: in_range("spoon.dish_width", s.dish_width, 0.01, 0.08)?,
            dish_rim: in_range("spoon.dish_rim", s.dish_rim, 0.0, 0.03)?,
        };
        Ok(WorldConfig {
            bowl,
            food,
            spoon,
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
            camera: self.camera.validate()?,
        })
    }
}
