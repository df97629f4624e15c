//! Operator commands (what the panel sends) into a real `lava-controller run` over iceoryx2,
//! against a real `lava-sim`:
//!
//! * pause mid-primitive: the primitive completes, the arm returns to the observation pose
//!   and holds (state Paused); a command sent while paused is refused as `Paused`; resume:
//!   the next command is carried out;
//! * stop mid-primitive: a controlled stop (fault OperatorStop), no target after it, 0 limit
//!   violations;
//! * an operator command repeated (same sequence) or with an unknown action does nothing;
//! * unlock after an operator stop, and after a protective stop (`lava-controller unlock
//!   --confirm`, refused without `--confirm`): the same controller process arms a new
//!   control program, returns to the observation pose and carries out the next command;
//! * unlock after an emergency stop: refused (the robot needs its button released and power),
//!   nothing restarted.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use lava_msg::operator::{OperatorAction, OperatorCommand};
use lava_msg::{clock, ports, service, CommandRefusal, ControllerState as S, FaultCode, Header};
use lava_system_tests::faults::FaultRow;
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
    let targets = r.sim.settled_targets();
    std::thread::sleep(Duration::from_millis(500));
    assert_eq!(r.sim.stat("targets"), targets, "streamed after the stop");
    assert_eq!(r.sim.stat("violations"), 0);
    assert!(r.ctl.running());
}

/// The controller's pid and the simulator's programs started, before a recovery.
fn before_recovery(r: &Rig) -> (u32, u64) {
    (r.ctl.pid(), r.sim.stat("programs_started"))
}

/// A recovery in the same process: a new control program, the same controller.
fn assert_rearmed_in_process(r: &mut Rig, before: (u32, u64)) {
    r.carry_out_next();
    assert!(r.ctl.running(), "{}", r.ctl.log_text());
    assert_eq!(r.ctl.pid(), before.0);
    assert_eq!(
        r.sim.stat("programs_started"),
        before.1 + 1,
        "one new control program"
    );
    assert_eq!(r.sim.stat("violations"), 0);
}

#[test]
fn unlock_after_an_operator_stop_rearms_in_process_and_the_next_command_is_carried_out() {
    let _serial = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let mut r = Rig::start(209, "");
    let mut op = Operator::new(&r.prefix);
    r.mid_primitive();
    op.send(OperatorAction::Stop);
    assert!(
        r.watch.until(Duration::from_secs(5), |s| s.fault
            == FaultCode::OperatorStop as u32),
        "no stop: {:?}",
        r.watch
    );
    let before = before_recovery(&r);
    op.send(OperatorAction::Unlock);
    assert_rearmed_in_process(&mut r, before);
    assert!(
        r.ctl.log_text().contains("re-armed"),
        "{}",
        r.ctl.log_text()
    );
}

#[test]
fn a_protective_stop_is_unlocked_by_the_documented_command_and_the_meal_goes_on() {
    let _serial = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let mut r = Rig::start(210, "");
    r.mid_primitive();
    let injected = std::time::Instant::now();
    r.sim.dashboard("sim protective stop");
    assert!(
        r.watch.until(Duration::from_secs(3), |s| s.fault
            == FaultCode::ProtectiveStop as u32),
        "{:?}",
        r.watch
    );
    let safe = injected.elapsed().as_secs_f64();
    let unlock = |confirm: bool| {
        let mut c = std::process::Command::new(lava_system_tests::binary("lava-controller"));
        c.args(["unlock", "--service-prefix", &r.prefix]);
        if confirm {
            c.arg("--confirm");
        }
        c.output().unwrap()
    };
    let refused = unlock(false);
    assert!(!refused.status.success());
    let why = String::from_utf8_lossy(&refused.stderr);
    assert!(why.contains("--confirm"), "{why}");
    std::thread::sleep(Duration::from_millis(300));
    r.watch.poll();
    assert_eq!(
        r.watch.last.unwrap().fault,
        FaultCode::ProtectiveStop as u32,
        "unlocked without the confirmation"
    );
    let before = before_recovery(&r);
    let done = unlock(true);
    let out = String::from_utf8_lossy(&done.stdout).into_owned();
    assert!(
        done.status.success(),
        "{out}\n{}\n{}",
        String::from_utf8_lossy(&done.stderr),
        r.ctl.log_text()
    );
    assert!(out.contains("armed again"), "{out}");
    assert!(r.sim.dashboard("safetymode").contains("NORMAL"));
    assert_rearmed_in_process(&mut r, before);
    let mut row = FaultRow::since(
        "protective stop, then `lava-controller unlock --confirm`",
        "arm executing a direct scoop",
        injected,
        "latched; refused without --confirm; with it: dashboard unlock, new control program in the same process, observation pose, next command carried out",
        "meal goes on, controller not restarted",
        r.sim.stat("violations"),
    );
    row.time_to_safe_s = safe;
    row.record();
}

#[test]
fn an_emergency_stop_is_not_unlocked_from_the_operator_command() {
    let _serial = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let mut r = Rig::start(211, "");
    let mut op = Operator::new(&r.prefix);
    r.mid_primitive();
    r.sim.dashboard("sim emergency stop");
    assert!(
        r.watch.until(Duration::from_secs(3), |s| s.fault
            == FaultCode::EmergencyStop as u32),
        "{:?}",
        r.watch
    );
    let programs = r.sim.stat("programs_started");
    op.send(OperatorAction::Unlock);
    assert!(
        lava_system_tests::eventually(Duration::from_secs(5), || r
            .ctl
            .log_text()
            .contains("not unlocked from here")),
        "{}",
        r.ctl.log_text()
    );
    r.watch.poll();
    assert_eq!(r.watch.last.unwrap().fault, FaultCode::EmergencyStop as u32);
    assert_eq!(r.sim.stat("programs_started"), programs);
    assert_eq!(r.sim.stat("violations"), 0);
}
