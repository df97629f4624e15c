//! A whole meal with the three real processes: `lava-sim serve --setup tofu-3` (bowl world,
//! camera and truth over iceoryx2, RTDE), `lava-controller run` and `lava-vision run`. The bowl
//! must be a success (emptied by bites with no spillage and no chunk broken: the paper's
//! definition, `lava_config::SuccessThresholds`), read from the simulator's own tally on its
//! dashboard, with 0 limit violations.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::indexing_slicing
)]

use lava_system_tests::controller::{scratch, ControllerProcess, Watch};
use lava_system_tests::vision::VisionProcess;
use lava_system_tests::SimProcess;
use std::net::Ipv4Addr;
use std::time::{Duration, Instant};

fn tally(sim: &SimProcess) -> serde_json::Value {
    let line = sim.dashboard("sim tally");
    serde_json::from_str(&line).unwrap_or_else(|e| panic!("sim tally: {e}: {line}"))
}

#[test]
fn three_processes_clear_a_small_bowl() {
    let prefix = format!("lava-test-{}-meal", std::process::id());
    let dir = scratch(&prefix);
    let camera = format!("{prefix}/camera");
    let host = Ipv4Addr::new(127, 0, 0, 170);
    let sim = SimProcess::start_with_world(
        host,
        &[
            "--setup",
            "tofu-3",
            "--seed",
            "5",
            "--camera-service",
            &camera,
            "--truth-service",
            "",
        ],
    );
    let start = tally(&sim);
    assert_eq!(start["setup"], "tofu-3");
    assert_eq!(start["chunks"], 3);
    let mut watch = Watch::new(&prefix);
    let mut controller = ControllerProcess::start(host, &prefix, "");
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
    let deadline = Instant::now() + Duration::from_secs(300);
    loop {
        watch.poll();
        let t = tally(&sim);
        let done = vision
            .decisions()
            .iter()
            .any(|d| d["primitive"] == "bowl_done");
        // The spoon back up at the observation pose: nothing is carried over the rim.
        let high = t["tip"][2].as_f64().is_some_and(|z| z > 0.15);
        let empty = t["bowl_empty"] == true && t["in_spoon"] == 0.0 && high;
        if empty || done || Instant::now() > deadline {
            break;
        }
        std::thread::sleep(Duration::from_millis(200));
    }
    // Let the last bite reach the person if the bowl emptied mid-cycle.
    std::thread::sleep(Duration::from_secs(3));
    let t = tally(&sim);
    let decisions = vision.decisions();
    // A success by the paper's definition: emptied by bites, no spillage, no chunk broken.
    println!("tally: {t}");
    assert!(
        t["outcome"] == "success",
        "tally {t}\n{} decisions: {decisions:#?}\nvision log:\n{}",
        decisions.len(),
        vision.log_text()
    );
    let initial = t["initial"].as_f64().unwrap();
    assert!(t["eaten"].as_f64().unwrap() > 0.5 * initial, "{t}");
    assert!(t["bites"].as_array().unwrap().len() >= 2, "{t}");
    assert_eq!(sim.stat("violations"), 0);
    assert_eq!(sim.stat("protective_stops"), 0);
    assert!(
        controller.interrupt(Duration::from_secs(10)),
        "controller did not stop cleanly"
    );
    let _ = watch.last;
}
