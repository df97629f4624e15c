//! `lava-sim dataset`: the files and their labels, deterministic per seed.

use lava_config::WorldConfig;
use lava_sim::dataset::{write_dataset, Task};
use std::path::PathBuf;

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("lava-sim-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn small() -> WorldConfig {
    // Big particles keep debug-build scenes small; the labels do not depend on them.
    let mut cfg = WorldConfig::default();
    cfg.food.particle_radius = 0.008;
    cfg
}

#[test]
fn targetnet_writes_coco_with_masks_and_is_deterministic() {
    let (a, b) = (tmp("coco-a"), tmp("coco-b"));
    let ra = write_dataset(&small(), Task::TargetNet, 3, 5, &a, false).unwrap();
    write_dataset(&small(), Task::TargetNet, 3, 5, &b, false).unwrap();
    assert_eq!(ra.images, 3);
    for i in 0..3 {
        let f = format!("images/{i:06}.png");
        let (x, y) = (
            std::fs::read(a.join(&f)).unwrap(),
            std::fs::read(b.join(&f)).unwrap(),
        );
        assert!(x == y, "{f} differs between two runs with the same seed");
        assert_eq!(&x[1..4], b"PNG");
    }
    let ja = std::fs::read_to_string(a.join("annotations.json")).unwrap();
    assert_eq!(
        ja,
        std::fs::read_to_string(b.join("annotations.json")).unwrap()
    );
    let doc: serde_json::Value = serde_json::from_str(&ja).unwrap();
    assert_eq!(doc["images"].as_array().unwrap().len(), 3);
    let anns = doc["annotations"].as_array().unwrap();
    assert_eq!(anns.len(), ra.labels);
    // Every image has its bowl, and at least one chunk overall.
    let bowls = anns.iter().filter(|a| a["category_id"] == 1).count();
    assert_eq!(bowls, 3, "{anns:?}");
    assert!(anns.iter().any(|a| a["category_id"] != 1));
    // Jelly is one region per image, never one annotation per cube.
    for img in 1..=3u64 {
        let jelly = anns
            .iter()
            .filter(|a| a["image_id"] == img && a["category_id"] == 4)
            .count();
        assert!(jelly <= 1, "image {img}: {jelly} jelly annotations");
    }
    for ann in anns {
        let counts = ann["segmentation"]["counts"].as_array().unwrap();
        let total: u64 = counts.iter().map(|c| c.as_u64().unwrap()).sum();
        assert_eq!(total, 640 * 480);
        let on: u64 = counts
            .iter()
            .skip(1)
            .step_by(2)
            .map(|c| c.as_u64().unwrap())
            .sum();
        assert_eq!(on, ann["area"].as_u64().unwrap());
    }
    let _ = std::fs::remove_dir_all(&a);
    let _ = std::fs::remove_dir_all(&b);
}

#[test]
fn scoopnet_and_depthnet_write_csv_labels() {
    let d = tmp("csv");
    write_dataset(&small(), Task::ScoopNet, 3, 9, &d.join("s"), false).unwrap();
    let csv = std::fs::read_to_string(d.join("s/labels.csv")).unwrap();
    let rows: Vec<&str> = csv.lines().collect();
    assert_eq!(rows[0], "file,kind,primitive");
    assert_eq!(rows.len(), 4);
    for r in &rows[1..] {
        let f: Vec<&str> = r.split(',').collect();
        let kind = lava_config::FoodKind::parse(f[1]).unwrap();
        assert_eq!(f[2], kind.primitive().name(), "{r}");
        assert!(d.join("s").join(f[0]).exists());
    }
    write_dataset(&small(), Task::DepthNet, 12, 9, &d.join("d"), false).unwrap();
    let csv = std::fs::read_to_string(d.join("d/labels.csv")).unwrap();
    assert_eq!(
        csv.lines().next(),
        Some("file,kind,depth_h_m,fill_depth_m,part_eaten")
    );
    let mut eaten = 0;
    for r in csv.lines().skip(1) {
        let f: Vec<&str> = r.split(',').collect();
        let (h, fill): (f64, f64) = (f[2].parse().unwrap(), f[3].parse().unwrap());
        assert!([0.02, 0.04, 0.055].contains(&fill), "{r}");
        assert!(h >= 0.0 && h < fill + 0.03, "{r}");
        assert!(h > 0.0 || f[4] == "1", "a served bowl has food: {r}");
        assert!(f[4] == "0" || f[4] == "1", "{r}");
        eaten += usize::from(f[4] == "1");
    }
    assert!(eaten > 0 && eaten < 12, "{eaten} of 12 bowls part-eaten");
    let _ = std::fs::remove_dir_all(&d);
}
