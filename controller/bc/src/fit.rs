//! Fitting the nominal trajectory of each family: align, stack, median.
//!
//! Owns [`fit_library`], [`fit_demo_set`], [`demo_matrix`], [`FitConfig`] and
//! [`FitReport`]. Invariants:
//! * every family is fitted on its demos trimmed of rest and resampled to
//!   exactly `cfg.samples` points on normalised time (see [`crate::resample`]);
//! * the joint-space median is converted to tip poses in the bowl frame with
//!   the configured spoon tool and the family's bowl pose;
//! * [`fit_library`] validates all input before it writes the library, and
//!   writes it atomically: on error nothing is written.

use crate::demo_reader::{load_demo_set, DemoSet};
use crate::demonstration::Demonstration;
use crate::error::BcError;
use crate::family::TrajectoryFamily;
use crate::library::{FamilyTrajectory, FitStats, TipPose, TrajectoryLibrary, LIBRARY_VERSION};
use crate::resample::{resample_normalised, trim_rest};
use crate::spoon::SpoonTool;
use crate::weiszfeld::{geometric_median, WeiszfeldConfig};
use lava_kinematics::Ur5e;
use std::path::{Path, PathBuf};

/// How to trim motionless head and tail samples (see [`trim_rest`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrimConfig {
    /// Difference window (samples).
    pub window: usize,
    /// Absolute speed floor (rad/s).
    pub min_speed: f64,
    /// Fraction of the demo's peak speed.
    pub fraction: f64,
}

impl Default for TrimConfig {
    fn default() -> Self {
        Self {
            window: 10,
            min_speed: 0.01,
            fraction: 0.03,
        }
    }
}

/// Fitting parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FitConfig {
    /// Samples per nominal trajectory (N).
    pub samples: usize,
    /// Weiszfeld stopping rule (ε in rad over `R^(N×6)`).
    pub weiszfeld: WeiszfeldConfig,
    /// Spoon tip for the tip-pose output.
    pub tool: SpoonTool,
    /// Rest trimming; `None` keeps the recordings whole.
    pub trim: Option<TrimConfig>,
}

impl Default for FitConfig {
    fn default() -> Self {
        Self {
            samples: 200,
            weiszfeld: WeiszfeldConfig {
                epsilon: 1e-8,
                max_iterations: 5000,
            },
            tool: SpoonTool::default(),
            trim: Some(TrimConfig::default()),
        }
    }
}

/// Fit outcome of one family, for reporting.
#[derive(Debug, Clone, PartialEq)]
pub struct FamilyFitReport {
    /// Family.
    pub family: TrajectoryFamily,
    /// Demonstrations used.
    pub demos: usize,
    /// Weiszfeld statistics.
    pub stats: FitStats,
    /// Median demo duration (s).
    pub duration_s: f64,
    /// RMS joint distance (rad) of the median to each demo, per sample.
    pub rms_distance_per_demo: Vec<f64>,
}

/// What [`fit_library`] did.
#[derive(Debug, Clone, PartialEq)]
pub struct FitReport {
    /// Where the library was written (empty for in-memory fits).
    pub library: PathBuf,
    /// One entry per family.
    pub families: Vec<FamilyFitReport>,
}

/// A demo trimmed and resampled to `n` samples.
pub fn aligned_demo(demo: &Demonstration, n: usize, trim: Option<TrimConfig>) -> Vec<[f64; 6]> {
    let range = match trim {
        Some(t) => trim_rest(&demo.times, &demo.joints, t.window, t.min_speed, t.fraction),
        None => 0..demo.times.len(),
    };
    let times = demo.times.get(range.clone()).unwrap_or(&demo.times);
    let joints = demo.joints.get(range).unwrap_or(&demo.joints);
    resample_normalised(times, joints, n)
}

/// The `demos × (n·6)` row-major matrix the median is taken over.
pub fn demo_matrix(demos: &[Demonstration], n: usize, trim: Option<TrimConfig>) -> Vec<f64> {
    let mut data = Vec::with_capacity(demos.len() * n * 6);
    for d in demos {
        data.extend(aligned_demo(d, n, trim).iter().flatten());
    }
    data
}

fn median_of(values: &mut [f64]) -> f64 {
    values.sort_by(f64::total_cmp);
    let n = values.len();
    match n {
        0 => 0.0,
        _ if n % 2 == 1 => values.get(n / 2).copied().unwrap_or(0.0),
        _ => {
            let a = values.get(n / 2 - 1).copied().unwrap_or(0.0);
            let b = values.get(n / 2).copied().unwrap_or(0.0);
            0.5 * (a + b)
        }
    }
}

fn trimmed_duration(demo: &Demonstration, trim: Option<TrimConfig>) -> f64 {
    let range = match trim {
        Some(t) => trim_rest(&demo.times, &demo.joints, t.window, t.min_speed, t.fraction),
        None => 0..demo.times.len(),
    };
    match (
        demo.times.get(range.start),
        range.end.checked_sub(1).and_then(|e| demo.times.get(e)),
    ) {
        (Some(a), Some(b)) if b > a => b - a,
        _ => demo.duration(),
    }
}

/// Fit one family's demos.
pub fn fit_family(
    family: TrajectoryFamily,
    demos: &[Demonstration],
    cfg: &FitConfig,
) -> Result<(FamilyTrajectory, FamilyFitReport), BcError> {
    let n = cfg.samples.max(2);
    let dim = n * 6;
    let data = demo_matrix(demos, n, cfg.trim);
    let result = geometric_median(&data, dim, &cfg.weiszfeld)
        .map_err(|source| BcError::Median { family, source })?;
    let joints: Vec<[f64; 6]> = result
        .median
        .chunks_exact(6)
        .map(|c| {
            let mut q = [0.0; 6];
            q.copy_from_slice(c);
            q
        })
        .collect();
    let bowl_pose = demos
        .first()
        .map(|d| d.entry.meta.bowl_pose)
        .unwrap_or_default();
    let bowl_inv = bowl_pose.to_isometry().inverse();
    let arm = Ur5e::with_tool(cfg.tool.to_isometry());
    let tip_in_bowl = joints
        .iter()
        .map(|q| TipPose::from_isometry(&(bowl_inv * arm.tool_pose(q))))
        .collect();
    let duration_s = median_of(
        &mut demos
            .iter()
            .map(|d| trimmed_duration(d, cfg.trim))
            .collect::<Vec<_>>(),
    );
    let food_depth_m = median_of(
        &mut demos
            .iter()
            .map(|d| d.entry.meta.food_depth_m)
            .collect::<Vec<_>>(),
    );
    let rms_distance_per_demo = data
        .chunks_exact(dim)
        .map(|row| {
            let ss: f64 = row
                .iter()
                .zip(&result.median)
                .map(|(a, b)| (a - b) * (a - b))
                .sum();
            (ss / n as f64).sqrt()
        })
        .collect();
    let stats = FitStats {
        iterations: result.iterations,
        final_step: result.final_step,
        converged: result.converged,
        objective: result.objective,
        vardi_zhang_steps: result.vardi_zhang_steps,
        epsilon: cfg.weiszfeld.epsilon,
    };
    let trajectory = FamilyTrajectory {
        family,
        demos: demos.len(),
        duration_s,
        food_depth_m,
        bowl_pose,
        joints,
        tip_in_bowl,
        fit: stats,
    };
    let report = FamilyFitReport {
        family,
        demos: demos.len(),
        stats,
        duration_s,
        rms_distance_per_demo,
    };
    Ok((trajectory, report))
}

/// Fit every family of an already loaded demo set (nothing is written).
pub fn fit_demo_set(
    set: &DemoSet,
    cfg: &FitConfig,
) -> Result<(TrajectoryLibrary, FitReport), BcError> {
    let mut library = TrajectoryLibrary {
        version: LIBRARY_VERSION,
        samples: cfg.samples.max(2),
        tool: cfg.tool,
        families: Vec::new(),
    };
    let mut report = FitReport {
        library: PathBuf::new(),
        families: Vec::new(),
    };
    for (&family, demos) in &set.families {
        let (trajectory, family_report) = fit_family(family, demos, cfg)?;
        library.families.push(trajectory);
        report.families.push(family_report);
    }
    Ok((library, report))
}

/// Fit a library in memory on `per_family` generated demos of every family (nothing is read
/// or written): what tests and benchmarks plan with.
pub fn fit_generated(
    seed: u64,
    per_family: usize,
    generator: &crate::generator::GeneratorConfig,
    cfg: &FitConfig,
) -> Result<TrajectoryLibrary, BcError> {
    let mut library = TrajectoryLibrary {
        version: LIBRARY_VERSION,
        samples: cfg.samples.max(2),
        tool: cfg.tool,
        families: Vec::new(),
    };
    for family in TrajectoryFamily::ALL {
        let demos: Vec<Demonstration> =
            crate::generator::generate_family(family, seed, per_family, generator)?
                .into_iter()
                .map(Demonstration::from)
                .collect();
        library.families.push(fit_family(family, &demos, cfg)?.0);
    }
    Ok(library)
}

/// Read `manifest`, fit every family, write the library to `out`.
///
/// All input is validated first; on any error nothing is written.
pub fn fit_library(manifest: &Path, out: &Path, cfg: &FitConfig) -> Result<FitReport, BcError> {
    let set = load_demo_set(manifest)?;
    let (library, mut report) = fit_demo_set(&set, cfg)?;
    library.save(out)?;
    report.library = out.to_path_buf();
    Ok(report)
}
