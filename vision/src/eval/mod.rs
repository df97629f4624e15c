//! `lava-vision eval --dataset DIR`: each network's accuracy on a dataset `lava-sim dataset`
//! wrote (with seeds never used in training), through the same `ort` sessions and OpenCV
//! preprocessing the product runs. Definitions of the figures: [`metrics`].
//!
//! Owns [`evaluate`] and [`EvalReport`]. Invariants: every image of the dataset is evaluated
//! once; an image that cannot be read or run stops the evaluation with an error that names it.

pub mod dataset;
pub mod matching;
pub mod metrics;
pub mod record;
pub mod targetnet;

use crate::nets::{InferError, LazyNetworks};
use crate::preprocess::{FrameError, Image};
use crate::runtime::ModelLoadError;
use dataset::{Dataset, DatasetError};
use metrics::{Counts, Mean};
use serde::Serialize;
use std::path::{Path, PathBuf};
use targetnet::{ClassFigures, ImageTruth, TargetTally};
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
        /// Estimate in the right bin (the served fill), over the bowls as served.
        bin_accuracy: f64,
        /// Mean absolute error against the measured level, m, over every image.
        mae_m: f64,
        /// Part-eaten bowls among the images.
        part_eaten: usize,
        /// Mean absolute error over the part-eaten bowls, m (0 without any).
        mae_part_eaten_m: f64,
    },
    /// TargetNet (definitions: [`targetnet`]).
    TargetNet {
        /// Images.
        images: usize,
        /// The card's score threshold the detections passed.
        score_threshold: f32,
        /// Counted ground-truth chunk instances (tofu, fruit).
        chunks: usize,
        /// Chunk detections matched one to one at mask IoU >= 0.5.
        chunk_true_positives: usize,
        /// Chunk detections matched to nothing.
        chunk_false_positives: usize,
        /// tp / (tp + fp).
        chunk_precision: f64,
        /// tp / chunks.
        chunk_recall: f64,
        /// Harmonic mean of the two.
        chunk_f1: f64,
        /// Chunks matched by a detection of their own class, over the chunks.
        chunk_recall_same_class: f64,
        /// Per chunk class.
        per_class: Vec<ClassFigures>,
        /// Mean mask IoU of the matched chunks.
        matched_iou: f64,
        /// Mean bowl mask IoU of the highest-scoring bowl detection.
        bowl_iou: f64,
        /// Ground-truth jelly regions (one per jelly bowl).
        jelly_regions: usize,
        /// Jelly detections matched to a region.
        jelly_true_positives: usize,
        /// Jelly detections matched to nothing.
        jelly_false_positives: usize,
        /// Jelly precision.
        jelly_precision: f64,
        /// Jelly recall.
        jelly_recall: f64,
        /// Mean best IoU of the jelly regions (0 where none is detected).
        jelly_region_iou: f64,
    },
}

impl EvalReport {
    /// One line for people.
    pub fn summary(&self) -> String {
        match self {
            EvalReport::ScoopNet {
                images, accuracy, ..
            } => format!(
                "scoopnet: accuracy {:.1} % over {images} images",
                accuracy * 100.0
            ),
            EvalReport::DepthNet {
                images,
                bin_accuracy,
                mae_m,
                part_eaten,
                mae_part_eaten_m,
            } => format!(
                "depthnet: right depth bin {:.1} % over {} bowls as served, MAE {:.1} mm over \
                 {images} images ({part_eaten} part-eaten: {:.1} mm)",
                bin_accuracy * 100.0,
                images - part_eaten,
                mae_m * 1000.0,
                mae_part_eaten_m * 1000.0
            ),
            EvalReport::TargetNet {
                images,
                chunks,
                chunk_precision,
                chunk_recall,
                chunk_f1,
                per_class,
                matched_iou,
                bowl_iou,
                jelly_regions,
                jelly_precision,
                jelly_recall,
                jelly_region_iou,
                ..
            } => {
                let mut s = format!(
                    "targetnet: chunks (one-to-one, mask IoU >= 0.5) precision {:.1} % recall {:.1} % F1 {:.3} over {chunks} chunks in {images} images, matched IoU {:.3}, bowl IoU {:.3}",
                    chunk_precision * 100.0,
                    chunk_recall * 100.0,
                    chunk_f1,
                    matched_iou,
                    bowl_iou
                );
                for c in per_class {
                    s += &format!(
                        "; {} precision {:.1} % recall {:.1} % ({} of {})",
                        c.class,
                        c.precision * 100.0,
                        c.recall * 100.0,
                        c.found,
                        c.truth
                    );
                }
                s += &format!(
                    "; jelly region precision {:.1} % recall {:.1} % of {jelly_regions}, IoU {:.3}",
                    jelly_precision * 100.0,
                    jelly_recall * 100.0,
                    jelly_region_iou
                );
                s
            }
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
            let (mut mae, mut mae_eaten) = (Mean::default(), Mean::default());
            let net = nets.depthnet()?;
            for s in &samples {
                let img = Image::read(&s.image)?;
                let e = net.estimate(&img).map_err(infer(&s.image))?;
                let err = (e.h_m as f64 - s.h_m).abs();
                mae.add(err);
                if s.part_eaten {
                    mae_eaten.add(err);
                } else {
                    bins.add((e.bin_m - s.fill_m).abs() < 1e-6);
                }
                bar.inc(1);
            }
            EvalReport::DepthNet {
                images: samples.len(),
                bin_accuracy: bins.ratio(),
                mae_m: mae.value(),
                part_eaten: samples.len() - bins.total,
                mae_part_eaten_m: mae_eaten.value(),
            }
        }
        Dataset::TargetNet(samples) => {
            let mut tally = TargetTally::default();
            let net = nets.targetnet()?;
            let score_threshold = net.score_threshold();
            for s in &samples {
                let img = Image::read(&s.image)?;
                let dets = net.detect(&img).map_err(infer(&s.image))?;
                tally.add(
                    &dets,
                    ImageTruth {
                        instances: &s.instances,
                    },
                );
                bar.inc(1);
            }
            EvalReport::TargetNet {
                images: tally.images,
                score_threshold,
                chunks: tally.chunks.truth,
                chunk_true_positives: tally.chunks.tp,
                chunk_false_positives: tally.chunks.fp,
                chunk_precision: tally.chunks.precision(),
                chunk_recall: tally.chunks.recall(),
                chunk_f1: tally.chunks.f1(),
                chunk_recall_same_class: tally.recall_same_class(),
                per_class: tally.per_class(),
                matched_iou: tally.matched_iou(),
                bowl_iou: tally.bowl_iou(),
                jelly_regions: tally.jelly.truth,
                jelly_true_positives: tally.jelly.tp,
                jelly_false_positives: tally.jelly.fp,
                jelly_precision: tally.jelly.precision(),
                jelly_recall: tally.jelly.recall(),
                jelly_region_iou: tally.jelly_region_iou(),
            }
        }
    };
    bar.finish_and_clear();
    Ok(report)
}
