//! `run.json`: how a results folder was produced (command, the runs whose rows it holds,
//! sweep seed, wall time, jobs, the outcome thresholds), written by `lava-eval run` and
//! `lava-eval merge` beside `bowls.csv`, and read back by `lava-eval merge`, whose report then
//! names the shards' sweep and runs instead of its own. A merged folder is a valid input of a
//! later merge (a sweep spread over several machines or days is merged as its parts land).
//!
//! Owns [`write_run_info`], [`read_run_info`] and [`merged_info`]. Invariants: shards of one
//! merge come from one sweep (one seed) and classify with the same thresholds, or the merge
//! is refused with what differs; `runs` names each `lava-eval run` once, in input order.

use crate::report::RunInfo;
use anyhow::Context;
use lava_config::SuccessThresholds;
use serde_json::{json, Value};
use std::path::{Path, PathBuf};

/// The file's name in a results folder.
pub const RUN_INFO: &str = "run.json";

/// Writes `run.json` into `out`.
pub fn write_run_info(out: &Path, info: &RunInfo) -> anyhow::Result<()> {
    let v = json!({
        "command": info.command,
        "runs": info.runs,
        "seed": info.seed,
        "wall_s": info.wall_s,
        "jobs": info.jobs,
        "success": {
            "spill_tolerance": info.success.spill_tolerance,
            "partial_spill_max": info.success.partial_spill_max,
            "max_broken": info.success.max_broken,
        },
    });
    let path = out.join(RUN_INFO);
    std::fs::write(&path, format!("{v:#}\n")).with_context(|| format!("writing {}", path.display()))
}

/// Reads `run.json` from `dir`, naming the file and the field that is missing or wrong.
pub fn read_run_info(dir: &Path) -> anyhow::Result<RunInfo> {
    let path = dir.join(RUN_INFO);
    let text = std::fs::read_to_string(&path).with_context(|| {
        format!(
            "reading {} (a results folder of `lava-eval run` has one)",
            path.display()
        )
    })?;
    let v: Value =
        serde_json::from_str(&text).with_context(|| format!("{}: not JSON", path.display()))?;
    let field = |name: &str| {
        v.pointer(name)
            .cloned()
            .with_context(|| format!("{}: no `{}`", path.display(), &name[1..]))
    };
    let num = |name: &str| -> anyhow::Result<f64> {
        field(name)?
            .as_f64()
            .with_context(|| format!("{}: `{}` is not a number", path.display(), &name[1..]))
    };
    let command = field("/command")?.as_str().unwrap_or_default().to_owned();
    // Folders written before `runs` existed hold their own run (or a merge's joined text).
    let runs = match v.get("runs") {
        None => vec![command.clone()],
        Some(r) => r
            .as_array()
            .and_then(|a| a.iter().map(|c| c.as_str().map(str::to_owned)).collect())
            .with_context(|| format!("{}: `runs` is not a list of strings", path.display()))?,
    };
    Ok(RunInfo {
        runs,
        command,
        seed: field("/seed")?
            .as_u64()
            .with_context(|| format!("{}: `seed` is not a whole number", path.display()))?,
        wall_s: num("/wall_s")?,
        jobs: num("/jobs")? as usize,
        success: SuccessThresholds {
            spill_tolerance: num("/success/spill_tolerance")?,
            partial_spill_max: num("/success/partial_spill_max")?,
            max_broken: num("/success/max_broken")? as usize,
        },
    })
}

/// The run info of a merge of `dirs` by `command`: the shards' sweep seed and thresholds,
/// their wall times summed, the most jobs any of them ran in parallel (runs on one machine
/// follow each other; a sum of their jobs would read as parallelism no run had) and each of
/// their runs named once.
pub fn merged_info(dirs: &[PathBuf], command: String) -> anyhow::Result<RunInfo> {
    let shards = dirs
        .iter()
        .map(|d| read_run_info(d))
        .collect::<anyhow::Result<Vec<_>>>()?;
    let first = shards.first().context("no results folder to merge")?;
    for (dir, s) in dirs.iter().zip(&shards) {
        anyhow::ensure!(
            s.seed == first.seed,
            "{} comes from sweep seed {}, {} from {}: shards of one merge come from one sweep",
            dir.display(),
            s.seed,
            dirs[0].display(),
            first.seed
        );
        anyhow::ensure!(
            s.success == first.success,
            "{} was classified with other thresholds than {}: {:?} vs {:?}",
            dir.display(),
            dirs[0].display(),
            s.success,
            first.success
        );
    }
    let mut runs: Vec<String> = Vec::new();
    for r in shards.iter().flat_map(|s| &s.runs) {
        if !runs.contains(r) {
            runs.push(r.clone());
        }
    }
    Ok(RunInfo {
        command,
        runs,
        seed: first.seed,
        wall_s: shards.iter().map(|s| s.wall_s).sum(),
        jobs: shards.iter().map(|s| s.jobs).max().unwrap_or(first.jobs),
        success: first.success,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn info(seed: u64, wall_s: f64) -> RunInfo {
        let command = format!("lava-eval run --seed {seed} --shard 1/2");
        RunInfo {
            runs: vec![command.clone()],
            command,
            seed,
            wall_s,
            jobs: 2,
            success: lava_config::WorldConfig::default().success,
        }
    }

    fn folder(name: &str, i: &RunInfo) -> PathBuf {
        let d = std::env::temp_dir().join(format!("lava-run-info-{}-{name}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        write_run_info(&d, i).unwrap();
        d
    }

    #[test]
    fn a_merge_names_the_shards_sweep_and_sums_their_time() {
        let a = folder("a", &info(7, 100.0));
        let mut one_job = info(7, 50.0);
        one_job.jobs = 1;
        let b = folder("b", &one_job);
        let m = merged_info(&[a.clone(), b.clone()], "lava-eval merge".into()).unwrap();
        assert_eq!(m.seed, 7);
        // A 2-job and a 1-job shard are not a 3-job run: the most any run used, in any order.
        assert_eq!(m.jobs, 2);
        let swapped = merged_info(&[b, a.clone()], "lava-eval merge".into()).unwrap();
        assert_eq!(swapped.jobs, 2);
        assert!((m.wall_s - 150.0).abs() < 1e-9);
        assert_eq!(m.command, "lava-eval merge");
        // Two shards run by one command line name it once.
        assert_eq!(m.runs, ["lava-eval run --seed 7 --shard 1/2"]);
        // Shards of one sweep run by other commands (other policies, bowls) name each.
        let mut other = info(7, 20.0);
        other.command = "lava-eval run --seed 7 --policies fts".into();
        other.runs = vec![other.command.clone()];
        let d = folder("d", &other);
        let m = merged_info(&[a.clone(), d], "lava-eval merge".into()).unwrap();
        assert_eq!(
            m.runs,
            [
                "lava-eval run --seed 7 --shard 1/2",
                "lava-eval run --seed 7 --policies fts"
            ]
        );
        let c = folder("c", &info(8, 10.0));
        let e = merged_info(&[a, c], "lava-eval merge".into()).unwrap_err();
        assert!(e.to_string().contains("sweep seed 8"), "{e}");
    }

    #[test]
    fn a_merged_folder_merges_again_and_names_the_runs_not_the_merge() {
        let a = folder("ma", &info(9, 10.0));
        let mut fts = info(9, 30.0);
        fts.command = "lava-eval run --seed 9 --policies fts --shard 1/8".into();
        fts.runs = vec![fts.command.clone()];
        let b = folder("mb", &fts);
        let first = merged_info(&[a.clone(), b], "lava-eval merge A B".into()).unwrap();
        let merged = folder("mab", &first);
        let mut later = info(9, 5.0);
        later.command = "lava-eval run --seed 9 --policies fts --shard 2/8".into();
        later.runs = vec![later.command.clone()];
        let c = folder("mc", &later);
        let m = merged_info(&[merged, c], "lava-eval merge AB C".into()).unwrap();
        assert_eq!(m.runs.len(), 3, "{:?}", m.runs);
        assert!(m.runs.iter().all(|r| r.starts_with("lava-eval run")));
        assert!((m.wall_s - 45.0).abs() < 1e-9);
    }

    #[test]
    fn a_folder_written_before_runs_existed_holds_its_own_command() {
        let d = folder("legacy", &info(3, 1.0));
        std::fs::write(
            d.join(RUN_INFO),
            r#"{"command":"lava-eval run --seed 3","seed":3,"wall_s":1.0,"jobs":1,
               "success":{"spill_tolerance":0.01,"partial_spill_max":0.25,"max_broken":0}}"#,
        )
        .unwrap();
        assert_eq!(read_run_info(&d).unwrap().runs, ["lava-eval run --seed 3"]);
        std::fs::write(
            d.join(RUN_INFO),
            r#"{"command":"x","runs":[1],"seed":3,"wall_s":1.0,"jobs":1,
               "success":{"spill_tolerance":0.01,"partial_spill_max":0.25,"max_broken":0}}"#,
        )
        .unwrap();
        let e = read_run_info(&d).unwrap_err();
        assert!(
            e.to_string().contains("`runs` is not a list of strings"),
            "{e}"
        );
    }

    #[test]
    fn a_missing_field_is_named() {
        let d = folder("bad", &info(1, 1.0));
        std::fs::write(d.join(RUN_INFO), r#"{"command":"x","seed":1}"#).unwrap();
        let e = read_run_info(&d).unwrap_err();
        assert!(e.to_string().contains("no `wall_s`"), "{e}");
    }
}
