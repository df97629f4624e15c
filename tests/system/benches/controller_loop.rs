//! Benchmark: the real controller loop (`lava-controller run`, release, SCHED_FIFO 80 when
//! root) against a real `lava-sim` process.
//!
//! 1. Command latency: the bench process publishes 200 bowl-done commands over iceoryx2 and
//!    times publish -> end of the controller tick that used it (servo package sent; the
//!    status header's publish time), same CLOCK_MONOTONIC; plus one direct scoop, publish ->
//!    first servo target of its trajectory (includes planning).
//! 2. Wake-up latency: the loop's actual - scheduled wake (its telemetry CSV) against
//!    `cyclictest -m -t1 -p80 -i2000`, in alternating rounds of 5000 ticks each (loop,
//!    cyclictest, loop, ...; 5 of each, the simulator running throughout), because one round
//!    of each swings with whatever else the shared machine does. Reported: the median over
//!    the rounds of the per-round ratio loop / cyclictest, at p50 and p99. Both sleep the same
//!    way (`clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME)` to `start + k * period`, the
//!    timestamp read right after), both at SCHED_FIFO 80 with memory locked, both with
//!    `/dev/cpu_dma_latency` held at 0 (cyclictest does it by default; the controller since
//!    its RT set-up does too).
//!
//! Run with `cargo bench -p lava-system-tests --bench controller_loop` (needs the release
//! `lava-sim` and `lava-controller`: `cargo build --release -p lava-sim -p lava-controller`).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use lava_controller::rt::clock::now_ns;
use lava_msg::{ports, service, ControllerState as S, Header, PrimitiveCommand};
use lava_system_tests::controller::ControllerProcess;
use lava_system_tests::SimProcess;
use lava_testkit::bench::{percentile, write_report, Measurement};
use std::net::Ipv4Addr;
use std::process::Command;
use std::time::Duration;

const COMMANDS: u64 = 200;
const ROUND_TICKS: usize = 5_000;
const ROUNDS: usize = 5;
const RT_CONFIG: &str = "[rt]\npriority = 80\nlock_memory = true\n";

fn cyclictest(loops: usize) -> Option<Vec<f64>> {
    let out = Command::new("cyclictest")
        .args(["-m", "-t1", "-p80", "-i2000", "-q", "-h", "20000"])
        .arg(format!("-l{loops}"))
        .output()
        .ok()?;
    if !out.status.success() {
        eprintln!(
            "cyclictest failed: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        return None;
    }
    let mut samples = Vec::new();
    for line in String::from_utf8_lossy(&out.stdout).lines() {
        if line.starts_with('#') {
            continue;
        }
        let mut f = line.split_whitespace();
        if let (Some(Ok(us)), Some(Ok(count))) = (
            f.next().map(str::parse::<f64>),
            f.next().map(str::parse::<usize>),
        ) {
            samples.extend(std::iter::repeat_n(us, count));
        }
    }
    (!samples.is_empty()).then_some(samples)
}

/// One loop round and the cyclictest round after it (us).
#[derive(Debug)]
struct WakeRound {
    loop_p50: f64,
    loop_p99: f64,
    loop_max: f64,
    cyclic: Option<(f64, f64)>,
}

fn median(values: impl Iterator<Item = f64>) -> f64 {
    let mut v: Vec<f64> = values.collect();
    percentile(&mut v, 50.0)
}

/// The controller's `run:` summary line (RT set-up, overruns).
fn run_line(ctl: &ControllerProcess) -> String {
    ctl.log_text()
        .lines()
        .find(|l| l.starts_with("run:"))
        .unwrap_or("")
        .to_owned()
}

/// Runs the controller for `ROUND_TICKS` ticks and returns each tick's wake-up latency (us).
fn loop_round(sim: &SimProcess, prefix: &str) -> Vec<f64> {
    common::hold_round(sim, prefix, RT_CONFIG, ROUND_TICKS)
        .iter()
        .map(|r| r.woke_ns.saturating_sub(r.scheduled_ns) as f64 / 1e3)
        .collect()
}

fn main() {
    let sim = SimProcess::start(Ipv4Addr::new(127, 0, 0, 130), &[]);
    let prefix = "lava-bench-130";
    let (mut watch, mut ctl) = common::start_waiting(&sim, prefix, RT_CONFIG);
    let node = ports::node().unwrap();
    let commands = ports::publisher::<PrimitiveCommand>(
        &node,
        &service::scoped(prefix, service::PRIMITIVE_COMMAND),
    )
    .unwrap();
    std::thread::sleep(Duration::from_millis(200));

    // 1. publish -> the tick that used it.
    let mut latency = Vec::new();
    let mut lost = 0u64;
    let mut seq = 0u64;
    for _ in 0..COMMANDS {
        seq += 1;
        let t = now_ns();
        let h = Header {
            sequence: seq,
            capture_ns: t,
            publish_ns: t,
        };
        commands.send_copy(PrimitiveCommand::bowl_done(h)).unwrap();
        let this = seq;
        if !watch.until(Duration::from_secs(2), |s| s.last_finished == this) {
            eprintln!("command {this} not seen used within 2 s: {:?}", watch.last);
            lost += 1;
            continue;
        }
        let used = watch.last.unwrap().header.publish_ns;
        latency.push(used.saturating_sub(t) as f64 / 1e3);
        std::thread::sleep(Duration::from_millis(7));
    }
    // One primitive: publish -> first target of its trajectory.
    seq += 1;
    let t = now_ns();
    let h = Header {
        sequence: seq,
        capture_ns: t,
        publish_ns: t,
    };
    commands
        .send_copy(PrimitiveCommand::direct_scoop(h, 0.03))
        .unwrap();
    watch.ticks.clear();
    assert!(watch.until(Duration::from_secs(10), |s| s.state == S::Execute as u32));
    watch.poll();
    let first_target = watch
        .ticks
        .iter()
        .find(|x| x.state == S::Execute as u32)
        .map(|x| x.header.publish_ns.saturating_sub(t) as f64 / 1e6);

    assert!(ctl.interrupt(Duration::from_secs(60)), "{}", ctl.log_text());
    let rt_line = run_line(&ctl);
    drop(ctl);

    // 2. wake-up latency: loop and cyclictest rounds, alternating.
    let mut rounds = Vec::new();
    for round in 0..ROUNDS {
        let mut wake = loop_round(&sim, prefix);
        let cyclic = cyclictest(ROUND_TICKS);
        let r = WakeRound {
            loop_p50: percentile(&mut wake, 50.0),
            loop_p99: percentile(&mut wake, 99.0),
            loop_max: percentile(&mut wake, 100.0),
            cyclic: cyclic.map(|mut c| (percentile(&mut c, 50.0), percentile(&mut c, 99.0))),
        };
        println!("round {round}: {r:?}");
        rounds.push(r);
    }
    let violations = sim.stat("violations");
    assert_eq!(violations, 0);

    let mut m = Vec::new();
    let note = format!(
        "{COMMANDS} bowl-done commands ({lost} not seen used within 2 s); publish -> servo package sent by the tick that used it"
    );
    for (name, p) in [("p50", 50.0), ("p99", 99.0), ("max", 100.0)] {
        let v = percentile(&mut latency, p);
        println!("command latency {name}: {v:.1} us");
        m.push(Measurement::new(format!("command publish -> used {name}"), v, "us").note(&note));
    }
    if let Some(ms) = first_target {
        println!("direct scoop publish -> first trajectory target: {ms:.1} ms");
        m.push(
            Measurement::new("scoop publish -> first trajectory target", ms, "ms")
                .note("one direct scoop; includes planning on the planner thread"),
        );
    }
    let note = format!(
        "median over {ROUNDS} alternating rounds of {ROUND_TICKS} ticks (loop) and {ROUND_TICKS} loops (cyclictest -m -t1 -p80 -i2000); ratio = median of the per-round ratios; {rt_line}"
    );
    for (name, ours, theirs) in [
        (
            "p50",
            median(rounds.iter().map(|r| r.loop_p50)),
            rounds
                .iter()
                .filter_map(|r| r.cyclic.map(|c| (r.loop_p50, c.0)))
                .collect::<Vec<_>>(),
        ),
        (
            "p99",
            median(rounds.iter().map(|r| r.loop_p99)),
            rounds
                .iter()
                .filter_map(|r| r.cyclic.map(|c| (r.loop_p99, c.1)))
                .collect::<Vec<_>>(),
        ),
    ] {
        let mut meas = Measurement::new(format!("loop wake-up latency {name}"), ours, "us");
        if theirs.is_empty() {
            println!("wake-up latency {name}: loop {ours:.1} us (no cyclictest)");
            meas = meas.note("cyclictest unavailable (needs root and rt-tests)");
        } else {
            let base = median(theirs.iter().map(|t| t.1));
            let ratio = median(theirs.iter().map(|t| t.0 / t.1.max(1e-9)));
            println!("wake-up latency {name}: loop {ours:.1} us, cyclictest {base:.1} us, median ratio x{ratio:.2}");
            meas = meas.against_ratio(base, ratio).note(&note);
        }
        m.push(meas);
    }
    let max = rounds.iter().map(|r| r.loop_max).fold(0.0, f64::max);
    m.push(Measurement::new("loop wake-up latency max", max, "us").note(&note));
    println!("{rt_line}");
    let path = write_report("controller_loop", &m).unwrap();
    println!("wrote {}", path.display());
}
