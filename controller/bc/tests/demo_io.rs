//! Demonstration files: round trip, and every kind of bad input is refused
//! with a named error while nothing is written.

mod common;

use common::TempDir;
use lava_bc::{
    fit_library, load_demo_set, read_demo_csv, BcError, BowlPose, DemoError, DemoMetadata,
    DemoWriter, FitConfig, Manifest, TrajectoryFamily,
};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

fn meta(family: TrajectoryFamily) -> DemoMetadata {
    DemoMetadata {
        family,
        food: "tofu".into(),
        food_depth_m: 0.03,
        bowl_pose: BowlPose::default(),
    }
}

fn good_rows(n: usize, phase: f64) -> String {
    let mut s = String::from("t,q0,q1,q2,q3,q4,q5\n");
    for i in 0..n {
        let t = i as f64 * 0.002;
        let q = (t + phase).sin();
        writeln!(s, "{t},{q},-1.5,1.5,-1.5,-1.5,{}", 0.1 * q).unwrap();
    }
    s
}

/// A manifest with `count` good wall-guided demos; returns its path.
fn write_set(dir: &Path, count: usize) -> PathBuf {
    let mut manifest = Manifest::default();
    for i in 0..count {
        let file = PathBuf::from(format!("d{i}.csv"));
        std::fs::write(dir.join(&file), good_rows(50, i as f64 * 0.1)).unwrap();
        manifest.demos.push(lava_bc::ManifestEntry {
            file,
            meta: meta(TrajectoryFamily::WallGuidedScoop),
        });
    }
    let path = dir.join("manifest.toml");
    manifest.save(&path).unwrap();
    path
}

/// Replace demo 1's CSV with `text`, run the fitter, check nothing was written.
fn fit_with_bad_demo(text: &str) -> (DemoError, PathBuf) {
    let dir = TempDir::new("bad");
    let manifest = write_set(dir.path(), 3);
    let bad = dir.path().join("d1.csv");
    std::fs::write(&bad, text).unwrap();
    let out_dir = TempDir::new("bad-out");
    let out = out_dir.path().join("library.json");
    let err = fit_library(&manifest, &out, &FitConfig::default()).unwrap_err();
    assert!(out_dir.files().is_empty(), "wrote {:?}", out_dir.files());
    match err {
        BcError::Demo(e) => (e, bad),
        other => panic!("expected a demo error, got {other}"),
    }
}

#[test]
fn nan_is_named_with_file_line_and_column() {
    let mut text = good_rows(10, 0.0);
    text.push_str("0.5,0.1,NaN,0,0,0,0\n");
    let (err, bad) = fit_with_bad_demo(&text);
    match &err {
        DemoError::NonFinite {
            file, line, column, ..
        } => {
            assert_eq!((file, *line, *column), (&bad, 12, 3));
        }
        other => panic!("got {other}"),
    }
    assert!(err.to_string().contains("d1.csv:12"), "{err}");
}

#[test]
fn infinity_is_refused() {
    let mut text = good_rows(5, 0.0);
    text.push_str("0.5,inf,0,0,0,0,0\n");
    let (err, _) = fit_with_bad_demo(&text);
    assert!(
        matches!(
            err,
            DemoError::NonFinite {
                line: 7,
                column: 2,
                ..
            }
        ),
        "{err}"
    );
}

#[test]
fn wrong_column_count_is_refused() {
    let mut text = good_rows(5, 0.0);
    text.push_str("0.5,0,0,0,0,0\n");
    let (err, _) = fit_with_bad_demo(&text);
    assert!(
        matches!(
            err,
            DemoError::WrongColumnCount {
                line: 7,
                expected: 7,
                found: 6,
                ..
            }
        ),
        "{err}"
    );
    let mut text = good_rows(5, 0.0);
    text.push_str("0.5,0,0,0,0,0,0,0\n");
    let (err, _) = fit_with_bad_demo(&text);
    assert!(
        matches!(err, DemoError::WrongColumnCount { found: 8, .. }),
        "{err}"
    );
}

#[test]
fn time_going_backwards_is_refused() {
    let mut text = good_rows(5, 0.0);
    text.push_str("0.001,0,0,0,0,0,0\n");
    let (err, _) = fit_with_bad_demo(&text);
    assert!(
        matches!(err, DemoError::TimeNotIncreasing { line: 7, .. }),
        "{err}"
    );
}

#[test]
fn bad_header_and_garbage_cells_are_refused() {
    let (err, _) = fit_with_bad_demo("time,a,b,c,d,e,f\n0,0,0,0,0,0,0\n");
    assert!(matches!(err, DemoError::BadHeader { line: 1, .. }), "{err}");
    let mut text = good_rows(3, 0.0);
    text.push_str("0.5,zero,0,0,0,0,0\n");
    let (err, _) = fit_with_bad_demo(&text);
    assert!(
        matches!(
            err,
            DemoError::NotANumber {
                line: 5,
                column: 2,
                ..
            }
        ),
        "{err}"
    );
}

#[test]
fn fewer_than_three_demos_of_a_family_is_refused_and_nothing_written() {
    let dir = TempDir::new("few");
    let manifest = write_set(dir.path(), 2);
    let out_dir = TempDir::new("few-out");
    let err = fit_library(
        &manifest,
        &out_dir.path().join("lib.json"),
        &FitConfig::default(),
    )
    .unwrap_err();
    assert!(out_dir.files().is_empty());
    match err {
        BcError::Demo(DemoError::TooFewDemos {
            file,
            family,
            found,
            min,
        }) => {
            assert_eq!(file, manifest);
            assert_eq!(
                (family, found, min),
                (TrajectoryFamily::WallGuidedScoop, 2, 3)
            );
        }
        other => panic!("got {other}"),
    }
}

#[test]
fn manifest_errors_name_the_line() {
    let dir = TempDir::new("manifest");
    let path = dir.path().join("manifest.toml");
    std::fs::write(
        &path,
        "version = 1\n[[demo]]\nfile = \"a.csv\"\nfamily = \"sideways_scoop\"\n",
    )
    .unwrap();
    match load_demo_set(&path).unwrap_err() {
        DemoError::ManifestSyntax { line, .. } => assert!(line >= 2, "line {line}"),
        other => panic!("got {other}"),
    }
    std::fs::write(&path, "version = 7\n").unwrap();
    assert!(matches!(
        load_demo_set(&path).unwrap_err(),
        DemoError::UnsupportedManifestVersion { found: 7, .. }
    ));
}

#[test]
fn writer_round_trips_exactly_and_appends_the_manifest() {
    let dir = TempDir::new("writer");
    let manifest = dir.path().join("manifest.toml");
    let mut expected = Vec::new();
    for k in 0..3 {
        let name = PathBuf::from(format!("demo_{k}.csv"));
        let mut w =
            DemoWriter::create(&manifest, &name, meta(TrajectoryFamily::DirectScoop)).unwrap();
        for i in 0..100 {
            let t = 10.0 + i as f64 / 500.0;
            let q = [
                t.sin(),
                t.cos() * 1e-7,
                -1.0 / 3.0,
                2.0_f64.sqrt(),
                1e-300,
                -0.0,
            ];
            w.push(t, &q).unwrap();
            if k == 0 {
                expected.push((t, q));
            }
        }
        w.finish().unwrap();
    }
    let (times, joints) = read_demo_csv(&dir.path().join("demo_0.csv")).unwrap();
    assert_eq!(times.len(), 100);
    for ((t, q), (et, eq)) in times.iter().zip(&joints).zip(&expected) {
        assert_eq!(t, et);
        assert_eq!(q, eq);
    }
    let set = load_demo_set(&manifest).unwrap();
    assert_eq!(set.families[&TrajectoryFamily::DirectScoop].len(), 3);
    assert!(!dir.files().iter().any(|f| f.ends_with(".partial")));
}

#[test]
fn writer_refuses_bad_samples_and_leaves_nothing() {
    let dir = TempDir::new("writer-bad");
    let manifest = dir.path().join("manifest.toml");
    let name = Path::new("bad.csv");
    let mut w = DemoWriter::create(&manifest, name, meta(TrajectoryFamily::DirectScoop)).unwrap();
    w.push(0.0, &[0.0; 6]).unwrap();
    w.push(0.002, &[0.0; 6]).unwrap();
    let err = w
        .push(0.004, &[0.0, f64::NAN, 0.0, 0.0, 0.0, 0.0])
        .unwrap_err();
    assert!(
        matches!(
            err,
            DemoError::NonFinite {
                line: 4,
                column: 3,
                ..
            }
        ),
        "{err}"
    );
    assert!(
        w.push(0.006, &[0.0; 6]).is_err(),
        "poisoned writer accepted a sample"
    );
    assert!(w.finish().is_err());
    assert!(dir.files().is_empty(), "left {:?}", dir.files());

    let mut w = DemoWriter::create(&manifest, name, meta(TrajectoryFamily::DirectScoop)).unwrap();
    w.push(1.0, &[0.0; 6]).unwrap();
    let err = w.push(0.5, &[0.0; 6]).unwrap_err();
    assert!(
        matches!(err, DemoError::TimeNotIncreasing { line: 3, .. }),
        "{err}"
    );
    drop(w);
    assert!(dir.files().is_empty(), "left {:?}", dir.files());

    // Dropped unfinished: nothing either.
    let mut w = DemoWriter::create(&manifest, name, meta(TrajectoryFamily::DirectScoop)).unwrap();
    w.push(1.0, &[0.0; 6]).unwrap();
    drop(w);
    assert!(dir.files().is_empty(), "left {:?}", dir.files());
}
