//! The shipped models, loaded through `ort` exactly as `lava-vision` loads them, on frames the
//! simulator renders in this test (seeds never used in training), checked against the
//! frames' ground truth. Thresholds sit well above chance (a broken model or a wrong
//! preprocessing step falls to about 50 % / 33 % / 0 %) and below the held-out figures.
//! TargetNet is scored as `lava-vision eval` scores it (one-to-one matching at mask IoU 0.5),
//! jelly as one region per bowl.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use lava_config::{PrimitiveClass, WorldConfig};
use lava_sim::camera::InstanceClass;
use lava_sim::dataset::sample::make;
use lava_sim::dataset::Task;
use lava_vision::eval::dataset::TruthInstance;
use lava_vision::eval::targetnet::{is_chunk, ImageTruth, TargetTally};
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
fn depthnet_follows_the_food_level_of_rendered_bowls() {
    // DepthNet's frames: bowls as served and part-eaten ones; h is the measured level (the
    // card's bins are the served fills, which a level estimate of a 5.5 cm bowl, about 4.95 cm,
    // sits near the edge of: the bin is not asked for here).
    let mut nets = networks().lock().unwrap();
    let n = 16;
    let (mut near, mut eaten) = (0, 0);
    for i in 0..n {
        let (img, s) = frame(Task::DepthNet, 7002, i);
        let e = nets.depthnet.estimate(&img).unwrap();
        near += usize::from((f64::from(e.h_m) - s.frame.truth.depth_h).abs() < 0.006);
        eaten += usize::from(s.part_eaten);
    }
    assert!(eaten > 0, "no part-eaten bowl among {n}");
    assert!(
        near * 100 >= 75 * n as usize,
        "depthnet within 6 mm of the level on {near} of {n}"
    );
}

/// The frame's ground truth as the evaluation reads it from a dataset: the bowl, each tofu or
/// fruit chunk, and one jelly region (every jelly cube merged), at 640 x 480.
fn truth(f: &lava_sim::camera::Frame) -> Vec<TruthInstance> {
    let mut out = Vec::new();
    let mut jelly: Option<Vec<bool>> = None;
    for inst in &f.truth.instances {
        let mask = f.mask(inst.id);
        match (inst.class, inst.kind.map(|k| k.name())) {
            (InstanceClass::Bowl, _) => out.push(TruthInstance {
                class: "bowl".into(),
                mask,
            }),
            (InstanceClass::Chunk, Some("jelly")) => {
                let j = jelly.get_or_insert_with(|| vec![false; mask.len()]);
                j.iter_mut().zip(&mask).for_each(|(a, b)| *a |= *b);
            }
            (InstanceClass::Chunk, Some(k)) => out.push(TruthInstance {
                class: k.into(),
                mask,
            }),
            _ => {}
        }
    }
    if let Some(mask) = jelly {
        out.push(TruthInstance {
            class: "jelly".into(),
            mask,
        });
    }
    out
}

#[test]
fn targetnet_finds_the_chunks_and_the_bowl_of_rendered_bowls() {
    let mut nets = networks().lock().unwrap();
    let mut tally = TargetTally::default();
    for i in 0..8 {
        let (img, s) = frame(Task::TargetNet, 7003, i);
        let dets = nets.targetnet.detect(&img).unwrap();
        let gt = truth(&s.frame);
        tally.add(&dets, ImageTruth { instances: &gt });
    }
    let c = tally.chunks;
    assert!(c.truth > 0, "no chunks in the test frames");
    assert!(
        c.recall() >= 0.8 && c.precision() >= 0.8,
        "targetnet one-to-one: {} true, {} false positives, {} chunks",
        c.tp,
        c.fp,
        c.truth
    );
    assert!(tally.bowl_iou() >= 0.7, "bowl IoU {:.3}", tally.bowl_iou());
}

#[test]
fn targetnet_finds_the_jelly_region_of_rendered_jelly_bowls() {
    let mut nets = networks().lock().unwrap();
    let mut tally = TargetTally::default();
    let mut i = 0;
    while tally.jelly.truth < 3 && i < 60 {
        let (img, s) = frame(Task::TargetNet, 7004, i);
        i += 1;
        if s.frame.truth.kind != lava_config::FoodKind::Jelly {
            continue;
        }
        let dets = nets.targetnet.detect(&img).unwrap();
        // A jelly bowl holds no chunk: TargetNet must not report tofu or fruit in it.
        assert!(
            dets.iter().all(|d| !is_chunk(&d.class)),
            "chunks reported in jelly bowl {i}: {:?}",
            dets.iter().map(|d| (&d.class, d.score)).collect::<Vec<_>>()
        );
        let gt = truth(&s.frame);
        tally.add(&dets, ImageTruth { instances: &gt });
    }
    assert_eq!(
        tally.jelly.truth, 3,
        "fewer than 3 jelly bowls in 60 frames"
    );
    assert!(
        tally.jelly.tp >= 2 && tally.jelly_region_iou() >= 0.5,
        "jelly regions found {} of 3, IoU {:.3}",
        tally.jelly.tp,
        tally.jelly_region_iou()
    );
}

#[test]
fn the_targetnet_card_knows_jelly_and_records_a_one_to_one_evaluation() {
    use lava_vision::card::{Decode, ModelCard};
    let card =
        ModelCard::load(&lava_vision::default_models_dir().join("targetnet.card.toml")).unwrap();
    let Decode::TargetNet { classes, .. } = &card.decode else {
        panic!("targetnet card without a targetnet decode section");
    };
    assert!(classes.iter().any(|c| c == "jelly"), "classes {classes:?}");
    let eval = card
        .metrics
        .get("eval")
        .and_then(|e| e.as_table())
        .expect("[metrics.eval]");
    let num = |k: &str| {
        eval.get(k)
            .and_then(|v| v.as_float())
            .unwrap_or_else(|| panic!("[metrics.eval] {k} missing"))
    };
    let (p, r, f1) = (num("chunk_precision"), num("chunk_recall"), num("chunk_f1"));
    assert!((0.0..=1.0).contains(&p) && (0.0..=1.0).contains(&r));
    // The recorded F1 is the harmonic mean of the recorded precision and recall.
    assert!(
        (f1 - 2.0 * p * r / (p + r)).abs() < 1e-3,
        "P {p} R {r} F1 {f1}"
    );
    for k in [
        "jelly_precision",
        "jelly_recall",
        "jelly_region_iou",
        "tofu_recall",
        "fruit_recall",
    ] {
        assert!((0.0..=1.0).contains(&num(k)), "{k}");
    }
    let tp = eval
        .get("chunk_true_positives")
        .and_then(|v| v.as_integer())
        .unwrap();
    let chunks = eval.get("chunks").and_then(|v| v.as_integer()).unwrap();
    assert!(
        (r - tp as f64 / chunks as f64).abs() < 1e-3,
        "recall {r} vs {tp}/{chunks}"
    );
}
