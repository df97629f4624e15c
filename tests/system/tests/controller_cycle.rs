//! The feeding controller end to end with real processes: `lava-sim`, `lava-controller run`
//! and the `lava-cmd-pub` command publisher over iceoryx2. Each primitive runs to completion,
//! the simulated arm passes within tolerance of the planned end pose and comes back to the
//! observation pose, the status reports every step, and no target breaks a limit.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use lava_bc::{Planner, PlannerConfig, Primitive, TrajectoryLibrary};
use lava_config::ControllerConfig;
use lava_msg::{ControllerState as S, FaultCode};
use lava_system_tests::controller::{library, ControllerProcess, PublisherProcess, Watch};
use lava_system_tests::SimProcess;
use std::net::Ipv4Addr;
use std::time::Duration;

fn dist(a: &[f64; 6], b: &[f64; 6]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

#[test]
fn each_primitive_runs_to_completion_and_ends_at_the_planned_pose() {
    let sim = SimProcess::start(Ipv4Addr::new(127, 0, 0, 120), &[]);
    let prefix = "lava-test-120";
    let mut watch = Watch::new(prefix);
    let mut ctl = ControllerProcess::start(sim.host, prefix, "");
    let mut publisher = PublisherProcess::start(prefix);
    assert!(
        watch.until(Duration::from_secs(30), |s| s.state
            == S::WaitCommand as u32),
        "never waited for a command: {watch:?}\n{}",
        ctl.log_text()
    );
    let planner = Planner::new(
        TrajectoryLibrary::load(&library()).unwrap(),
        PlannerConfig::default(),
    )
    .unwrap();
    let observation = ControllerConfig::default().executor.observation_q;
    let cases = [
        (
            1,
            [0.03, 0.5, 0.0],
            Primitive::WallGuidedScoop {
                delta: 0.03,
                gamma: 0.5,
            },
        ),
        (
            2,
            [0.03, 1.0, 0.02],
            Primitive::Align {
                delta: 0.03,
                gamma: 1.0,
                push_distance: 0.02,
            },
        ),
        (3, [0.03, 0.0, 0.0], Primitive::DirectScoop { depth: 0.03 }),
    ];
    for (n, (kind, params, primitive)) in cases.into_iter().enumerate() {
        watch.states.clear();
        watch.ticks.clear();
        let seq = publisher.send(kind, params);
        let finished = watch.until(Duration::from_secs(120), |s| {
            s.last_finished == seq && s.state == S::WaitCommand as u32
        });
        assert!(
            finished,
            "{primitive:?} did not finish: {watch:?}\n{}",
            ctl.log_text()
        );
        let want = [
            S::Planning,
            S::Execute,
            S::Lift,
            S::MoveToTransfer,
            S::Transfer,
            S::Return,
            S::WaitCommand,
        ]
        .map(|s| s as u32);
        let mut it = watch.states.iter();
        for s in want {
            assert!(
                it.any(|x| *x == s),
                "state {s} missing from {:?}",
                watch.states
            );
        }
        let last = watch.last.unwrap();
        assert_eq!(last.scoops, n as u64 + 1);
        assert_eq!(last.fault, FaultCode::None as u32);
        // The arm passed through the planned end pose (the plan is deterministic).
        let plan = planner.plan(&primitive, &observation).unwrap();
        let end = plan.sample(plan.duration() + 1.0).q;
        let closest = watch
            .ticks
            .iter()
            .map(|t| dist(&t.actual_q, &end))
            .fold(f64::INFINITY, f64::min);
        assert!(
            closest < 0.01,
            "{primitive:?}: closest to the planned end {closest} rad"
        );
        // And it is back at the observation pose.
        std::thread::sleep(Duration::from_millis(300));
        watch.poll();
        let now = watch.ticks.last().unwrap();
        assert!(
            dist(&now.actual_q, &observation) < 2e-3,
            "{:?}",
            now.actual_q
        );
    }
    assert_eq!(sim.stat("violations"), 0);
    assert_eq!(sim.stat("protective_stops"), 0);
    assert!(ctl.interrupt(Duration::from_secs(10)), "{}", ctl.log_text());
    assert!(ctl.log_text().contains("fault None"), "{}", ctl.log_text());
}
