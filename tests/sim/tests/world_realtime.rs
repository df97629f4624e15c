//! The bowl world in real time beside the RTDE server: the physics thread follows the
//! server's arm and keeps stepping while the server runs.

use lava_config::{FoodKind, SimConfig, WorldConfig};
use lava_sim::scene::{BowlWorld, RealtimeScene};
use lava_sim::Server;
use std::net::Ipv4Addr;
use std::sync::atomic::Ordering;
use std::time::Duration;

/// A server on 127.0.0.`last` and a two-chunk tofu world stepping in real time beside it.
fn start(last: u8) -> (Server, RealtimeScene) {
    let cfg = SimConfig {
        bind: Ipv4Addr::new(127, 0, 0, last),
        ..SimConfig::default()
    };
    let server = Server::start(cfg).unwrap();
    let mut wcfg = WorldConfig::default();
    wcfg.food.kind = FoodKind::Tofu;
    wcfg.food.chunks = 2;
    let rt = RealtimeScene::spawn(server.robot.clone(), BowlWorld::new(&wcfg).unwrap()).unwrap();
    (server, rt)
}

#[test]
fn the_physics_thread_steps_beside_the_server_and_poses_the_spoon_from_its_arm() {
    let (server, mut rt) = start(171);
    // Wait (without a deadline on speed) until the thread has stepped a little.
    for _ in 0..500 {
        if rt.stats.steps.load(Ordering::Relaxed) >= 20 {
            break;
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    rt.stop();
    let steps = rt.stats.steps.load(Ordering::Relaxed);
    assert!(steps >= 20, "the physics thread took {steps} steps");
    let q = server.robot.lock().unwrap().robot.arm().q();
    let w = rt.world.lock().unwrap();
    assert_eq!(w.steps(), steps);
    let want = w.tip_pose(&q);
    let err = (want.translation.vector - w.spoon().pose.translation.vector).norm();
    assert!(err < 1e-9, "the spoon is not at the server arm's tip");
    assert_eq!(w.tally().chunks_broken, 0);
    drop(w);
    server.shutdown();
}

#[test]
fn a_physics_thread_held_up_steps_every_robot_tick_it_missed_when_it_wakes() {
    let (server, mut rt) = start(172);
    let tick = || server.robot.lock().unwrap().robot.tick();
    // Hold the world (as a slow render or a stalled host would) for about 150 robot ticks.
    let (steps_before, ticks_before) = {
        let w = rt.world.lock().unwrap();
        let before = (w.steps(), tick());
        std::thread::sleep(Duration::from_millis(300));
        before
    };
    std::thread::sleep(Duration::from_millis(200));
    let (steps_after, ticks_after) = {
        let w = rt.world.lock().unwrap();
        (w.steps(), tick())
    };
    rt.stop();
    let (stepped, ticked) = (steps_after - steps_before, ticks_after - ticks_before);
    assert!(ticked >= 100, "the robot ticked {ticked} times");
    assert!(
        stepped + 3 >= ticked && stepped <= ticked,
        "the world stepped {stepped} times while the robot ticked {ticked} times"
    );
    assert_eq!(rt.stats.dropped.load(Ordering::Relaxed), 0);
    server.shutdown();
}
