//! `run.json`: how a results folder was produced (command, sweep seed, wall time, jobs, the
//! outcome thresholds), written by `lava-eval run` beside `bowls.csv`, and read back by
//! `lava-eval merge`, whose report then names the shards' sweep instead of its own.
//!
//! Owns [`write_run_info`], [`read_run_info`] and [`merged_info`]. Invariant: shards of one
//! merge come from one sweep (one seed) and classify with the same thresholds, or the merge
//! is refused with what differs.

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
    Ok(RunInfo {
        command: field("/command")?.as_str().unwrap_or_default().to_owned(),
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
/// their wall times summed, their jobs added up and each of their commands named once.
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
    let mut commands: Vec<&str> = Vec::new();
    for s in &shards {
        if !commands.contains(&s.command.as_str()) {
            commands.push(&s.command);
        }
    }
    Ok(RunInfo {
        command: format!(
            "{command}` of {} shards of `{}",
            shards.len(),
            commands.join("`, `")
        ),
        seed: first.seed,
        wall_s: shards.iter().map(|s| s.wall_s).sum(),
        jobs: shards.iter().map(|s| s.jobs).sum(),
        success: first.success,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn info(seed: u64, wall_s: f64) -> RunInfo {
        RunInfo {
            command: format!("lava-eval run --seed {seed} --shard 1/2"),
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
        let b = folder("b", &info(7, 50.0));
        let m = merged_info(&[a.clone(), b], "lava-eval merge".into()).unwrap();
        assert_eq!(m.seed, 7);
        assert_eq!(m.jobs, 4);
        assert!((m.wall_s - 150.0).abs() < 1e-9);
        assert!(
            m.command.contains("2 shards of `lava-eval run --seed 7"),
            "{}",
            m.command
        );
        // Shards of one sweep run by other commands (other policies, bowls) name each.
        let mut other = info(7, 20.0);
        other.command = "lava-eval run --seed 7 --policies fts".into();
        let d = folder("d", &other);
        let m = merged_info(&[a.clone(), d], "lava-eval merge".into()).unwrap();
        assert!(
            m.command
                .contains("--shard 1/2`, `lava-eval run --seed 7 --policies fts"),
            "{}",
            m.command
        );
        let c = folder("c", &info(8, 10.0));
        let e = merged_info(&[a, c], "lava-eval merge".into()).unwrap_err();
        assert!(e.to_string().contains("sweep seed 8"), "{e}");
    }

    #[test]
    fn a_missing_field_is_named() {
        let d = folder("bad", &info(1, 1.0));
        std::fs::write(d.join(RUN_INFO), r#"{"command":"x","seed":1}"#).unwrap();
        let e = read_run_info(&d).unwrap_err();
        assert!(e.to_string().contains("no `wall_s`"), "{e}");
    }
}
