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
use lava_sim::arm::{Arm, ServoLaw};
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
        let worker = PlanWorker::new(planner, &cfg.executor);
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
                let servo = &self.cfg.servo;
                self.arm
                    .servo(q, ServoLaw::new(servo.gain, servo.lookahead_time));
            }
            SafetyOutput::Stop => {
                self.stops += 1;
                self.arm.stop(self.cfg.servo.stop_deceleration);
            }
        }
        if self.arm.step().is_err() {
            self.sim_violations += 1;
        }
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

/// An RTDE link to an in-memory simulator (the real server session and robot, no sockets)
/// with LAVA's control program running on it.
pub fn memory_link(
    cfg: &ControllerConfig,
) -> (
    std::rc::Rc<std::cell::RefCell<lava_sim::memory::MemoryServer>>,
    lava_controller::link::RtdeClient<lava_sim::memory::MemoryStream>,
) {
    use lava_sim::memory::{MemoryServer, MemoryStream};
    let server = std::rc::Rc::new(std::cell::RefCell::new(MemoryServer::new(
        SimConfig::default(),
    )));
    let stream = MemoryStream::connect(&server);
    let link = lava_controller::link::RtdeClient::over(
        stream,
        std::time::Duration::from_secs(2),
        1.0 / cfg.servo.period_s,
    )
    .unwrap();
    let script = lava_controller::link::control_program::render(&cfg.servo);
    server
        .borrow_mut()
        .shared
        .robot
        .load_script(&script)
        .unwrap();
    // The program arms on its first pass (the command register holds "none").
    server.borrow_mut().shared.robot.step();
    (server, link)
}

/// A whole control loop without sockets: the in-memory simulator and link, executor, safety
/// filter and a real planner thread, and real iceoryx2 command ports (this process is
/// vision). The test drives the periods ([`LoopRig::vision_and_robot`]) and the ticks.
pub struct LoopRig {
    pub server: std::rc::Rc<std::cell::RefCell<lava_sim::memory::MemoryServer>>,
    pub link: lava_controller::link::RtdeClient<lava_sim::memory::MemoryStream>,
    pub core: lava_controller::rt::tick::TickCore,
    pub tick: lava_controller::rt::loop_tick::LoopTick,
    pub commands: lava_controller::rt::loop_tick::CommandPorts,
    publisher: lava_msg::ports::IpcPublisher<PrimitiveCommand>,
    operator: lava_msg::ports::IpcPublisher<lava_msg::operator::OperatorCommand>,
    _node: lava_msg::ports::IpcNode,
    stop: Arc<std::sync::atomic::AtomicBool>,
    planner: Option<std::thread::JoinHandle<()>>,
    seq: u64,
    periods: u64,
    /// While the operator's pause stands: the periods the executor has held it.
    pause_held: Option<u64>,
}

impl LoopRig {
    /// A rig whose command service is private to this process and `name`.
    pub fn new(name: &str) -> LoopRig {
        use iceoryx2::port::update_connections::UpdateConnections;
        use lava_msg::{ports, service};
        let mut cfg = ControllerConfig::default();
        cfg.executor.plan_timeout = std::time::Duration::from_secs(60);
        let (server, link) = memory_link(&cfg);
        let rig = Rig::with_config(cfg.clone());
        let stop = Arc::new(std::sync::atomic::AtomicBool::new(false));
        let planner = rig
            .worker
            .clone()
            .spawn(rig.handoff.clone(), stop.clone())
            .unwrap();
        let service = service::scoped(
            &format!("{name}-{}", std::process::id()),
            service::PRIMITIVE_COMMAND,
        );
        let operator_service = service::scoped(
            &format!("{name}-{}", std::process::id()),
            service::OPERATOR_COMMAND,
        );
        let node = ports::node().unwrap();
        let commands = ports::subscriber::<PrimitiveCommand>(&node, &service).unwrap();
        let publisher = ports::publisher::<PrimitiveCommand>(&node, &service).unwrap();
        let operator_in = ports::subscriber(&node, &operator_service).unwrap();
        let operator = ports::publisher(&node, &operator_service).unwrap();
        // As the control loop does before its first tick: connect the ports.
        commands.update_connections().unwrap();
        operator_in.update_connections().unwrap();
        let commands = lava_controller::rt::loop_tick::CommandPorts {
            commands,
            operator: operator_in,
        };
        LoopRig {
            server,
            link,
            core: lava_controller::rt::tick::TickCore::new(rig.executor, rig.filter),
            tick: lava_controller::rt::loop_tick::LoopTick::new(&cfg),
            commands,
            publisher,
            operator,
            _node: node,
            stop,
            planner: Some(planner),
            seq: 0,
            periods: 0,
            pause_held: None,
        }
    }

    /// The world's side of one period: the simulator steps, and vision sends a direct scoop
    /// while the controller waits (heartbeats otherwise). Returns the wall time of the tick.
    pub fn vision_and_robot(&mut self) -> u64 {
        use lava_msg::ControllerState;
        self.server.borrow_mut().step().unwrap();
        self.periods += 1;
        let now = lava_msg::clock::now_ns();
        let state = self.core.executor.state();
        if state == ControllerState::Planning {
            // The planner thread plans in real time; the loop must not outrun it.
            std::thread::sleep(std::time::Duration::from_micros(200));
        }
        if state == ControllerState::WaitCommand || self.periods.is_multiple_of(50) {
            let h = |sequence| Header {
                sequence,
                capture_ns: now,
                publish_ns: now,
            };
            let cmd = if state == ControllerState::WaitCommand {
                self.seq += 1;
                PrimitiveCommand::direct_scoop(h(self.seq), 0.03)
            } else {
                PrimitiveCommand::heartbeat(h(0))
            };
            self.publisher.send_copy(cmd).unwrap();
        }
        // The operator pauses now and then and resumes once the executor has held the pause
        // (Paused, at the observation pose) for 200 periods: a pause that ended before the
        // primitive under way did was never taken, so whether a test saw one depended on
        // the cycle's timing.
        use lava_msg::operator::{OperatorAction, OperatorCommand};
        let action = match self.pause_held {
            None if self.periods % 1000 == 500 => {
                self.pause_held = Some(0);
                Some(OperatorAction::Pause)
            }
            Some(held) if held >= 200 => {
                self.pause_held = None;
                Some(OperatorAction::Resume)
            }
            Some(held) => {
                if state == ControllerState::Paused {
                    self.pause_held = Some(held + 1);
                }
                None
            }
            None => None,
        };
        if let Some(action) = action {
            let op = OperatorCommand {
                header: Header {
                    sequence: self.periods,
                    capture_ns: now,
                    publish_ns: now,
                },
                action: action as u32,
                reserved: 0,
            };
            self.operator.send_copy(op).unwrap();
        }
        now
    }

    /// One whole loop tick at `now`.
    pub fn tick(&mut self, now: u64) -> lava_controller::rt::tick::TickRecord {
        self.tick
            .tick(&mut self.link, &mut self.core, &mut self.commands, now, now)
    }
}

impl Drop for LoopRig {
    fn drop(&mut self) {
        self.stop.store(true, std::sync::atomic::Ordering::Relaxed);
        if let Some(t) = self.planner.take() {
            let _ = t.join();
        }
    }
}
