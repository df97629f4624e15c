//! The bodies of the coverage-guided fuzz targets (`tests/fuzz`, cargo-fuzz) for the RTDE
//! decoders, kept here so that the corpus replay in `scripts/test` (an ordinary test) runs the
//! very same code without libFuzzer.
//!
//! Invariant: every function accepts any bytes and returns; a panic is a bug.

use crate::{
    split_frame, ClientMessage, ClientSession, FieldType, PackageType, ProtocolVersion, Recipe,
    ServerMessage, SessionConfig, DEFAULT_MAX_PACKAGE,
};

/// The frame splitter and both decoders (client and server packages), framed and raw, in
/// both protocol versions, and the recipe reader.
pub fn frames(data: &[u8]) {
    for v in [ProtocolVersion::V1, ProtocolVersion::V2] {
        let mut rest = data;
        while let Ok(Some(f)) = split_frame(rest, DEFAULT_MAX_PACKAGE) {
            let _ = ClientMessage::decode(f.kind, f.payload, v);
            let _ = ServerMessage::decode(f.kind, f.payload, v);
            rest = rest.get(f.len..).unwrap_or(&[]);
        }
        if let Some((&k, payload)) = data.split_first() {
            if let Ok(kind) = PackageType::from_byte(k) {
                let _ = ClientMessage::decode(kind, payload, v);
                let _ = ServerMessage::decode(kind, payload, v);
            }
        }
    }
    let recipe = Recipe::new(
        Some(1),
        vec![FieldType::Vector6d, FieldType::Int32, FieldType::Bool],
    );
    for i in 0..4 {
        let _ = recipe.read(data, i);
    }
}

/// The client session fed `data` in chunks of the first byte's size (1..=64).
pub fn client_session(data: &[u8]) {
    let Some((&cut, bytes)) = data.split_first() else {
        return;
    };
    let cfg = SessionConfig {
        outputs: "timestamp,actual_q".to_owned(),
        frequency: 500.0,
        inputs: vec!["input_int_register_0".to_owned()],
        step_timeout_ns: 1_000_000,
        start: true,
    };
    let mut s = ClientSession::new(cfg, 0);
    for (i, chunk) in bytes.chunks(usize::from(cut % 64) + 1).enumerate() {
        let _ = s.handle_bytes(i as u64, chunk);
        while s.poll_event().is_some() {}
        let n = s.transmit().len();
        s.transmitted(n);
    }
    s.handle_timeout(u64::MAX);
}
