//! Fault tests of the feeding controller with real processes (`lava-sim`, `lava-controller
//! run`, `lava-cmd-pub`): vision killed while waiting and while executing, a protective stop
//! mid-trajectory, the simulator's sockets closed mid-stream, NaN / out-of-range / unknown
//! commands. In every case the simulator counts no target outside its limits.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use lava_msg::{CommandRefusal, ControllerState as S, FaultCode};
use lava_system_tests::controller::{ControllerProcess, PublisherProcess, Watch};
use lava_system_tests::faults::FaultRow;
use lava_system_tests::SimProcess;
use std::net::Ipv4Addr;
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// One controller at a time: the machine has two cores.
static SERIAL: Mutex<()> = Mutex::new(());

struct Setup {
    sim: SimProcess,
    ctl: ControllerProcess,
    publisher: PublisherProcess,
    watch: Watch,
}

fn setup(last_octet: u8) -> Setup {
    let sim = SimProcess::start(Ipv4Addr::new(127, 0, 0, last_octet), &[]);
    let prefix = format!("lava-test-{last_octet}");
    let mut watch = Watch::new(&prefix);
    let ctl = ControllerProcess::start(sim.host, &prefix, "");
    let publisher = PublisherProcess::start(&prefix);
    assert!(
        watch.until(Duration::from_secs(30), |s| s.state
            == S::WaitCommand as u32),
        "never waited for a command: {watch:?}\n{}",
        ctl.log_text()
    );
    Setup {
        sim,
        ctl,
        publisher,
        watch,
    }
}

const DIRECT: u32 = 3;

#[test]
fn vision_killed_while_waiting_holds_and_reports_vision_stale() {
    let _serial = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let mut s = setup(121);
    assert!(s
        .watch
        .until(Duration::from_secs(2), |st| st.vision_stale == 0));
    let injected = Instant::now();
    s.publisher.kill();
    assert!(
        s.watch
            .until(Duration::from_secs(5), |st| st.vision_stale == 1),
        "{:?}",
        s.watch
    );
    let safe = injected.elapsed().as_secs_f64();
    s.watch.ticks.clear();
    // Poll all along: the telemetry subscriber buffers only a few ticks.
    s.watch.until(Duration::from_millis(500), |_| false);
    let last = s.watch.last.unwrap();
    assert_eq!(last.state, S::WaitCommand as u32);
    assert_eq!(last.fault, FaultCode::None as u32);
    // Holding: still streaming, one constant target.
    let first = s.watch.ticks.first().unwrap().target_q;
    assert!(s.watch.ticks.len() > 100);
    assert!(s
        .watch
        .ticks
        .iter()
        .all(|t| t.streaming == 1 && t.target_q == first));
    assert_eq!(s.sim.stat("violations"), 0);
    assert_eq!(s.sim.stat("watchdog_stops"), 0);
    assert!(s.ctl.running());
    let mut row = FaultRow::since(
        "vision killed (its command publisher)",
        "controller waiting for a command",
        injected,
        "vision_stale raised; holds one constant target, still streaming",
        "waiting at the observation pose",
        0,
    );
    row.time_to_safe_s = safe;
    row.record();
}

#[test]
fn vision_killed_during_execution_lets_the_committed_trajectory_complete() {
    let _serial = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let mut s = setup(122);
    let seq = s.publisher.send(DIRECT, [0.03, 0.0, 0.0]);
    assert!(s
        .watch
        .until(Duration::from_secs(10), |st| st.state == S::Execute as u32));
    let injected = Instant::now();
    s.publisher.kill();
    assert!(
        s.watch
            .until(Duration::from_secs(90), |st| st.last_finished == seq
                && st.state == S::WaitCommand as u32),
        "{:?}\n{}",
        s.watch,
        s.ctl.log_text()
    );
    assert!(s
        .watch
        .until(Duration::from_secs(3), |st| st.vision_stale == 1));
    assert_eq!(s.watch.last.unwrap().fault, FaultCode::None as u32);
    assert_eq!(s.sim.stat("violations"), 0);
    FaultRow::since(
        "vision killed (its command publisher)",
        "arm executing a direct scoop",
        injected,
        "the committed trajectory completes (lift, transfer, return), then vision_stale",
        "waiting at the observation pose",
        0,
    )
    .record();
}

#[test]
fn a_protective_stop_mid_trajectory_stops_and_never_resumes() {
    let _serial = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let mut s = setup(123);
    s.publisher.send(DIRECT, [0.03, 0.0, 0.0]);
    assert!(s
        .watch
        .until(Duration::from_secs(10), |st| st.state == S::Execute as u32));
    std::thread::sleep(Duration::from_secs(2));
    let injected = Instant::now();
    s.sim.dashboard("sim protective stop");
    assert!(
        s.watch.until(Duration::from_secs(3), |st| st.fault
            == FaultCode::ProtectiveStop as u32
            && st.state == S::Faulted as u32),
        "{:?}",
        s.watch
    );
    let safe = injected.elapsed().as_secs_f64();
    let targets = s.sim.settled_targets();
    s.sim.dashboard("unlock protective stop");
    std::thread::sleep(Duration::from_secs(1));
    s.watch.poll();
    let last = s.watch.last.unwrap();
    assert_eq!(last.state, S::Faulted as u32, "resumed on its own");
    assert_eq!(
        s.sim.stat("targets"),
        targets,
        "streamed targets after the fault"
    );
    assert_eq!(s.sim.stat("violations"), 0);
    assert!(s.ctl.running());
    let mut row = FaultRow::since(
        "protective stop",
        "arm executing a direct scoop",
        injected,
        "fault ProtectiveStop latched; no target after it; does not resume after the unlock",
        "Faulted, waits for an operator",
        0,
    );
    row.time_to_safe_s = safe;
    row.record();
}

#[test]
fn the_simulator_closing_its_sockets_mid_stream_is_a_fault() {
    let _serial = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let mut s = setup(124);
    s.publisher.send(DIRECT, [0.03, 0.0, 0.0]);
    assert!(s
        .watch
        .until(Duration::from_secs(10), |st| st.state == S::Execute as u32));
    std::thread::sleep(Duration::from_secs(1));
    assert_eq!(s.sim.stat("violations"), 0);
    let injected = Instant::now();
    s.sim.kill();
    let lost = [
        FaultCode::ConnectionLost as u32,
        FaultCode::StaleState as u32,
    ];
    assert!(
        s.watch
            .until(Duration::from_secs(3), |st| lost.contains(&st.fault)
                && st.state == S::Faulted as u32),
        "{:?}",
        s.watch
    );
    let safe = injected.elapsed().as_secs_f64();
    std::thread::sleep(Duration::from_millis(500));
    s.watch.poll();
    assert_eq!(s.watch.last.unwrap().state, S::Faulted as u32);
    assert!(s.ctl.running(), "{}", s.ctl.log_text());
    let mut row = FaultRow::since(
        "the robot's RTDE socket closed (simulator killed)",
        "arm executing a direct scoop",
        injected,
        "fault ConnectionLost or StaleState",
        "Faulted; the robot side's watchdog stops the arm",
        0,
    );
    row.time_to_safe_s = safe;
    row.record();
}

#[test]
fn nan_out_of_range_and_unknown_commands_are_refused_with_their_reason() {
    let _serial = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let mut s = setup(125);
    let cases = [
        (1, [f64::NAN, 0.5, 0.0], CommandRefusal::NotFinite),
        (DIRECT, [5.0, 0.0, 0.0], CommandRefusal::OutOfRange),
        (2, [0.03, 1.0, -0.5], CommandRefusal::OutOfRange),
        (42, [0.0; 3], CommandRefusal::UnknownKind),
    ];
    let injected = Instant::now();
    for (kind, params, why) in cases {
        let seq = s.publisher.send(kind, params);
        assert!(
            s.watch
                .until(Duration::from_secs(3), |st| st.last_refused == seq),
            "{kind} {params:?} not refused: {:?}",
            s.watch
        );
        let last = s.watch.last.unwrap();
        assert_eq!(last.refusal, why as u32, "{kind} {params:?}");
        assert_eq!(last.state, S::WaitCommand as u32);
        assert_eq!(last.executing, 0);
    }
    assert_eq!(s.watch.last.unwrap().scoops, 0);
    let violations = s.sim.stat("violations");
    assert_eq!(violations, 0);
    FaultRow::since(
        "a NaN, an out-of-range and an unknown command",
        "controller waiting for a command",
        injected,
        "each refused with its reason (NotFinite, OutOfRange, UnknownKind); nothing planned",
        "waiting at the observation pose",
        violations,
    )
    .record();
}
