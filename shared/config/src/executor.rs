//! `[executor]` of `controller*.toml`: the poses and timings of the feeding cycle.
//!
//! Invariants after validation: poses are finite joint vectors within +-2 pi; speeds,
//! accelerations and durations are positive and bounded.

use crate::check::in_range;
use crate::error::FieldError;
use crate::workcell::{BowlRegion, TransferPose, WorkcellConfig};
use serde::Deserialize;
use std::time::Duration;

/// `[executor]` as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ExecutorRaw {
    /// How high the spoon lifts after a primitive, m.
    pub lift_height: f64,
    /// How long the arm holds at the bite-transfer pose, s.
    pub transfer_hold_s: f64,
    /// Peak joint speed of the point-to-point moves, rad/s.
    pub move_velocity: f64,
    /// Peak joint acceleration of the point-to-point moves with an empty spoon (to the
    /// observation pose, back from the bite transfer), rad/s^2.
    pub move_acceleration: f64,
    /// Peak joint acceleration of the lift and the carry to the bite transfer, rad/s^2 (gentle:
    /// they carry the food, and a heaped spoon sheds grains when shaken).
    pub carry_acceleration: f64,
    /// The same for a bite flagged for a gentle carry (`FLAG_GENTLE_CARRY`: loose food that a
    /// shaken dish sheds, as LAVA's mid level tells it: grains, liquid, paste, jelly cubes),
    /// rad/s^2; at most `carry_acceleration`.
    pub gentle_carry_acceleration: f64,
    /// From the lift to the bite transfer the dish is carried level and tipped back by this
    /// angle (its tip raised toward the handle side's full rim), rad: food settles against the
    /// back rim instead of rolling out over the bare tip.
    pub carry_tilt: f64,
    /// The carry tilt of a loose bite (a command flagged `FLAG_LOOSE_BITE`: separate pieces,
    /// jelly cubes, that roll on the dish and off a heap of them), rad.
    pub loose_carry_tilt: f64,
    /// A primitive flagged fragile (`FLAG_FRAGILE`: its target is a chunk that breaks when the
    /// dish presses it fast, tofu, or it strokes through a bowl filled near its rim) has its
    /// demonstrated timing stretched this many times before the joint limits apply (they slow
    /// most strokes already: at 2.0 a wall-guided scoop from the observation pose takes 12 %
    /// longer).
    pub fragile_slow_down: f64,
    /// While waiting, the command stream counts as stale after this long without a message, s.
    pub vision_stale_after_s: f64,
    /// Commands captured longer ago than this are refused, s.
    pub command_max_age_s: f64,
    /// A plan not ready after this long is refused, s.
    pub plan_timeout_s: f64,
}

impl Default for ExecutorRaw {
    fn default() -> Self {
        ExecutorRaw {
            lift_height: 0.08,
            transfer_hold_s: 0.5,
            move_velocity: 0.8,
            move_acceleration: 0.7,
            carry_acceleration: 0.35,
            gentle_carry_acceleration: 0.2,
            carry_tilt: 0.15,
            loose_carry_tilt: 0.30,
            fragile_slow_down: 2.0,
            vision_stale_after_s: 1.0,
            command_max_age_s: 2.0,
            plan_timeout_s: 3.0,
        }
    }
}

/// The checked executor parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExecutorParams {
    /// Observation pose, rad (the workcell's `observation.q`).
    pub observation_q: [f64; 6],
    /// Where a command's bowl pose may be (the workcell's bowl region).
    pub bowl_region: BowlRegion,
    /// Bite-transfer pose (the workcell's `[transfer]`).
    pub transfer: TransferPose,
    /// Lift height, m.
    pub lift_height: f64,
    /// Hold at the transfer pose.
    pub transfer_hold: Duration,
    /// Point-to-point peak speed, rad/s.
    pub move_velocity: f64,
    /// Point-to-point peak acceleration (empty spoon), rad/s^2.
    pub move_acceleration: f64,
    /// Peak acceleration of the lift and the carry (the spoon full), rad/s^2.
    pub carry_acceleration: f64,
    /// Peak acceleration of a gentle carry's lift and carry, rad/s^2 (at most
    /// `carry_acceleration`).
    pub gentle_carry_acceleration: f64,
    /// The dish's tip-up tilt from the lift to the bite transfer, rad.
    pub carry_tilt: f64,
    /// The tilt of a loose bite's carry, rad.
    pub loose_carry_tilt: f64,
    /// How many times a fragile primitive's demonstrated timing is stretched.
    pub fragile_slow_down: f64,
    /// Vision staleness bound.
    pub vision_stale_after: Duration,
    /// Command age bound.
    pub command_max_age: Duration,
    /// Planning time bound.
    pub plan_timeout: Duration,
}

impl ExecutorRaw {
    /// Checks every field; the cycle starts and ends at the workcell's observation pose and
    /// commands' bowls must lie in its bowl region.
    pub fn validate(self, workcell: &WorkcellConfig) -> Result<ExecutorParams, FieldError> {
        let secs = |field: &str, v: f64, min: f64, max: f64| {
            in_range(field, v, min, max).map(Duration::from_secs_f64)
        };
        Ok(ExecutorParams {
            observation_q: workcell.observation_q,
            bowl_region: workcell.bowl_region,
            transfer: workcell.transfer,
            lift_height: in_range("executor.lift_height", self.lift_height, 0.0, 0.3)?,
            transfer_hold: secs("executor.transfer_hold_s", self.transfer_hold_s, 0.0, 60.0)?,
            move_velocity: in_range("executor.move_velocity", self.move_velocity, 0.01, 3.0)?,
            move_acceleration: in_range(
                "executor.move_acceleration",
                self.move_acceleration,
                0.01,
                20.0,
            )?,
            carry_acceleration: in_range(
                "executor.carry_acceleration",
                self.carry_acceleration,
                0.01,
                20.0,
            )?,
            gentle_carry_acceleration: in_range(
                "executor.gentle_carry_acceleration",
                self.gentle_carry_acceleration,
                0.01,
                self.carry_acceleration,
            )?,
            carry_tilt: in_range("executor.carry_tilt", self.carry_tilt, 0.0, 0.5)?,
            loose_carry_tilt: in_range(
                "executor.loose_carry_tilt",
                self.loose_carry_tilt,
                0.0,
                0.5,
            )?,
            fragile_slow_down: in_range(
                "executor.fragile_slow_down",
                self.fragile_slow_down,
                1.0,
                10.0,
            )?,
            vision_stale_after: secs(
                "executor.vision_stale_after_s",
                self.vision_stale_after_s,
                0.01,
                60.0,
            )?,
            command_max_age: secs(
                "executor.command_max_age_s",
                self.command_max_age_s,
                0.01,
                60.0,
            )?,
            plan_timeout: secs("executor.plan_timeout_s", self.plan_timeout_s, 0.01, 60.0)?,
        })
    }
}
