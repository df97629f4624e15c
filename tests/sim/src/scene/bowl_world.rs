//! [`BowlWorld`]: the physics state of the bowl, the food and the spoon, stepped at a fixed
//! period.
//!
//! Invariants: one call of [`BowlWorld::step`] advances the world by exactly `physics.dt`;
//! the spoon is posed before the step (from joints or a tip pose); broken joints are removed
//! right after the step that broke them; the food list never changes length: a bite's food is
//! marked eaten and disabled in the physics, never removed, so spoon + bowl + spilled + eaten
//! is always the initial mass and each body is eaten at most once.

use crate::scene::bowl::{bowl_pose, BowlBody};
use crate::scene::error::SceneError;
use crate::scene::food::{self, Chunk, FoodBody};
use crate::scene::spoon::{Spoon, STUCK_MARGIN};
use crate::scene::tally::{Bite, LiftTracker, Tally};
use crate::scene::tolerances;
use lava_config::WorldConfig;
use lava_kinematics::Ur5e;
use nalgebra::{Isometry3, Point3};
use rapier3d::prelude::{PhysicsWorld, Vector};

/// The bowl world.
pub struct BowlWorld {
    cfg: WorldConfig,
    physics: PhysicsWorld,
    bowl: BowlBody,
    spoon: Spoon,
    food: Vec<FoodBody>,
    chunks: Vec<Chunk>,
    initial: f64,
    steps: u64,
    lift: LiftTracker,
    lifts: usize,
    interventions: usize,
    bites: Vec<Bite>,
    tool: Ur5e,
    transfer_tip: Point3<f64>,
    at_transfer: bool,
}

impl std::fmt::Debug for BowlWorld {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("BowlWorld")
            .field("physics", &PhysicsWorldDebug(&self.physics))
            .field("food", &self.food.len())
            .field("chunks", &self.chunks.len())
            .field("steps", &self.steps)
            .finish()
    }
}

impl std::fmt::Debug for PhysicsWorldDebug<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "PhysicsWorld({} bodies)", self.0.bodies.len())
    }
}

/// Debug view of the physics world (rapier's is not `Debug`).
struct PhysicsWorldDebug<'a>(&'a PhysicsWorld);

impl BowlWorld {
    /// Builds the world with the bowl at its configured pose.
    pub fn new(cfg: &WorldConfig) -> Result<BowlWorld, SceneError> {
        BowlWorld::with_bowl_offset(cfg, [0.0, 0.0])
    }

    /// Builds the world with the bowl moved by `offset` (x, y, m) in the base frame.
    pub fn with_bowl_offset(cfg: &WorldConfig, offset: [f64; 2]) -> Result<BowlWorld, SceneError> {
        let mut physics = PhysicsWorld::new();
        physics.gravity = Vector::new(0.0, 0.0, -9.81);
        physics.integration_parameters =
            tolerances::integration_parameters(cfg.dt, cfg.solver_iterations);
        let bowl = BowlBody::insert(
            &mut physics,
            &cfg.bowl,
            bowl_pose(&cfg.bowl, offset),
            cfg.bowl.floor_sag,
        );
        let spawned = food::spawn(&mut physics, &bowl, &cfg.food)?;
        // The spoon starts well above the bowl, tip down.
        let park = bowl.pose
            * Isometry3::from_parts(
                nalgebra::Translation3::new(0.0, 0.0, cfg.bowl.depth + 0.25),
                nalgebra::UnitQuaternion::from_axis_angle(
                    &nalgebra::Vector3::x_axis(),
                    std::f64::consts::PI,
                ),
            );
        let spoon = Spoon::insert(&mut physics, &cfg.spoon, park);
        let initial = spawned.bodies.iter().map(|b| b.mass).sum();
        let tool = Ur5e::with_tool_length(cfg.spoon.length);
        let transfer_tip = Point3::from(cfg.transfer_tip);
        Ok(BowlWorld {
            tool,
            transfer_tip,
            at_transfer: false,
            lifts: 0,
            interventions: 0,
            cfg: cfg.clone(),
            physics,
            bowl,
            spoon,
            food: spawned.bodies,
            chunks: spawned.chunks,
            initial,
            steps: 0,
            lift: LiftTracker::default(),
            bites: Vec::new(),
        })
    }

    /// The configuration.
    pub fn config(&self) -> &WorldConfig {
        &self.cfg
    }

    /// Simulated time, s.
    pub fn time(&self) -> f64 {
        self.steps as f64 * self.cfg.dt
    }

    /// Steps taken.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// The bowl.
    pub fn bowl(&self) -> &BowlBody {
        &self.bowl
    }

    /// The spoon.
    pub fn spoon(&self) -> &Spoon {
        &self.spoon
    }

    /// The food bodies.
    pub fn food(&self) -> &[FoodBody] {
        &self.food
    }

    /// The chunks.
    pub fn chunks(&self) -> &[Chunk] {
        &self.chunks
    }

    /// The base-frame pose of a food body.
    pub fn food_pose(&self, body: &FoodBody) -> Isometry3<f64> {
        crate::scene::convert::to_iso(self.physics.bodies[body.handle].position())
    }

    /// The base-frame centre of a food body.
    pub fn food_centre(&self, body: &FoodBody) -> Point3<f64> {
        food::centre(&self.physics, body)
    }

    /// The spoon tip pose for the arm's joints.
    pub fn tip_pose(&self, q: &[f64; 6]) -> Isometry3<f64> {
        self.tool.tool_pose(q)
    }

    /// Poses the spoon from the arm's joints for the next step.
    pub fn set_joints(&mut self, q: &[f64; 6]) {
        let pose = self.tool.tool_pose(q);
        self.spoon.pose_next(&mut self.physics, pose);
    }

    /// Poses the spoon's tip (base frame) for the next step.
    pub fn set_tip_pose(&mut self, pose: Isometry3<f64>) {
        self.spoon.pose_next(&mut self.physics, pose);
    }

    /// Puts the spoon's tip at `pose` at once.
    pub fn teleport_tip(&mut self, pose: Isometry3<f64>) {
        self.spoon.teleport(&mut self.physics, pose);
    }

    /// Advances the world by one period.
    pub fn step(&mut self) {
        self.physics.step();
        self.steps += 1;
        self.break_joints();
        let tip = self
            .bowl
            .to_bowl(&Point3::from(self.spoon.pose.translation.vector));
        let b = &self.cfg.bowl;
        if self.lift.update(
            [tip.x, tip.y, tip.z],
            b.rim_radius,
            b.depth,
            self.cfg.lift_height,
        ) {
            self.lifts += 1;
        }
        self.watch_transfer();
    }

    /// The spoon tip's position at the bite-transfer pose (base frame).
    pub fn transfer_tip(&self) -> Point3<f64> {
        self.transfer_tip
    }

    /// Takes a bite when the tip arrives within `transfer_radius` of the transfer position;
    /// the next bite needs the tip to leave twice that radius first.
    fn watch_transfer(&mut self) {
        let tip = Point3::from(self.spoon.pose.translation.vector);
        let d = (tip - self.transfer_tip).norm();
        if d > 2.0 * self.cfg.transfer_radius {
            self.at_transfer = false;
        } else if !self.at_transfer && d <= self.cfg.transfer_radius {
            self.at_transfer = true;
            self.take_bite();
        }
    }

    /// The person takes what the spoon holds: loose food whose centre is in the dish, and
    /// every chunk with at least half of its cells there (a chunk is eaten whole). The food
    /// is marked eaten and disabled; a bite with nothing in the spoon is not recorded.
    pub fn take_bite(&mut self) {
        let held: Vec<bool> = self
            .food
            .iter()
            .map(|b| !b.eaten && self.spoon_holds(b))
            .collect();
        let mut eat: Vec<usize> = (0..self.food.len())
            .filter(|&i| held[i] && self.food[i].chunk.is_none())
            .collect();
        let mut chunks = 0;
        for chunk in self.chunks.iter_mut().filter(|c| !c.eaten) {
            let n = chunk.bodies.iter().filter(|&&b| held[b]).count();
            if n > 0 && 2 * n >= chunk.bodies.len() {
                chunk.eaten = true;
                eat.extend(chunk.bodies.iter().copied());
                chunks += 1;
            }
        }
        if eat.is_empty() {
            return;
        }
        let mut mass = 0.0;
        for i in eat {
            let body = &mut self.food[i];
            mass += body.mass;
            body.eaten = true;
            let rb = &mut self.physics.bodies[body.handle];
            rb.set_linvel(rapier3d::math::Vector::ZERO, false);
            rb.set_angvel(rapier3d::math::Vector::ZERO, false);
            rb.set_enabled(false);
        }
        self.bites.push(Bite {
            time: self.time(),
            mass,
            chunks,
        });
    }

    /// Takes loose food out of the bowl as a scoop would, for a dataset's part-eaten bowl:
    /// every loose body (no chunk) whose centre is within `radius` (m) of the bowl-frame
    /// vertical line through `(x, y)` and above `floor_z` (m, bowl frame) is marked eaten and
    /// disabled, as a bite's food is, but no bite is recorded (so the tally's `eaten` no longer
    /// sums the missing food: datasets only, never a meal). Sleeping food around the hole is
    /// not woken: it keeps the crater, as a bed the spoon has left does. Returns how many.
    pub fn scoop_out(&mut self, x: f64, y: f64, radius: f64, floor_z: f64) -> usize {
        let take: Vec<usize> = (0..self.food.len())
            .filter(|&i| {
                let b = &self.food[i];
                let p = self.bowl.to_bowl(&self.food_centre(b));
                !b.eaten && b.chunk.is_none() && p.z > floor_z && (p.x - x).hypot(p.y - y) <= radius
            })
            .collect();
        for &i in &take {
            let body = &mut self.food[i];
            body.eaten = true;
            let rb = &mut self.physics.bodies[body.handle];
            rb.set_linvel(rapier3d::math::Vector::ZERO, false);
            rb.set_angvel(rapier3d::math::Vector::ZERO, false);
            rb.set_enabled(false);
        }
        take.len()
    }

    /// Times a person turned the bowl ([`BowlWorld::rotate_contents`]).
    pub fn interventions(&self) -> usize {
        self.interventions
    }

    /// A person turns the bowl by `angle` (rad) about its vertical axis: the food in the bowl
    /// turns with it, at rest. Counted as an intervention.
    pub fn rotate_contents(&mut self, angle: f64) {
        self.interventions += 1;
        let turn = self.bowl.pose
            * Isometry3::rotation(nalgebra::Vector3::z() * angle)
            * self.bowl.pose.inverse();
        let in_bowl: Vec<usize> = (0..self.food.len())
            .filter(|&i| self.region(&self.food[i]) == Region::Bowl)
            .collect();
        for i in in_bowl {
            let h = self.food[i].handle;
            let body = &mut self.physics.bodies[h];
            let pose = turn * crate::scene::convert::to_iso(body.position());
            body.set_position(crate::scene::convert::to_pose(&pose), true);
            body.set_linvel(rapier3d::math::Vector::ZERO, true);
            body.set_angvel(rapier3d::math::Vector::ZERO, true);
        }
    }

    /// Advances the world by `n` periods with the spoon where it is.
    pub fn settle(&mut self, n: usize) {
        let pose = self.spoon.pose;
        for _ in 0..n {
            self.set_tip_pose(pose);
            self.step();
        }
    }

    fn break_joints(&mut self) {
        let dt = self.physics.integration_parameters.dt;
        let limit = self.cfg.food.break_force as f32 * dt;
        for chunk in self.chunks.iter_mut().filter(|c| !c.eaten) {
            let before = chunk.joints.len();
            let physics = &mut self.physics;
            let peak = &mut chunk.peak_force;
            chunk.joints.retain(|h| {
                let Some(j) = physics.impulse_joints.get(*h) else {
                    return false;
                };
                let imp = j.impulses;
                let lin = (imp[0] * imp[0] + imp[1] * imp[1] + imp[2] * imp[2]).sqrt();
                *peak = peak.max((lin / dt) as f64);
                if lin > limit {
                    physics.remove_impulse_joint(*h);
                    false
                } else {
                    true
                }
            });
            if chunk.joints.len() < before {
                chunk.broken = true;
            }
        }
    }

    fn particle_scale(&self) -> f64 {
        4.0 * self.cfg.food.particle_radius
    }

    /// Whether the spoon holds `body` ([`Spoon::holds`]). Loose food: its centre in the dish
    /// up to two particle diameters above the rim. A chunk's cell or a jelly cube: up to two
    /// chunk edges above the rim (a chunk carried on top of another) and up to half a chunk
    /// edge beyond the dish's edges, tip and back, so that a chunk the kinematic dish has sunk
    /// into (its back rim between the chunk's cells: see the module doc of
    /// [`crate::scene::spoon`]) is carried by it, as it is, and eaten with the bite. Held to
    /// the stuck margin, such a chunk rode through the bite-transfer pose uneaten, 6 of its 8
    /// cells 3 to 7 mm behind the back rim, and back to the observation pose, where it counted
    /// as spilled: 18.75 % of a tofu-4 bowl, in each of the 3 bowls of `lava-eval run
    /// --policies lava --configs tofu-4 --bowls 3 --seed 20261239` before this rule.
    fn spoon_holds(&self, body: &FoodBody) -> bool {
        let p = self.food_centre(body);
        let loose = self.particle_scale();
        if body.chunk.is_some() {
            let size = self.cfg.food.chunk_size;
            self.spoon
                .holds_within(&p, loose.max(2.0 * size), STUCK_MARGIN.max(size / 2.0))
        } else {
            self.spoon.holds(&p, loose)
        }
    }

    /// Where a food body is now.
    pub fn region(&self, body: &FoodBody) -> Region {
        if body.eaten {
            return Region::Eaten;
        }
        let p = self.food_centre(body);
        if self.spoon_holds(body) {
            Region::Spoon
        } else if self.bowl.contains(&p) {
            Region::Bowl
        } else {
            Region::Spilled
        }
    }

    /// The measurements now.
    pub fn tally(&self) -> Tally {
        let (mut in_spoon, mut in_bowl, mut spilled, mut eaten) = (0.0, 0.0, 0.0, 0.0);
        for b in &self.food {
            match self.region(b) {
                Region::Spoon => in_spoon += b.mass,
                Region::Bowl => in_bowl += b.mass,
                Region::Spilled => spilled += b.mass,
                Region::Eaten => eaten += b.mass,
            }
        }
        Tally {
            time: self.time(),
            initial: self.initial,
            in_spoon,
            in_bowl,
            spilled,
            eaten,
            chunks: self.chunks.len(),
            chunks_broken: self.chunks.iter().filter(|c| c.broken).count(),
            chunks_eaten: self.chunks.iter().filter(|c| c.eaten).count(),
            bites: self.bites.clone(),
            attempts: self.lifts,
            interventions: self.interventions,
            bowl_empty: in_bowl + in_spoon <= self.cfg.cleared_fraction * self.initial,
        }
    }

    /// A fingerprint of the state: every food body's position, bit for bit (for determinism
    /// checks).
    pub fn fingerprint(&self) -> Vec<[u32; 3]> {
        self.food
            .iter()
            .map(|b| {
                let t = self.physics.bodies[b.handle].translation();
                [t.x.to_bits(), t.y.to_bits(), t.z.to_bits()]
            })
            .collect()
    }

    /// Lowest food centre in the bowl frame (m): below the floor means food tunnelled.
    pub fn lowest_food(&self) -> f64 {
        self.food
            .iter()
            .map(|b| self.bowl.to_bowl(&self.food_centre(b)).z)
            .fold(f64::INFINITY, f64::min)
    }

    /// The food level above the inner bottom (m): the 95th percentile of the tops of the
    /// food bodies in the bowl (0 when the bowl is empty).
    pub fn food_level(&self) -> f64 {
        let mut tops: Vec<f64> = self
            .food
            .iter()
            .filter(|b| self.region(b) == Region::Bowl)
            .map(|b| {
                let extent = match &b.shape {
                    crate::scene::FoodShape::Ball { radius } => *radius,
                    crate::scene::FoodShape::Cuboid { half } => half[2],
                    crate::scene::FoodShape::Hull { .. } => self.cfg.food.chunk_size * 0.4,
                };
                self.bowl.to_bowl(&self.food_centre(b)).z + extent
            })
            .collect();
        if tops.is_empty() {
            return 0.0;
        }
        tops.sort_by(f64::total_cmp);
        tops[((tops.len() - 1) as f64 * 0.95).round() as usize].max(0.0)
    }

    /// A short description of the physics world (bodies, joints).
    pub fn describe(&self) -> String {
        format!(
            "{:?}, {} food bodies, {} chunks, {} joints",
            PhysicsWorldDebug(&self.physics),
            self.food.len(),
            self.chunks.len(),
            self.physics.impulse_joints.len()
        )
    }
}

/// Where a piece of food is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Region {
    /// In the spoon's dish.
    Spoon,
    /// In the bowl.
    Bowl,
    /// Neither: on the table, dropped from the spoon, in the air outside the bowl.
    Spilled,
    /// Taken as a bite at the transfer pose.
    Eaten,
}
