//! `cargo bench -p lava-sim --bench world`: the bowl world's figures.
//!
//! * physics real-time factor (simulated s per wall s, one core) of the heaviest scene
//!   (water at the paper's deepest 5.5 cm: the most bodies) and of soup with tofu, over a
//!   scripted direct scoop;
//! * render time per 640x480 frame (cereal at 4 cm, randomised appearance);
//! * dataset images per second (ScoopNet, every food kind; each image includes building and
//!   settling its scene).
//!
//! Writes `$LAVA_BENCH_DIR/world.json` (default `<workspace>/out/bench/world.json`).

use lava_config::{FoodKind, WorldConfig};
use lava_sim::camera::{CameraModel, Frame, Randomisation};
use lava_sim::dataset::{write_dataset, Task};
use lava_sim::scene::{BowlWorld, TipScript};
use lava_testkit::bench::{percentile, write_report, Measurement};
use nalgebra::Point3;
use std::time::Instant;

fn scene(kind: FoodKind, depth: f64, chunks: usize) -> BowlWorld {
    let mut cfg = WorldConfig::default();
    cfg.food.kind = kind;
    cfg.food.depth = depth;
    cfg.food.chunks = chunks;
    match BowlWorld::new(&cfg) {
        Ok(w) => w,
        Err(e) => panic!("cannot build the bench scene: {e}"),
    }
}

fn real_time_factor(kind: FoodKind, depth: f64, chunks: usize) -> (f64, usize) {
    let mut w = scene(kind, depth, chunks);
    let bodies = w.food().len();
    w.settle(25);
    // Half a second of a direct scoop (the spoon entering the food).
    let script = TipScript::direct_scoop(depth, 0.02, w.config().bowl.depth, 0.0);
    let bowl = w.bowl().pose;
    w.teleport_tip(bowl * script.at(0.0));
    let t0 = w.time();
    let started = Instant::now();
    for i in 1..=250 {
        w.set_tip_pose(bowl * script.at(i as f64 * 0.002));
        w.step();
    }
    let wall = started.elapsed().as_secs_f64();
    ((w.time() - t0) / wall, bodies)
}

/// `world probe`: milliseconds per physics step of a few scenes, quickly.
fn probe() {
    for (kind, depth) in [
        (FoodKind::Water, 0.02),
        (FoodKind::Water, 0.04),
        (FoodKind::Water, 0.055),
    ] {
        let mut w = scene(kind, depth, 0);
        let t = Instant::now();
        w.settle(50);
        let ms = t.elapsed().as_secs_f64() * 1e3 / 50.0;
        println!(
            "probe {} {depth}: {} bodies, {ms:.2} ms/step",
            kind.name(),
            w.food().len()
        );
    }
}

fn main() {
    if std::env::args().any(|a| a == "probe") {
        probe();
        return;
    }
    let mut out = Vec::new();
    let (rtf, bodies) = real_time_factor(FoodKind::Water, 0.055, 0);
    println!("physics: water 5.5 cm ({bodies} bodies): real-time factor x{rtf:.2}");
    out.push(
        Measurement::new(
            "physics: real-time factor, water 5.5 cm (heaviest)",
            rtf,
            "x",
        )
        .against(1.0)
        .note(format!("{bodies} bodies, 2 ms step, one core; target > 1")),
    );
    let (rtf, bodies) = real_time_factor(FoodKind::SoupTofu, 0.055, 5);
    println!("physics: soup with 5 tofu 5.5 cm ({bodies} bodies): real-time factor x{rtf:.2}");
    out.push(
        Measurement::new("physics: real-time factor, soup+5 tofu 5.5 cm", rtf, "x")
            .against(1.0)
            .note(format!("{bodies} bodies")),
    );

    // Real time beside the RTDE server: the physics thread's pace with the heaviest scene.
    let sim = lava_config::SimConfig {
        bind: std::net::Ipv4Addr::new(127, 0, 0, 172),
        ..lava_config::SimConfig::default()
    };
    if let Ok(server) = lava_sim::Server::start(sim) {
        let world = scene(FoodKind::Water, 0.055, 0);
        if let Ok(mut rt) = lava_sim::scene::RealtimeScene::spawn(server.robot.clone(), world) {
            let t = Instant::now();
            std::thread::sleep(std::time::Duration::from_secs(3));
            rt.stop();
            let secs = t.elapsed().as_secs_f64();
            use std::sync::atomic::Ordering::Relaxed;
            let rate = rt.stats.steps.load(Relaxed) as f64 / secs;
            let max_ms = rt.stats.max_step_ns.load(Relaxed) as f64 / 1e6;
            let robot_ticks = server.robot.lock().map(|w| w.robot.tick()).unwrap_or(0);
            let tick_rate = robot_ticks as f64 / secs;
            println!(
                "real time: physics {rate:.0} steps/s (max step {max_ms:.2} ms), RTDE ticker {tick_rate:.0} ticks/s"
            );
            out.push(
                Measurement::new("real time: physics steps/s beside the server", rate, "1/s")
                    .against(500.0)
                    .note("water 5.5 cm; own thread, 500 wanted"),
            );
            out.push(
                Measurement::new(
                    "real time: RTDE ticker ticks/s with physics",
                    tick_rate,
                    "1/s",
                )
                .against(500.0),
            );
        }
        server.shutdown();
    }

    let mut w = scene(FoodKind::Cereal, 0.04, 0);
    w.settle(100);
    let cfg = w.config().camera.clone();
    let cam = CameraModel::new(&cfg);
    let [x, y, z, _] = w.config().bowl.pose;
    let flange = cam.flange_looking_down(&Point3::new(x, y, z), 0.32, 0.0);
    let mut ms: Vec<f64> = (0..30)
        .map(|i| {
            let look = Randomisation::draw(&cfg, i);
            let t = Instant::now();
            let f = Frame::capture(&w, &cam, &flange, &look);
            std::hint::black_box(&f);
            t.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    let p50 = percentile(&mut ms, 50.0);
    let p99 = percentile(&mut ms, 99.0);
    println!("render: 640x480 frame p50 {p50:.2} ms, p99 {p99:.2} ms");
    out.push(
        Measurement::new("render: 640x480 frame, p50", p50, "ms").note("cereal 4 cm, randomised"),
    );
    out.push(Measurement::new("render: 640x480 frame, p99", p99, "ms"));

    let dir = std::env::temp_dir().join(format!("lava-sim-bench-{}", std::process::id()));
    let n = 12;
    let t = Instant::now();
    if let Err(e) = write_dataset(&WorldConfig::default(), Task::ScoopNet, n, 1, &dir, false) {
        panic!("dataset: {e}");
    }
    let per_s = n as f64 / t.elapsed().as_secs_f64();
    let _ = std::fs::remove_dir_all(&dir);
    println!("dataset: scoopnet {per_s:.2} images/s");
    out.push(
        Measurement::new("dataset: scoopnet images per second", per_s, "img/s")
            .note("build + settle 0.2 s + render + PNG per image"),
    );
    match write_report("world", &out) {
        Ok(p) => println!("wrote {}", p.display()),
        Err(e) => eprintln!("cannot write the report: {e}"),
    }
}
