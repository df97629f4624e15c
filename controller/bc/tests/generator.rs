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
