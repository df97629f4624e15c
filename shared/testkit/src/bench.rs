//! Benchmark measurements and their report.
//!
//! Every benchmark binary collects [`Measurement`]s and calls [`write_report`], which prints a
//! line per measurement and writes `$LAVA_BENCH_DIR/<bench>.json` (default `out/bench/`,
//! relative to the workspace root) as an array of
//! `{"bench", "metric", "value", "unit", "baseline", "ratio", "note"}` objects. Figures are
//! reported as ratios against a baseline measured in the same run wherever there is one: the
//! machines this runs on are shared and noisy.

use std::path::PathBuf;
use std::time::Instant;

/// One figure.
#[derive(Debug, Clone, PartialEq)]
pub struct Measurement {
    /// What was measured.
    pub metric: String,
    /// The figure.
    pub value: f64,
    /// Its unit.
    pub unit: String,
    /// The baseline's figure in the same unit, if there is one.
    pub baseline: Option<f64>,
    /// Free text: what the baseline is, counts, conditions.
    pub note: String,
    /// A ratio measured otherwise than value / baseline (the median of per-round ratios).
    pub measured_ratio: Option<f64>,
}

impl Measurement {
    /// A figure without a baseline.
    pub fn new(metric: impl Into<String>, value: f64, unit: impl Into<String>) -> Self {
        Measurement {
            metric: metric.into(),
            value,
            unit: unit.into(),
            baseline: None,
            note: String::new(),
            measured_ratio: None,
        }
    }

    /// Adds a baseline figure.
    pub fn against(mut self, baseline: f64) -> Self {
        self.baseline = Some(baseline);
        self
    }

    /// Adds a baseline figure and the ratio measured against it (e.g. the median of the
    /// per-round ratios, which is not the ratio of the medians).
    pub fn against_ratio(mut self, baseline: f64, ratio: f64) -> Self {
        self.baseline = Some(baseline);
        self.measured_ratio = Some(ratio);
        self
    }

    /// Adds a note.
    pub fn note(mut self, note: impl Into<String>) -> Self {
        self.note = note.into();
        self
    }

    /// The measured ratio if there is one, else value / baseline.
    pub fn ratio(&self) -> Option<f64> {
        self.measured_ratio
            .or_else(|| self.baseline.filter(|b| *b != 0.0).map(|b| self.value / b))
    }
}

/// Mean nanoseconds per call of `f` over `iters` calls (after `iters / 10` warm-up calls).
pub fn ns_per_iter(iters: u64, mut f: impl FnMut()) -> f64 {
    for _ in 0..iters / 10 {
        f();
    }
    let t = Instant::now();
    for _ in 0..iters {
        f();
    }
    t.elapsed().as_nanos() as f64 / iters as f64
}

/// The `p`-th percentile (0..=100) of `samples` (sorted in place).
pub fn percentile(samples: &mut [f64], p: f64) -> f64 {
    if samples.is_empty() {
        return f64::NAN;
    }
    samples.sort_by(f64::total_cmp);
    let rank = ((p / 100.0) * (samples.len() - 1) as f64).round() as usize;
    samples[rank.min(samples.len() - 1)]
}

fn json_string(s: &str) -> String {
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            c if (c as u32) < 0x20 => out.push_str(&format!("\\u{:04x}", c as u32)),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

fn json_number(x: Option<f64>) -> String {
    match x {
        Some(v) if v.is_finite() => format!("{v}"),
        _ => "null".to_owned(),
    }
}

/// Where reports go: `$LAVA_BENCH_DIR`, else `out/bench` under the workspace root.
pub fn report_dir() -> PathBuf {
    std::env::var_os("LAVA_BENCH_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../out/bench"))
}

/// Prints the measurements and writes `<bench>.json`.
pub fn write_report(bench: &str, measurements: &[Measurement]) -> std::io::Result<PathBuf> {
    let mut json = String::from("[\n");
    for (i, m) in measurements.iter().enumerate() {
        let ratio = m.ratio().map_or(String::new(), |r| {
            format!(" (x{r:.3} of baseline {:.3})", m.baseline.unwrap_or(0.0))
        });
        println!(
            "{bench:>10} | {:<48} {:>14.3} {:<8}{ratio} {}",
            m.metric, m.value, m.unit, m.note
        );
        json.push_str(&format!(
            "  {{\"bench\": {}, \"metric\": {}, \"value\": {}, \"unit\": {}, \"baseline\": {}, \"ratio\": {}, \"note\": {}}}{}\n",
            json_string(bench),
            json_string(&m.metric),
            json_number(Some(m.value)),
            json_string(&m.unit),
            json_number(m.baseline),
            json_number(m.ratio()),
            json_string(&m.note),
            if i + 1 == measurements.len() { "" } else { "," }
        ));
    }
    json.push_str("]\n");
    let dir = report_dir();
    std::fs::create_dir_all(&dir)?;
    let path = dir.join(format!("{bench}.json"));
    std::fs::write(&path, json)?;
    Ok(path)
}
