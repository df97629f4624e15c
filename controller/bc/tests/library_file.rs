//! The library file round-trips and its version is checked on load.

mod common;

use common::TempDir;
use lava_bc::{LibraryError, TrajectoryLibrary};

#[test]
fn library_round_trips_and_refuses_other_versions() {
    let lib = common::small_library(3, 77);
    let dir = TempDir::new("lib");
    let path = dir.path().join("library.json");
    lib.save(&path).unwrap();
    let back = TrajectoryLibrary::load(&path).unwrap();
    assert!(back == lib, "library changed in a save/load round trip");

    let text = std::fs::read_to_string(&path).unwrap();
    let bumped = text.replacen("\"version\": 1", "\"version\": 2", 1);
    assert_ne!(bumped, text);
    std::fs::write(&path, bumped).unwrap();
    match TrajectoryLibrary::load(&path) {
        Err(LibraryError::UnsupportedVersion {
            found: 2,
            expected: 1,
            ..
        }) => {}
        other => panic!("expected UnsupportedVersion, got {other:?}"),
    }

    let mut broken = lib.clone();
    broken.families[0].joints.pop();
    assert!(matches!(
        broken.save(&path),
        Err(LibraryError::Inconsistent { .. })
    ));
}
