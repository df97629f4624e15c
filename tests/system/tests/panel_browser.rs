//! The operator panel in headless Chromium against a real meal: `lava-sim` (tofu-3, camera
//! and truth over iceoryx2), `lava-controller run`, `lava-vision run` and `lava-panel`.
//!
//! The page loads and shows live frames and the controller's state; the Pause button (a
//! real mouse click) makes the controller finish its primitive and hold at the observation
//! pose, and vision starts nothing while paused; Space resumes; Escape stops the arm (a
//! controlled stop, fault OperatorStop shown in words) with 0 limit violations counted by
//! the simulator. Screenshots go to `controller/panel/screenshots/`. The frame capture ->
//! drawn-on-the-page latency measured in the page is printed and, under `scripts/bench`
//! (`$LAVA_BENCH_DIR`), written as `panel.json`.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use lava_msg::{ControllerState as S, FaultCode};
use lava_system_tests::browser::Browser;
use lava_system_tests::controller::{scratch, ControllerProcess, Watch};
use lava_system_tests::panel::PanelProcess;
use lava_system_tests::vision::VisionProcess;
use lava_system_tests::SimProcess;
use lava_testkit::bench::{percentile, write_report, Measurement};
use std::net::Ipv4Addr;
use std::path::PathBuf;
use std::time::Duration;

fn screenshots() -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../controller/panel/screenshots");
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Clicks the centre of the element with id `id`.
fn click(b: &mut Browser, id: &str) {
    let rect = b
        .evaluate(&format!(
            "(() => {{ const r = document.getElementById('{id}').getBoundingClientRect(); return [r.x + r.width / 2, r.y + r.height / 2]; }})()"
        ))
        .unwrap();
    let (x, y) = (rect[0].as_f64().unwrap(), rect[1].as_f64().unwrap());
    b.click(x, y).unwrap();
}

fn page_state(b: &mut Browser) -> String {
    b.evaluate("document.getElementById('phase').dataset.state || ''")
        .unwrap()
        .as_str()
        .unwrap_or("")
        .to_owned()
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
    let truth = format!("{prefix}/truth");
    let host = Ipv4Addr::new(127, 0, 0, 208);
    let sim = SimProcess::start_with_world(
        host,
        &[
            "--setup",
            "tofu-3",
            "--seed",
            "11",
            "--camera-service",
            &camera,
            "--truth-service",
            &truth,
        ],
    );
    let mut watch = Watch::new(&prefix);
    let controller = ControllerProcess::start(host, &prefix, "");
    let vision = VisionProcess::start(
        &dir,
        &[
            "--camera-service",
            &camera,
            "--service-prefix",
            &prefix,
            "--seconds",
            "300",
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
        &truth,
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

    // Space resumes; once the arm moves again, Escape stops it.
    b.key(" ").unwrap();
    assert!(
        watch.until(Duration::from_secs(120), |s| MOVING.contains(&s.state)),
        "did not resume: {watch:?}"
    );
    b.key("Escape").unwrap();
    assert!(
        watch.until(Duration::from_secs(5), |s| s.state == S::Faulted as u32
            && s.fault == FaultCode::OperatorStop as u32),
        "Escape did not stop the arm: {watch:?}"
    );
    let targets = sim.stat("targets");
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
            ],
        )
        .unwrap();
    }
}
