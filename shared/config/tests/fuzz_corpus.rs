//! Replays the committed config-loader fuzz corpus (`tests/fuzz/corpus/config_loaders`, grown
//! by `scripts/fuzz`) through `lava_config::fuzz::loaders`: every input must return.

#![allow(clippy::unwrap_used)]

#[test]
fn the_config_loader_corpus_replays() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/fuzz/corpus/config_loaders");
    let mut n = 0;
    for e in std::fs::read_dir(&dir).unwrap() {
        lava_config::fuzz::loaders(&std::fs::read(e.unwrap().path()).unwrap());
        n += 1;
    }
    assert!(n > 0, "{} is empty", dir.display());
}
