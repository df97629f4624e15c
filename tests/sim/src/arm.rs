//! The simulated arm's joint dynamics under `servoj`.
//!
//! Owns joint positions and velocities and how they follow servo targets. A target enters a
//! delay line of `servo_delay_cycles` periods (the controller's pipeline), then the joints
//! track it as a critically damped second-order system whose time lag to a ramp equals the
//! `servoj` lookahead time, clamped to the acceleration and speed limits. A real UR arm tracks
//! servoj about one lookahead time plus a few cycles behind its targets; this model has
//! exactly that lag. Without a fresh target the reference holds, so the arm slows to a stop on
//! the last one, as a real arm does when the next target is late.
//!
//! Invariants: |qd| <= max_speed and |qdd| <= max_acceleration on every step; q stays within
//! the joint limit (targets outside it never enter: see [`Arm::check_target`]).

use lava_config::SimConfig;

/// Joints of a UR arm.
pub const JOINTS: usize = 6;
/// Longest delay line in cycles.
const MAX_DELAY: usize = 64;

/// Why a servo target was refused (the robot goes to protective stop).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TargetViolation {
    /// A coordinate is NaN or infinite.
    NotFinite {
        /// Joint index.
        joint: usize,
    },
    /// Beyond the joint position limit.
    Position {
        /// Joint index.
        joint: usize,
        /// The target, rad.
        value: f64,
    },
    /// Would need more than the speed limit.
    Speed {
        /// Joint index.
        joint: usize,
        /// The speed it would need, rad/s.
        value: f64,
    },
    /// Would need more than the acceleration limit.
    Acceleration {
        /// Joint index.
        joint: usize,
        /// The acceleration it would need, rad/s^2.
        value: f64,
    },
}

impl std::fmt::Display for TargetViolation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            TargetViolation::NotFinite { joint } => write!(f, "joint {joint} target is not finite"),
            TargetViolation::Position { joint, value } => {
                write!(
                    f,
                    "joint {joint} target {value:.4} rad is beyond the joint limit"
                )
            }
            TargetViolation::Speed { joint, value } => {
                write!(
                    f,
                    "joint {joint} target needs {value:.3} rad/s, above the speed limit"
                )
            }
            TargetViolation::Acceleration { joint, value } => write!(
                f,
                "joint {joint} target needs {value:.1} rad/s^2, above the acceleration limit"
            ),
        }
    }
}

/// Limits of the arm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArmLimits {
    /// Joint position limit, rad.
    pub joint_limit: f64,
    /// Speed limit, rad/s.
    pub max_speed: f64,
    /// Acceleration limit, rad/s^2.
    pub max_acceleration: f64,
}

/// How the joints are being driven.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Drive {
    /// Brakes on, nothing moves.
    Hold,
    /// Following the delayed servo reference.
    Servo { lookahead: f64 },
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
    limits: ArmLimits,
    period: f64,
    /// Ring of the targets of the last `MAX_DELAY` periods; `head` is the newest.
    delay: [[f64; JOINTS]; MAX_DELAY],
    delay_len: usize,
    head: usize,
    newest: [f64; JOINTS],
    last_target: Option<([f64; JOINTS], [f64; JOINTS])>,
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
            limits: ArmLimits {
                joint_limit: cfg.joint_limit,
                max_speed: cfg.max_speed,
                max_acceleration: cfg.max_acceleration,
            },
            period: cfg.period_s,
            delay: [cfg.home_q; MAX_DELAY],
            delay_len: cfg.servo_delay_cycles.min(MAX_DELAY - 1),
            head: 0,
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
        self.last_target.map(|(q, _)| q)
    }
    /// The limits.
    pub fn limits(&self) -> ArmLimits {
        self.limits
    }
    /// True when every joint is at rest.
    pub fn at_rest(&self) -> bool {
        self.qd.iter().all(|v| v.abs() < 1e-9)
    }

    /// Checks whether a servo target arriving with servo time `t` is within every limit, given
    /// the previous target (or, at the start of a stream, the arm's own position and velocity).
    pub fn check_target(&self, target: &[f64; JOINTS], t: f64) -> Result<(), TargetViolation> {
        let t = if t > 0.0 { t } else { self.period };
        let (prev_q, prev_v) = self.last_target.unwrap_or((self.q, self.qd));
        let tol = 1.0 + 1e-9;
        for j in 0..JOINTS {
            let x = target[j];
            if !x.is_finite() {
                return Err(TargetViolation::NotFinite { joint: j });
            }
            if x.abs() > self.limits.joint_limit {
                return Err(TargetViolation::Position { joint: j, value: x });
            }
            let v = (x - prev_q[j]) / t;
            if v.abs() > self.limits.max_speed * tol {
                return Err(TargetViolation::Speed { joint: j, value: v });
            }
            let a = (v - prev_v[j]) / t;
            if a.abs() > self.limits.max_acceleration * tol {
                return Err(TargetViolation::Acceleration { joint: j, value: a });
            }
        }
        Ok(())
    }

    /// Accepts a checked servo target: it enters the delay line and the arm servoes.
    pub fn servo(&mut self, target: [f64; JOINTS], t: f64, lookahead: f64) {
        let t = if t > 0.0 { t } else { self.period };
        let (prev_q, _) = self.last_target.unwrap_or((self.q, self.qd));
        let mut v = [0.0; JOINTS];
        for j in 0..JOINTS {
            v[j] = (target[j] - prev_q[j]) / t;
        }
        self.last_target = Some((target, v));
        if !matches!(self.drive, Drive::Servo { .. }) {
            // A new stream starts from where the arm is.
            self.delay = [self.q; MAX_DELAY];
        }
        self.newest = target;
        self.drive = Drive::Servo {
            lookahead: lookahead.clamp(0.03, 0.2),
        };
    }

    /// Decelerates to rest (stopj); the servo stream ends.
    pub fn stop(&mut self, deceleration: f64) {
        self.last_target = None;
        self.drive = Drive::Stop {
            deceleration: deceleration.clamp(0.1, self.limits.max_acceleration),
        };
    }

    /// Advances one period.
    pub fn step(&mut self) {
        let dt = self.period;
        let qdd = match self.drive {
            Drive::Hold => [0.0; JOINTS],
            Drive::Servo { lookahead } => {
                self.head = (self.head + 1) % MAX_DELAY;
                self.delay[self.head] = self.newest;
                self.reference = self.delay[(self.head + MAX_DELAY - self.delay_len) % MAX_DELAY];
                let wn = 2.0 / lookahead;
                let mut a = [0.0; JOINTS];
                for (j, aj) in a.iter_mut().enumerate() {
                    *aj = wn * wn * (self.reference[j] - self.q[j]) - 2.0 * wn * self.qd[j];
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
        if matches!(self.drive, Drive::Stop { .. }) && self.at_rest() {
            self.drive = Drive::Hold;
            self.reference = self.q;
        }
    }

    fn integrate(&mut self, qdd: [f64; JOINTS], dt: f64) {
        let l = self.limits;
        for (j, wanted) in qdd.iter().enumerate() {
            let a = wanted.clamp(-l.max_acceleration, l.max_acceleration);
            let v = (self.qd[j] + a * dt).clamp(-l.max_speed, l.max_speed);
            let mut q = self.q[j] + v * dt;
            let mut v = v;
            if q.abs() > l.joint_limit {
                q = q.clamp(-l.joint_limit, l.joint_limit);
                v = 0.0;
            }
            self.qdd[j] = (v - self.qd[j]) / dt;
            self.qd[j] = v;
            self.q[j] = q;
        }
    }
}
