//! Which commands carry which flags, with the shipped models through the real ONNX Runtime on
//! rendered bowls: a loose bite (`FLAG_LOOSE_BITE`: the controller carries it tipped back
//! further) is LAVA's in a bowl TargetNet shows jelly in, and no other; a fragile primitive
//! (`FLAG_FRAGILE`: the controller runs it slower) is LAVA's at a chunk TargetNet names tofu,
//! not at a fruit piece (rigid), cereal or jelly; a gentle carry (`FLAG_GENTLE_CARRY`: the
//! controller lifts and carries the bite slower) is LAVA's for deep food and jelly, not for
//! chunks. The baselines', which do not tell foods apart, carry none of them.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use common::{render, runtime, view};
use lava_config::{FoodKind, WorkcellConfig};
use lava_vision::nets::Networks;
use lava_vision::pipeline::Pipeline;
use lava_vision::policy::PolicyKind;

/// The loose-bite, fragile and gentle-carry flags of `kind`'s first command in a `food` bowl
/// (the outcome and the command it gives must agree).
fn flags(kind: PolicyKind, food: FoodKind) -> (bool, bool, bool) {
    let nets = Networks::load(runtime(), &lava_vision::default_models_dir(), 1).unwrap();
    let policy = lava_config::vision::PolicyParams::default();
    let mut p = Pipeline::new(nets, &WorkcellConfig::default(), &policy).with_policy(kind);
    let o = p.decide(&view(&render(food), 1)).unwrap();
    let cmd = o.command(1, 1);
    assert_eq!(cmd.is_loose_bite(), o.loose_bite, "{kind:?} {food:?}");
    assert_eq!(cmd.is_fragile(), o.fragile, "{kind:?} {food:?}");
    assert_eq!(cmd.is_gentle_carry(), o.gentle_carry, "{kind:?} {food:?}");
    assert!(cmd.bowl_pose().is_some(), "the bowl pose is still flagged");
    (o.loose_bite, o.fragile, o.gentle_carry)
}

#[test]
fn lava_flags_jelly_bites_loose_primitives_at_tofu_fragile_loose_food_gentle_and_no_others() {
    // (loose bite, fragile, gentle carry) of LAVA's first command.
    let lava = [
        (FoodKind::Jelly, (true, false, true)),
        (FoodKind::Tofu, (false, true, false)),
        (FoodKind::Fruit, (false, false, false)),
        (FoodKind::Cereal, (false, false, true)),
        (FoodKind::Yogurt, (false, false, true)),
    ];
    for (food, want) in lava {
        assert_eq!(flags(PolicyKind::Lava, food), want, "{food:?}");
    }
    for kind in [PolicyKind::LavaLow, PolicyKind::Fts] {
        for food in [FoodKind::Jelly, FoodKind::Tofu, FoodKind::Cereal] {
            assert_eq!(
                flags(kind, food),
                (false, false, false),
                "{kind:?} {food:?}"
            );
        }
    }
}
