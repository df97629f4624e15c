//! Benchmark: compute time of one control tick.
//!
//! 1. The pure part (executor step + safety filter, `TickCore::tick`) over 100 000 ticks of
//!    real feeding cycles (every primitive, planned on a worker thread) on a virtual clock
//!    against the simulator's arm model.
//! 2. The whole loop tick (`LoopTick::tick`: RTDE poll and send through the client session
//!    against the simulator's server session in memory, the iceoryx2 receive, the pure part)
//!    plus the push of its record to the telemetry ring (`heapless::spsc`), over 30 000 ticks
//!    of direct-scoop cycles.
//!
//! Percentiles of the per-tick time (CLOCK_MONOTONIC around each call). Run with
//! `cargo bench -p lava-controller --bench tick`.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

#[path = "../tests/common/mod.rs"]
mod common;

use common::{LoopRig, Rig};
use lava_controller::rt::clock::now_ns;
use lava_controller::rt::ring::{tick_ring, RING_TICKS};
use lava_controller::rt::tick::TickCore;
use lava_controller::rt::tick::TickRecord;
use lava_msg::{ControllerState, PrimitiveCommand};
use lava_testkit::bench::{percentile, write_report, Measurement};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

const TICKS: usize = 100_000;

fn main() {
    let mut m = pure_part();
    m.extend(whole_tick());
    let path = write_report("tick", &m).unwrap();
    println!("wrote {}", path.display());
}

fn percentiles(what: &str, samples: &mut [f64], note: &str) -> Vec<Measurement> {
    let mut m = Vec::new();
    for (name, p) in [
        ("p50", 50.0),
        ("p99", 99.0),
        ("p99.9", 99.9),
        ("max", 100.0),
    ] {
        let v = percentile(samples, p);
        println!("{what} {name}: {v:.0} ns");
        m.push(Measurement::new(format!("{what} {name}"), v, "ns").note(note));
    }
    m
}

fn pure_part() -> Vec<Measurement> {
    let mut cfg = lava_config::ControllerConfig::default();
    cfg.executor.plan_timeout = std::time::Duration::from_secs(60);
    let rig = Rig::with_config(cfg);
    let Rig {
        executor,
        filter,
        worker,
        handoff,
        mut arm,
        mut state,
        cfg,
        now_ns: mut virtual_ns,
        ..
    } = rig;
    let mut core = TickCore::new(executor, filter);
    let stop = Arc::new(AtomicBool::new(false));
    let thread = worker.spawn(handoff, stop.clone()).unwrap();
    let mut samples = Vec::with_capacity(TICKS);
    let mut seq = 0u64;
    let period = cfg.servo.period_s;
    for i in 0..TICKS {
        let s = core.executor.state();
        if s == ControllerState::Planning {
            std::thread::sleep(std::time::Duration::from_micros(200));
        }
        let cmd = (s == ControllerState::WaitCommand && i % 7 == 0).then(|| {
            seq += 1;
            let h = lava_msg::Header {
                sequence: seq,
                capture_ns: virtual_ns,
                publish_ns: virtual_ns,
            };
            match seq % 3 {
                0 => PrimitiveCommand::wall_guided_scoop(h, 0.03, 0.5),
                1 => PrimitiveCommand::align(h, 0.03, 1.0, 0.02),
                _ => PrimitiveCommand::direct_scoop(h, 0.03),
            }
        });
        virtual_ns += (period * 1e9) as u64;
        let t0 = now_ns();
        let out = core.tick(virtual_ns, &state, cmd.as_ref(), None);
        let t1 = now_ns();
        samples.push((t1 - t0) as f64);
        if let lava_controller::safety::SafetyOutput::Servo(q) = out {
            let law = lava_sim::arm::ServoLaw::new(cfg.servo.gain, cfg.servo.lookahead_time);
            arm.servo(q, law);
        }
        let _ = arm.step();
        state.actual_q = arm.q();
        state.actual_qd = arm.qd();
    }
    stop.store(true, Ordering::Relaxed);
    thread.join().unwrap();
    let cycles = core.executor.report().scoops;
    assert!(!core.filter.is_faulted());
    let note = format!("{TICKS} ticks, {cycles} feeding cycles, executor + safety filter");
    percentiles("tick compute time", &mut samples, &note)
}

const WHOLE_TICKS: usize = 30_000;

fn whole_tick() -> Vec<Measurement> {
    let mut rig = LoopRig::new("lava-bench-tick");
    let (mut ring, mut drain, _) = tick_ring::<TickRecord, RING_TICKS>();
    let mut samples = Vec::with_capacity(WHOLE_TICKS);
    for _ in 0..WHOLE_TICKS {
        let now = rig.vision_and_robot();
        let t0 = now_ns();
        let record = rig.tick(now);
        ring.push(record);
        let t1 = now_ns();
        samples.push((t1 - t0) as f64);
        while drain.pop().is_some() {}
    }
    let cycles = rig.core.executor.report().scoops;
    assert!(!rig.core.filter.is_faulted());
    let note = format!(
        "{WHOLE_TICKS} ticks, {cycles} feeding cycles, RTDE poll+send (in-memory simulator), iceoryx2 receive, core, ring push"
    );
    percentiles("whole loop tick", &mut samples, &note)
}
