//! Scripted spoon motions in the bowl frame, for tests, benchmarks and dataset scenes.
//!
//! Owns [`TipScript`]: keyframes of the spoon tip (position in the bowl frame, travel heading,
//! tilt) linearly interpolated at the physics period. Invariants: keyframe times increase;
//! the tip orientation follows `lava-bc`'s spoon convention extended to a dish: at tilt 0 the
//! spoon lies horizontal along the heading with the dish open upwards (tip x = bowl z), a
//! positive tilt lowers the tip (a shovel), and `roll` turns the dish about the spoon's axis
//! (pi/2 pours it out sideways).

use crate::scene::bowl_world::BowlWorld;
use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};

/// One keyframe.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Key {
    /// Time from the start of the script, s.
    pub t: f64,
    /// Tip position in the bowl frame, m.
    pub p: [f64; 3],
    /// Heading of the spoon's axis about the bowl z, rad.
    pub heading: f64,
    /// Tip-down tilt, rad.
    pub tilt: f64,
    /// Roll of the dish about the spoon's axis, rad.
    pub roll: f64,
}

/// A keyframed tip path.
#[derive(Debug, Clone, PartialEq)]
pub struct TipScript {
    /// The keyframes, in time order.
    pub keys: Vec<Key>,
}

/// The tip orientation in the bowl frame.
pub fn tip_rotation(heading: f64, tilt: f64, roll: f64) -> UnitQuaternion<f64> {
    let d = Vector3::new(heading.cos(), heading.sin(), 0.0);
    let up = Vector3::z();
    let z = d * tilt.cos() - up * tilt.sin();
    let x0 = d * tilt.sin() + up * tilt.cos();
    let y0 = z.cross(&x0);
    let (s, c) = roll.sin_cos();
    let x = x0 * c + y0 * s;
    let y = z.cross(&x);
    UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(Matrix3::from_columns(
        &[x, y, z],
    )))
}

impl TipScript {
    /// Duration, s.
    pub fn duration(&self) -> f64 {
        self.keys.last().map_or(0.0, |k| k.t)
    }

    /// The tip pose in the bowl frame at time `t` (clamped to the script).
    pub fn at(&self, t: f64) -> Isometry3<f64> {
        let k = match self.keys.iter().position(|k| k.t >= t) {
            Some(0) | None => {
                let k = if t <= 0.0 {
                    self.keys[0]
                } else {
                    self.keys[self.keys.len() - 1]
                };
                return pose(&k);
            }
            Some(i) => i,
        };
        let (a, b) = (self.keys[k - 1], self.keys[k]);
        let s = ((t - a.t) / (b.t - a.t)).clamp(0.0, 1.0);
        let l = |x: f64, y: f64| x + (y - x) * s;
        pose(&Key {
            t,
            p: [l(a.p[0], b.p[0]), l(a.p[1], b.p[1]), l(a.p[2], b.p[2])],
            heading: l(a.heading, b.heading),
            tilt: l(a.tilt, b.tilt),
            roll: l(a.roll, b.roll),
        })
    }

    /// Plays the script on a world: teleports the spoon to the first key, then poses it at
    /// every physics step until the end, then holds it for `hold` s.
    pub fn play(&self, world: &mut BowlWorld, hold: f64) {
        let bowl = world.bowl().pose;
        world.teleport_tip(bowl * self.at(0.0));
        let dt = world.config().dt;
        let n = ((self.duration() + hold) / dt).ceil() as usize;
        for i in 1..=n {
            world.set_tip_pose(bowl * self.at(i as f64 * dt));
            world.step();
        }
    }

    /// A direct (deep) scoop along the bowl's +x at `depth` below the food surface `level`,
    /// ending `lift` above the rim of a bowl `bowl_depth` deep.
    pub fn direct_scoop(level: f64, depth: f64, bowl_depth: f64, heading: f64) -> TipScript {
        let z = (level - depth).max(0.006);
        let (c, s) = (heading.cos(), heading.sin());
        let at = |u: f64, z: f64| [u * c, u * s, z];
        let key = |t, p, tilt| Key {
            t,
            p,
            heading,
            tilt,
            roll: 0.0,
        };
        let tilt = 0.6;
        TipScript {
            keys: vec![
                key(0.0, at(-0.035, level + 0.03), tilt),
                key(0.5, at(-0.03, z), tilt),
                key(1.2, at(0.015, z), 0.0),
                key(1.4, at(0.02, z + 0.01), -0.15),
                key(2.2, at(0.02, bowl_depth + 0.12), -0.15),
            ],
        }
    }

    /// A wall-guided scoop towards the wall at heading `heading`: slide under a chunk whose
    /// centre is `r` from the bowl's centre, against the wall, then tilt up and lift; slow and
    /// gentle (`speed` scales time: 1 is the default pace, larger is slower).
    pub fn wall_guided(r: f64, chunk: f64, bowl_depth: f64, heading: f64, speed: f64) -> TipScript {
        let (c, s) = (heading.cos(), heading.sin());
        let at = |u: f64, z: f64| [u * c, u * s, z];
        let key = |t: f64, p, tilt| Key {
            t: t * speed,
            p,
            heading,
            tilt,
            roll: 0.0,
        };
        TipScript {
            keys: vec![
                key(0.0, at(r - chunk - 0.03, 0.03), 0.35),
                key(0.5, at(r - chunk - 0.01, 0.004), 0.3),
                key(1.3, at(r + chunk, 0.004), 0.2),
                key(1.8, at(r + chunk, 0.010), -0.3),
                key(2.6, at(r + chunk * 0.2, bowl_depth + 0.12), -0.3),
            ],
        }
    }
}

fn pose(k: &Key) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(k.p[0], k.p[1], k.p[2]),
        tip_rotation(k.heading, k.tilt, k.roll),
    )
}
