//! Reading and validating demonstrations listed in a manifest.
//!
//! Owns [`read_demo_csv`], [`load_demo_set`] and [`DemoSet`]. Invariants:
//! * the CSV header is exactly `t,q0,q1,q2,q3,q4,q5` (surrounding whitespace
//!   and a trailing `\r` tolerated), blank lines are skipped;
//! * every accepted file satisfies the [`Demonstration`] invariants; the first
//!   violation is returned as a [`DemoError`] naming file and line;
//! * a [`DemoSet`] holds at least [`MIN_DEMOS_PER_FAMILY`] demonstrations of
//!   every family it contains, and all demos of a family share one bowl pose
//!   (a joint-space median is only meaningful for a fixed bowl).
//!
//! Reading never writes anything.

use crate::demo_error::DemoError;
use crate::demonstration::Demonstration;
use crate::family::TrajectoryFamily;
use crate::manifest::Manifest;
use std::collections::BTreeMap;
use std::fs;
use std::path::{Path, PathBuf};

/// The CSV header every demonstration starts with.
pub const CSV_HEADER: &str = "t,q0,q1,q2,q3,q4,q5";
/// Fewest demonstrations of one family that the median is fitted on.
pub const MIN_DEMOS_PER_FAMILY: usize = 3;
/// Fewest samples in one demonstration.
pub const MIN_SAMPLES: usize = 2;
/// Largest bowl-pose difference (m or rad) tolerated within one family.
pub const BOWL_POSE_TOLERANCE: f64 = 1e-3;

/// Samples of one CSV file: times and joints.
pub type Samples = (Vec<f64>, Vec<[f64; 6]>);

/// Read one demonstration CSV and check its invariants.
pub fn read_demo_csv(path: &Path) -> Result<Samples, DemoError> {
    let file = || path.to_path_buf();
    let text = fs::read_to_string(path).map_err(|source| DemoError::Io {
        file: file(),
        source,
    })?;
    let mut lines = text.lines().enumerate();
    let header = lines.next().map(|(_, l)| l.trim()).unwrap_or("");
    if header != CSV_HEADER {
        return Err(DemoError::BadHeader {
            file: file(),
            line: 1,
            found: header.to_string(),
        });
    }
    let mut times = Vec::new();
    let mut joints = Vec::new();
    for (index, raw) in lines {
        let line = index + 1;
        let row = raw.trim();
        if row.is_empty() {
            continue;
        }
        let mut values = [0.0f64; 7];
        let mut count = 0;
        for (c, cell) in row.split(',').enumerate() {
            count += 1;
            let Some(slot) = values.get_mut(c) else {
                continue;
            };
            let cell = cell.trim();
            let v: f64 = cell.parse().map_err(|_| DemoError::NotANumber {
                file: file(),
                line,
                column: c + 1,
                text: cell.to_string(),
            })?;
            if !v.is_finite() {
                return Err(DemoError::NonFinite {
                    file: file(),
                    line,
                    column: c + 1,
                    value: v,
                });
            }
            *slot = v;
        }
        if count != 7 {
            return Err(DemoError::WrongColumnCount {
                file: file(),
                line,
                expected: 7,
                found: count,
            });
        }
        let [t, q @ ..] = values;
        if let Some(&previous) = times.last() {
            if t <= previous {
                return Err(DemoError::TimeNotIncreasing {
                    file: file(),
                    line,
                    t,
                    previous,
                });
            }
        }
        times.push(t);
        joints.push(q);
    }
    if times.len() < MIN_SAMPLES {
        return Err(DemoError::TooFewSamples {
            file: file(),
            found: times.len(),
            min: MIN_SAMPLES,
        });
    }
    Ok((times, joints))
}

/// Every demonstration of a manifest, grouped by family.
#[derive(Debug, Clone)]
pub struct DemoSet {
    /// The manifest they were listed in.
    pub manifest: PathBuf,
    /// Demonstrations per family, in manifest order.
    pub families: BTreeMap<TrajectoryFamily, Vec<Demonstration>>,
}

/// Read a manifest and every CSV it lists, validating everything.
pub fn load_demo_set(manifest_path: &Path) -> Result<DemoSet, DemoError> {
    let manifest = Manifest::load(manifest_path)?;
    if manifest.demos.is_empty() {
        return Err(DemoError::EmptyManifest {
            file: manifest_path.to_path_buf(),
        });
    }
    let mut families: BTreeMap<TrajectoryFamily, Vec<Demonstration>> = BTreeMap::new();
    for (i, entry) in manifest.demos.iter().enumerate() {
        let path = Manifest::resolve(manifest_path, entry);
        let (times, joints) = read_demo_csv(&path)?;
        let group = families.entry(entry.meta.family).or_default();
        if let Some(first) = group.first() {
            let diff = first
                .entry
                .meta
                .bowl_pose
                .max_difference(&entry.meta.bowl_pose);
            if diff > BOWL_POSE_TOLERANCE {
                return Err(DemoError::BadEntry {
                    file: manifest_path.to_path_buf(),
                    line: Manifest::entry_line(manifest_path, i),
                    entry: i,
                    what: format!(
                        "bowl_pose differs by {diff:.4} from the family's first demo \
                         (a joint-space median needs one bowl pose per family)"
                    ),
                });
            }
        }
        group.push(Demonstration {
            path,
            entry: entry.clone(),
            times,
            joints,
        });
    }
    for (&family, demos) in &families {
        if demos.len() < MIN_DEMOS_PER_FAMILY {
            return Err(DemoError::TooFewDemos {
                file: manifest_path.to_path_buf(),
                family,
                found: demos.len(),
                min: MIN_DEMOS_PER_FAMILY,
            });
        }
    }
    Ok(DemoSet {
        manifest: manifest_path.to_path_buf(),
        families,
    })
}
