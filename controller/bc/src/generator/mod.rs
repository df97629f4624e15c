//! Synthetic, human-like kinesthetic demonstrations for both families.
//!
//! Owns [`generate_demos`], [`generate_family`], [`GeneratorConfig`] and
//! [`GenerateReport`]. Each demonstration is written in the bowl frame as
//! spoon-tip poses (approach, descend to depth, stroke, lift — see
//! [`nominal`]), varied by a [`variation::HumanVariation`], sampled at
//! 500 Hz, moved into the base frame through the bowl pose and converted to
//! joints by the UR5e IK (nearest to the previous sample, starting from the
//! "tool down" home posture). Invariants: the output depends only on the
//! seed and the configuration (ChaCha8, one stream per family and demo); all
//! demonstrations are generated and checked in memory before anything is
//! written; the output directory's `manifest.toml` is replaced.

pub mod nominal;
pub mod variation;

use crate::bowl::BowlPose;
use crate::demo_writer::DemoWriter;
use crate::demonstration::Demonstration;
use crate::error::BcError;
use crate::family::TrajectoryFamily;
use crate::manifest::{DemoMetadata, ManifestEntry};
use crate::spoon::{spoon_orientation, SpoonTool};
use crate::waypoint_path::WaypointPath;
use lava_kinematics::Ur5e;
use nalgebra::{Isometry3, Translation3, Vector3};
use nominal::nominal_waypoints;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::fs;
use std::path::{Path, PathBuf};
use variation::HumanVariation;

/// Sample rate of recorded (and generated) demonstrations.
pub const SAMPLE_RATE_HZ: f64 = 500.0;

/// UR5e "tool down" home posture, the IK seed of every demo.
pub const HOME_JOINTS: [f64; 6] = [
    0.0,
    -std::f64::consts::FRAC_PI_2,
    std::f64::consts::FRAC_PI_2,
    -std::f64::consts::FRAC_PI_2,
    -std::f64::consts::FRAC_PI_2,
    0.0,
];

/// Generator settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GeneratorConfig {
    /// Bowl pose in the base frame.
    pub bowl_pose: BowlPose,
    /// Spoon tip.
    pub tool: SpoonTool,
    /// Probability that a demo is an outlier.
    pub outlier_probability: f64,
    /// Food depth range of direct-scoop demos (m).
    pub direct_depth_range: (f64, f64),
    /// Height of the tofu target for wall-guided demos (m).
    pub wall_food_depth: f64,
}

impl Default for GeneratorConfig {
    fn default() -> Self {
        Self {
            bowl_pose: BowlPose::default(),
            tool: SpoonTool::default(),
            outlier_probability: 0.08,
            direct_depth_range: (0.03, 0.05),
            wall_food_depth: 0.025,
        }
    }
}

/// One generated demonstration, in memory.
#[derive(Debug, Clone, PartialEq)]
pub struct GeneratedDemo {
    /// File name the demo is written under.
    pub file: PathBuf,
    /// Metadata for the manifest.
    pub meta: DemoMetadata,
    /// Whether it was drawn as an outlier.
    pub outlier: bool,
    /// Sample times (s).
    pub times: Vec<f64>,
    /// Joints (rad).
    pub joints: Vec<[f64; 6]>,
}

impl From<GeneratedDemo> for Demonstration {
    /// The demo as if read back from its file (its path is the file name it would have).
    fn from(g: GeneratedDemo) -> Self {
        Demonstration {
            path: g.file.clone(),
            entry: ManifestEntry {
                file: g.file,
                meta: g.meta,
            },
            times: g.times,
            joints: g.joints,
        }
    }
}

/// What [`generate_demos`] wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct GenerateReport {
    /// The manifest.
    pub manifest: PathBuf,
    /// Demos written per family.
    pub per_family: usize,
    /// Files drawn as outliers.
    pub outliers: Vec<PathBuf>,
    /// Total samples written.
    pub samples: usize,
}

fn stream_seed(seed: u64, family: TrajectoryFamily, demo: usize) -> u64 {
    let f = match family {
        TrajectoryFamily::WallGuidedScoop => 1u64,
        TrajectoryFamily::DirectScoop => 2u64,
    };
    seed ^ (f << 56) ^ (demo as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15)
}

/// Generate `count` demonstrations of one family (nothing is written).
pub fn generate_family(
    family: TrajectoryFamily,
    seed: u64,
    count: usize,
    cfg: &GeneratorConfig,
) -> Result<Vec<GeneratedDemo>, BcError> {
    let arm = Ur5e::with_tool(cfg.tool.to_isometry());
    let base_t_bowl = cfg.bowl_pose.to_isometry();
    let mut demos = Vec::with_capacity(count);
    for index in 0..count {
        let mut rng = ChaCha8Rng::seed_from_u64(stream_seed(seed, family, index));
        let food_depth_m = match family {
            TrajectoryFamily::WallGuidedScoop => cfg.wall_food_depth,
            TrajectoryFamily::DirectScoop => {
                let (lo, hi) = cfg.direct_depth_range;
                if hi > lo {
                    rng.gen_range(lo..hi)
                } else {
                    lo
                }
            }
        };
        let nominal = nominal_waypoints(family, food_depth_m);
        let variation = HumanVariation::draw(&mut rng, nominal.len(), cfg.outlier_probability);
        let path = WaypointPath::new(variation.apply(&nominal), variation.overlap);
        let total = variation.rest_before + path.duration() + variation.rest_after;
        let samples = (total * SAMPLE_RATE_HZ).ceil() as usize + 1;
        let mut times = Vec::with_capacity(samples);
        let mut joints = Vec::with_capacity(samples);
        let mut previous = HOME_JOINTS;
        for k in 0..samples {
            let t = k as f64 / SAMPLE_RATE_HZ;
            let tp = t - variation.rest_before;
            let moving = (0.0..=path.duration()).contains(&tp);
            let p = path.at(tp);
            let [dx, dy, dz, dpitch] = variation.tremor_at(t, if moving { 1.0 } else { 0.2 });
            let position = p.position + Vector3::new(dx, dy, dz);
            let tip_in_bowl = Isometry3::from_parts(
                Translation3::from(position),
                spoon_orientation(p.yaw, p.pitch + dpitch),
            );
            let q = arm
                .inverse_tool(&(base_t_bowl * tip_in_bowl), &previous)
                .map_err(|source| BcError::Generate {
                    family,
                    demo: index,
                    sample: k,
                    source,
                })?;
            times.push(t);
            joints.push(q);
            previous = q;
        }
        demos.push(GeneratedDemo {
            file: PathBuf::from(format!("{}_{index:03}.csv", family.name())),
            meta: DemoMetadata {
                family,
                food: match family {
                    TrajectoryFamily::WallGuidedScoop => "tofu".into(),
                    TrajectoryFamily::DirectScoop => "cereal".into(),
                },
                food_depth_m,
                bowl_pose: cfg.bowl_pose,
            },
            outlier: variation.outlier,
            times,
            joints,
        });
    }
    Ok(demos)
}

/// Generate `per_family` demos of every family into `out_dir` (+ `manifest.toml`).
pub fn generate_demos(
    out_dir: &Path,
    seed: u64,
    per_family: usize,
) -> Result<GenerateReport, BcError> {
    generate_demos_with(out_dir, seed, per_family, &GeneratorConfig::default())
}

/// [`generate_demos`] with an explicit configuration.
pub fn generate_demos_with(
    out_dir: &Path,
    seed: u64,
    per_family: usize,
    cfg: &GeneratorConfig,
) -> Result<GenerateReport, BcError> {
    let mut all = Vec::new();
    for family in TrajectoryFamily::ALL {
        all.extend(generate_family(family, seed, per_family, cfg)?);
    }
    fs::create_dir_all(out_dir).map_err(|source| BcError::Io {
        path: out_dir.to_path_buf(),
        source,
    })?;
    let manifest = out_dir.join("manifest.toml");
    if manifest.exists() {
        fs::remove_file(&manifest).map_err(|source| BcError::Io {
            path: manifest.clone(),
            source,
        })?;
    }
    let mut report = GenerateReport {
        manifest: manifest.clone(),
        per_family,
        outliers: Vec::new(),
        samples: 0,
    };
    for demo in &all {
        let mut writer = DemoWriter::create(&manifest, &demo.file, demo.meta.clone())?;
        for (t, q) in demo.times.iter().zip(&demo.joints) {
            writer.push(*t, q)?;
        }
        report.samples += writer.samples();
        writer.finish()?;
        if demo.outlier {
            report.outliers.push(demo.file.clone());
        }
    }
    Ok(report)
}
