//! From primitive parameters and the current joints to a timed joint trajectory.
//!
//! Owns [`Planner`], [`PlannerConfig`] and [`PlanSummary`]. Pipeline:
//! 1. [`path_transform`]: the family's nominal spoon-tip path (bowl frame),
//!    transformed by the primitive's parameters;
//! 2. bowl frame → base frame → flange, IK at every sample, nearest to the
//!    previous sample (the first nearest to the current joints); each sample
//!    is checked for reachability, wrist singularity, joint limits and a
//!    maximum joint jump — the first failure is returned naming the sample;
//! 3. [`smoothing`]: a few binomial passes over the joint knots remove the
//!    median's residual tremor (end knots fixed, deviation reported);
//! 4. a joint-space minimum-jerk transit from the current joints to the first
//!    sample (it ends above the bowl: every path starts at hover height);
//! 5. [`time_scaling`]: each part keeps its nominal timing and is slowed
//!    uniformly until the exact velocity and acceleration maxima of its cubic
//!    Hermite interpolant are within the limits;
//! 6. the knots are copied into a [`PlannedTrajectory`] whose capacity was
//!    fixed at construction ([`Planner::new_buffer`]).
//!
//! Invariants: planning into a buffer either succeeds completely or leaves
//! the buffer as it was; sampling the result never allocates.

pub mod align_path;
pub mod error;
pub mod fixed_path;
pub mod path_transform;
pub mod primitive;
pub mod smoothing;
pub mod time_scaling;
pub mod trajectory;

use crate::bowl::{BowlGeometry, BowlPose};
use crate::library::TrajectoryLibrary;
use crate::min_jerk::MinJerkMove;
use crate::spoon::SpoonTool;
use align_path::AlignConfig;
pub use error::{PlanError, SampleFault};
use fixed_path::{fixed_tip_path, FixedScoopConfig};
use lava_kinematics::{JointLimits, Ur5e};
use path_transform::primitive_tip_path;
pub use primitive::{align_angle, Primitive};
use smoothing::smooth_knots;
use time_scaling::{hermite_tangents, scale_to_limits};
pub use trajectory::{JointSample, PlannedTrajectory};

/// Planner settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlannerConfig {
    /// Nominal bowl pose in the base frame (a plan may be made around another:
    /// [`Planner::plan_into_bowl`]).
    pub bowl_pose: BowlPose,
    /// Bowl shape.
    pub bowl: BowlGeometry,
    /// Spoon tip on the arm now.
    pub tool: SpoonTool,
    /// Joint position, velocity (rad/s) and acceleration (rad/s²) limits of the plans.
    pub joint_limits: JointLimits,
    /// Largest joint change between consecutive path samples (rad).
    pub max_joint_jump: f64,
    /// Knots of the transit from the current joints to the path start.
    pub transit_samples: usize,
    /// Binomial smoothing passes over the primitive's joint knots (0: none).
    pub smoothing_passes: usize,
    /// Wall-guided scoop: the spoon touches down this far short of the target (m).
    pub touchdown_behind: f64,
    /// Align primitive geometry.
    pub align: AlignConfig,
    /// The Fixed Trajectory Scooping baseline's numbers.
    pub fixed: FixedScoopConfig,
}

impl Default for PlannerConfig {
    fn default() -> Self {
        Self {
            bowl_pose: BowlPose::default(),
            bowl: BowlGeometry::default(),
            tool: SpoonTool::default(),
            // Well inside the UR5e's 180 °/s: the spoon works next to a person.
            joint_limits: JointLimits {
                max_velocity: [1.0; 6],
                max_acceleration: [2.5; 6],
                ..JointLimits::UR5E
            },
            max_joint_jump: 0.2,
            transit_samples: 60,
            smoothing_passes: 4,
            touchdown_behind: 0.015,
            align: AlignConfig::default(),
            fixed: FixedScoopConfig::default(),
        }
    }
}

/// What a successful plan looks like.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanSummary {
    /// Total duration (s).
    pub duration: f64,
    /// Knots written.
    pub knots: usize,
    /// Samples of the primitive's tip path.
    pub path_samples: usize,
    /// Duration of the transit part (s; 0 if none).
    pub transit_duration: f64,
    /// Slow-down factor applied to the primitive part (`≥ 1`).
    pub primitive_time_scale: f64,
    /// Before scaling: peak joint speed of the nominal timing / limit.
    pub nominal_velocity_ratio: f64,
    /// Before scaling: peak joint acceleration of the nominal timing / limit.
    pub nominal_acceleration_ratio: f64,
    /// Largest joint change made by smoothing (rad).
    pub smoothing_deviation: f64,
    /// Exact maximum joint speed (rad/s).
    pub max_velocity: f64,
    /// Exact maximum joint acceleration (rad/s²).
    pub max_acceleration: f64,
}

/// Plans primitives against one trajectory library.
#[derive(Debug, Clone)]
pub struct Planner {
    library: TrajectoryLibrary,
    cfg: PlannerConfig,
    arm: Ur5e,
}

impl Planner {
    /// A planner; refuses non-positive limits.
    pub fn new(library: TrajectoryLibrary, cfg: PlannerConfig) -> Result<Self, PlanError> {
        let positive = |v: &[f64; 6]| v.iter().all(|x| x.is_finite() && *x > 0.0);
        if !positive(&cfg.joint_limits.max_velocity) {
            return Err(PlanError::BadConfig("max_velocity must be positive"));
        }
        if !positive(&cfg.joint_limits.max_acceleration) {
            return Err(PlanError::BadConfig("max_acceleration must be positive"));
        }
        if !(cfg.max_joint_jump.is_finite() && cfg.max_joint_jump > 0.0) {
            return Err(PlanError::BadConfig("max_joint_jump must be positive"));
        }
        let arm = Ur5e {
            tool: cfg.tool.to_isometry(),
            limits: cfg.joint_limits,
            ..Ur5e::default()
        };
        Ok(Self { library, cfg, arm })
    }

    /// The configuration.
    pub fn config(&self) -> &PlannerConfig {
        &self.cfg
    }

    /// The library.
    pub fn library(&self) -> &TrajectoryLibrary {
        &self.library
    }

    /// Knots the longest plan can need.
    pub fn required_capacity(&self) -> usize {
        self.library
            .samples
            .max(self.cfg.align.samples)
            .max(self.cfg.fixed.samples)
            .max(2)
            + self.cfg.transit_samples.max(2)
    }

    /// A buffer large enough for any plan of this planner.
    pub fn new_buffer(&self) -> PlannedTrajectory {
        PlannedTrajectory::with_capacity(self.required_capacity())
    }

    /// Plan into a fresh buffer.
    pub fn plan(
        &self,
        primitive: &Primitive,
        current: &[f64; 6],
    ) -> Result<PlannedTrajectory, PlanError> {
        let mut out = self.new_buffer();
        self.plan_into(primitive, current, &mut out)?;
        Ok(out)
    }

    /// Plan into `out` around the configured bowl pose; on error `out` is left unchanged.
    pub fn plan_into(
        &self,
        primitive: &Primitive,
        current: &[f64; 6],
        out: &mut PlannedTrajectory,
    ) -> Result<PlanSummary, PlanError> {
        self.plan_into_bowl(primitive, &self.cfg.bowl_pose, current, out)
    }

    /// Plan into `out` around the bowl at `bowl` (the pose vision observed); on error `out`
    /// is left unchanged.
    pub fn plan_into_bowl(
        &self,
        primitive: &Primitive,
        bowl: &BowlPose,
        current: &[f64; 6],
        out: &mut PlannedTrajectory,
    ) -> Result<PlanSummary, PlanError> {
        self.plan_into_bowl_slowed(primitive, bowl, current, out, 1.0)
    }

    /// [`Planner::plan_into_bowl`] with the primitive's nominal (demonstrated) timing
    /// `slow_down` times longer (at least 1) before the joint limits slow it, as they slow
    /// most strokes' nominal timing already: the primitive ends up between 1 and `slow_down`
    /// times longer. The transit to its start is not slowed.
    pub fn plan_into_bowl_slowed(
        &self,
        primitive: &Primitive,
        bowl: &BowlPose,
        current: &[f64; 6],
        out: &mut PlannedTrajectory,
        slow_down: f64,
    ) -> Result<PlanSummary, PlanError> {
        if !(slow_down.is_finite() && slow_down >= 1.0) {
            return Err(PlanError::BadConfig("slow-down not finite or below 1"));
        }
        if !bowl.is_finite() {
            return Err(PlanError::BadConfig("bowl pose not finite"));
        }
        if current.iter().any(|v| !v.is_finite()) {
            return Err(PlanError::InvalidStart("non-finite joint value"));
        }
        if !self.cfg.joint_limits.contains(current) {
            return Err(PlanError::InvalidStart("outside the joint limits"));
        }
        let (tips, nominal_duration) = match primitive {
            Primitive::FixedScoop => fixed_tip_path(&self.cfg.fixed, &self.arm, bowl, current)?,
            _ => primitive_tip_path(&self.library, &self.cfg, primitive)?,
        };
        let mut path = self.solve_path(&tips, bowl, current)?;
        let smoothing_deviation = smooth_knots(&mut path, self.cfg.smoothing_passes);
        let n = path.len();

        // Primitive part: nominal timing, then uniform slow-down.
        let mut times: Vec<f64> = (0..n)
            .map(|i| (nominal_duration * slow_down).max(1e-3) * i as f64 / (n.max(2) - 1) as f64)
            .collect();
        let mut tangents = Vec::with_capacity(n);
        hermite_tangents(&times, &path, &mut tangents);
        let scale = scale_to_limits(
            &mut times,
            &path,
            &mut tangents,
            &self.cfg.joint_limits.max_velocity,
            &self.cfg.joint_limits.max_acceleration,
        );

        // Transit part from the current joints.
        let first = path.first().copied().unwrap_or(*current);
        let (mut all_t, mut all_q, mut all_m) = self.transit(current, &first);
        let offset = all_t.last().copied().unwrap_or(0.0);
        let transit_duration = offset;
        let skip = usize::from(!all_t.is_empty());
        all_t.extend(times.iter().skip(skip).map(|t| t + offset));
        all_q.extend(path.iter().skip(skip));
        all_m.extend(tangents.iter().skip(skip));
        out.fill(&all_t, &all_q, &all_m)?;
        let (v, a) = out.bounds();
        Ok(PlanSummary {
            duration: out.duration(),
            knots: out.len(),
            path_samples: n,
            transit_duration,
            smoothing_deviation,
            primitive_time_scale: scale.factor,
            nominal_velocity_ratio: scale.velocity_ratio,
            nominal_acceleration_ratio: scale.acceleration_ratio,
            max_velocity: v.iter().fold(0.0, |m, x| m.max(*x)),
            max_acceleration: a.iter().fold(0.0, |m, x| m.max(*x)),
        })
    }

    /// IK along the path with reachability and continuity checks.
    fn solve_path(
        &self,
        tips: &[nalgebra::Isometry3<f64>],
        bowl: &BowlPose,
        current: &[f64; 6],
    ) -> Result<Vec<[f64; 6]>, PlanError> {
        let base_t_bowl = bowl.to_isometry();
        let mut path = Vec::with_capacity(tips.len());
        let mut previous = *current;
        for (index, tip) in tips.iter().enumerate() {
            let q = self
                .arm
                .inverse_tool(&(base_t_bowl * tip), &previous)
                .map_err(|e| PlanError::Sample {
                    index,
                    fault: e.into(),
                })?;
            if index > 0 {
                let (joint, jump) = q
                    .iter()
                    .zip(&previous)
                    .map(|(a, b)| (a - b).abs())
                    .enumerate()
                    .fold(
                        (0, 0.0),
                        |best, (j, d)| if d > best.1 { (j, d) } else { best },
                    );
                if jump > self.cfg.max_joint_jump {
                    return Err(PlanError::Sample {
                        index,
                        fault: SampleFault::Discontinuity {
                            joint,
                            jump,
                            limit: self.cfg.max_joint_jump,
                        },
                    });
                }
            }
            path.push(q);
            previous = q;
        }
        Ok(path)
    }

    /// Minimum-jerk joint-space transit knots (empty when already there).
    fn transit(&self, from: &[f64; 6], to: &[f64; 6]) -> (Vec<f64>, Vec<[f64; 6]>, Vec<[f64; 6]>) {
        let cap = self.required_capacity();
        let (mut t, mut q, mut m) = (
            Vec::with_capacity(cap),
            Vec::with_capacity(cap),
            Vec::with_capacity(cap),
        );
        if to.iter().zip(from).all(|(b, a)| (b - a).abs() < 1e-9) {
            return (t, q, m);
        }
        let limits = &self.cfg.joint_limits;
        let motion = MinJerkMove::new(
            *from,
            *to,
            &limits.max_velocity,
            &limits.max_acceleration,
            0.3,
        );
        let n = self.cfg.transit_samples.max(2);
        for i in 0..n {
            let ti = motion.duration * i as f64 / (n - 1) as f64;
            t.push(ti);
            q.push(motion.at(ti));
        }
        if let Some(last) = q.last_mut() {
            *last = *to;
        }
        hermite_tangents(&t, &q, &mut m);
        scale_to_limits(
            &mut t,
            &q,
            &mut m,
            &limits.max_velocity,
            &limits.max_acceleration,
        );
        (t, q, m)
    }
}
