//! The simulator's wrist camera over iceoryx2, between real processes: `lava-sim serve` with
//! its bowl world publishes fixed-size frames that a subscriber in this process reads in place
//! from shared memory.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::indexing_slicing
)]

use lava_msg::frame::PRIMITIVE_WIDE;
use lava_msg::{ports, service};
use lava_system_tests::controller::scratch;
use lava_system_tests::SimProcess;
use std::net::Ipv4Addr;
use std::time::{Duration, Instant};

/// What one received frame showed.
struct Seen {
    sequence: u64,
    capture_ns: u64,
    publish_ns: u64,
    received_ns: u64,
    food_kind: u32,
    primitive: u32,
    chunks: u32,
    depth_h: f64,
    pixel_spread: f64,
    camera_z: f64,
}

#[test]
fn the_simulator_publishes_camera_frames_with_timestamps_and_ground_truth() {
    let dir = scratch("camera_feed");
    let world = dir.join("world.toml");
    std::fs::write(&world, "[food]\nkind = \"tofu\"\nchunks = 3\n").unwrap();
    let name = format!("lava-test/{}/camera", std::process::id());
    let w = world.to_str().unwrap();
    let _sim = SimProcess::start_with_world(
        Ipv4Addr::new(127, 0, 0, 150),
        &["--world", w, "--camera-service", &name, "--camera-hz", "5"],
    );
    let node = ports::node().unwrap();
    let sub = ports::frame_subscriber(&node, &name).unwrap();
    let mut seen = Vec::new();
    let deadline = Instant::now() + Duration::from_secs(60);
    while seen.len() < 3 && Instant::now() < deadline {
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
                    food_kind: f.truth.food_kind,
                    primitive: f.truth.primitive,
                    chunks: f.truth.chunks,
                    depth_h: f.truth.depth_h_m,
                    pixel_spread: var.sqrt(),
                    camera_z: f.camera_pose[11],
                });
            }
            None => std::thread::sleep(Duration::from_millis(10)),
        }
    }
    assert_eq!(seen.len(), 3, "fewer than 3 frames in 60 s on {name}");
    assert_eq!(service::CAMERA_FRAME, "lava/camera/colour");
    for pair in seen.windows(2) {
        assert!(pair[1].sequence > pair[0].sequence);
        assert!(pair[1].capture_ns > pair[0].capture_ns);
    }
    for s in &seen {
        assert!(s.capture_ns <= s.publish_ns && s.publish_ns <= s.received_ns);
        // Tofu is 5th in FoodKind::ALL (cereal, water, yogurt, jelly, tofu, ...): code 5.
        assert_eq!(s.food_kind, 5);
        assert_eq!(s.primitive, PRIMITIVE_WIDE);
        assert!(s.chunks >= 1 && s.chunks <= 3, "{} chunks seen", s.chunks);
        assert!(s.depth_h > 0.0 && s.depth_h < 0.06, "h = {}", s.depth_h);
        assert!(
            s.pixel_spread > 10.0,
            "a flat image: spread {}",
            s.pixel_spread
        );
        // The camera rides on the flange above the table.
        assert!(s.camera_z > 0.1, "camera at z = {}", s.camera_z);
    }
}
