//! The arm as a configured object: DH table, tool offset and joint limits.
//!
//! Owns [`Ur5e`]. Invariants: `tool` is `flange_T_tool` (a spoon tip is a
//! translation along the flange z axis); every joint vector it returns lies
//! inside `limits`, is not at the wrist singularity, and is the solution nearest (Euclidean in joint space,
//! after per-joint `2π` wrapping) to the reference joints it was given.

use crate::dh::{DhParameters, UR5E};
use crate::error::IkError;
use crate::forward::forward_with;
use crate::inverse::{inverse_all, IkSolutions};
use crate::limits::{wrap_nearest, JointLimits};
use nalgebra::{Isometry3, Translation3};

/// A UR5e (or any UR-style arm) with a tool and joint limits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ur5e {
    /// DH table.
    pub dh: DhParameters,
    /// Tool pose in the flange frame (`flange_T_tool`).
    pub tool: Isometry3<f64>,
    /// Joint limits.
    pub limits: JointLimits,
    /// Smallest `|sin θ5|` accepted by the IK.
    pub singular_tol: f64,
}

impl Default for Ur5e {
    fn default() -> Self {
        Self {
            dh: UR5E,
            tool: Isometry3::identity(),
            limits: JointLimits::UR5E,
            singular_tol: 1e-6,
        }
    }
}

impl Ur5e {
    /// A UR5e with a straight tool whose tip is `length` m along the flange z axis.
    pub fn with_tool_length(length: f64) -> Self {
        Self {
            tool: Isometry3::from_parts(Translation3::new(0.0, 0.0, length), Default::default()),
            ..Self::default()
        }
    }

    /// A UR5e with an arbitrary tool offset.
    pub fn with_tool(tool: Isometry3<f64>) -> Self {
        Self {
            tool,
            ..Self::default()
        }
    }

    /// Flange pose in the base frame.
    pub fn flange_pose(&self, q: &[f64; 6]) -> Isometry3<f64> {
        forward_with(&self.dh, q)
    }

    /// Tool (e.g. spoon tip) pose in the base frame.
    pub fn tool_pose(&self, q: &[f64; 6]) -> Isometry3<f64> {
        forward_with(&self.dh, q) * self.tool
    }

    /// All closed-form solutions for a flange pose, angles in `(-π, π]`.
    pub fn flange_solutions(&self, flange: &Isometry3<f64>) -> Result<IkSolutions, IkError> {
        inverse_all(&self.dh, flange, self.singular_tol)
    }

    /// The flange-pose solution nearest to `current`, wrapped into the limits.
    pub fn inverse_flange(
        &self,
        flange: &Isometry3<f64>,
        current: &[f64; 6],
    ) -> Result<[f64; 6], IkError> {
        let solutions = self.flange_solutions(flange)?;
        self.nearest(&solutions, current)
    }

    /// The tool-pose solution nearest to `current`, wrapped into the limits.
    pub fn inverse_tool(
        &self,
        tool_pose: &Isometry3<f64>,
        current: &[f64; 6],
    ) -> Result<[f64; 6], IkError> {
        self.inverse_flange(&(tool_pose * self.tool.inverse()), current)
    }

    /// Among `solutions`, the one nearest to `current` after wrapping each
    /// joint to its representative nearest `current` inside the limits.
    ///
    /// If that nearest solution is at the wrist singularity the answer is
    /// [`IkError::WristSingularity`], not a jump to another branch.
    pub fn nearest(
        &self,
        solutions: &IkSolutions,
        current: &[f64; 6],
    ) -> Result<[f64; 6], IkError> {
        let mut best: Option<([f64; 6], f64, usize)> = None;
        let mut violation: Option<IkError> = None;
        for (index, sol) in solutions.as_slice().iter().enumerate() {
            let mut wrapped = [0.0; 6];
            let mut ok = true;
            for j in 0..6 {
                match wrap_nearest(
                    sol[j],
                    current[j],
                    self.limits.lower[j],
                    self.limits.upper[j],
                ) {
                    Some(a) => wrapped[j] = a,
                    None => {
                        ok = false;
                        if violation.is_none() {
                            violation = Some(IkError::OutOfJointLimits {
                                joint: j,
                                angle: sol[j],
                            });
                        }
                        break;
                    }
                }
            }
            if !ok {
                continue;
            }
            let dist: f64 = wrapped
                .iter()
                .zip(current)
                .map(|(a, b)| (a - b) * (a - b))
                .sum();
            if best.is_none_or(|(_, d, _)| dist < d) {
                best = Some((wrapped, dist, index));
            }
        }
        match best {
            Some((_, _, index)) if solutions.is_singular(index, self.singular_tol) => {
                Err(IkError::WristSingularity {
                    sin_theta5: solutions.sin_theta5(index),
                })
            }
            Some((q, _, _)) => Ok(q),
            None => Err(violation.unwrap_or(IkError::Unreachable {
                reason: "no solution",
                value: f64::NAN,
            })),
        }
    }
}
