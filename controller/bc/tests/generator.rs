//! The demo generator is deterministic per seed and writes valid demos.

mod common;

use common::TempDir;
use lava_bc::{generate_demos, load_demo_set, TrajectoryFamily};

fn contents(dir: &TempDir) -> Vec<(String, Vec<u8>)> {
    dir.files()
        .into_iter()
        .map(|f| {
            let bytes = std::fs::read(dir.path().join(&f)).unwrap();
            (f, bytes)
        })
        .collect()
}

#[test]
fn same_seed_gives_identical_files_and_another_seed_does_not() {
    let (a, b, c) = (
        TempDir::new("gen-a"),
        TempDir::new("gen-b"),
        TempDir::new("gen-c"),
    );
    generate_demos(a.path(), 1234, 4).unwrap();
    generate_demos(b.path(), 1234, 4).unwrap();
    generate_demos(c.path(), 4321, 4).unwrap();
    let (ca, cb, cc) = (contents(&a), contents(&b), contents(&c));
    assert_eq!(ca.len(), 4 * 2 + 1, "{:?}", a.files());
    assert!(ca == cb, "same seed, different output");
    let csv_a: Vec<_> = ca.iter().filter(|(f, _)| f.ends_with(".csv")).collect();
    let csv_c: Vec<_> = cc.iter().filter(|(f, _)| f.ends_with(".csv")).collect();
    assert!(
        csv_a.iter().zip(&csv_c).all(|(x, y)| x.1 != y.1),
        "different seeds gave an equal demo"
    );
}

#[test]
fn generated_demos_read_back_valid_at_500_hz() {
    let dir = TempDir::new("gen-read");
    let report = generate_demos(dir.path(), 9, 3).unwrap();
    let set = load_demo_set(&report.manifest).unwrap();
    for family in TrajectoryFamily::ALL {
        let demos = &set.families[&family];
        assert_eq!(demos.len(), 3);
        for d in demos {
            let dt = d.times[1] - d.times[0];
            assert!((dt - 0.002).abs() < 1e-12);
            assert!(
                d.duration() > 3.0 && d.duration() < 10.0,
                "{}",
                d.duration()
            );
            // Consecutive samples never jump (IK stayed on one branch).
            for w in d.joints.windows(2) {
                for (j, (a, b)) in w[0].iter().zip(&w[1]).enumerate() {
                    assert!((b - a).abs() < 0.05, "{:?} jumps at joint {j}", d.path);
                }
            }
        }
    }
}

#[test]
fn the_wall_guided_median_slides_low_over_the_floor_to_near_its_edge() {
    // The library the evaluation harness fits by default (25 generated demos per family,
    // seed 1): the dish must get under a chunk at the wall (a slide that stops 6 mm short
    // of the floor's edge lifted no fruit there), low over the floor.
    let library = common::small_library(25, 1);
    let wall = library.family(TrajectoryFamily::WallGuidedScoop).unwrap();
    let z_min = wall
        .tip_in_bowl
        .iter()
        .map(|p| p.position[2])
        .fold(f64::INFINITY, f64::min);
    let reach = wall
        .tip_in_bowl
        .iter()
        .filter(|p| p.position[2] <= z_min + 0.003)
        .map(|p| p.position[0])
        .fold(f64::NEG_INFINITY, f64::max);
    println!("lowest tip {z_min:.4} m, slide reaches x = {reach:.4} m");
    assert!((0.0035..=0.0055).contains(&z_min), "lowest tip {z_min} m");
    assert!(
        (0.049..0.055).contains(&reach),
        "the slide ends at x = {reach} m"
    );
}
