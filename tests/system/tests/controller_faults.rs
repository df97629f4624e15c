//! Fault tests of the feeding controller with real processes (`lava-sim`, `lava-controller
//! run`, `lava-cmd-pub`): vision killed while waiting and while executing, a protective stop
//! mid-trajectory, the simulator's sockets closed mid-stream, NaN / out-of-range / unknown
//! commands. In every case the simulator counts no target outside its limits.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use lava_msg::{CommandRefusal, ControllerState as S, FaultCode};
use lava_system_tests::controller::{ControllerProcess, PublisherProcess, Watch};
use lava_system_tests::SimProcess;
use std::net::Ipv4Addr;
use std::sync::Mutex;
use std::time::Duration;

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
    s.publisher.kill();
    assert!(
        s.watch
            .until(Duration::from_secs(5), |st| st.vision_stale == 1),
        "{:?}",
        s.watch
    );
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
}

#[test]
fn vision_killed_during_execution_lets_the_committed_trajectory_complete() {
    let _serial = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let mut s = setup(122);
    let seq = s.publisher.send(DIRECT, [0.03, 0.0, 0.0]);
    assert!(s
        .watch
        .until(Duration::from_secs(10), |st| st.state == S::Execute as u32));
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
    s.sim.dashboard("sim protective stop");
    assert!(
        s.watch.until(Duration::from_secs(3), |st| st.fault
            == FaultCode::ProtectiveStop as u32
            && st.state == S::Faulted as u32),
        "{:?}",
        s.watch
    );
    let targets = s.sim.stat("targets");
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
    std::thread::sleep(Duration::from_millis(500));
    s.watch.poll();
    assert_eq!(s.watch.last.unwrap().state, S::Faulted as u32);
    assert!(s.ctl.running(), "{}", s.ctl.log_text());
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
    assert_eq!(s.sim.stat("violations"), 0);
}
