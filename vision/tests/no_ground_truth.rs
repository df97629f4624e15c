//! `lava-vision` sees what a real camera gives and nothing of the simulator's ground truth: no
//! source file of the crate names the truth payload or its service, and the frame payload has
//! no room for anything beyond the image, its capture time, intrinsics and pose.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::path::Path;

fn rust_files(dir: &Path, out: &mut Vec<std::path::PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

#[test]
fn no_vision_source_reads_the_simulators_truth() {
    let mut files = Vec::new();
    rust_files(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("src"),
        &mut files,
    );
    assert!(files.len() > 10);
    for f in files {
        let text = std::fs::read_to_string(&f).unwrap();
        for word in ["SimTruth", "SIM_TRUTH", "lava_msg::truth", "lava_sim"] {
            assert!(!text.contains(word), "{} mentions {word}", f.display());
        }
    }
}

#[test]
fn a_camera_frame_is_image_time_intrinsics_and_pose_only() {
    use lava_msg::frame::FRAME_BYTES;
    let header = std::mem::size_of::<lava_msg::Header>();
    let rest = 4 + 4 + 4 * 8 + 16 * 8;
    assert_eq!(
        std::mem::size_of::<lava_msg::CameraFrame>(),
        header + rest + FRAME_BYTES
    );
}
