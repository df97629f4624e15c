//! The food: each kind's bodies, their materials, and the chunks (instances) they form.
//!
//! Owns [`FoodBody`], [`FoodShape`], [`Chunk`] and [`spawn`]. Invariants: every food body is
//! dynamic, has a collider of positive mass, and appears exactly once in the returned list;
//! a chunk's cells are listed in its `bodies` and its joints in `joints`; cells of one chunk
//! do not collide with each other.

use crate::scene::bowl::BowlBody;
use crate::scene::convert::to_pose;
use crate::scene::error::SceneError;
use crate::scene::placement;
use lava_config::world::FoodConfig;
use lava_config::FoodKind;
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rapier3d::prelude::{
    CoefficientCombineRule, ColliderBuilder, FixedJointBuilder, Group, ImpulseJointHandle,
    InteractionGroups, InteractionTestMode, PhysicsWorld, RigidBodyBuilder, RigidBodyHandle,
    Vector,
};

/// The shape of one food body, for rendering (in the body's frame).
#[derive(Debug, Clone, PartialEq)]
pub enum FoodShape {
    /// A sphere.
    Ball {
        /// Radius, m.
        radius: f64,
    },
    /// A box.
    Cuboid {
        /// Half extents, m.
        half: [f64; 3],
    },
    /// A convex hull: its triangles (vertex triples), m.
    Hull {
        /// Triangles.
        triangles: Vec<[[f64; 3]; 3]>,
    },
}

/// One dynamic food body.
#[derive(Debug, Clone)]
pub struct FoodBody {
    /// The rapier body.
    pub handle: RigidBodyHandle,
    /// Mass, kg.
    pub mass: f64,
    /// Rendering shape.
    pub shape: FoodShape,
    /// The chunk it belongs to (index into the world's chunks), if any.
    pub chunk: Option<usize>,
    /// What it is (soup with tofu has water bodies and tofu bodies).
    pub kind: FoodKind,
    /// Taken as a bite at the transfer pose: disabled in the physics, drawn nowhere.
    pub eaten: bool,
}

/// A chunk: one instance for ground truth and breakage.
#[derive(Debug, Clone)]
pub struct Chunk {
    /// Tofu or fruit (or jelly cube).
    pub kind: FoodKind,
    /// Indices into the food list of its cells.
    pub bodies: Vec<usize>,
    /// Its joints still present.
    pub joints: Vec<ImpulseJointHandle>,
    /// Whether a joint has broken.
    pub broken: bool,
    /// Eaten as a whole (its joints are no longer watched).
    pub eaten: bool,
    /// Largest force seen on any of its joints, N.
    pub peak_force: f64,
}

struct Material {
    density: f32,
    friction: f32,
    damping: f32,
}

fn material(kind: FoodKind) -> Material {
    match kind {
        FoodKind::Cereal => Material {
            density: 450.0,
            friction: 0.8,
            damping: 0.1,
        },
        FoodKind::Water | FoodKind::SoupTofu => Material {
            density: 1000.0,
            friction: 0.0,
            damping: 0.05,
        },
        FoodKind::Yogurt => Material {
            density: 1050.0,
            friction: 1.5,
            damping: 6.0,
        },
        FoodKind::Jelly => Material {
            density: 1050.0,
            friction: 0.15,
            damping: 0.3,
        },
        FoodKind::Tofu => Material {
            density: 1050.0,
            friction: 0.5,
            damping: 0.2,
        },
        FoodKind::Fruit => Material {
            density: 850.0,
            friction: 0.4,
            damping: 0.02,
        },
    }
}

/// Everything spawned.
#[derive(Debug, Default)]
pub struct Spawned {
    /// Food bodies.
    pub bodies: Vec<FoodBody>,
    /// Chunks.
    pub chunks: Vec<Chunk>,
}

struct Spawner<'a> {
    world: &'a mut PhysicsWorld,
    bowl: &'a BowlBody,
    out: Spawned,
}

impl Spawner<'_> {
    fn body(
        &mut self,
        at: &Isometry3<f64>,
        collider: ColliderBuilder,
        shape: FoodShape,
        kind: FoodKind,
        chunk: Option<usize>,
    ) -> (usize, RigidBodyHandle) {
        let m = material(kind);
        let pose = self.bowl.pose * at;
        let (handle, coll) = self.world.insert(
            RigidBodyBuilder::dynamic()
                .pose(to_pose(&pose))
                .linear_damping(m.damping)
                .angular_damping(m.damping.max(0.05))
                // A frictionless sphere's spin touches nothing; left free it never stops, and a
                // spinning droplet never sleeps (see `rest`).
                .locked_axes(if m.friction == 0.0 {
                    rapier3d::prelude::LockedAxes::ROTATION_LOCKED
                } else {
                    rapier3d::prelude::LockedAxes::empty()
                }),
            collider
                .density(m.density)
                .friction(m.friction)
                // rapier averages two colliders' friction by default: a frictionless droplet
                // had 0.25 against the bowl and 0.2 against the spoon, and a bed of them never
                // flowed back into a scoop's crater or down the curved floor. Frictionless
                // food takes the smaller coefficient, 0, against everything.
                .friction_combine_rule(if m.friction == 0.0 {
                    CoefficientCombineRule::Min
                } else {
                    CoefficientCombineRule::Average
                })
                .restitution(0.0),
        );
        if let Some(rb) = self.world.bodies.get_mut(handle) {
            *rb.activation_mut() = crate::scene::tolerances::food_activation();
        }
        let mass = self.world.colliders[coll].mass() as f64;
        self.out.bodies.push(FoodBody {
            handle,
            mass,
            shape,
            chunk,
            kind,
            eaten: false,
        });
        (self.out.bodies.len() - 1, handle)
    }

    fn particles(&mut self, kind: FoodKind, positions: &[[f64; 3]], radius: f64) {
        for p in positions {
            let at = Isometry3::translation(p[0], p[1], p[2]);
            self.body(
                &at,
                ColliderBuilder::ball(radius as f32),
                FoodShape::Ball { radius },
                kind,
                None,
            );
        }
    }

    /// A single-body chunk (jelly cube, fruit piece).
    fn solid_chunk(
        &mut self,
        kind: FoodKind,
        at: &Isometry3<f64>,
        collider: ColliderBuilder,
        shape: FoodShape,
    ) {
        let id = self.out.chunks.len();
        let (index, _) = self.body(at, collider, shape, kind, Some(id));
        self.out.chunks.push(Chunk {
            kind,
            bodies: vec![index],
            joints: Vec::new(),
            broken: false,
            eaten: false,
            peak_force: 0.0,
        });
    }

    /// A tofu chunk of 2x2x2 cells joined by fixed joints, resting on the floor at `centre`.
    fn tofu(&mut self, centre: [f64; 2], size: f64, yaw: f64, z0: f64) {
        let id = self.out.chunks.len();
        let cell = size / 2.0;
        let h = cell / 2.0;
        // Each chunk has its own collision group bit pattern: its cells ignore each other.
        let bit = Group::from_bits_truncate(1 << (1 + id % 30));
        let groups = InteractionGroups::new(bit, Group::ALL ^ bit, InteractionTestMode::And);
        let rot = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw);
        let mut cells = [[[(0usize, RigidBodyHandle::invalid()); 2]; 2]; 2];
        for (i, plane) in cells.iter_mut().enumerate() {
            for (j, row) in plane.iter_mut().enumerate() {
                for (k, slot) in row.iter_mut().enumerate() {
                    let local = Vector3::new(
                        (i as f64 - 0.5) * cell,
                        (j as f64 - 0.5) * cell,
                        (k as f64 - 0.5) * cell,
                    );
                    let p = Vector3::new(centre[0], centre[1], z0 + cell) + rot * local;
                    let at = Isometry3::from_parts(Translation3::from(p), rot);
                    *slot = self.body(
                        &at,
                        ColliderBuilder::cuboid(h as f32, h as f32, h as f32)
                            .collision_groups(groups),
                        FoodShape::Cuboid { half: [h; 3] },
                        FoodKind::Tofu,
                        Some(id),
                    );
                }
            }
        }
        let mut joints = Vec::new();
        let c = cell as f32;
        for i in 0..2 {
            for j in 0..2 {
                for k in 0..2 {
                    let a = cells[i][j][k].1;
                    let mut link = |b: RigidBodyHandle, offset: Vector| {
                        let joint = FixedJointBuilder::new()
                            .local_anchor1(offset * 0.5)
                            .local_anchor2(-offset * 0.5);
                        joints.push(self.world.insert_impulse_joint(a, b, joint));
                    };
                    if i == 0 {
                        link(cells[1][j][k].1, Vector::new(c, 0.0, 0.0));
                    }
                    if j == 0 {
                        link(cells[i][1][k].1, Vector::new(0.0, c, 0.0));
                    }
                    if k == 0 {
                        link(cells[i][j][1].1, Vector::new(0.0, 0.0, c));
                    }
                }
            }
        }
        let bodies = cells.iter().flatten().flatten().map(|c| c.0).collect();
        self.out.chunks.push(Chunk {
            kind: FoodKind::Tofu,
            bodies,
            joints,
            broken: false,
            eaten: false,
            peak_force: 0.0,
        });
    }
}

/// Seeded irregular convex points of a fruit piece of about `size`.
fn fruit_points(size: f64, rng: &mut ChaCha8Rng) -> Vec<[f64; 3]> {
    let (ax, ay, az) = (
        size * rng.gen_range(0.45..0.6),
        size * rng.gen_range(0.4..0.55),
        size * rng.gen_range(0.35..0.5),
    );
    (0..14)
        .map(|_| {
            let u: f64 = rng.gen_range(-1.0..1.0);
            let phi: f64 = rng.gen_range(0.0..std::f64::consts::TAU);
            let s = (1.0 - u * u).sqrt();
            let k = rng.gen_range(0.8..1.0);
            [ax * s * phi.cos() * k, ay * s * phi.sin() * k, az * u * k]
        })
        .collect()
}

/// Spawns the configured food into the bowl.
pub fn spawn(
    world: &mut PhysicsWorld,
    bowl: &BowlBody,
    food: &FoodConfig,
) -> Result<Spawned, SceneError> {
    let mut rng = ChaCha8Rng::seed_from_u64(food.seed);
    let mut s = Spawner {
        world,
        bowl,
        out: Spawned::default(),
    };
    let r = food.particle_radius;
    match food.kind {
        FoodKind::Cereal | FoodKind::Water | FoodKind::Yogurt => {
            let pts = placement::fill(&bowl.cfg, food.depth, r, &[], 0.0, &mut rng);
            s.particles(food.kind, &pts, r);
        }
        FoodKind::Jelly => {
            let edge = (food.chunk_size * 0.4).max(0.008);
            let pts = placement::fill(&bowl.cfg, food.depth, edge * 0.75, &[], 0.0, &mut rng);
            for p in pts {
                let yaw = rng.gen_range(-0.3..0.3);
                let at = Isometry3::from_parts(
                    Translation3::new(p[0], p[1], p[2]),
                    UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw),
                );
                let h = edge / 2.0;
                s.solid_chunk(
                    FoodKind::Jelly,
                    &at,
                    ColliderBuilder::cuboid(h as f32, h as f32, h as f32),
                    FoodShape::Cuboid { half: [h; 3] },
                );
            }
        }
        FoodKind::Tofu | FoodKind::SoupTofu => {
            let centres = placement::chunks(
                &bowl.cfg,
                food.chunks,
                food.chunk_size,
                &food.chunk_positions,
                &mut rng,
            )?;
            for c in &centres {
                let yaw = rng.gen_range(-0.4..0.4);
                s.tofu(*c, food.chunk_size, yaw, 0.0005);
            }
            if food.kind == FoodKind::SoupTofu {
                let keep: Vec<[f64; 3]> = centres
                    .iter()
                    .map(|c| [c[0], c[1], food.chunk_size * 0.75])
                    .collect();
                let pts = placement::fill(
                    &bowl.cfg,
                    food.depth,
                    r,
                    &keep,
                    food.chunk_size + r,
                    &mut rng,
                );
                s.particles(FoodKind::Water, &pts, r);
            }
        }
        FoodKind::Fruit => {
            let centres = placement::chunks(
                &bowl.cfg,
                food.chunks,
                food.chunk_size,
                &food.chunk_positions,
                &mut rng,
            )?;
            for (i, c) in centres.iter().enumerate() {
                let pts = fruit_points(food.chunk_size, &mut rng);
                let glam: Vec<Vector> = pts
                    .iter()
                    .map(|p| Vector::new(p[0] as f32, p[1] as f32, p[2] as f32))
                    .collect();
                let collider =
                    ColliderBuilder::convex_hull(&glam).ok_or(SceneError::DegenerateHull(i))?;
                let triangles = hull_triangles(&collider);
                let lowest = pts.iter().map(|p| p[2]).fold(f64::INFINITY, f64::min);
                let at = Isometry3::translation(c[0], c[1], -lowest + 0.001);
                s.solid_chunk(
                    FoodKind::Fruit,
                    &at,
                    collider,
                    FoodShape::Hull { triangles },
                );
            }
        }
    }
    Ok(s.out)
}

/// The triangles of a convex-hull collider, for rendering.
fn hull_triangles(collider: &ColliderBuilder) -> Vec<[[f64; 3]; 3]> {
    let Some(poly) = collider.shape.as_convex_polyhedron() else {
        return Vec::new();
    };
    let (vertices, indices) = poly.to_trimesh();
    let p = |i: u32| {
        let v = vertices[i as usize];
        [v.x as f64, v.y as f64, v.z as f64]
    };
    indices
        .iter()
        .map(|t| [p(t[0]), p(t[1]), p(t[2])])
        .collect()
}

/// The base-frame centre of a food body.
pub fn centre(world: &PhysicsWorld, body: &FoodBody) -> Point3<f64> {
    let t = world.bodies[body.handle].translation();
    Point3::new(t.x as f64, t.y as f64, t.z as f64)
}
