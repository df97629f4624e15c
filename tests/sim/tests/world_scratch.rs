use lava_config::{FoodKind, WorldConfig};
use lava_sim::scene::{BowlWorld, TipScript};
#[test]
fn scratch() {
    for (kind, depth, d) in [(FoodKind::SoupTofu, 0.04, 0.02), (FoodKind::Water, 0.055, 0.02), (FoodKind::Cereal, 0.02, 0.015)] {
        let mut cfg = WorldConfig::default();
        cfg.food.kind = kind; cfg.food.depth = depth; cfg.food.chunks = 3;
        let mut w = BowlWorld::new(&cfg).unwrap();
        w.settle(100);
        println!("level {}", w.food_level());
        TipScript::direct_scoop(depth, d, 0.06, 0.0).play(&mut w, 0.1);
        println!("{} {depth} {d}: {:?}", kind.name(), w.tally());
    }
}
