//! The decision the policy makes on the simulator's ground truth of a frame (the chunks where
//! they physically are, seen as much as the frame shows them), and whether vision's decision
//! agrees with it: the one reference vision is scored against, in the harness and in the
//! system tests.
//!
//! Owns [`truth_decision`], [`TruthDecision`] and [`agrees`]. Invariants: the truth scene uses
//! the same thresholds and the same policy as vision ([`scene_from_positions`]); agreement
//! means the same primitive and, for a target, the same chunk (vision's centroid within
//! [`SAME_TARGET_M`] of the truth's).

use glam::Vec2;
use lava_config::WorkcellConfig;
use lava_msg::truth::{PRIMITIVE_DEEP, REGION_BOWL};
use lava_msg::SimTruth;
use lava_vision::policy::{
    decide_wide, scene_from_positions, Action, BowlEstimate, BowlGeometry, KnownChunk,
    PolicyParams, SceneParams,
};

/// Two targets are the same chunk when their centroids are this close, m.
pub const SAME_TARGET_M: f32 = 0.012;
/// Two direct scoops agree when their depths are this close (half the 1.5 cm between DepthNet's
/// bins), m.
pub const SAME_DEPTH_M: f32 = 0.0075;

/// A jelly bowl with at most this fraction of its jelly left is clear.
pub const JELLY_CLEAR: f64 = 0.05;

/// What the policy decides on the truth.
#[derive(Debug, Clone, PartialEq)]
pub struct TruthDecision {
    /// The primitive's name (`wall_guided_scoop`, `align`, `direct_scoop`, `bowl_done`).
    pub primitive: &'static str,
    /// The target's centroid in the bowl frame, for chunk decisions.
    pub target: Option<Vec2>,
    /// The true food depth, for deep food.
    pub depth: Option<f32>,
}

/// The decision on `truth` for chunks of edge `chunk_size`, in the workcell `workcell`, with
/// the policy configuration `cfg`.
pub fn truth_decision(
    truth: &SimTruth,
    chunk_size: f32,
    workcell: &WorkcellConfig,
    cfg: &lava_config::vision::PolicyParams,
) -> TruthDecision {
    if truth.primitive == PRIMITIVE_DEEP {
        let h = truth.depth_h_m as f32;
        let params = PolicyParams::from_config(cfg);
        let primitive = if h < params.deep_clear_depth {
            "bowl_done"
        } else {
            "direct_scoop"
        };
        return TruthDecision {
            primitive,
            target: None,
            depth: Some(h),
        };
    }
    let kind = (truth.food_kind as usize)
        .checked_sub(1)
        .and_then(|i| lava_config::FoodKind::ALL.get(i).copied());
    if kind == Some(lava_config::FoodKind::Jelly) {
        // Jelly is one region: the primitive is what counts (any jelly left: scoop it).
        let primitive = if truth.food_left > JELLY_CLEAR {
            "wall_guided_scoop"
        } else {
            "bowl_done"
        };
        return TruthDecision {
            primitive,
            target: None,
            depth: None,
        };
    }
    let geometry = BowlGeometry::from_workcell(workcell);
    let bowl = BowlEstimate {
        centre: Vec2::new(truth.bowl[0] as f32, truth.bowl[1] as f32),
        z: truth.bowl[2] as f32,
        yaw: truth.bowl[3] as f32,
        rim_radius: geometry.rim_radius + geometry.wall,
        inliers: 0,
    };
    let chunks: Vec<KnownChunk> = (0..truth.listed())
        .filter(|&i| truth.chunk_region[i] == REGION_BOWL)
        .map(|i| KnownChunk {
            centre: Vec2::new(
                truth.chunk_centre[i][0] as f32,
                truth.chunk_centre[i][1] as f32,
            ),
            area_px: truth.chunk_px[i] as f32,
        })
        .collect();
    let scene = scene_from_positions(
        bowl,
        &chunks,
        chunk_size,
        &geometry,
        &SceneParams::from_config(cfg),
    );
    let d = decide_wide(&scene, &geometry, &PolicyParams::from_config(cfg));
    TruthDecision {
        primitive: d.action.name(),
        target: d.target.map(|f| f.centroid),
        depth: None,
    }
}

/// Whether vision's `action` (with its target centroid, bowl frame) agrees with the truth's.
pub fn agrees(truth: &TruthDecision, action: &Action, target: Option<Vec2>) -> bool {
    if action.name() != truth.primitive {
        return false;
    }
    match (action, truth.target, target, truth.depth) {
        (Action::DirectScoop { depth }, _, _, Some(h)) => (depth - h).abs() <= SAME_DEPTH_M,
        (_, Some(want), Some(got), _) => got.distance(want) <= SAME_TARGET_M,
        (_, Some(_), None, _) => false,
        _ => true,
    }
}
