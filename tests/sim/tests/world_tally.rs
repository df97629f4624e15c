//! The tally of bites and spillage: a bite is what the spoon carries to the bite-transfer
//! pose; it is counted once and leaves the world; food pushed out of the bowl is spillage and
//! never clears it.

use lava_config::{FoodKind, SuccessThresholds, WorldConfig};
use lava_sim::scene::script::{Key, TipScript};
use lava_sim::scene::{BowlWorld, Outcome, Tally};
use nalgebra::{Isometry3, Point3, Translation3};

/// One tofu chunk 3 cm from the centre, scooped by a gentle wall-guided scoop (the spoon ends
/// lifted above the bowl with the chunk in it).
fn scooped_chunk() -> BowlWorld {
    let mut cfg = WorldConfig::default();
    cfg.food.kind = FoodKind::Tofu;
    cfg.food.chunks = 1;
    cfg.food.chunk_positions = vec![[0.03, 0.0]];
    let mut w = BowlWorld::new(&cfg).unwrap();
    w.settle(100);
    let depth = w.config().bowl.depth;
    let size = w.config().food.chunk_size;
    TipScript::wall_guided(0.03, size, depth, 0.0, 1.0).play(&mut w, 0.1);
    let t = w.tally();
    assert!(
        t.in_spoon > 0.99 * t.initial,
        "the scoop must lift the chunk: {t:?}"
    );
    w
}

/// Moves the tip in a straight line to `to` (base frame) over `secs`, keeping its orientation.
fn carry(w: &mut BowlWorld, to: Point3<f64>, secs: f64) {
    let start = w.spoon().pose;
    let from = Point3::from(start.translation.vector);
    let n = (secs / w.config().dt).ceil() as usize;
    for i in 1..=n {
        let s = i as f64 / n as f64;
        let s = s * s * (3.0 - 2.0 * s);
        let p = from + (to - from) * s;
        w.set_tip_pose(Isometry3::from_parts(
            Translation3::from(p.coords),
            start.rotation,
        ));
        w.step();
    }
}

fn assert_conserved(t: &Tally) {
    let sum = t.in_spoon + t.in_bowl + t.spilled + t.eaten;
    assert!((sum - t.initial).abs() <= 1e-9, "{t:?}");
    let bites: f64 = t.bites.iter().map(|b| b.mass).sum();
    assert!((bites - t.eaten).abs() <= 1e-12, "{t:?}");
}

fn thresholds() -> SuccessThresholds {
    WorldConfig::default().success
}

#[test]
fn a_bite_is_counted_once_and_leaves_the_world() {
    let mut w = scooped_chunk();
    let transfer = w.transfer_tip();
    carry(&mut w, transfer, 2.5);
    let t = w.tally();
    assert_conserved(&t);
    assert_eq!(t.bites.len(), 1, "{t:?}");
    assert_eq!(t.bites[0].chunks, 1, "{t:?}");
    assert_eq!(t.chunks_eaten, 1, "{t:?}");
    assert!((t.eaten - t.initial).abs() < 1e-12, "{t:?}");
    assert_eq!(
        t.in_spoon, 0.0,
        "eaten food is no longer in the spoon: {t:?}"
    );
    assert!(t.bowl_empty, "{t:?}");
    assert_eq!(t.outcome(&thresholds()), Outcome::Success, "{t:?}");
    // Holding at the transfer pose, leaving and coming back: still one bite.
    w.settle(250);
    let away = transfer + nalgebra::Vector3::new(0.0, 0.0, 0.1);
    carry(&mut w, away, 0.5);
    carry(&mut w, transfer, 0.5);
    let again = w.tally();
    assert_conserved(&again);
    assert_eq!(again.bites.len(), 1, "an empty spoon is no bite: {again:?}");
    assert_eq!(again.eaten, t.eaten);
    // The eaten chunk is gone from the world: not in the bowl, not drawn.
    assert!(w.food().iter().all(|b| b.eaten));
}

#[test]
fn food_tipped_out_of_the_bowl_is_spillage_and_never_clears_it() {
    let mut w = scooped_chunk();
    // Carry the chunk out over the table beside the bowl and roll the dish over.
    let rim = w.config().bowl.rim_radius;
    let top = w.config().bowl.depth + 0.12;
    let key = |t, x, roll| Key {
        t,
        p: [x, 0.0, top],
        heading: 0.0,
        tilt: -0.15,
        roll,
    };
    let tip_out = TipScript {
        keys: vec![
            key(0.0, 0.02, 0.0),
            key(0.8, rim + 0.15, 0.0),
            key(1.4, rim + 0.15, 2.5),
        ],
    };
    tip_out.play(&mut w, 1.5);
    let t = w.tally();
    assert_conserved(&t);
    assert!(
        t.spilled > 0.99 * t.initial,
        "the chunk must land on the table: {t:?}"
    );
    assert!(t.bowl_empty, "{t:?}");
    assert_eq!(t.eaten, 0.0);
    assert_eq!(t.outcome(&thresholds()), Outcome::Failure, "{t:?}");
    // Bringing the empty spoon to the transfer pose eats nothing.
    let transfer = w.transfer_tip();
    carry(&mut w, transfer, 2.5);
    let after = w.tally();
    assert!(after.bites.is_empty(), "{after:?}");
    assert_eq!(after.outcome(&thresholds()), Outcome::Failure);
}

#[test]
fn outcomes_follow_the_thresholds() {
    let mut w = scooped_chunk();
    let transfer = w.transfer_tip();
    carry(&mut w, transfer, 2.5);
    let mut t = w.tally();
    let th = thresholds();
    assert_eq!(t.outcome(&th), Outcome::Success);
    t.chunks_broken = th.max_broken + 1;
    assert_eq!(
        t.outcome(&th),
        Outcome::Partial,
        "broken chunks make it partial"
    );
    t.chunks_broken = 0;
    t.spilled = (th.spill_tolerance + 0.01) * t.initial;
    assert_eq!(
        t.outcome(&th),
        Outcome::Partial,
        "some spillage makes it partial"
    );
    t.spilled = (th.partial_spill_max + 0.01) * t.initial;
    assert_eq!(
        t.outcome(&th),
        Outcome::Failure,
        "much spillage is a failure"
    );
    t.spilled = 0.0;
    t.bowl_empty = false;
    assert_eq!(
        t.outcome(&th),
        Outcome::Failure,
        "a bowl not emptied is a failure"
    );
}

#[test]
fn a_chunk_the_dish_has_sunk_into_behind_its_back_rim_is_held_by_the_spoon() {
    use lava_sim::scene::bowl_world::Region;
    use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};
    let mut cfg = WorldConfig::default();
    cfg.food.kind = FoodKind::Tofu;
    cfg.food.chunks = 1;
    cfg.food.chunk_positions = vec![[0.0, 0.0]];
    let mut w = BowlWorld::new(&cfg).unwrap();
    w.settle(50);
    let cells = w.chunks()[0].bodies.clone();
    let centre = cells
        .iter()
        .map(|&i| w.food_centre(&w.food()[i]).coords)
        .sum::<Vector3<f64>>()
        / cells.len() as f64;
    // The dish level and open upward, its axis along base +x, placed so that the chunk's
    // centre lies 6 mm over the plate and 3.5 mm behind the back rim: half of its cells are
    // up to 10 mm behind the back rim, as the kinematic dish leaves a chunk it sank into.
    let r = Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[
        Vector3::z(),
        -Vector3::y(),
        Vector3::x(),
    ]));
    let local = Vector3::new(0.006, 0.0, -w.config().spoon.dish_length - 0.0035);
    let pose = Isometry3::from_parts(
        Translation3::from(centre - r * local),
        UnitQuaternion::from_rotation_matrix(&r),
    );
    w.teleport_tip(pose);
    for &i in &cells {
        let b = &w.food()[i];
        let at = w.spoon().pose.inverse_transform_point(&w.food_centre(b));
        assert_eq!(w.region(b), Region::Spoon, "a cell at {at:?} (tip frame)");
    }
}
