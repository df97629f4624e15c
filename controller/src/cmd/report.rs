//! `lava-controller report FILE`: timing percentiles and histograms of a telemetry CSV.

use anyhow::Context;
use std::path::Path;

/// Prints the figures and writes the PNG.
pub fn run(file: &Path) -> anyhow::Result<()> {
    let r = lava_controller::telemetry::report::report(file)
        .with_context(|| format!("report of {}", file.display()))?;
    println!("{} ticks", r.ticks);
    for (name, p) in [
        ("wake-up latency", r.wake_latency),
        ("|period error|", r.period_error),
        ("compute time", r.compute),
    ] {
        println!(
            "{name:>16}: p50 {:9.1} us  p99 {:9.1} us  p99.9 {:9.1} us  max {:9.1} us",
            p.p50, p.p99, p.p999, p.max
        );
    }
    println!("histograms: {}", r.png.display());
    Ok(())
}
