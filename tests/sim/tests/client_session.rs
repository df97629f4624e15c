//! LAVA's sans-IO RTDE client session (`lava_rtde::ClientSession`) against the simulator's
//! server session (`lava_sim::session::Session`), in memory: no sockets, no threads, time
//! given as numbers. Handshake to streaming, protocol v1 fallback, NOT_FOUND, IN_USE, a
//! malformed package in each direction, and the handshake's `now`-driven timeout.

use lava_config::SimConfig;
use lava_rtde::client_session::{SendError, SessionError};
use lava_rtde::register_protocol::{cmd, ServoJ, SERVO_INPUT_VARIABLES};
use lava_rtde::{ClientSession, ProtocolVersion, RecipeError, SessionConfig, SessionEvent};
use lava_sim::memory::MemoryServer;

const MS: u64 = 1_000_000;
const OUTPUTS: &str = "timestamp,actual_q,robot_mode,output_int_register_0";

fn config(outputs: &str, inputs: &[&str]) -> SessionConfig {
    SessionConfig {
        outputs: outputs.to_owned(),
        frequency: 500.0,
        inputs: inputs.iter().map(|s| (*s).to_owned()).collect(),
        step_timeout_ns: 500 * MS,
        start: true,
    }
}

/// Moves bytes both ways until neither side has anything left; returns the events.
fn pump(
    client: &mut ClientSession,
    server: &mut MemoryServer,
    conn: usize,
    now: u64,
) -> Vec<SessionEvent> {
    let mut events = Vec::new();
    loop {
        let tx = client.transmit().to_vec();
        let _ = server.receive(conn, &tx);
        client.transmitted(tx.len());
        let rx = server.output(conn).to_vec();
        server.consume_output(conn, rx.len());
        let _ = client.handle_bytes(now, &rx);
        while let Some(e) = client.poll_event() {
            events.push(e);
        }
        if tx.is_empty() && rx.is_empty() {
            return events;
        }
    }
}

fn started(server: &mut MemoryServer, inputs: &[&str]) -> (ClientSession, usize) {
    let conn = server.connect();
    let mut client = ClientSession::new(config(OUTPUTS, inputs), 0);
    let events = pump(&mut client, server, conn, MS);
    assert_eq!(events.last(), Some(&SessionEvent::Started), "{events:?}");
    (client, conn)
}

#[test]
fn handshake_to_streaming_and_inputs_reach_the_registers() {
    let mut server = MemoryServer::new(SimConfig::default());
    let conn = server.connect();
    let mut client = ClientSession::new(config(OUTPUTS, &[SERVO_INPUT_VARIABLES]), 0);
    let events = pump(&mut client, &mut server, conn, MS);
    assert!(matches!(
        events.as_slice(),
        [
            SessionEvent::Negotiated(ProtocolVersion::V2),
            SessionEvent::ControllerVersion(v),
            SessionEvent::OutputsSetUp,
            SessionEvent::InputsSetUp { index: 0, id: 1 },
            SessionEvent::Started,
        ] if v.major == 5
    ));
    assert_eq!(client.output_recipe().map(|r| r.fields().len()), Some(4));
    assert!(
        client.state_payload().is_none(),
        "no data before the first period"
    );

    // Three periods: three data packages, the newest kept.
    for _ in 0..3 {
        server.step().unwrap();
    }
    let rx = server.output(conn).to_vec();
    server.consume_output(conn, rx.len());
    let got = client.handle_bytes(2 * MS, &rx).unwrap();
    assert_eq!(got.packages, 3);
    assert_eq!(
        client.poll_event(),
        Some(SessionEvent::State { packages: 3 })
    );
    let recipe = client.output_recipe().unwrap().clone();
    let payload = client.state_payload().unwrap();
    let stamp = recipe.read(payload, 0).unwrap().as_f64().unwrap();
    assert!(
        (stamp - 3.0 * 0.002).abs() < 1e-12,
        "newest timestamp {stamp}"
    );

    // An input package: the command register and servoj's doubles reach the robot.
    let servo = ServoJ {
        q: [0.1, -1.5, 1.5, -1.5, -1.5, 0.2],
        t: 0.002,
        lookahead: 0.1,
        gain: 300.0,
    };
    client.send_input(0, &servo.to_values()).unwrap();
    assert_eq!(
        client.send_input(0, &servo.to_values()),
        Err(SendError::Backlog {
            pending: client.transmit().len()
        }),
        "a second package waits for the first to be sent"
    );
    pump(&mut client, &mut server, conn, 3 * MS);
    let regs = &server.shared.robot.registers.input;
    assert_eq!(regs.int[0], cmd::SERVOJ);
    assert_eq!(ServoJ::from_doubles(&regs.double), servo);
    assert_eq!(server.shared.robot.counters().targets, 1);
}

#[test]
fn protocol_v1_fallback() {
    let cfg = SimConfig {
        max_protocol_version: 1,
        ..SimConfig::default()
    };
    let mut server = MemoryServer::new(cfg);
    let conn = server.connect();
    let mut client = ClientSession::new(config(OUTPUTS, &[SERVO_INPUT_VARIABLES]), 0);
    let events = pump(&mut client, &mut server, conn, MS);
    assert_eq!(
        events.first(),
        Some(&SessionEvent::Negotiated(ProtocolVersion::V1))
    );
    assert_eq!(events.last(), Some(&SessionEvent::Started), "{events:?}");
    assert_eq!(client.version(), ProtocolVersion::V1);
    assert_eq!(
        client.output_recipe().unwrap().id(),
        None,
        "v1 outputs carry no id"
    );
    server.step().unwrap();
    let rx = server.output(conn).to_vec();
    assert_eq!(client.handle_bytes(2 * MS, &rx).unwrap().packages, 1);
}

#[test]
fn an_unknown_output_is_not_found_naming_it() {
    let mut server = MemoryServer::new(SimConfig::default());
    let conn = server.connect();
    let mut client = ClientSession::new(config("timestamp,warp_factor", &[]), 0);
    let events = pump(&mut client, &mut server, conn, MS);
    assert_eq!(
        events.last(),
        Some(&SessionEvent::Error(SessionError::Recipe(
            RecipeError::NotFound {
                name: "warp_factor".to_owned()
            }
        )))
    );
    assert!(client.is_failed());
    assert!(client.transmit().is_empty(), "nothing more is sent");
}

#[test]
fn an_input_another_connection_writes_is_in_use() {
    let mut server = MemoryServer::new(SimConfig::default());
    let (_first, _) = started(&mut server, &[SERVO_INPUT_VARIABLES]);
    let conn = server.connect();
    let mut second = ClientSession::new(config(OUTPUTS, &["input_int_register_0"]), 0);
    let events = pump(&mut second, &mut server, conn, MS);
    assert_eq!(
        events.last(),
        Some(&SessionEvent::Error(SessionError::Recipe(
            RecipeError::InUse {
                name: "input_int_register_0".to_owned()
            }
        )))
    );
    // Once the first connection is gone, its inputs are free again.
    server.disconnect(0);
    let conn = server.connect();
    let mut third = ClientSession::new(config(OUTPUTS, &["input_int_register_0"]), 0);
    let events = pump(&mut third, &mut server, conn, MS);
    assert_eq!(events.last(), Some(&SessionEvent::Started));
}

#[test]
fn a_malformed_package_from_the_controller_is_reported_as_such() {
    let mut server = MemoryServer::new(SimConfig::default());
    let (mut client, conn) = started(&mut server, &[]);
    server.step().unwrap();
    // A package of unknown type 0x01 after a good data package.
    server.inject(conn, &[0x00, 0x04, 0x01, 0xff]);
    let rx = server.output(conn).to_vec();
    let err = client.handle_bytes(2 * MS, &rx).unwrap_err();
    assert_eq!(err, lava_rtde::DecodeError::UnknownType { kind: 1 });
    let events: Vec<_> = std::iter::from_fn(|| client.poll_event()).collect();
    assert!(events.contains(&SessionEvent::Error(SessionError::Malformed(err))));
    assert!(client.is_failed());
}

#[test]
fn a_malformed_package_from_the_client_closes_only_that_connection() {
    let mut server = MemoryServer::new(SimConfig::default());
    let (_client, good) = started(&mut server, &[]);
    let bad = server.connect();
    assert!(server.receive(bad, &[0x00, 0x02, 0x56]).is_err());
    assert!(server.is_closed(bad));
    assert!(!server.is_closed(good));
}

#[test]
fn the_handshake_times_out_on_the_clock_it_is_given() {
    let mut client = ClientSession::new(config(OUTPUTS, &[]), 1_000 * MS);
    assert!(
        !client.transmit().is_empty(),
        "the version request is ready"
    );
    assert_eq!(client.deadline(), Some(1_500 * MS));
    client.handle_timeout(1_499 * MS);
    assert_eq!(client.poll_event(), None);
    client.handle_timeout(1_501 * MS);
    assert_eq!(
        client.poll_event(),
        Some(SessionEvent::Error(SessionError::Timeout {
            waiting_for: "protocol version",
            timeout_ms: 500
        }))
    );
    assert_eq!(client.deadline(), None);
}

#[test]
fn a_controller_refusing_both_versions_is_refused() {
    let mut client = ClientSession::new(config(OUTPUTS, &[]), 0);
    // The controller answers "not accepted" to v2 and to v1.
    for _ in 0..2 {
        let n = client.transmit().len();
        client.transmitted(n);
        let mut buf = [0u8; 16];
        let len = lava_rtde::ServerMessage::ProtocolVersionAccepted(false)
            .encode(&mut buf, ProtocolVersion::V2)
            .unwrap();
        client.handle_bytes(MS, &buf[..len]).unwrap();
    }
    let events: Vec<_> = std::iter::from_fn(|| client.poll_event()).collect();
    assert_eq!(
        events,
        vec![SessionEvent::Error(SessionError::Refused(
            "protocol versions 2 and 1"
        ))]
    );
}
