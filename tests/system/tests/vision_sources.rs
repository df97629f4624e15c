//! Vision's other camera sources between real processes: a video file the test writes with
//! OpenCV (frames rendered by the simulator's camera from the observation pose), played by
//! `lava-vision run --video`, with the real controller holding the arm of an arm-only
//! `lava-sim` at the observation pose. Frames from a file carry no pose: vision takes it from
//! the controller's joints at capture, as it would for the D435i.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::indexing_slicing
)]

use lava_config::{FoodKind, WorkcellConfig, WorldConfig};
use lava_sim::camera::Frame;
use lava_system_tests::controller::{scratch, ControllerProcess, Watch};
use lava_system_tests::vision::VisionProcess;
use lava_system_tests::SimProcess;
use opencv::core::{Mat, Size};
use opencv::prelude::*;
use opencv::videoio::VideoWriter;
use std::net::Ipv4Addr;
use std::path::Path;
use std::time::{Duration, Instant};

/// A tofu bowl seen from the observation pose.
fn rendered_frame() -> Frame {
    let mut cfg = WorldConfig::default();
    cfg.food.kind = FoodKind::Tofu;
    cfg.food.chunks = 2;
    cfg.food.chunk_positions = vec![[0.035, 0.0], [-0.01, -0.01]];
    let flange = lava_kinematics::forward(&WorkcellConfig::default().observation_q);
    Frame::of_settled_bowl(&cfg, 150, &flange).unwrap()
}

/// Writes `seconds` of `frame` at 10 fps as a lossless FFV1 AVI.
fn write_video(path: &Path, frame: &Frame, seconds: usize) {
    let flat = Mat::from_slice(&frame.rgb).unwrap();
    let rgb = flat.reshape(3, frame.height as i32).unwrap();
    let mut bgr = Mat::default();
    opencv::imgproc::cvt_color_def(&rgb, &mut bgr, opencv::imgproc::COLOR_RGB2BGR).unwrap();
    let fourcc = VideoWriter::fourcc('F', 'F', 'V', '1').unwrap();
    let mut writer = VideoWriter::new_def(path, fourcc, 10.0, Size::new(640, 480)).unwrap();
    assert!(writer.is_opened().unwrap(), "OpenCV cannot write FFV1 here");
    for _ in 0..seconds * 10 {
        writer.write(&bgr).unwrap();
    }
    writer.release().unwrap();
}

#[test]
fn a_video_file_is_played_and_decided_on_with_the_pose_from_the_joints() {
    let prefix = format!("lava-test-{}-video", std::process::id());
    let dir = scratch(&prefix);
    let video = dir.join("bowl.avi");
    write_video(&video, &rendered_frame(), 30);
    let host = Ipv4Addr::new(127, 0, 0, 162);
    let _sim = SimProcess::start(host, &[]);
    let mut watch = Watch::new(&prefix);
    let _controller = ControllerProcess::start(host, &prefix, "");
    assert!(
        watch.until(Duration::from_secs(30), |s| s.state == 2),
        "the controller never waited at the observation pose"
    );
    let mut vision = VisionProcess::start(
        &dir,
        &[
            "--video",
            video.to_str().unwrap(),
            "--service-prefix",
            &prefix,
            "--seconds",
            "60",
        ],
    );
    let deadline = Instant::now() + Duration::from_secs(60);
    while vision.decisions().is_empty() && vision.running() && Instant::now() < deadline {
        watch.poll();
        std::thread::sleep(Duration::from_millis(20));
    }
    let decisions = vision.decisions();
    assert!(
        !decisions.is_empty(),
        "no decision; vision log:\n{}",
        vision.log_text()
    );
    let d = &decisions[0];
    // The R1 stroke at (0.035, 0) would land its dish on the chunk at (-0.01, -0.01), whose
    // every stroke meets the other: that one goes first, pushed to the scoop wall
    // (`decide::CROWDED_CENTRE`).
    assert_eq!(d["primitive"], "wall_guided_scoop", "{d}");
    assert_eq!(d["region"], "R2", "{d}");
    let c = &d["target"]["centroid"];
    let (x, y) = (c[0].as_f64().unwrap(), c[1].as_f64().unwrap());
    assert!((x + 0.01).abs() < 0.01 && (y + 0.01).abs() < 0.01, "{d}");
    // The bowl found with the pose from the joints is where it stands.
    let b = &d["bowl"];
    let off =
        ((b[0].as_f64().unwrap() + 0.49).powi(2) + (b[1].as_f64().unwrap() + 0.13).powi(2)).sqrt();
    assert!(off < 0.005, "bowl {b}");
    // The controller takes it.
    let seq = d["sequence"].as_u64().unwrap();
    assert!(
        watch.until(Duration::from_secs(10), |s| s.executing == seq
            || s.last_finished >= seq),
        "the controller did not take command {seq}"
    );
}
