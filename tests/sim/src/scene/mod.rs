//! The simulated bowl world: a bowl on a table in the robot's base frame, the food in it, and
//! the spoon that the simulated arm moves, on rapier3d rigid-body physics.
//!
//! Owns [`BowlWorld`] (the physics state), the food models ([`food`]), the spoon ([`spoon`]),
//! the measurements ([`tally`]) and the two clocks ([`driver`]: virtual clock for tests and
//! evaluation, a physics thread beside the RTDE server for real time).
//!
//! # Frames and invariants
//! * Everything is simulated in the robot base frame, z up, gravity -9.81 m/s^2 along -z.
//! * The bowl frame has its origin at the centre of the inner bottom, z up, yawed by the
//!   configured yaw (the same frame as `lava-bc`'s `BowlPose`). The table top is one wall
//!   thickness below the inner bottom.
//! * The spoon is a kinematic body. Its frame is the tip frame of the arm's tool
//!   (`flange * Translation(0, 0, spoon.length)`): z along the spoon from the flange to the
//!   tip, the dish's open side facing +x. Posed from the arm's joints it is set before every
//!   physics step ([`BowlWorld::set_joints`]), so whatever the controller streams is what
//!   scoops.
//! * Every piece of food is a dynamic rigid body with a fixed mass; food is never created or
//!   destroyed after the world is built, so the four regions of [`tally`] (spoon, bowl,
//!   spilled, eaten) partition the initial mass at every step. A bite's food is marked eaten
//!   and disabled in the physics (not drawn, not simulated), never deleted.
//! * Same configuration (seed included), same sequence of spoon poses: same state, bit for bit
//!   (rapier is deterministic on one machine; nothing here reads a clock or an unseeded RNG).
//!
//! # Food models
//! * cereal: rough spheres (friction 0.8), granular.
//! * water: small spheres with no friction and no restitution. We chose this over salva3d's
//!   SPH fluids: one solver and one time step for everything (spoon, bowl, tofu), exact mass
//!   bookkeeping per particle (a particle is in exactly one region), determinism, and a
//!   heaviest scene that runs faster than real time on one core. Salva3d couples to rapier
//!   0.36 only through an untried feature, adds a second solver whose pressure solve costs
//!   more than the contacts of a few hundred spheres, and its viscosity and surface tension
//!   matter little at the scale of one spoonful. A frictionless sphere bed flows, levels and
//!   pours out of a tilted spoon, which is what scooping and spilling need.
//! * yogurt: spheres with high friction and strong damping: it keeps a shape and flows slowly.
//! * jelly: diced soft cubes (low friction) filled to a depth.
//! * tofu: each chunk is 2x2x2 rigid cells joined by fixed joints; a joint whose force (impulse
//!   over the step) exceeds `food.break_force` is removed and the chunk counts as broken.
//! * fruit: rigid irregular convex hulls (seeded), low rolling resistance: they roll.
//! * soup with tofu: water particles to the depth around tofu chunks.
//!
//! # Measurements (see [`tally::Tally`])
//! * in the spoon: food whose centre is inside the spoon's dish box (dish footprint, up to
//!   two particle diameters above the rim; a chunk's cell or a jelly cube up to two chunk
//!   edges above it and half a chunk edge beyond the footprint: a chunk carried on another,
//!   or one the kinematic dish sank into, is carried);
//! * in the bowl: otherwise, food whose centre is inside the bowl's inner volume (radius of the
//!   wall at that height plus 3 mm, from the bottom to 5 cm above the rim);
//! * spilled: all other food (on the table, on the floor, in the air outside the bowl);
//! * an attempt: a lift: the tip was below the rim inside the bowl and then rose
//!   `measure.lift_height` above the rim;
//! * a bite: the food in the spoon when the tip arrives within `measure.transfer_radius` of
//!   its position at the workcell's bite-transfer pose: loose food in the dish and every chunk
//!   with at least half its cells there; it is counted (mass, chunks, time) and eaten: it
//!   leaves the world, so nothing is eaten twice;
//! * eaten: the sum of the bites; spilled food is never eaten and never counts as cleared;
//! * chunks broken: chunks that lost at least one joint;
//! * bowl cleared: food in the bowl and the spoon at most `measure.cleared_fraction` of the
//!   initial food; the outcome (success, partial, failure) is [`tally::Outcome`], with the
//!   thresholds of `[success]` in `config/world.toml`;
//! * time: simulated seconds since the world was built.
//!
//! # Performance
//! rapier's tolerances are set for millimetre food ([`tolerances`]): with its 1 m defaults
//! every grain paired with every other grain and a step grew with the square of the food.

pub mod bowl;
pub mod bowl_world;
pub mod commands;
pub mod convert;
pub mod driver;
pub mod error;
pub mod food;
pub mod placement;
pub mod script;
pub mod spoon;
pub mod tally;
pub mod tolerances;

pub use bowl_world::BowlWorld;
pub use driver::{RealtimeScene, SceneDriver};
pub use error::SceneError;
pub use food::{FoodBody, FoodShape};
pub use script::TipScript;
pub use tally::{Bite, Outcome, Tally};
