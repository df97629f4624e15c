//! Replays the committed fuzz corpora (`tests/fuzz/corpus/`, grown by `scripts/fuzz`) through
//! the same target bodies the fuzzer runs (`lava_rtde::fuzz`): every input must return.

use lava_testkit::fuzz::replay;

#[test]
fn the_frame_and_decoder_corpus_replays() {
    let n = replay("rtde_frames", lava_rtde::fuzz::frames);
    println!("rtde_frames: {n} inputs replayed");
}

#[test]
fn the_client_session_corpus_replays() {
    let n = replay("rtde_client_session", lava_rtde::fuzz::client_session);
    println!("rtde_client_session: {n} inputs replayed");
}
