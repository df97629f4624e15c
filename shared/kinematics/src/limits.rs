//! Joint limits and angle wrapping.
//!
//! Owns [`JointLimits`] and [`wrap_nearest`]. Invariant: a joint angle and the
//! same angle plus any multiple of `2π` are the same arm posture; of those we
//! pick the representative nearest to a reference angle that lies inside the
//! limits (UR5e: ±2π on every joint).

use std::f64::consts::TAU;

/// Per-joint position limits (rad).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointLimits {
    /// Lower bounds.
    pub lower: [f64; 6],
    /// Upper bounds.
    pub upper: [f64; 6],
}

impl JointLimits {
    /// The UR5e limits: every joint ±360°.
    pub const UR5E: JointLimits = JointLimits {
        lower: [-TAU; 6],
        upper: [TAU; 6],
    };

    /// Whether every joint of `q` is inside the limits (inclusive).
    pub fn contains(&self, q: &[f64; 6]) -> bool {
        self.first_violation(q).is_none()
    }

    /// The first joint outside the limits, if any.
    pub fn first_violation(&self, q: &[f64; 6]) -> Option<usize> {
        (0..6).find(|&j| !(self.lower[j]..=self.upper[j]).contains(&q[j]))
    }
}

impl Default for JointLimits {
    fn default() -> Self {
        Self::UR5E
    }
}

/// The angle `angle + 2πk` nearest to `reference` that lies in `[lower, upper]`.
///
/// Returns `None` when no representative lies inside the interval.
pub fn wrap_nearest(angle: f64, reference: f64, lower: f64, upper: f64) -> Option<f64> {
    if !angle.is_finite() || !reference.is_finite() {
        return None;
    }
    let k = ((reference - angle) / TAU).round();
    let best = angle + k * TAU;
    // The nearest representative may be just outside; try its neighbours,
    // nearest first.
    let mut candidates = [best, best - TAU, best + TAU];
    candidates.sort_by(|x, y| (x - reference).abs().total_cmp(&(y - reference).abs()));
    candidates.into_iter().find(|c| (lower..=upper).contains(c))
}
