//! Tofu chunks: pressing one hard against the wall breaks it; a gentle wall-guided scoop does
//! not, and lifts it.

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
fn pressing_a_tofu_chunk_hard_against_the_wall_breaks_it() {
    let mut w = one_chunk();
    let r = w.config().bowl.floor_radius;
    // The dish held upright, its back plate pushing +x through the chunk into the wall.
    let key = |t, x, z| Key {
        t,
        p: [x, 0.0, z],
        heading: std::f64::consts::PI,
        tilt: std::f64::consts::FRAC_PI_2,
        roll: 0.0,
    };
    let press = TipScript {
        keys: vec![
            key(0.0, -0.01, 0.04),
            key(0.4, -0.01, 0.008),
            key(1.2, r + 0.02, 0.008),
            key(1.6, r + 0.02, 0.008),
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
