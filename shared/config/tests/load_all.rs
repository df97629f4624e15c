//! Loads every file in `config/` and checks that bad lines are refused with a named error.

use lava_config::{from_str, load_any, ConfigError, ControllerFile, SimFile};
use std::path::{Path, PathBuf};

fn config_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../config")
}

#[test]
fn every_file_in_config_loads() {
    let mut seen = 0;
    for entry in std::fs::read_dir(config_dir()).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            load_any(&path).unwrap_or_else(|e| panic!("{e}"));
            seen += 1;
        }
    }
    assert!(
        seen >= 2,
        "expected at least the sim and controller configs, saw {seen}"
    );
}

#[test]
fn defaults_are_valid() {
    let _ = lava_config::SimConfig::default();
    let _ = lava_config::ControllerConfig::default();
}

#[test]
fn out_of_range_names_file_field_value_and_limit() {
    let err =
        from_str::<ControllerFile>("[servo]\ngain = 5000.0\n", Path::new("c.toml")).unwrap_err();
    let text = err.to_string();
    assert!(matches!(err, ConfigError::OutOfRange { .. }), "{text}");
    for part in ["c.toml", "servo.gain", "5000", "[100, 2000]"] {
        assert!(text.contains(part), "{text} lacks {part}");
    }
}

#[test]
fn a_gentle_carry_faster_than_the_carry_is_refused_with_the_carry_as_its_limit() {
    let err = from_str::<ControllerFile>(
        "[executor]\ncarry_acceleration = 0.3\ngentle_carry_acceleration = 0.5\n",
        Path::new("c.toml"),
    )
    .unwrap_err();
    let text = err.to_string();
    for part in ["c.toml", "executor.gentle_carry_acceleration", "0.5", "0.3"] {
        assert!(text.contains(part), "{text} lacks {part}");
    }
}

#[test]
fn unknown_key_is_refused_with_its_line() {
    let err = from_str::<SimFile>(
        "[arm]\nmax_speed = 1.0\nwarp_drive = 3\n",
        Path::new("s.toml"),
    )
    .unwrap_err();
    let text = err.to_string();
    assert!(
        text.contains("s.toml") && text.contains("warp_drive") && text.contains("line 3"),
        "{text}"
    );
}

#[test]
fn nan_and_joint_limits_are_refused() {
    let err =
        from_str::<SimFile>("[arm]\nmax_acceleration = nan\n", Path::new("s.toml")).unwrap_err();
    assert!(err.to_string().contains("arm.max_acceleration"), "{err}");
    let err = from_str::<SimFile>(
        "[arm]\nhome_q = [0.0, 0.0, 9.0, 0.0, 0.0, 0.0]\n",
        Path::new("s.toml"),
    )
    .unwrap_err();
    assert!(err.to_string().contains("arm.home_q[2]"), "{err}");
    let err = from_str::<ControllerFile>("[servo]\nfrequency_hz = 250.0\n", Path::new("c.toml"))
        .unwrap_err();
    assert!(err.to_string().contains("125 (CB3) or 500"), "{err}");
}

#[test]
fn controller_file_defaults_match_the_code_defaults() {
    let path = config_dir().join("controller.toml");
    let from_file = lava_config::from_file::<ControllerFile>(&path).unwrap();
    assert_eq!(from_file, lava_config::ControllerConfig::default());
}

#[test]
fn limits_are_checked_with_named_fields() {
    let bad = [
        ("[limits]\nmax_velocity = [1.0, 1.0, 9.0, 1.0, 1.0, 1.0]\n", "limits.max_velocity[2]"),
        ("[limits]\nmax_acceleration = [1.0, 1.0, 1.0, 1.0, 1.0, nan]\n", "limits.max_acceleration[5]"),
        ("[limits]\njoint_min = [1.0, 0.0, 0.0, 0.0, 0.0, 0.0]\njoint_max = [0.5, 1.0, 1.0, 1.0, 1.0, 1.0]\n", "limits.joint_max[0]"),
        ("[limits]\ntip_min = [0.0, 0.0, 0.5]\ntip_max = [1.0, 1.0, 0.5]\n", "limits.tip_max[2]"),
        ("[executor]\nmove_velocity = 0.0\n", "executor.move_velocity"),
        ("[executor]\ntransfer_hold_s = -1.0\n", "executor.transfer_hold_s"),
        ("[rt]\npriority = 120\n", "rt.priority"),
        ("[rt]\ncpu = -2\n", "rt.cpu"),
    ];
    for (text, field) in bad {
        let err = from_str::<ControllerFile>(text, Path::new("c.toml")).unwrap_err();
        assert!(err.to_string().contains(field), "{text}: {err}");
    }
}

#[test]
fn rt_cpu_minus_one_means_not_pinned() {
    let c = from_str::<ControllerFile>("[rt]\ncpu = -1\n", Path::new("c.toml")).unwrap();
    assert_eq!(c.rt.cpu, None);
    let c = from_str::<ControllerFile>("[rt]\ncpu = 1\n", Path::new("c.toml")).unwrap();
    assert_eq!(c.rt.cpu, Some(1));
}

#[test]
fn the_shipped_workcell_vision_and_world_files_are_the_defaults() {
    use lava_config::{VisionFile, WorkcellFile, WorldFile};
    let dir = config_dir();
    let workcell = lava_config::from_file::<WorkcellFile>(&dir.join("workcell.toml")).unwrap();
    assert_eq!(workcell, lava_config::WorkcellConfig::default());
    let vision = lava_config::from_file::<VisionFile>(&dir.join("vision.toml")).unwrap();
    assert_eq!(vision, lava_config::VisionConfig::default());
    let world = lava_config::from_file::<WorldFile>(&dir.join("world.toml")).unwrap();
    assert_eq!(world, lava_config::WorldConfig::default());
}

#[test]
fn controller_and_world_take_their_geometry_from_the_workcell() {
    use lava_config::{WorkcellConfig, WorkcellFile};
    let text = "[spoon]\nlength = 0.12\n[observation]\nq = [0.1, -1.5, 1.5, -1.5, -1.5, 0.0]\n";
    let wc: WorkcellConfig = from_str::<WorkcellFile>(text, Path::new("w.toml")).unwrap();
    let dir = config_dir();
    let c = lava_config::load_controller(Some(&dir.join("controller.toml")), &wc).unwrap();
    assert_eq!(c.limits.tool_length, 0.12);
    assert_eq!(c.executor.observation_q[0], 0.1);
    let w = lava_config::load_world(Some(&dir.join("world.toml")), &wc).unwrap();
    assert_eq!(w.spoon.length, 0.12);
}

#[test]
fn a_bad_vision_source_names_its_field() {
    use lava_config::VisionFile;
    let err =
        from_str::<VisionFile>("[camera]\nsource = \"usb\"\n", Path::new("v.toml")).unwrap_err();
    let text = err.to_string();
    assert!(
        text.contains("camera.source") && text.contains("usb") && text.contains("v4l2"),
        "{text}"
    );
    let err =
        from_str::<VisionFile>("[camera]\nsource = \"video\"\n", Path::new("v.toml")).unwrap_err();
    assert!(err.to_string().contains("camera.path"), "{err}");
}
