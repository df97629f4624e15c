//! Vision on bad input, between real processes (arm-only `lava-sim`, `lava-controller run`,
//! `lava-vision run`): no frames at all gives "camera lost" and no command; frames of the
//! wrong size or with a broken pose are skipped and counted and the next good frame is
//! decided on; a faulted controller stops vision deciding, with the reason in its status.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::indexing_slicing
)]

use lava_config::{FoodKind, WorkcellConfig, WorldConfig};
use lava_msg::frame::{FRAME_BYTES, FRAME_HEIGHT, FRAME_WIDTH};
use lava_msg::{ports, CameraFrame, Header, VisionState};
use lava_sim::camera::Frame;
use lava_system_tests::controller::{scratch, ControllerProcess, Watch};
use lava_system_tests::faults::FaultRow;
use lava_system_tests::vision::{VisionProcess, VisionWatch};
use lava_system_tests::SimProcess;
use lava_vision::camera_pose::camera_pose;
use std::net::Ipv4Addr;
use std::time::{Duration, Instant};

fn tofu_frame() -> Frame {
    let mut cfg = WorldConfig::default();
    cfg.food.kind = FoodKind::Tofu;
    cfg.food.chunks = 2;
    let flange = lava_kinematics::forward(&WorkcellConfig::default().observation_q);
    Frame::of_settled_bowl(&cfg, 100, &flange).unwrap()
}

/// Publishes `frame` as a `CameraFrame` with the given size fields and pose, one byte changed
/// per sequence number (a real sensor's noise: vision treats an image that stopped changing as
/// a frozen camera).
fn publish(
    publisher: &ports::IpcPublisher<CameraFrame>,
    frame: &Frame,
    sequence: u64,
    width: u32,
    pose: [f64; 16],
) {
    publish_image(publisher, frame, sequence, sequence, width, pose);
}

/// [`publish`] with the noise drawn from `noise` (the same `noise`: the same image).
fn publish_image(
    publisher: &ports::IpcPublisher<CameraFrame>,
    frame: &Frame,
    sequence: u64,
    noise: u64,
    width: u32,
    pose: [f64; 16],
) {
    let mut noisy = frame.clone();
    let at = (noise as usize * 61) % noisy.rgb.len();
    noisy.rgb[at] ^= 1;
    let frame = &noisy;
    let wc = WorkcellConfig::default();
    let mut sample = publisher.loan_uninit().unwrap();
    let p = sample.payload_mut().as_mut_ptr();
    let now = lava_msg::clock::now_ns();
    // SAFETY: `p` points to the loaned, aligned, uninitialised frame in shared memory, owned by
    // this thread until sent; every field is written through `addr_of_mut!` (no reference to
    // uninitialised memory), the image with one copy of exactly FRAME_BYTES bytes.
    let sample = unsafe {
        std::ptr::addr_of_mut!((*p).header).write(Header {
            sequence,
            capture_ns: now,
            publish_ns: now,
        });
        std::ptr::addr_of_mut!((*p).width).write(width);
        std::ptr::addr_of_mut!((*p).height).write(FRAME_HEIGHT as u32);
        std::ptr::addr_of_mut!((*p).intrinsics).write(wc.camera.intrinsics);
        std::ptr::addr_of_mut!((*p).camera_pose).write(pose);
        assert_eq!(frame.rgb.len(), FRAME_BYTES);
        std::ptr::copy_nonoverlapping(
            frame.rgb.as_ptr(),
            std::ptr::addr_of_mut!((*p).rgb).cast::<u8>(),
            FRAME_BYTES,
        );
        sample.assume_init()
    };
    sample.send().unwrap();
}

#[test]
fn no_frames_means_camera_lost_and_no_command() {
    let prefix = format!("lava-test-{}-nocam", std::process::id());
    let dir = scratch(&prefix);
    let host = Ipv4Addr::new(127, 0, 0, 163);
    let sim = SimProcess::start(host, &[]);
    let mut watch = Watch::new(&prefix);
    let _c = ControllerProcess::start(host, &prefix, "");
    assert!(watch.until(Duration::from_secs(30), |s| s.state == 2));
    let mut vw = VisionWatch::new(&prefix);
    let camera = format!("{prefix}/nobody");
    let injected = Instant::now();
    let vision = VisionProcess::start(
        &dir,
        &[
            "--camera-service",
            &camera,
            "--service-prefix",
            &prefix,
            "--seconds",
            "20",
        ],
    );
    assert!(
        vw.until(Duration::from_secs(10), |s| s.state
            == VisionState::CameraLost as u32),
        "vision never said camera lost: {vw:?}\n{}",
        vision.log_text()
    );
    std::thread::sleep(Duration::from_secs(2));
    watch.poll();
    let s = watch.last.unwrap();
    assert_eq!(
        (s.executing, s.last_finished, s.last_refused),
        (0, 0, 0),
        "{s:?}"
    );
    assert!(vision.decisions().is_empty());
    // Heartbeats kept the controller's vision watchdog quiet.
    assert_eq!(s.vision_stale, 0, "{s:?}");
    FaultRow::since(
        "camera frames stop (none arrive)",
        "vision looking, controller waiting",
        injected,
        "vision says camera lost, publishes no command, keeps the heartbeat",
        "controller waiting at the observation pose",
        sim.stat("violations"),
    )
    .record();
}

#[test]
fn bad_frames_are_skipped_and_counted_and_a_good_one_is_decided_on() {
    let prefix = format!("lava-test-{}-badcam", std::process::id());
    let dir = scratch(&prefix);
    let host = Ipv4Addr::new(127, 0, 0, 164);
    let sim = SimProcess::start(host, &[]);
    let mut watch = Watch::new(&prefix);
    let _c = ControllerProcess::start(host, &prefix, "");
    assert!(watch.until(Duration::from_secs(30), |s| s.state == 2));
    let camera = format!("{prefix}/camera");
    let node = ports::node().unwrap();
    let publisher = ports::frame_publisher(&node, &camera).unwrap();
    let mut vw = VisionWatch::new(&prefix);
    let vision = VisionProcess::start(
        &dir,
        &[
            "--camera-service",
            &camera,
            "--service-prefix",
            &prefix,
            "--seconds",
            "30",
        ],
    );
    let frame = tofu_frame();
    let wc = WorkcellConfig::default();
    let good_pose = camera_pose(&wc.observation_q, &wc.camera);
    let mut nan_pose = good_pose;
    nan_pose[7] = f64::NAN;
    let mut seq = 0;
    let injected = Instant::now();
    // Two seconds of bad frames: the wrong size, then a broken pose.
    let until = Instant::now() + Duration::from_secs(2);
    while Instant::now() < until {
        seq += 1;
        let (w, pose) = if seq % 2 == 0 {
            (320, good_pose)
        } else {
            (FRAME_WIDTH as u32, nan_pose)
        };
        publish(&publisher, &frame, seq, w, pose);
        std::thread::sleep(Duration::from_millis(100));
    }
    assert!(
        vw.until(Duration::from_secs(5), |s| s.bad_frames >= 1
            && s.errors >= 2),
        "bad frames not counted: {vw:?}\n{}",
        vision.log_text()
    );
    assert!(vision.decisions().is_empty(), "a bad frame gave a decision");
    // Good frames: a decision.
    let until = Instant::now() + Duration::from_secs(10);
    while vision.decisions().is_empty() && Instant::now() < until {
        seq += 1;
        publish(&publisher, &frame, seq, FRAME_WIDTH as u32, good_pose);
        std::thread::sleep(Duration::from_millis(100));
    }
    let d = vision.decisions();
    assert_eq!(d.len(), 1, "{}", vision.log_text());
    assert_eq!(d[0]["primitive"], "wall_guided_scoop", "{}", d[0]);
    FaultRow::since(
        "bad camera frames (wrong size, NaN pose)",
        "vision looking, controller waiting",
        injected,
        "each skipped and counted; the next good frame is decided on",
        "one decision from a good frame",
        sim.stat("violations"),
    )
    .record();
}

#[test]
fn a_frozen_camera_is_a_lost_camera_and_gives_no_command() {
    let prefix = format!("lava-test-{}-frozen", std::process::id());
    let dir = scratch(&prefix);
    let host = Ipv4Addr::new(127, 0, 0, 166);
    let sim = SimProcess::start(host, &[]);
    let mut watch = Watch::new(&prefix);
    let _c = ControllerProcess::start(host, &prefix, "");
    assert!(watch.until(Duration::from_secs(30), |s| s.state == 2));
    let camera = format!("{prefix}/camera");
    let node = ports::node().unwrap();
    let publisher = ports::frame_publisher(&node, &camera).unwrap();
    let mut vw = VisionWatch::new(&prefix);
    let frame = tofu_frame();
    let wc = WorkcellConfig::default();
    let pose = camera_pose(&wc.observation_q, &wc.camera);
    let mut seq = 0;
    let vision = VisionProcess::start(
        &dir,
        &[
            "--camera-service",
            &camera,
            "--service-prefix",
            &prefix,
            "--seconds",
            "60",
        ],
    );
    let injected = Instant::now();
    let frozen = |s: &lava_msg::VisionStatus| {
        s.state == VisionState::CameraLost as u32
            && s.error == lava_msg::VisionError::CameraFrozen as u32
    };
    // Vision may decide once on the first frames (the image has not stopped changing yet);
    // once that command is done it must see that the image never changed.
    let until = Instant::now() + Duration::from_secs(45);
    let mut seen = false;
    while Instant::now() < until && !seen {
        seq += 1;
        // A new sequence number, the very same image.
        publish_image(&publisher, &frame, seq, 0, FRAME_WIDTH as u32, pose);
        seen = vw.until(Duration::from_millis(50), frozen);
    }
    assert!(
        seen,
        "vision did not call the camera frozen: {vw:?}\n{}",
        vision.log_text()
    );
    assert!(
        vision.log_text().contains("camera frozen"),
        "{}",
        vision.log_text()
    );
    // At most the one decision it may have made on the first frames, none after the freeze.
    let decided = vision.decisions().len();
    assert!(decided <= 1, "{decided} decisions on a frozen image");
    FaultRow::since(
        "camera frames freeze (same image repeated)",
        "vision looking, controller waiting",
        injected,
        "vision says camera lost (frozen: the image stopped changing), no command",
        "controller waiting at the observation pose",
        sim.stat("violations"),
    )
    .record();
}

#[test]
fn a_faulted_controller_stops_vision_deciding() {
    let prefix = format!("lava-test-{}-vfault", std::process::id());
    let dir = scratch(&prefix);
    let world = dir.join("world.toml");
    std::fs::write(&world, "[food]\nkind = \"tofu\"\nchunks = 3\nseed = 4\n").unwrap();
    let camera = format!("{prefix}/camera");
    let host = Ipv4Addr::new(127, 0, 0, 165);
    let sim = SimProcess::start_with_world(
        host,
        &[
            "--world",
            world.to_str().unwrap(),
            "--camera-service",
            &camera,
            "--truth-service",
            "",
        ],
    );
    let mut watch = Watch::new(&prefix);
    let _c = ControllerProcess::start(host, &prefix, "");
    let mut vw = VisionWatch::new(&prefix);
    let vision = VisionProcess::start(
        &dir,
        &[
            "--camera-service",
            &camera,
            "--service-prefix",
            &prefix,
            "--seconds",
            "60",
        ],
    );
    // The first command is taken, then the arm is stopped mid-primitive.
    assert!(
        watch.until(Duration::from_secs(60), |s| s.executing != 0
            && s.state == 4),
        "no command executed: {}",
        vision.log_text()
    );
    let injected = Instant::now();
    let reply = sim.dashboard("sim protective stop");
    assert!(
        reply.contains("Protective stop"),
        "dashboard said {reply:?}"
    );
    assert!(
        vw.until(Duration::from_secs(5), |s| s.state
            == VisionState::ControllerFaulted as u32),
        "vision did not notice the fault: {vw:?}"
    );
    let decisions = vision.decisions().len();
    std::thread::sleep(Duration::from_secs(4));
    assert_eq!(
        vision.decisions().len(),
        decisions,
        "vision decided on a faulted controller"
    );
    assert!(
        vision.log_text().contains("faulted"),
        "{}",
        vision.log_text()
    );
    FaultRow::since(
        "protective stop, seen by vision",
        "arm executing vision's first command",
        injected,
        "vision reports ControllerFaulted and stops deciding",
        "controller Faulted, vision idle",
        sim.stat("violations"),
    )
    .record();
}
