//! Sampling a planned trajectory allocates nothing (counting global allocator).

mod common;

use lava_bc::generator::HOME_JOINTS;
use lava_bc::{Planner, PlannerConfig, Primitive};
use lava_testkit::{allocations, CountingAllocator};
use std::hint::black_box;

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

#[test]
fn sampling_a_planned_trajectory_allocates_nothing() {
    let planner = Planner::new(common::small_library(3, 5), PlannerConfig::default()).unwrap();
    let mut buf = planner.new_buffer();
    planner
        .plan_into(
            &Primitive::WallGuidedScoop {
                delta: 0.02,
                gamma: 2.0,
            },
            &HOME_JOINTS,
            &mut buf,
        )
        .unwrap();
    let duration = buf.duration();
    // The counter itself works.
    let before = allocations();
    black_box(vec![1u8; 16]);
    assert!(
        allocations() > before,
        "counting allocator is not installed"
    );

    let before = allocations();
    let mut checksum = 0.0;
    for k in 0..=20_000 {
        // 500 Hz over the trajectory, plus before/after the ends.
        let t = -0.1 + (duration + 0.2) * k as f64 / 20_000.0;
        let s = buf.sample(black_box(t));
        checksum += s.q[0] + s.qd[1] + s.qdd[2];
    }
    let after = allocations();
    black_box(checksum);
    assert_eq!(after - before, 0, "sample() allocated");

    // Re-planning into the same buffer does not grow it either.
    let capacity = buf.capacity();
    planner
        .plan_into(
            &Primitive::DirectScoop { depth: 0.03 },
            &HOME_JOINTS,
            &mut buf,
        )
        .unwrap();
    assert_eq!(buf.capacity(), capacity);
}
