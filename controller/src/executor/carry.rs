//! [`CarryPlanner`]: the two moves after a primitive, planned off the real-time thread as
//! [`ViaMove`]s through joints solved along Cartesian paths:
//! - the lift: one joint move to the spoon `lift_height` straight above the trajectory's end
//!   in the carry orientation ([`carry_orientation`]: level, the scoop's heading, the tip
//!   raised by `carry_tilt` so the food rests on the back rim, not at the bare tip; a loose
//!   bite's, [`Bite::Loose`], by `loose_carry_tilt`);
//! - both within `move_velocity` and `carry_acceleration`, or `gentle_carry_acceleration` for a
//!   bite flagged for a gentle carry ([`CarryPace::Gentle`]);
//! - the carry to the bite-transfer pose, the dish level and tipped back the whole way while
//!   the heading turns to the transfer pose's (with `heading = "taught"`; none with
//!   `"scoop"`) and the pitch to its pitch plus the same tilt.
//!
//! A single joint move between the lift and the transfer pose tips the dish 10 to 15 degrees
//! on the way, and turning the spoon's heading on the way spilled food in the bowl world
//! (see the README). A UR arm cannot turn a level spoon far about the vertical
//! without passing a wrist singularity: where every level path meets one (turning from the
//! direct scoop's heading to the taught transfer heading) the carry is the plain joint move.
//!
//! Invariants: the lift starts exactly at the trajectory's end and the carry exactly where the
//! lift ends; every via point is an inverse-kinematics solution within the joint limits, no
//! joint moving more than [`MAX_VIA_STEP`] between two; both moves keep `move_velocity` and the
//! pace's acceleration.

use lava_bc::spoon::spoon_orientation;
use lava_bc::via_move::{ViaMove, ViaMoveBuildError, MAX_VIA_POINTS};
use lava_config::executor::ExecutorParams;
use lava_config::{TransferHeading, TransferPose};
use lava_kinematics::{IkError, Ur5e};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector2, Vector3};
use std::f64::consts::{FRAC_PI_2, PI};

/// Via points of the carry to the bite-transfer pose (both ends included).
pub const CARRY_VIA_POINTS: usize = MAX_VIA_POINTS;
/// Largest joint change between two via points, rad: more means the arm changed
/// configuration along the path, and the plan is refused.
pub const MAX_VIA_STEP: f64 = 0.8;
/// The most a carry that keeps the dish level may take over the plain joint moves, times.
/// From a stroke at 135 degrees to the scoop heading (a sparse last layer's, a jelly bowl's)
/// the level carry passes near a wrist singularity and takes 2.6 times the plain moves (11.8
/// against 4.6 s); at 1.6 the plain move was used, tipped the dish tip-down on the way and
/// rolled the bite off it (soup-tofu bowl 0 of seed 20261251 spilled its last 2.9 %).
pub const MAX_CARRY_SLOWDOWN: f64 = 3.0;
/// Shortest lift or carry, s.
const MIN_VIA_DURATION: f64 = 0.2;

/// Which way the spoon tip of orientation `r` points, as a yaw about the vertical (`None`: the
/// spoon points straight up or down).
pub fn heading(r: &UnitQuaternion<f64>) -> Option<f64> {
    let along = r * Vector3::z();
    let flat = Vector2::new(along.x, along.y);
    (flat.norm() > 1e-6).then(|| along.y.atan2(along.x))
}

/// The carry orientation: the dish level (open side up), the spoon heading `yaw`, its tip
/// raised by `tilt` rad so the food rests against the back rim.
pub fn carry_orientation(yaw: f64, tilt: f64) -> UnitQuaternion<f64> {
    spoon_orientation(yaw, FRAC_PI_2 + tilt)
}

/// When along the carry the heading turns (the turn that keeps the wrist furthest from a
/// singularity, so the fastest carry, depends on the scoop's heading and the arm's branch).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum TurnProfile {
    /// Evenly all the way.
    Even,
    /// Over the first half, above the bowl.
    Early,
    /// Over the second half, near the bite-transfer pose.
    Late,
}

impl TurnProfile {
    const ALL: [TurnProfile; 3] = [TurnProfile::Even, TurnProfile::Early, TurnProfile::Late];

    /// The share of the turn made at `s` in `[0, 1]` along the carry.
    fn share(self, s: f64) -> f64 {
        match self {
            TurnProfile::Even => s,
            TurnProfile::Early => (2.0 * s).min(1.0),
            TurnProfile::Late => (2.0 * s - 1.0).max(0.0),
        }
    }
}

/// The tip's way from the lift to the bite-transfer pose.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum CarryPath {
    /// A straight line.
    Straight,
    /// Level to above (or below) the transfer tip, then straight up (or down) to it.
    AcrossThenUp,
    /// Straight up (or down) to the transfer height, then level to it.
    UpThenAcross,
}

impl CarryPath {
    const ALL: [CarryPath; 3] = [
        CarryPath::Straight,
        CarryPath::AcrossThenUp,
        CarryPath::UpThenAcross,
    ];

    /// The tip at `s` in `[0, 1]` from `from` to `to`.
    fn at(self, from: &Vector3<f64>, to: &Vector3<f64>, s: f64) -> Vector3<f64> {
        let corner = match self {
            CarryPath::Straight => return from.lerp(to, s),
            CarryPath::AcrossThenUp => Vector3::new(to.x, to.y, from.z),
            CarryPath::UpThenAcross => Vector3::new(from.x, from.y, to.z),
        };
        if s < 0.5 {
            from.lerp(&corner, 2.0 * s)
        } else {
            corner.lerp(to, 2.0 * s - 1.0)
        }
    }
}

/// Why the lift or the carry could not be planned (the worker logs it and refuses the plan).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CarryPlanError {
    /// A via point has no inverse kinematics.
    #[error("{leg}: via point {point} of {count} is out of reach: {source}")]
    Unreachable {
        /// Which leg.
        leg: &'static str,
        /// Which point.
        point: usize,
        /// How many.
        count: usize,
        /// Why.
        source: IkError,
    },
    /// Two via points are a configuration change apart.
    #[error("{leg}: joint {joint} moves {step:.2} rad between via points {point} and {next} (limit {MAX_VIA_STEP} rad): the arm would change configuration", next = point + 1)]
    ConfigurationChange {
        /// Which leg.
        leg: &'static str,
        /// The point before the jump.
        point: usize,
        /// Which joint.
        joint: usize,
        /// How far it moves.
        step: f64,
    },
    /// The move could not be built.
    #[error("{leg}: {source}")]
    Build {
        /// Which leg.
        leg: &'static str,
        /// Why.
        source: ViaMoveBuildError,
    },
}

/// What the spoon carries, as the command says (`lava_msg::command::FLAG_LOOSE_BITE`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Bite {
    /// Grains, liquid, paste or a chunk: tipped back by `carry_tilt`.
    Settled,
    /// Loose pieces that roll off a heap of them (jelly cubes): by `loose_carry_tilt`.
    Loose,
}

/// How hard the lift and the carry may accelerate, as the command says
/// (`lava_msg::command::FLAG_GENTLE_CARRY`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CarryPace {
    /// Up to `carry_acceleration`.
    Normal,
    /// Up to `gentle_carry_acceleration`: loose food that a shaken dish sheds.
    Gentle,
}

/// Plans the lift and the carry (see the module docs).
#[derive(Debug, Clone)]
pub struct CarryPlanner {
    arm: Ur5e,
    lift_height: f64,
    transfer: TransferPose,
    max_velocity: [f64; 6],
    carry_acceleration: f64,
    gentle_acceleration: f64,
    settled_tilt: f64,
    loose_tilt: f64,
}

impl CarryPlanner {
    /// A planner for `arm` (its tool the spoon tip) with the executor's lift, carry tilt,
    /// transfer pose, move speed and carry acceleration.
    pub fn new(arm: Ur5e, params: &ExecutorParams) -> Self {
        CarryPlanner {
            arm,
            lift_height: params.lift_height,
            transfer: params.transfer,
            max_velocity: [params.move_velocity; 6],
            carry_acceleration: params.carry_acceleration,
            gentle_acceleration: params.gentle_carry_acceleration,
            settled_tilt: params.carry_tilt,
            loose_tilt: params.loose_carry_tilt,
        }
    }

    /// The joint acceleration the lift and the carry keep at `pace`, rad/s^2.
    pub fn acceleration(&self, pace: CarryPace) -> f64 {
        match pace {
            CarryPace::Normal => self.carry_acceleration,
            CarryPace::Gentle => self.gentle_acceleration,
        }
    }

    /// The lift from `end_q` and the carry from there to the bite-transfer pose (see
    /// [`PlanReady`]) for a `bite` (its carry tilt) at `pace`, the fastest of these, each
    /// solved forward from `end_q`:
    /// - lift (one joint move to the spoon `lift_height` above the end in the carry orientation
    ///   at the scoop's heading), then turn while carrying: every [`CarryPath`], both ways
    ///   round, every [`TurnProfile`] (no turn with `heading = "scoop"`);
    /// - lift, then carry along the tip path and heading of the plain joint move to the
    ///   transfer pose, the dish kept level (near the plain move's joints, so clear of the
    ///   singularities the straight paths can meet).
    ///
    /// A path near a wrist singularity slows to keep the joint limits, so the fastest one
    /// keeps clear of them. Where none is found, or the fastest takes more than
    /// [`MAX_CARRY_SLOWDOWN`] times the plain joint moves (the lift, then one joint move to
    /// the transfer pose), the plain joint moves are used: they tip the dish on the way.
    pub fn plan(
        &self,
        end_q: &[f64; 6],
        bite: Bite,
        pace: CarryPace,
    ) -> Result<(ViaMove, ViaMove), CarryPlanError> {
        let tilt = match bite {
            Bite::Settled => self.settled_tilt,
            Bite::Loose => self.loose_tilt,
        };
        let acceleration = [self.acceleration(pace); 6];
        let build = |leg: &'static str, points: &[[f64; 6]]| {
            ViaMove::new(points, &self.max_velocity, &acceleration, MIN_VIA_DURATION)
                .map_err(|source| CarryPlanError::Build { leg, source })
        };
        let end = self.arm.tool_pose(end_q);
        let t = &self.transfer;
        let yaw = heading(&end.rotation).unwrap_or(t.yaw);
        let t = &match t.heading {
            TransferHeading::Taught => *t,
            TransferHeading::Scoop => TransferPose { yaw, ..*t },
        };
        let pitch = FRAC_PI_2 + tilt;
        let from = end.translation.vector + Vector3::z() * self.lift_height;
        let lifted = Isometry3::from_parts(Translation3::from(from), spoon_orientation(yaw, pitch));
        let lift_q = self.arm.inverse_tool(&lifted, end_q).map_err(|source| {
            CarryPlanError::Unreachable {
                leg: "lift",
                point: 1,
                count: 2,
                source,
            }
        })?;
        let lift = build("lift", &[*end_q, lift_q])?;
        let to = Vector3::new(t.tip[0], t.tip[1], t.tip[2]);
        let tilt_to = t.pitch + tilt;
        let transfer =
            Isometry3::from_parts(Translation3::from(to), spoon_orientation(t.yaw, tilt_to));
        let transfer_q = self
            .arm
            .inverse_tool(&transfer, &lift_q)
            .map_err(|source| CarryPlanError::Unreachable {
                leg: "bite transfer",
                point: 1,
                count: 2,
                source,
            })?;
        let plain = (lift, build("carry", &[lift_q, transfer_q])?);
        let short = wrap_angle(t.yaw - yaw);
        let carry_pose = |yaw: f64, turn: f64, profile: TurnProfile, path: CarryPath, s: f64| {
            Isometry3::from_parts(
                Translation3::from(path.at(&from, &to, s)),
                spoon_orientation(yaw + turn * profile.share(s), pitch + (tilt_to - pitch) * s),
            )
        };
        let mut best: Option<(ViaMove, ViaMove)> = None;
        let mut keep = |pair: Result<(ViaMove, ViaMove), CarryPlanError>| {
            if let Ok((l, c)) = pair {
                let time = l.duration() + c.duration();
                if best
                    .as_ref()
                    .is_none_or(|(bl, bc)| time < bl.duration() + bc.duration())
                {
                    best = Some((l, c));
                }
            }
        };
        for path in CarryPath::ALL {
            for (turn, profile) in turns(short) {
                keep(
                    self.via_points("carry", &lift_q, CARRY_VIA_POINTS, |s| {
                        carry_pose(yaw, turn, profile, path, s)
                    })
                    .and_then(|points| Ok((lift, build("carry", &points)?))),
                );
            }
        }
        keep(
            self.via_points("carry", &lift_q, CARRY_VIA_POINTS, |s| {
                let along = self.arm.tool_pose(&lerp_joints(&lift_q, &transfer_q, s));
                let yaw_s = heading(&along.rotation).unwrap_or(t.yaw);
                Isometry3::from_parts(
                    along.translation,
                    spoon_orientation(yaw_s, pitch + (tilt_to - pitch) * s),
                )
            })
            .and_then(|points| Ok((lift, build("carry", &points)?))),
        );
        let plain_time = plain.0.duration() + plain.1.duration();
        Ok(match best {
            Some(b) if b.0.duration() + b.1.duration() <= MAX_CARRY_SLOWDOWN * plain_time => b,
            b => {
                let level_s = b.map(|(l, c)| l.duration() + c.duration());
                tracing::debug!(
                    yaw,
                    plain_s = plain_time,
                    ?level_s,
                    "no level carry within {MAX_CARRY_SLOWDOWN} times the plain moves: the dish tips on the way"
                );
                plain
            }
        })
    }

    /// `count` joint points from `start` along the tool poses `pose(s)`, `s` in `[0, 1]`,
    /// each solved nearest the one before.
    fn via_points(
        &self,
        leg: &'static str,
        start: &[f64; 6],
        count: usize,
        pose: impl Fn(f64) -> Isometry3<f64>,
    ) -> Result<Vec<[f64; 6]>, CarryPlanError> {
        let mut points = vec![*start];
        let mut prev = *start;
        for k in 1..count {
            let s = k as f64 / (count - 1) as f64;
            let q = self.arm.inverse_tool(&pose(s), &prev).map_err(|source| {
                CarryPlanError::Unreachable {
                    leg,
                    point: k,
                    count,
                    source,
                }
            })?;
            if let Some((joint, step)) = (0..6)
                .map(|j| (j, (q[j] - prev[j]).abs()))
                .find(|(_, d)| *d > MAX_VIA_STEP)
            {
                return Err(CarryPlanError::ConfigurationChange {
                    leg,
                    point: k - 1,
                    joint,
                    step,
                });
            }
            points.push(q);
            prev = q;
        }
        Ok(points)
    }
}

/// The turns to try for a heading change `short` (in `(-π, π]`): both ways round with every
/// profile, or only the even no-turn when there is nothing to turn.
fn turns(short: f64) -> Vec<(f64, TurnProfile)> {
    if short.abs() < 1e-9 {
        return vec![(0.0, TurnProfile::Even)];
    }
    let long = short - 2.0 * PI * short.signum();
    [short, long]
        .into_iter()
        .flat_map(|turn| TurnProfile::ALL.map(|p| (turn, p)))
        .collect()
}

/// The joints `s` of the way from `a` to `b`.
fn lerp_joints(a: &[f64; 6], b: &[f64; 6], s: f64) -> [f64; 6] {
    let mut q = *a;
    for (qi, (x, y)) in q.iter_mut().zip(a.iter().zip(b)) {
        *qi = x + (y - x) * s;
    }
    q
}

/// `a` wrapped into `(-π, π]` (the shorter way round).
fn wrap_angle(a: f64) -> f64 {
    let w = a.rem_euclid(2.0 * PI);
    if w > PI {
        w - 2.0 * PI
    } else {
        w
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_carry_orientation_is_level_with_the_tip_raised_by_the_tilt() {
        for yaw in [-3.0, -1.0, 0.0, 0.5, 3.0] {
            let r = carry_orientation(yaw, 0.15);
            let dish_up = (r * Vector3::x()).z;
            let tip_up = (r * Vector3::z()).z;
            assert!((dish_up - 0.15f64.cos()).abs() < 1e-12, "{yaw}: {dish_up}");
            assert!((tip_up - 0.15f64.sin()).abs() < 1e-12, "{yaw}: {tip_up}");
            let h = heading(&r).unwrap();
            assert!(wrap_angle(h - yaw).abs() < 1e-12, "{yaw}: {h}");
        }
        assert_eq!(heading(&spoon_orientation(0.7, 0.0)), None, "straight down");
    }

    #[test]
    fn turns_go_both_ways_round_and_none_is_tried_once() {
        assert_eq!(turns(0.0), vec![(0.0, TurnProfile::Even)]);
        let t = turns(1.0);
        assert_eq!(t.len(), 6);
        assert!(t.iter().any(|(a, _)| (*a - 1.0).abs() < 1e-12));
        assert!(t.iter().any(|(a, _)| (*a - (1.0 - 2.0 * PI)).abs() < 1e-12));
        assert!((wrap_angle(3.0 * PI) - PI).abs() < 1e-12);
        assert!((wrap_angle(-0.5) + 0.5).abs() < 1e-12);
    }

    #[test]
    fn every_carry_path_runs_from_the_lift_to_the_transfer_tip() {
        let (a, b) = (Vector3::new(0.5, 0.0, 0.1), Vector3::new(-0.3, -0.35, 0.4));
        for path in CarryPath::ALL {
            assert!((path.at(&a, &b, 0.0) - a).norm() < 1e-12, "{path:?}");
            assert!((path.at(&a, &b, 1.0) - b).norm() < 1e-12, "{path:?}");
        }
        for p in TurnProfile::ALL {
            assert_eq!((p.share(0.0), p.share(1.0)), (0.0, 1.0), "{p:?}");
        }
    }
}
