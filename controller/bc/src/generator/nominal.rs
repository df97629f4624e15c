//! The nominal (noise-free) demonstration of each family, in the bowl frame.
//!
//! Owns [`nominal_waypoints`]. Invariants: strokes head along the bowl +x
//! axis (yaw 0): the wall-guided scoop pushes toward the wall at `+x` and
//! climbs it; the direct scoop dips to `food_depth − 3 cm` (at least 8 mm
//! up), sweeps through the food and lifts back over the centre
//! ([`DIRECT_LIFT_X`]). The dish's open side faces the stroke and up
//! (`spoon_orientation`: normal `(cos pitch, 0, sin pitch)`; pitch pi/2 is
//! level), so the dish works nearly level, both strokes end with the tip
//! raised a little above level (1.65 to 1.7 rad) and lift at that pitch: what
//! is in the dish stays there. These are the keyframes of the bowl world's own
//! scripted scoops (`lava_sim::scene::TipScript`), which lift food there. Every waypoint lies inside the default
//! [`crate::BowlGeometry`] (or above it) and is reachable by the UR5e with the
//! default bowl pose and spoon.
//!
//! The wall-guided slide runs with the tip 4 mm above the floor (the bowl's
//! `floor_clearance`; the plate's leading edge about 1 mm over it) to 3 mm
//! past the floor's edge, into the flared wall (the fitted median, its corner
//! rounded, 3 mm short at the slide's height: [`WALL_SLIDE_END_X`]): low
//! enough that the dish gets under a tofu chunk instead of pushing it into
//! the wall. With the tip lip the simulated spoon had until
//! stop 26, scripted strokes at 6 mm broke 14 of 24 chunks, at 4 mm 6 of 24;
//! the bare plate breaks none (`cargo test -p lava-sim --test world_tofu`). A
//! slide that ends 6 mm short lifted 2 of 8 fruit chunks from against the
//! wall, 4 mm short 6 of 8 (`cargo test -p lava-sim --test world_scoop`).

use crate::family::TrajectoryFamily;
use crate::waypoint_path::Waypoint;
use nalgebra::Vector3;

/// Where (bowl frame x, m) the direct scoop's lift ends: 15 mm past the centre, from the
/// sweep's end 44 mm out. Lifted straight up at 44 mm, grains that fell off a heaped dish on
/// the way up hit the wall and rim and bounced out of a full bowl (cereal-5.5cm, seed
/// 20261232, bowl 2: 2 grains, 0.47 %, in the first lift; `RUST_LOG=lava_eval=trace`'s
/// `spilled` per 50 ticks). The 5.5 cm cereal, water and yogurt bowls of that seed, 3 each:
/// 4 -> 8 successes of 9, mean spillage cereal 1.40 -> 0 %, water 1.09 -> 0 %, yogurt 0.70 ->
/// 0.55 %. Scored on the fresh seed 20261236 (`lava-eval run --policies lava --configs
/// cereal-5.5cm,water-5.5cm,yogurt-5.5cm --bowls 3 --seed 20261236`): 6 -> 9 successes of 9,
/// mean spillage cereal 1.10 -> 0 %, water 0.78 -> 0 %, yogurt 0.93 -> 0.54 %, mean time to
/// clear within 3 %. The bowl world's own scripted direct scoop lifts over the centre too
/// (`lava_sim::scene::TipScript::direct_scoop`, at 20 mm).
pub const DIRECT_LIFT_X: f64 = 0.015;

/// Where (bowl frame x, m) the wall-guided slide ends: 3 mm past the floor's edge (55 mm),
/// into the flared wall, and the dish tips up 2 mm further. The fitted median rounds the
/// corner: its tip reaches 52 mm from the centre 4 mm up and 55 mm 9 mm up, 2.5 mm inside the
/// wall. Ended 2 mm short (53 mm, the median's tip at 51 mm), a stroke pushed jelly cubes to
/// the wall and tipped up in front of them: scripted strokes from the centre lifted 5 to 7 %
/// of a 2 cm fill with the tip at 50 to 51 mm, 19 % at 53 to 55 mm (four headings, the world
/// alone), and LAVA's first stroke into that fill lifted 7 cubes to 9 mm and dropped them all.
/// With this end (seed 20261239, 600 s): jelly-2cm 3 -> 38 % eaten, jelly-4cm 48 -> 91 %; the
/// fruit bowls of that seed (3) cleared in 100 to 260 s instead of 800 to 1150 s (and one
/// failure); tofu-4 and tofu-5 1 and 1 of 3 successes against 1 and 2 (a chunk over the rim
/// and a broken chunk either way). Scored on the fresh seed 20261241 with the jelly rules of
/// `lava_vision::policy` and the world's tally fix (`lava-eval run --policies lava --configs
/// tofu-4,tofu-5,fruit,soup-tofu --bowls 3`, against the code before all three): fruit 1 -> 3
/// successes of 3 (67 to 128 s; two had run out of the budget), tofu-4 2 -> 2, tofu-5 1 -> 2,
/// soup-tofu 0 -> 1.
pub const WALL_SLIDE_END_X: f64 = 0.058;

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
        // Slide the dish, nearly level, along the floor under the target and on to the wall
        // (the wall stops the chunk while the dish slides under it), tip it up against the
        // wall, lift.
        TrajectoryFamily::WallGuidedScoop => vec![
            wp(-0.030, 0.0, 0.140, 1.00, 0.0),
            // approach above and behind the target, the dish nearly level
            wp(-0.030, 0.0, 0.040, 1.20, 0.9),
            // descend behind the target to the floor
            wp(-0.025, 0.0, 0.004, 1.27, 0.6),
            // slide under the target towards the wall
            wp(WALL_SLIDE_END_X, 0.0, 0.004, 1.37, 1.0),
            // tip the dish up against the wall
            wp(WALL_SLIDE_END_X + 0.002, 0.0, 0.020, 1.70, 0.6),
            // lift out of the bowl, dish up
            wp(0.030, 0.0, 0.150, 1.70, 0.9),
        ],
        // Dip tilted into the food, sweep through it levelling the dish, tip it up, lift.
        TrajectoryFamily::DirectScoop => {
            let h = food_depth;
            let dip = (h - 0.030).max(0.008);
            vec![
                wp(-0.050, 0.0, 0.150, 0.90, 0.0),
                // approach above the food surface
                wp(-0.048, 0.0, h + 0.030, 0.97, 0.9),
                // dip into the food
                wp(-0.045, 0.0, dip, 0.97, 0.5),
                // sweep through the food, levelling the dish
                wp(0.040, 0.0, dip, 1.57, 1.5),
                // tip the dish up at the end of the sweep
                wp(0.044, 0.0, dip + 0.012, 1.65, 0.4),
                // lift, dish up, back over the bowl's centre: what falls off the heap on
                // the way lands in the bowl ([`DIRECT_LIFT_X`])
                wp(DIRECT_LIFT_X, 0.0, 0.160, 1.65, 1.1),
            ]
        }
    }
}
