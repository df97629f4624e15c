//! The harness as users run it: `lava-eval run` on two set-ups (one bowl each, both policies'
//! worlds paired), twice on the same seed. The per-bowl CSV must be identical between the two
//! runs (only `timing.csv` holds wall-clock figures), and the report, summary and plots must be
//! written. This is the smoke of the harness that `scripts/test` runs.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::path::{Path, PathBuf};
use std::process::Command;

fn out_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("lava-eval-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// A short budget: a smoke, not a score.
fn short_budget(dir: &Path) -> PathBuf {
    std::fs::create_dir_all(dir).unwrap();
    let path = dir.join("eval.toml");
    std::fs::write(&path, "[budget]\nmax_time_s = 90.0\nmax_attempts = 6\n").unwrap();
    path
}

fn run(out: &Path, budget: &Path) {
    let status = Command::new(env!("CARGO_BIN_EXE_lava-eval"))
        .args([
            "run",
            "--policies",
            "lava,fts",
            "--configs",
            "tofu-4,cereal-2cm",
            "--bowls",
            "1",
            "--seed",
            "4242",
            "--jobs",
            "2",
            "--quiet",
            "--eval",
        ])
        .arg(budget)
        .arg("--out")
        .arg(out)
        .status()
        .expect("run lava-eval");
    assert!(status.success(), "lava-eval run failed: {status}");
}

#[test]
fn two_runs_on_one_seed_give_identical_rows() {
    let base = out_dir("smoke");
    let budget = short_budget(&base);
    let (a, b) = (base.join("a"), base.join("b"));
    run(&a, &budget);
    run(&b, &budget);
    let rows_a = std::fs::read_to_string(a.join("bowls.csv")).unwrap();
    let rows_b = std::fs::read_to_string(b.join("bowls.csv")).unwrap();
    assert_eq!(rows_a.lines().count(), 1 + 4, "{rows_a}");
    assert_eq!(rows_a, rows_b, "the same seed gave different rows");
    for f in ["summary.csv", "timing.csv", "report.md"] {
        assert!(a.join(f).is_file(), "{f} missing");
    }
    let pngs = std::fs::read_dir(&a)
        .unwrap()
        .filter(|e| {
            e.as_ref()
                .map(|e| e.path().extension().is_some_and(|x| x == "png"))
                .unwrap_or(false)
        })
        .count();
    assert!(pngs >= 1, "no plots");
    phases_add_up(&a.join("timing.csv"));
    let _ = std::fs::remove_dir_all(&base);
}

/// Every bowl's phases in `timing.csv` account for its simulated time, period by period, and
/// for no more wall time than the bowl took.
fn phases_add_up(timing: &Path) {
    let csv = std::fs::read_to_string(timing).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let mut bowls = 0;
    for line in lines {
        let row: Vec<&str> = line.split(',').collect();
        let num = |name: &str| -> f64 {
            let i = header.iter().position(|h| *h == name).unwrap();
            row[i].parse().unwrap()
        };
        let sum = |suffix: &str| -> f64 {
            header
                .iter()
                .enumerate()
                .filter(|(_, h)| h.ends_with(suffix) && **h != suffix.trim_start_matches('_'))
                .map(|(i, _)| row[i].parse::<f64>().unwrap())
                .sum()
        };
        assert!((sum("_sim_s") - num("sim_s")).abs() < 0.01, "{line}");
        assert!(sum("_wall_s") <= num("wall_s") + 0.01, "{line}");
        assert!(num("stroke_sim_s") > 0.0, "no stroke timed: {line}");
        bowls += 1;
    }
    assert_eq!(bowls, 4, "{csv}");
}

/// The bowl the three-process meal test clears (`lava-sim serve --setup tofu-3 --seed 5`,
/// tests/system/tests/meal.rs), run in process on the virtual clock: a success there too.
#[test]
fn the_meal_tests_bowl_is_cleared_in_process_too() {
    let base = out_dir("twin");
    let budget = short_budget(&base);
    let out = base.join("out");
    let status = Command::new(env!("CARGO_BIN_EXE_lava-eval"))
        .args([
            "run",
            "--policies",
            "lava",
            "--configs",
            "tofu-3",
            "--bowls",
            "1",
            "--world-seed",
            "5",
            "--quiet",
            "--eval",
        ])
        .arg(&budget)
        .arg("--out")
        .arg(&out)
        .status()
        .expect("run lava-eval");
    assert!(status.success(), "lava-eval run failed: {status}");
    let csv = std::fs::read_to_string(out.join("bowls.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let row: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| row[header.iter().position(|h| *h == name).unwrap()];
    assert_eq!(col("seed"), "5", "{csv}");
    assert_eq!(
        col("outcome"),
        "success",
        "not a success (cleared with no spillage and no chunk broken): {csv}"
    );
    assert_eq!(col("cleared"), "true", "{csv}");
}
