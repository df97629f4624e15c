//! The tick allocates nothing.
//!
//! - 100 000 ticks of the executor and the safety filter: full feeding cycles of every
//!   primitive (planned on a real worker thread, which may allocate: the counter is per
//!   thread), refused commands, heartbeats and vision silence;
//! - whole loop ticks ([`LoopTick::tick`]): the RTDE poll and send through the real client
//!   session against the simulator's server session in memory (its handling of what the
//!   client writes runs inside the tick and is counted too), the iceoryx2 receive of real
//!   commands and of the operator's pause and resume, executor, safety filter and the tick
//!   record, over complete feeding cycles.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use common::{LoopRig, Rig};
use lava_controller::executor::PlanWorker;
use lava_msg::{ControllerState, PrimitiveCommand};
use lava_testkit::{allocations_during, CountingAllocator};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

#[global_allocator]
static ALLOC: CountingAllocator = CountingAllocator;

const TICKS: u64 = 100_000;

#[test]
fn executor_and_safety_filter_allocate_nothing_over_100k_ticks() {
    let mut cfg = lava_config::ControllerConfig::default();
    cfg.executor.plan_timeout = std::time::Duration::from_secs(60);
    let mut rig = Rig::with_config(cfg);
    let stop = Arc::new(AtomicBool::new(false));
    let worker: PlanWorker = rig.worker.clone();
    let thread = worker.spawn(rig.handoff.clone(), stop.clone()).unwrap();
    let mut next_seq = 1u64;
    let mut finished_before = 0;
    let (_, allocations) = allocations_during(|| {
        for i in 0..TICKS {
            let state = rig.executor.state();
            if state == ControllerState::Planning {
                // The worker thread plans in real time; the virtual clock must not outrun it.
                std::thread::sleep(std::time::Duration::from_micros(200));
            }
            let cmd = if state == ControllerState::WaitCommand && i.is_multiple_of(7) {
                let h = rig.header(next_seq);
                next_seq += 1;
                Some(match next_seq % 5 {
                    0 => PrimitiveCommand::wall_guided_scoop(h, 0.03, 0.5),
                    1 => PrimitiveCommand::align(h, 0.03, 1.0, 0.02),
                    2 => PrimitiveCommand::direct_scoop(h, f64::NAN),
                    3 => PrimitiveCommand::direct_scoop(h, 0.03),
                    _ => PrimitiveCommand::wall_guided_scoop(h, 0.03, -0.4),
                })
            } else if i.is_multiple_of(50) && (i / 20_000).is_multiple_of(2) {
                Some(PrimitiveCommand::heartbeat(rig.header(0)))
            } else {
                None
            };
            rig.tick_with(cmd.as_ref(), false);
            finished_before = rig.executor.report().scoops;
        }
    });
    stop.store(true, Ordering::Relaxed);
    thread.join().unwrap();
    assert_eq!(allocations, 0, "the tick allocated");
    assert!(
        finished_before >= 4,
        "only {finished_before} cycles completed"
    );
    assert_eq!(rig.sim_violations, 0);
    assert!(!rig.filter.is_faulted(), "{:?}", rig.filter.violation());
}

#[test]
fn a_whole_loop_tick_allocates_nothing() {
    let mut rig = LoopRig::new("lava-test-noalloc");
    let (mut allocations, mut ticks) = (0u64, 0u64);
    let mut paused_ticks = 0u64;
    while rig.core.executor.report().scoops < 3 && ticks < 200_000 {
        // The world's side, outside the count: the simulator's period and vision's message.
        let now = rig.vision_and_robot();
        // The tick, counted.
        let (_, n) = allocations_during(|| rig.tick(now));
        allocations += n;
        ticks += 1;
        if rig.core.executor.state() == lava_msg::ControllerState::Paused {
            paused_ticks += 1;
        }
    }
    println!("{ticks} whole loop ticks, 3 feeding cycles: {allocations} allocations");
    assert_eq!(
        allocations, 0,
        "{ticks} whole ticks allocated {allocations} times"
    );
    assert_eq!(rig.core.executor.report().scoops, 3, "{ticks} ticks");
    assert!(paused_ticks > 0, "the operator's pause was never taken");
    assert!(
        !rig.core.filter.is_faulted(),
        "{:?}",
        rig.core.filter.fault()
    );
    assert_eq!(rig.tick.send_stalls, 0);
    let robot = &rig.server.borrow().shared.robot;
    assert_eq!(robot.counters().violations, 0);
    assert!(
        robot.counters().targets >= ticks - 10,
        "the simulator received the targets"
    );
}
