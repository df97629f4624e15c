//! The RTDE session (server side) without sockets: recipe ids, NOT_FOUND, IN_USE, trailing
//! commas, malformed packages.

use lava_config::SimConfig;
use lava_rtde::*;
use lava_sim::session::{Session, SessionError};
use lava_sim::shared_robot::SharedRobot;
use lava_sim::Robot;

fn send(
    session: &mut Session,
    world: &mut SharedRobot,
    msg: ClientMessage<'_>,
) -> Result<Vec<u8>, SessionError> {
    let mut buf = [0u8; 4096];
    let n = msg.encode(&mut buf, session.version()).unwrap();
    let frame = split_frame(&buf[..n], DEFAULT_MAX_PACKAGE)
        .unwrap()
        .unwrap();
    let mut out = Vec::new();
    session.handle(frame, world, &mut out)?;
    Ok(out)
}

fn reply(bytes: &[u8], v: ProtocolVersion) -> ServerMessage<'_> {
    let f = split_frame(bytes, DEFAULT_MAX_PACKAGE).unwrap().unwrap();
    ServerMessage::decode(f.kind, f.payload, v).unwrap()
}

fn negotiated(id: u64, world: &mut SharedRobot) -> Session {
    let mut s = Session::new(id);
    let out = send(
        &mut s,
        world,
        ClientMessage::RequestProtocolVersion { version: 2 },
    )
    .unwrap();
    assert_eq!(
        reply(&out, ProtocolVersion::V2),
        ServerMessage::ProtocolVersionAccepted(true)
    );
    s
}

#[test]
fn input_recipe_ids_count_up_per_connection_and_in_use_is_per_owner() {
    let mut world = SharedRobot::new(Robot::new(SimConfig::default()));
    let mut a = negotiated(1, &mut world);
    for expected in 1..=3u8 {
        let out = send(
            &mut a,
            &mut world,
            ClientMessage::SetupInputs {
                names: "input_int_register_0,input_double_register_0,",
            },
        )
        .unwrap();
        assert_eq!(
            reply(&out, ProtocolVersion::V2),
            ServerMessage::SetupInputs {
                recipe_id: expected,
                types: "INT32,DOUBLE"
            }
        );
    }
    let mut b = negotiated(2, &mut world);
    let out = send(
        &mut b,
        &mut world,
        ClientMessage::SetupInputs {
            names: "input_int_register_0,input_int_register_5,bogus",
        },
    )
    .unwrap();
    assert_eq!(
        reply(&out, ProtocolVersion::V2),
        ServerMessage::SetupInputs {
            recipe_id: 0,
            types: "IN_USE,INT32,NOT_FOUND"
        }
    );
    a.release(&mut world);
    let out = send(
        &mut b,
        &mut world,
        ClientMessage::SetupInputs {
            names: "input_int_register_0",
        },
    )
    .unwrap();
    assert_eq!(
        reply(&out, ProtocolVersion::V2),
        ServerMessage::SetupInputs {
            recipe_id: 1,
            types: "INT32"
        }
    );
    // An output is not writable.
    let out = send(
        &mut b,
        &mut world,
        ClientMessage::SetupInputs { names: "actual_q" },
    )
    .unwrap();
    assert_eq!(
        reply(&out, ProtocolVersion::V2),
        ServerMessage::SetupInputs {
            recipe_id: 0,
            types: "NOT_FOUND"
        }
    );
}

#[test]
fn outputs_answer_real_types_no_entry_for_a_trailing_comma_and_stream_after_start() {
    let mut world = SharedRobot::new(Robot::new(SimConfig::default()));
    let mut s = negotiated(1, &mut world);
    let names = "timestamp,actual_q,robot_mode,runtime_state,joint_mode,output_int_register_0,";
    let out = send(
        &mut s,
        &mut world,
        ClientMessage::SetupOutputs {
            frequency: Some(500.0),
            names,
        },
    )
    .unwrap();
    let ServerMessage::SetupOutputs { types, .. } = reply(&out, ProtocolVersion::V2) else {
        panic!()
    };
    assert_eq!(types, "DOUBLE,VECTOR6D,INT32,UINT32,VECTOR6INT32,INT32");
    let mut data = Vec::new();
    assert!(
        !s.pack_state(&world.robot, &mut data).unwrap(),
        "no data before start"
    );
    let out = send(&mut s, &mut world, ClientMessage::Start).unwrap();
    assert_eq!(reply(&out, ProtocolVersion::V2), ServerMessage::Start(true));
    world.robot.step();
    assert!(s.pack_state(&world.robot, &mut data).unwrap());
    let recipe = Recipe::from_reply(Some(1), names, types).unwrap();
    let ServerMessage::Data { payload, .. } = reply(&data, ProtocolVersion::V2) else {
        panic!()
    };
    assert_eq!(recipe.read(payload, 0).unwrap(), Value::Double(0.002));
    assert_eq!(
        recipe.read(payload, 1).unwrap(),
        Value::Vector6d(SimConfig::default().home_q)
    );
    assert_eq!(recipe.read(payload, 2).unwrap(), Value::Int32(7));
}

#[test]
fn an_unknown_output_is_not_found_and_start_is_refused() {
    let mut world = SharedRobot::new(Robot::new(SimConfig::default()));
    let mut s = negotiated(1, &mut world);
    let out = send(
        &mut s,
        &mut world,
        ClientMessage::SetupOutputs {
            frequency: Some(125.0),
            names: "timestamp,nonsense",
        },
    )
    .unwrap();
    let ServerMessage::SetupOutputs { types, .. } = reply(&out, ProtocolVersion::V2) else {
        panic!()
    };
    assert_eq!(types, "DOUBLE,NOT_FOUND");
    let out = send(&mut s, &mut world, ClientMessage::Start).unwrap();
    assert_eq!(
        reply(&out, ProtocolVersion::V2),
        ServerMessage::Start(false)
    );
}

#[test]
fn protocol_errors_are_session_errors() {
    let mut world = SharedRobot::new(Robot::new(SimConfig::default()));
    let mut s = negotiated(1, &mut world);
    let err = send(
        &mut s,
        &mut world,
        ClientMessage::Data {
            recipe_id: 7,
            payload: &[0, 0, 0, 1],
        },
    )
    .unwrap_err();
    assert_eq!(err, SessionError::UnknownRecipe(7));
    let err = send(
        &mut s,
        &mut world,
        ClientMessage::SetupOutputs {
            frequency: Some(f64::NAN),
            names: "timestamp",
        },
    )
    .unwrap_err();
    assert!(matches!(err, SessionError::BadFrequency(_)));
    send(
        &mut s,
        &mut world,
        ClientMessage::SetupInputs {
            names: "input_int_register_0",
        },
    )
    .unwrap();
    let err = send(
        &mut s,
        &mut world,
        ClientMessage::Data {
            recipe_id: 1,
            payload: &[0, 1],
        },
    )
    .unwrap_err();
    assert!(
        matches!(
            err,
            SessionError::Malformed(DecodeError::DataLength {
                expected: 4,
                got: 2,
                ..
            })
        ),
        "{err:?}"
    );
    // Versions above the configured maximum are declined, and v1 is accepted.
    let mut old = Session::new(9);
    let out = send(
        &mut old,
        &mut world,
        ClientMessage::RequestProtocolVersion { version: 3 },
    )
    .unwrap();
    assert_eq!(
        reply(&out, ProtocolVersion::V1),
        ServerMessage::ProtocolVersionAccepted(false)
    );
    let out = send(
        &mut old,
        &mut world,
        ClientMessage::RequestProtocolVersion { version: 1 },
    )
    .unwrap();
    assert_eq!(
        reply(&out, ProtocolVersion::V1),
        ServerMessage::ProtocolVersionAccepted(true)
    );
    assert_eq!(old.version(), ProtocolVersion::V1);
}
