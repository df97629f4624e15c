//! The bodies of the simulator's coverage-guided fuzz targets (`tests/fuzz`, cargo-fuzz): the
//! RTDE server session and the dashboard's line language, kept here so that the corpus replay
//! in `scripts/test` (an ordinary test) runs the very same code without libFuzzer.
//!
//! Invariant: every function accepts any bytes and returns; a panic is a bug. Whatever the
//! bytes, the simulated arm never takes a servo target the simulated controller's own check
//! refuses (the session writes registers; the robot's step checks them).

use crate::dashboard;
use crate::robot::Robot;
use crate::session::Session;
use crate::shared_robot::SharedRobot;
use lava_config::SimConfig;
use lava_rtde::{split_frame, DEFAULT_MAX_PACKAGE};

fn robot() -> SharedRobot {
    SharedRobot::new(Robot::new(SimConfig::default()))
}

/// The server session fed the frames in `data` (split as the server splits its stream), the
/// robot stepped and a state package packed after each, as the server's loop does. A frame
/// the session refuses ends the connection, as on the wire.
pub fn server_session(data: &[u8]) {
    let mut shared = robot();
    let mut session = Session::new(1);
    let mut out = Vec::with_capacity(16 * 1024);
    let mut rest = data;
    while let Ok(Some(frame)) = split_frame(rest, DEFAULT_MAX_PACKAGE) {
        let len = frame.len;
        out.clear();
        if session.handle(frame, &mut shared, &mut out).is_err() {
            break;
        }
        shared.robot.step();
        out.clear();
        let _ = session.pack_state(&shared.robot, &mut out);
        rest = rest.get(len..).unwrap_or(&[]);
    }
    session.release(&mut shared);
}

/// The dashboard answering every line of `data` (lossy UTF-8, as a client may send anything).
pub fn dashboard_lines(data: &[u8]) {
    let mut shared = robot();
    let text = String::from_utf8_lossy(data);
    for line in text.split('\n') {
        let reply = dashboard::answer(line, &mut shared);
        debug_assert!(!reply.line.contains('\n'), "a reply is one line");
    }
}
