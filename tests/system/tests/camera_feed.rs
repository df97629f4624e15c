//! The simulator's wrist camera over iceoryx2, between real processes: `lava-sim serve` with
//! its bowl world publishes fixed-size frames that a subscriber in this process reads in place
//! from shared memory, and each frame's ground truth on the simulator-only truth service,
//! joined by sequence number.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::indexing_slicing
)]

use lava_msg::truth::PRIMITIVE_WIDE;
use lava_msg::SimTruth;
use lava_msg::{ports, service};
use lava_system_tests::controller::scratch;
use lava_system_tests::SimProcess;
use std::collections::HashMap;
use std::net::Ipv4Addr;
use std::time::{Duration, Instant};

/// What one received frame showed.
struct Seen {
    sequence: u64,
    capture_ns: u64,
    publish_ns: u64,
    received_ns: u64,
    truth: Option<SimTruth>,
    pixel_spread: f64,
    camera_z: f64,
}

#[test]
fn the_simulator_publishes_camera_frames_with_timestamps_and_ground_truth() {
    let dir = scratch("camera_feed");
    let world = dir.join("world.toml");
    std::fs::write(&world, "[food]\nkind = \"tofu\"\nchunks = 3\n").unwrap();
    let name = format!("lava-test/{}/camera", std::process::id());
    let truth_name = format!("lava-test/{}/truth", std::process::id());
    let w = world.to_str().unwrap();
    let node = ports::node().unwrap();
    let sub = ports::frame_subscriber(&node, &name).unwrap();
    let truth_sub = ports::subscriber::<SimTruth>(&node, &truth_name).unwrap();
    let _sim = SimProcess::start_with_world(
        Ipv4Addr::new(127, 0, 0, 150),
        &[
            "--world",
            w,
            "--camera-service",
            &name,
            "--truth-service",
            &truth_name,
            "--camera-hz",
            "5",
        ],
    );
    let mut seen = Vec::new();
    let mut truths: HashMap<u64, SimTruth> = HashMap::new();
    let deadline = Instant::now() + Duration::from_secs(60);
    while seen.len() < 3 && Instant::now() < deadline {
        while let Some(t) = truth_sub.receive().unwrap() {
            truths.insert(t.payload().header.sequence, *t.payload());
        }
        match sub.receive().unwrap() {
            Some(sample) => {
                let f = sample.payload();
                assert!(f.has_expected_size(), "{f:?}");
                let rgb = &f.rgb;
                let mean = rgb.iter().map(|&v| v as f64).sum::<f64>() / rgb.len() as f64;
                let var =
                    rgb.iter().map(|&v| (v as f64 - mean).powi(2)).sum::<f64>() / rgb.len() as f64;
                seen.push(Seen {
                    sequence: f.header.sequence,
                    capture_ns: f.header.capture_ns,
                    publish_ns: f.header.publish_ns,
                    received_ns: lava_msg::clock::now_ns(),
                    truth: None,
                    pixel_spread: var.sqrt(),
                    camera_z: f.camera_pose[11],
                });
            }
            None => std::thread::sleep(Duration::from_millis(10)),
        }
    }
    assert_eq!(seen.len(), 3, "fewer than 3 frames in 60 s on {name}");
    let until = Instant::now() + Duration::from_secs(5);
    while seen.iter().any(|s| !truths.contains_key(&s.sequence)) && Instant::now() < until {
        while let Some(t) = truth_sub.receive().unwrap() {
            truths.insert(t.payload().header.sequence, *t.payload());
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    for s in &mut seen {
        s.truth = truths.get(&s.sequence).copied();
    }
    assert_eq!(service::CAMERA_FRAME, "lava/camera/colour");
    for pair in seen.windows(2) {
        assert!(pair[1].sequence > pair[0].sequence);
        assert!(pair[1].capture_ns > pair[0].capture_ns);
    }
    for s in &seen {
        assert!(s.capture_ns <= s.publish_ns && s.publish_ns <= s.received_ns);
        let t = s.truth.expect("a truth message for every frame");
        assert_eq!(t.header.capture_ns, s.capture_ns, "truth names its frame");
        // Tofu is 5th in FoodKind::ALL (cereal, water, yogurt, jelly, tofu, ...): code 5.
        assert_eq!(t.food_kind, 5);
        assert_eq!(t.primitive, PRIMITIVE_WIDE);
        assert_eq!(t.chunk_count, 3);
        let visible = t.chunk_px.iter().filter(|px| **px > 0).count();
        assert!((1..=3).contains(&visible), "{visible} chunks seen");
        assert!(
            t.depth_h_m > 0.0 && t.depth_h_m < 0.06,
            "h = {}",
            t.depth_h_m
        );
        // Chunks rest in the bowl, near its configured centre.
        for c in &t.chunk_centre[..3] {
            let d = ((c[0] - t.bowl[0]).powi(2) + (c[1] - t.bowl[1]).powi(2)).sqrt();
            assert!(d < 0.06, "chunk {c:?} is {d} m from the bowl centre");
        }
        assert!(
            s.pixel_spread > 10.0,
            "a flat image: spread {}",
            s.pixel_spread
        );
        // The camera rides on the flange above the table.
        assert!(s.camera_z > 0.1, "camera at z = {}", s.camera_z);
    }
}
