//! Closed-form inverse kinematics of the UR family (after Hawkins 2013, in standard-DH frames).
//!
//! Owns [`inverse_all`] and the fixed-capacity [`IkSolutions`]. Invariants:
//! * up to 8 solutions: shoulder left/right (θ1) × wrist up/down (θ5) × elbow
//!   up/down (θ3); every returned angle is in `(-π, π]` (wrapping to the
//!   current joints is [`crate::limits`]' job);
//! * branches with `|sin θ5|` below the tolerance are *flagged* singular
//!   (θ4 and θ6 are not separable there; θ6 is set to 0 and θ4 absorbs the
//!   rest). They are kept so that "the branch nearest the current joints is
//!   singular" can be reported as [`IkError::WristSingularity`] instead of
//!   silently jumping to a distant branch;
//! * no allocation: the solutions live in an array on the stack.

use crate::dh::DhParameters;
use crate::error::IkError;
use nalgebra::{Isometry3, Point3};
use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// Numerical slack allowed on `|cos| ≤ 1` before a branch counts as unreachable.
const COS_SLACK: f64 = 1e-10;

/// Up to eight joint solutions of one pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkSolutions {
    q: [[f64; 6]; 8],
    sin_theta5: [f64; 8],
    len: usize,
}

impl IkSolutions {
    const fn empty() -> Self {
        Self {
            q: [[0.0; 6]; 8],
            sin_theta5: [0.0; 8],
            len: 0,
        }
    }

    fn push(&mut self, q: [f64; 6], sin_theta5: f64) {
        if let (Some(slot), Some(s5)) =
            (self.q.get_mut(self.len), self.sin_theta5.get_mut(self.len))
        {
            *slot = q;
            *s5 = sin_theta5.abs();
            self.len += 1;
        }
    }

    /// `|sin θ5|` of solution `i` (0 when `i` is out of range).
    pub fn sin_theta5(&self, i: usize) -> f64 {
        if i < self.len {
            self.sin_theta5.get(i).copied().unwrap_or(0.0)
        } else {
            0.0
        }
    }

    /// Whether solution `i` is at the wrist singularity (below the tolerance
    /// it was solved with).
    pub fn is_singular(&self, i: usize, singular_tol: f64) -> bool {
        self.sin_theta5(i) < singular_tol
    }

    /// The solutions found.
    pub fn as_slice(&self) -> &[[f64; 6]] {
        self.q.get(..self.len).unwrap_or(&[])
    }

    /// Number of solutions (0..=8).
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether there is no solution.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }
}

/// Wrap an angle to `(-π, π]`.
fn wrap_pi(angle: f64) -> f64 {
    let w = angle.rem_euclid(TAU);
    if w > PI {
        w - TAU
    } else {
        w
    }
}

/// `acos` that tolerates numerical overshoot of `COS_SLACK`; `None` beyond it.
fn acos_checked(c: f64) -> Option<f64> {
    if c.abs() > 1.0 + COS_SLACK || !c.is_finite() {
        None
    } else {
        Some(c.clamp(-1.0, 1.0).acos())
    }
}

/// All closed-form solutions placing the flange at `flange` (base frame).
///
/// `singular_tol`: below this `|sin θ5|` a solution is flagged singular (1e-6 is a good default).
pub fn inverse_all(
    dh: &DhParameters,
    flange: &Isometry3<f64>,
    singular_tol: f64,
) -> Result<IkSolutions, IkError> {
    let m = flange.to_homogeneous();
    if m.iter().any(|v| !v.is_finite()) {
        return Err(IkError::NonFinitePose);
    }
    let (d4, d6) = (dh.d[3], dh.d[5]);
    let (a2, a3) = (dh.a[1], dh.a[2]);
    let r = |i: usize, j: usize| m[(i, j)];
    let p06 = flange.translation.vector;
    // Wrist centre (origin of frame 5): back along the flange z axis by d6.
    let p05 = flange.transform_point(&Point3::new(0.0, 0.0, -d6));

    let radius = p05.x.hypot(p05.y);
    if radius < 1e-12 {
        return Err(IkError::ShoulderSingularity { radius });
    }
    let phi = acos_checked(d4 / radius).ok_or(IkError::Unreachable {
        reason: "wrist centre closer to the base axis than d4",
        value: d4 / radius,
    })?;
    let psi = p05.y.atan2(p05.x);

    let mut out = IkSolutions::empty();
    let mut first_failure: Option<IkError> = None;
    let note = |e: IkError, slot: &mut Option<IkError>| {
        if slot.is_none() {
            *slot = Some(e);
        }
    };

    for theta1 in [psi + phi + FRAC_PI_2, psi - phi + FRAC_PI_2] {
        let (s1, c1) = theta1.sin_cos();
        let c5 = (p06.x * s1 - p06.y * c1 - d4) / d6;
        let Some(t5) = acos_checked(c5) else {
            note(
                IkError::Unreachable {
                    reason: "|cos θ5| > 1",
                    value: c5,
                },
                &mut first_failure,
            );
            continue;
        };
        for theta5 in [t5, -t5] {
            let s5 = theta5.sin();
            let theta6 = if s5.abs() < singular_tol {
                0.0
            } else {
                ((-r(0, 1) * s1 + r(1, 1) * c1) / s5).atan2((r(0, 0) * s1 - r(1, 0) * c1) / s5)
            };
            let t14 = dh.link(0, theta1).inverse()
                * flange
                * (dh.link(4, theta5) * dh.link(5, theta6)).inverse();
            // Frame 4's origin in frame 1: joints 2 and 3 form a planar
            // two-link arm in frame 1's x-y plane (z = d4 is the offset).
            let p14 = t14.translation.vector;
            let reach_sq = p14.x * p14.x + p14.y * p14.y;
            let c3 = (reach_sq - a2 * a2 - a3 * a3) / (2.0 * a2 * a3);
            let Some(t3) = acos_checked(c3) else {
                note(
                    IkError::Unreachable {
                        reason: "|cos θ3| > 1 (beyond the elbow's reach)",
                        value: c3,
                    },
                    &mut first_failure,
                );
                continue;
            };
            for theta3 in [t3, -t3] {
                let (s3, c3) = theta3.sin_cos();
                let theta2 = p14.y.atan2(p14.x) - (a3 * s3).atan2(a2 + a3 * c3);
                let t34 = (dh.link(1, theta2) * dh.link(2, theta3)).inverse() * t14;
                let r34 = t34.rotation.to_rotation_matrix();
                let theta4 = r34[(1, 0)].atan2(r34[(0, 0)]);
                out.push(
                    [
                        wrap_pi(theta1),
                        wrap_pi(theta2),
                        wrap_pi(theta3),
                        wrap_pi(theta4),
                        wrap_pi(theta5),
                        wrap_pi(theta6),
                    ],
                    s5,
                );
            }
        }
    }
    if !out.is_empty() {
        return Ok(out);
    }
    Err(first_failure.unwrap_or(IkError::Unreachable {
        reason: "no branch solved",
        value: f64::NAN,
    }))
}
