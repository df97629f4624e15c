//! `report.md`: the paper's comparison from our runs: overall and per food family and per
//! set-up (mean ± sd), the goals checked (LAVA's success rate, LAVA ahead of both baselines),
//! and where a goal is missed, which bowls and why, from the per-bowl rows (a baseline that
//! spilled less is said to have eaten less where it did), and the set-ups where LAVA is slower
//! to clear though its family is not.
//!
//! Owns [`write_report`] and [`RunInfo`]. Invariant: every figure in the report is computed
//! from the rows it is given; nothing is typed in by hand.

use crate::bowl::BowlRow;
use crate::results::{summarise, Stat, Summary};
use lava_vision::policy::PolicyKind;
use std::fmt::Write as _;
use std::path::Path;

/// How the sweep was run.
#[derive(Debug, Clone)]
pub struct RunInfo {
    /// The command line that wrote the folder (`lava-eval run ...` or `lava-eval merge ...`).
    pub command: String,
    /// The `lava-eval run` command lines whose rows the folder holds, each once: a run's own
    /// command, or for a merge its inputs' runs (a merge of merges names the runs, not the
    /// merges in between).
    pub runs: Vec<String>,
    /// The sweep seed.
    pub seed: u64,
    /// Wall time of the sweep, s (a merge: its inputs' wall times summed; 0: unknown).
    pub wall_s: f64,
    /// Jobs run in parallel (a merge: the most any of its runs used).
    pub jobs: usize,
    /// The outcome thresholds the rows were classified with.
    pub success: lava_config::SuccessThresholds,
}

fn pct(v: f64) -> String {
    format!("{:.0} %", v * 100.0)
}

/// A fraction as a percentage to two decimals (spillage against its tolerance).
fn pct_fine(v: f64) -> String {
    format!("{:.2} %", v * 100.0)
}

fn table(out: &mut String, rows: &[Summary], group: &str) {
    let _ = writeln!(
        out,
        "| {group} | policy | bowls | success | partial | time to clear (s) | attempts | bites | bite (g) | spillage | breakage | interventions |\n|---|---|---|---|---|---|---|---|---|---|---|---|"
    );
    for s in rows {
        let _ = writeln!(
            out,
            "| {} | {} | {} | {:.2} | {:.2} | {} | {:.1} | {:.1} | {:.2} | {:.3} | {:.2} | {:.1} |",
            s.group,
            s.policy,
            s.bowls,
            s.success,
            s.partial.mean,
            time_to_clear(s),
            s.attempts.mean,
            s.bites.mean,
            s.bite_g.mean,
            s.spillage,
            s.breakage,
            s.interventions.mean
        );
    }
}

/// The time-to-clear cell: mean ± sd over the cleared bowls, how many those were when not all,
/// and a dash when none was cleared.
fn time_to_clear(s: &Summary) -> String {
    match s.time_s {
        None => "— (none cleared)".to_owned(),
        Some(t) if s.cleared == s.bowls => format!("{t:.0}"),
        Some(t) => format!("{t:.0} ({} cleared)", s.cleared),
    }
}

/// A spilled fraction as a percentage of the food, fine enough to tell a grain from none.
fn pct_spill(v: f64) -> String {
    format!("{:.4} %", v * 100.0)
}

/// `a` and `b` as [`pct_spill`] writes them, with as many more decimals (up to 8) as it takes
/// for two different values to read differently (one droplet of a 427-droplet bowl against one
/// of a 431-droplet bowl).
fn pct_spill_pair(a: f64, b: f64) -> (String, String) {
    let write = |v: f64, d: usize| format!("{:.d$} %", v * 100.0);
    let d = (4..=8).find(|&d| write(a, d) != write(b, d)).unwrap_or(8);
    (write(a, d), write(b, d))
}

/// `policy`'s bowls of food family `family`.
fn bowls_of<'a>(
    rows: &'a [BowlRow],
    family: &'a str,
    policy: &'a str,
) -> impl Iterator<Item = &'a BowlRow> {
    rows.iter()
        .filter(move |r| r.family == family && r.policy == policy)
}

/// Which of `policy`'s bowls of `family` spilled: how many, and the one that spilled most.
fn spilled_in(rows: &[BowlRow], family: &str, policy: &str) -> String {
    let mine: Vec<&BowlRow> = bowls_of(rows, family, policy).collect();
    let spilled = mine.iter().filter(|r| r.spill_fraction > 0.0).count();
    let most = mine
        .iter()
        .max_by(|a, b| a.spill_fraction.total_cmp(&b.spill_fraction));
    match most {
        Some(m) if spilled > 0 => format!(
            "{spilled} of its {} bowls spilled, most {} bowl {}: {}",
            mine.len(),
            m.setup,
            m.bowl,
            pct_fine(m.spill_fraction)
        ),
        _ => format!("none of its {} bowls spilled", mine.len()),
    }
}

/// The mean fraction of the food `policy` ate in its bowls of `family` (`None`: no bowls).
fn eaten_in(rows: &[BowlRow], family: &str, policy: &str) -> Option<f64> {
    let mut bowls = bowls_of(rows, family, policy).peekable();
    bowls.peek()?;
    Some(Stat::of(bowls.map(|r| r.eaten_fraction)).mean)
}

/// A baseline that ate less than this share of what LAVA ate is said to have spilled less
/// for it (a point or two of the food is no reason).
const ATE_LESS_SHARE: f64 = 0.9;

/// Why a baseline spilled less than LAVA, where the rows say so: it ate clearly less of the
/// food (below [`ATE_LESS_SHARE`] of LAVA's: a spoon that lifts little spills little); empty
/// where it ate about as much.
fn ate_less(rows: &[BowlRow], family: &str, name: &str) -> String {
    match (eaten_in(rows, family, "lava"), eaten_in(rows, family, name)) {
        (Some(mine), Some(theirs)) if theirs < ATE_LESS_SHARE * mine => format!(
            "; {name} ate {} of the food, LAVA {}",
            pct(theirs),
            pct(mine)
        ),
        _ => String::new(),
    }
}

/// The set-ups where LAVA takes longer to clear a bowl than a baseline that cleared some of
/// them, one line each (the family's comparison can hide them: the goal is per family).
fn slower_setups(setups: &[Summary]) -> Vec<String> {
    let mut out = Vec::new();
    let lava = setups
        .iter()
        .filter(|s| s.policy == PolicyKind::Lava.name());
    for l in lava {
        let others = setups
            .iter()
            .filter(|s| s.group == l.group && s.policy != l.policy);
        for o in others {
            let (Some(mine), Some(theirs)) = (&l.time_s, &o.time_s) else {
                continue;
            };
            if mine.mean > theirs.mean {
                out.push(format!(
                        "{}: LAVA {:.0} s against {}'s {:.0} s ({:.1} against {:.1} attempts; {} cleared {} of {})",
                        l.group,
                        mine.mean,
                        o.policy,
                        theirs.mean,
                        l.attempts.mean,
                        o.attempts.mean,
                        o.policy,
                        o.cleared,
                        o.bowls
                    ));
            }
        }
    }
    out
}

/// How `policy` cleared its cleared bowls of `family`: successes, partials, and how many of
/// the partials broke a chunk (the others spilled).
fn cleared_as(rows: &[BowlRow], family: &str, policy: &str) -> String {
    let cleared: Vec<&BowlRow> = bowls_of(rows, family, policy)
        .filter(|r| r.cleared)
        .collect();
    let partial: Vec<&&BowlRow> = cleared.iter().filter(|r| r.outcome != "success").collect();
    let broke = partial.iter().filter(|r| r.broken > 0).count();
    format!(
        "cleared {}: {} succeeded, {} partial, {broke} of them with chunks broken",
        cleared.len(),
        cleared.len() - partial.len(),
        partial.len()
    )
}

/// The goals of issue 12, checked; one line per miss (a baseline with no bowls in the run is
/// one: LAVA was not compared with it). "Ahead" is strict: a tie (both succeed on every bowl,
/// both spill the same) is a miss and says so. Time is compared where the baseline clears at
/// all, over each policy's cleared bowls only (a bowl not cleared ran to the budget).
fn misses(rows: &[BowlRow], families: &[Summary]) -> Vec<String> {
    let mut out = Vec::new();
    for b in [PolicyKind::LavaLow, PolicyKind::Fts] {
        if !rows.iter().any(|r| r.policy == b.name()) {
            out.push(format!(
                "No {} bowls in this run: LAVA is not compared with it.",
                b.name()
            ));
        }
    }
    let lava: Vec<&BowlRow> = rows.iter().filter(|r| r.policy == "lava").collect();
    if !lava.is_empty() {
        let rate =
            lava.iter().filter(|r| r.outcome == "success").count() as f64 / lava.len() as f64;
        if rate < 0.95 {
            out.push(format!(
                "LAVA's success rate is {} (goal >= 95 %).",
                pct(rate)
            ));
        }
    }
    let groups: Vec<&String> = {
        let mut g: Vec<&String> = families.iter().map(|s| &s.group).collect();
        g.dedup();
        g
    };
    for g in groups {
        let of = |p: PolicyKind| {
            families
                .iter()
                .find(|s| &s.group == g && s.policy == p.name())
        };
        let Some(l) = of(PolicyKind::Lava) else {
            continue;
        };
        for b in [PolicyKind::LavaLow, PolicyKind::Fts] {
            let Some(o) = of(b) else { continue };
            let name = b.name();
            if l.success.mean >= 1.0 && o.success.mean >= 1.0 {
                out.push(format!(
                    "{g}: LAVA and {name} both succeed on every bowl (a tie, not ahead)."
                ));
            } else if l.success.mean <= o.success.mean && o.success.mean > 0.0 {
                out.push(format!(
                    "{g}: LAVA's success {:.2} is not above {name}'s {:.2}.",
                    l.success.mean, o.success.mean
                ));
            }
            if l.spillage.mean > o.spillage.mean {
                let (mine, theirs) = pct_spill_pair(l.spillage.mean, o.spillage.mean);
                out.push(format!(
                    "{g}: LAVA spills {mine} of the food, more than {name}'s {theirs} ({}{}).",
                    spilled_in(rows, g, "lava"),
                    ate_less(rows, g, name)
                ));
            } else if l.spillage.mean == o.spillage.mean {
                out.push(format!(
                    "{g}: LAVA spills {} of the food, as {name} does (a tie, not ahead).",
                    pct_spill(l.spillage.mean)
                ));
            }
            if l.breakage.mean > o.breakage.mean {
                out.push(format!(
                    "{g}: LAVA breaks {:.2}, more than {name}'s {:.2}.",
                    l.breakage.mean, o.breakage.mean
                ));
            }
            if let (Some(mine), Some(theirs)) = (l.time_s, o.time_s) {
                let (mine, theirs) = (mine.mean, theirs.mean);
                if mine > theirs {
                    out.push(format!(
                        "{g}: LAVA takes {mine:.0} s to clear a bowl, longer than {name}'s {theirs:.0} s ({name} {}).",
                        cleared_as(rows, g, name)
                    ));
                }
            }
        }
    }
    out
}

/// Why a bowl did not succeed, read from its row and the thresholds it was classified with.
fn why(r: &BowlRow, success: &lava_config::SuccessThresholds) -> String {
    let mut why = Vec::new();
    if !r.cleared {
        if r.ended.starts_with("budget") {
            let per = r.eaten_fraction / f64::from(r.attempts.max(1));
            let needed = if per > 0.0 {
                format!("{:.0}", (0.95 / per).ceil())
            } else {
                "no number of".to_owned()
            };
            why.push(format!(
                "too little per attempt: {} of the food per attempt, {needed} attempts needed at that rate",
                pct(per)
            ));
        } else if r.ended.contains("refused") {
            why.push("the controller could not plan what the policy kept asking for".to_owned());
        } else if r.policy_done {
            why.push("the policy declared the bowl done with food left".to_owned());
        } else {
            why.push(r.ended.clone());
        }
    }
    if r.spill_fraction > success.spill_tolerance {
        why.push(format!(
            "spilled {} (tolerance {})",
            pct_fine(r.spill_fraction),
            pct_fine(success.spill_tolerance)
        ));
    }
    if r.broken as usize > success.max_broken {
        why.push(format!("broke {} of {} chunks", r.broken, r.chunks));
    }
    why.join("; ")
}

/// The bowls LAVA did not succeed on, with why.
fn lava_failures(rows: &[BowlRow], success: &lava_config::SuccessThresholds) -> Vec<String> {
    rows.iter()
        .filter(|r| r.policy == "lava" && r.outcome != "success")
        .map(|r| {
            format!(
                "- {} bowl {} (seed {}): {}: {}. Ended: {}; {} attempts, {} bites, eaten {}, spilled {}, {} of {} chunks broken, {} vision errors, {} refused",
                r.setup, r.bowl, r.seed, r.outcome, why(r, success), r.ended, r.attempts, r.bites,
                pct(r.eaten_fraction), pct_fine(r.spill_fraction), r.broken, r.chunks, r.vision_errors, r.refused
            )
        })
        .collect()
}

/// The report's first paragraph: the command, the sweep, and for a merge the runs it joins.
fn produced_by(out: &mut String, rows: &[BowlRow], info: &RunInfo) {
    let joins = info.runs.iter().any(|r| *r != info.command);
    let wall = match (info.wall_s > 0.0, joins) {
        (false, _) => String::new(),
        (true, false) => format!(", {:.0} s wall time", info.wall_s),
        (true, true) => format!(", {:.0} s wall time summed over the runs", info.wall_s),
    };
    let jobs = if joins {
        format!("up to {} jobs per run", info.jobs)
    } else {
        format!("{} jobs", info.jobs)
    };
    let _ = write!(
        out,
        "Produced by `{}` (sweep seed {}, {} bowls, {jobs}{wall})",
        info.command,
        info.seed,
        rows.len(),
    );
    if joins {
        let n = info.runs.len();
        let _ = writeln!(
            out,
            " from the rows of {n} run{}:\n",
            if n == 1 { "" } else { "s" }
        );
        for r in &info.runs {
            let _ = writeln!(out, "- `{r}`");
        }
        let _ = writeln!(out);
    } else {
        let _ = write!(out, ". ");
    }
    let _ = writeln!(
        out,
        "Every figure below is computed from `bowls.csv` beside this file; `summary.csv` has them per set-up.\n"
    );
}

/// Writes `report.md` into `dir`.
pub fn write_report(
    dir: &Path,
    rows: &[BowlRow],
    info: &RunInfo,
    plots: &[std::path::PathBuf],
) -> std::io::Result<()> {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "# LAVA against its baselines, in the simulated bowl world\n"
    );
    produced_by(&mut out, rows, info);
    let _ = writeln!(
        out,
        "Success as the paper defines it (`[success]` of `config/world.toml`): the bowl cleared by bites (food left in the bowl at most the world's `cleared_fraction`), without spillage (at most {} of the food) and with at most {} broken chunks; partial: cleared with more spillage (at most {}) or breakage; failure: not cleared within the budget, or cleared by spilling. A bite is what the spoon holds at the bite-transfer pose; it leaves the world.\n",
        pct(info.success.spill_tolerance),
        info.success.max_broken,
        pct(info.success.partial_spill_max)
    );
    let _ = writeln!(
        out,
        "Time to clear is the mean ± sd over the bowls a policy cleared (a bowl not cleared ran to the budget and has no time to clear); the other columns are over all bowls.\n"
    );
    let overall = summarise(rows, |_| "all".to_owned());
    let _ = writeln!(out, "## Overall\n");
    table(&mut out, &overall, "set");
    let families = summarise(rows, |r| r.family.clone());
    let _ = writeln!(out, "\n## Per food family\n");
    table(&mut out, &families, "family");
    let _ = writeln!(out, "\n## Per set-up\n");
    let setups = summarise(rows, |r| r.setup.clone());
    table(&mut out, &setups, "set-up");
    let _ = writeln!(out, "\n## Plots\n");
    for p in plots {
        if let Some(name) = p.file_name().and_then(|n| n.to_str()) {
            let _ = writeln!(out, "![{name}]({name})");
        }
    }
    let _ = writeln!(out, "\n## Goals\n");
    let m = misses(rows, &families);
    if m.is_empty() {
        let _ = writeln!(out, "Every goal is met: LAVA >= 95 % success, and ahead of both baselines on success, spillage and breakage in every family, and on time where they clear.");
    } else {
        for line in &m {
            let _ = writeln!(out, "- {line}");
        }
    }
    let slower = slower_setups(&setups);
    if !slower.is_empty() {
        let _ = writeln!(
            out,
            "\n### Set-ups where LAVA takes longer to clear a bowl\n\nTime to clear over each policy's cleared bowls, where a baseline cleared any.\n"
        );
        for line in &slower {
            let _ = writeln!(out, "- {line}");
        }
    }
    let failures = lava_failures(rows, &info.success);
    if !failures.is_empty() {
        let _ = writeln!(out, "\n### Bowls LAVA did not succeed on\n");
        for f in &failures {
            let _ = writeln!(out, "{f}");
        }
    }
    std::fs::write(dir.join("report.md"), out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_different_spills_never_read_the_same() {
        let (a, b) = pct_spill_pair(0.00234 / 21.0, 0.00233 / 21.0);
        assert_ne!(a, b);
        assert_eq!((a.as_str(), b.as_str()), ("0.01114 %", "0.01110 %"));
        assert_eq!(
            pct_spill_pair(0.001, 0.0005),
            ("0.1000 %".to_owned(), "0.0500 %".to_owned())
        );
    }

    fn partial(spill_fraction: f64, broken: u32) -> BowlRow {
        BowlRow {
            policy: "lava".into(),
            setup: "cereal-2cm".into(),
            family: "cereal".into(),
            bowl: 0,
            seed: 1,
            outcome: "partial".into(),
            cleared: true,
            time_s: 100.0,
            attempts: 10,
            bites: 10,
            mean_bite_g: 1.0,
            eaten_fraction: 0.97,
            spill_fraction,
            chunks: 3,
            broken,
            interventions: 0,
            decisions: 10,
            vision_errors: 0,
            refused: 0,
            violations: 0,
            policy_done: false,
            ended: "the bowl is empty".into(),
            wall_s: 1.0,
            phases: Default::default(),
        }
    }

    fn info(command: &str, runs: &[&str]) -> RunInfo {
        RunInfo {
            command: command.into(),
            runs: runs.iter().map(|r| (*r).to_owned()).collect(),
            seed: 5,
            wall_s: 60.0,
            jobs: 2,
            success: lava_config::WorldConfig::default().success,
        }
    }

    #[test]
    fn a_merge_lists_its_runs_each_as_a_command_line() {
        let rows = [partial(0.0, 0)];
        let mut out = String::new();
        let run = "lava-eval run --seed 5 --out a";
        produced_by(&mut out, &rows, &info(run, &[run]));
        assert!(
            out.starts_with("Produced by `lava-eval run --seed 5 --out a` (sweep seed 5, 1 bowls, 2 jobs, 60 s wall time). Every"),
            "{out}"
        );
        let mut out = String::new();
        let runs = [run, "lava-eval run --seed 5 --policies fts --out b"];
        produced_by(&mut out, &rows, &info("lava-eval merge a b --out m", &runs));
        assert!(out.contains("(sweep seed 5, 1 bowls, up to 2 jobs per run, 60 s wall time summed over the runs) from the rows of 2 runs:\n\n- `lava-eval run --seed 5 --out a`\n- `lava-eval run --seed 5 --policies fts --out b`\n"), "{out}");
    }

    #[test]
    fn why_reads_the_runs_thresholds_not_fixed_ones() {
        let strict = lava_config::SuccessThresholds {
            spill_tolerance: 0.01,
            partial_spill_max: 0.25,
            max_broken: 0,
        };
        let lenient = lava_config::SuccessThresholds {
            spill_tolerance: 0.02,
            max_broken: 1,
            ..strict
        };
        let r = partial(0.015, 1);
        assert_eq!(
            why(&r, &strict),
            "spilled 1.50 % (tolerance 1.00 %); broke 1 of 3 chunks"
        );
        assert_eq!(why(&r, &lenient), "");
    }

    fn row(policy: &str, outcome: &str, time_s: f64, spill_fraction: f64) -> BowlRow {
        BowlRow {
            policy: policy.into(),
            outcome: outcome.into(),
            cleared: outcome != "failure",
            time_s,
            ..partial(spill_fraction, 0)
        }
    }

    #[test]
    fn a_baseline_that_spills_less_because_it_eats_less_is_named_so() {
        let fts = |spill| BowlRow {
            eaten_fraction: 0.2,
            ..row("fts", "failure", 2400.0, spill)
        };
        let rows = [row("lava", "success", 300.0, 0.0002), fts(0.0)];
        let families = summarise(&rows, |r| r.family.clone());
        assert_eq!(
            misses(&rows, &families)[1..],
            ["cereal: LAVA spills 0.0200 % of the food, more than fts's 0.0000 % (1 of its 1 bowls spilled, most cereal-2cm bowl 0: 0.02 %; fts ate 20 % of the food, LAVA 97 %)."]
        );
    }

    #[test]
    fn a_baseline_that_ate_about_as_much_is_not_said_to_have_eaten_less() {
        let low = BowlRow {
            eaten_fraction: 0.95,
            ..row("lava-low", "success", 300.0, 0.0)
        };
        let rows = [row("lava", "success", 300.0, 0.0002), low];
        assert_eq!(ate_less(&rows, "cereal", "lava-low"), "");
        assert_eq!(
            ate_less(&rows, "cereal", "fts"),
            "",
            "no fts bowls: no reason"
        );
    }

    #[test]
    fn a_set_up_where_lava_is_slower_is_listed_though_its_family_is_faster() {
        let at = |policy, setup: &str, time_s| BowlRow {
            setup: setup.into(),
            ..row(policy, "success", time_s, 0.0)
        };
        let rows = [
            at("lava", "cereal-2cm", 200.0),
            at("lava", "cereal-5.5cm", 600.0),
            at("lava-low", "cereal-2cm", 900.0),
            at("lava-low", "cereal-5.5cm", 500.0),
            BowlRow {
                cleared: false,
                ..at("fts", "cereal-5.5cm", 2400.0)
            },
        ];
        let families = summarise(&rows, |r| r.family.clone());
        assert!(!misses(&rows, &families)
            .iter()
            .any(|m| m.contains("longer")));
        assert_eq!(
            slower_setups(&summarise(&rows, |r| r.setup.clone())),
            ["cereal-5.5cm: LAVA 600 s against lava-low's 500 s (10.0 against 10.0 attempts; lava-low cleared 1 of 1)"]
        );
    }

    #[test]
    fn the_comparison_names_ties_tells_a_grain_from_none_and_times_cleared_bowls() {
        let rows = [
            row("lava", "success", 300.0, 0.0001),
            row("lava", "success", 320.0, 0.0001),
            row("lava-low", "success", 200.0, 0.00004),
            row("lava-low", "success", 240.0, 0.00004),
            row("fts", "failure", 2400.0, 0.0001),
            row("fts", "partial", 100.0, 0.0001),
        ];
        let families = summarise(&rows, |r| r.family.clone());
        assert_eq!(
            misses(&rows, &families),
            [
                "cereal: LAVA and lava-low both succeed on every bowl (a tie, not ahead).",
                "cereal: LAVA spills 0.0100 % of the food, more than lava-low's 0.0040 % (2 of its 2 bowls spilled, most cereal-2cm bowl 0: 0.01 %).",
                "cereal: LAVA takes 310 s to clear a bowl, longer than lava-low's 220 s (lava-low cleared 2: 2 succeeded, 0 partial, 0 of them with chunks broken).",
                "cereal: LAVA spills 0.0100 % of the food, as fts does (a tie, not ahead).",
                // fts's mean over all its bowls (1250 s) is longer than LAVA's; its one
                // cleared bowl (100 s) is not.
                "cereal: LAVA takes 310 s to clear a bowl, longer than fts's 100 s (fts cleared 1: 0 succeeded, 1 partial, 0 of them with chunks broken)."
            ]
        );
    }

    #[test]
    fn time_to_clear_is_over_the_cleared_bowls_and_a_dash_when_none() {
        let rows = [
            row("lava", "success", 300.0, 0.0),
            row("lava", "success", 320.0, 0.0),
            row("lava-low", "partial", 200.0, 0.02),
            row("lava-low", "failure", 2400.0, 0.0),
            row("fts", "failure", 2400.0, 0.0),
        ];
        let cells: Vec<(String, String)> = summarise(&rows, |r| r.family.clone())
            .iter()
            .map(|s| (s.policy.clone(), time_to_clear(s)))
            .collect();
        let cell = |p: &str| cells.iter().find(|(q, _)| q == p).map(|(_, c)| c.as_str());
        assert_eq!(cell("lava"), Some("310 ± 14"));
        assert_eq!(cell("lava-low"), Some("200 ± 0 (1 cleared)"));
        assert_eq!(cell("fts"), Some("— (none cleared)"));
    }

    #[test]
    fn a_run_without_baselines_does_not_meet_the_comparison_goals() {
        let mut ok = partial(0.0, 0);
        ok.outcome = "success".into();
        let rows = [ok];
        let families = summarise(&rows, |r| r.family.clone());
        assert_eq!(
            misses(&rows, &families),
            [
                "No lava-low bowls in this run: LAVA is not compared with it.",
                "No fts bowls in this run: LAVA is not compared with it."
            ]
        );
    }
}
