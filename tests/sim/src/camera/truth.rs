//! The ground truth of a published frame ([`SimTruth`]), for evaluation and tests only: the
//! food kind and level, the bowl's pose, and every chunk's centre, place and breakage from the
//! physical state, plus each chunk's visible pixels from the rendered frame.
//!
//! Owns [`take_truth`] and [`count_visible`]. Invariants: the physical part is read under the
//! world's lock together with the frame's snapshot (same instant); chunk `i` of the truth is
//! chunk `i` of the world and instance id `ID_CHUNK0 + i` of the frame.

use crate::camera::{Frame, ID_CHUNK0};
use crate::scene::bowl_world::Region;
use crate::scene::BowlWorld;
use lava_config::{FoodKind, PrimitiveClass};
use lava_msg::truth::{
    MAX_TRUTH_CHUNKS, PRIMITIVE_DEEP, PRIMITIVE_WIDE, REGION_BOWL, REGION_EATEN, REGION_OUT,
    REGION_SPOON,
};
use lava_msg::{Header, SimTruth};

/// The wire code of a food kind: 1 + its index in [`FoodKind::ALL`].
pub fn food_kind_code(kind: FoodKind) -> u32 {
    FoodKind::ALL
        .iter()
        .position(|k| *k == kind)
        .map_or(0, |i| i as u32 + 1)
}

/// The physical truth of `world` now (chunk pixels still 0: see [`count_visible`]).
pub fn take_truth(world: &BowlWorld, sequence: u64, capture_ns: u64) -> SimTruth {
    let cfg = world.config();
    let tally = world.tally();
    let pose = world.bowl().pose;
    let yaw = pose.rotation.euler_angles().2;
    let t = pose.translation.vector;
    let mut truth = SimTruth {
        header: Header {
            sequence,
            capture_ns,
            publish_ns: 0,
        },
        food_kind: food_kind_code(cfg.food.kind),
        primitive: match cfg.food.kind.primitive() {
            PrimitiveClass::Wide => PRIMITIVE_WIDE,
            PrimitiveClass::Deep => PRIMITIVE_DEEP,
        },
        depth_h_m: world.food_level(),
        food_left: if tally.initial > 0.0 {
            tally.in_bowl / tally.initial
        } else {
            0.0
        },
        bowl: [t.x, t.y, t.z, yaw],
        chunk_count: world.chunks().len() as u32,
        ..SimTruth::default()
    };
    for (i, chunk) in world.chunks().iter().take(MAX_TRUTH_CHUNKS).enumerate() {
        let cells: Vec<_> = chunk
            .bodies
            .iter()
            .filter_map(|&b| world.food().get(b))
            .collect();
        let n = cells.len().max(1) as f64;
        let mut centre = [0.0; 3];
        let (mut in_bowl, mut in_spoon) = (0, 0);
        for body in &cells {
            let p = world.food_centre(body);
            centre = [
                centre[0] + p.x / n,
                centre[1] + p.y / n,
                centre[2] + p.z / n,
            ];
            match world.region(body) {
                Region::Bowl => in_bowl += 1,
                Region::Spoon => in_spoon += 1,
                Region::Spilled | Region::Eaten => {}
            }
        }
        truth.chunk_centre[i] = centre;
        truth.chunk_region[i] = if chunk.eaten {
            REGION_EATEN
        } else if 2 * in_bowl > cells.len() {
            REGION_BOWL
        } else if 2 * in_spoon > cells.len() {
            REGION_SPOON
        } else {
            REGION_OUT
        };
        truth.chunk_broken[i] = u8::from(chunk.broken);
    }
    truth
}

/// Counts each listed chunk's visible pixels in `frame`.
pub fn count_visible(truth: &mut SimTruth, frame: &Frame) {
    let listed = truth.listed();
    truth.chunk_px = [0; MAX_TRUTH_CHUNKS];
    for &id in &frame.ids {
        if let Some(k) = id.checked_sub(ID_CHUNK0).map(usize::from) {
            if k < listed {
                truth.chunk_px[k] += 1;
            }
        }
    }
}
