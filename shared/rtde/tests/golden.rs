//! Golden byte vectors: every package type in each direction, encoded and decoded against
//! bytes written out by hand from the RTDE specification.

// Test code: panicking on a broken expectation is how a test fails.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::indexing_slicing
)]

use lava_rtde::*;

fn enc_client(m: ClientMessage<'_>, v: ProtocolVersion) -> Vec<u8> {
    let mut buf = [0u8; 256];
    let n = m.encode(&mut buf, v).unwrap();
    buf[..n].to_vec()
}

fn enc_server(m: ServerMessage<'_>, v: ProtocolVersion) -> Vec<u8> {
    let mut buf = [0u8; 256];
    let n = m.encode(&mut buf, v).unwrap();
    buf[..n].to_vec()
}

fn dec_client(bytes: &[u8], v: ProtocolVersion) -> ClientMessage<'_> {
    let f = split_frame(bytes, DEFAULT_MAX_PACKAGE).unwrap().unwrap();
    assert_eq!(f.len, bytes.len());
    ClientMessage::decode(f.kind, f.payload, v).unwrap()
}

fn dec_server(bytes: &[u8], v: ProtocolVersion) -> ServerMessage<'_> {
    let f = split_frame(bytes, DEFAULT_MAX_PACKAGE).unwrap().unwrap();
    assert_eq!(f.len, bytes.len());
    ServerMessage::decode(f.kind, f.payload, v).unwrap()
}

fn check_client(m: ClientMessage<'_>, v: ProtocolVersion, golden: &[u8]) {
    assert_eq!(enc_client(m, v), golden, "encode {m:?}");
    assert_eq!(dec_client(golden, v), m, "decode {golden:02x?}");
}

fn check_server(m: ServerMessage<'_>, v: ProtocolVersion, golden: &[u8]) {
    assert_eq!(enc_server(m, v), golden, "encode {m:?}");
    assert_eq!(dec_server(golden, v), m, "decode {golden:02x?}");
}

const V2: ProtocolVersion = ProtocolVersion::V2;
const V1: ProtocolVersion = ProtocolVersion::V1;

#[test]
fn request_protocol_version() {
    check_client(
        ClientMessage::RequestProtocolVersion { version: 2 },
        V2,
        &[0, 5, b'V', 0, 2],
    );
    check_server(
        ServerMessage::ProtocolVersionAccepted(true),
        V2,
        &[0, 4, b'V', 1],
    );
    check_server(
        ServerMessage::ProtocolVersionAccepted(false),
        V2,
        &[0, 4, b'V', 0],
    );
}

#[test]
fn get_urcontrol_version() {
    check_client(ClientMessage::GetUrcontrolVersion, V2, &[0, 3, b'v']);
    let version = ControllerVersion {
        major: 5,
        minor: 11,
        bugfix: 1,
        build: 108_318,
    };
    check_server(
        ServerMessage::UrcontrolVersion(version),
        V2,
        &[
            0, 19, b'v', 0, 0, 0, 5, 0, 0, 0, 11, 0, 0, 0, 1, 0x00, 0x01, 0xa7, 0x1e,
        ],
    );
}

#[test]
fn text_message_v2_and_v1() {
    let m = TextMessage {
        message: "hi",
        source: "sim",
        level: MessageLevel::Info,
    };
    check_server(
        ServerMessage::Text(m),
        V2,
        &[0, 11, b'M', 2, b'h', b'i', 3, b's', b'i', b'm', 3],
    );
    check_client(
        ClientMessage::Text(m),
        V2,
        &[0, 11, b'M', 2, b'h', b'i', 3, b's', b'i', b'm', 3],
    );
    let m1 = TextMessage {
        message: "oops",
        source: "",
        level: MessageLevel::Error,
    };
    check_server(
        ServerMessage::Text(m1),
        V1,
        &[0, 8, b'M', 1, b'o', b'o', b'p', b's'],
    );
}

#[test]
fn setup_outputs_v2_and_v1() {
    let mut golden = vec![0, 29, b'O', 0x40, 0x7f, 0x40, 0, 0, 0, 0, 0];
    golden.extend_from_slice(b"timestamp,actual_q");
    check_client(
        ClientMessage::SetupOutputs {
            frequency: Some(500.0),
            names: "timestamp,actual_q",
        },
        V2,
        &golden,
    );
    let mut reply = vec![0, 19, b'O', 1];
    reply.extend_from_slice(b"DOUBLE,VECTOR6D");
    check_server(
        ServerMessage::SetupOutputs {
            recipe_id: Some(1),
            types: "DOUBLE,VECTOR6D",
        },
        V2,
        &reply,
    );

    let mut v1 = vec![0, 21, b'O'];
    v1.extend_from_slice(b"timestamp,actual_q");
    check_client(
        ClientMessage::SetupOutputs {
            frequency: None,
            names: "timestamp,actual_q",
        },
        V1,
        &v1,
    );
    let mut v1_reply = vec![0, 18, b'O'];
    v1_reply.extend_from_slice(b"DOUBLE,VECTOR6D");
    check_server(
        ServerMessage::SetupOutputs {
            recipe_id: None,
            types: "DOUBLE,VECTOR6D",
        },
        V1,
        &v1_reply,
    );
}

#[test]
fn setup_inputs_with_not_found_and_in_use() {
    let mut golden = vec![0, 23, b'I'];
    golden.extend_from_slice(b"input_int_register_0");
    check_client(
        ClientMessage::SetupInputs {
            names: "input_int_register_0",
        },
        V2,
        &golden,
    );
    check_server(
        ServerMessage::SetupInputs {
            recipe_id: 2,
            types: "INT32",
        },
        V2,
        &[0, 9, b'I', 2, b'I', b'N', b'T', b'3', b'2'],
    );
    let mut refused = vec![0, 20, b'I', 0];
    refused.extend_from_slice(b"IN_USE,NOT_FOUND");
    check_server(
        ServerMessage::SetupInputs {
            recipe_id: 0,
            types: "IN_USE,NOT_FOUND",
        },
        V2,
        &refused,
    );
}

#[test]
fn start_and_pause() {
    check_client(ClientMessage::Start, V2, &[0, 3, b'S']);
    check_server(ServerMessage::Start(true), V2, &[0, 4, b'S', 1]);
    check_client(ClientMessage::Pause, V2, &[0, 3, b'P']);
    check_server(ServerMessage::Pause(true), V2, &[0, 4, b'P', 1]);
}

#[test]
fn data_packages_both_directions() {
    let recipe = Recipe::new(Some(1), vec![FieldType::Double, FieldType::Int32]);
    let mut buf = [0u8; 64];
    let n = recipe
        .encode(&[Value::Double(1.5), Value::Int32(-2)], &mut buf)
        .unwrap();
    let golden = [
        0, 16, b'U', 1, 0x3f, 0xf8, 0, 0, 0, 0, 0, 0, 0xff, 0xff, 0xff, 0xfe,
    ];
    assert_eq!(&buf[..n], &golden);
    let ServerMessage::Data { recipe_id, payload } = dec_server(&golden, V2) else {
        panic!()
    };
    assert_eq!(recipe_id, Some(1));
    recipe.check(payload).unwrap();
    assert_eq!(recipe.read(payload, 0).unwrap(), Value::Double(1.5));
    assert_eq!(recipe.read(payload, 1).unwrap(), Value::Int32(-2));

    // v1 outputs carry no recipe id.
    let v1 = Recipe::new(None, vec![FieldType::Uint32]);
    let n = v1.encode(&[Value::Uint32(7)], &mut buf).unwrap();
    assert_eq!(&buf[..n], &[0, 7, b'U', 0, 0, 0, 7]);

    // Inputs carry their recipe id in v1 too.
    let input = Recipe::new(Some(2), vec![FieldType::Int32]);
    let n = input.encode(&[Value::Int32(11)], &mut buf).unwrap();
    assert_eq!(&buf[..n], &[0, 8, b'U', 2, 0, 0, 0, 11]);

    // A client's servo command: input recipe 2, command 11.
    check_client(
        ClientMessage::Data {
            recipe_id: 2,
            payload: &[0, 0, 0, 11],
        },
        V2,
        &[0, 8, b'U', 2, 0, 0, 0, 11],
    );
}

#[test]
fn every_vector_type_packs_big_endian() {
    let recipe = Recipe::new(
        Some(3),
        vec![
            FieldType::Vector3d,
            FieldType::Vector6Int32,
            FieldType::Vector6Uint32,
            FieldType::Uint64,
            FieldType::Bool,
            FieldType::Uint8,
        ],
    );
    let values = [
        Value::Vector3d([1.0, 2.0, 3.0]),
        Value::Vector6Int32([-1, 0, 1, 2, 3, 4]),
        Value::Vector6Uint32([9, 8, 7, 6, 5, 4]),
        Value::Uint64(0x0102_0304_0506_0708),
        Value::Bool(true),
        Value::Uint8(200),
    ];
    let mut buf = [0u8; 128];
    let n = recipe.encode(&values, &mut buf).unwrap();
    assert_eq!(n, 3 + 1 + 24 + 24 + 24 + 8 + 1 + 1);
    assert_eq!(&buf[4..12], &1.0f64.to_be_bytes());
    assert_eq!(&buf[28..32], &[0xff, 0xff, 0xff, 0xff]);
    assert_eq!(&buf[76..84], &[1, 2, 3, 4, 5, 6, 7, 8]);
    assert_eq!(&buf[84..86], &[1, 200]);
    for (i, v) in values.iter().enumerate() {
        assert_eq!(recipe.read(&buf[4..n], i).unwrap(), *v);
    }
}

#[test]
fn recipe_reply_errors_name_the_variable() {
    let err = Recipe::from_reply(Some(1), "timestamp,bogus_name,", "DOUBLE,NOT_FOUND").unwrap_err();
    assert_eq!(
        err,
        RecipeError::NotFound {
            name: "bogus_name".into()
        }
    );
    assert!(err.to_string().contains("bogus_name"));
    let err = Recipe::from_reply(Some(0), "input_int_register_0", "IN_USE").unwrap_err();
    assert_eq!(
        err,
        RecipeError::InUse {
            name: "input_int_register_0".into()
        }
    );
    let ok = Recipe::from_reply(Some(1), "timestamp,actual_q,", "DOUBLE,VECTOR6D").unwrap();
    assert_eq!(ok.payload_len(), 56);
}

#[test]
fn bad_headers_are_errors_not_waits() {
    assert_eq!(
        split_frame(&[0, 2, b'V'], 4096),
        Err(DecodeError::SizeBelowHeader { size: 2 })
    );
    assert_eq!(
        split_frame(&[0xff, 0xff, b'U'], 4096),
        Err(DecodeError::SizeAboveLimit {
            size: 0xffff,
            limit: 4096
        })
    );
    assert_eq!(
        split_frame(&[0, 3, b'X'], 4096),
        Err(DecodeError::UnknownType { kind: b'X' })
    );
    assert_eq!(split_frame(&[0, 5, b'V', 0], 4096), Ok(None));
    assert_eq!(split_frame(&[0, 5], 4096), Ok(None));
}

#[test]
fn variable_table_matches_the_controller() {
    assert_eq!(
        variables::lookup("actual_q").unwrap().ty,
        FieldType::Vector6d
    );
    assert_eq!(
        variables::lookup("robot_mode").unwrap().ty,
        FieldType::Int32
    );
    assert_eq!(
        variables::lookup("runtime_state").unwrap().ty,
        FieldType::Uint32
    );
    assert_eq!(
        variables::lookup("timestamp").unwrap().ty,
        FieldType::Double
    );
    assert!(
        variables::lookup("input_double_register_7")
            .unwrap()
            .writable
    );
    assert!(!variables::lookup("output_int_register_0").unwrap().writable);
    assert!(variables::lookup("no_such_variable").is_none());
    let json: serde_json::Map<String, serde_json::Value> =
        serde_json::from_str(include_str!("../rtde-variable-types.json")).unwrap();
    assert_eq!(variables::all().count(), json.len());
    for (name, ty) in json {
        assert_eq!(
            variables::lookup(&name).unwrap().ty.wire_name(),
            ty.as_str().unwrap(),
            "{name}"
        );
    }
}

#[test]
fn stream_buffer_reassembles_split_packages() {
    let mut sb = StreamBuffer::new(64, 32);
    let bytes = [0u8, 4, b'V', 1, 0, 3, b'v'];
    for chunk in bytes.chunks(2) {
        sb.spare()[..chunk.len()].copy_from_slice(chunk);
        sb.commit(chunk.len());
    }
    let f = sb.peek().unwrap().unwrap();
    assert_eq!(
        (f.kind, f.payload, f.len),
        (PackageType::RequestProtocolVersion, &[1u8][..], 4)
    );
    sb.consume(4);
    let f = sb.peek().unwrap().unwrap();
    assert_eq!(f.kind, PackageType::GetUrcontrolVersion);
    sb.consume(f.len);
    assert!(sb.peek().unwrap().is_none());
}

#[test]
fn split_names_ignores_one_trailing_comma() {
    assert_eq!(split_names("a,b,").collect::<Vec<_>>(), ["a", "b"]);
    assert_eq!(split_names("a").collect::<Vec<_>>(), ["a"]);
    assert_eq!(split_names("").count(), 0);
    assert_eq!(split_names("a,,b").collect::<Vec<_>>(), ["a", "", "b"]);
}

#[test]
fn client_session_handshake_golden_bytes() {
    let cfg = SessionConfig {
        outputs: "timestamp".to_owned(),
        frequency: 500.0,
        inputs: vec![],
        step_timeout_ns: 1_000_000_000,
        start: true,
    };
    let mut s = ClientSession::new(cfg, 0);
    // V: size 5, 'V', version 2.
    assert_eq!(s.transmit(), &[0x00, 0x05, 0x56, 0x00, 0x02]);
    s.transmitted(5);
    // V accepted -> v: size 3, 'v'.
    s.handle_bytes(1, &[0x00, 0x04, 0x56, 0x01]).unwrap();
    assert_eq!(s.transmit(), &[0x00, 0x03, 0x76]);
    s.transmitted(3);
    // v 5.11.1.108318 -> O: 500.0 Hz as f64, then "timestamp".
    let mut v = vec![0x00, 0x13, 0x76];
    for x in [5u32, 11, 1, 108318] {
        v.extend_from_slice(&x.to_be_bytes());
    }
    s.handle_bytes(2, &v).unwrap();
    let mut want = vec![0x00, 0x14, 0x4f];
    want.extend_from_slice(&500.0f64.to_be_bytes());
    want.extend_from_slice(b"timestamp");
    assert_eq!(s.transmit(), want.as_slice());
    s.transmitted(want.len());
    // O reply: recipe 1, DOUBLE -> S: size 3, 'S'.
    let mut o = vec![0x00, 0x0a, 0x4f, 0x01];
    o.extend_from_slice(b"DOUBLE");
    s.handle_bytes(3, &o).unwrap();
    assert_eq!(s.transmit(), &[0x00, 0x03, 0x53]);
}
