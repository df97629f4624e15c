//! Results on disk: one CSV row per bowl (`bowls.csv`, deterministic), the wall times apart
//! (`timing.csv`), and the summary per set-up and policy (mean and standard deviation,
//! `summary.csv`); merging the folders of several shards.
//!
//! Owns [`write_rows`], [`read_rows`], [`Summary`], [`summarise`] and [`merge`]. Invariants:
//! rows are written sorted (set-up in grid order, bowl, policy in the paper's order), so the
//! same sweep gives the same `bowls.csv` whatever the jobs or shards; `timing.csv` is the only
//! file with wall-clock figures.

use crate::bowl::BowlRow;
use crate::phases::PhaseTimes;
use crate::setup::GRID;
use anyhow::Context;
use lava_vision::policy::PolicyKind;
use serde::Serialize;
use std::path::Path;

/// The deterministic part of a row (everything but the wall time).
#[derive(Debug, Serialize)]
struct CsvRow<'a> {
    policy: &'a str,
    setup: &'a str,
    family: &'a str,
    bowl: u32,
    seed: u64,
    outcome: &'a str,
    cleared: bool,
    time_s: String,
    attempts: u32,
    bites: u32,
    mean_bite_g: String,
    eaten_fraction: String,
    spill_fraction: String,
    chunks: u32,
    broken: u32,
    interventions: u32,
    decisions: u32,
    vision_errors: u32,
    refused: u32,
    violations: u64,
    policy_done: bool,
    ended: &'a str,
}

fn order(r: &BowlRow) -> (usize, u32, usize) {
    (
        GRID.iter()
            .position(|s| s.name == r.setup)
            .unwrap_or(usize::MAX),
        r.bowl,
        PolicyKind::ALL
            .iter()
            .position(|p| p.name() == r.policy)
            .unwrap_or(usize::MAX),
    )
}

/// Sorts rows into the sweep's order.
pub fn sort(rows: &mut [BowlRow]) {
    rows.sort_by_key(order);
}

/// Writes `bowls.csv` and `timing.csv` into `dir`.
pub fn write_rows(dir: &Path, rows: &[BowlRow]) -> anyhow::Result<()> {
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    let mut sorted = rows.to_vec();
    sort(&mut sorted);
    let mut w = csv::Writer::from_path(dir.join("bowls.csv"))?;
    for r in &sorted {
        w.serialize(CsvRow {
            policy: &r.policy,
            setup: &r.setup,
            family: &r.family,
            bowl: r.bowl,
            seed: r.seed,
            outcome: &r.outcome,
            cleared: r.cleared,
            time_s: format!("{:.3}", r.time_s),
            attempts: r.attempts,
            bites: r.bites,
            mean_bite_g: format!("{:.4}", r.mean_bite_g),
            eaten_fraction: format!("{:.5}", r.eaten_fraction),
            spill_fraction: format!("{:.5}", r.spill_fraction),
            chunks: r.chunks,
            broken: r.broken,
            interventions: r.interventions,
            decisions: r.decisions,
            vision_errors: r.vision_errors,
            refused: r.refused,
            violations: r.violations,
            policy_done: r.policy_done,
            ended: &r.ended,
        })?;
    }
    w.flush()?;
    let mut t = csv::Writer::from_path(dir.join("timing.csv"))?;
    let mut header: Vec<String> = ["policy", "setup", "bowl", "sim_s", "wall_s"]
        .iter()
        .map(|c| (*c).to_owned())
        .collect();
    header.extend(PhaseTimes::columns());
    t.write_record(&header)?;
    for r in &sorted {
        let mut record = vec![
            r.policy.clone(),
            r.setup.clone(),
            r.bowl.to_string(),
            format!("{:.3}", r.time_s),
            format!("{:.3}", r.wall_s),
        ];
        record.extend(r.phases.values());
        t.write_record(&record)?;
    }
    t.flush()?;
    Ok(())
}

/// Reads the rows of a results folder (wall times from its `timing.csv` when present).
pub fn read_rows(dir: &Path) -> anyhow::Result<Vec<BowlRow>> {
    let path = dir.join("bowls.csv");
    let mut r =
        csv::Reader::from_path(&path).with_context(|| format!("reading {}", path.display()))?;
    let mut rows = Vec::new();
    for (i, rec) in r
        .deserialize::<std::collections::HashMap<String, String>>()
        .enumerate()
    {
        let rec = rec.with_context(|| format!("{} row {}", path.display(), i + 2))?;
        let get = |k: &str| {
            rec.get(k)
                .cloned()
                .with_context(|| format!("{} row {}: no column {k}", path.display(), i + 2))
        };
        let num = |k: &str| -> anyhow::Result<f64> {
            get(k)?
                .parse()
                .with_context(|| format!("{} row {}: {k}", path.display(), i + 2))
        };
        rows.push(BowlRow {
            policy: get("policy")?,
            setup: get("setup")?,
            family: get("family")?,
            bowl: num("bowl")? as u32,
            seed: get("seed")?.parse()?,
            outcome: get("outcome")?,
            cleared: get("cleared")? == "true",
            time_s: num("time_s")?,
            attempts: num("attempts")? as u32,
            bites: num("bites")? as u32,
            mean_bite_g: num("mean_bite_g")?,
            eaten_fraction: num("eaten_fraction")?,
            spill_fraction: num("spill_fraction")?,
            chunks: num("chunks")? as u32,
            broken: num("broken")? as u32,
            interventions: num("interventions")? as u32,
            decisions: num("decisions")? as u32,
            vision_errors: num("vision_errors")? as u32,
            refused: num("refused")? as u32,
            violations: num("violations")? as u64,
            policy_done: get("policy_done")? == "true",
            ended: get("ended")?,
            wall_s: 0.0,
            phases: PhaseTimes::default(),
        });
    }
    if let Ok(mut t) = csv::Reader::from_path(dir.join("timing.csv")) {
        let header = t.headers().cloned().unwrap_or_default();
        let col = |rec: &csv::StringRecord, name: &str| {
            header
                .iter()
                .position(|h| h == name)
                .and_then(|i| rec.get(i))
                .map(str::to_owned)
        };
        for rec in t.records().flatten() {
            let (Some(p), Some(s), Some(b)) =
                (col(&rec, "policy"), col(&rec, "setup"), col(&rec, "bowl"))
            else {
                continue;
            };
            if let Some(row) = rows
                .iter_mut()
                .find(|r| r.policy == p && r.setup == s && r.bowl.to_string() == b)
            {
                let num = |k: &str| col(&rec, k).and_then(|v| v.parse().ok());
                row.wall_s = num("wall_s").unwrap_or(0.0);
                row.phases = PhaseTimes::read(num);
            }
        }
    }
    Ok(rows)
}

/// Mean and sample standard deviation.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct Stat {
    /// Mean.
    pub mean: f64,
    /// Standard deviation (0 for one value).
    pub sd: f64,
}

impl Stat {
    /// Of `values` (0 +- 0 for none).
    pub fn of(values: impl Iterator<Item = f64>) -> Stat {
        let v: Vec<f64> = values.collect();
        if v.is_empty() {
            return Stat::default();
        }
        let n = v.len() as f64;
        let mean = v.iter().sum::<f64>() / n;
        let var = if v.len() > 1 {
            v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0)
        } else {
            0.0
        };
        Stat {
            mean,
            sd: var.sqrt(),
        }
    }
}

impl std::fmt::Display for Stat {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let p = f.precision().unwrap_or(2);
        write!(f, "{:.p$} ± {:.p$}", self.mean, self.sd)
    }
}

/// One (group, policy) of the summary.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// The set-up or family.
    pub group: String,
    /// The policy.
    pub policy: String,
    /// Bowls.
    pub bowls: usize,
    /// Success rate (1 per success, 0 otherwise).
    pub success: Stat,
    /// Partial-success rate.
    pub partial: Stat,
    /// Bowls cleared (success or partial).
    pub cleared: usize,
    /// Time to clear, s, over the cleared bowls only (a bowl not cleared ran to the budget and
    /// has no time to clear); `None` when none was cleared.
    pub time_s: Option<Stat>,
    /// Attempts.
    pub attempts: Stat,
    /// Bites.
    pub bites: Stat,
    /// Mean bite size, g.
    pub bite_g: Stat,
    /// Spilled fraction.
    pub spillage: Stat,
    /// Broken chunks per chunk present (0 for foods without chunks).
    pub breakage: Stat,
    /// Interventions.
    pub interventions: Stat,
}

/// The summary of `rows` grouped by `key` (set-up or family) and policy, in grid order.
pub fn summarise(rows: &[BowlRow], key: impl Fn(&BowlRow) -> String) -> Vec<Summary> {
    let mut sorted = rows.to_vec();
    sort(&mut sorted);
    let mut groups: Vec<String> = Vec::new();
    for r in &sorted {
        let g = key(r);
        if !groups.contains(&g) {
            groups.push(g);
        }
    }
    let mut out = Vec::new();
    for g in groups {
        for p in PolicyKind::ALL {
            let mine: Vec<&BowlRow> = sorted
                .iter()
                .filter(|r| key(r) == g && r.policy == p.name())
                .collect();
            if mine.is_empty() {
                continue;
            }
            let s = |f: &dyn Fn(&BowlRow) -> f64| Stat::of(mine.iter().map(|r| f(r)));
            let cleared: Vec<f64> = mine
                .iter()
                .filter(|r| r.cleared)
                .map(|r| r.time_s)
                .collect();
            out.push(Summary {
                group: g.clone(),
                policy: p.name().to_owned(),
                bowls: mine.len(),
                success: s(&|r| f64::from(u8::from(r.outcome == "success"))),
                partial: s(&|r| f64::from(u8::from(r.outcome == "partial"))),
                cleared: cleared.len(),
                time_s: (!cleared.is_empty()).then(|| Stat::of(cleared.into_iter())),
                attempts: s(&|r| f64::from(r.attempts)),
                bites: s(&|r| f64::from(r.bites)),
                bite_g: s(&|r| r.mean_bite_g),
                spillage: s(&|r| r.spill_fraction),
                breakage: s(&|r| {
                    if r.chunks > 0 {
                        f64::from(r.broken) / f64::from(r.chunks)
                    } else {
                        0.0
                    }
                }),
                interventions: s(&|r| f64::from(r.interventions)),
            });
        }
    }
    out
}

/// Writes `summary.csv` (per set-up and policy; `time_s` and `time_sd` over the cleared bowls,
/// empty where none was cleared).
pub fn write_summary(dir: &Path, rows: &[BowlRow]) -> anyhow::Result<()> {
    let mut w = csv::Writer::from_path(dir.join("summary.csv"))?;
    w.write_record([
        "setup",
        "policy",
        "bowls",
        "success",
        "success_sd",
        "partial",
        "cleared",
        "time_s",
        "time_sd",
        "attempts",
        "bites",
        "bite_g",
        "spillage",
        "spillage_sd",
        "breakage",
        "breakage_sd",
        "interventions",
    ])?;
    for s in summarise(rows, |r| r.setup.clone()) {
        w.write_record([
            s.group,
            s.policy,
            s.bowls.to_string(),
            format!("{:.3}", s.success.mean),
            format!("{:.3}", s.success.sd),
            format!("{:.3}", s.partial.mean),
            s.cleared.to_string(),
            s.time_s.map_or(String::new(), |t| format!("{:.1}", t.mean)),
            s.time_s.map_or(String::new(), |t| format!("{:.1}", t.sd)),
            format!("{:.1}", s.attempts.mean),
            format!("{:.1}", s.bites.mean),
            format!("{:.2}", s.bite_g.mean),
            format!("{:.4}", s.spillage.mean),
            format!("{:.4}", s.spillage.sd),
            format!("{:.3}", s.breakage.mean),
            format!("{:.3}", s.breakage.sd),
            format!("{:.1}", s.interventions.mean),
        ])?;
    }
    w.flush()?;
    Ok(())
}

/// The rows of several results folders (shards) together.
pub fn merge(dirs: &[std::path::PathBuf]) -> anyhow::Result<Vec<BowlRow>> {
    let mut rows = Vec::new();
    for d in dirs {
        rows.extend(read_rows(d)?);
    }
    sort(&mut rows);
    let before = rows.len();
    rows.dedup_by(|a, b| a.policy == b.policy && a.setup == b.setup && a.bowl == b.bowl);
    anyhow::ensure!(
        rows.len() == before,
        "the shards overlap: the same bowl appears twice"
    );
    Ok(rows)
}
