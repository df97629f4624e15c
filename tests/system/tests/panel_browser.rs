//! The operator panel in headless Chromium against a real meal: `lava-sim` (tofu-4, camera
//! and truth over iceoryx2), `lava-controller run`, `lava-vision run` and `lava-panel`.
//!
//! The page loads and shows live frames and the controller's state; vision (run with
//! `--wait-for-start`) does nothing until the page's Start (key M) starts the meal; the Pause
//! button (a real mouse click) makes the controller finish its primitive and hold at the
//! observation pose, and vision starts nothing while paused; tapping a chunk in the live
//! image and switching to "ask before each bite": vision proposes that chunk and the
//! controller gets nothing until Enter approves it; Space resumes; a protective stop while
//! the arm moves shows in words with an Unlock button, whose dialog's Cancel changes nothing
//! and whose "Yes" unlocks: the same controller arms again and the meal goes on; Escape
//! stops the arm (a controlled stop, fault OperatorStop shown in words) with 0 limit
//! violations counted by the simulator; on a tablet-size viewport the controls are on
//! screen; one-switch scanning presses the highlighted control. Screenshots go to `controller/panel/screenshots/`. The frame capture ->
//! drawn-on-the-page latency measured in the page is printed and, under `scripts/bench`
//! (`$LAVA_BENCH_DIR`), written as `panel.json`.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use glam::Vec3;
use lava_msg::ports;
use lava_msg::truth::REGION_BOWL;
use lava_msg::{ControllerState as S, FaultCode};
use lava_system_tests::browser::Browser;
use lava_system_tests::controller::{scratch, ControllerProcess, Watch};
use lava_system_tests::panel::PanelProcess;
use lava_system_tests::vision::{TruthWatch, VisionProcess};
use lava_system_tests::SimProcess;
use lava_testkit::bench::{percentile, write_report, Measurement};
use lava_vision::policy::CameraView;
use std::net::Ipv4Addr;
use std::path::PathBuf;
use std::time::Duration;

fn truth_service_name(prefix: &str) -> String {
    format!("{prefix}/truth")
}

fn screenshots() -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../controller/panel/screenshots");
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Clicks the centre of the element with id `id`.
fn click(b: &mut Browser, id: &str) {
    let rect = b
        .evaluate(&format!(
            "(() => {{ const e = document.getElementById('{id}'); e.scrollIntoView({{block: 'center'}}); const r = e.getBoundingClientRect(); return [r.x + r.width / 2, r.y + r.height / 2]; }})()"
        ))
        .unwrap();
    let (x, y) = (rect[0].as_f64().unwrap(), rect[1].as_f64().unwrap());
    b.click(x, y).unwrap();
}

/// A chunk in the bowl (the most visible one): its pixel in the camera image and its centre
/// in the base frame, from a camera frame's pose and the simulator's truth for that frame.
fn chunk_in_view(camera: &str, truth: &mut TruthWatch) -> ([f64; 2], [f64; 3]) {
    let node = ports::node().unwrap();
    let frames = ports::frame_subscriber(&node, camera).unwrap();
    let deadline = std::time::Instant::now() + Duration::from_secs(20);
    while std::time::Instant::now() < deadline {
        truth.poll();
        while let Ok(Some(f)) = frames.receive() {
            let f = f.payload();
            let Some(t) = truth.by_capture.get(&f.header.capture_ns) else {
                continue;
            };
            let n = (t.chunk_count as usize).min(t.chunk_region.len());
            let Some(i) = (0..n)
                .filter(|&i| t.chunk_region[i] == REGION_BOWL && t.chunk_px[i] > 50)
                .max_by_key(|&i| t.chunk_px[i])
            else {
                continue;
            };
            let c = t.chunk_centre[i];
            let view = CameraView::new(f.intrinsics, &f.camera_pose).unwrap();
            let p = Vec3::new(c[0] as f32, c[1] as f32, c[2] as f32);
            let [u, v] = view.project(p).unwrap();
            return ([f64::from(u), f64::from(v)], c);
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    panic!("no frame with a chunk in the bowl");
}

/// `centre` (base frame) in the frame of the bowl at `bowl` (x, y, z, yaw).
fn in_bowl_frame(centre: [f64; 3], bowl: &serde_json::Value) -> [f64; 2] {
    let b: Vec<f64> = bowl
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    let (dx, dy) = (centre[0] - b[0], centre[1] - b[1]);
    let (s, c) = b[3].sin_cos();
    [c * dx + s * dy, -s * dx + c * dy]
}

const MOVING: [u32; 5] = [
    S::Execute as u32,
    S::Lift as u32,
    S::MoveToTransfer as u32,
    S::Transfer as u32,
    S::Return as u32,
];

#[test]
fn the_panel_shows_the_meal_pauses_resumes_and_stops_the_arm() {
    let prefix = format!("lava-test-{}-panel", std::process::id());
    let dir = scratch(&prefix);
    let camera = format!("{prefix}/camera");
    let truth_name = truth_service_name(&prefix);
    let host = Ipv4Addr::new(127, 0, 0, 208);
    let sim = SimProcess::start_with_world(
        host,
        &[
            "--setup",
            "tofu-4",
            "--seed",
            "11",
            "--camera-service",
            &camera,
            "--truth-service",
            &truth_name,
        ],
    );
    let mut watch = Watch::new(&prefix);
    let mut truth = TruthWatch::new(&truth_service_name(&prefix));
    let controller = ControllerProcess::start(host, &prefix, "");
    let vision = VisionProcess::start(
        &dir,
        &[
            "--camera-service",
            &camera,
            "--service-prefix",
            &prefix,
            "--seconds",
            "400",
            "--wait-for-start",
        ],
    );
    let panel = PanelProcess::start(&[
        "--bind",
        "127.0.0.1:0",
        "--service-prefix",
        &prefix,
        "--camera-service",
        &camera,
        "--truth-service",
        &truth_name,
    ])
    .unwrap();
    let mut b = Browser::launch().unwrap();
    b.set_viewport(1280, 900).unwrap();
    b.navigate(&panel.url()).unwrap();
    assert!(
        b.wait_for(
            "window.lava.frames.length >= 5 && !!(window.lava.last && window.lava.last.controller)",
            Duration::from_secs(60)
        )
        .unwrap(),
        "no live frames or state on the page: {:?}\ncontroller:\n{}",
        b.evaluate("JSON.stringify(window.lava)").ok(),
        controller.log_text()
    );
    let shots = screenshots();
    b.screenshot_png(&shots.join("panel-live.png")).unwrap();
    let (cpu0, wall0) = (panel.cpu_seconds().unwrap(), std::time::Instant::now());

    // Nothing happens until the operator starts the meal.
    assert!(
        b.wait_for(
            "!document.getElementById('start').hidden",
            Duration::from_secs(60)
        )
        .unwrap(),
        "no Start button: {:?}\nvision:\n{}",
        b.evaluate("JSON.stringify(window.lava.last)").ok(),
        vision.log_text()
    );
    std::thread::sleep(Duration::from_secs(2));
    watch.poll();
    let st = watch.last.unwrap();
    assert_eq!(
        (st.executing, st.last_finished),
        (0, 0),
        "a bite before the start"
    );
    assert!(vision.decisions().is_empty(), "a decision before the start");
    b.key("m").unwrap();

    // Pause while the arm is busy with a bite.
    assert!(
        watch.until(Duration::from_secs(120), |s| MOVING.contains(&s.state)),
        "the meal never started: {watch:?}\nvision:\n{}",
        vision.log_text()
    );
    let executing = watch.last.unwrap().executing;
    click(&mut b, "pause");
    assert!(
        watch.until(Duration::from_secs(90), |s| s.state == S::Paused as u32),
        "never paused: {watch:?}"
    );
    assert_eq!(
        watch.last.unwrap().last_finished,
        executing,
        "the bite under way was finished"
    );
    assert!(b
        .wait_for(
            "document.getElementById('phase').dataset.state === 'paused'",
            Duration::from_secs(5)
        )
        .unwrap());
    let finished = watch.last.unwrap().last_finished;
    std::thread::sleep(Duration::from_secs(3));
    watch.poll();
    assert_eq!(
        watch.last.unwrap().state,
        S::Paused as u32,
        "left the pause by itself"
    );
    assert_eq!(
        watch.last.unwrap().last_finished,
        finished,
        "ran a primitive while paused"
    );
    b.screenshot_png(&shots.join("panel-paused.png")).unwrap();

    // Choose a chunk by tapping it, ask before each bite, resume: vision proposes that chunk
    // and nothing moves until Enter approves it.
    let (px, centre) = chunk_in_view(&camera, &mut truth);
    let at = b
        .evaluate(&format!(
            "(() => {{ const e = document.getElementById('live'); e.scrollIntoView({{block: 'center'}}); const r = e.getBoundingClientRect(); return [r.x + {} * r.width / 640, r.y + {} * r.height / 480]; }})()",
            px[0], px[1]
        ))
        .unwrap();
    b.click(at[0].as_f64().unwrap(), at[1].as_f64().unwrap())
        .unwrap();
    b.key("a").unwrap();
    assert!(b
        .wait_for("window.lava.last.ask === true", Duration::from_secs(5))
        .unwrap());
    b.key(" ").unwrap();
    assert!(
        b.wait_for(
            "!!(window.lava.last.decision && window.lava.last.decision.status === 'awaiting_approval' && !document.getElementById('approve').hidden)",
            Duration::from_secs(60)
        )
        .unwrap(),
        "no proposal on the page: {:?}\nvision:\n{}",
        b.evaluate("JSON.stringify(window.lava.last)").ok(),
        vision.log_text()
    );
    let proposal = b.evaluate("window.lava.last.decision").unwrap();
    assert_eq!(proposal["pick"], "taken", "{proposal}");
    std::thread::sleep(Duration::from_secs(2));
    watch.poll();
    let st = watch.last.unwrap();
    assert_eq!(
        st.last_finished, finished,
        "a bite ran before approval: {st:?}"
    );
    assert_eq!(st.executing, 0, "a bite started before approval: {st:?}");
    b.screenshot_png(&shots.join("panel-proposal.png")).unwrap();
    b.key("Enter").unwrap();
    assert!(
        watch.until(Duration::from_secs(60), |s| MOVING.contains(&s.state)),
        "the approved bite did not start: {watch:?}\n{}",
        vision.log_text()
    );
    // Vision logs a decision's line after publishing it and drawing its pictures: wait for
    // the line of the command the arm now carries out.
    let approved = watch.last.unwrap().executing;
    let mut line = None;
    lava_system_tests::eventually(Duration::from_secs(10), || {
        line = vision
            .decisions()
            .into_iter()
            .find(|d| d["sequence"].as_u64() == Some(approved));
        line.is_some()
    });
    let last = line.unwrap_or_else(|| {
        panic!(
            "no decision line for command {approved}:\n{}",
            vision.log_text()
        )
    });
    assert_eq!(last["pick"], "taken", "{last}");
    let target = &last["target"]["centroid"];
    let want = in_bowl_frame(centre, &last["bowl"]);
    let got = [target[0].as_f64().unwrap(), target[1].as_f64().unwrap()];
    let off = ((got[0] - want[0]).powi(2) + (got[1] - want[1]).powi(2)).sqrt();
    assert!(
        off < 0.03,
        "the target {got:?} is not the chosen chunk {want:?} ({off:.3} m)"
    );

    // Autonomous again. A protective stop while the arm moves: the page says so and offers
    // Unlock, which asks first; Cancel changes nothing, "Yes" unlocks and the meal goes on.
    b.key("a").unwrap();
    assert!(b
        .wait_for("window.lava.last.ask === false", Duration::from_secs(5))
        .unwrap());
    let cut_short = watch.last.unwrap().executing;
    let pid = controller.pid();
    sim.dashboard("sim protective stop");
    assert!(
        watch.until(Duration::from_secs(5), |s| s.fault
            == FaultCode::ProtectiveStop as u32),
        "no protective stop: {watch:?}"
    );
    assert!(b
        .wait_for(
            "!document.getElementById('unlock').hidden && document.getElementById('fault').textContent.includes('Protective stop')",
            Duration::from_secs(5)
        )
        .unwrap());
    let dialog_open = "document.getElementById('confirm-unlock').open";
    b.key("u").unwrap();
    assert!(b.wait_for(dialog_open, Duration::from_secs(5)).unwrap());
    click(&mut b, "confirm-no");
    assert!(b
        .wait_for(&format!("!{dialog_open}"), Duration::from_secs(5))
        .unwrap());
    std::thread::sleep(Duration::from_millis(500));
    watch.poll();
    assert_eq!(
        watch.last.unwrap().fault,
        FaultCode::ProtectiveStop as u32,
        "Cancel unlocked"
    );
    click(&mut b, "unlock");
    assert!(b.wait_for(dialog_open, Duration::from_secs(5)).unwrap());
    b.screenshot_png(&shots.join("panel-unlock.png")).unwrap();
    click(&mut b, "confirm-yes");
    assert!(
        watch.until(Duration::from_secs(30), |s| s.fault == 0
            && s.state == S::WaitCommand as u32),
        "not armed again after the unlock: {watch:?}\n{}",
        controller.log_text()
    );
    assert_eq!(controller.pid(), pid);
    assert!(
        watch.until(Duration::from_secs(120), |s| MOVING.contains(&s.state)
            && s.executing > cut_short),
        "the meal did not go on after the unlock: {watch:?}\nvision:\n{}",
        vision.log_text()
    );

    // Once the arm moves, Escape stops it.
    b.key("Escape").unwrap();
    assert!(
        watch.until(Duration::from_secs(5), |s| s.state == S::Faulted as u32
            && s.fault == FaultCode::OperatorStop as u32),
        "Escape did not stop the arm: {watch:?}"
    );
    let targets = sim.settled_targets();
    std::thread::sleep(Duration::from_millis(500));
    assert_eq!(sim.stat("targets"), targets, "streamed after the stop");
    assert_eq!(sim.stat("violations"), 0);
    assert!(b
        .wait_for(
            "document.getElementById('fault').textContent.includes('Stopped by the operator')",
            Duration::from_secs(5)
        )
        .unwrap());
    b.screenshot_png(&shots.join("panel-stopped.png")).unwrap();

    // A tablet in portrait: the controls are on screen without scrolling.
    b.set_viewport(820, 1180).unwrap();
    b.evaluate("window.scrollTo(0, 0)").unwrap();
    let bottom = b
        .evaluate(
            "document.getElementById('stop').getBoundingClientRect().bottom <= window.innerHeight",
        )
        .unwrap();
    assert_eq!(
        bottom,
        serde_json::Value::Bool(true),
        "the controls are off screen on a tablet"
    );
    b.screenshot_png(&shots.join("panel-tablet.png")).unwrap();
    // One switch: F2 starts scanning, the switch (Space) presses the highlighted control.
    let sent = b
        .evaluate("window.lava.controls.length")
        .unwrap()
        .as_u64()
        .unwrap();
    b.key("F2").unwrap();
    assert!(b
        .wait_for(
            "!!document.querySelector('nav.controls button.scanned')",
            Duration::from_secs(5)
        )
        .unwrap());
    let highlighted = b
        .evaluate("document.querySelector('nav.controls button.scanned').id")
        .unwrap();
    b.key(" ").unwrap();
    assert!(
        b.wait_for(
            &format!("window.lava.controls.length > {sent}"),
            Duration::from_secs(5)
        )
        .unwrap(),
        "the switch did not press the highlighted control ({highlighted})"
    );
    let cpu_share = 100.0 * (panel.cpu_seconds().unwrap() - cpu0) / wall0.elapsed().as_secs_f64();
    println!("lava-panel CPU with the page open: {cpu_share:.1} % of one core");
    let mut latency: Vec<f64> = b
        .evaluate("window.lava.frames.map((f) => f.latency_ms)")
        .unwrap()
        .as_array()
        .unwrap()
        .iter()
        .filter_map(serde_json::Value::as_f64)
        .collect();
    let n = latency.len();
    let p50 = percentile(&mut latency, 50.0);
    let p95 = percentile(&mut latency, 95.0);
    println!(
        "frame capture -> drawn on the page: p50 {p50:.0} ms, p95 {p95:.0} ms over {n} frames"
    );
    if std::env::var_os("LAVA_BENCH_DIR").is_some() {
        let note = format!("{n} preview frames in headless Chromium during a meal (5 fps preview)");
        write_report(
            "panel",
            &[
                Measurement::new("frame capture -> drawn on the page p50", p50, "ms").note(&note),
                Measurement::new("frame capture -> drawn on the page p95", p95, "ms").note(&note),
                Measurement::new("lava-panel CPU with a page open", cpu_share, "% of a core")
                    .note("user + system time over the meal's paused, asked and stopped phases"),
            ],
        )
        .unwrap();
    }
}
