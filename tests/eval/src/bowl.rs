//! One bowl: a policy clears (or fails to clear) one set-up with one seed, on the virtual
//! clock, with vision in the loop exactly as `lava-vision run` paces it: a frame rendered once
//! the controller has waited `settle_s` at the observation pose, the decision delivered
//! `decision_latency_s` later, the next one only after the controller finished that command.
//!
//! Owns [`BowlTask`], [`BowlRow`], [`Context`] and [`run_bowl`]. Invariants: deterministic per
//! task (same task, same row, bit for bit, but `wall_s` and `phases`); a bowl ends when the
//! world says it is clear (an observer stops the meal), when the policy says it is done and the
//! controller took that, when the budget (time, attempts) runs out, or when the controller
//! faults.

use crate::phases::{Phase, PhaseTimes};
use crate::rig::{Rig, RigError};
use crate::setup::Setup;
use lava_bc::TrajectoryLibrary;
use lava_config::{ControllerConfig, EvalConfig, SimConfig, WorldConfig};
use lava_msg::{CommandKind, ControllerState, Header, PrimitiveCommand};
use lava_sim::camera::{CameraModel, Frame, Randomisation};
use lava_vision::pipeline::{FrameView, Pipeline};
use lava_vision::policy::PolicyKind;
use serde::{Deserialize, Serialize};
use std::time::Instant;

/// One bowl to run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BowlTask {
    /// The policy.
    pub policy: PolicyKind,
    /// The set-up.
    pub setup: Setup,
    /// Bowl number within its set-up (0-based).
    pub bowl: u32,
    /// The world's seed (the same for every policy: paired bowls).
    pub seed: u64,
}

/// What happened to one bowl: one CSV row.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BowlRow {
    /// Policy name.
    pub policy: String,
    /// Set-up name.
    pub setup: String,
    /// Food family.
    pub family: String,
    /// Bowl number.
    pub bowl: u32,
    /// World seed.
    pub seed: u64,
    /// success, partial or failure.
    pub outcome: String,
    /// Whether the bowl was cleared (success or partial: emptied by bites).
    pub cleared: bool,
    /// Simulated time to clear, s (the whole run when not cleared).
    pub time_s: f64,
    /// Primitives executed.
    pub attempts: u32,
    /// Bites taken.
    pub bites: u32,
    /// Mean bite, g.
    pub mean_bite_g: f64,
    /// Fraction of the food eaten.
    pub eaten_fraction: f64,
    /// Fraction of the food spilled.
    pub spill_fraction: f64,
    /// Chunks in the bowl at the start.
    pub chunks: u32,
    /// Chunks broken.
    pub broken: u32,
    /// Interventions (the bowl turned for LAVA-low).
    pub interventions: u32,
    /// Commands vision published.
    pub decisions: u32,
    /// Frames that gave no decision.
    pub vision_errors: u32,
    /// Commands the controller refused.
    pub refused: u32,
    /// Targets beyond the arm's limits.
    pub violations: u64,
    /// The policy itself declared the bowl done.
    pub policy_done: bool,
    /// Why the run ended.
    pub ended: String,
    /// Wall time of the run, s (not deterministic, like `phases`).
    pub wall_s: f64,
    /// Where the run's simulated and wall time went (`timing.csv` only).
    #[serde(skip)]
    pub phases: PhaseTimes,
}

/// What a harness worker holds for its bowls.
#[derive(Debug)]
pub struct Context {
    /// Vision (networks and policy; the policy kind is set per bowl).
    pub pipeline: Option<Pipeline>,
    /// The trajectory library.
    pub library: TrajectoryLibrary,
    /// The controller's configuration.
    pub controller: ControllerConfig,
    /// The simulated arm's configuration.
    pub sim: SimConfig,
    /// The base world (the set-up changes the food).
    pub world: WorldConfig,
    /// Budget and pacing.
    pub eval: EvalConfig,
    /// Where to write a decision picture per attempt, if anywhere.
    pub overlays: Option<std::path::PathBuf>,
}

/// Refusals in a row after which the bowl ends: the policy keeps asking for a plan the
/// controller cannot make (it decides the same on the same bowl), and waiting out the time
/// budget would change nothing but the harness's wall time.
const MAX_REFUSALS_IN_A_ROW: u32 = 10;

/// Ticks between two looks at the tally.
const TALLY_EVERY: u64 = 50;

/// The command out, and what to do once it is done.
#[derive(Debug, Clone, Copy)]
struct Outstanding {
    sequence: u64,
    bowl_done: bool,
    turn_bowl: Option<f32>,
}

/// Runs one bowl.
pub fn run_bowl(task: &BowlTask, ctx: &mut Context) -> Result<BowlRow, RigError> {
    let started = Instant::now();
    let world_cfg = task.setup.world(&ctx.world, task.seed);
    let mut rig = Rig::new(&ctx.controller, &ctx.sim, ctx.library.clone(), &world_cfg)?;
    let camera = CameraModel::new(&world_cfg.camera);
    let look = Randomisation::draw(&world_cfg.camera, task.seed);
    let mut pipeline = ctx.pipeline.take().map(|p| p.with_policy(task.policy));
    if let Some(p) = pipeline.as_mut() {
        p.new_bowl();
    }
    let period_ns = (ctx.controller.servo.period_s * 1e9).round() as u64;
    let settle_ns = (ctx.eval.settle_s * 1e9) as u64;
    let latency_ns = (ctx.eval.decision_latency_s * 1e9) as u64;
    let max_ticks = (ctx.eval.max_time_s / ctx.controller.servo.period_s).ceil() as u64;
    let (mut sequence, mut decisions, mut errors, mut refused) = (0u64, 0u32, 0u32, 0u32);
    let mut decided_for = 0u64;
    let mut refused_in_a_row = 0u32;
    let mut retry_at = 0u64;
    let mut delivery: Option<(u64, PrimitiveCommand, Outstanding)> = None;
    let mut outstanding: Option<Outstanding> = None;
    let mut policy_done = false;
    let mut cleared_at: Option<f64> = None;
    let mut ended = "budget: time";
    let mut phases = PhaseTimes::default();
    for tick in 0..max_ticks {
        let phase = Phase::of_state(rig.state());
        let tick_started = Instant::now();
        let mut vision_wall = 0.0;
        let now = rig.now_ns();
        let st = *rig.status();
        let waiting = matches!(
            rig.state(),
            ControllerState::WaitCommand | ControllerState::Done
        );
        // Vision looks once per wait at the observation pose.
        if waiting
            && outstanding.is_none()
            && delivery.is_none()
            && st.state_since_ns != decided_for
            && now >= st.state_since_ns + settle_ns
            && now >= retry_at
        {
            let vision_started = Instant::now();
            if let Some(p) = pipeline.as_mut() {
                let flange = lava_kinematics::forward(&rig.arm.q());
                let frame = Frame::capture(&rig.world, &camera, &flange, &look);
                let pose = camera.pose(&flange).to_homogeneous();
                let mut camera_pose = [0.0; 16];
                for (i, v) in camera_pose.iter_mut().enumerate() {
                    *v = pose[(i / 4, i % 4)];
                }
                let view = FrameView {
                    sequence: sequence + 1,
                    capture_ns: now,
                    width: frame.width,
                    height: frame.height,
                    rgb: &frame.rgb,
                    intrinsics: camera.k,
                    camera_pose,
                };
                match p.decide(&view) {
                    Ok(o) => {
                        if let Some(dir) = &ctx.overlays {
                            let path = dir.join(format!(
                                "{}-{}-{}-{:03}.png",
                                task.setup.name,
                                task.bowl,
                                task.policy.name(),
                                decisions
                            ));
                            if let Err(e) = p.write_overlay(&path, &view, &o) {
                                tracing::warn!("{e}");
                            }
                        }
                        sequence = sequence.max(st.last_refused).max(st.last_finished) + 1;
                        let mut cmd = o.command(sequence, now);
                        cmd.header.publish_ns = now + latency_ns;
                        let out = Outstanding {
                            sequence,
                            bowl_done: cmd.kind == CommandKind::BowlDone as u32,
                            turn_bowl: o.decision.turn_bowl,
                        };
                        tracing::debug!(
                            setup = task.setup.name,
                            bowl = task.bowl,
                            t = rig.time_s(),
                            action = ?o.decision.action,
                            why = o.decision.why,
                            p_deep = o.scoop.p_deep,
                            level = rig.world.food_level(),
                            h = ?o.depth.as_ref().map(|d| d.h_m),
                            floor_visible = ?o.scene.as_ref().and_then(|s| s.floor_visible),
                            "decision"
                        );
                        delivery = Some((now + latency_ns, cmd, out));
                        decided_for = st.state_since_ns;
                        decisions += 1;
                    }
                    Err(_) => {
                        errors += 1;
                        retry_at = now + 500_000_000;
                    }
                }
            }
            vision_wall = vision_started.elapsed().as_secs_f64();
        }
        let mut command = None;
        if let Some((at, cmd, out)) = delivery {
            if now + period_ns >= at {
                command = Some(cmd);
                outstanding = Some(out);
                delivery = None;
            }
        }
        let heartbeat = (command.is_none() && tick % 100 == 0).then(|| {
            PrimitiveCommand::heartbeat(Header {
                sequence: 0,
                capture_ns: now,
                publish_ns: now,
            })
        });
        rig.step(command.as_ref().or(heartbeat.as_ref()));
        let tick_wall = tick_started.elapsed().as_secs_f64();
        phases.add(
            phase,
            ctx.controller.servo.period_s,
            tick_wall - vision_wall,
        );
        phases.add(Phase::Vision, 0.0, vision_wall);
        let st = *rig.status();
        if let Some(out) = outstanding {
            if st.last_finished >= out.sequence {
                outstanding = None;
                refused_in_a_row = 0;
                if let Some(p) = pipeline.as_mut() {
                    p.note_done();
                }
                let t = rig.world.tally();
                tracing::debug!(
                    t = rig.time_s(),
                    eaten = t.eaten_fraction(),
                    spilled = t.spill_fraction(),
                    in_bowl = t.in_bowl / t.initial.max(1e-12),
                    bites = t.bites.len(),
                    broken = t.chunks_broken,
                    "command done"
                );
                if out.bowl_done {
                    policy_done = true;
                    ended = "the policy declared the bowl done";
                    break;
                }
                if let Some(angle) = out.turn_bowl {
                    rig.world.rotate_contents(angle as f64);
                }
            } else if st.last_refused == out.sequence {
                outstanding = None;
                refused += 1;
                refused_in_a_row += 1;
                if let Some(p) = pipeline.as_mut() {
                    p.note_refused();
                }
                if refused_in_a_row >= MAX_REFUSALS_IN_A_ROW {
                    ended = "the controller refused the policy's plan 10 times in a row";
                    break;
                }
                retry_at = rig.now_ns() + 500_000_000;
                decided_for = 0;
            }
        }
        if matches!(
            rig.state(),
            ControllerState::Faulted | ControllerState::Stopping
        ) {
            ended = "the controller faulted";
            break;
        }
        if tick % TALLY_EVERY == 0 {
            let t = rig.world.tally();
            if tracing::enabled!(tracing::Level::TRACE) {
                let tip = rig.world.bowl().to_bowl(&nalgebra::Point3::from(
                    rig.world.spoon().pose.translation.vector,
                ));
                let rot = rig.world.spoon().pose.rotation;
                let up = (rot * nalgebra::Vector3::x()).z;
                let axis = (rot * nalgebra::Vector3::z()).z;
                tracing::trace!(
                    t = rig.time_s(),
                    state = ?rig.state(),
                    dish_up = up,
                    axis_z = axis,
                    in_spoon = t.in_spoon / t.initial,
                    spilled = t.spill_fraction(),
                    broken = t.chunks_broken,
                    tip = ?[tip.x, tip.y, tip.z],
                    "tick"
                );
            }
            // Looked at with the arm back at the observation pose (nothing carried, nothing
            // passing over the rim).
            if t.bowl_empty && waiting {
                cleared_at = Some(rig.time_s());
                ended = "the bowl is empty";
                break;
            }
            if st.scoops >= u64::from(ctx.eval.max_attempts) {
                ended = "budget: attempts";
                break;
            }
        }
    }
    ctx.pipeline = pipeline;
    let tally = rig.world.tally();
    let row = crate::outcome::row(
        task,
        &tally,
        &world_cfg.success,
        &crate::outcome::RunFacts {
            cleared_at,
            time_s: rig.time_s(),
            attempts: tally.attempts as u32,
            decisions,
            vision_errors: errors,
            refused,
            violations: rig.violations,
            policy_done,
            ended,
            wall_s: started.elapsed().as_secs_f64(),
        },
    );
    Ok(BowlRow { phases, ..row })
}
