//! Replays the committed config-loader fuzz corpus (`tests/fuzz/corpus/config_loaders`, grown
//! by `scripts/fuzz`) through `lava_config::fuzz::loaders`: every input must return.

#[test]
fn the_config_loader_corpus_replays() {
    let n = lava_testkit::fuzz::replay("config_loaders", lava_config::fuzz::loaders);
    println!("config_loaders: {n} inputs replayed");
}
