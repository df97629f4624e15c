//! Replays a committed fuzz corpus (`tests/fuzz/corpus/<target>/`, grown by `scripts/fuzz`)
//! through a target's body, as an ordinary test: every input must return.

use std::path::Path;

/// Feeds every file of the corpus of `target` to `body` and returns how many there were.
///
/// # Panics
/// When the corpus folder cannot be read or is empty (a test helper: the panic is the test's
/// failure), or when `body` panics on an input.
pub fn replay(target: &str, body: fn(&[u8])) -> usize {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/fuzz/corpus")
        .join(target);
    let entries = match std::fs::read_dir(&dir) {
        Ok(e) => e,
        Err(e) => panic!("corpus {}: {e}", dir.display()),
    };
    let mut n = 0;
    for entry in entries.flatten() {
        let path = entry.path();
        match std::fs::read(&path) {
            Ok(bytes) => body(&bytes),
            Err(e) => panic!("corpus input {}: {e}", path.display()),
        }
        n += 1;
    }
    assert!(n > 0, "corpus {} is empty", dir.display());
    n
}
