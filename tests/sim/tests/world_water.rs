//! Water in the bowl world: a bed of frictionless droplets flows (it levels into the crater a
//! scoop leaves and down the curved floor), and the spoon's thin tip lifts a one-layer bed.

use lava_config::{FoodKind, WorldConfig};
use lava_sim::scene::script::{Key, TipScript};
use lava_sim::scene::BowlWorld;

fn water(depth: f64) -> BowlWorld {
    let mut cfg = WorldConfig::default();
    cfg.food.kind = FoodKind::Water;
    cfg.food.depth = depth;
    let mut w = BowlWorld::new(&cfg).unwrap();
    w.settle(1000);
    w
}

/// Droplets left in the bowl whose centre is above the first layer (bowl frame z > 9 mm).
fn above_first_layer(w: &BowlWorld) -> usize {
    let bowl = w.bowl().clone();
    w.food()
        .iter()
        .filter(|b| !b.eaten && bowl.to_bowl(&w.food_centre(b)).z > 0.009)
        .count()
}

#[test]
fn a_bed_of_droplets_levels_into_the_crater_a_scoop_leaves() {
    let mut w = water(0.02);
    let upper = above_first_layer(&w);
    assert!(
        upper > 20,
        "2 cm of water is more than one layer: {upper} above it"
    );
    let taken = w.scoop_out(0.0, 0.0, 0.03, -1.0);
    assert!(taken > 20, "the crater took {taken} droplets");
    w.settle(1000);
    // With friction against the bowl (rapier's averaged 0.25) 7 droplets stayed on the
    // second layer and 18 at the wall; frictionless, the bed spreads into one layer.
    let upper = above_first_layer(&w);
    assert!(
        upper <= 2,
        "{upper} droplets still rest on others 2 s after the crater"
    );
}

/// A stroke through the centre along +x, 4 mm over the curved floor, its dish levelling from
/// `tilt` (tip down) at touchdown, then tip up and lift.
fn stroke(w: &BowlWorld, tilt: f64) -> TipScript {
    let bowl = w.config().bowl;
    let over = |x: f64| 0.004 + bowl.floor_z(x.abs());
    let key = |t, p, tilt| Key {
        t,
        p,
        heading: 0.0,
        tilt,
        roll: 0.0,
    };
    TipScript {
        keys: vec![
            key(0.0, [-0.045, 0.0, 0.03], tilt),
            key(0.5, [-0.045, 0.0, over(-0.045)], tilt),
            key(1.0, [0.0, 0.0, over(0.0)], tilt * 0.2),
            key(1.5, [0.035, 0.0, over(0.035)], 0.0),
            key(1.9, [0.035, 0.0, 0.008], -0.3),
            key(2.6, [0.035, 0.0, 0.12], -0.3),
        ],
    }
}

#[test]
fn a_direct_scoop_of_a_one_layer_bed_lifts_it() {
    let mut w = water(0.02);
    // Leave one layer: take every droplet resting on others.
    let taken = w.scoop_out(0.0, 0.0, 0.2, 0.009);
    assert!(taken > 20, "took {taken} droplets off the first layer");
    w.settle(500);
    let droplet = w.food()[0].mass;
    stroke(&w, 0.3).play(&mut w, 0.2);
    let held = (w.tally().in_spoon / droplet).round() as usize;
    println!("droplets lifted: {held}");
    // 11 with the bare plate; with the 4 mm tip lip the spoon had until stop 26, 3 (1 and 2
    // from a level or a steeper touchdown): the lip's face met the droplets above their
    // centre and pushed them ahead.
    assert!(
        held >= 6,
        "the stroke lifted {held} droplets of a one-layer bed"
    );
}
