#![no_main]

// The card parser compiled on its own (it needs serde, toml and thiserror only), so that the
// fuzz build does not pull in ONNX Runtime and OpenCV; the corpus replay in
// vision/tests/fuzz_corpus.rs runs the same `fuzz` body from lava_vision::card.
#[path = "../../../vision/src/card.rs"]
#[allow(dead_code)]
mod card;

libfuzzer_sys::fuzz_target!(|data: &[u8]| card::fuzz(data));
