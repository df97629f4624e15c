//! The fault matrix, second part (the first: controller_faults.rs, vision_faults.rs): faults
//! injected into real processes (`lava-sim`, `lava-controller run`, `lava-vision run`), each
//! ending in a defined safe state with no target outside the limits. Every test records its
//! row (`lava_system_tests::faults`); `scripts/faults` prints the table.
//!
//! * SIGINT and SIGTERM to the controller mid-primitive: it stops the servo stream and the
//!   control program (the arm decelerates in the robot's own `stopj`) and exits 0.
//! * The controller killed mid-primitive (SIGKILL) and started again: the control program's
//!   watchdog stops the arm; the new controller goes to the observation pose and waits, it
//!   never resumes the half-done primitive.
//! * The program stopped from the pendant (dashboard `stop`) mid-primitive: RobotNotRunning,
//!   no target after it.
//! * A bad configuration line: the controller refuses to start and names file, field, value.
//! * A missing and a corrupt model: vision refuses to start and names the file.
//! * SIGINT and SIGTERM to vision: it exits 0; the controller keeps holding.
//! * The robot stops sending state (`sim pause state`): StaleState; a malformed package from
//!   the robot (`sim garble state`): MalformedPackage. Latched, no target after either.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use lava_msg::{ControllerState as S, FaultCode};
use lava_system_tests::controller::{scratch, ControllerProcess, Watch};
use lava_system_tests::faults::FaultRow;
use lava_system_tests::rig::Rig;
use lava_system_tests::vision::VisionProcess;
use lava_system_tests::{binary, SimProcess};
use std::net::Ipv4Addr;
use std::process::Command;
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// One controller at a time: the machine has two cores.
static SERIAL: Mutex<()> = Mutex::new(());

fn signal_to_controller(signal: i32, name: &'static str, octet: u8) {
    let _serial = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let mut r = Rig::start(octet, "");
    r.mid_primitive();
    let injected = Instant::now();
    assert!(
        r.ctl.signal_and_wait(signal, Duration::from_secs(15)),
        "did not exit 0 after {name}:\n{}",
        r.ctl.log_text()
    );
    let exited = injected.elapsed().as_secs_f64();
    assert!(
        lava_system_tests::eventually(Duration::from_secs(3), || r.program_stopped()),
        "the control program still runs: {}",
        r.sim.dashboard("programState")
    );
    let targets = r.sim.settled_targets();
    std::thread::sleep(Duration::from_millis(300));
    assert_eq!(r.sim.stat("targets"), targets, "targets after exit");
    let violations = r.sim.stat("violations");
    assert_eq!(violations, 0);
    let mut row = FaultRow::since(
        name,
        "controller executing a direct scoop",
        injected,
        format!("servo stop, control program stopped, exit 0 after {exited:.2} s"),
        "arm stopped, program STOPPED, controller exited",
        violations,
    );
    row.time_to_safe_s = exited;
    row.record();
}

#[test]
fn sigint_to_the_controller_mid_primitive_stops_cleanly() {
    signal_to_controller(libc::SIGINT, "SIGINT to lava-controller", 191);
}

#[test]
fn sigterm_to_the_controller_mid_primitive_stops_cleanly() {
    signal_to_controller(libc::SIGTERM, "SIGTERM to lava-controller", 192);
}

#[test]
fn a_controller_restarted_mid_primitive_returns_to_observation_and_waits() {
    let _serial = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let mut r = Rig::start(193, "");
    r.mid_primitive();
    let injected = Instant::now();
    r.ctl.crash();
    // The control program's watchdog stops the arm once the servo stream stops.
    assert!(
        lava_system_tests::eventually(Duration::from_secs(5), || r.sim.stat("watchdog_stops") >= 1
            || r.program_stopped()),
        "the arm was not stopped after the controller died"
    );
    let safe = injected.elapsed().as_secs_f64();
    let mut watch = Watch::new(&r.prefix);
    let mut again = ControllerProcess::start(r.sim.host, &r.prefix, "");
    let mut states = Vec::new();
    assert!(
        watch.until(Duration::from_secs(30), |s| {
            states.push(s.state);
            s.state == S::WaitCommand as u32
        }),
        "the restarted controller never waited: {watch:?}\n{}",
        again.log_text()
    );
    let last = watch.last.unwrap();
    assert!(
        !states.contains(&(S::Execute as u32)),
        "resumed a primitive: {states:?}"
    );
    assert_eq!((last.scoops, last.executing), (0, 0), "{last:?}");
    assert_eq!(last.fault, FaultCode::None as u32);
    assert!(again.running());
    let violations = r.sim.stat("violations");
    assert_eq!(violations, 0);
    let mut row = FaultRow::since(
        "lava-controller killed (SIGKILL) and restarted",
        "controller executing a direct scoop",
        injected,
        "robot program's watchdog stops the arm; the new controller goes to the observation pose",
        "waiting for a command at the observation pose, primitive not resumed",
        violations,
    );
    row.time_to_safe_s = safe;
    row.record();
}

#[test]
fn the_program_stopped_from_the_pendant_mid_primitive_is_a_fault() {
    let _serial = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let mut r = Rig::start(194, "");
    r.mid_primitive();
    let injected = Instant::now();
    r.sim.dashboard("stop");
    assert!(
        r.watch
            .until(Duration::from_secs(3), |st| st.state == S::Faulted as u32
                && st.fault == FaultCode::RobotNotRunning as u32),
        "{:?}",
        r.watch
    );
    let safe = injected.elapsed().as_secs_f64();
    let targets = r.sim.settled_targets();
    std::thread::sleep(Duration::from_millis(500));
    r.watch.poll();
    assert_eq!(r.watch.last.unwrap().state, S::Faulted as u32);
    assert_eq!(r.sim.stat("targets"), targets, "streamed after the stop");
    let violations = r.sim.stat("violations");
    assert_eq!(violations, 0);
    assert!(r.ctl.running());
    let mut row = FaultRow::since(
        "program stopped from the pendant (dashboard stop)",
        "controller executing a direct scoop",
        injected,
        "fault RobotNotRunning, no further target",
        "Faulted (latched), waits for an operator",
        violations,
    );
    row.time_to_safe_s = safe;
    row.record();
}

#[test]
fn a_bad_configuration_line_is_refused_at_start_with_its_field() {
    let _serial = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let sim = SimProcess::start(Ipv4Addr::new(127, 0, 0, 195), &[]);
    let dir = scratch("lava-fm-badcfg");
    let cfg = dir.join("controller.toml");
    std::fs::write(
        &cfg,
        format!(
            "[robot]\nhost = \"{}\"\n\n[servo]\nfrequency_hz = 5000.0\n",
            sim.host
        ),
    )
    .unwrap();
    let injected = Instant::now();
    let out = Command::new(binary("lava-controller"))
        .args(["run", "--seconds", "5", "--library"])
        .arg(lava_system_tests::controller::library())
        .arg("--config")
        .arg(&cfg)
        .output()
        .unwrap();
    let err =
        String::from_utf8_lossy(&out.stderr).to_string() + &String::from_utf8_lossy(&out.stdout);
    assert!(!out.status.success(), "started with a bad line: {err}");
    for needle in ["controller.toml", "servo.frequency_hz", "5000"] {
        assert!(
            err.contains(needle),
            "the error does not name {needle}: {err}"
        );
    }
    assert_eq!(sim.stat("targets"), 0, "it moved the arm");
    let violations = sim.stat("violations");
    FaultRow::since(
        "bad configuration line (servo.frequency_hz = 5000)",
        "controller start",
        injected,
        format!("refuses to start: {}", first_error_line(&err)),
        "not started, no target sent",
        violations,
    )
    .record();
}

fn first_error_line(text: &str) -> String {
    text.lines()
        .find(|l| l.to_lowercase().contains("error"))
        .unwrap_or("")
        .trim()
        .chars()
        .take(160)
        .collect()
}

fn vision_refuses(name: &str, models: &std::path::Path, fault: &'static str, needle: &str) {
    let prefix = format!("lava-fm-{}-{name}", std::process::id());
    let dir = scratch(&prefix);
    let injected = Instant::now();
    let mut v = VisionProcess::start(
        &dir,
        &[
            "--models",
            models.to_str().unwrap(),
            "--service-prefix",
            &prefix,
            "--seconds",
            "10",
        ],
    );
    let status = v
        .wait(Duration::from_secs(20))
        .expect("vision did not exit");
    let log = v.log_text();
    assert!(!status.success(), "vision started without its model");
    assert!(
        log.contains(needle),
        "the error does not name {needle}: {log}"
    );
    FaultRow::since(
        fault,
        "vision start",
        injected,
        format!("refuses to start: {}", first_error_line(&log)),
        "not started, no command published",
        0,
    )
    .record();
}

fn models_copy(name: &str) -> std::path::PathBuf {
    let src = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../vision/models");
    let dst = scratch(name).join("models");
    std::fs::create_dir_all(&dst).unwrap();
    for e in std::fs::read_dir(&src).unwrap().flatten() {
        let p = e.path();
        if p.is_file() {
            std::fs::copy(&p, dst.join(p.file_name().unwrap())).unwrap();
        }
    }
    dst
}

#[test]
fn a_missing_model_is_refused_at_start_with_its_file() {
    let dir = models_copy("lava-fm-missing");
    std::fs::remove_file(dir.join("depthnet.onnx")).unwrap();
    vision_refuses(
        "missing",
        &dir,
        "missing model (depthnet.onnx removed)",
        "depthnet.onnx",
    );
}

#[test]
fn a_corrupt_model_is_refused_at_start_with_its_file() {
    let dir = models_copy("lava-fm-corrupt");
    std::fs::write(dir.join("scoopnet.onnx"), b"this is not an ONNX model").unwrap();
    vision_refuses(
        "corrupt",
        &dir,
        "corrupt model (scoopnet.onnx overwritten)",
        "scoopnet",
    );
}

fn signal_to_vision(signal: i32, name: &'static str, octet: u8) {
    let _serial = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let mut r = Rig::start(octet, "");
    let dir = scratch(&r.prefix);
    let camera = format!("{}/nobody", r.prefix);
    let mut v = VisionProcess::start(
        &dir,
        &[
            "--camera-service",
            &camera,
            "--service-prefix",
            &r.prefix,
            "--seconds",
            "60",
        ],
    );
    std::thread::sleep(Duration::from_secs(3));
    assert!(v.running(), "{}", v.log_text());
    let injected = Instant::now();
    v.signal(signal);
    let status = v
        .wait(Duration::from_secs(10))
        .expect("vision did not exit");
    let exited = injected.elapsed().as_secs_f64();
    assert!(status.success(), "{name}: {status:?}\n{}", v.log_text());
    std::thread::sleep(Duration::from_millis(500));
    r.watch.poll();
    let last = r.watch.last.unwrap();
    assert_eq!(last.state, S::WaitCommand as u32, "{last:?}");
    assert_eq!(last.fault, FaultCode::None as u32);
    assert!(r.ctl.running());
    let violations = r.sim.stat("violations");
    assert_eq!(violations, 0);
    let mut row = FaultRow::since(
        name,
        "vision waiting for frames, controller holding",
        injected,
        format!("vision exits 0 after {exited:.2} s; the controller keeps holding"),
        "controller waiting for a command at the observation pose",
        violations,
    );
    row.time_to_safe_s = exited;
    row.record();
}

#[test]
fn sigint_to_vision_exits_cleanly_and_the_controller_holds() {
    signal_to_vision(libc::SIGINT, "SIGINT to lava-vision", 196);
}

#[test]
fn sigterm_to_vision_exits_cleanly_and_the_controller_holds() {
    signal_to_vision(libc::SIGTERM, "SIGTERM to lava-vision", 197);
}

#[test]
fn after_a_protective_stop_the_operator_unlocks_restarts_and_the_meal_goes_on() {
    let _serial = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let mut r = Rig::start(198, "");
    r.mid_primitive();
    let injected = Instant::now();
    r.sim.dashboard("sim protective stop");
    assert!(
        r.watch
            .until(Duration::from_secs(3), |st| st.state == S::Faulted as u32
                && st.fault == FaultCode::ProtectiveStop as u32),
        "{:?}",
        r.watch
    );
    let safe = injected.elapsed().as_secs_f64();
    // The documented recovery: unlock, restart the controller.
    let reply = r.sim.dashboard("unlock protective stop");
    assert!(reply.contains("releasing"), "{reply}");
    assert!(
        r.ctl.interrupt(Duration::from_secs(15)),
        "the faulted controller did not exit 0 on SIGINT:\n{}",
        r.ctl.log_text()
    );
    let _again = r.restart_and_carry_out_next();
    let violations = r.sim.stat("violations");
    assert_eq!(violations, 0);
    let mut row = FaultRow::since(
        "protective stop, then the operator's recovery",
        "arm executing a direct scoop",
        injected,
        "latched; unlock on the dashboard, restart lava-controller: observation pose, next command carried out",
        "meal goes on",
        violations,
    );
    row.time_to_safe_s = safe;
    row.record();
}

fn state_stream_fault(
    octet: u8,
    command: &str,
    faults: &[FaultCode],
    fault: &'static str,
    reaction: &'static str,
) {
    let _serial = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let mut r = Rig::start(octet, "");
    r.mid_primitive();
    let injected = Instant::now();
    let reply = r.sim.dashboard(command);
    assert!(!reply.contains("could not understand"), "{reply}");
    let codes: Vec<u32> = faults.iter().map(|f| *f as u32).collect();
    assert!(
        r.watch
            .until(Duration::from_secs(3), |st| st.state == S::Faulted as u32
                && codes.contains(&st.fault)),
        "{command}: {:?}\n{}",
        r.watch,
        r.ctl.log_text()
    );
    let safe = injected.elapsed().as_secs_f64();
    r.sim.dashboard("sim resume state");
    let targets = r.sim.settled_targets();
    std::thread::sleep(Duration::from_millis(500));
    r.watch.poll();
    assert_eq!(r.watch.last.unwrap().state, S::Faulted as u32, "resumed");
    assert_eq!(r.sim.stat("targets"), targets, "streamed after the fault");
    let violations = r.sim.stat("violations");
    assert_eq!(violations, 0);
    assert!(r.ctl.running(), "{}", r.ctl.log_text());
    let mut row = FaultRow::since(
        fault,
        "arm executing a direct scoop",
        injected,
        reaction,
        "Faulted (latched); no target after it",
        violations,
    );
    row.time_to_safe_s = safe;
    row.record();
}

#[test]
fn the_robot_stopping_its_state_stream_is_a_fault() {
    state_stream_fault(
        199,
        "sim pause state",
        &[FaultCode::StaleState],
        "the robot stops sending state (socket open)",
        "fault StaleState after the staleness bound",
    );
}

#[test]
fn a_malformed_package_from_the_robot_is_a_fault() {
    state_stream_fault(
        200,
        "sim garble state",
        &[FaultCode::MalformedPackage, FaultCode::ConnectionLost],
        "a malformed RTDE package from the robot",
        "fault MalformedPackage: the link is not trusted",
    );
}
