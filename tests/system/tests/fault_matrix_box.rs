//! The fault matrix, third part: the robot's emergency stop, a CPU hog on the loop's core, and
//! a full telemetry disk, injected into real processes mid-primitive (see fault_matrix.rs for
//! the rig and the table).
//!
//! * Emergency stop (`sim emergency stop`: the pendant's button): the robot stops the program
//!   and brakes the arm; the controller latches EmergencyStop and sends nothing more. A
//!   controller started while the button is pressed refuses with what to do; after the
//!   documented recovery (release the button, `power on`, `brake release`, restart
//!   `lava-controller`) the meal goes on.
//! * A CPU hog at a higher SCHED_FIFO priority on the loop's core, in bursts shorter than the
//!   control program's watchdog: every missed deadline is counted as an overrun, the arm slows
//!   (the motion clock advances one period per tick) and the primitive completes.
//! * The same hog for longer than the watchdog: the robot's watchdog stops the program and the
//!   arm; the controller latches RobotNotRunning and sends nothing more.
//! * Telemetry on a full disk (`/dev/full`): the controller warns, stops writing rows, carries
//!   on with the meal, and says at exit that rows were lost.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use lava_msg::{ControllerState as S, FaultCode};
use lava_system_tests::controller::{ControllerProcess, Watch};
use lava_system_tests::faults::FaultRow;
use lava_system_tests::rig::Rig;
use std::path::Path;
use std::sync::Mutex;
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// One controller at a time: the machine has two cores.
static SERIAL: Mutex<()> = Mutex::new(());

/// The hog's SCHED_FIFO priority: above the tests' controller (20).
const HOG_PRIORITY: i32 = 50;

fn serial() -> std::sync::MutexGuard<'static, ()> {
    SERIAL.lock().unwrap_or_else(|e| e.into_inner())
}

/// The last CPU: the controller's loop is pinned there, the hog runs there.
fn loop_cpu() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get()) - 1
}

fn pinned_loop_config() -> String {
    format!(
        "[rt]\npriority = 20\ncpu = {}\nlock_memory = false\n",
        loop_cpu()
    )
}

/// Busy-loops on `cpu` at SCHED_FIFO `HOG_PRIORITY` for `burst`, sleeps `gap`, `bursts` times.
/// Returns false from the thread when the scheduler refused (no CAP_SYS_NICE).
fn hog(cpu: usize, burst: Duration, gap: Duration, bursts: u32) -> JoinHandle<bool> {
    std::thread::spawn(move || {
        // SAFETY: a zeroed cpu_set_t is the empty set; CPU_SET writes within it for cpu < 1024.
        let pinned = unsafe {
            let mut set: libc::cpu_set_t = std::mem::zeroed();
            libc::CPU_SET(cpu, &mut set);
            libc::sched_setaffinity(0, std::mem::size_of::<libc::cpu_set_t>(), &set) == 0
        };
        let param = libc::sched_param {
            sched_priority: HOG_PRIORITY,
        };
        // SAFETY: pid 0 is this thread; `param` lives across the call.
        let fifo = unsafe { libc::sched_setscheduler(0, libc::SCHED_FIFO, &param) } == 0;
        if !(pinned && fifo) {
            return false;
        }
        for _ in 0..bursts {
            let until = Instant::now() + burst;
            while Instant::now() < until {
                std::hint::spin_loop();
            }
            std::thread::sleep(gap);
        }
        true
    })
}

/// Runs the hog on the loop's core to the end; fails when it could not get its priority.
fn run_hog(burst: Duration, gap: Duration, bursts: u32) {
    let cpu = loop_cpu();
    let ran = hog(cpu, burst, gap, bursts).join().unwrap();
    assert!(ran, "the hog could not get SCHED_FIFO on cpu {cpu}");
}

fn overruns(w: &Watch) -> u64 {
    w.last.map_or(0, |s| s.overruns)
}

#[test]
fn a_cpu_hog_in_short_bursts_costs_overruns_and_the_primitive_completes() {
    let _serial = serial();
    let mut r = Rig::start(203, &pinned_loop_config());
    let seq = r.mid_primitive();
    r.watch.poll();
    let before = overruns(&r.watch);
    let injected = Instant::now();
    run_hog(Duration::from_millis(20), Duration::from_millis(130), 10);
    assert!(
        r.watch
            .until(Duration::from_secs(30), |s| s.last_finished == seq
                && s.state == S::WaitCommand as u32),
        "the primitive did not complete: {:?}\n{}",
        r.watch,
        r.ctl.log_text()
    );
    let safe = injected.elapsed().as_secs_f64();
    let last = r.watch.last.unwrap();
    assert_eq!(last.fault, FaultCode::None as u32, "{last:?}");
    let counted = last.overruns - before;
    assert!(
        counted >= 10,
        "10 bursts of 20 ms on the loop's core, {counted} overruns counted"
    );
    let violations = r.sim.stat("violations");
    assert_eq!(violations, 0);
    assert_eq!(r.sim.stat("watchdog_stops"), 0);
    let mut row = FaultRow::since(
        "CPU hog (SCHED_FIFO 50) on the loop's core: 10 bursts of 20 ms",
        "arm executing a direct scoop",
        injected,
        format!("{counted} overruns counted; the arm slows, no jump; primitive completes"),
        "waiting for the next command, no fault",
        violations,
    );
    row.time_to_safe_s = safe;
    row.record();
}

#[test]
fn a_cpu_hog_longer_than_the_watchdog_stops_the_arm_and_latches() {
    let _serial = serial();
    let mut r = Rig::start(204, &pinned_loop_config());
    r.mid_primitive();
    let injected = Instant::now();
    // The tests' watchdog is 100 periods (0.2 s): starve the loop for 0.5 s.
    run_hog(Duration::from_millis(500), Duration::ZERO, 1);
    assert!(
        r.watch
            .until(Duration::from_secs(5), |st| st.state == S::Faulted as u32),
        "no fault after the loop starved past the watchdog: {:?}\n{}",
        r.watch,
        r.ctl.log_text()
    );
    let safe = injected.elapsed().as_secs_f64();
    let fault = r.watch.last.unwrap().fault;
    assert_eq!(fault, FaultCode::RobotNotRunning as u32);
    assert!(r.sim.stat("watchdog_stops") >= 1);
    assert!(r.program_stopped());
    let targets = r.sim.settled_targets();
    std::thread::sleep(Duration::from_millis(500));
    assert_eq!(r.sim.stat("targets"), targets, "streamed after the fault");
    let violations = r.sim.stat("violations");
    assert_eq!(violations, 0);
    assert!(r.ctl.running());
    let mut row = FaultRow::since(
        "CPU hog (SCHED_FIFO 50) on the loop's core for 0.5 s (> watchdog)",
        "arm executing a direct scoop",
        injected,
        "the robot's watchdog stops program and arm; fault RobotNotRunning, no target after it",
        "Faulted (latched), waits for an operator",
        violations,
    );
    row.time_to_safe_s = safe;
    row.record();
}

#[test]
fn after_an_emergency_stop_the_operator_recovers_and_the_meal_goes_on() {
    let _serial = serial();
    let mut r = Rig::start(202, "");
    r.mid_primitive();
    let injected = Instant::now();
    assert_eq!(
        r.sim.dashboard("sim emergency stop"),
        "Emergency stop pressed"
    );
    assert!(
        r.watch
            .until(Duration::from_secs(3), |st| st.state == S::Faulted as u32
                && st.fault == FaultCode::EmergencyStop as u32),
        "{:?}\n{}",
        r.watch,
        r.ctl.log_text()
    );
    let safe = injected.elapsed().as_secs_f64();
    assert!(r.program_stopped());
    let targets = r.sim.settled_targets();
    std::thread::sleep(Duration::from_millis(500));
    assert_eq!(r.sim.stat("targets"), targets, "streamed after the stop");
    assert!(
        r.ctl.interrupt(Duration::from_secs(15)),
        "the faulted controller did not exit 0 on SIGINT:\n{}",
        r.ctl.log_text()
    );
    // Restarted with the button still pressed: refused, with what to do.
    let mut early = ControllerProcess::start(r.sim.host, &r.prefix, "");
    assert!(
        lava_system_tests::eventually(Duration::from_secs(15), || !early.running()),
        "a controller started on an emergency-stopped robot kept running"
    );
    let log = early.log_text();
    assert!(
        log.contains("not ready") && log.contains("emergency"),
        "refusal does not say why:\n{log}"
    );
    // The documented recovery.
    r.sim.dashboard("sim release emergency stop");
    assert_eq!(r.sim.dashboard("power on"), "Powering on");
    assert_eq!(r.sim.dashboard("brake release"), "Brake releasing");
    let _again = r.restart_and_carry_out_next();
    let violations = r.sim.stat("violations");
    assert_eq!(violations, 0);
    let mut row = FaultRow::since(
        "emergency stop (pendant button), then the operator's recovery",
        "arm executing a direct scoop",
        injected,
        "robot brakes and stops the program; fault EmergencyStop latched; a restart before the release is refused; release, power on, brake release, restart: next command carried out",
        "meal goes on",
        violations,
    );
    row.time_to_safe_s = safe;
    row.record();
}

#[test]
fn a_full_telemetry_disk_loses_rows_not_the_meal() {
    let _serial = serial();
    let mut r = Rig::start_with_telemetry(205, "", Path::new("/dev/full"));
    let injected = Instant::now();
    let seq = r.mid_primitive();
    assert!(
        r.watch
            .until(Duration::from_secs(30), |s| s.last_finished == seq
                && s.state == S::WaitCommand as u32),
        "the primitive did not complete with telemetry on a full disk: {:?}\n{}",
        r.watch,
        r.ctl.log_text()
    );
    let last = r.watch.last.unwrap();
    assert_eq!(last.fault, FaultCode::None as u32, "{last:?}");
    assert!(
        r.ctl.log_text().contains("telemetry file write failed"),
        "no warning:\n{}",
        r.ctl.log_text()
    );
    let safe = injected.elapsed().as_secs_f64();
    assert!(
        r.ctl.interrupt(Duration::from_secs(15)),
        "did not exit 0:\n{}",
        r.ctl.log_text()
    );
    assert!(
        r.ctl.log_text().contains("a write failed (disk full?)"),
        "exit summary does not say rows were lost:\n{}",
        r.ctl.log_text()
    );
    let violations = r.sim.stat("violations");
    assert_eq!(violations, 0);
    let mut row = FaultRow::since(
        "telemetry disk full (the CSV on /dev/full)",
        "controller starting, then executing a direct scoop",
        injected,
        "warns once, stops writing rows; status and telemetry stream go on; primitive completes; exit summary says rows were lost",
        "meal goes on; exit 0",
        violations,
    );
    row.time_to_safe_s = safe;
    row.record();
}
