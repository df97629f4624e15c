//! Replays the committed fuzz corpora of the simulator's targets (`tests/fuzz/corpus/`) through
//! the bodies the fuzzer runs (`lava_sim::fuzz`): every input must return.

use lava_testkit::fuzz::replay;

#[test]
fn the_server_session_corpus_replays() {
    let n = replay("sim_server_session", lava_sim::fuzz::server_session);
    println!("sim_server_session: {n} inputs");
}

#[test]
fn the_dashboard_corpus_replays() {
    let n = replay("dashboard_lines", lava_sim::fuzz::dashboard_lines);
    println!("dashboard_lines: {n} inputs");
}
