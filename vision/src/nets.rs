//! The three networks with typed results: [`ScoopNet`] (wide or deep), [`TargetNet`] (food
//! and bowl instances) and [`DepthNet`] (food depth h), each a [`Model`] plus the
//! preprocessing and decoding its card describes, and [`Networks`], all three from a model
//! directory.
//!
//! Invariants: a network is built only from a card of its own name; decoding never indexes
//! past an output (a wrong output shape is a [`ModelRunError::OutputShape`]); TargetNet's boxes
//! are returned in 640 x 480 frame pixels, its masks at the network's resolution ([`Mask`]).

use crate::card::{Decode, NetName};
use crate::mask::Mask;
use crate::preprocess::{FrameError, Image, Preprocessor};
use crate::runtime::{Model, ModelLoadError, ModelRunError, OutputTensor, Runtime};
use lava_msg::frame::{FRAME_HEIGHT, FRAME_WIDTH};
use std::path::{Path, PathBuf};
use thiserror::Error;

/// A frame the network could not process.
#[derive(Debug, Error)]
pub enum InferError {
    /// The frame is bad.
    #[error(transparent)]
    Frame(#[from] FrameError),
    /// The model failed.
    #[error("{net}: {source}")]
    Run {
        /// Which network.
        net: &'static str,
        /// Why.
        source: ModelRunError,
    },
}

/// The card file of `net` in `dir`.
pub fn card_path(dir: &Path, net: NetName) -> PathBuf {
    dir.join(format!("{}.card.toml", net.as_str()))
}

fn load(rt: &Runtime, dir: &Path, net: NetName, threads: usize) -> Result<Model, ModelLoadError> {
    let model = rt.load(&card_path(dir, net), threads)?;
    if model.card.name != net {
        return Err(ModelLoadError::Mismatch {
            path: model.card.onnx.clone(),
            card: model.card.path.clone(),
            what: format!(
                "the card is for {}, expected {}",
                model.card.name.as_str(),
                net.as_str()
            ),
        });
    }
    Ok(model)
}

fn f32_output<'a>(
    outputs: &'a [OutputTensor],
    i: usize,
    name: &str,
) -> Result<(&'a [usize], &'a [f32]), ModelRunError> {
    match outputs.get(i) {
        Some(OutputTensor::F32 { shape, data }) => Ok((shape, data)),
        _ => Err(ModelRunError::OutputType(name.to_owned())),
    }
}

/// Preprocesses `image`, runs `model` and reads its first output as one value.
fn run_scalar(
    model: &mut Model,
    pre: &mut Preprocessor,
    image: &Image,
    net: &'static str,
) -> Result<f32, InferError> {
    let input = pre.run(image)?;
    let run = |source| InferError::Run { net, source };
    let out = model.run(input).map_err(run)?;
    let name = model.card.outputs.first().map_or("", |o| o.name.as_str());
    scalar(&out, name).map_err(run)
}

fn scalar(outputs: &[OutputTensor], name: &str) -> Result<f32, ModelRunError> {
    let (shape, data) = f32_output(outputs, 0, name)?;
    match data {
        [v] => Ok(*v),
        _ => Err(ModelRunError::OutputShape {
            name: name.to_owned(),
            shape: shape.to_vec(),
            why: "one value expected",
        }),
    }
}

/// ScoopNet's decision.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScoopDecision {
    /// Probability of the deep primitive.
    pub p_deep: f32,
    /// Deep (direct scoop) rather than wide.
    pub deep: bool,
}

/// High level: wide or deep.
#[derive(Debug)]
pub struct ScoopNet {
    /// The model.
    pub model: Model,
    pre: Preprocessor,
    threshold: f32,
}

impl ScoopNet {
    /// Loads `scoopnet.card.toml` from `dir`.
    pub fn load(rt: &Runtime, dir: &Path, threads: usize) -> Result<ScoopNet, ModelLoadError> {
        let model = load(rt, dir, NetName::ScoopNet, threads)?;
        let threshold = match model.card.decode {
            Decode::ScoopNet { threshold } => threshold,
            _ => 0.5,
        };
        Ok(ScoopNet {
            pre: Preprocessor::new(&model.card.input),
            model,
            threshold,
        })
    }

    /// Decides for one frame.
    pub fn decide(&mut self, image: &Image) -> Result<ScoopDecision, InferError> {
        let p_deep = run_scalar(&mut self.model, &mut self.pre, image, "scoopnet")?;
        Ok(ScoopDecision {
            p_deep,
            deep: p_deep >= self.threshold,
        })
    }
}

/// DepthNet's estimate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DepthEstimate {
    /// Food depth h, m.
    pub h_m: f32,
    /// The nearest of the card's bins, m.
    pub bin_m: f64,
}

/// Mid level for deep: food depth h.
#[derive(Debug)]
pub struct DepthNet {
    /// The model.
    pub model: Model,
    pre: Preprocessor,
    bins: Vec<f64>,
}

/// The bin nearest to `h`.
pub fn nearest_bin(bins: &[f64], h: f64) -> f64 {
    bins.iter()
        .copied()
        .min_by(|a, b| (a - h).abs().total_cmp(&(b - h).abs()))
        .unwrap_or(h)
}

impl DepthNet {
    /// Loads `depthnet.card.toml` from `dir`.
    pub fn load(rt: &Runtime, dir: &Path, threads: usize) -> Result<DepthNet, ModelLoadError> {
        let model = load(rt, dir, NetName::DepthNet, threads)?;
        let bins = match &model.card.decode {
            Decode::DepthNet { bins } => bins.clone(),
            _ => Vec::new(),
        };
        Ok(DepthNet {
            pre: Preprocessor::new(&model.card.input),
            model,
            bins,
        })
    }

    /// The bins, m.
    pub fn bins(&self) -> &[f64] {
        &self.bins
    }

    /// Estimates h for one frame.
    pub fn estimate(&mut self, image: &Image) -> Result<DepthEstimate, InferError> {
        let h_m = run_scalar(&mut self.model, &mut self.pre, image, "depthnet")?;
        Ok(DepthEstimate {
            h_m,
            bin_m: nearest_bin(&self.bins, h_m as f64),
        })
    }
}

/// One detected instance, in frame pixels.
#[derive(Debug, Clone, PartialEq)]
pub struct Detection {
    /// The card's class name.
    pub class: String,
    /// The label number.
    pub label: i64,
    /// Confidence.
    pub score: f32,
    /// x1, y1, x2, y2 in 640 x 480 pixels.
    pub bbox: [f32; 4],
    /// The mask at the network's resolution, covering the whole frame.
    pub mask: Mask,
}

impl Detection {
    /// Mask area in frame pixels.
    pub fn area(&self) -> f32 {
        self.mask.frame_area()
    }
}

/// Mid level for wide: instances of the bowl and food chunks.
#[derive(Debug)]
pub struct TargetNet {
    /// The model.
    pub model: Model,
    pre: Preprocessor,
    classes: Vec<String>,
    score_threshold: f32,
    mask_threshold: f32,
}

impl TargetNet {
    /// Loads `targetnet.card.toml` from `dir`.
    pub fn load(rt: &Runtime, dir: &Path, threads: usize) -> Result<TargetNet, ModelLoadError> {
        let model = load(rt, dir, NetName::TargetNet, threads)?;
        let (classes, score_threshold, mask_threshold) = match &model.card.decode {
            Decode::TargetNet {
                classes,
                score_threshold,
                mask_threshold,
            } => (classes.clone(), *score_threshold, *mask_threshold),
            _ => (Vec::new(), 0.5, 0.5),
        };
        if model.card.outputs.len() != 4 {
            return Err(ModelLoadError::Mismatch {
                path: model.card.onnx.clone(),
                card: model.card.path.clone(),
                what: "targetnet needs the outputs boxes, labels, scores, masks".to_owned(),
            });
        }
        Ok(TargetNet {
            pre: Preprocessor::new(&model.card.input),
            model,
            classes,
            score_threshold,
            mask_threshold,
        })
    }

    /// The class names (0 is the background).
    pub fn classes(&self) -> &[String] {
        &self.classes
    }

    /// The card's score threshold: `detect` returns only detections scoring at least this.
    pub fn score_threshold(&self) -> f32 {
        self.score_threshold
    }

    /// Instances in one frame with a score at least the card's threshold.
    pub fn detect(&mut self, image: &Image) -> Result<Vec<Detection>, InferError> {
        let input = self.pre.run(image)?;
        let run = |source| InferError::Run {
            net: "targetnet",
            source,
        };
        let out = self.model.run(input).map_err(run)?;
        self.decode(&out).map_err(|e| match e {
            DecodeError::Run(source) => run(source),
            DecodeError::Frame(f) => InferError::Frame(f),
        })
    }

    fn decode(&self, out: &[OutputTensor]) -> Result<Vec<Detection>, DecodeError> {
        let bad = |name: &str, shape: &[usize], why| {
            DecodeError::Run(ModelRunError::OutputShape {
                name: name.to_owned(),
                shape: shape.to_vec(),
                why,
            })
        };
        let (bshape, boxes) = f32_output(out, 0, "boxes")?;
        let labels = match out.get(1) {
            Some(OutputTensor::I64 { data, .. }) => data.clone(),
            _ => return Err(DecodeError::Run(ModelRunError::OutputType("labels".into()))),
        };
        let (_, scores) = f32_output(out, 2, "scores")?;
        let (mshape, masks) = f32_output(out, 3, "masks")?;
        let n = scores.len();
        if boxes.len() != 4 * n || labels.len() != n {
            return Err(bad("boxes", bshape, "4 values and one label per score"));
        }
        let (mh, mw) = match mshape {
            [k, 1, h, w] if *k == n => (*h, *w),
            _ => return Err(bad("masks", mshape, "[n, 1, H, W]")),
        };
        let sx = FRAME_WIDTH as f32 / self.model.card.input.width as f32;
        let sy = FRAME_HEIGHT as f32 / self.model.card.input.height as f32;
        let mut found = Vec::new();
        for i in 0..n {
            if scores[i] < self.score_threshold {
                continue;
            }
            let b = &boxes[4 * i..4 * i + 4];
            let map = &masks[i * mh * mw..(i + 1) * mh * mw];
            let bits = map.iter().map(|p| *p >= self.mask_threshold).collect();
            let mask =
                Mask::new(mw, mh, bits).ok_or_else(|| bad("masks", mshape, "[n, 1, H, W]"))?;
            let label = labels[i];
            found.push(Detection {
                class: usize::try_from(label)
                    .ok()
                    .and_then(|l| self.classes.get(l))
                    .cloned()
                    .unwrap_or_else(|| format!("label {label}")),
                label,
                score: scores[i],
                bbox: [b[0] * sx, b[1] * sy, b[2] * sx, b[3] * sy],
                mask,
            });
        }
        Ok(found)
    }
}

enum DecodeError {
    Run(ModelRunError),
    Frame(FrameError),
}

impl From<ModelRunError> for DecodeError {
    fn from(e: ModelRunError) -> Self {
        DecodeError::Run(e)
    }
}

impl From<FrameError> for DecodeError {
    fn from(e: FrameError) -> Self {
        DecodeError::Frame(e)
    }
}

/// All three networks.
#[derive(Debug)]
pub struct Networks {
    /// High level.
    pub scoopnet: ScoopNet,
    /// Mid level, wide.
    pub targetnet: TargetNet,
    /// Mid level, deep.
    pub depthnet: DepthNet,
}

impl Networks {
    /// Loads, checks and warms up the three models of `dir`.
    pub fn load(rt: &Runtime, dir: &Path, threads: usize) -> Result<Networks, ModelLoadError> {
        Ok(Networks {
            scoopnet: ScoopNet::load(rt, dir, threads)?,
            targetnet: TargetNet::load(rt, dir, threads)?,
            depthnet: DepthNet::load(rt, dir, threads)?,
        })
    }
}

/// The networks of a model directory, each loaded (checked, warmed up) on first use.
#[derive(Debug)]
pub struct LazyNetworks<'r> {
    rt: &'r Runtime,
    dir: PathBuf,
    threads: usize,
    scoopnet: Option<ScoopNet>,
    targetnet: Option<TargetNet>,
    depthnet: Option<DepthNet>,
}

impl<'r> LazyNetworks<'r> {
    /// Nothing loaded yet.
    pub fn new(rt: &'r Runtime, dir: &Path, threads: usize) -> LazyNetworks<'r> {
        LazyNetworks {
            rt,
            dir: dir.to_owned(),
            threads,
            scoopnet: None,
            targetnet: None,
            depthnet: None,
        }
    }

    /// ScoopNet.
    pub fn scoopnet(&mut self) -> Result<&mut ScoopNet, ModelLoadError> {
        let (rt, dir, threads) = (self.rt, &self.dir, self.threads);
        get_or_load(&mut self.scoopnet, dir, || ScoopNet::load(rt, dir, threads))
    }

    /// TargetNet.
    pub fn targetnet(&mut self) -> Result<&mut TargetNet, ModelLoadError> {
        let (rt, dir, threads) = (self.rt, &self.dir, self.threads);
        get_or_load(&mut self.targetnet, dir, || {
            TargetNet::load(rt, dir, threads)
        })
    }

    /// DepthNet.
    pub fn depthnet(&mut self) -> Result<&mut DepthNet, ModelLoadError> {
        let (rt, dir, threads) = (self.rt, &self.dir, self.threads);
        get_or_load(&mut self.depthnet, dir, || DepthNet::load(rt, dir, threads))
    }
}

/// The network in `slot`, loading it first if needed.
fn get_or_load<'a, T>(
    slot: &'a mut Option<T>,
    dir: &Path,
    load: impl FnOnce() -> Result<T, ModelLoadError>,
) -> Result<&'a mut T, ModelLoadError> {
    if slot.is_none() {
        *slot = Some(load()?);
    }
    slot.as_mut().ok_or_else(|| unreachable_load(dir))
}

fn unreachable_load(dir: &Path) -> ModelLoadError {
    ModelLoadError::Session {
        path: dir.to_owned(),
        message: "model vanished after loading".to_owned(),
    }
}
