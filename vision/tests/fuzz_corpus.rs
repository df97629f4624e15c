//! Replays the committed model-card fuzz corpus (`tests/fuzz/corpus/model_card/`) through the
//! body the fuzzer runs (`lava_vision::card::fuzz`): every input must return.

use lava_testkit::fuzz::replay;

#[test]
fn the_model_card_corpus_replays() {
    let n = replay("model_card", lava_vision::card::fuzz);
    println!("model_card: {n} inputs");
}

#[test]
fn the_shipped_cards_parse_through_the_fuzz_body() {
    for name in ["scoopnet", "targetnet", "depthnet"] {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("models")
            .join(format!("{name}.card.toml"));
        let text = std::fs::read_to_string(&path).unwrap_or_default();
        assert!(
            lava_vision::card::ModelCard::parse(&path, &text).is_ok(),
            "{name}"
        );
        lava_vision::card::fuzz(text.as_bytes());
    }
}
