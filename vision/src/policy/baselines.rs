//! The paper's two baselines as policies on the same scene, the same primitives and the same
//! low level as LAVA (paper, Baselines).
//!
//! > "For both baselines, the process begins with detecting the bowl in an RGB image using
//! > RetinaNet. Upon identifying the bowl, we calculate its centroid and map this position to
//! > the robot's coordinate system."
//!
//! We find the bowl with TargetNet's bowl class instead of a RetinaNet (one network fewer;
//! the bowl is found the same way for all three policies).
//!
//! > FTS: "wrist 2 of the robot arm is rotated by -0.6 radians to start the scooping action
//! > along a predefined trajectory."
//!
//! [`decide_fts`]: always the one fixed scoop ([`Action::FixedScoop`]), whatever the food. Its
//! path is the controller's (`lava_bc::planner::fixed_path`): down at the bowl centre to a
//! fixed height with the spoon tilted 0.6 rad short of level, then the spoon turns as wrist 2
//! turns it by -0.6 rad, about its tip, so the dish ends level with what it gathered.
//!
//! > LAVA-low "employs the same low-level policy as LAVA for scooping. For deformable food
//! > and fruit chunks, we stick with the wall-guided scooping trajectory for the R1 region
//! > ... and keep rotating the bowl every 45 degrees ... for granular, liquid, and
//! > semi-solid foods we stick with direct scooping, adjusting its approach based on the depth
//! > of the food within the bowl. This adjustment occurs once a predefined depth threshold is
//! > reached".
//!
//! [`LavaLow`]: the high level (ScoopNet) stays; the mid level (TargetNet's instances,
//! DepthNet's h) is gone. Wide food: a wall-guided scoop at a fixed place in R1 (`wall_delta`
//! along the scoop heading), then the bowl is turned by `rotation` (a person does it; the
//! simulator stands in, and it is counted as an intervention). Deep food: direct scoops down a
//! fixed schedule of depths, one step down after every `scoops_per_level` scoops (the
//! "predefined threshold"). Neither baseline can tell that the bowl is clear: they never
//! decide `BowlDone` (the evaluation stops a bowl when it is clear or its budget is spent).
//!
//! Owns [`PolicyKind`], [`LavaLow`], [`LavaLowParams`] and [`decide_fts`]. Invariant: pure,
//! deterministic given the state (LAVA-low's scoop count).

use super::decide::{wrap, Action, Decision, PolicyParams, Region};
use std::f32::consts::PI;

/// Which policy vision runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PolicyKind {
    /// LAVA: the full hierarchy.
    Lava,
    /// LAVA-low: the low level with fixed mid-level choices.
    LavaLow,
    /// Fixed Trajectory Scooping.
    Fts,
}

impl PolicyKind {
    /// `lava`, `lava-low` or `fts`.
    pub fn parse(name: &str) -> Option<PolicyKind> {
        match name {
            "lava" => Some(PolicyKind::Lava),
            "lava-low" => Some(PolicyKind::LavaLow),
            "fts" => Some(PolicyKind::Fts),
            _ => None,
        }
    }

    /// The name.
    pub fn name(self) -> &'static str {
        match self {
            PolicyKind::Lava => "lava",
            PolicyKind::LavaLow => "lava-low",
            PolicyKind::Fts => "fts",
        }
    }

    /// Every policy, in the paper's order.
    pub const ALL: [PolicyKind; 3] = [PolicyKind::Lava, PolicyKind::LavaLow, PolicyKind::Fts];
}

/// LAVA-low's fixed choices.
#[derive(Debug, Clone, PartialEq)]
pub struct LavaLowParams {
    /// Where in R1 the wall-guided scoop lands its target, m from the centre.
    pub wall_delta: f32,
    /// The bowl turn after each wide scoop, rad.
    pub rotation: f32,
    /// The direct-scoop depths, deepest first, m.
    pub depth_levels: Vec<f32>,
    /// Scoops at each depth before stepping down.
    pub scoops_per_level: u32,
}

impl Default for LavaLowParams {
    fn default() -> Self {
        LavaLowParams {
            wall_delta: 0.035,
            rotation: PI / 4.0,
            depth_levels: vec![0.055, 0.04, 0.02],
            scoops_per_level: 6,
        }
    }
}

/// LAVA-low with its scoop count.
#[derive(Debug, Clone, PartialEq)]
pub struct LavaLow {
    params: LavaLowParams,
    deep_scoops: u32,
}

impl LavaLow {
    /// A fresh bowl.
    pub fn new(params: LavaLowParams) -> LavaLow {
        LavaLow {
            params,
            deep_scoops: 0,
        }
    }

    /// Forgets the scoop count (a new bowl).
    pub fn new_bowl(&mut self) {
        self.deep_scoops = 0;
    }

    /// The next decision for wide (`deep == false`) or deep food.
    pub fn decide(&mut self, deep: bool, policy: &PolicyParams) -> Decision {
        if deep {
            let p = &self.params;
            let level = (self.deep_scoops / p.scoops_per_level.max(1)) as usize;
            let depth = p
                .depth_levels
                .get(level.min(p.depth_levels.len().saturating_sub(1)))
                .copied()
                .unwrap_or(policy.min_scoop_depth)
                .max(policy.min_scoop_depth);
            self.deep_scoops += 1;
            return Decision {
                action: Action::DirectScoop { depth },
                target: None,
                region: None,
                why: "LAVA-low: direct scoop on the depth schedule",
                turn_bowl: None,
            };
        }
        Decision {
            action: Action::WallGuidedScoop {
                delta: self.params.wall_delta,
                gamma: wrap(policy.scoop_heading + PI),
            },
            target: None,
            region: Some(Region::R1),
            why: "LAVA-low: wall-guided scoop at R1, then the bowl is turned",
            turn_bowl: Some(self.params.rotation),
        }
    }
}

/// FTS's decision: the fixed scoop.
pub fn decide_fts() -> Decision {
    Decision {
        action: Action::FixedScoop,
        target: None,
        region: None,
        why: "FTS: the predefined scoop",
        turn_bowl: None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lava_low_steps_down_its_depths_and_turns_the_bowl_after_wide_scoops() {
        let policy = PolicyParams::default();
        let mut l = LavaLow::new(LavaLowParams {
            scoops_per_level: 2,
            ..LavaLowParams::default()
        });
        let depths: Vec<f32> = (0..7)
            .map(|_| match l.decide(true, &policy).action {
                Action::DirectScoop { depth } => depth,
                other => panic!("{other:?}"),
            })
            .collect();
        assert_eq!(depths, [0.055, 0.055, 0.04, 0.04, 0.02, 0.02, 0.02]);
        let w = l.decide(false, &policy);
        assert_eq!(w.turn_bowl, Some(PI / 4.0));
        assert!(matches!(w.action, Action::WallGuidedScoop { delta, .. } if delta == 0.035));
        assert_eq!(decide_fts().action, Action::FixedScoop);
        assert_eq!(PolicyKind::parse("lava-low"), Some(PolicyKind::LavaLow));
        assert_eq!(PolicyKind::parse("nope"), None);
    }
}
