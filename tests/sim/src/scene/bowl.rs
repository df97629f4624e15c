//! The bowl and the table as fixed colliders, and the bowl's inner volume for measurements.
//!
//! Owns [`BowlBody`]. Invariants: the bowl's floor is a shallow cone of `SEGMENTS` slabs, its
//! centre the workcell's `[bowl] floor_sag` below its edge (a real bowl's curved bottom: loose
//! food left at the edge of the floor rolls back to the middle; `BowlConfig::floor_z`, the
//! same cone the controller plans the direct scoop over), over a flat disc at the cone's
//! lowest point, plus a ring of `SEGMENTS` slabs tilted outward along the wall's flare, each at
//! least `bowl.wall` thick so that food cannot tunnel through it in one step; the table is a
//! large slab whose top is the bowl's outer bottom.

use crate::scene::convert::to_pose;
use lava_config::world::BowlConfig;
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use rapier3d::prelude::{ColliderBuilder, PhysicsWorld, RigidBodyBuilder, RigidBodyHandle};

/// Wall slabs around the bowl.
pub const SEGMENTS: usize = 32;

/// The bowl in the physics world.
#[derive(Debug, Clone)]
pub struct BowlBody {
    /// Bowl shape.
    pub cfg: BowlConfig,
    /// `base_T_bowl`.
    pub pose: Isometry3<f64>,
    /// The fixed body holding the bowl's colliders.
    pub handle: RigidBodyHandle,
}

/// `base_T_bowl` of a bowl configuration moved by `offset` (x, y) in the base frame.
pub fn bowl_pose(cfg: &BowlConfig, offset: [f64; 2]) -> Isometry3<f64> {
    let [x, y, z, yaw] = cfg.pose;
    Isometry3::from_parts(
        Translation3::new(x + offset[0], y + offset[1], z),
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw),
    )
}

impl BowlBody {
    /// Inserts the table and the bowl at `pose`, its floor's centre `sag` below its edge.
    pub fn insert(
        world: &mut PhysicsWorld,
        cfg: &BowlConfig,
        pose: Isometry3<f64>,
        sag: f64,
    ) -> BowlBody {
        let w = cfg.wall;
        let table_top = pose * Point3::new(0.0, 0.0, -w);
        let table = Isometry3::translation(table_top.x, table_top.y, table_top.z - 0.02);
        world.insert(
            RigidBodyBuilder::fixed().pose(to_pose(&table)),
            ColliderBuilder::cuboid(0.6, 0.6, 0.02).friction(0.6),
        );
        let handle = world.insert_body(RigidBodyBuilder::fixed().pose(to_pose(&pose)));
        // Floor: a disc (parry cylinders are along y: turn it to z).
        let floor = Isometry3::from_parts(
            Translation3::new(0.0, 0.0, -w / 2.0 - sag),
            UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::FRAC_PI_2),
        );
        world.insert_collider(
            ColliderBuilder::cylinder((w / 2.0) as f32, (cfg.rim_radius + w) as f32)
                .position(to_pose(&floor))
                .friction(0.5),
            Some(handle),
        );
        if sag > 0.0 {
            // The curved bottom: a shallow cone of slabs from the floor's edge (z = 0) down to
            // `sag` at the centre; each slab covers its sector from the centre outward.
            let tilt = sag.atan2(cfg.floor_radius);
            let half_len = 0.5 * (cfg.floor_radius * cfg.floor_radius + sag * sag).sqrt();
            let half_width =
                cfg.floor_radius * (std::f64::consts::PI / SEGMENTS as f64).tan() * 1.1;
            for i in 0..SEGMENTS {
                let theta = i as f64 * std::f64::consts::TAU / SEGMENTS as f64;
                // Tilted about the tangent so that the slab rises outward.
                let rot = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), theta)
                    * UnitQuaternion::from_axis_angle(&Vector3::y_axis(), -tilt);
                let top_mid = Vector3::new(
                    0.5 * cfg.floor_radius * theta.cos(),
                    0.5 * cfg.floor_radius * theta.sin(),
                    -0.5 * sag,
                );
                let centre = top_mid - rot * Vector3::z() * (w / 2.0);
                world.insert_collider(
                    ColliderBuilder::cuboid(half_len as f32, half_width as f32, (w / 2.0) as f32)
                        .position(to_pose(&Isometry3::from_parts(
                            Translation3::from(centre),
                            rot,
                        )))
                        .friction(0.5),
                    Some(handle),
                );
            }
        }
        let flare = (cfg.rim_radius - cfg.floor_radius).atan2(cfg.depth);
        let slant = (cfg.depth * cfg.depth + (cfg.rim_radius - cfg.floor_radius).powi(2)).sqrt();
        let mid_r = 0.5 * (cfg.floor_radius + cfg.rim_radius);
        let half_chord =
            (cfg.rim_radius + w) * (std::f64::consts::PI / SEGMENTS as f64).tan() * 1.1;
        for i in 0..SEGMENTS {
            let theta = i as f64 * std::f64::consts::TAU / SEGMENTS as f64;
            let rot = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), theta)
                * UnitQuaternion::from_axis_angle(&Vector3::y_axis(), flare);
            // Slab centre: the wall's mid-slant point pushed out by half a wall thickness.
            let outward = rot * Vector3::x();
            let centre = Vector3::new(mid_r * theta.cos(), mid_r * theta.sin(), cfg.depth / 2.0)
                + outward * (w / 2.0);
            let slab = Isometry3::from_parts(Translation3::from(centre), rot);
            world.insert_collider(
                ColliderBuilder::cuboid(
                    (w / 2.0) as f32,
                    half_chord as f32,
                    (slant / 2.0 + w) as f32,
                )
                .position(to_pose(&slab))
                .friction(0.5),
                Some(handle),
            );
        }
        BowlBody {
            cfg: *cfg,
            pose,
            handle,
        }
    }

    /// Whether a base-frame point is inside the bowl's inner volume (see the module docs of
    /// [`crate::scene`]).
    pub fn contains(&self, p: &Point3<f64>) -> bool {
        let b = self.pose.inverse_transform_point(p);
        let r = (b.x * b.x + b.y * b.y).sqrt();
        let inner = r <= self.cfg.radius_at(b.z) + 0.003;
        // Food resting on the rim is still the bowl's, not the table's.
        let on_rim =
            b.z >= self.cfg.depth - 0.01 && r <= self.cfg.rim_radius + self.cfg.wall + 0.003;
        b.z >= -0.005 && b.z <= self.cfg.depth + 0.05 && (inner || on_rim)
    }

    /// A base-frame point in the bowl frame.
    pub fn to_bowl(&self, p: &Point3<f64>) -> Point3<f64> {
        self.pose.inverse_transform_point(p)
    }
}
