//! Property tests on everything in the simulator that parses client input: arbitrary bytes
//! through a whole RTDE session, arbitrary dashboard lines and arbitrary scripts never panic.

use lava_config::SimConfig;
use lava_rtde::{split_frame, StreamBuffer, DEFAULT_MAX_PACKAGE};
use lava_sim::session::Session;
use lava_sim::shared_robot::SharedRobot;
use lava_sim::{dashboard, program, registers, Robot};
use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]

    #[test]
    fn arbitrary_bytes_through_a_session_never_panic(
        prefix in prop::collection::vec(any::<u8>(), 0..64),
        bytes in prop::collection::vec(any::<u8>(), 0..512),
    ) {
        let mut world = SharedRobot::new(Robot::new(SimConfig::default()));
        let mut session = Session::new(1);
        // Start from a negotiated, set-up session half of the time, so data packages reach
        // the input path.
        let setup: &[u8] = &[0, 5, b'V', 0, 2, 0, 23, b'I', b'i', b'n', b'p', b'u', b't', b'_', b'i', b'n', b't', b'_', b'r', b'e', b'g', b'i', b's', b't', b'e', b'r', b'_', b'0'];
        let mut stream = if prefix.first().is_some_and(|b| b % 2 == 0) { setup.to_vec() } else { Vec::new() };
        stream.extend_from_slice(&prefix);
        stream.extend_from_slice(&bytes);
        let mut rx = StreamBuffer::new(4096, DEFAULT_MAX_PACKAGE);
        rx.spare()[..stream.len()].copy_from_slice(&stream);
        rx.commit(stream.len());
        let mut out = Vec::new();
        while let Ok(Some(frame)) = rx.peek() {
            let len = frame.len;
            if session.handle(frame, &mut world, &mut out).is_err() {
                break;
            }
            rx.consume(len);
            world.robot.step();
            let _ = session.pack_state(&world.robot, &mut out);
        }
        // Every reply the session wrote is itself a well-formed package.
        let mut at = 0;
        while at < out.len() {
            let f = split_frame(&out[at..], DEFAULT_MAX_PACKAGE).unwrap().unwrap();
            at += f.len;
        }
    }

    #[test]
    fn arbitrary_dashboard_lines_get_one_reply_line(line in "\\PC{0,120}") {
        let mut world = SharedRobot::new(Robot::new(SimConfig::default()));
        let reply = dashboard::answer(&line, &mut world);
        prop_assert!(!reply.line.contains('\n'));
    }

    #[test]
    fn arbitrary_scripts_are_recognised_or_refused(text in "\\PC{0,400}", header in prop::bool::ANY) {
        let magic = lava_rtde::register_protocol::PROGRAM_MAGIC;
        let script = if header { format!("{magic}{text}\nend\n") } else { text };
        let mut robot = Robot::new(SimConfig::default());
        let _ = program::is_complete(&script);
        let _ = robot.load_script(&script);
    }

    #[test]
    fn arbitrary_variable_names_parse_or_not(name in "[a-z_0-9]{0,40}") {
        if let Some((_, r)) = registers::parse(&name) {
            let index = match r {
                registers::RegisterRef::Int(i) | registers::RegisterRef::Double(i) => i < 48,
                registers::RegisterRef::Bit(i) => i < 128,
                registers::RegisterRef::BitWord(i) => i == 0 || i == 32,
            };
            prop_assert!(index, "{name} -> {r:?}");
        }
    }
}
