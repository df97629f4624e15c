//! The two clocks of the bowl world.
//!
//! Owns [`SceneDriver`] (virtual clock: one robot tick, then the physics steps that bring the
//! world up to the robot's time, spoon posed from the arm's joints before each) and
//! [`RealtimeScene`] (a physics thread beside the RTDE server). Invariants: the world's time
//! never runs ahead of the robot's; in real time the physics thread holds the server's lock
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
    /// Periods in which the thread could not keep up and dropped steps.
    pub dropped: AtomicU64,
    /// Longest physics step, ns.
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

fn run(
    server: Arc<Mutex<SharedRobot>>,
    world: Arc<Mutex<BowlWorld>>,
    stats: Arc<RealtimeStats>,
    stop: Arc<AtomicBool>,
    dt: Duration,
) {
    let mut next = Instant::now() + dt;
    while !stop.load(Ordering::Relaxed) {
        let now = Instant::now();
        if next > now {
            std::thread::sleep(next - now);
        }
        // Copy the joints under the server's lock, then release it before stepping.
        let q = match server.lock() {
            Ok(s) => s.robot.arm().q(),
            Err(_) => return,
        };
        let started = Instant::now();
        match world.lock() {
            Ok(mut w) => {
                w.set_joints(&q);
                w.step();
            }
            Err(_) => return,
        }
        let took = started.elapsed().as_nanos() as u64;
        stats.steps.fetch_add(1, Ordering::Relaxed);
        stats.max_step_ns.fetch_max(took, Ordering::Relaxed);
        next += dt;
        let now = Instant::now();
        if next + dt < now {
            stats.dropped.fetch_add(1, Ordering::Relaxed);
            next = now + dt;
        }
    }
}
