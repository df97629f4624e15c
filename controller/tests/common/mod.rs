//! Shared helpers: a small trajectory library fitted in memory, and a rig that runs the
//! executor, the plan worker (served on the test thread) and the safety filter against the
//! simulator's arm model on a virtual clock.
#![allow(dead_code)]

use lava_bc::generator::GeneratorConfig;
use lava_bc::{fit_generated, FitConfig, Planner, PlannerConfig, TrajectoryLibrary};
use lava_config::{ControllerConfig, SimConfig};
use lava_controller::executor::{Executor, ExecutorOutput, PlanHandoff, PlanWorker};
use lava_controller::link::RobotState;
use lava_controller::safety::{SafetyFilter, SafetyOutput};
use lava_msg::{Header, PrimitiveCommand};
use lava_sim::arm::Arm;
use std::sync::{Arc, OnceLock};

/// Virtual start time, ns (well above any command age).
pub const T0_NS: u64 = 100_000_000_000;

/// A library fitted in memory on 6 generated demos per family (fitted once per test binary).
pub fn library() -> TrajectoryLibrary {
    static LIB: OnceLock<TrajectoryLibrary> = OnceLock::new();
    LIB.get_or_init(|| {
        fit_generated(7, 6, &GeneratorConfig::default(), &FitConfig::default()).unwrap()
    })
    .clone()
}

/// Executor + worker + filter + simulated arm.
pub struct Rig {
    pub cfg: ControllerConfig,
    pub executor: Executor,
    pub worker: PlanWorker,
    pub handoff: Arc<PlanHandoff>,
    pub filter: SafetyFilter,
    pub arm: Arm,
    pub now_ns: u64,
    pub ticks: u64,
    /// Targets the simulator's own check refused.
    pub sim_violations: u64,
    /// Ticks the rig sent a stop.
    pub stops: u64,
    pub state: RobotState,
}

impl Rig {
    pub fn new() -> Rig {
        Rig::with_config(ControllerConfig::default())
    }

    pub fn with_config(cfg: ControllerConfig) -> Rig {
        let planner = Planner::new(library(), PlannerConfig::default()).unwrap();
        let worker = PlanWorker::new(planner, cfg.executor.lift_height);
        let handoff = Arc::new(worker.new_handoff());
        let executor = Executor::new(cfg.executor, cfg.servo.period_s, handoff.clone());
        let filter = SafetyFilter::new(cfg.limits, cfg.servo.period_s);
        let arm = Arm::new(&SimConfig::default());
        let mut rig = Rig {
            cfg,
            executor,
            worker,
            handoff,
            filter,
            arm,
            now_ns: T0_NS,
            ticks: 0,
            sim_violations: 0,
            stops: 0,
            state: RobotState::default(),
        };
        rig.refresh_state();
        rig
    }

    fn refresh_state(&mut self) {
        self.state.actual_q = self.arm.q();
        self.state.actual_qd = self.arm.qd();
        self.state.robot_mode = 7;
        self.state.safety_mode = 1;
        self.state.runtime_state = 2;
        self.state.program_state = 1;
    }

    /// One tick; the worker serves the handoff before the step when `serve` is set.
    pub fn tick_with(&mut self, cmd: Option<&PrimitiveCommand>, serve: bool) -> SafetyOutput {
        if serve {
            self.worker.serve(&self.handoff);
        }
        self.now_ns += (self.cfg.servo.period_s * 1e9) as u64;
        self.ticks += 1;
        let out: ExecutorOutput = self.executor.step(self.now_ns, &self.state, cmd);
        let safe = self.filter.filter(&self.state, out);
        match safe {
            SafetyOutput::Servo(q) => {
                let t = self.cfg.servo.period_s;
                if self.arm.check_target(&q, t).is_err() {
                    self.sim_violations += 1;
                }
                self.arm.servo(q, t, self.cfg.servo.lookahead_time);
            }
            SafetyOutput::Stop => {
                self.stops += 1;
                self.arm.stop(self.cfg.servo.stop_deceleration);
            }
        }
        self.arm.step();
        self.refresh_state();
        safe
    }

    pub fn tick(&mut self, cmd: Option<&PrimitiveCommand>) -> SafetyOutput {
        self.tick_with(cmd, true)
    }

    /// Ticks (with heartbeats every 50 ticks) until `until` holds or `max` ticks pass.
    pub fn run_until(&mut self, max: u64, mut until: impl FnMut(&Rig) -> bool) -> bool {
        for _ in 0..max {
            if until(self) {
                return true;
            }
            let hb = self
                .ticks
                .is_multiple_of(50)
                .then(|| PrimitiveCommand::heartbeat(self.header(0)));
            self.tick(hb.as_ref());
        }
        until(self)
    }

    /// A header captured now.
    pub fn header(&self, sequence: u64) -> Header {
        Header {
            sequence,
            capture_ns: self.now_ns,
            publish_ns: self.now_ns,
        }
    }
}
