//! Replays the committed fuzz corpora (`tests/fuzz/corpus/`, grown by `scripts/fuzz`) through
//! the same target bodies the fuzzer runs (`lava_rtde::fuzz`): every input must return.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::Path;

fn replay(target: &str, body: fn(&[u8])) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/fuzz/corpus")
        .join(target);
    let mut n = 0;
    for e in std::fs::read_dir(&dir).unwrap() {
        let path = e.unwrap().path();
        body(&std::fs::read(&path).unwrap());
        n += 1;
    }
    assert!(n > 0, "{} is empty", dir.display());
    println!("{target}: {n} inputs replayed");
}

#[test]
fn the_frame_and_decoder_corpus_replays() {
    replay("rtde_frames", lava_rtde::fuzz::frames);
}

#[test]
fn the_client_session_corpus_replays() {
    replay("rtde_client_session", lava_rtde::fuzz::client_session);
}
