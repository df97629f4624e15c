//! The world configuration: the shipped file loads, the defaults are valid, and bad input is
//! refused with an error naming the field.

use lava_config::{from_str, load_any, AnyConfig, ConfigError, FoodKind, WorldFile};
use std::path::Path;

fn refused(text: &str, field: &str, value: &str) {
    let err = from_str::<WorldFile>(text, Path::new("world.toml")).unwrap_err();
    let msg = err.to_string();
    assert!(matches!(err, ConfigError::OutOfRange { .. }), "{msg}");
    for part in ["world.toml", field, value] {
        assert!(msg.contains(part), "{msg:?} lacks {part:?}");
    }
}

#[test]
fn the_shipped_world_file_loads() {
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../config/world.toml");
    let Ok(AnyConfig::World(w)) = load_any(&file) else {
        panic!("config/world.toml is not a world configuration");
    };
    assert_eq!(w.food.kind, FoodKind::Cereal);
    assert_eq!((w.camera.width, w.camera.height), (640, 480));
}

#[test]
fn an_unknown_food_kind_is_refused() {
    refused("[food]\nkind = \"pasta\"\n", "food.kind", "pasta");
}

#[test]
fn a_negative_amount_is_refused() {
    refused("[food]\ndepth = -0.02\n", "food.depth", "-0.02");
    refused(
        "[food]\nkind = \"tofu\"\nchunks = -3\n",
        "food.chunks",
        "-3",
    );
}

#[test]
fn a_depth_deeper_than_the_bowl_is_refused() {
    // The bowl is the workcell's (6 cm deep by default).
    refused("[food]\ndepth = 0.065\n", "food.depth", "0.065");
}

#[test]
fn chunks_that_cannot_fit_are_refused() {
    refused(
        "[food]\nkind = \"tofu\"\nchunks = 40\nchunk_size = 0.03\n",
        "food.chunks",
        "40",
    );
    // The same number of small chunks fits.
    from_str::<WorldFile>(
        "[food]\nkind = \"tofu\"\nchunks = 12\nchunk_size = 0.015\n",
        Path::new("world.toml"),
    )
    .unwrap();
}

#[test]
fn every_food_kind_name_round_trips() {
    for k in FoodKind::ALL {
        let text = format!("[food]\nkind = \"{}\"\n", k.name());
        let w = from_str::<WorldFile>(&text, Path::new("w.toml")).unwrap();
        assert_eq!(w.food.kind, k);
    }
}
