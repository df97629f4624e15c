//! The nominal (noise-free) demonstration of each family, in the bowl frame.
//!
//! Owns [`nominal_waypoints`]. Invariants: strokes head along the bowl +x
//! axis (yaw 0): the wall-guided scoop pushes toward the wall at `+x` and
//! climbs it; the direct scoop dips to `food_depth − 1.5 cm` and sweeps
//! through the food. Every waypoint lies inside the default
//! [`crate::BowlGeometry`] (or above it) and is reachable by the UR5e with the
//! default bowl pose and spoon.

use crate::family::TrajectoryFamily;
use crate::waypoint_path::Waypoint;
use nalgebra::Vector3;

fn wp(x: f64, y: f64, z: f64, pitch: f64, duration: f64) -> Waypoint {
    Waypoint {
        position: Vector3::new(x, y, z),
        yaw: 0.0,
        pitch,
        duration,
    }
}

/// Waypoints of the family's nominal demonstration for a food depth (m).
pub fn nominal_waypoints(family: TrajectoryFamily, food_depth: f64) -> Vec<Waypoint> {
    match family {
        TrajectoryFamily::WallGuidedScoop => vec![
            wp(-0.010, 0.0, 0.140, 0.30, 0.0),
            // approach above the target, spoon leaning forward
            wp(-0.005, 0.0, 0.050, 0.50, 0.9),
            // descend behind the target to the floor
            wp(0.000, 0.0, 0.012, 0.60, 0.6),
            // push the target against the wall
            wp(0.042, 0.0, 0.010, 0.70, 0.9),
            // scoop up along the wall, turning the spoon face up
            wp(0.056, 0.0, 0.042, -0.30, 0.8),
            // lift out of the bowl
            wp(0.030, 0.0, 0.150, -0.40, 0.9),
        ],
        TrajectoryFamily::DirectScoop => {
            let h = food_depth;
            let dip = (h - 0.015).max(0.008);
            let sweep = (h - 0.020).max(0.007);
            vec![
                wp(-0.040, 0.0, 0.150, 0.30, 0.0),
                // approach above the food surface
                wp(-0.035, 0.0, h + 0.020, 0.60, 0.9),
                // dip into the food
                wp(-0.025, 0.0, dip, 0.80, 0.5),
                // sweep through the food
                wp(0.020, 0.0, sweep, 0.30, 0.9),
                // turn the spoon up at the end of the sweep
                wp(0.035, 0.0, h + 0.005, -0.50, 0.6),
                // lift
                wp(0.020, 0.0, 0.160, -0.50, 0.9),
            ]
        }
    }
}
