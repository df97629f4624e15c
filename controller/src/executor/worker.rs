//! [`PlanWorker`]: the planner side of the [`PlanHandoff`], run on its own (non-real-time)
//! thread. It turns a request into a `lava_bc` primitive, plans into the requested buffer,
//! and has the [`CarryPlanner`] plan the lift and the carry to the bite-transfer pose after
//! it.
//!
//! Invariant: a refused plan is logged here, off the real-time thread, and answered with
//! `ready: None`; the worker never touches a buffer it was not handed.

use super::carry::{Bite, CarryPace, CarryPlanError, CarryPlanner};
use super::handoff::{PlanHandoff, PlanReady, PlanRequest};
use lava_bc::via_move::ViaMove;
use lava_bc::{BowlPose, PlannedTrajectory, Planner, Primitive};
use lava_config::executor::ExecutorParams;
use lava_kinematics::Ur5e;
use lava_msg::CommandKind;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::thread::JoinHandle;
use std::time::Duration;

/// How often the worker looks for a request.
pub const POLL_INTERVAL: Duration = Duration::from_millis(1);

/// Plans requests from a handoff.
#[derive(Debug, Clone)]
pub struct PlanWorker {
    planner: Planner,
    carry: CarryPlanner,
    fragile_slow_down: f64,
}

impl PlanWorker {
    /// A worker for `planner`, lifting the spoon `params.lift_height` m after each primitive
    /// and carrying it to `params.transfer` within the move speed and the carry acceleration.
    pub fn new(planner: Planner, params: &ExecutorParams) -> Self {
        let arm = Ur5e {
            tool: planner.config().tool.to_isometry(),
            limits: planner.config().joint_limits,
            ..Ur5e::default()
        };
        PlanWorker {
            planner,
            carry: CarryPlanner::new(arm, params),
            fragile_slow_down: params.fragile_slow_down,
        }
    }

    /// The lift and the carry of a `bite` at `pace` after a trajectory that ends at `end_q`
    /// ([`CarryPlanner::plan`]).
    pub fn plan_lift_and_carry(
        &self,
        end_q: &[f64; 6],
        bite: Bite,
        pace: CarryPace,
    ) -> Result<(ViaMove, ViaMove), CarryPlanError> {
        self.carry.plan(end_q, bite, pace)
    }

    /// Two buffers of this planner's capacity, for a [`PlanHandoff`].
    pub fn new_handoff(&self) -> PlanHandoff {
        PlanHandoff::new(self.planner.new_buffer(), self.planner.new_buffer())
    }

    /// Plans one request into `buffer` (the worker's side of [`PlanHandoff::serve`]).
    pub fn plan(&self, req: &PlanRequest, buffer: &mut PlannedTrajectory) -> Option<PlanReady> {
        let [a, b, c] = req.params;
        let primitive = match req.kind {
            CommandKind::WallGuidedScoop => Primitive::WallGuidedScoop { delta: a, gamma: b },
            CommandKind::Align => Primitive::Align {
                delta: a,
                gamma: b,
                push_distance: c,
            },
            CommandKind::DirectScoop => Primitive::DirectScoop { depth: a },
            CommandKind::FixedScoop => Primitive::FixedScoop,
            CommandKind::BowlDone => return None,
        };
        let bowl = req
            .bowl
            .map_or(self.planner.config().bowl_pose, |[x, y, z, yaw]| BowlPose {
                x,
                y,
                z,
                yaw,
            });
        let slow_down = if req.fragile {
            self.fragile_slow_down
        } else {
            1.0
        };
        let summary = match self.planner.plan_into_bowl_slowed(
            &primitive,
            &bowl,
            &req.start_q,
            buffer,
            slow_down,
        ) {
            Ok(s) => s,
            Err(e) => {
                tracing::warn!(sequence = req.sequence, "plan refused: {e}");
                return None;
            }
        };
        let end_q = buffer.sample(summary.duration + 1.0).q;
        let bite = if req.loose_bite {
            Bite::Loose
        } else {
            Bite::Settled
        };
        let pace = if req.gentle_carry {
            CarryPace::Gentle
        } else {
            CarryPace::Normal
        };
        let (lift, carry) = match self.plan_lift_and_carry(&end_q, bite, pace) {
            Ok(moves) => moves,
            Err(e) => {
                tracing::warn!(sequence = req.sequence, "no lift and carry: {e}");
                return None;
            }
        };
        tracing::info!(
            sequence = req.sequence,
            duration = summary.duration,
            bowl = ?[bowl.x, bowl.y, bowl.z, bowl.yaw],
            ?bite,
            ?pace,
            slow_down,
            "planned {primitive:?}"
        );
        Some(PlanReady {
            duration: summary.duration,
            end_q,
            lift,
            carry,
            carry_acceleration: self.carry.acceleration(pace),
        })
    }

    /// Serves one request if there is one (what the worker thread does each poll).
    pub fn serve(&self, handoff: &PlanHandoff) -> bool {
        handoff.serve(|req, buffer| self.plan(req, buffer))
    }

    /// Runs the worker on its own thread until `stop` is set.
    pub fn spawn(
        self,
        handoff: Arc<PlanHandoff>,
        stop: Arc<AtomicBool>,
    ) -> std::io::Result<JoinHandle<()>> {
        std::thread::Builder::new()
            .name("lava-planner".to_owned())
            .spawn(move || {
                while !stop.load(Ordering::Relaxed) {
                    if !self.serve(&handoff) {
                        std::thread::sleep(POLL_INTERVAL);
                    }
                }
            })
    }
}
