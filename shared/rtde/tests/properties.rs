//! Property tests: every encodable message round-trips, and arbitrary bytes never make a
//! decoder panic or read out of bounds (it returns an error or a message).

// Test code: panicking on a broken expectation is how a test fails.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::indexing_slicing
)]

use lava_rtde::*;
use proptest::prelude::*;

fn version() -> impl Strategy<Value = ProtocolVersion> {
    prop_oneof![Just(ProtocolVersion::V1), Just(ProtocolVersion::V2)]
}

fn level() -> impl Strategy<Value = MessageLevel> {
    prop_oneof![
        Just(MessageLevel::Exception),
        Just(MessageLevel::Error),
        Just(MessageLevel::Warning),
        Just(MessageLevel::Info)
    ]
}

fn value() -> impl Strategy<Value = Value> {
    prop_oneof![
        any::<bool>().prop_map(Value::Bool),
        any::<u8>().prop_map(Value::Uint8),
        any::<u32>().prop_map(Value::Uint32),
        any::<u64>().prop_map(Value::Uint64),
        any::<i32>().prop_map(Value::Int32),
        (-1e9f64..1e9).prop_map(Value::Double),
        prop::array::uniform3(-1e9f64..1e9).prop_map(Value::Vector3d),
        prop::array::uniform6(-1e9f64..1e9).prop_map(Value::Vector6d),
        prop::array::uniform6(any::<i32>()).prop_map(Value::Vector6Int32),
        prop::array::uniform6(any::<u32>()).prop_map(Value::Vector6Uint32),
    ]
}

proptest! {
    #[test]
    fn text_messages_round_trip(msg in "[ -~]{0,200}", src in "[ -~]{0,40}", lvl in level(), v in version()) {
        let source = if v == ProtocolVersion::V1 { "" } else { src.as_str() };
        let m = TextMessage { message: &msg, source, level: lvl };
        let mut buf = [0u8; 512];
        let sent = ServerMessage::Text(m);
        let n = sent.encode(&mut buf, v).unwrap();
        let f = split_frame(&buf[..n], DEFAULT_MAX_PACKAGE).unwrap().unwrap();
        prop_assert_eq!(ServerMessage::decode(f.kind, f.payload, v).unwrap(), sent);
        let n = ClientMessage::Text(m).encode(&mut buf, v).unwrap();
        let f = split_frame(&buf[..n], DEFAULT_MAX_PACKAGE).unwrap().unwrap();
        prop_assert_eq!(ClientMessage::decode(f.kind, f.payload, v).unwrap(), ClientMessage::Text(m));
    }

    #[test]
    fn setup_messages_round_trip(names in "[a-z_0-9,]{0,300}", freq in 1.0f64..500.0, id in any::<u8>(), v in version()) {
        let mut buf = [0u8; 1024];
        let frequency = (v == ProtocolVersion::V2).then_some(freq);
        let recipe_id = (v == ProtocolVersion::V2).then_some(id);
        let client = [
            ClientMessage::SetupOutputs { frequency, names: &names },
            ClientMessage::SetupInputs { names: &names },
            ClientMessage::RequestProtocolVersion { version: u16::from(id) },
            ClientMessage::Data { recipe_id: id, payload: names.as_bytes() },
            ClientMessage::Start, ClientMessage::Pause, ClientMessage::GetUrcontrolVersion,
        ];
        for m in client {
            let n = m.encode(&mut buf, v).unwrap();
            let f = split_frame(&buf[..n], DEFAULT_MAX_PACKAGE).unwrap().unwrap();
            prop_assert_eq!(f.len, n);
            prop_assert_eq!(ClientMessage::decode(f.kind, f.payload, v).unwrap(), m);
        }
        let server = [
            ServerMessage::SetupOutputs { recipe_id, types: &names },
            ServerMessage::SetupInputs { recipe_id: id, types: &names },
            ServerMessage::Data { recipe_id, payload: names.as_bytes() },
            ServerMessage::Start(id % 2 == 0), ServerMessage::Pause(id % 3 == 0),
            ServerMessage::ProtocolVersionAccepted(id > 7),
            ServerMessage::UrcontrolVersion(ControllerVersion { major: u32::from(id), minor: 2, bugfix: 3, build: 4 }),
        ];
        for m in server {
            let n = m.encode(&mut buf, v).unwrap();
            let f = split_frame(&buf[..n], DEFAULT_MAX_PACKAGE).unwrap().unwrap();
            prop_assert_eq!(ServerMessage::decode(f.kind, f.payload, v).unwrap(), m);
        }
    }

    #[test]
    fn data_packages_round_trip(values in prop::collection::vec(value(), 0..40), id in any::<u8>(), v in version()) {
        // An output recipe: protocol v1 outputs carry no recipe id.
        let recipe_id = (v == ProtocolVersion::V2).then_some(id);
        let recipe = Recipe::new(recipe_id, values.iter().map(Value::field_type).collect());
        let mut buf = [0u8; 4096];
        let n = recipe.encode(&values, &mut buf).unwrap();
        prop_assert_eq!(n, recipe.package_len());
        let f = split_frame(&buf[..n], DEFAULT_MAX_PACKAGE).unwrap().unwrap();
        let ServerMessage::Data { recipe_id, payload } = ServerMessage::decode(f.kind, f.payload, v).unwrap() else {
            panic!("not a data package");
        };
        prop_assert_eq!(recipe_id, recipe.id());
        recipe.check(payload).unwrap();
        for (i, expected) in values.iter().enumerate() {
            prop_assert_eq!(recipe.read(payload, i).unwrap(), *expected);
        }
        // Writing field by field into a payload gives the same bytes.
        let mut packed = vec![0u8; recipe.payload_len()];
        for (i, x) in values.iter().enumerate() {
            recipe.write(&mut packed, i, *x).unwrap();
        }
        prop_assert_eq!(&packed[..], payload);
    }

    /// The fuzz test of every decoder: arbitrary bytes, any limit, either version.
    #[test]
    fn arbitrary_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..600), limit in 0usize..700, v in version()) {
        if let Ok(Some(f)) = split_frame(&bytes, limit) {
            prop_assert!(f.len <= bytes.len() && f.len >= HEADER_LEN && f.len <= limit);
            let _ = ClientMessage::decode(f.kind, f.payload, v);
            let _ = ServerMessage::decode(f.kind, f.payload, v);
        }
        // Decoders on raw payloads of every type, framing aside.
        for kind in [b'V', b'v', b'M', b'U', b'O', b'I', b'S', b'P'] {
            let kind = PackageType::from_byte(kind).unwrap();
            let _ = ClientMessage::decode(kind, &bytes, v);
            let _ = ServerMessage::decode(kind, &bytes, v);
        }
        let recipe = Recipe::new(Some(1), vec![FieldType::Vector6d, FieldType::Int32, FieldType::Bool]);
        for i in 0..4 {
            let _ = recipe.read(&bytes, i);
        }
        let _ = Recipe::from_reply(Some(1), &String::from_utf8_lossy(&bytes), &String::from_utf8_lossy(&bytes));
    }

    /// Random chunking of a valid stream reassembles to the same packages.
    #[test]
    fn stream_buffer_reassembles_any_chunking(cuts in prop::collection::vec(1usize..9, 1..60)) {
        let mut stream = Vec::new();
        let mut buf = [0u8; 64];
        for i in 0..20u16 {
            let n = ClientMessage::RequestProtocolVersion { version: i }.encode(&mut buf, ProtocolVersion::V2).unwrap();
            stream.extend_from_slice(&buf[..n]);
        }
        let mut sb = StreamBuffer::new(16, 8);
        let mut seen = Vec::new();
        let mut at = 0;
        let mut cut = cuts.iter().cycle();
        while at < stream.len() {
            let n = (*cut.next().unwrap()).min(stream.len() - at);
            let spare = sb.spare();
            let n = n.min(spare.len());
            spare[..n].copy_from_slice(&stream[at..at + n]);
            sb.commit(n);
            at += n;
            while let Some(f) = sb.peek().unwrap() {
                let ClientMessage::RequestProtocolVersion { version } = ClientMessage::decode(f.kind, f.payload, ProtocolVersion::V2).unwrap() else { panic!() };
                let len = f.len;
                seen.push(version);
                sb.consume(len);
            }
        }
        prop_assert_eq!(seen, (0..20).collect::<Vec<u16>>());
    }

    /// Arbitrary bytes, cut anywhere, never make the client session panic: it either keeps
    /// waiting, answers its handshake, or fails with a decode error and accepts nothing more.
    #[test]
    fn the_client_session_survives_arbitrary_bytes(
        bytes in prop::collection::vec(any::<u8>(), 0..600),
        cut in 1usize..64,
    ) {
        let cfg = SessionConfig {
            outputs: "timestamp,actual_q".to_owned(),
            frequency: 500.0,
            inputs: vec!["input_int_register_0".to_owned()],
            step_timeout_ns: 1_000_000,
            start: true,
        };
        let mut s = ClientSession::new(cfg, 0);
        let mut failed = false;
        for chunk in bytes.chunks(cut) {
            let r = s.handle_bytes(1, chunk);
            if failed {
                prop_assert!(s.is_failed());
            }
            failed |= r.is_err();
            while s.poll_event().is_some() {}
            let n = s.transmit().len();
            s.transmitted(n);
        }
        s.handle_timeout(u64::MAX);
        prop_assert!(s.is_failed() || s.is_running() || s.deadline().is_none());
    }

    /// A program header round-trips for every value in range, and any text either parses
    /// or is refused (never panics).
    #[test]
    fn program_headers_round_trip_and_arbitrary_text_is_refused_or_parsed(
        period in 0.001f64..0.01,
        lookahead in 0.03f64..0.2,
        gain in 100f64..2000.0,
        periods in 1u32..500,
        decel in 0.1f64..40.0,
        text in "\\PC{0,200}",
    ) {
        use lava_rtde::register_protocol::ProgramHeader;
        let h = ProgramHeader { period, lookahead, gain, watchdog_periods: periods, stop_deceleration: decel };
        let back = ProgramHeader::parse(&h.line()).unwrap();
        prop_assert!((back.period - period).abs() <= 5e-7 && (back.gain - gain).abs() <= 5e-7);
        prop_assert_eq!(back.watchdog_periods, periods);
        let _ = ProgramHeader::parse(&text);
        let _ = ProgramHeader::parse(&format!("{} {text}", lava_rtde::register_protocol::PROGRAM_MAGIC));
    }
}
