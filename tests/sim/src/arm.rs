//! The simulated arm's joint dynamics under `servoj`.
//!
//! Owns joint positions and velocities and how they follow servo targets.
//!
//! # The servo model
//! `servoj(q, a, v, t, lookahead_time, gain)` is modelled as the UR controller's servo law:
//!
//! 1. A target enters a delay line of `servo_delay_cycles` periods (the controller's
//!    pipeline); the delayed target is the *reference* `r` (reported as `target_q`).
//! 2. Each period every joint is driven by a proportional law on the reference, with the
//!    current velocity projected forward by the lookahead time:
//!    `qdd = gain * (r - (q + lookahead_time * qd))`.
//!    This is a second-order system with natural frequency `sqrt(gain)` and damping ratio
//!    `lookahead_time * sqrt(gain) / 2` (0.87 for the defaults 300 and 0.1 s). A ramp is
//!    followed exactly one lookahead time (plus the delay line) behind; a higher gain
//!    settles faster, a shorter lookahead lags less and damps less.
//! 3. The acceleration is clamped to `max_acceleration` and the velocity to `max_speed`
//!    (the UR5e's 180 deg/s on every joint), then positions are integrated (semi-implicit
//!    Euler); a joint stops at its position limit.
//!
//! `gain` and `lookahead_time` are taken from each servoj command, clamped to the ranges the
//! URScript manual gives (gain 100..2000, lookahead 0.03..0.2 s); `a` and `v` are unused, as
//! on the real controller. Without a fresh target the reference holds, so the arm settles on
//! the last one, as a real arm does when the next target is late.
//!
//! A protective stop happens where a real arm stops (the caller, [`crate::robot`], enforces
//! it): a target the servo law cannot follow, one that would need more than
//! `target_speed_factor * max_speed` from the previous target (a jump of a large fraction of a
//! radian in one period), or a deviation between the newest target and the actual joints
//! above `max_deviation` ([`Arm::step`] reports it). Velocity steps, sines and ramps are
//! followed with a lag, never stopped for.
//!
//! Sources: the speed limit is the UR5e data sheet's 180 deg/s; the gain and lookahead ranges
//! and their meaning are the URScript manual's (servoj); the acceleration bound, the stop
//! factor and the deviation bound are modelling choices (the real controller does not publish
//! them), set in `config/sim.toml`.
//!
//! Invariants: |qd| <= max_speed and |qdd| <= max_acceleration on every step; q stays within
//! the joint limit (targets outside it never enter: see [`Arm::check_target`], the same joint
//! check the controller's safety filter applies, `lava_kinematics::JointLimits`).

use lava_config::SimConfig;
use lava_kinematics::{JointLimits, JointViolation};

/// Joints of a UR arm.
pub const JOINTS: usize = 6;
/// Longest delay line in cycles.
const MAX_DELAY: usize = 64;
/// servoj's lookahead range, s (URScript manual).
pub const LOOKAHEAD_RANGE: (f64, f64) = (0.03, 0.2);
/// servoj's gain range (URScript manual).
pub const GAIN_RANGE: (f64, f64) = (100.0, 2000.0);

/// Why a servo target was refused, or servoing ended (the robot goes to protective stop).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TargetViolation {
    /// The target failed the shared joint check against the stream limits
    /// ([`Arm::stream_limits`]): not finite, beyond the joint range, or a jump the servo law
    /// cannot follow (`Velocity`).
    Refused(JointViolation),
    /// The actual joint fell too far behind the newest target.
    Deviation {
        /// Joint index.
        joint: usize,
        /// Target minus actual, rad.
        value: f64,
    },
}

impl std::fmt::Display for TargetViolation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            TargetViolation::Refused(JointViolation::Velocity { joint, value }) => write!(
                f,
                "joint {joint} target jumps at {value:.3} rad/s, beyond what servoj can follow"
            ),
            TargetViolation::Refused(v) => write!(f, "{v}"),
            TargetViolation::Deviation { joint, value } => write!(
                f,
                "joint {joint} deviates {value:.4} rad from its target, above the bound"
            ),
        }
    }
}

/// The servo law's parameters of one servoj command.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ServoLaw {
    /// Proportional gain, 1/s^2.
    pub gain: f64,
    /// Lookahead time, s.
    pub lookahead: f64,
}

impl ServoLaw {
    /// The law of a command, its parameters clamped to servoj's ranges.
    pub fn new(gain: f64, lookahead: f64) -> ServoLaw {
        let finite_or = |x: f64, d: f64| if x.is_finite() { x } else { d };
        ServoLaw {
            gain: finite_or(gain, GAIN_RANGE.0).clamp(GAIN_RANGE.0, GAIN_RANGE.1),
            lookahead: finite_or(lookahead, LOOKAHEAD_RANGE.1)
                .clamp(LOOKAHEAD_RANGE.0, LOOKAHEAD_RANGE.1),
        }
    }

    /// The acceleration the law asks of a joint at `q`, `qd` tracking `reference`.
    pub fn acceleration(&self, reference: f64, q: f64, qd: f64) -> f64 {
        self.gain * (reference - (q + self.lookahead * qd))
    }
}

/// How the joints are being driven.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Drive {
    /// Brakes on, nothing moves.
    Hold,
    /// Following the delayed servo reference.
    Servo(ServoLaw),
    /// Decelerating to rest at this rate.
    Stop { deceleration: f64 },
}

/// The arm.
#[derive(Debug, Clone)]
pub struct Arm {
    q: [f64; JOINTS],
    qd: [f64; JOINTS],
    qdd: [f64; JOINTS],
    reference: [f64; JOINTS],
    limits: JointLimits,
    stream: JointLimits,
    max_deviation: f64,
    period: f64,
    /// The targets of the last `delay_len + 1` periods, oldest first: the front is the
    /// reference.
    delay: heapless::Deque<[f64; JOINTS], MAX_DELAY>,
    delay_len: usize,
    newest: [f64; JOINTS],
    last_target: Option<[f64; JOINTS]>,
    drive: Drive,
}

impl Arm {
    /// An arm at rest at the configured home pose.
    pub fn new(cfg: &SimConfig) -> Arm {
        Arm {
            q: cfg.home_q,
            qd: [0.0; JOINTS],
            qdd: [0.0; JOINTS],
            reference: cfg.home_q,
            limits: JointLimits::symmetric(cfg.joint_limit, cfg.max_speed, cfg.max_acceleration),
            // Targets: any acceleration (the servo law filters it), jumps up to the factor.
            stream: JointLimits::symmetric(
                cfg.joint_limit,
                cfg.max_speed * cfg.target_speed_factor,
                f64::INFINITY,
            ),
            max_deviation: cfg.max_deviation,
            period: cfg.period_s,
            delay: heapless::Deque::new(),
            delay_len: cfg.servo_delay_cycles.min(MAX_DELAY - 1),
            newest: cfg.home_q,
            last_target: None,
            drive: Drive::Hold,
        }
    }

    /// Joint positions, rad.
    pub fn q(&self) -> [f64; JOINTS] {
        self.q
    }
    /// Joint velocities, rad/s.
    pub fn qd(&self) -> [f64; JOINTS] {
        self.qd
    }
    /// Joint accelerations of the last step, rad/s^2.
    pub fn qdd(&self) -> [f64; JOINTS] {
        self.qdd
    }
    /// The reference the joints are tracking now (the delayed servo target).
    pub fn reference(&self) -> [f64; JOINTS] {
        self.reference
    }
    /// The most recent servo target accepted.
    pub fn last_target(&self) -> Option<[f64; JOINTS]> {
        self.last_target
    }
    /// The joints' limits (what the dynamics keep to).
    pub fn limits(&self) -> JointLimits {
        self.limits
    }
    /// What a servo target is checked against: the joint range, and a speed from the
    /// previous target of `target_speed_factor` times the joint speed limit.
    pub fn stream_limits(&self) -> JointLimits {
        self.stream
    }
    /// The servo law in force, if servoing.
    pub fn servo_law(&self) -> Option<ServoLaw> {
        match self.drive {
            Drive::Servo(law) => Some(law),
            _ => None,
        }
    }
    /// True when every joint is at rest.
    pub fn at_rest(&self) -> bool {
        self.qd.iter().all(|v| v.abs() < 1e-9)
    }

    /// Checks whether a servo target arriving with servo time `t` can be followed, given the
    /// previous target (or, at the start of a stream, the arm's own position): the shared
    /// joint check against [`Arm::stream_limits`].
    pub fn check_target(&self, target: &[f64; JOINTS], t: f64) -> Result<(), TargetViolation> {
        let t = if t > 0.0 { t } else { self.period };
        let prev = self.last_target.unwrap_or(self.q);
        self.stream
            .check_target(target, &prev, &[0.0; JOINTS], t)
            .map(|_| ())
            .map_err(TargetViolation::Refused)
    }

    /// Accepts a checked servo target: it enters the delay line and the arm servoes with the
    /// command's gain and lookahead time.
    pub fn servo(&mut self, target: [f64; JOINTS], law: ServoLaw) {
        self.last_target = Some(target);
        if !matches!(self.drive, Drive::Servo(_)) {
            // A new stream starts from where the arm is.
            self.delay.clear();
            for _ in 0..self.delay_len {
                let _ = self.delay.push_back(self.q);
            }
        }
        self.newest = target;
        self.drive = Drive::Servo(law);
    }

    /// Decelerates to rest (stopj); the servo stream ends.
    pub fn stop(&mut self, deceleration: f64) {
        self.last_target = None;
        self.drive = Drive::Stop {
            deceleration: deceleration.clamp(0.1, self.limits.max_acceleration[0]),
        };
    }

    /// Advances one period. While servoing, a joint that ends the period further than
    /// `max_deviation` from the newest target is reported (the robot protective-stops).
    pub fn step(&mut self) -> Result<(), TargetViolation> {
        let dt = self.period;
        let qdd = match self.drive {
            Drive::Hold => [0.0; JOINTS],
            Drive::Servo(law) => {
                while self.delay.len() > self.delay_len {
                    let _ = self.delay.pop_front();
                }
                let _ = self.delay.push_back(self.newest);
                self.reference = self.delay.front().copied().unwrap_or(self.newest);
                let mut a = [0.0; JOINTS];
                for (j, aj) in a.iter_mut().enumerate() {
                    *aj = law.acceleration(self.reference[j], self.q[j], self.qd[j]);
                }
                a
            }
            Drive::Stop { deceleration } => {
                let mut a = [0.0; JOINTS];
                for (j, aj) in a.iter_mut().enumerate() {
                    *aj = (-self.qd[j] / dt).clamp(-deceleration, deceleration);
                }
                a
            }
        };
        self.integrate(qdd, dt);
        match self.drive {
            Drive::Stop { .. } if self.at_rest() => {
                self.drive = Drive::Hold;
                self.reference = self.q;
                Ok(())
            }
            Drive::Servo(_) => self.check_deviation(),
            _ => Ok(()),
        }
    }

    fn check_deviation(&self) -> Result<(), TargetViolation> {
        for (joint, (x, q)) in self.newest.iter().zip(&self.q).enumerate() {
            let value = x - q;
            if value.abs() > self.max_deviation {
                return Err(TargetViolation::Deviation { joint, value });
            }
        }
        Ok(())
    }

    fn integrate(&mut self, qdd: [f64; JOINTS], dt: f64) {
        let l = &self.limits;
        for (j, wanted) in qdd.iter().enumerate() {
            let (amax, vmax) = (l.max_acceleration[j], l.max_velocity[j]);
            let a = wanted.clamp(-amax, amax);
            let v = (self.qd[j] + a * dt).clamp(-vmax, vmax);
            let mut q = self.q[j] + v * dt;
            let mut v = v;
            if q < l.lower[j] || q > l.upper[j] {
                q = q.clamp(l.lower[j], l.upper[j]);
                v = 0.0;
            }
            self.qdd[j] = (v - self.qd[j]) / dt;
            self.qd[j] = v;
            self.q[j] = q;
        }
    }
}
