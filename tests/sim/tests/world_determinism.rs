//! Same seed, same outcome: two worlds built and scooped alike end bit for bit alike; another
//! seed places the food differently.

use lava_config::{FoodKind, WorldConfig};
use lava_sim::scene::{BowlWorld, TipScript};

fn run(kind: FoodKind, seed: u64) -> (Vec<[u32; 3]>, String) {
    let mut cfg = WorldConfig::default();
    cfg.food.kind = kind;
    cfg.food.seed = seed;
    cfg.food.depth = 0.02;
    cfg.food.chunks = if kind.has_chunks() { 3 } else { 0 };
    let mut w = BowlWorld::new(&cfg).unwrap();
    w.settle(50);
    TipScript::direct_scoop(0.02, 0.015, cfg.bowl.depth, 0.3).play(&mut w, 0.0);
    (w.fingerprint(), format!("{:?}", w.tally()))
}

#[test]
fn same_seed_same_outcome() {
    for kind in [FoodKind::Fruit, FoodKind::Tofu, FoodKind::Jelly] {
        let a = run(kind, 7);
        let b = run(kind, 7);
        assert_eq!(a.1, b.1, "{}: tallies differ", kind.name());
        assert!(a.0 == b.0, "{}: final positions differ", kind.name());
        let c = run(kind, 8);
        assert!(
            a.0 != c.0,
            "{}: another seed gave the same state",
            kind.name()
        );
    }
}
