//! The align primitive's spoon-tip path (geometric: no demonstrations exist).
//!
//! Owns [`align_tip_path`] and [`AlignConfig`]. The paper's data collection
//! has only two trajectory families (wall-guided and direct scooping), so
//! align is built from waypoints: hover above the landing point between the
//! target and the wall, descend with the spoon untilted (β = 0), push toward
//! the bowl centre (heading γ) by the push distance, lift. Invariants: the
//! landing point lies inside the floor radius minus the spoon margin; the
//! push never passes the bowl centre by more than the landing offset; each
//! stroke is minimum-jerk and starts and ends at rest.

use super::error::PlanError;
use super::PlannerConfig;
use crate::spoon::spoon_orientation;
use crate::waypoint_path::{Waypoint, WaypointPath};
use nalgebra::{Isometry3, Translation3, Vector3};
use std::f64::consts::PI;

/// Geometry and pace of the align primitive.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AlignConfig {
    /// Hover height of the tip above the inner bottom (m).
    pub hover_height: f64,
    /// Tip height during the push (m).
    pub push_height: f64,
    /// How far past the target centroid (toward the wall) the spoon lands (m).
    pub behind_target: f64,
    /// Clearance kept from the wall at landing (m).
    pub wall_margin: f64,
    /// Push speed (m/s).
    pub push_speed: f64,
    /// Duration of the descent and of the lift (s).
    pub vertical_duration: f64,
    /// Samples of the path.
    pub samples: usize,
}

impl Default for AlignConfig {
    fn default() -> Self {
        Self {
            hover_height: 0.10,
            push_height: 0.012,
            behind_target: 0.02,
            wall_margin: 0.005,
            push_speed: 0.05,
            vertical_duration: 0.8,
            samples: 200,
        }
    }
}

/// Tip poses (bowl frame) and nominal duration of an align.
pub fn align_tip_path(
    cfg: &PlannerConfig,
    delta: f64,
    gamma: f64,
    push_distance: f64,
) -> Result<(Vec<Isometry3<f64>>, f64), PlanError> {
    let a = &cfg.align;
    let land_radius = delta + a.behind_target;
    if delta < 0.0 || land_radius > cfg.bowl.floor_radius - a.wall_margin {
        return Err(PlanError::InvalidParameter {
            name: "delta",
            value: delta,
            why: "no room between the target and the wall to land the spoon",
        });
    }
    if !(push_distance > 0.0 && push_distance <= land_radius + a.behind_target) {
        return Err(PlanError::InvalidParameter {
            name: "push_distance",
            value: push_distance,
            why: "push must be positive and end near the bowl centre",
        });
    }
    // Unit vector bowl centre → target.
    let out = Vector3::new((gamma + PI).cos(), (gamma + PI).sin(), 0.0);
    let land = out * land_radius;
    let end = land - out * push_distance;
    let up = |p: Vector3<f64>| Vector3::new(p.x, p.y, a.hover_height);
    let down = |p: Vector3<f64>| Vector3::new(p.x, p.y, a.push_height);
    let wp = |position, duration| Waypoint {
        position,
        yaw: gamma,
        pitch: 0.0,
        duration,
    };
    let push_time = (push_distance / a.push_speed).max(0.5);
    let path = WaypointPath::new(
        vec![
            wp(up(land), 0.0),
            wp(down(land), a.vertical_duration),
            wp(down(end), push_time),
            wp(up(end), a.vertical_duration),
        ],
        0.0,
    );
    let n = a.samples.max(2);
    let duration = path.duration();
    let poses = (0..n)
        .map(|i| {
            let p = path.at(duration * i as f64 / (n - 1) as f64);
            Isometry3::from_parts(
                Translation3::from(p.position),
                spoon_orientation(p.yaw, p.pitch),
            )
        })
        .collect();
    Ok((poses, duration))
}
