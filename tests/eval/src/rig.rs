//! [`Rig`]: the controller's real tick (executor + safety filter) and its plan worker, driving
//! the simulator's arm and bowl world, on a virtual clock of one servo period per step.
//!
//! Invariants: one [`Rig::step`] is one 500 Hz tick: the plan worker serves a waiting request
//! first (synchronously, so a run is deterministic), then the tick, then the arm (which checks
//! every target the way the simulated controller does and counts what it refuses), then the
//! physics world catches up with the arm; nothing reads a wall clock.

use lava_bc::{Planner, TrajectoryLibrary};
use lava_config::{ControllerConfig, SimConfig, WorldConfig};
use lava_controller::executor::{Executor, PlanHandoff, PlanWorker};
use lava_controller::link::RobotState;
use lava_controller::rt::tick::TickCore;
use lava_controller::safety::{SafetyFilter, SafetyOutput};
use lava_controller::workcell::planner_config;
use lava_msg::{ControllerState, ControllerStatus, PrimitiveCommand};
use lava_sim::arm::{Arm, ServoLaw};
use lava_sim::scene::{BowlWorld, SceneError};
use std::sync::Arc;
use thiserror::Error;

/// Virtual start time, ns (well above any command age).
pub const T0_NS: u64 = 100_000_000_000;

/// Why a rig could not be built.
#[derive(Debug, Error)]
pub enum RigError {
    /// The planner refused its configuration.
    #[error("planner: {0}")]
    Planner(#[from] lava_bc::PlanError),
    /// The bowl world could not be built.
    #[error("bowl world: {0}")]
    World(#[from] SceneError),
}

/// Controller, arm and world on one virtual clock.
#[derive(Debug)]
pub struct Rig {
    cfg: ControllerConfig,
    core: TickCore,
    worker: PlanWorker,
    handoff: Arc<PlanHandoff>,
    /// The simulated arm.
    pub arm: Arm,
    /// The bowl world.
    pub world: BowlWorld,
    now_ns: u64,
    ticks: u64,
    state: RobotState,
    status: ControllerStatus,
    /// Targets the simulated controller's own check refused (limit violations).
    pub violations: u64,
}

impl Rig {
    /// A rig for `world` with the controller `cfg`, the trajectory `library` and the arm of
    /// `sim`.
    pub fn new(
        cfg: &ControllerConfig,
        sim: &SimConfig,
        library: TrajectoryLibrary,
        world: &WorldConfig,
    ) -> Result<Rig, RigError> {
        let planner = Planner::new(library, planner_config(&cfg.workcell))?;
        let worker = PlanWorker::new(planner, &cfg.executor);
        let handoff = Arc::new(worker.new_handoff());
        let executor = Executor::new(cfg.executor, cfg.servo.period_s, handoff.clone());
        let filter = SafetyFilter::new(cfg.limits, cfg.servo.period_s);
        let arm = Arm::new(sim);
        let mut world = BowlWorld::new(world)?;
        world.teleport_tip(world.tip_pose(&arm.q()));
        let mut rig = Rig {
            cfg: cfg.clone(),
            core: TickCore::new(executor, filter),
            worker,
            handoff,
            arm,
            world,
            now_ns: T0_NS,
            ticks: 0,
            state: RobotState::default(),
            status: ControllerStatus::default(),
            violations: 0,
        };
        rig.refresh_state();
        Ok(rig)
    }

    fn refresh_state(&mut self) {
        let s = &mut self.state;
        s.timestamp = self.ticks as f64 * self.cfg.servo.period_s;
        s.actual_q = self.arm.q();
        s.actual_qd = self.arm.qd();
        s.target_q = self.arm.reference();
        s.robot_mode = 7;
        s.safety_mode = 1;
        s.runtime_state = 2;
        s.program_state = 1;
    }

    /// Virtual time now, ns.
    pub fn now_ns(&self) -> u64 {
        self.now_ns
    }

    /// Simulated seconds since the start.
    pub fn time_s(&self) -> f64 {
        (self.now_ns - T0_NS) as f64 * 1e-9
    }

    /// The controller's status after the last tick (as it would publish it).
    pub fn status(&self) -> &ControllerStatus {
        &self.status
    }

    /// The controller's state.
    pub fn state(&self) -> ControllerState {
        ControllerState::from_wire(self.status.state).unwrap_or(ControllerState::Faulted)
    }

    /// One tick with `command` (the newest message this tick, if any).
    pub fn step(&mut self, command: Option<&PrimitiveCommand>) {
        self.worker.serve(&self.handoff);
        let dt = self.cfg.servo.period_s;
        self.now_ns += (dt * 1e9).round() as u64;
        self.ticks += 1;
        let out = self.core.tick(self.now_ns, &self.state, command, None);
        match out {
            SafetyOutput::Servo(q) => {
                if self.arm.check_target(&q, dt).is_err() {
                    self.violations += 1;
                } else {
                    let s = &self.cfg.servo;
                    self.arm.servo(q, ServoLaw::new(s.gain, s.lookahead_time));
                }
            }
            SafetyOutput::Stop => self.arm.stop(self.cfg.servo.stop_deceleration),
        }
        if self.arm.step().is_err() {
            // The deviation bound: the simulated controller would stop the arm here.
            self.violations += 1;
            self.arm.stop(self.cfg.servo.stop_deceleration);
        }
        self.refresh_state();
        let before = self.status.state;
        self.core.fill_status(&mut self.status);
        if self.status.state != before || self.status.state_since_ns == 0 {
            self.status.state_since_ns = self.now_ns;
        }
        self.status.header.capture_ns = self.now_ns;
        self.status.actual_q = self.state.actual_q;
        let q = self.arm.q();
        while self.world.time() + 1e-9 < self.time_s() {
            self.world.set_joints(&q);
            self.world.step();
        }
    }
}
