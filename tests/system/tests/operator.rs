//! Operator commands (what the panel sends) into a real `lava-controller run` over iceoryx2,
//! against a real `lava-sim`:
//!
//! * pause mid-primitive: the primitive completes, the arm returns to the observation pose
//!   and holds (state Paused); a command sent while paused is refused as `Paused`; resume:
//!   the next command is carried out;
//! * stop mid-primitive: a controlled stop (fault OperatorStop), no target after it, 0 limit
//!   violations;
//! * an operator command repeated (same sequence) or with an unknown action does nothing.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use lava_msg::operator::{OperatorAction, OperatorCommand};
use lava_msg::{clock, ports, service, CommandRefusal, ControllerState as S, FaultCode, Header};
use lava_system_tests::rig::{Rig, DIRECT};
use std::sync::Mutex;
use std::time::Duration;

static SERIAL: Mutex<()> = Mutex::new(());

struct Operator {
    _node: ports::IpcNode,
    publisher: ports::IpcPublisher<OperatorCommand>,
    sequence: u64,
}

impl Operator {
    fn new(prefix: &str) -> Operator {
        let node = ports::node().unwrap();
        let publisher =
            ports::publisher(&node, &service::scoped(prefix, service::OPERATOR_COMMAND)).unwrap();
        // Let the controller's subscriber see the new publisher.
        std::thread::sleep(Duration::from_millis(300));
        Operator {
            _node: node,
            publisher,
            sequence: 0,
        }
    }

    fn send_raw(&mut self, sequence: u64, action: u32) {
        let now = clock::now_ns();
        let cmd = OperatorCommand {
            header: Header {
                sequence,
                capture_ns: now,
                publish_ns: now,
            },
            action,
            reserved: 0,
        };
        self.publisher.send_copy(cmd).unwrap();
    }

    fn send(&mut self, action: OperatorAction) {
        self.sequence += 1;
        self.send_raw(self.sequence, action as u32);
    }
}

#[test]
fn pause_finishes_the_primitive_holds_refuses_and_resume_goes_on() {
    let _serial = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let mut r = Rig::start(206, "");
    let mut op = Operator::new(&r.prefix);
    let seq = r.mid_primitive();
    op.send(OperatorAction::Pause);
    assert!(
        r.watch
            .until(Duration::from_secs(60), |s| s.state == S::Paused as u32),
        "never paused: {:?}\n{}",
        r.watch,
        r.ctl.log_text()
    );
    let last = r.watch.last.unwrap();
    assert_eq!(
        last.last_finished, seq,
        "the primitive under way was finished"
    );
    assert_eq!(last.fault, FaultCode::None as u32);
    let refused = r.publisher.send(DIRECT, [0.03, 0.0, 0.0]);
    assert!(
        r.watch
            .until(Duration::from_secs(5), |s| s.last_refused == refused),
        "a command while paused was not refused: {:?}",
        r.watch
    );
    assert_eq!(r.watch.last.unwrap().refusal, CommandRefusal::Paused as u32);
    assert_eq!(r.watch.last.unwrap().state, S::Paused as u32);
    // A repeated pause (same sequence) after resume must not pause again.
    op.send(OperatorAction::Resume);
    assert!(r
        .watch
        .until(Duration::from_secs(5), |s| s.state == S::WaitCommand as u32));
    op.send_raw(op.sequence, OperatorAction::Pause as u32);
    op.send_raw(op.sequence + 1, 77);
    op.sequence += 1;
    std::thread::sleep(Duration::from_millis(300));
    r.watch.poll();
    assert_eq!(
        r.watch.last.unwrap().state,
        S::WaitCommand as u32,
        "a replay or an unknown action acted"
    );
    let next = r.publisher.send(DIRECT, [0.03, 0.0, 0.0]);
    assert!(
        r.watch
            .until(Duration::from_secs(60), |s| s.last_finished == next
                && s.state == S::WaitCommand as u32),
        "after resume the next command was not carried out: {:?}",
        r.watch
    );
    assert_eq!(r.sim.stat("violations"), 0);
}

#[test]
fn stop_mid_primitive_is_a_controlled_stop_and_latches() {
    let _serial = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let mut r = Rig::start(207, "");
    let mut op = Operator::new(&r.prefix);
    r.mid_primitive();
    op.send(OperatorAction::Stop);
    assert!(
        r.watch
            .until(Duration::from_secs(5), |s| s.state == S::Faulted as u32
                && s.fault == FaultCode::OperatorStop as u32),
        "no stop: {:?}\n{}",
        r.watch,
        r.ctl.log_text()
    );
    let targets = r.sim.stat("targets");
    std::thread::sleep(Duration::from_millis(500));
    assert_eq!(r.sim.stat("targets"), targets, "streamed after the stop");
    assert_eq!(r.sim.stat("violations"), 0);
    assert!(r.ctl.running());
}
