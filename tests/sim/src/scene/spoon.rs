//! The spoon: a kinematic body at the arm's tool tip.
//!
//! Owns [`Spoon`]. Invariants: the body's frame is the tip frame (`flange * (0, 0, length)`),
//! z along the spoon towards the tip, the dish's open side facing +x; the dish spans
//! `[-dish_length, 0]` along z and `[-dish_width / 2, dish_width / 2]` along y, its plate lies
//! just below x = 0 and its back and side rims rise to x = `dish_rim`; the tip is the plate's
//! bare edge; the handle runs from the dish back to the flange. The pose is only ever changed
//! through [`Spoon::pose_next`] (a kinematic target,
//! so the solver sees the spoon's velocity) or [`Spoon::teleport`].
//!
//! Only the dish collides with food; the handle is drawn (it is in [`Spoon::boxes`]) but has
//! no collider. A kinematic 3 mm plate coming down on a tofu chunk that the floor holds cannot
//! push it away: the solver lets it sink into the chunk until it lies between the chunk's
//! cells, and the stroke's lift then carries the chunk out of the bowl on the handle (25 % of
//! a tofu-4 bowl spilled that way, seed 20261224). A spoon's handle does no such thing; what it
//! does do (nudge a chunk behind the dish) is left out rather than modelled wrongly.
//!
//! Nothing rises from the tip. Until stop 26 a 4 mm lip did, "so that food slides in when the
//! tip leads"; it did the opposite to anything smaller than it: with the tip 4 mm over the
//! floor its face rose to 8 mm and met a 12 mm droplet or grain above its centre, and a stroke
//! pushed a one-layer bed ahead of it and past the dish's sides; the bare plate's edge, 4 mm
//! up, meets them 2 mm below it and they ride on (`cargo test -p lava-sim --test world_water`:
//! 11 droplets of one layer lifted against 3).
//! The lip was also what pressed tofu into the wall hard enough to break it (`world_tofu`:
//! scripted strokes broke 6 of 24 chunks with it, none without); fruit is lifted off the wall
//! as well without it (6 of 8, `world_scoop`).

use crate::scene::convert::to_pose;
use lava_config::world::SpoonConfig;
use nalgebra::{Isometry3, Point3};
use rapier3d::math::Vector;
use rapier3d::prelude::{ColliderBuilder, PhysicsWorld, RigidBodyBuilder, RigidBodyHandle};

/// Plate thickness, m.
const PLATE: f64 = 0.003;

/// How far outside the dish (below its floor, beyond its edges and tip) a food centre still
/// rides with the spoon, m (contact slop and a grain wedged at the rim).
pub const STUCK_MARGIN: f64 = 0.004;

/// The spoon in the physics world.
#[derive(Debug, Clone)]
pub struct Spoon {
    /// Its shape.
    pub cfg: SpoonConfig,
    /// The kinematic body.
    pub handle: RigidBodyHandle,
    /// The last commanded tip pose in the base frame.
    pub pose: Isometry3<f64>,
    /// The boxes of the spoon (centre, half extents) in the tip frame, for rendering.
    pub boxes: Vec<([f64; 3], [f64; 3])>,
}

impl Spoon {
    /// Inserts the spoon with its tip at `pose`.
    pub fn insert(world: &mut PhysicsWorld, cfg: &SpoonConfig, pose: Isometry3<f64>) -> Spoon {
        let handle = world.insert_body(
            RigidBodyBuilder::kinematic_position_based()
                .pose(to_pose(&pose))
                .ccd_enabled(true),
        );
        let (l, w, rim) = (cfg.dish_length, cfg.dish_width, cfg.dish_rim);
        let mut boxes = vec![
            // Plate.
            (
                [-PLATE / 2.0, 0.0, -l / 2.0],
                [PLATE / 2.0, w / 2.0, l / 2.0],
            ),
            // Back rim (towards the flange); the tip has none (see the module doc).
            ([rim / 2.0, 0.0, -l], [rim / 2.0, w / 2.0, 0.0015]),
        ];
        for side in [-1.0, 1.0] {
            boxes.push((
                [rim / 2.0, side * w / 2.0, -l / 2.0],
                [rim / 2.0, 0.0015, l / 2.0],
            ));
        }
        // The dish is what touches food: the handle is drawn, not collided (see the module
        // doc).
        for (c, h) in &boxes {
            world.insert_collider(
                ColliderBuilder::cuboid(h[0] as f32, h[1] as f32, h[2] as f32)
                    .translation(Vector::new(c[0] as f32, c[1] as f32, c[2] as f32))
                    .friction(0.4),
                Some(handle),
            );
        }
        let handle_len = (cfg.length - l).max(0.0);
        if handle_len > 0.0 {
            boxes.push((
                [-PLATE / 2.0, 0.0, -l - handle_len / 2.0],
                [PLATE / 2.0, 0.004, handle_len / 2.0],
            ));
        }
        boxes.shrink_to_fit();
        Spoon {
            cfg: *cfg,
            handle,
            pose,
            boxes,
        }
    }

    /// Sets the tip pose the spoon moves to during the next step.
    pub fn pose_next(&mut self, world: &mut PhysicsWorld, pose: Isometry3<f64>) {
        self.pose = pose;
        world.bodies[self.handle].set_next_kinematic_position(to_pose(&pose));
    }

    /// Puts the spoon at `pose` at once (no sweep through the food on the way).
    pub fn teleport(&mut self, world: &mut PhysicsWorld, pose: Isometry3<f64>) {
        self.pose = pose;
        let body = &mut world.bodies[self.handle];
        body.set_position(to_pose(&pose), true);
        body.set_next_kinematic_position(to_pose(&pose));
    }

    /// Whether a base-frame point is inside the dish's holding volume: the dish footprint up
    /// to `above` the rim (two particle diameters for loose food), grown by [`STUCK_MARGIN`]
    /// on the other sides so that food wedged against the dish's back, edge or tip (where the
    /// kinematic spoon pressed it) counts as carried by the spoon, as it is.
    pub fn holds(&self, p: &Point3<f64>, above: f64) -> bool {
        self.holds_within(p, above, STUCK_MARGIN)
    }

    /// [`Spoon::holds`] with the volume grown by `margin` (instead of [`STUCK_MARGIN`]) below
    /// the plate and beyond its edges, tip and back.
    pub fn holds_within(&self, p: &Point3<f64>, above: f64, margin: f64) -> bool {
        let t = self.pose.inverse_transform_point(p);
        let c = &self.cfg;
        t.x >= -margin
            && t.x <= c.dish_rim + above
            && t.y.abs() <= c.dish_width / 2.0 + margin
            && t.z >= -c.dish_length - margin
            && t.z <= margin
    }
}
