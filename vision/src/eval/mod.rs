//! `lava-vision eval --dataset DIR`: each network's accuracy on a dataset `lava-sim dataset`
//! wrote (with seeds never used in training), through the same `ort` sessions and OpenCV
//! preprocessing the product runs. Definitions of the figures: [`metrics`].
//!
//! Owns [`evaluate`] and [`EvalReport`]. Invariants: every image of the dataset is evaluated
//! once; an image that cannot be read or run stops the evaluation with an error that names it.

pub mod dataset;
pub mod metrics;
pub mod record;

use crate::nets::{InferError, LazyNetworks};
use crate::preprocess::{FrameError, Image};
use crate::runtime::ModelLoadError;
use dataset::{Dataset, DatasetError};
use metrics::{is_chunk, mask_iou, Counts, Mean, MIN_CHUNK_AREA_PX};
use serde::Serialize;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// An evaluation that could not finish.
#[derive(Debug, Error)]
pub enum EvalError {
    /// The dataset is unreadable.
    #[error(transparent)]
    Dataset(#[from] DatasetError),
    /// The network the dataset needs cannot be loaded.
    #[error(transparent)]
    Model(#[from] ModelLoadError),
    /// An image is unreadable.
    #[error(transparent)]
    Frame(#[from] FrameError),
    /// A network failed on an image.
    #[error("{image}: {source}")]
    Infer {
        /// The image.
        image: PathBuf,
        /// Why.
        source: InferError,
    },
}

/// The figures of one dataset.
#[derive(Debug, Clone, Serialize, PartialEq)]
#[serde(tag = "network", rename_all = "lowercase")]
pub enum EvalReport {
    /// ScoopNet.
    ScoopNet {
        /// Images.
        images: usize,
        /// Correct primitive decisions.
        accuracy: f64,
        /// Per food kind: (kind, correct, total).
        per_kind: Vec<(String, usize, usize)>,
    },
    /// DepthNet.
    DepthNet {
        /// Images.
        images: usize,
        /// Estimate in the right bin.
        bin_accuracy: f64,
        /// Mean absolute error against the measured level, m.
        mae_m: f64,
    },
    /// TargetNet.
    TargetNet {
        /// Images.
        images: usize,
        /// Ground-truth chunk instances.
        chunks: usize,
        /// Fraction of them detected at mask IoU >= 0.5.
        chunk_detection: f64,
        /// Mean mask IoU of the detected ones.
        matched_iou: f64,
        /// Mean best bowl mask IoU.
        bowl_iou: f64,
    },
}

impl EvalReport {
    /// One line for people.
    pub fn summary(&self) -> String {
        match self {
            EvalReport::ScoopNet {
                images, accuracy, ..
            } => format!("scoopnet: accuracy {:.1} % over {images} images", accuracy * 100.0),
            EvalReport::DepthNet {
                images,
                bin_accuracy,
                mae_m,
            } => format!(
                "depthnet: right depth bin {:.1} % over {images} images, MAE {:.1} mm",
                bin_accuracy * 100.0,
                mae_m * 1000.0
            ),
            EvalReport::TargetNet {
                images,
                chunks,
                chunk_detection,
                matched_iou,
                bowl_iou,
            } => format!(
                "targetnet: chunk instances detected {:.1} % of {chunks} over {images} images, mask IoU {:.3}, bowl IoU {:.3}",
                chunk_detection * 100.0,
                matched_iou,
                bowl_iou
            ),
        }
    }
}

fn infer(image: &Path) -> impl Fn(InferError) -> EvalError + '_ {
    move |source| EvalError::Infer {
        image: image.to_owned(),
        source,
    }
}

/// Evaluates the network the dataset in `dir` is for; `progress` shows a bar.
pub fn evaluate(
    nets: &mut LazyNetworks<'_>,
    dir: &Path,
    progress: bool,
) -> Result<EvalReport, EvalError> {
    let data = Dataset::read(dir)?;
    let bar = if progress {
        indicatif::ProgressBar::new(data.len() as u64)
    } else {
        indicatif::ProgressBar::hidden()
    };
    let report = match data {
        Dataset::ScoopNet(samples) => {
            let mut all = Counts::default();
            let mut kinds: Vec<(String, Counts)> = Vec::new();
            let net = nets.scoopnet()?;
            for s in &samples {
                let img = Image::read(&s.image)?;
                let d = net.decide(&img).map_err(infer(&s.image))?;
                let hit = d.deep == s.deep;
                all.add(hit);
                match kinds.iter_mut().find(|(k, _)| *k == s.kind) {
                    Some((_, c)) => c.add(hit),
                    None => {
                        let mut c = Counts::default();
                        c.add(hit);
                        kinds.push((s.kind.clone(), c));
                    }
                }
                bar.inc(1);
            }
            EvalReport::ScoopNet {
                images: all.total,
                accuracy: all.ratio(),
                per_kind: kinds
                    .into_iter()
                    .map(|(k, c)| (k, c.hits, c.total))
                    .collect(),
            }
        }
        Dataset::DepthNet(samples) => {
            let mut bins = Counts::default();
            let mut mae = Mean::default();
            let net = nets.depthnet()?;
            for s in &samples {
                let img = Image::read(&s.image)?;
                let e = net.estimate(&img).map_err(infer(&s.image))?;
                bins.add((e.bin_m - s.fill_m).abs() < 1e-6);
                mae.add((e.h_m as f64 - s.h_m).abs());
                bar.inc(1);
            }
            EvalReport::DepthNet {
                images: bins.total,
                bin_accuracy: bins.ratio(),
                mae_m: mae.value(),
            }
        }
        Dataset::TargetNet(samples) => {
            let mut found = Counts::default();
            let mut iou = Mean::default();
            let mut bowl = Mean::default();
            let net = nets.targetnet()?;
            for s in &samples {
                let img = Image::read(&s.image)?;
                let dets = net.detect(&img).map_err(infer(&s.image))?;
                for t in &s.instances {
                    if t.class == "bowl" {
                        let best = dets
                            .iter()
                            .filter(|d| d.class == "bowl")
                            .map(|d| mask_iou(&d.mask, &t.mask))
                            .fold(0.0, f64::max);
                        bowl.add(best);
                    } else if is_chunk(&t.class)
                        && t.mask.iter().filter(|m| **m).count() >= MIN_CHUNK_AREA_PX
                    {
                        let best = dets
                            .iter()
                            .filter(|d| is_chunk(&d.class))
                            .map(|d| mask_iou(&d.mask, &t.mask))
                            .fold(0.0, f64::max);
                        found.add(best >= 0.5);
                        if best >= 0.5 {
                            iou.add(best);
                        }
                    }
                }
                bar.inc(1);
            }
            EvalReport::TargetNet {
                images: samples.len(),
                chunks: found.total,
                chunk_detection: found.ratio(),
                matched_iou: iou.value(),
                bowl_iou: bowl.value(),
            }
        }
    };
    bar.finish_and_clear();
    Ok(report)
}
