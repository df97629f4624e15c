//! Benchmark: the controller's tick with and without the operator panel running.
//!
//! A real `lava-sim` with its world and wrist camera (frames over iceoryx2) runs throughout;
//! `lava-controller run` (release, SCHED_FIFO 80 when root) holds at the observation pose.
//! Rounds alternate (without, with, without, ...; [`ROUNDS`] pairs): a "with" round has
//! `lava-panel` subscribed to the camera, the controller's status and the truth, encoding the
//! preview JPEGs, and headless Chromium showing the page (WebSocket pushes, frames drawn).
//! Each round is [`ROUND_TICKS`] ticks of a fresh controller, read from its telemetry CSV:
//! wake-up latency (actual - scheduled) and compute time (wake-up -> servo package sent), at
//! p50 and p99, and overruns. Reported: the "with" figures and the median over the pairs of the
//! per-pair ratio with / without (goal: about x1.0, the panel is another process and shares
//! nothing with the loop but iceoryx2 samples it only reads).
//!
//! Run with `cargo bench -p lava-system-tests --bench panel_tick` (needs the release binaries:
//! `cargo build --release --workspace --bins`; Chromium at /usr/bin/chromium).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use lava_system_tests::browser::Browser;
use lava_system_tests::panel::PanelProcess;
use lava_system_tests::SimProcess;
use lava_testkit::bench::{percentile, write_report, Measurement};
use std::net::Ipv4Addr;
use std::time::Duration;

const ROUND_TICKS: usize = 5_000;
const ROUNDS: usize = 4;
const RT_CONFIG: &str = "[rt]\npriority = 80\nlock_memory = true\n";
const PREFIX: &str = "lava-bench-131";
const CAMERA: &str = "lava-bench-131/camera";
const TRUTH: &str = "lava-bench-131/truth";

/// One round's figures (us), and its overruns.
#[derive(Debug, Clone, Copy)]
struct Round {
    wake_p50: f64,
    wake_p99: f64,
    compute_p50: f64,
    compute_p99: f64,
    overruns: usize,
}

/// The panel and a page showing it.
struct PanelOpen {
    _panel: PanelProcess,
    _browser: Browser,
}

fn open_panel() -> PanelOpen {
    let panel = PanelProcess::start(&[
        "--bind",
        "127.0.0.1:0",
        "--service-prefix",
        PREFIX,
        "--camera-service",
        CAMERA,
        "--truth-service",
        TRUTH,
    ])
    .unwrap();
    let mut b = Browser::launch().unwrap();
    b.set_viewport(1280, 900).unwrap();
    b.navigate(&panel.url()).unwrap();
    assert!(
        b.wait_for("window.lava.frames.length >= 3", Duration::from_secs(30))
            .unwrap(),
        "the page shows no frames"
    );
    PanelOpen {
        _panel: panel,
        _browser: b,
    }
}

fn round(sim: &SimProcess) -> Round {
    let rows = common::hold_round(sim, PREFIX, RT_CONFIG, ROUND_TICKS);
    let mut wake: Vec<f64> = rows
        .iter()
        .map(|r| r.woke_ns.saturating_sub(r.scheduled_ns) as f64 / 1e3)
        .collect();
    let mut compute: Vec<f64> = rows.iter().map(|r| r.compute_ns as f64 / 1e3).collect();
    let overruns = wake.iter().filter(|w| **w > 2_000.0).count();
    Round {
        wake_p50: percentile(&mut wake, 50.0),
        wake_p99: percentile(&mut wake, 99.0),
        compute_p50: percentile(&mut compute, 50.0),
        compute_p99: percentile(&mut compute, 99.0),
        overruns,
    }
}

/// One figure of a round.
type Figure = fn(&Round) -> f64;

fn median(values: impl Iterator<Item = f64>) -> f64 {
    let mut v: Vec<f64> = values.collect();
    percentile(&mut v, 50.0)
}

fn main() {
    let sim = SimProcess::start_with_world(
        Ipv4Addr::new(127, 0, 0, 131),
        &[
            "--setup",
            "tofu-3",
            "--seed",
            "3",
            "--camera-service",
            CAMERA,
            "--truth-service",
            TRUTH,
        ],
    );
    let mut pairs = Vec::new();
    for i in 0..ROUNDS {
        let without = round(&sim);
        let open = open_panel();
        let with = round(&sim);
        drop(open);
        println!("pair {i}: without {without:?}, with {with:?}");
        pairs.push((without, with));
    }
    assert_eq!(sim.stat("violations"), 0);
    let note = format!(
        "{ROUNDS} alternating pairs of rounds of {ROUND_TICKS} ticks without / with lava-panel and a Chromium page showing it (camera frames streaming); ratio = median of the per-pair ratios"
    );
    let figures: [(&str, Figure); 4] = [
        ("wake-up latency p50", |r| r.wake_p50),
        ("wake-up latency p99", |r| r.wake_p99),
        ("tick compute time p50", |r| r.compute_p50),
        ("tick compute time p99", |r| r.compute_p99),
    ];
    let mut m = Vec::new();
    for (name, get) in figures {
        let with = median(pairs.iter().map(|(_, w)| get(w)));
        let without = median(pairs.iter().map(|(o, _)| get(o)));
        let ratio = median(pairs.iter().map(|(o, w)| get(w) / get(o).max(1e-9)));
        println!("{name}: with the panel {with:.1} us, without {without:.1} us, median ratio x{ratio:.2}");
        m.push(
            Measurement::new(format!("{name} with the panel open"), with, "us")
                .against_ratio(without, ratio)
                .note(&note),
        );
    }
    let overruns: usize = pairs.iter().map(|(_, w)| w.overruns).sum();
    let overruns_without: usize = pairs.iter().map(|(o, _)| o.overruns).sum();
    println!("overruns: {overruns} with the panel, {overruns_without} without");
    m.push(
        Measurement::new("overruns with the panel open", overruns as f64, "ticks").note(format!(
            "{overruns_without} in the rounds without; {} ticks each",
            ROUNDS * ROUND_TICKS
        )),
    );
    let path = write_report("panel_tick", &m).unwrap();
    println!("wrote {}", path.display());
}
