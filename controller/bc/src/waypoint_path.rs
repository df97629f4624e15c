//! Smooth spoon-tip paths through waypoints, as superposed minimum-jerk strokes.
//!
//! Owns [`Waypoint`] and [`WaypointPath`] (strokes shaped by [`min_jerk`]). A path starts at
//! waypoint 0 and adds, for every later waypoint `k`, the displacement
//! `W_k − W_{k−1}` shaped by a minimum-jerk profile over its own duration.
//! Consecutive strokes may overlap in time (a model of human reaching as
//! superposed sub-movements, Flash & Hogan 1985); with zero overlap the path
//! stops at every waypoint. Invariants: the path starts at `W_0` and ends at
//! `W_last`, at rest at both ends, and is C² in between.

// Re-exported where the strokes use it (the one profile lives in `crate::min_jerk`).
pub use crate::min_jerk::min_jerk;
use nalgebra::Vector3;

/// A pose the spoon tip heads for, in the bowl frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Waypoint {
    /// Tip position (m).
    pub position: Vector3<f64>,
    /// Stroke heading about the bowl z axis (rad).
    pub yaw: f64,
    /// Spoon pitch (rad, see [`crate::spoon::spoon_orientation`]).
    pub pitch: f64,
    /// Duration of the stroke that reaches this waypoint (s); unused for `W_0`.
    pub duration: f64,
}

/// Waypoints plus stroke timing.
#[derive(Debug, Clone, PartialEq)]
pub struct WaypointPath {
    waypoints: Vec<Waypoint>,
    starts: Vec<f64>,
    duration: f64,
}

/// A sample of a [`WaypointPath`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathPoint {
    /// Tip position (m).
    pub position: Vector3<f64>,
    /// Heading (rad).
    pub yaw: f64,
    /// Pitch (rad).
    pub pitch: f64,
}

impl WaypointPath {
    /// Build a path; `overlap ∈ [0, 0.9]` is the fraction of each stroke that
    /// runs concurrently with the next one.
    pub fn new(waypoints: Vec<Waypoint>, overlap: f64) -> Self {
        let overlap = overlap.clamp(0.0, 0.9);
        let mut starts = Vec::with_capacity(waypoints.len());
        let mut t = 0.0;
        let mut end: f64 = 0.0;
        for (k, w) in waypoints.iter().enumerate().skip(1) {
            if k > 1 {
                let prev = waypoints.get(k - 1).map_or(0.0, |p| p.duration.max(0.0));
                t += prev * (1.0 - overlap);
            }
            starts.push(t);
            end = end.max(t + w.duration.max(1e-6));
        }
        Self {
            waypoints,
            starts,
            duration: end,
        }
    }

    /// Total duration (s).
    pub fn duration(&self) -> f64 {
        self.duration
    }

    /// The waypoints.
    pub fn waypoints(&self) -> &[Waypoint] {
        &self.waypoints
    }

    /// Pose at time `t` (clamped to the path).
    pub fn at(&self, t: f64) -> PathPoint {
        let Some(first) = self.waypoints.first() else {
            return PathPoint {
                position: Vector3::zeros(),
                yaw: 0.0,
                pitch: 0.0,
            };
        };
        let mut p = PathPoint {
            position: first.position,
            yaw: first.yaw,
            pitch: first.pitch,
        };
        for (pair, &start) in self.waypoints.windows(2).zip(&self.starts) {
            let (Some(a), Some(b)) = (pair.first(), pair.get(1)) else {
                continue;
            };
            let s = min_jerk((t - start) / b.duration.max(1e-6));
            p.position += (b.position - a.position) * s;
            p.yaw += (b.yaw - a.yaw) * s;
            p.pitch += (b.pitch - a.pitch) * s;
        }
        p
    }
}
