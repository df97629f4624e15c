//! Whole loop ticks ([`LoopTick::tick`]) against the simulator in memory: a socket that does
//! not take a servo package is a counted stall and a controlled stop (never a wait); a
//! malformed package from the robot is reported as such; a closed connection is a lost link.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use common::{memory_link, Rig};
use lava_controller::link::RtdeClient;
use lava_controller::rt::loop_tick::{CommandSource, LoopTick};
use lava_controller::rt::tick::TickCore;
use lava_msg::{ControllerState, FaultCode, PrimitiveCommand};
use lava_sim::memory::{MemoryServer, MemoryStream};
use std::cell::RefCell;
use std::rc::Rc;

/// No vision: the executor holds, moves to the observation pose and waits.
struct Silence;
impl CommandSource for Silence {
    fn newest(&mut self) -> Option<PrimitiveCommand> {
        None
    }
}

struct Loop {
    server: Rc<RefCell<MemoryServer>>,
    link: RtdeClient<MemoryStream>,
    core: TickCore,
    tick: LoopTick,
    now: u64,
}

impl Loop {
    fn new() -> Loop {
        let cfg = lava_config::ControllerConfig::default();
        let (server, link) = memory_link(&cfg);
        let rig = Rig::with_config(cfg.clone());
        Loop {
            server,
            link,
            core: TickCore::new(rig.executor, rig.filter),
            tick: LoopTick::new(&cfg),
            now: common::T0_NS,
        }
    }

    fn step(&mut self) {
        self.server.borrow_mut().step().unwrap();
        self.now += 2_000_000;
        let t0 = std::time::Instant::now();
        self.tick.tick(
            &mut self.link,
            &mut self.core,
            &mut Silence,
            self.now,
            self.now,
        );
        assert!(
            t0.elapsed() < std::time::Duration::from_millis(50),
            "a tick waited"
        );
    }

    fn run_until_moving(&mut self) {
        for _ in 0..100 {
            self.step();
        }
        assert_eq!(
            self.core.executor.state(),
            ControllerState::MoveToObservation
        );
    }
}

#[test]
fn a_socket_that_does_not_take_the_package_is_a_counted_stall_and_a_controlled_stop() {
    let mut l = Loop::new();
    l.run_until_moving();
    l.server.borrow_mut().set_accept_limit(0, Some(0));
    l.step();
    assert_eq!(l.tick.send_stalls, 1);
    assert_eq!(l.link.send_stalls(), 1);
    assert!(
        l.core.filter.is_stopping(),
        "a stall starts a controlled stop"
    );
    assert_eq!(l.core.filter.fault(), FaultCode::SendStalled);
    // The socket drains again: the stop's ramp reaches the robot and the arm comes to rest
    // without the simulator seeing any target it cannot follow.
    l.server.borrow_mut().set_accept_limit(0, None);
    for _ in 0..2000 {
        l.step();
        if l.core.filter.is_faulted() {
            break;
        }
    }
    assert!(l.core.filter.is_faulted(), "the controlled stop ended");
    assert!(!l.tick.link_down());
    let robot = &l.server.borrow().shared.robot;
    assert_eq!(robot.counters().violations, 0);
    assert_eq!(robot.safety_mode(), 1);
}

#[test]
fn a_socket_stalled_for_the_watchdog_period_faults_the_filter() {
    let mut l = Loop::new();
    l.run_until_moving();
    l.server.borrow_mut().set_accept_limit(0, Some(0));
    let periods = lava_config::ControllerConfig::default()
        .servo
        .watchdog_periods;
    for _ in 0..periods {
        l.step();
    }
    assert_eq!(l.tick.send_stalls, u64::from(periods));
    assert!(l.core.filter.is_faulted());
    assert_eq!(l.core.filter.fault(), FaultCode::SendStalled);
}

#[test]
fn a_malformed_package_from_the_robot_is_reported_as_malformed_not_as_a_lost_link() {
    let mut l = Loop::new();
    l.run_until_moving();
    l.server.borrow_mut().inject(0, &[0x00, 0x04, 0x01, 0xff]);
    l.step();
    assert_eq!(l.core.filter.fault(), FaultCode::MalformedPackage);
    assert!(
        l.tick.link_down(),
        "no more I/O on a link that sent garbage"
    );
}

#[test]
fn a_connection_the_robot_closed_is_a_lost_link() {
    let mut l = Loop::new();
    l.run_until_moving();
    l.server.borrow_mut().disconnect(0);
    l.step();
    assert_eq!(l.core.filter.fault(), FaultCode::ConnectionLost);
    assert!(l.tick.link_down());
}
