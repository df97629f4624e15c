//! The vision coprocessor end to end, with real processes: `lava-sim serve` (bowl world with
//! tofu chunks, camera frames and ground truth over iceoryx2), `lava-controller run` (RTDE to
//! the simulator) and `lava-vision run`. Vision publishes commands; each must come from a frame
//! captured after the arm settled at the observation pose, each must be executed to
//! completion, and each primitive and target must agree with what the policy decides on the
//! simulator's ground truth for that same frame.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::indexing_slicing
)]

use glam::Vec2;
use lava_config::WorkcellConfig;
use lava_msg::truth::REGION_BOWL;
use lava_msg::{ControllerState, ControllerStatus, SimTruth};
use lava_system_tests::controller::{scratch, ControllerProcess, Watch};
use lava_system_tests::vision::{TruthWatch, VisionProcess};
use lava_system_tests::SimProcess;
use lava_vision::policy::{
    decide_wide, scene_from_positions, Action, BowlEstimate, BowlGeometry, KnownChunk,
    PolicyParams, SceneParams,
};
use std::net::Ipv4Addr;
use std::time::{Duration, Instant};

const SETTLE_NS: u64 = 250_000_000;

/// The policy's decision on the ground truth of a frame: (primitive, target centroid).
fn truth_decision(t: &SimTruth) -> (String, Option<Vec2>) {
    let wc = WorkcellConfig::default();
    let cfg = lava_config::vision::PolicyParams::default();
    let geometry = BowlGeometry::from_workcell(&wc);
    let bowl = BowlEstimate {
        centre: Vec2::new(t.bowl[0] as f32, t.bowl[1] as f32),
        z: t.bowl[2] as f32,
        yaw: t.bowl[3] as f32,
        rim_radius: geometry.rim_radius + geometry.wall,
        inliers: 0,
    };
    let chunks: Vec<KnownChunk> = (0..t.listed())
        .filter(|&i| t.chunk_region[i] == REGION_BOWL)
        .map(|i| KnownChunk {
            centre: Vec2::new(t.chunk_centre[i][0] as f32, t.chunk_centre[i][1] as f32),
            area_px: t.chunk_px[i] as f32,
        })
        .collect();
    let scene = scene_from_positions(
        bowl,
        &chunks,
        0.025,
        &geometry,
        &SceneParams::from_config(&cfg),
    );
    let d = decide_wide(&scene, &geometry, &PolicyParams::from_config(&cfg));
    (d.action.name().to_owned(), d.target.map(|f| f.centroid))
}

/// The WaitCommand episode `capture_ns` falls in, if the arm had settled and was still then.
fn settled_at(history: &[ControllerStatus], capture_ns: u64) -> Result<(), String> {
    let before = history
        .iter()
        .rev()
        .find(|s| s.header.capture_ns <= capture_ns)
        .ok_or("no status before the frame")?;
    if before.state != ControllerState::WaitCommand as u32
        && before.state != ControllerState::Done as u32
    {
        return Err(format!("frame taken in state {}", before.state));
    }
    if capture_ns < before.state_since_ns + SETTLE_NS {
        return Err(format!(
            "frame taken {} ms after the arm reached the observation pose",
            (capture_ns - before.state_since_ns) / 1_000_000
        ));
    }
    let near: Vec<&ControllerStatus> = history
        .iter()
        .filter(|s| s.header.capture_ns.abs_diff(capture_ns) < 100_000_000)
        .collect();
    for s in &near {
        for (a, b) in s.actual_q.iter().zip(&before.actual_q) {
            if (a - b).abs() > 2e-3 {
                return Err(format!("the arm moved around the frame: {a} vs {b}"));
            }
        }
    }
    Ok(())
}

#[test]
fn vision_decides_from_settled_frames_and_agrees_with_the_truth() {
    let prefix = format!("lava-test-{}-vision", std::process::id());
    let dir = scratch(&prefix);
    let world = dir.join("world.toml");
    std::fs::write(&world, "[food]\nkind = \"tofu\"\nchunks = 3\nseed = 11\n").unwrap();
    let camera = format!("{prefix}/camera");
    let truth_service = format!("{prefix}/truth");
    let host = Ipv4Addr::new(127, 0, 0, 161);
    let mut truths = TruthWatch::new(&truth_service);
    let _sim = SimProcess::start_with_world(
        host,
        &[
            "--world",
            world.to_str().unwrap(),
            "--camera-service",
            &camera,
            "--truth-service",
            &truth_service,
        ],
    );
    let mut watch = Watch::new(&prefix);
    let _controller = ControllerProcess::start(host, &prefix, "");
    let overlays = dir.join("overlays");
    let mut vision = VisionProcess::start(
        &dir,
        &[
            "--camera-service",
            &camera,
            "--service-prefix",
            &prefix,
            "--overlays",
            overlays.to_str().unwrap(),
            "--seconds",
            "400",
        ],
    );
    // Three commands executed to completion (or the bowl done after fewer).
    let deadline = Instant::now() + Duration::from_secs(420);
    loop {
        watch.poll();
        truths.poll();
        let decisions = vision.decisions();
        let finished = watch.last.map_or(0, |s| s.last_finished);
        let done = decisions
            .iter()
            .any(|d| d["primitive"] == "bowl_done" && d["sequence"].as_u64() <= Some(finished));
        if (decisions.len() >= 3 && finished >= decisions[2]["sequence"].as_u64().unwrap())
            || done
            || !vision.running()
            || Instant::now() > deadline
        {
            break;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    let decisions = vision.decisions();
    assert!(
        decisions.len() >= 3,
        "{} decisions; vision log:\n{}",
        decisions.len(),
        vision.log_text()
    );
    let last = watch.last.expect("controller status");
    for d in &decisions[..3] {
        let seq = d["sequence"].as_u64().unwrap();
        let capture = d["capture_ns"].as_u64().unwrap();
        // Executed to completion, never refused.
        assert!(
            last.last_finished >= seq,
            "command {seq} not finished: {last:?}"
        );
        assert_ne!(last.last_refused, seq, "command {seq} refused");
        settled_at(&watch.history, capture).unwrap_or_else(|e| panic!("command {seq}: {e}"));
        // Agreement with the policy on the truth of the same frame.
        let t = truths
            .by_capture
            .get(&capture)
            .unwrap_or_else(|| panic!("no truth for the frame of command {seq}"));
        let (primitive, target) = truth_decision(t);
        assert_eq!(d["primitive"], primitive.as_str(), "command {seq}: {d}");
        if let Some(want) = target {
            let c = &d["target"]["centroid"];
            let got = Vec2::new(c[0].as_f64().unwrap() as f32, c[1].as_f64().unwrap() as f32);
            assert!(
                got.distance(want) < 0.012,
                "command {seq}: target {got} vs the truth's {want}: {d}"
            );
        }
        // The bowl vision saw is where the simulator has it.
        let b = &d["bowl"];
        let off = Vec2::new(
            (b[0].as_f64().unwrap() - t.bowl[0]) as f32,
            (b[1].as_f64().unwrap() - t.bowl[1]) as f32,
        );
        assert!(off.length() < 0.005, "bowl off by {off}");
    }
    let pictures = std::fs::read_dir(&overlays).unwrap().count();
    assert!(pictures >= 3, "{pictures} overlays");
    let _ = Action::BowlDone;
}
