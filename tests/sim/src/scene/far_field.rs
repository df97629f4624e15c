//! [`FarField`]: food at rest far from the spoon is held still (a fixed body) while the spoon
//! works in the bowl, so that a stroke pays for the contacts it stirs rather than for the
//! whole bed (off unless `[physics] far_field_radius` is set).
//!
//! rapier wakes a sleeping island whole: the spoon touching one grain of a 430-grain bed
//! wakes every grain and every contact between them for the whole stroke and lift, and those
//! steps are most of an evaluation's wall time (the contact solver about 64 % of it). Here a
//! food body is *held* (made fixed, at rest where it lies) when it has been slower than
//! [`HOLD_SPEED`] for [`HOLD_AFTER`] and the spoon's dish is more than `radius` away, and
//! *released* (dynamic again, awake) when
//! * the dish comes within [`RELEASE_FRACTION`] of `radius`,
//! * a free body moving faster than [`PUSH_SPEED`] touches it (a push travels through the
//!   bed as far as it moves food, not further),
//! * or the dish leaves the bowl (above the rim by [`HIGH_MARGIN`]), the turn of the bowl or
//!   a dataset's scoop-out: between strokes the bed is whole again and settles (and sleeps)
//!   as before.
//!
//! Invariants: only loose bodies and single-body chunks (a jelly cube, a fruit) are ever held,
//! never a cell of a jointed chunk (a held cell would load its joints); eaten bodies are never
//! touched; with `radius` 0 nothing is ever held and the world steps exactly as without it.
//! The state advances every [`CHECK_EVERY`] steps, deterministically (food order, contact
//! order as rapier gives it).

use crate::scene::bowl::BowlBody;
use crate::scene::food::{self, Chunk, FoodBody};
use crate::scene::spoon::{Spoon, PLATE};
use nalgebra::Point3;
use rapier3d::prelude::{PhysicsWorld, RigidBodyHandle, RigidBodyType};
use std::collections::HashMap;

/// Steps between two updates.
pub const CHECK_EVERY: u64 = 5;
/// A body slower than this counts as at rest, m/s.
pub const HOLD_SPEED: f64 = 0.01;
/// ... once it stayed at rest this long, s.
pub const HOLD_AFTER: f64 = 0.1;
/// A free body faster than this releases the held bodies it touches, m/s.
pub const PUSH_SPEED: f64 = 0.02;
/// Held bodies within this fraction of the radius of the dish are released.
pub const RELEASE_FRACTION: f64 = 0.75;
/// The dish counts as out of the bowl this far above the rim, m.
pub const HIGH_MARGIN: f64 = 0.02;

/// One food body's hold state.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Hold {
    /// Never held (a jointed chunk's cell).
    Never,
    /// Dynamic, at rest this long, s.
    Free(f64),
    /// Fixed where it lies.
    Held,
}

/// The far-field hold of a bowl world's food.
#[derive(Debug, Clone)]
pub struct FarField {
    radius: f64,
    holds: Vec<Hold>,
    index: HashMap<RigidBodyHandle, usize>,
    held: usize,
}

impl FarField {
    /// The hold for `food` (with its `chunks`) at `radius` (m; 0: off).
    pub fn new(radius: f64, food: &[FoodBody], chunks: &[Chunk]) -> FarField {
        let holds = food
            .iter()
            .map(|b| match b.chunk.and_then(|c| chunks.get(c)) {
                Some(c) if c.bodies.len() > 1 => Hold::Never,
                _ => Hold::Free(0.0),
            })
            .collect();
        let index = food
            .iter()
            .enumerate()
            .map(|(i, b)| (b.handle, i))
            .collect();
        FarField {
            radius,
            holds,
            index,
            held: 0,
        }
    }

    /// Whether it holds anything ever.
    pub fn enabled(&self) -> bool {
        self.radius > 0.0
    }

    /// Bodies held now.
    pub fn held(&self) -> usize {
        self.held
    }

    /// Updates the holds before step `step` (every [`CHECK_EVERY`] steps) of `dt` seconds.
    pub fn update(
        &mut self,
        step: u64,
        dt: f64,
        physics: &mut PhysicsWorld,
        food: &[FoodBody],
        spoon: &Spoon,
        bowl: &BowlBody,
    ) {
        if !self.enabled() || !step.is_multiple_of(CHECK_EVERY) {
            return;
        }
        if dish_out_of_bowl(spoon, bowl) {
            self.release_all(physics, food);
            return;
        }
        self.release_pushed(physics, food);
        let elapsed = dt * CHECK_EVERY as f64;
        for (i, body) in food.iter().enumerate() {
            let Some(hold) = self.holds.get(i).copied() else {
                continue;
            };
            if body.eaten || hold == Hold::Never {
                continue;
            }
            let distance = dish_distance(spoon, &food::centre(physics, body));
            let rb = &physics.bodies[body.handle];
            let next = match hold {
                Hold::Held if distance < RELEASE_FRACTION * self.radius => None,
                Hold::Held => Some(Hold::Held),
                Hold::Free(rest) => {
                    let rest = if rb.is_sleeping() {
                        HOLD_AFTER
                    } else if f64::from(rb.linvel().length()) < HOLD_SPEED {
                        rest + elapsed
                    } else {
                        0.0
                    };
                    if rest >= HOLD_AFTER && distance > self.radius {
                        Some(Hold::Held)
                    } else {
                        Some(Hold::Free(rest))
                    }
                }
                Hold::Never => Some(Hold::Never),
            };
            match next {
                Some(Hold::Held) if hold != Hold::Held => self.hold(i, physics, body),
                None => self.release(i, physics, body),
                Some(h) => self.holds[i] = h,
            }
        }
    }

    /// Releases every held body (the bed is whole again, awake, and settles).
    pub fn release_all(&mut self, physics: &mut PhysicsWorld, food: &[FoodBody]) {
        if self.held == 0 {
            return;
        }
        for (i, body) in food.iter().enumerate() {
            if self.holds.get(i) == Some(&Hold::Held) {
                self.release(i, physics, body);
            }
        }
    }

    /// Releases the held bodies a free body moving faster than [`PUSH_SPEED`] touches.
    fn release_pushed(&mut self, physics: &mut PhysicsWorld, food: &[FoodBody]) {
        if self.held == 0 {
            return;
        }
        let mut pushed = Vec::new();
        for pair in physics.contact_pairs() {
            if !pair.has_any_active_contact() {
                continue;
            }
            let body = |c| physics.colliders.get(c).and_then(|c| c.parent());
            let (Some(a), Some(b)) = (body(pair.collider1), body(pair.collider2)) else {
                continue;
            };
            for (held, other) in [(a, b), (b, a)] {
                let Some(&i) = self.index.get(&held) else {
                    continue;
                };
                if self.holds.get(i) != Some(&Hold::Held) {
                    continue;
                }
                let o = &physics.bodies[other];
                if o.is_dynamic() && f64::from(o.linvel().length()) > PUSH_SPEED {
                    pushed.push(i);
                }
            }
        }
        for i in pushed {
            if let Some(body) = food.get(i) {
                if self.holds.get(i) == Some(&Hold::Held) {
                    self.release(i, physics, body);
                }
            }
        }
    }

    fn hold(&mut self, i: usize, physics: &mut PhysicsWorld, body: &FoodBody) {
        physics.bodies[body.handle].set_body_type(RigidBodyType::Fixed, false);
        self.holds[i] = Hold::Held;
        self.held += 1;
    }

    fn release(&mut self, i: usize, physics: &mut PhysicsWorld, body: &FoodBody) {
        physics.bodies[body.handle].set_body_type(RigidBodyType::Dynamic, true);
        self.holds[i] = Hold::Free(0.0);
        self.held = self.held.saturating_sub(1);
    }
}

/// The distance from `p` (base frame) to the box around the spoon's dish, m.
pub fn dish_distance(spoon: &Spoon, p: &Point3<f64>) -> f64 {
    let t = spoon.pose.inverse_transform_point(p);
    let c = &spoon.cfg;
    let clamped = Point3::new(
        t.x.clamp(-PLATE, c.dish_rim),
        t.y.clamp(-c.dish_width / 2.0, c.dish_width / 2.0),
        t.z.clamp(-c.dish_length, 0.0),
    );
    (t - clamped).norm()
}

/// Whether the dish (its tip and its back) is above the bowl's rim by [`HIGH_MARGIN`].
fn dish_out_of_bowl(spoon: &Spoon, bowl: &BowlBody) -> bool {
    let back = spoon.pose * Point3::new(0.0, 0.0, -spoon.cfg.dish_length);
    let tip = Point3::from(spoon.pose.translation.vector);
    let rim = bowl.cfg.depth + HIGH_MARGIN;
    [tip, back].iter().all(|p| bowl.to_bowl(p).z > rim)
}
