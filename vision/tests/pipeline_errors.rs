//! The decision pipeline on bad input, with the shipped models through the real ONNX Runtime:
//! a frame of the wrong size, a camera pose that is not a rigid transform, a frame without a
//! bowl, and a network whose output is NaN each give a typed error and no command; the next
//! good frame still gives a decision (nothing is lost).

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use common::{render, runtime, view};
use lava_config::{FoodKind, WorkcellConfig};
use lava_vision::card::NetName;
use lava_vision::nets::{card_path, Networks};
use lava_vision::pipeline::{DecideError, Pipeline};
use lava_vision::policy::{Action, SceneError};
use std::path::{Path, PathBuf};

fn pipeline(models: &Path) -> Pipeline {
    let nets = Networks::load(runtime(), models, 1).unwrap();
    let policy = lava_config::vision::PolicyParams::default();
    Pipeline::new(nets, &WorkcellConfig::default(), &policy)
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("lava-vision-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn bad_frames_give_typed_errors_and_the_next_good_frame_decides() {
    let mut p = pipeline(&lava_vision::default_models_dir());
    let good = render(FoodKind::Tofu);
    let mut small = view(&good, 1);
    small.width = 320;
    small.rgb = &good.rgb[..320 * 240 * 3];
    assert!(matches!(
        p.decide(&small),
        Err(DecideError::FrameSize { width: 320, .. })
    ));
    let mut bent = view(&good, 2);
    bent.camera_pose[0] = 3.0;
    assert!(matches!(p.decide(&bent), Err(DecideError::BadPose(2))));
    let mut nan = view(&good, 3);
    nan.camera_pose[3] = f64::NAN;
    assert!(matches!(p.decide(&nan), Err(DecideError::BadPose(3))));
    // The table alone: no bowl.
    let mut table = good.clone();
    for px in table.rgb.chunks_exact_mut(3) {
        px.copy_from_slice(&[115, 82, 56]);
    }
    match p.decide(&view(&table, 4)) {
        Err(DecideError::Scene(SceneError::NoBowl | SceneError::NoRim)) => {}
        other => panic!("{other:?}"),
    }
    let o = p.decide(&view(&good, 5)).unwrap();
    assert!(
        matches!(
            o.decision.action,
            Action::WallGuidedScoop { .. } | Action::Align { .. }
        ),
        "{o:?}"
    );
}

#[test]
fn a_nan_from_depthnet_gives_no_command() {
    // A DepthNet card whose std makes every input infinite: the real model then outputs NaN.
    let dir = scratch("nan-depthnet");
    let models = lava_vision::default_models_dir();
    for net in [NetName::ScoopNet, NetName::TargetNet, NetName::DepthNet] {
        let card = std::fs::read_to_string(card_path(&models, net)).unwrap();
        let card = if net == NetName::DepthNet {
            card.lines()
                .map(|l| {
                    if l.starts_with("std =") {
                        "std = [1e-45, 1e-45, 1e-45]".to_owned()
                    } else {
                        l.to_owned()
                    }
                })
                .collect::<Vec<_>>()
                .join("\n")
        } else {
            card
        };
        std::fs::write(card_path(&dir, net), card).unwrap();
        let onnx = format!("{}.onnx", net.as_str());
        std::fs::copy(models.join(&onnx), dir.join(&onnx)).unwrap();
    }
    let mut p = pipeline(&dir);
    let cereal = render(FoodKind::Cereal);
    match p.decide(&view(&cereal, 1)) {
        Err(DecideError::NotFinite {
            net: "depthnet", ..
        }) => {}
        other => panic!("expected a non-finite DepthNet output, got {other:?}"),
    }
}
