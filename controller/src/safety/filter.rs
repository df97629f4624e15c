//! [`SafetyFilter`]: checks every target, brings the arm to a controlled stop on a
//! violation, and latches faults.
//!
//! States: *normal* (targets pass through when they are within the limits), *stopping*
//! (each joint's speed is brought to zero at its acceleration limit from the last target
//! sent; those targets are streamed), *faulted* (nothing is streamed: the loop sends servo
//! stop). Stopping and faulted never go back to normal.

use super::check::{check_target, Violation};
use crate::executor::ExecutorOutput;
use crate::link::RobotState;
use lava_config::SafetyLimits;
use lava_kinematics::Ur5e;
use lava_msg::FaultCode;
use lava_rtde::robot_modes::{
    SAFETY_MODE_PROTECTIVE_STOP, SAFETY_MODE_ROBOT_EMERGENCY_STOP,
    SAFETY_MODE_SYSTEM_EMERGENCY_STOP,
};

/// What to send this tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SafetyOutput {
    /// Send this servo target.
    Servo([f64; 6]),
    /// Send no target: stop the servo (or send nothing if the link is down).
    Stop,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Phase {
    Normal,
    Stopping,
    Faulted,
}

/// The safety filter (one per control loop).
#[derive(Debug, Clone)]
pub struct SafetyFilter {
    limits: SafetyLimits,
    arm: Ur5e,
    dt: f64,
    phase: Phase,
    prev: Option<([f64; 6], [f64; 6])>,
    fault: FaultCode,
    violation: Option<Violation>,
}

impl SafetyFilter {
    /// A filter for `limits` at servo period `dt` s.
    pub fn new(limits: SafetyLimits, dt: f64) -> Self {
        SafetyFilter {
            limits,
            arm: Ur5e::with_tool_length(limits.tool_length),
            dt,
            phase: Phase::Normal,
            prev: None,
            fault: FaultCode::None,
            violation: None,
        }
    }

    /// The latched fault (`FaultCode::None` if none).
    pub fn fault(&self) -> FaultCode {
        self.fault
    }

    /// The violation that started a controlled stop, if any.
    pub fn violation(&self) -> Option<Violation> {
        self.violation
    }

    /// True while stopping (controlled deceleration).
    pub fn is_stopping(&self) -> bool {
        self.phase == Phase::Stopping
    }

    /// True once faulted.
    pub fn is_faulted(&self) -> bool {
        self.phase == Phase::Faulted
    }

    /// Latches a fault from outside (stale state, lost connection): stop at once.
    pub fn latch(&mut self, fault: FaultCode) {
        if self.fault == FaultCode::None {
            self.fault = fault;
        }
        self.phase = Phase::Faulted;
    }

    /// Begins a controlled stop from outside (the link did not take a target): from the last
    /// target sent, the arm is brought to rest at the acceleration limits, then the filter is
    /// faulted. A stop or fault already under way is left as it is.
    pub fn stop_controlled(&mut self, fault: FaultCode) {
        if self.phase == Phase::Normal {
            self.phase = Phase::Stopping;
        }
        if self.fault == FaultCode::None {
            self.fault = fault;
        }
    }

    /// Filters one executor output against the newest robot state.
    pub fn filter(&mut self, state: &RobotState, proposed: ExecutorOutput) -> SafetyOutput {
        if self.phase == Phase::Faulted {
            return SafetyOutput::Stop;
        }
        if !state.is_operational() {
            let fault = match state.safety_mode {
                SAFETY_MODE_PROTECTIVE_STOP => FaultCode::ProtectiveStop,
                SAFETY_MODE_ROBOT_EMERGENCY_STOP | SAFETY_MODE_SYSTEM_EMERGENCY_STOP => {
                    FaultCode::EmergencyStop
                }
                _ => FaultCode::RobotNotRunning,
            };
            self.latch(fault);
            return SafetyOutput::Stop;
        }
        let (prev_q, prev_v) = self.prev.unwrap_or((state.actual_q, [0.0; 6]));
        if self.phase == Phase::Normal {
            let Some(q) = proposed.target() else {
                self.latch(FaultCode::RobotNotRunning);
                return SafetyOutput::Stop;
            };
            match check_target(&self.limits, &self.arm, self.dt, &q, &prev_q, &prev_v) {
                Ok(v) => {
                    self.prev = Some((q, v));
                    return SafetyOutput::Servo(q);
                }
                Err(violation) => {
                    self.violation = Some(violation);
                    self.fault = FaultCode::SafetyLimit;
                    self.phase = Phase::Stopping;
                }
            }
        }
        self.stopping_step(prev_q, prev_v)
    }

    /// One tick of the controlled stop from the last target sent.
    fn stopping_step(&mut self, prev_q: [f64; 6], prev_v: [f64; 6]) -> SafetyOutput {
        let mut q = prev_q;
        let mut v = prev_v;
        let mut moving = false;
        let l = &self.limits.joints;
        let bounds = l.max_acceleration.iter().zip(l.lower.iter().zip(&l.upper));
        for (((qj, vj), q0), (amax, (lo, hi))) in
            q.iter_mut().zip(v.iter_mut()).zip(&prev_q).zip(bounds)
        {
            let dv = amax * self.dt;
            *vj = if *vj > dv {
                *vj - dv
            } else if *vj < -dv {
                *vj + dv
            } else {
                0.0
            };
            moving |= *vj != 0.0;
            // Never decelerate past a position limit: clamp (the speed limit still holds).
            *qj = (q0 + *vj * self.dt).max(*lo).min(*hi);
        }
        self.prev = Some((q, v));
        if !moving {
            self.phase = Phase::Faulted;
        }
        SafetyOutput::Servo(q)
    }
}
