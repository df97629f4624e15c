//! [`PlanWorker`]: the planner side of the [`PlanHandoff`], run on its own (non-real-time)
//! thread. It turns a request into a `lava_bc` primitive, plans into the requested buffer,
//! and works out the lift target (the spoon `lift_height` straight above the trajectory's end)
//! and the joints of the bite-transfer pose nearest that lift (the same arm configuration, so
//! the joint move between them keeps the dish up).
//!
//! Invariant: a refused plan is logged here, off the real-time thread, and answered with
//! `ready: None`; the worker never touches a buffer it was not handed.

use super::handoff::{PlanHandoff, PlanReady, PlanRequest};
use lava_bc::{BowlPose, PlannedTrajectory, Planner, Primitive};
use lava_config::executor::ExecutorParams;
use lava_kinematics::Ur5e;
use lava_msg::CommandKind;
use nalgebra::{Isometry3, Translation3};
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
    arm: Ur5e,
    lift_height: f64,
    transfer: Isometry3<f64>,
}

impl PlanWorker {
    /// A worker for `planner`, lifting the spoon `params.lift_height` m after each primitive
    /// and carrying it to `params.transfer`.
    pub fn new(planner: Planner, params: &ExecutorParams) -> Self {
        let t = params.transfer;
        let transfer = Isometry3::from_parts(
            Translation3::new(t.tip[0], t.tip[1], t.tip[2]),
            lava_bc::spoon::spoon_orientation(t.yaw, t.pitch),
        );
        let arm = Ur5e {
            tool: planner.config().tool.to_isometry(),
            limits: planner.config().joint_limits,
            ..Ur5e::default()
        };
        PlanWorker {
            planner,
            arm,
            lift_height: params.lift_height,
            transfer,
        }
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
        let summary = match self
            .planner
            .plan_into_bowl(&primitive, &bowl, &req.start_q, buffer)
        {
            Ok(s) => s,
            Err(e) => {
                tracing::warn!(sequence = req.sequence, "plan refused: {e}");
                return None;
            }
        };
        let end_q = buffer.sample(summary.duration + 1.0).q;
        let mut lifted = self.arm.tool_pose(&end_q);
        lifted.translation.vector.z += self.lift_height;
        let lift_q = match self.arm.inverse_tool(&lifted, &end_q) {
            Ok(q) => q,
            Err(e) => {
                tracing::warn!(sequence = req.sequence, "no lift pose: {e}");
                return None;
            }
        };
        let transfer_q = match self.arm.inverse_tool(&self.transfer, &lift_q) {
            Ok(q) => q,
            Err(e) => {
                tracing::warn!(sequence = req.sequence, "no bite-transfer pose: {e}");
                return None;
            }
        };
        tracing::info!(
            sequence = req.sequence,
            duration = summary.duration,
            bowl = ?[bowl.x, bowl.y, bowl.z, bowl.yaw],
            "planned {primitive:?}"
        );
        Some(PlanReady {
            duration: summary.duration,
            end_q,
            lift_q,
            transfer_q,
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
