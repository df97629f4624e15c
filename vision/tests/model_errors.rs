//! Bad models and bad frames: a missing or corrupt model file, a card whose input shape
//! disagrees with the model, a missing ONNX Runtime library, an image of the wrong size. Each
//! gives an error that names what was wrong; none panics.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use lava_vision::card::NetName;
use lava_vision::nets::{card_path, ScoopNet};
use lava_vision::preprocess::{FrameError, Image};
use lava_vision::runtime::{ModelLoadError, Runtime, RuntimeInitError};
use sha2::{Digest, Sha256};
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

fn runtime() -> &'static Runtime {
    static RT: OnceLock<Runtime> = OnceLock::new();
    RT.get_or_init(|| Runtime::init(None).unwrap())
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("lava-vision-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The shipped ScoopNet card and model copied into `dir`, the card edited by `edit`.
fn copy_scoopnet(dir: &Path, edit: impl Fn(String) -> String, model: Option<&[u8]>) {
    let models = lava_vision::default_models_dir();
    let card = std::fs::read_to_string(card_path(&models, NetName::ScoopNet)).unwrap();
    std::fs::write(card_path(dir, NetName::ScoopNet), edit(card)).unwrap();
    if let Some(bytes) = model {
        std::fs::write(dir.join("scoopnet.onnx"), bytes).unwrap();
    }
}

fn shipped_model() -> Vec<u8> {
    std::fs::read(lava_vision::default_models_dir().join("scoopnet.onnx")).unwrap()
}

fn with_sha(card: String, bytes: &[u8]) -> String {
    let sha: String = Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect();
    card.lines()
        .map(|l| {
            if l.starts_with("onnx_sha256") {
                format!("onnx_sha256 = \"{sha}\"")
            } else {
                l.to_owned()
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn a_missing_model_file_names_the_file() {
    let dir = scratch("missing");
    copy_scoopnet(&dir, |c| c, None);
    match ScoopNet::load(runtime(), &dir, 1).unwrap_err() {
        ModelLoadError::Read { path, .. } => assert!(path.ends_with("scoopnet.onnx")),
        e => panic!("{e}"),
    }
}

#[test]
fn a_missing_card_names_the_card() {
    let dir = scratch("nocard");
    let e = ScoopNet::load(runtime(), &dir, 1).unwrap_err();
    assert!(e.to_string().contains("scoopnet.card.toml"), "{e}");
}

#[test]
fn a_corrupt_model_file_is_refused_by_checksum_and_by_onnx_runtime() {
    let dir = scratch("corrupt");
    let mut bytes = shipped_model();
    bytes.truncate(bytes.len() / 2);
    copy_scoopnet(&dir, |c| c, Some(&bytes));
    match ScoopNet::load(runtime(), &dir, 1).unwrap_err() {
        ModelLoadError::Checksum { path, .. } => assert!(path.ends_with("scoopnet.onnx")),
        e => panic!("{e}"),
    }
    // The same truncated file with a card that vouches for it: ONNX Runtime refuses it.
    copy_scoopnet(&dir, |c| with_sha(c, &bytes), Some(&bytes));
    match ScoopNet::load(runtime(), &dir, 1).unwrap_err() {
        ModelLoadError::Session { path, message } => {
            assert!(path.ends_with("scoopnet.onnx"));
            assert!(!message.is_empty());
        }
        e => panic!("{e}"),
    }
}

#[test]
fn a_card_whose_input_shape_disagrees_with_the_model_is_refused() {
    let dir = scratch("shape");
    let bytes = shipped_model();
    let card = std::fs::read_to_string(card_path(
        &lava_vision::default_models_dir(),
        NetName::ScoopNet,
    ))
    .unwrap();
    let shape_line = card
        .lines()
        .find(|l| l.trim_start().starts_with("shape = [1, 3"))
        .unwrap()
        .to_owned();
    copy_scoopnet(
        &dir,
        |c| c.replacen(&shape_line, "shape = [1, 3, 100, 100]", 1),
        Some(&bytes),
    );
    match ScoopNet::load(runtime(), &dir, 1).unwrap_err() {
        ModelLoadError::Mismatch { what, .. } => assert!(what.contains("100"), "{what}"),
        e => panic!("{e}"),
    }
}

#[test]
fn a_missing_onnx_runtime_library_is_named() {
    match Runtime::init(Some(Path::new("/nonexistent/libonnxruntime.so"))) {
        Err(RuntimeInitError::Missing(p)) => assert!(p.ends_with("libonnxruntime.so")),
        other => panic!("{other:?}"),
    }
}

#[test]
fn an_image_of_the_wrong_size_is_refused_per_frame() {
    let small = vec![0u8; 320 * 240 * 3];
    match Image::from_rgb("test", 320, 240, small) {
        Err(FrameError::Size { width, height, .. }) => assert_eq!((width, height), (320, 240)),
        other => panic!("{other:?}"),
    }
    assert!(matches!(
        Image::from_rgb("test", 640, 480, vec![0; 10]),
        Err(FrameError::Size { .. })
    ));
    let e = Image::read(Path::new("/nonexistent/frame.png")).unwrap_err();
    assert!(e.to_string().contains("/nonexistent/frame.png"), "{e}");
    // A good model still runs on the next, good frame.
    let mut net = ScoopNet::load(runtime(), &lava_vision::default_models_dir(), 1).unwrap();
    let ok = Image::from_rgb("test", 640, 480, vec![128; 640 * 480 * 3]).unwrap();
    let d = net.decide(&ok).unwrap();
    assert!((0.0..=1.0).contains(&d.p_deep));
}
