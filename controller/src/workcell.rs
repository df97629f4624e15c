//! The controller's view of the workcell: the planner's configuration from
//! `config/workcell.toml` (nominal bowl pose, bowl shape, spoon), so that the controller plans
//! around the same bowl the simulator builds and vision sees.
//!
//! Owns [`planner_config`]. Invariant: every field the workcell describes comes from it; the
//! planner's own limits and pace keep their defaults.

use lava_bc::{BowlGeometry, BowlPose, PlannerConfig, SpoonTool};
use lava_config::WorkcellConfig;

/// The planner configuration for `workcell`.
pub fn planner_config(workcell: &WorkcellConfig) -> PlannerConfig {
    let b = &workcell.bowl;
    let [x, y, z, yaw] = b.pose;
    PlannerConfig {
        bowl_pose: BowlPose { x, y, z, yaw },
        bowl: BowlGeometry {
            floor_radius: b.floor_radius,
            floor_sag: b.floor_sag,
            rim_radius: b.rim_radius,
            height: b.depth,
            ..BowlGeometry::default()
        },
        tool: SpoonTool::straight(workcell.spoon.length),
        ..PlannerConfig::default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_workcell_is_the_planners_default() {
        assert_eq!(
            planner_config(&WorkcellConfig::default()),
            PlannerConfig::default()
        );
    }
}
