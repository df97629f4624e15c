//! The simulated UR5e controller as a deterministic step function.
//!
//! Owns everything a client can observe: the arm, the registers, the robot, safety and runtime
//! modes, the running control program and the counters the tests read. [`Robot::step`]
//! advances exactly one control period; the real-time server calls it at 500 Hz on a wall
//! clock, tests and evaluation call it on a virtual clock. Given the same inputs in the same
//! ticks, two robots produce identical states.
//!
//! Invariants: a servo target reaches the arm only if it passed [`Arm::check_target`]; a
//! refused one, or a joint deviating too far from its target ([`Arm::step`]), puts the robot
//! in protective stop (safety mode 3), which only
//! [`Robot::unlock_protective_stop`] clears. An emergency stop ([`Robot::emergency_stop`],
//! safety mode 7) stops the program, brakes the arm and cuts its power (robot mode 3); the
//! operator releases the button, powers on (mode 5) and releases the brakes (mode 7), in that
//! order, and unlocking a protective stop does nothing to it. The program runs (runtime state
//! 2) only after a recognised script was loaded while the robot runs (mode 7) in safety
//! mode normal.

use crate::arm::{Arm, ServoLaw, TargetViolation};
use crate::program::{ProgramKind, ScriptRefusal};
use crate::registers::Registers;
use lava_config::SimConfig;
use lava_rtde::register_protocol::{
    cmd, state, ServoJ, ARGUMENT_REGISTER, COMMAND_REGISTER, STATE_REGISTER,
};
use lava_rtde::robot_modes::{
    ROBOT_MODE_IDLE, ROBOT_MODE_POWER_OFF, ROBOT_MODE_RUNNING, ROBOT_STATUS_POWER_ON,
    ROBOT_STATUS_PROGRAM_RUNNING, RUNTIME_PLAYING, RUNTIME_STOPPED, SAFETY_MODE_NORMAL,
    SAFETY_MODE_PROTECTIVE_STOP, SAFETY_MODE_ROBOT_EMERGENCY_STOP, SAFETY_STATUS_EMERGENCY_STOPPED,
    SAFETY_STATUS_NORMAL, SAFETY_STATUS_PROTECTIVE_STOPPED, SAFETY_STATUS_ROBOT_EMERGENCY_STOPPED,
};

/// One servoj target as a client sent it (the register protocol's command).
pub type ServoTarget = ServoJ;

/// Targets that can arrive within one period (more are dropped and counted). A loaded host
/// can stall the simulator's clock for tens of milliseconds while a client keeps streaming;
/// 256 targets are half a second at 500 Hz.
const QUEUE: usize = 256;

/// Counters for tests and the dashboard's `sim stats`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Counters {
    /// Servo targets received.
    pub targets: u64,
    /// Servo targets refused for breaking a limit.
    pub violations: u64,
    /// Protective stops.
    pub protective_stops: u64,
    /// Emergency stops.
    pub emergency_stops: u64,
    /// Programs stopped by their watchdog.
    pub watchdog_stops: u64,
    /// Scripts refused.
    pub scripts_refused: u64,
    /// Programs started.
    pub programs_started: u64,
    /// Targets dropped because more than the queue arrived in one period.
    pub targets_dropped: u64,
    /// RTDE connections closed for a protocol error (a malformed or truncated package, a
    /// set-up that breaks the protocol).
    pub protocol_errors: u64,
}

/// A running control program and its protocol state.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Running {
    kind: ProgramKind,
    /// A one-shot command ran and waits for the client's clear.
    awaiting_clear: bool,
    /// Watchdog period in ticks, once set.
    watchdog_ticks: Option<u64>,
    /// The program has seen the command register at NONE since it started (LAVA's program
    /// acts on no command before that; ur_rtde's is armed from the start).
    armed: bool,
}

/// The simulated controller.
#[derive(Debug, Clone)]
pub struct Robot {
    cfg: SimConfig,
    tick: u64,
    arm: Arm,
    /// Registers (public: the RTDE sessions read and write them).
    pub registers: Registers,
    robot_mode: i32,
    safety_mode: i32,
    /// The emergency-stop button is pressed (released by the operator).
    emergency_stop_pressed: bool,
    program: Option<Running>,
    queue: heapless::Vec<ServoTarget, QUEUE>,
    counters: Counters,
    last_violation: Option<TargetViolation>,
}

impl Robot {
    /// A robot at home, running, safety normal, no program.
    pub fn new(cfg: SimConfig) -> Robot {
        let arm = Arm::new(&cfg);
        Robot {
            cfg,
            tick: 0,
            arm,
            registers: Registers::default(),
            robot_mode: ROBOT_MODE_RUNNING,
            safety_mode: SAFETY_MODE_NORMAL,
            emergency_stop_pressed: false,
            program: None,
            queue: heapless::Vec::new(),
            counters: Counters::default(),
            last_violation: None,
        }
    }

    /// The configuration.
    pub fn config(&self) -> &SimConfig {
        &self.cfg
    }
    /// Ticks since start.
    pub fn tick(&self) -> u64 {
        self.tick
    }
    /// Seconds since start (the `timestamp` output).
    pub fn time(&self) -> f64 {
        self.tick as f64 * self.cfg.period_s
    }
    /// The arm.
    pub fn arm(&self) -> &Arm {
        &self.arm
    }
    /// `robot_mode`.
    pub fn robot_mode(&self) -> i32 {
        self.robot_mode
    }
    /// `safety_mode`.
    pub fn safety_mode(&self) -> i32 {
        self.safety_mode
    }
    /// `runtime_state`.
    pub fn runtime_state(&self) -> u32 {
        if self.program.is_some() {
            RUNTIME_PLAYING
        } else {
            RUNTIME_STOPPED
        }
    }
    /// The running program, if any.
    pub fn program(&self) -> Option<ProgramKind> {
        self.program.map(|p| p.kind)
    }
    /// The counters.
    pub fn counters(&self) -> Counters {
        self.counters
    }
    /// Counts an RTDE connection closed for a protocol error.
    pub fn note_protocol_error(&mut self) {
        self.counters.protocol_errors += 1;
    }
    /// Why the last target was refused.
    pub fn last_violation(&self) -> Option<TargetViolation> {
        self.last_violation
    }
    /// `robot_status_bits`: power on (unless powered off), and program running while a
    /// program runs.
    pub fn robot_status_bits(&self) -> u32 {
        let power = if self.robot_mode == ROBOT_MODE_POWER_OFF {
            0
        } else {
            ROBOT_STATUS_POWER_ON
        };
        if self.program.is_some() {
            power | ROBOT_STATUS_PROGRAM_RUNNING
        } else {
            power
        }
    }
    /// `safety_status_bits`: normal, protective stopped, or emergency stopped.
    pub fn safety_status_bits(&self) -> u32 {
        match self.safety_mode {
            SAFETY_MODE_PROTECTIVE_STOP => SAFETY_STATUS_PROTECTIVE_STOPPED,
            SAFETY_MODE_ROBOT_EMERGENCY_STOP => {
                SAFETY_STATUS_ROBOT_EMERGENCY_STOPPED | SAFETY_STATUS_EMERGENCY_STOPPED
            }
            _ => SAFETY_STATUS_NORMAL,
        }
    }

    /// Loads a script: a recognised program starts (unless protective-stopped), anything else
    /// is refused and the runtime state stays stopped.
    pub fn load_script(&mut self, script: &str) -> Result<ProgramKind, ScriptRefusal> {
        let kind = match crate::program::recognise(script) {
            Ok(k) => k,
            Err(e) => {
                self.counters.scripts_refused += 1;
                return Err(e);
            }
        };
        if self.safety_mode == SAFETY_MODE_PROTECTIVE_STOP {
            self.counters.scripts_refused += 1;
            return Err(ScriptRefusal::ProtectiveStop);
        }
        if self.robot_mode != ROBOT_MODE_RUNNING || self.safety_mode != SAFETY_MODE_NORMAL {
            self.counters.scripts_refused += 1;
            return Err(ScriptRefusal::NotRunning {
                robot_mode: self.robot_mode,
                safety_mode: self.safety_mode,
            });
        }
        let watchdog_ticks = match kind {
            ProgramKind::Lava(h) => Some(u64::from(h.watchdog_periods)),
            ProgramKind::UrRtde => None,
        };
        let armed = matches!(kind, ProgramKind::UrRtde);
        self.program = Some(Running {
            kind,
            awaiting_clear: false,
            watchdog_ticks,
            armed,
        });
        self.registers.int_written_at[COMMAND_REGISTER] = self.tick;
        self.registers.output.int[STATE_REGISTER] =
            if armed { state::READY } else { state::ARMING };
        self.counters.programs_started += 1;
        Ok(kind)
    }

    /// Stops the running program (dashboard `stop`, a watchdog, stop script).
    pub fn stop_program(&mut self) {
        if self.program.take().is_some() {
            self.arm.stop(self.stop_deceleration());
        }
        self.queue.clear();
    }

    /// Puts the robot in protective stop: the program ends, the arm brakes.
    pub fn protective_stop(&mut self, why: Option<TargetViolation>) {
        self.safety_mode = SAFETY_MODE_PROTECTIVE_STOP;
        self.last_violation = why.or(self.last_violation);
        self.counters.protective_stops += 1;
        self.program = None;
        self.queue.clear();
        self.arm.stop(self.cfg.max_acceleration);
    }

    /// Dashboard `unlock protective stop`: clears a protective stop; false (and nothing
    /// changes) while the robot is emergency stopped.
    pub fn unlock_protective_stop(&mut self) -> bool {
        if self.safety_mode == SAFETY_MODE_ROBOT_EMERGENCY_STOP {
            return false;
        }
        self.safety_mode = SAFETY_MODE_NORMAL;
        true
    }

    /// The emergency-stop button is pressed: the program ends, the arm brakes at its
    /// acceleration limit and loses power (robot mode POWER_OFF).
    pub fn emergency_stop(&mut self) {
        self.emergency_stop_pressed = true;
        self.safety_mode = SAFETY_MODE_ROBOT_EMERGENCY_STOP;
        self.robot_mode = ROBOT_MODE_POWER_OFF;
        self.counters.emergency_stops += 1;
        self.program = None;
        self.queue.clear();
        self.arm.stop(self.cfg.max_acceleration);
    }

    /// The operator releases the emergency-stop button: safety mode normal, the arm still
    /// without power.
    pub fn release_emergency_stop(&mut self) {
        if self.emergency_stop_pressed {
            self.emergency_stop_pressed = false;
            self.safety_mode = SAFETY_MODE_NORMAL;
        }
    }

    /// Dashboard `power on`: POWER_OFF -> IDLE unless the button is still pressed. False
    /// when it did nothing.
    pub fn power_on(&mut self) -> bool {
        if self.emergency_stop_pressed || self.robot_mode != ROBOT_MODE_POWER_OFF {
            return false;
        }
        self.robot_mode = ROBOT_MODE_IDLE;
        true
    }

    /// Dashboard `brake release`: IDLE -> RUNNING. False when it did nothing.
    pub fn brake_release(&mut self) -> bool {
        if self.robot_mode != ROBOT_MODE_IDLE {
            return false;
        }
        self.robot_mode = ROBOT_MODE_RUNNING;
        true
    }

    /// An input package wrote the command register (the watchdog's variable).
    pub fn note_command_written(&mut self) {
        self.registers.int_written_at[COMMAND_REGISTER] = self.tick;
    }

    /// Queues a servoj target that arrived in an input package; the program checks and applies
    /// it in order on its next pass.
    pub fn queue_servo_target(&mut self, target: ServoTarget) {
        self.counters.targets += 1;
        if self.queue.push(target).is_err() {
            self.counters.targets_dropped += 1;
        }
    }

    /// Advances one control period: program pass, then arm dynamics. A joint that falls
    /// too far behind its servo target protective-stops the robot.
    pub fn step(&mut self) {
        self.tick += 1;
        self.program_pass();
        if let Err(v) = self.arm.step() {
            self.counters.violations += 1;
            self.protective_stop(Some(v));
        }
    }

    fn stop_deceleration(&self) -> f64 {
        match self.program.map(|p| p.kind) {
            Some(ProgramKind::Lava(h)) => h.stop_deceleration,
            _ => 4.0,
        }
    }

    fn program_pass(&mut self) {
        let Some(mut running) = self.program else {
            self.queue.clear();
            return;
        };
        if let Some(ticks) = running.watchdog_ticks {
            if self
                .tick
                .saturating_sub(self.registers.int_written_at[COMMAND_REGISTER])
                > ticks
            {
                self.counters.watchdog_stops += 1;
                self.stop_program();
                return;
            }
        }
        if !running.armed {
            // LAVA's program: nothing left by an earlier session is carried out.
            self.queue.clear();
            if self.registers.input.int[COMMAND_REGISTER] == cmd::NONE {
                running.armed = true;
                self.registers.output.int[STATE_REGISTER] = state::READY;
            }
            self.program = Some(running);
            return;
        }
        // Targets that arrived before this pass's command belong to the stream it may end.
        self.apply_servo_queue();
        if self.program.is_none() {
            return;
        }
        let command = self.registers.input.int[COMMAND_REGISTER];
        let input = &self.registers.input;
        let out = &mut self.registers.output;
        match command {
            cmd::NONE => {
                running.awaiting_clear = false;
                out.int[STATE_REGISTER] = state::READY;
            }
            cmd::STOP_SCRIPT => {
                self.stop_program();
                return;
            }
            c if cmd::STREAMING.contains(&c) => out.int[STATE_REGISTER] = state::READY,
            _ if running.awaiting_clear => {}
            cmd::SERVO_STOP => {
                self.arm.stop(input.double[ARGUMENT_REGISTER]);
                running.awaiting_clear = true;
                out.int[STATE_REGISTER] = state::DONE;
            }
            cmd::SET_WATCHDOG => {
                let f = input.double[ARGUMENT_REGISTER];
                running.watchdog_ticks = (f.is_finite() && f > 0.0)
                    .then(|| (1.0 / (f * self.cfg.period_s)).ceil() as u64);
                running.awaiting_clear = true;
                out.int[STATE_REGISTER] = state::DONE;
            }
            _ => {
                // A command this simulator does not emulate completes at once.
                running.awaiting_clear = true;
                out.int[STATE_REGISTER] = state::DONE;
            }
        }
        self.program = Some(running);
    }

    fn apply_servo_queue(&mut self) {
        let kind = self.program.map(|p| p.kind);
        for i in 0..self.queue.len() {
            let Some(target) = self.queue.get(i).copied() else {
                break;
            };
            // LAVA's program servoes with its header's numbers; ur_rtde's takes each command's.
            let (t, law) = match kind {
                Some(ProgramKind::Lava(h)) => (h.period, ServoLaw::new(h.gain, h.lookahead)),
                _ => (target.t, ServoLaw::new(target.gain, target.lookahead)),
            };
            if let Err(v) = self.arm.check_target(&target.q, t) {
                self.counters.violations += 1;
                self.protective_stop(Some(v));
                return;
            }
            self.arm.servo(target.q, law);
        }
        self.queue.clear();
    }
}
