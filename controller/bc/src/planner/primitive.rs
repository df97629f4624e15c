//! The mid-level primitives and their parameters (paper, Mid-level Policy).
//!
//! Owns [`Primitive`] and [`align_angle`]. Invariants: all lengths in metres
//! and all angles in radians, in the bowl frame (origin at the bowl centre,
//! so `(x_b, y_b) = (0, 0)` there); `gamma` is the paper's
//! `γ = atan2(y_b − y_t, x_b − x_t)`, the heading from the target toward the
//! bowl centre.

/// A primitive with its parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Primitive {
    /// Wall-guided scooping of a target: land behind it, push it against the
    /// wall along the heading `gamma + π` (centre → target), scoop up the wall.
    WallGuidedScoop {
        /// δ: distance of the target centroid from the bowl centre (m).
        delta: f64,
        /// γ: align angle (rad).
        gamma: f64,
    },
    /// Align: land between the target and the wall, push the target toward
    /// the bowl centre (heading `gamma`) by `push_distance`, spoon untilted (β = 0).
    Align {
        /// δ: distance of the target centroid from the bowl centre (m).
        delta: f64,
        /// γ: align angle (rad).
        gamma: f64,
        /// How far to push the target (m).
        push_distance: f64,
    },
    /// Direct scooping at food depth `h` (m above the inner bottom).
    DirectScoop {
        /// h: food depth (m), e.g. DepthNet's 0.055, 0.04 or 0.02.
        depth: f64,
    },
    /// The Fixed Trajectory Scooping baseline: the same path whatever the food
    /// (see [`super::fixed_path`]).
    FixedScoop,
}

/// `γ = atan2(y_b − y_t, x_b − x_t)` for a target at `(x_t, y_t)` and the
/// bowl centre at `(x_b, y_b)`.
pub fn align_angle(target: (f64, f64), bowl_centre: (f64, f64)) -> f64 {
    (bowl_centre.1 - target.1).atan2(bowl_centre.0 - target.0)
}
