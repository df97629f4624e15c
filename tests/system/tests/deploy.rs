//! Deployment on the compute box: `scripts/install --root DIR` stages the binaries, the
//! ONNX Runtime library, the models, the configuration (read-only to the service user) and the
//! systemd units, and `systemd-analyze verify` accepts the units without a single complaint.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use lava_system_tests::controller::scratch;
use std::os::unix::fs::PermissionsExt;
use std::path::Path;
use std::process::Command;

fn workspace() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn install(root: &Path, profile: &str) {
    let _ = std::fs::remove_dir_all(root);
    let out = Command::new(workspace().join("scripts/install"))
        .args(["--root", root.to_str().unwrap(), "--profile", profile])
        .output()
        .expect("run scripts/install");
    assert!(
        out.status.success(),
        "install failed: {}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn the_install_stages_everything_read_only_and_the_units_verify() {
    let root = scratch("deploy").join("root");
    install(&root, "sim");
    for f in [
        "opt/lava/bin/lava-controller",
        "opt/lava/bin/lava-vision",
        "opt/lava/lib/libonnxruntime.so",
        "opt/lava/models/targetnet.onnx",
        "opt/lava/models/targetnet.card.toml",
        "etc/lava/controller.toml",
        "etc/lava/workcell.toml",
        "etc/lava/vision.toml",
        "var/lib/lava/library.json",
        "etc/systemd/system/lava-controller.service",
        "etc/systemd/system/lava-vision.service",
    ] {
        assert!(root.join(f).exists(), "{f} not installed");
    }
    for f in [
        "etc/lava/controller.toml",
        "etc/lava/workcell.toml",
        "opt/lava/models/targetnet.onnx",
    ] {
        let mode = std::fs::metadata(root.join(f))
            .unwrap()
            .permissions()
            .mode()
            & 0o777;
        assert_eq!(mode & 0o022, 0, "{f} is writable by others: {mode:o}");
    }
    // systemd-analyze needs the system's targets under the root to resolve the units' deps.
    let targets = root.join("usr/lib/systemd/system");
    std::fs::create_dir_all(&targets).unwrap();
    for e in std::fs::read_dir("/usr/lib/systemd/system").unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "target") {
            let _ = std::fs::copy(&p, targets.join(p.file_name().unwrap()));
        }
    }
    let out = Command::new("systemd-analyze")
        .arg(format!("--root={}", root.display()))
        .args(["verify", "lava-controller.service", "lava-vision.service"])
        .output()
        .expect("systemd-analyze (package systemd)");
    let said = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        out.status.success() && said.trim().is_empty(),
        "systemd-analyze verify: {said}"
    );
    let unit =
        std::fs::read_to_string(root.join("etc/systemd/system/lava-controller.service")).unwrap();
    for key in [
        "CPUSchedulingPolicy=fifo",
        "LimitRTPRIO=",
        "LimitMEMLOCK=infinity",
        "CPUAffinity=",
        "Restart=on-failure",
    ] {
        assert!(unit.contains(key), "the controller unit lacks {key}");
    }
    let vision =
        std::fs::read_to_string(root.join("etc/systemd/system/lava-vision.service")).unwrap();
    assert!(vision.contains("After=lava-controller.service"));
}

#[test]
fn the_real_arm_profile_installs_the_ur5e_configuration() {
    let root = scratch("deploy-ur5e").join("root");
    install(&root, "ur5e");
    let vision = std::fs::read_to_string(root.join("etc/lava/vision.toml")).unwrap();
    assert!(vision.contains("source = \"v4l2\""), "{vision}");
    let controller = std::fs::read_to_string(root.join("etc/lava/controller.toml")).unwrap();
    assert!(controller.contains("cpu = 1"), "{controller}");
    let wc = root.join("etc/lava/workcell.toml");
    lava_config::from_file::<lava_config::WorkcellFile>(&wc).unwrap();
}
