//! The two clocks of the bowl world.
//!
//! Owns [`SceneDriver`] (virtual clock: one robot tick, then the physics steps that bring the
//! world up to the robot's time, spoon posed from the arm's joints before each) and
//! [`RealtimeScene`] (a physics thread beside the RTDE server, stepping the world once per
//! robot tick, the ticks it woke too late for caught up on waking). Invariants: the world's
//! time never runs ahead of the robot's; in real time the physics thread holds the server's lock
//! only to copy the joints (a few hundred nanoseconds), never while stepping, so the 500 Hz
//! RTDE stream is not slowed by physics.

use crate::scene::bowl_world::BowlWorld;
use crate::scene::error::SceneError;
use crate::shared_robot::SharedRobot;
use crate::Robot;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// The robot and the bowl world on one virtual clock.
#[derive(Debug)]
pub struct SceneDriver {
    /// The simulated controller.
    pub robot: Robot,
    /// The bowl world.
    pub world: BowlWorld,
}

impl SceneDriver {
    /// Both, with the spoon put at the arm's current tip pose.
    pub fn new(robot: Robot, mut world: BowlWorld) -> SceneDriver {
        let tip = world.tip_pose(&robot.arm().q());
        world.teleport_tip(tip);
        SceneDriver { robot, world }
    }

    /// One robot period, then the physics steps that catch the world up with the robot.
    pub fn step(&mut self) {
        self.robot.step();
        let q = self.robot.arm().q();
        while self.world.time() + 1e-9 < self.robot.time() {
            self.world.set_joints(&q);
            self.world.step();
        }
    }
}

/// Counters of the real-time physics thread.
#[derive(Debug, Default)]
pub struct RealtimeStats {
    /// Physics steps taken.
    pub steps: AtomicU64,
    /// Wake-ups that found the world more than [`MAX_CATCH_UP`] steps behind the robot and
    /// skipped it ahead.
    pub dropped: AtomicU64,
    /// Longest wake-up's stepping (one step, or a catch-up of several), ns.
    pub max_step_ns: AtomicU64,
}

/// The bowl world stepped in real time beside a running [`crate::Server`].
#[derive(Debug)]
pub struct RealtimeScene {
    /// The world (lock it to read measurements or render).
    pub world: Arc<Mutex<BowlWorld>>,
    /// Counters.
    pub stats: Arc<RealtimeStats>,
    stop: Arc<AtomicBool>,
    thread: Option<JoinHandle<()>>,
}

impl RealtimeScene {
    /// Starts the physics thread on the server's shared state.
    pub fn spawn(
        server: Arc<Mutex<SharedRobot>>,
        world: BowlWorld,
    ) -> Result<RealtimeScene, SceneError> {
        let dt = Duration::from_secs_f64(world.config().dt);
        let world = Arc::new(Mutex::new(world));
        let stats = Arc::new(RealtimeStats::default());
        let stop = Arc::new(AtomicBool::new(false));
        let q0 = server
            .lock()
            .map_err(|_| SceneError::Poisoned)?
            .robot
            .arm()
            .q();
        {
            let mut w = world.lock().map_err(|_| SceneError::Poisoned)?;
            let tip = w.tip_pose(&q0);
            w.teleport_tip(tip);
        }
        let (w, s, st) = (world.clone(), stats.clone(), stop.clone());
        let thread = std::thread::Builder::new()
            .name("lava-sim-physics".to_owned())
            .spawn(move || run(server, w, s, st, dt))
            .map_err(|_| SceneError::Poisoned)?;
        Ok(RealtimeScene {
            world,
            stats,
            stop,
            thread: Some(thread),
        })
    }

    /// Stops the physics thread.
    pub fn stop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

impl Drop for RealtimeScene {
    fn drop(&mut self) {
        self.stop();
    }
}

/// The most physics steps one wake-up takes to catch the world up with the robot (the world's
/// lock is held throughout, so a render waits for the catch-up); further behind than this
/// (the host stalled for longer), the world skips ahead and counts a drop.
const MAX_CATCH_UP: u64 = 250;

/// The robot's tick and joints, copied under the server's lock.
fn robot_sample(server: &Mutex<SharedRobot>) -> Option<(u64, [f64; 6])> {
    let s = server.lock().ok()?;
    Some((s.robot.tick(), s.robot.arm().q()))
}

/// The joints a fraction `a` (0..=1) of the way from `from` to `to`.
fn lerp(from: &[f64; 6], to: &[f64; 6], a: f64) -> [f64; 6] {
    std::array::from_fn(|i| from[i] + (to[i] - from[i]) * a)
}

/// Steps the world once per robot tick (world dt = robot period), so that the physics sees
/// the spoon move as it does on the virtual clock even when this thread wakes late: the
/// ticks it missed are stepped on waking, the spoon posed from the joints interpolated
/// between the two samples around each. Without this, a loaded host (seen: 2 cores running
/// the three processes) made the spoon jump several periods at a time into the food and
/// broke chunks the same scoop lifts whole on the virtual clock.
fn run(
    server: Arc<Mutex<SharedRobot>>,
    world: Arc<Mutex<BowlWorld>>,
    stats: Arc<RealtimeStats>,
    stop: Arc<AtomicBool>,
    dt: Duration,
) {
    let Some((mut tick_before, mut q_before)) = robot_sample(&server) else {
        return;
    };
    // World step n happens at robot tick n + offset.
    let mut offset = match world.lock() {
        Ok(w) => tick_before.saturating_sub(w.steps()),
        Err(_) => return,
    };
    let mut next = Instant::now() + dt;
    while !stop.load(Ordering::Relaxed) {
        let now = Instant::now();
        if next > now {
            std::thread::sleep(next - now);
        }
        let Some((tick, q)) = robot_sample(&server) else {
            return;
        };
        let started = Instant::now();
        let Ok(mut w) = world.lock() else {
            return;
        };
        let mut taken = 0;
        let span = tick.saturating_sub(tick_before);
        while w.steps() + offset < tick && taken < MAX_CATCH_UP {
            let at = w.steps() + offset + 1;
            let a = if span == 0 {
                1.0
            } else {
                (at.saturating_sub(tick_before) as f64 / span as f64).min(1.0)
            };
            w.set_joints(&lerp(&q_before, &q, a));
            w.step();
            taken += 1;
        }
        if w.steps() + offset < tick {
            stats.dropped.fetch_add(1, Ordering::Relaxed);
            offset = tick - w.steps();
        }
        drop(w);
        let took = started.elapsed().as_nanos() as u64;
        stats.steps.fetch_add(taken, Ordering::Relaxed);
        stats.max_step_ns.fetch_max(took, Ordering::Relaxed);
        (tick_before, q_before) = (tick, q);
        next += dt;
        let now = Instant::now();
        if next + dt < now {
            next = now + dt;
        }
    }
}
