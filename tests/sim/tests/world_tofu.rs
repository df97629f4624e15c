//! Tofu chunks: pressing one into the floor breaks it; a gentle wall-guided scoop does not,
//! and lifts it.

use lava_config::{FoodKind, WorldConfig};
use lava_sim::scene::script::{Key, TipScript};
use lava_sim::scene::BowlWorld;

/// One tofu chunk on the bowl's +x side, 3 cm from the centre.
fn one_chunk() -> BowlWorld {
    let mut cfg = WorldConfig::default();
    cfg.food.kind = FoodKind::Tofu;
    cfg.food.chunks = 1;
    cfg.food.chunk_positions = vec![[0.03, 0.0]];
    let mut w = BowlWorld::new(&cfg).unwrap();
    w.settle(100);
    w
}

#[test]
fn pressing_a_tofu_chunk_into_the_floor_breaks_it() {
    let mut w = one_chunk();
    // The dish, level, landing on the 25 mm chunk and pressing it down to 15 mm (the spoon
    // landing on a chunk: what `lava_vision`'s landing rule avoids). The dish held upright and
    // pushed through the chunk into the wall no longer breaks it without the tip lip the
    // spoon had until stop 26: the chunk's cells slip up the wall.
    let key = |t, x, z| Key {
        t,
        p: [x, 0.0, z],
        heading: 0.0,
        tilt: 0.0,
        roll: 0.0,
    };
    let press = TipScript {
        keys: vec![
            key(0.0, 0.045, 0.05),
            key(0.5, 0.045, 0.015),
            key(0.8, 0.045, 0.015),
        ],
    };
    press.play(&mut w, 0.1);
    let t = w.tally();
    println!("{t:?} peak {:.2} N", w.chunks()[0].peak_force);
    assert_eq!(t.chunks_broken, 1, "{t:?}");
}

#[test]
fn a_gentle_wall_guided_scoop_does_not_break_tofu_and_lifts_it() {
    let mut w = one_chunk();
    let depth = w.config().bowl.depth;
    let size = w.config().food.chunk_size;
    TipScript::wall_guided(0.03, size, depth, 0.0, 1.0).play(&mut w, 0.1);
    let t = w.tally();
    println!("{t:?} peak {:.2} N", w.chunks()[0].peak_force);
    assert_eq!(t.chunks_broken, 0, "{t:?}");
    assert_eq!(t.attempts, 1, "{t:?}");
    assert!(
        t.in_spoon > 0.99 * t.initial,
        "the chunk was not lifted: {t:?}"
    );
}

/// One tofu chunk `x` along the bowl's x axis (seeded yaw), settled for `settle` steps.
fn chunk_at(x: f64, seed: u64, settle: usize) -> BowlWorld {
    let mut cfg = WorldConfig::default();
    cfg.food.kind = FoodKind::Tofu;
    cfg.food.chunks = 1;
    cfg.food.seed = seed;
    cfg.food.chunk_positions = vec![[x, 0.0]];
    let mut w = BowlWorld::new(&cfg).unwrap();
    w.settle(settle);
    w
}

/// A keyframe of a stroke along the bowl's +x axis.
fn key(t: f64, x: f64, z: f64, tilt: f64) -> Key {
    Key {
        t,
        p: [x, 0.0, z],
        heading: 0.0,
        tilt,
        roll: 0.0,
    }
}

#[test]
fn a_wall_guided_stroke_leaves_a_chunk_behind_its_dish_in_the_bowl() {
    // A chunk on the -x side, under where the spoon's handle passes while the dish slides to
    // the +x wall, tips up and lifts (the demonstrations' keyframes).
    let mut w = chunk_at(-0.038, 1, 100);
    let stroke = TipScript {
        keys: vec![
            key(0.0, 0.012, 0.14, 0.57),
            key(0.9, 0.015, 0.04, 0.37),
            key(1.5, 0.02, 0.004, 0.30),
            key(2.5, 0.051, 0.004, 0.20),
            key(3.1, 0.053, 0.02, -0.13),
            key(4.0, 0.03, 0.15, -0.13),
        ],
    };
    stroke.play(&mut w, 0.2);
    let t = w.tally();
    let c = w.chunks()[0]
        .bodies
        .iter()
        .map(|&b| w.food_centre(&w.food()[b]).z);
    let top = c.fold(f64::NEG_INFINITY, f64::max) - w.bowl().pose.translation.z;
    println!("{t:?} highest cell {top:.3} m");
    assert!(top < 0.03, "the chunk left the floor: {top} m, {t:?}");
    assert_eq!(t.in_bowl, t.initial, "{t:?}");
    assert_eq!(t.chunks_broken, 0, "{t:?}");
}

/// Scripted strokes with the wall-guided demonstrations' keyframes under one chunk `r` from
/// the centre, the slide `slide_z` above the floor and ending at `wall_x`: how many of
/// `seeds` chunks (each at its own seeded yaw) break.
fn broken_by_strokes(r: f64, slide_z: f64, wall_x: f64, seeds: u64) -> usize {
    (1..=seeds)
        .filter(|&seed| {
            let mut w = chunk_at(r, seed, 300);
            let x0 = r - 0.045;
            TipScript {
                keys: vec![
                    key(0.0, x0 - 0.005, 0.04, 0.37),
                    key(0.6, x0, slide_z, 0.30),
                    key(1.6, wall_x, slide_z, 0.20),
                    key(2.2, wall_x + 0.002, 0.020, -0.13),
                    key(3.1, 0.030, 0.150, -0.13),
                ],
            }
            .play(&mut w, 0.1);
            w.chunks()[0].broken
        })
        .count()
}

#[test]
fn a_wall_guided_slide_low_over_the_floor_gets_under_tofu_without_breaking_it() {
    // The demonstrations' slide, 4 mm above the floor, to 2 mm short of the floor's edge
    // (the fitted median ends about 2 mm shorter still). With the 4 mm tip lip the spoon had
    // until stop 26 these strokes broke 6 of the 24 chunks (14 with the slide at 6 mm): the
    // lip's face pressed the chunk into the wall; the bare plate breaks none at either height.
    let mut broken = 0;
    for r in [0.025, 0.035, 0.045] {
        broken += broken_by_strokes(r, 0.004, 0.053, 8);
    }
    println!("broken of 24: {broken}");
    assert!(broken <= 1, "{broken} of 24 chunks broke under the slide");
}
