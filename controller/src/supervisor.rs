//! `lava-controller run`'s supervisor, on the main thread (never the real-time one): it starts
//! the 500 Hz loop on its own thread ([`crate::rt::control_loop`]) and carries out the
//! operator's [`OperatorAction::Unlock`], the in-process recovery from a latched stop:
//!
//! 1. only a latched `ProtectiveStop` or `OperatorStop` is recovered (an emergency stop needs
//!    the button released and the arm powered on at the robot; every other fault needs its
//!    cause found, and a restart of the controller);
//! 2. for a protective stop, `unlock protective stop` goes to the robot's dashboard while the
//!    latched loop still holds the link (a refused unlock changes nothing: the controller
//!    stays latched and says why; a real UR refuses for 5 s after the stop, so it is asked
//!    again for [`UNLOCK_PATIENCE`]);
//! 3. the latched loop is ended and joined, its control program closed (an operator stop) or
//!    already gone (a protective stop ends the robot's program);
//! 4. a new loop starts with a new executor and safety filter, exactly as a restarted
//!    controller would: it arms a new control program, goes to the observation pose and waits
//!    for vision's next command. It never resumes the half-done primitive.
//!
//! Invariants: an unlock is acted on once (by its sequence); nothing here runs on, waits on
//! or locks anything the real-time thread uses (the two share only atomics and the plan
//! handoff, which the supervisor touches only after the old loop's thread has been joined).

use crate::executor::{Executor, PlanHandoff};
use crate::link::dashboard::Dashboard;
use crate::link::{LinkError, RobotLink};
use crate::rt::control_loop::{self, ControlLoopStartError, LoopParts, LoopSummary};
use crate::rt::ring::{RingProducer, RING_TICKS};
use crate::rt::tick::{TickCore, TickRecord};
use crate::safety::SafetyFilter;
use lava_config::ControllerConfig;
use lava_msg::operator::{OperatorAction, OperatorCommand};
use lava_msg::ports::{self, IpcNode, IpcSubscriber, PortOpenError};
use lava_msg::FaultCode;
use std::net::SocketAddr;
use std::sync::atomic::{AtomicBool, AtomicU32, Ordering};
use std::sync::Arc;
use std::thread::JoinHandle;
use std::time::{Duration, Instant};
use thiserror::Error;

/// How long a refused `unlock protective stop` is asked again.
pub const UNLOCK_PATIENCE: Duration = Duration::from_secs(10);
/// How long a new loop may find the robot not ready yet after an unlock.
const READY_PATIENCE: Duration = Duration::from_secs(5);
/// How long the planner may take to finish a plan the ended loop asked for.
const PLANNER_PATIENCE: Duration = Duration::from_secs(5);

/// Why the supervisor could not start.
#[derive(Debug, Error)]
pub enum SupervisorStartError {
    /// Its operator subscriber could not be opened.
    #[error(transparent)]
    Port(#[from] PortOpenError),
    /// The real-time thread could not be spawned.
    #[error("cannot spawn the real-time thread: {0}")]
    Spawn(std::io::Error),
}

/// Why an unlock was not carried out (the controller stays as it was).
#[derive(Debug, Error)]
pub enum UnlockError {
    /// Nothing is latched.
    #[error("nothing to unlock: the controller is not stopped")]
    NotLatched,
    /// A fault an unlock does not clear.
    #[error("fault {fault:?} is not unlocked from here: {hint}")]
    NotRecoverable {
        /// The fault.
        fault: FaultCode,
        /// What to do instead.
        hint: &'static str,
    },
    /// The robot's dashboard refused or could not be reached.
    #[error("the robot did not unlock its protective stop: {0}")]
    Dashboard(LinkError),
    /// The real-time thread could not be spawned again.
    #[error("cannot spawn the real-time thread: {0}")]
    Spawn(std::io::Error),
    /// The latched loop's thread panicked: nothing to hand the ring back.
    #[error("the real-time thread panicked")]
    LoopPanicked,
    /// The planner kept a plan the ended loop asked for.
    #[error("the planner thread did not hand the plan buffers back")]
    PlannerBusy,
    /// The new loop did not start.
    #[error("the control loop did not start again: {0}")]
    Restart(ControlLoopStartError),
}

/// What the loop thread hands back.
type LoopResult = (
    Result<(RobotLink, LoopSummary), ControlLoopStartError>,
    RingProducer<TickRecord, RING_TICKS>,
);

/// What every loop is made from.
#[derive(Debug, Clone)]
pub struct LoopRecipe {
    /// The configuration.
    pub cfg: ControllerConfig,
    /// The plan handoff (one executor at a time uses it).
    pub handoff: Arc<PlanHandoff>,
    /// The command service's name.
    pub command_service: String,
    /// The operator command service's name.
    pub operator_service: String,
    /// Fail instead of warning when real-time set-up fails.
    pub require_rt: bool,
}

struct Running {
    thread: Option<JoinHandle<LoopResult>>,
    stop: Arc<AtomicBool>,
    started: Arc<AtomicBool>,
    fault: Arc<AtomicU32>,
}

/// The supervisor (see the module docs).
pub struct Supervisor {
    recipe: LoopRecipe,
    running: Running,
    _node: IpcNode,
    operator: IpcSubscriber<OperatorCommand>,
    last_operator: u64,
    earlier: LoopSummary,
    /// Recoveries carried out.
    pub rearms: u32,
}

impl std::fmt::Debug for Supervisor {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Supervisor")
            .field("rearms", &self.rearms)
            .field("last_operator", &self.last_operator)
            .finish_non_exhaustive()
    }
}

fn spawn_loop(
    recipe: &LoopRecipe,
    mut ring: RingProducer<TickRecord, RING_TICKS>,
) -> std::io::Result<Running> {
    let cfg = &recipe.cfg;
    let executor = Executor::new(cfg.executor, cfg.servo.period_s, recipe.handoff.clone());
    let filter = SafetyFilter::new(cfg.limits, cfg.servo.period_s);
    let stop = Arc::new(AtomicBool::new(false));
    let started = Arc::new(AtomicBool::new(false));
    let fault = Arc::new(AtomicU32::new(FaultCode::None as u32));
    let parts = LoopParts {
        core: TickCore::new(executor, filter),
        cfg: cfg.clone(),
        stop: stop.clone(),
        started: started.clone(),
        fault: fault.clone(),
        command_service: recipe.command_service.clone(),
        operator_service: recipe.operator_service.clone(),
        require_rt: recipe.require_rt,
    };
    let thread = std::thread::Builder::new()
        .name("lava-rt".to_owned())
        .spawn(move || {
            let result = control_loop::run(parts, &mut ring);
            (result, ring)
        })?;
    Ok(Running {
        thread: Some(thread),
        stop,
        started,
        fault,
    })
}

impl Supervisor {
    /// Opens the supervisor's operator subscriber, then starts the first loop.
    pub fn start(
        recipe: LoopRecipe,
        ring: RingProducer<TickRecord, RING_TICKS>,
    ) -> Result<Supervisor, SupervisorStartError> {
        let node = ports::node()?;
        let operator = ports::subscriber::<OperatorCommand>(&node, &recipe.operator_service)?;
        let running = spawn_loop(&recipe, ring).map_err(SupervisorStartError::Spawn)?;
        Ok(Supervisor {
            recipe,
            running,
            _node: node,
            operator,
            last_operator: 0,
            earlier: LoopSummary::default(),
            rearms: 0,
        })
    }

    /// Whether the current loop has opened the link and ticks.
    pub fn started(&self) -> bool {
        self.running.started.load(Ordering::Relaxed)
    }

    /// Whether the current loop's thread has ended (it failed to start, or panicked).
    pub fn finished(&self) -> bool {
        self.running.thread.as_ref().is_none_or(|t| t.is_finished())
    }

    /// The fault the current loop is latched in.
    pub fn fault(&self) -> FaultCode {
        FaultCode::from_wire(self.running.fault.load(Ordering::Relaxed)).unwrap_or(FaultCode::None)
    }

    /// Reads the operator's commands and carries out a new unlock.
    pub fn poll(&mut self) {
        let mut unlock = false;
        while let Ok(Some(sample)) = self.operator.receive() {
            let op = *sample.payload();
            if op.header.sequence > self.last_operator || op.header.sequence == 0 {
                self.last_operator = op.header.sequence;
                unlock |= OperatorAction::from_wire(op.action) == Some(OperatorAction::Unlock);
            }
        }
        if !unlock {
            return;
        }
        tracing::info!("the operator asks to unlock (fault {:?})", self.fault());
        match self.unlock() {
            Ok(()) => tracing::info!(
                "re-armed: a new control program runs; the arm returns to the observation pose"
            ),
            Err(e) => tracing::warn!("unlock not carried out: {e}"),
        }
    }

    /// The recovery of the module docs.
    pub fn unlock(&mut self) -> Result<(), UnlockError> {
        let fault = self.fault();
        match fault {
            FaultCode::None => return Err(UnlockError::NotLatched),
            FaultCode::ProtectiveStop => {
                unlock_on_dashboard(&self.recipe.cfg).map_err(UnlockError::Dashboard)?;
            }
            FaultCode::OperatorStop => {}
            FaultCode::EmergencyStop => {
                return Err(UnlockError::NotRecoverable {
                    fault,
                    hint: "release the emergency stop, power on and release the brakes at the robot, then restart the controller",
                })
            }
            _ => {
                return Err(UnlockError::NotRecoverable {
                    fault,
                    hint: "find the cause, then restart the controller",
                })
            }
        }
        let ring = self.end_loop(fault == FaultCode::OperatorStop);
        self.rearm(ring)?;
        self.rearms += 1;
        Ok(())
    }

    /// Stops and joins the current loop; closes its control program when asked (the robot
    /// ended it already after a protective stop). Returns the ring.
    fn end_loop(&mut self, close_program: bool) -> Option<RingProducer<TickRecord, RING_TICKS>> {
        self.running.stop.store(true, Ordering::SeqCst);
        let (result, ring) = wait_for(&mut self.running)?;
        if let Ok((link, summary)) = result {
            self.earlier = add(&self.earlier, &summary);
            if close_program {
                if let Err(e) = link.close(self.recipe.cfg.robot.timeout) {
                    tracing::warn!("closing the stopped control program: {e}");
                }
            }
        }
        Some(ring)
    }

    /// Starts a new loop, patient for [`READY_PATIENCE`] with a robot that is not ready yet.
    fn rearm(
        &mut self,
        ring: Option<RingProducer<TickRecord, RING_TICKS>>,
    ) -> Result<(), UnlockError> {
        let Some(mut ring) = ring else {
            return Err(UnlockError::LoopPanicked);
        };
        if !self.recipe.handoff.reclaim(PLANNER_PATIENCE) {
            return Err(UnlockError::PlannerBusy);
        }
        let until = Instant::now() + READY_PATIENCE;
        loop {
            self.running = spawn_loop(&self.recipe, ring).map_err(UnlockError::Spawn)?;
            while !self.started() && !self.finished() {
                std::thread::sleep(Duration::from_millis(5));
            }
            if self.started() {
                return Ok(());
            }
            let Some((result, back)) = wait_for(&mut self.running) else {
                return Err(UnlockError::LoopPanicked);
            };
            ring = back;
            match result {
                Err(ControlLoopStartError::Link {
                    source: LinkError::RobotNotReady { .. },
                    ..
                }) if Instant::now() < until => std::thread::sleep(Duration::from_millis(250)),
                Err(e) => return Err(UnlockError::Restart(e)),
                Ok(_) => return Ok(()),
            }
        }
    }

    /// Ends the current loop and returns what it handed back, with the summary of every
    /// loop this run started.
    pub fn finish(mut self) -> Option<(Result<RobotLink, ControlLoopStartError>, LoopSummary)> {
        self.running.stop.store(true, Ordering::SeqCst);
        let (result, _ring) = wait_for(&mut self.running)?;
        Some(match result {
            Ok((link, summary)) => (Ok(link), add(&self.earlier, &summary)),
            Err(e) => (Err(e), self.earlier.clone()),
        })
    }
}

/// Joins the loop's thread (None: it panicked, or was joined already).
fn wait_for(running: &mut Running) -> Option<LoopResult> {
    running.thread.take()?.join().ok()
}

fn add(a: &LoopSummary, b: &LoopSummary) -> LoopSummary {
    LoopSummary {
        rt: b.rt.clone(),
        ticks: a.ticks + b.ticks,
        overruns: a.overruns + b.overruns,
        send_stalls: a.send_stalls + b.send_stalls,
        fault: b.fault,
    }
}

/// `unlock protective stop` on the robot's dashboard, asked again for [`UNLOCK_PATIENCE`]
/// while the robot refuses (a real UR refuses for 5 s after the stop).
fn unlock_on_dashboard(cfg: &ControllerConfig) -> Result<(), LinkError> {
    let r = &cfg.robot;
    let addr = SocketAddr::from((r.host, r.dashboard_port));
    let until = Instant::now() + UNLOCK_PATIENCE;
    let mut dashboard = Dashboard::connect(addr, r.timeout)?;
    loop {
        match dashboard.unlock_protective_stop() {
            Ok(()) => return Ok(()),
            Err(LinkError::UnexpectedReply { got, .. })
                if Instant::now() < until && !got.to_lowercase().contains("emergency") =>
            {
                tracing::info!("the robot answered {got:?}: asking again");
                std::thread::sleep(Duration::from_millis(500));
            }
            Err(e) => return Err(e),
        }
    }
}
