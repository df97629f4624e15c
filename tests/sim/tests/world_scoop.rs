//! Scripted scoops in the bowl world: mass conservation, every food kind lifts food, a tilted
//! full spoon spills.

use lava_config::{FoodKind, WorldConfig};
use lava_sim::scene::script::{Key, TipScript};
use lava_sim::scene::{BowlWorld, Tally};

fn world(kind: FoodKind, depth: f64, chunks: usize) -> BowlWorld {
    let mut cfg = WorldConfig::default();
    cfg.food.kind = kind;
    cfg.food.depth = if kind.has_depth() { depth } else { 0.0 };
    cfg.food.chunks = if kind.has_chunks() { chunks } else { 0 };
    BowlWorld::new(&cfg).unwrap()
}

fn level(w: &BowlWorld) -> f64 {
    let c = &w.config().food;
    if c.kind.has_depth() {
        c.depth
    } else {
        c.chunk_size
    }
}

fn scoop(w: &mut BowlWorld) -> Tally {
    w.settle(100);
    let lvl = level(w);
    let script = TipScript::direct_scoop(lvl, 0.02, w.config().bowl.depth, 0.0);
    script.play(w, 0.1);
    w.tally()
}

fn assert_conserved(t: &Tally) {
    let sum = t.in_spoon + t.in_bowl + t.spilled + t.eaten;
    assert!(
        (sum - t.initial).abs() <= 1e-9 * t.initial.max(1.0),
        "bowl {} + spoon {} + spilled {} + eaten {} = {sum} != initial {}",
        t.in_bowl,
        t.in_spoon,
        t.spilled,
        t.eaten,
        t.initial
    );
}

#[test]
fn mass_is_conserved_over_a_scripted_scoop() {
    let mut w = world(FoodKind::Cereal, 0.02, 0);
    let t0 = w.tally();
    assert!(t0.initial > 0.0);
    assert_eq!(t0.in_bowl, t0.initial, "all food starts in the bowl");
    let t = scoop(&mut w);
    assert_conserved(&t);
    assert!(
        w.lowest_food() > -w.config().bowl.wall - 0.002,
        "food tunnelled through the bowl or the table: lowest centre {}",
        w.lowest_food()
    );
    println!("{t:?}");
}

#[test]
fn a_scripted_scoop_of_cereal_lifts_food() {
    let mut w = world(FoodKind::Cereal, 0.02, 0);
    let t = scoop(&mut w);
    assert_eq!(t.attempts, 1, "{t:?}");
    assert!(t.in_spoon > 0.0, "{t:?}");
}

#[test]
fn a_scripted_scoop_of_each_food_kind_lifts_some_food() {
    let mut failures = Vec::new();
    for kind in FoodKind::ALL {
        if kind == FoodKind::Cereal {
            continue; // its own test above
        }
        // Liquids at the paper's middle depth: at 2 cm the 6 mm droplets make under two
        // layers and a direct scoop lifts about 1 % of them; soup is deeper than its tofu
        // chunks (2.5 cm), as served.
        let depth = if matches!(kind, FoodKind::SoupTofu | FoodKind::Water) {
            0.04
        } else {
            0.02
        };
        let mut w = world(kind, depth, 3);
        // Chunks and jelly take the wide primitive (the paper's wall-guided scoop).
        let wide = kind == FoodKind::Jelly || (kind.has_chunks() && !kind.has_depth());
        let t = if wide {
            w.settle(100);
            let c = w.chunks()[0].bodies[0];
            let p = w.bowl().to_bowl(&w.food_centre(&w.food()[c]));
            let heading = p.y.atan2(p.x);
            let r = (p.x * p.x + p.y * p.y).sqrt();
            let size = w.config().food.chunk_size;
            TipScript::wall_guided(r, size, w.config().bowl.depth, heading, 1.0).play(&mut w, 0.1);
            w.tally()
        } else {
            scoop(&mut w)
        };
        assert_conserved(&t);
        println!("{}: {t:?}", kind.name());
        if t.attempts != 1 || t.in_spoon <= 0.0 {
            failures.push(format!("{}: {t:?}", kind.name()));
        }
    }
    assert!(failures.is_empty(), "no food lifted: {failures:#?}");
}

#[test]
fn tilting_a_full_spoon_spills() {
    let mut w = world(FoodKind::Cereal, 0.02, 0);
    let t = scoop(&mut w);
    let full = t.in_spoon;
    assert!(full > 0.0, "the scoop must fill the spoon first: {t:?}");
    assert_eq!(t.spilled, 0.0, "{t:?}");
    // Carry the spoon out over the table beside the bowl, then roll the dish over.
    let rim = w.config().bowl.rim_radius;
    let top = w.config().bowl.depth + 0.12;
    let key = |t, x, roll| Key {
        t,
        p: [x, 0.0, top],
        heading: 0.0,
        tilt: -0.15,
        roll,
    };
    let tilt = TipScript {
        keys: vec![
            key(0.0, 0.02, 0.0),
            key(0.8, rim + 0.12, 0.0),
            key(1.4, rim + 0.12, 2.0),
        ],
    };
    tilt.play(&mut w, 0.6);
    let after = w.tally();
    assert_conserved(&after);
    assert!(
        after.spilled > 0.0 && after.in_spoon < full,
        "tilting did not spill: before {t:?}, after {after:?}"
    );
}

#[test]
fn the_floor_is_curved_by_its_sag_and_the_food_rests_on_it() {
    let lowest = |sag: f64| {
        let mut cfg = WorldConfig::default();
        cfg.food.kind = FoodKind::Cereal;
        cfg.food.depth = 0.02;
        cfg.bowl.floor_sag = sag;
        let mut w = BowlWorld::new(&cfg).unwrap();
        w.settle(500);
        assert_conserved(&w.tally());
        w.lowest_food()
    };
    let flat = lowest(0.0);
    let curved = lowest(0.006);
    let radius = WorldConfig::default().food.particle_radius;
    assert!(
        (flat - radius).abs() < 0.002,
        "on a flat floor the lowest grain's centre is one radius up: {flat:.4} m"
    );
    assert!(
        curved < flat - 0.003,
        "on a floor sagging 6 mm the lowest grain rests lower: {curved:.4} m vs {flat:.4} m"
    );
}

/// Scripted wall-guided strokes at a fruit chunk against the +x wall (43 mm out), the slide
/// 4 mm over the floor and ending at `wall_x`: how many of 8 seeded chunks it lifts.
fn fruit_lifted_by_slides_to(wall_x: f64, tip_up_x: f64) -> usize {
    (1..=8u64)
        .filter(|&seed| {
            let mut cfg = WorldConfig::default();
            cfg.food.kind = FoodKind::Fruit;
            cfg.food.depth = 0.0;
            cfg.food.chunks = 1;
            cfg.food.seed = seed;
            cfg.food.chunk_positions = vec![[0.043, 0.0]];
            let mut w = BowlWorld::new(&cfg).unwrap();
            w.settle(300);
            let key = |t, x, z, tilt| Key {
                t,
                p: [x, 0.0, z],
                heading: 0.0,
                tilt,
                roll: 0.0,
            };
            TipScript {
                keys: vec![
                    key(0.0, 0.023, 0.04, 0.37),
                    key(0.6, 0.028, 0.004, 0.30),
                    key(1.6, wall_x, 0.004, 0.20),
                    key(2.2, tip_up_x, 0.020, -0.13),
                    key(3.1, 0.030, 0.150, -0.13),
                ],
            }
            .play(&mut w, 0.1);
            let t = w.tally();
            t.in_spoon > 0.5 * t.initial
        })
        .count()
}

#[test]
fn a_wall_guided_slide_must_reach_near_the_floors_edge_to_lift_fruit_off_the_wall() {
    // The floor's edge is 55 mm out: 4 mm short gets under the chunk (6 of 8), 6 mm short
    // mostly does not (2 of 8; 0 with the tip lip the spoon had until stop 26), where the
    // demonstrations' fitted median would end with its slide keyframe 2 mm further in.
    let near = fruit_lifted_by_slides_to(0.051, 0.053);
    let short = fruit_lifted_by_slides_to(0.049, 0.049);
    println!("fruit lifted of 8: slide to 51 mm {near}, to 49 mm {short}");
    assert!(
        near >= 5,
        "only {near} of 8 lifted from 4 mm short of the edge"
    );
    assert!(
        short < near,
        "6 mm short lifted {short}, no fewer than 4 mm short ({near})"
    );
}
