//! `lava-controller report FILE`: timing percentiles and histograms of a telemetry CSV, and
//! the latency chain of each primitive in it (frame capture to the arm moving).

use anyhow::Context;
use lava_controller::telemetry::latency;
use std::path::Path;

/// Prints the figures and writes the PNGs.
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
    primitives(file)
}

/// The per-primitive latency chain, when the file has commands in it.
fn primitives(file: &Path) -> anyhow::Result<()> {
    let text =
        std::fs::read_to_string(file).with_context(|| format!("reading {}", file.display()))?;
    let rows: Vec<_> = text.lines().filter_map(latency::parse_row).collect();
    let chains = latency::chains(&rows);
    if chains.is_empty() {
        println!("no primitive commands in this file: no latency chain");
        return Ok(());
    }
    println!("latency chain of {} primitive commands (ms):", chains.len());
    for (name, (n, p)) in latency::STAGES
        .iter()
        .zip(latency::stage_percentiles(&chains))
    {
        println!(
            "{name:>30}: n {n:4}  p50 {:9.2}  p99 {:9.2}  max {:9.2}",
            p.p50, p.p99, p.max
        );
    }
    let png = file.with_extension("latency.png");
    latency::draw(&png, &chains).with_context(|| format!("drawing {}", png.display()))?;
    println!("latency histograms: {}", png.display());
    Ok(())
}
