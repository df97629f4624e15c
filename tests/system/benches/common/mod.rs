//! What the controller benchmarks share: one round of a fresh `lava-controller run` holding
//! at the observation pose, read back from its telemetry CSV.

use lava_controller::telemetry::csv_row::{parse_timing, Timing};
use lava_msg::ControllerState as S;
use lava_system_tests::controller::{ControllerProcess, Watch};
use lava_system_tests::SimProcess;
use std::time::Duration;

/// Starts a controller with `extra_config` on `sim` under `prefix`, lets it hold at the
/// observation pose for `ticks` ticks, stops it with SIGINT and returns the timing of its
/// last `ticks` ticks.
pub fn hold_round(sim: &SimProcess, prefix: &str, extra_config: &str, ticks: usize) -> Vec<Timing> {
    let (_watch, mut ctl) = start_waiting(sim, prefix, extra_config);
    std::thread::sleep(Duration::from_secs_f64(ticks as f64 * 0.002 + 0.5));
    assert!(ctl.interrupt(Duration::from_secs(60)), "{}", ctl.log_text());
    let text = std::fs::read_to_string(&ctl.telemetry).unwrap();
    let rows: Vec<Timing> = text.lines().filter_map(parse_timing).collect();
    let tail = rows.len().saturating_sub(ticks);
    rows[tail..].to_vec()
}

/// Starts a controller with `extra_config` on `sim` under `prefix` and waits until it holds
/// at the observation pose for a command; returns its status watch and the process.
pub fn start_waiting(
    sim: &SimProcess,
    prefix: &str,
    extra_config: &str,
) -> (Watch, ControllerProcess) {
    let mut watch = Watch::new(prefix);
    let ctl = ControllerProcess::start(sim.host, prefix, extra_config);
    assert!(
        watch.until(Duration::from_secs(30), |s| s.state
            == S::WaitCommand as u32),
        "{}",
        ctl.log_text()
    );
    (watch, ctl)
}
