//! The whole decision, stage by stage, as `lava-vision run` makes it: a rendered frame is
//! published into iceoryx2 shared memory (the camera's side, not timed), then timed: receive
//! (the newest sample, borrowed in place), prepare (frame checks), ScoopNet, TargetNet or
//! DepthNet (each: preprocess, run, decode), the policy (scene and decision) and publish (the
//! command over iceoryx2). Wide decisions on tofu and fruit bowls, deep ones on cereal and
//! water (one bowl per set, as in a meal: deep decisions reuse the bowl found by TargetNet and
//! refresh it every few decisions), one intra-op thread. Ratios are against the networks' own share of the same run
//! (whole / networks: what the pipeline around them costs). Writes
//! `$LAVA_BENCH_DIR/decision.json`.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::indexing_slicing)]

use lava_config::{FoodKind, VisionConfig, WorkcellConfig, WorldConfig};
use lava_msg::PrimitiveCommand;
use lava_sim::camera::randomise::Randomisation;
use lava_sim::camera::{CameraModel, Frame};
use lava_sim::scene::BowlWorld;
use lava_vision::nets::Networks;
use lava_vision::pipeline::Pipeline;
use lava_vision::runtime::Runtime;
use lava_vision::source::shm::ShmSource;
use lava_vision::source::FrameSource;
use std::time::Instant;

const ROUNDS: usize = 6;

fn frames(
    kind: FoodKind,
    depth: f64,
    chunks: usize,
    seeds: std::ops::Range<u64>,
) -> Vec<(Frame, CameraModel)> {
    let wc = WorkcellConfig::default();
    let flange = lava_kinematics::forward(&wc.observation_q);
    seeds
        .map(|seed| {
            let mut cfg = WorldConfig::default();
            cfg.food.kind = kind;
            cfg.food.depth = depth;
            cfg.food.chunks = chunks;
            cfg.food.seed = seed;
            let mut w = BowlWorld::new(&cfg).unwrap();
            w.settle(300);
            let model = CameraModel::new(&cfg.camera);
            let look = Randomisation::draw(&cfg.camera, seed + 77);
            (Frame::capture(&w, &model, &flange, &look), model)
        })
        .collect()
}

fn pct(v: &mut [f64], q: f64) -> f64 {
    v.sort_by(f64::total_cmp);
    v[((v.len() - 1) as f64 * q).round() as usize]
}

const STAGES: [&str; 8] = [
    "receive",
    "prepare",
    "scoopnet",
    "targetnet",
    "depthnet",
    "policy",
    "publish",
    "whole",
];

fn main() {
    let prefix = format!("lava-bench-{}", std::process::id());
    let camera_service = format!("{prefix}/camera");
    let command_service = format!("{prefix}/command");
    let node = lava_msg::ports::node().unwrap();
    let frame_pub = lava_msg::ports::frame_publisher(&node, &camera_service).unwrap();
    let mut source = ShmSource::open(&camera_service).unwrap();
    let cmd_pub = lava_msg::ports::publisher::<PrimitiveCommand>(&node, &command_service).unwrap();
    let cmd_sub = lava_msg::ports::subscriber::<PrimitiveCommand>(&node, &command_service).unwrap();
    let rt = Runtime::init(None).unwrap();
    let nets = Networks::load(&rt, &lava_vision::default_models_dir(), 1).unwrap();
    let wc = WorkcellConfig::default();
    let mut pipe = Pipeline::new(nets, &wc, &VisionConfig::default().policy);
    let sets = [
        (
            "wide",
            [
                frames(FoodKind::Tofu, 0.0, 4, 1..5),
                frames(FoodKind::Fruit, 0.0, 4, 5..9),
            ]
            .concat(),
        ),
        (
            "deep",
            [
                frames(FoodKind::Cereal, 0.04, 0, 9..13),
                frames(FoodKind::Water, 0.04, 0, 13..17),
            ]
            .concat(),
        ),
    ];
    let mut rows = Vec::new();
    println!(
        "{:<6} {:<10} {:>9} {:>9}",
        "kind", "stage", "p50 ms", "p95 ms"
    );
    for (kind, set) in &sets {
        let mut t: Vec<Vec<f64>> = vec![Vec::new(); STAGES.len()];
        let mut nets_ms = Vec::new();
        let mut seq = 0u64;
        // One bowl per set, as in a meal: deep decisions reuse the bowl TargetNet found and
        // refresh it every `bowl_refresh_deep` decisions (those show in p95).
        pipe.new_bowl();
        for round in 0..=ROUNDS {
            for (frame, model) in set {
                seq += 1;
                lava_sim::camera::feed::publish_frame(&frame_pub, frame, model, seq, seq).unwrap();
                let t0 = Instant::now();
                let got = source.poll().unwrap().expect("a frame");
                let receive = t0.elapsed().as_secs_f64() * 1e3;
                let view = got.view(got.intrinsics().unwrap(), got.camera_pose().unwrap());
                let o = pipe.decide(&view).unwrap();
                let t1 = Instant::now();
                let mut cmd = o.command(seq, view.capture_ns);
                cmd.header.publish_ns = 1;
                cmd_pub.send_copy(cmd).unwrap();
                let publish = t1.elapsed().as_secs_f64() * 1e3;
                let whole = t0.elapsed().as_secs_f64() * 1e3;
                while let Ok(Some(_)) = cmd_sub.receive() {}
                drop(got);
                if round == 0 {
                    continue; // warm-up
                }
                let s = &o.times;
                for (i, v) in [
                    receive,
                    s.prepare_ms,
                    s.scoopnet_ms,
                    s.targetnet_ms,
                    s.depthnet_ms,
                    s.policy_ms,
                    publish,
                    whole,
                ]
                .into_iter()
                .enumerate()
                {
                    t[i].push(v);
                }
                nets_ms.push(s.scoopnet_ms + s.targetnet_ms + s.depthnet_ms);
            }
        }
        let nets_p50 = pct(&mut nets_ms, 0.5);
        for (i, name) in STAGES.iter().enumerate() {
            let (p50, p95) = (pct(&mut t[i], 0.5), pct(&mut t[i], 0.95));
            println!("{kind:<6} {name:<10} {p50:>9.3} {p95:>9.3}");
            let ratio = (*name == "whole").then(|| p50 / nets_p50.max(1e-9));
            rows.push(serde_json::json!({"bench": "decision", "metric": format!("{kind} decision {name} p50"), "value": p50, "unit": "ms", "ratio": ratio}));
            rows.push(serde_json::json!({"bench": "decision", "metric": format!("{kind} decision {name} p95"), "value": p95, "unit": "ms", "ratio": null}));
        }
    }
    let dir = std::env::var("LAVA_BENCH_DIR").map_or_else(
        |_| std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../out/bench"),
        std::path::PathBuf::from,
    );
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(
        dir.join("decision.json"),
        serde_json::to_string_pretty(&rows).unwrap(),
    )
    .unwrap();
}
