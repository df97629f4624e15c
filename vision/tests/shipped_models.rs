//! The shipped models, loaded through `ort` exactly as `lava-vision` loads them, on frames the
//! simulator renders in this test (seeds never used in training), checked against the
//! frames' ground truth. Thresholds sit well above chance (a broken model or a wrong
//! preprocessing step falls to about 50 % / 33 % / 0 %) and below the held-out figures.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use lava_config::{PrimitiveClass, WorldConfig};
use lava_sim::camera::InstanceClass;
use lava_sim::dataset::sample::make;
use lava_sim::dataset::Task;
use lava_vision::eval::metrics::{is_chunk, mask_iou, MIN_CHUNK_AREA_PX};
use lava_vision::nets::Networks;
use lava_vision::preprocess::Image;
use lava_vision::runtime::Runtime;
use std::sync::{Mutex, OnceLock};

fn networks() -> &'static Mutex<Networks> {
    static NETS: OnceLock<Mutex<Networks>> = OnceLock::new();
    NETS.get_or_init(|| {
        let rt = Box::leak(Box::new(Runtime::init(None).unwrap()));
        Mutex::new(Networks::load(rt, &lava_vision::default_models_dir(), 1).unwrap())
    })
}

fn frame(task: Task, seed: u64, i: u64) -> (Image, lava_sim::dataset::sample::Sample) {
    let s = make(&WorldConfig::default(), task, seed, i).unwrap();
    let f = &s.frame;
    (
        Image::from_rgb("rendered", f.width, f.height, f.rgb.clone()).unwrap(),
        s,
    )
}

#[test]
fn scoopnet_picks_the_primitive_of_rendered_bowls() {
    let mut nets = networks().lock().unwrap();
    let n = 16;
    let mut right = 0;
    for i in 0..n {
        let (img, s) = frame(Task::ScoopNet, 7001, i);
        let d = nets.scoopnet.decide(&img).unwrap();
        right += usize::from(d.deep == (s.frame.truth.primitive == PrimitiveClass::Deep));
    }
    assert!(
        right * 100 >= 85 * n as usize,
        "scoopnet right on {right} of {n}"
    );
}

#[test]
fn depthnet_finds_the_fill_depth_bin_of_rendered_bowls() {
    let mut nets = networks().lock().unwrap();
    let n = 12;
    let mut right = 0;
    for i in 0..n {
        let (img, s) = frame(Task::DepthNet, 7002, i);
        let e = nets.depthnet.estimate(&img).unwrap();
        right += usize::from((e.bin_m - s.fill_depth).abs() < 1e-9);
    }
    assert!(
        right * 100 >= 70 * n as usize,
        "depthnet right on {right} of {n}"
    );
}

#[test]
fn targetnet_finds_the_chunks_and_the_bowl_of_rendered_bowls() {
    let mut nets = networks().lock().unwrap();
    let (mut chunks, mut found, mut bowl_iou, mut bowls) = (0, 0, 0.0, 0);
    for i in 0..6 {
        let (img, s) = frame(Task::TargetNet, 7003, i);
        let dets = nets.targetnet.detect(&img).unwrap();
        let f = &s.frame;
        for inst in &f.truth.instances {
            let truth = f.mask(inst.id);
            let best = |keep: &dyn Fn(&str) -> bool| {
                dets.iter()
                    .filter(|d| keep(&d.class))
                    .map(|d| mask_iou(&d.mask, &truth))
                    .fold(0.0, f64::max)
            };
            let kind = inst.kind.map(|k| k.name());
            match inst.class {
                InstanceClass::Bowl => {
                    bowls += 1;
                    bowl_iou += best(&|c| c == "bowl");
                }
                InstanceClass::Chunk if kind != Some("jelly") && inst.area >= MIN_CHUNK_AREA_PX => {
                    chunks += 1;
                    found += usize::from(best(&is_chunk) >= 0.5);
                }
                _ => {}
            }
        }
    }
    assert!(chunks > 0 && bowls > 0);
    assert!(
        found * 100 >= 70 * chunks,
        "targetnet found {found} of {chunks} chunks"
    );
    let bowl_iou = bowl_iou / bowls as f64;
    assert!(bowl_iou >= 0.7, "bowl IoU {bowl_iou:.3}");
}
