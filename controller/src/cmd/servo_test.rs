//! `lava-controller servo-test`: the link check.

use anyhow::Context;
use lava_config::ControllerConfig;
use std::time::Duration;

/// Streams for `seconds` and prints the report.
pub fn run(cfg: &ControllerConfig, seconds: f64) -> anyhow::Result<()> {
    if !(seconds.is_finite() && seconds > 0.0 && seconds <= 3600.0) {
        anyhow::bail!("--seconds {seconds} is outside (0, 3600]");
    }
    let r = lava_controller::servo_test::run(cfg, Duration::from_secs_f64(seconds))
        .with_context(|| format!("servo test against {}", cfg.robot.host))?;
    println!(
        "servo test: {} targets in {seconds} s at {:.0} Hz: {} cycles late (> half a period), {} deadlines missed, worst wake-up {:.0} us late; {} state packages; max tracking error {:.4} rad (lag-compensated); moved {:.3} rad",
        r.cycles,
        1.0 / cfg.servo.period_s,
        r.late,
        r.missed,
        r.worst_late_us,
        r.packages,
        r.max_tracking_error,
        r.moved
    );
    Ok(())
}
