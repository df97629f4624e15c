//! The wall-clock driver of the simulation: steps the robot once per period at absolute
//! deadlines and wakes the connections that stream state.

use crate::shared_robot::SharedRobot;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Condvar, Mutex};
use std::time::{Duration, Instant};

/// The tick counter the connections wait on.
#[derive(Debug, Default)]
pub struct TickSignal {
    tick: Mutex<u64>,
    changed: Condvar,
}

impl TickSignal {
    /// Publishes a new tick.
    pub fn publish(&self, tick: u64) {
        if let Ok(mut t) = self.tick.lock() {
            *t = tick;
        }
        self.changed.notify_all();
    }

    /// Waits until the tick passes `seen` or `timeout` elapses; returns the newest tick.
    pub fn wait_past(&self, seen: u64, timeout: Duration) -> u64 {
        let Ok(guard) = self.tick.lock() else {
            return seen;
        };
        match self
            .changed
            .wait_timeout_while(guard, timeout, |t| *t <= seen)
        {
            Ok((t, _)) => *t,
            Err(_) => seen,
        }
    }
}

/// Runs the simulation until `stop` is set. Late periods are not made up: the clock skips to
/// the next deadline in the future, as a real controller's would not, but a simulator must
/// not step twice in a row to catch up.
pub fn run(
    shared: Arc<Mutex<SharedRobot>>,
    signal: Arc<TickSignal>,
    period: Duration,
    stop: Arc<AtomicBool>,
) {
    let mut next = Instant::now() + period;
    while !stop.load(Ordering::Relaxed) {
        let now = Instant::now();
        if next > now {
            std::thread::sleep(next - now);
        }
        let tick = match shared.lock() {
            Ok(mut w) => {
                w.robot.step();
                w.robot.tick()
            }
            Err(_) => return,
        };
        signal.publish(tick);
        next += period;
        let now = Instant::now();
        if next + period < now {
            next = now + period;
        }
    }
}
