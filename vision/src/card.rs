//! Model cards: the TOML file beside each ONNX model (`vision/models/<name>.card.toml`) that
//! says what the model is, what it takes and what it returns. `lava-vision` configures its
//! preprocessing and decoding from the card only, so the card and the code cannot drift.
//!
//! Owns [`ModelCard`], [`InputSpec`], [`OutputSpec`], [`Decode`] and [`CardError`].
//! Invariants after [`ModelCard::load`]: the input is one NCHW RGB image (N = 1, C = 3,
//! 16..=1024 px a side) resized with INTER_AREA, scale and std are positive and finite, every
//! output has a name, and the decode section matches the network's name.

use serde::Deserialize;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// Which network a card describes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NetName {
    /// High level: wide or deep primitive.
    ScoopNet,
    /// Mid level for wide: instance masks.
    TargetNet,
    /// Mid level for deep: food depth h.
    DepthNet,
}

impl NetName {
    /// All three, in pipeline order.
    pub const ALL: [NetName; 3] = [NetName::ScoopNet, NetName::TargetNet, NetName::DepthNet];

    /// The name used in file names and cards.
    pub fn as_str(self) -> &'static str {
        match self {
            NetName::ScoopNet => "scoopnet",
            NetName::TargetNet => "targetnet",
            NetName::DepthNet => "depthnet",
        }
    }

    fn parse(s: &str) -> Option<NetName> {
        NetName::ALL.into_iter().find(|n| n.as_str() == s)
    }
}

/// A card that cannot be used.
#[derive(Debug, Error)]
pub enum CardError {
    /// The file could not be read.
    #[error("cannot read model card {path}: {source}")]
    Read {
        /// The card.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// Not TOML, or a key missing or mistyped.
    #[error("model card {path}: {message}")]
    Parse {
        /// The card.
        path: PathBuf,
        /// The TOML parser's message (it names the line and key).
        message: String,
    },
    /// A value out of bounds.
    #[error("model card {path}: `{field}` = {value}: {why}")]
    Field {
        /// The card.
        path: PathBuf,
        /// The key.
        field: &'static str,
        /// The value found.
        value: String,
        /// What it must be.
        why: &'static str,
    },
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct CardRaw {
    name: String,
    onnx: String,
    onnx_sha256: String,
    opset: i64,
    architecture: String,
    input: InputRaw,
    outputs: Vec<OutputRaw>,
    #[serde(default)]
    decode: DecodeRaw,
    #[serde(default)]
    training: toml::Table,
    #[serde(default)]
    metrics: toml::Table,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct InputRaw {
    name: String,
    shape: Vec<i64>,
    layout: String,
    colour: String,
    resize: String,
    scale: f64,
    mean: [f64; 3],
    std: [f64; 3],
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct OutputRaw {
    name: String,
    shape: Vec<i64>,
    meaning: String,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct DecodeRaw {
    threshold: Option<f64>,
    classes: Option<Vec<String>>,
    score_threshold: Option<f64>,
    mask_threshold: Option<f64>,
    unit: Option<String>,
    bins: Option<Vec<f64>>,
}

/// The model's input: one image.
#[derive(Debug, Clone, PartialEq)]
pub struct InputSpec {
    /// The ONNX input name.
    pub name: String,
    /// Width the frame is resized to, px.
    pub width: usize,
    /// Height the frame is resized to, px.
    pub height: usize,
    /// Multiplier applied to each 8-bit value first.
    pub scale: f32,
    /// Subtracted per channel (RGB order) after scaling.
    pub mean: [f32; 3],
    /// Divides per channel after the mean.
    pub std: [f32; 3],
}

/// One output.
#[derive(Debug, Clone, PartialEq)]
pub struct OutputSpec {
    /// The ONNX output name.
    pub name: String,
    /// Its shape; -1 is dynamic.
    pub shape: Vec<i64>,
    /// What it means.
    pub meaning: String,
}

/// How a network's outputs become a decision.
#[derive(Debug, Clone, PartialEq)]
pub enum Decode {
    /// Deep when `p_deep >= threshold`.
    ScoopNet {
        /// In (0, 1).
        threshold: f32,
    },
    /// Instances with `score >= score_threshold`, mask pixels with `p >= mask_threshold`.
    TargetNet {
        /// Class names by label (0 is the background).
        classes: Vec<String>,
        /// In (0, 1).
        score_threshold: f32,
        /// In (0, 1).
        mask_threshold: f32,
    },
    /// Food depth in metres; the bins are the fill depths the policy knows.
    DepthNet {
        /// Increasing, positive, m.
        bins: Vec<f64>,
    },
}

/// A validated model card.
#[derive(Debug, Clone)]
pub struct ModelCard {
    /// The card file.
    pub path: PathBuf,
    /// Which network.
    pub name: NetName,
    /// The ONNX file (beside the card).
    pub onnx: PathBuf,
    /// Expected sha256 of the ONNX file, lower-case hex.
    pub onnx_sha256: String,
    /// ONNX opset.
    pub opset: i64,
    /// Free text.
    pub architecture: String,
    /// The input.
    pub input: InputSpec,
    /// The outputs, in the card's order.
    pub outputs: Vec<OutputSpec>,
    /// Decoding.
    pub decode: Decode,
    /// Training facts (free form).
    pub training: toml::Table,
    /// Held-out metrics (free form).
    pub metrics: toml::Table,
}

impl ModelCard {
    /// Reads and validates a card.
    pub fn load(path: &Path) -> Result<ModelCard, CardError> {
        let text = std::fs::read_to_string(path).map_err(|source| CardError::Read {
            path: path.to_owned(),
            source,
        })?;
        ModelCard::parse(path, &text)
    }

    /// Validates card text (`path` names it in errors and locates the ONNX file).
    pub fn parse(path: &Path, text: &str) -> Result<ModelCard, CardError> {
        let raw: CardRaw = toml::from_str(text).map_err(|e| CardError::Parse {
            path: path.to_owned(),
            message: e.to_string(),
        })?;
        Check { path }.card(raw)
    }

    /// The output spec called `name`.
    pub fn output(&self, name: &str) -> Option<&OutputSpec> {
        self.outputs.iter().find(|o| o.name == name)
    }
}

struct Check<'a> {
    path: &'a Path,
}

impl Check<'_> {
    fn bad(
        &self,
        field: &'static str,
        value: impl std::fmt::Debug,
        why: &'static str,
    ) -> CardError {
        CardError::Field {
            path: self.path.to_owned(),
            field,
            value: format!("{value:?}"),
            why,
        }
    }

    fn card(&self, raw: CardRaw) -> Result<ModelCard, CardError> {
        let name = NetName::parse(&raw.name)
            .ok_or_else(|| self.bad("name", &raw.name, "one of scoopnet, targetnet, depthnet"))?;
        if raw.onnx.is_empty() || raw.onnx.contains('/') {
            return Err(self.bad("onnx", &raw.onnx, "a file name beside the card"));
        }
        let sha = raw.onnx_sha256.to_ascii_lowercase();
        if sha.len() != 64 || !sha.bytes().all(|b| b.is_ascii_hexdigit()) {
            return Err(self.bad("onnx_sha256", &raw.onnx_sha256, "64 hex digits"));
        }
        if !(7..=23).contains(&raw.opset) {
            return Err(self.bad("opset", raw.opset, "an ONNX opset in 7..=23"));
        }
        let input = self.input(&raw.input)?;
        if raw.outputs.is_empty() {
            return Err(self.bad("outputs", "[]", "at least one output"));
        }
        let outputs = raw
            .outputs
            .into_iter()
            .map(|o| {
                if o.name.is_empty() {
                    return Err(self.bad("outputs.name", "", "a name"));
                }
                Ok(OutputSpec {
                    name: o.name,
                    shape: o.shape,
                    meaning: o.meaning,
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        let decode = self.decode(name, &raw.decode)?;
        let dir = self.path.parent().unwrap_or(Path::new("."));
        Ok(ModelCard {
            path: self.path.to_owned(),
            name,
            onnx: dir.join(&raw.onnx),
            onnx_sha256: sha,
            opset: raw.opset,
            architecture: raw.architecture,
            input,
            outputs,
            decode,
            training: raw.training,
            metrics: raw.metrics,
        })
    }

    fn input(&self, raw: &InputRaw) -> Result<InputSpec, CardError> {
        if raw.layout != "NCHW" {
            return Err(self.bad("input.layout", &raw.layout, "NCHW"));
        }
        if raw.colour != "RGB" {
            return Err(self.bad("input.colour", &raw.colour, "RGB"));
        }
        if raw.resize != "area" {
            return Err(self.bad("input.resize", &raw.resize, "area (cv::INTER_AREA)"));
        }
        let side = |v: i64| (16..=1024).contains(&v);
        let [n, c, h, w] = raw.shape[..] else {
            return Err(self.bad("input.shape", &raw.shape, "[1, 3, H, W]"));
        };
        if n != 1 || c != 3 || !side(h) || !side(w) {
            return Err(self.bad(
                "input.shape",
                &raw.shape,
                "[1, 3, H, W], 16 <= H, W <= 1024",
            ));
        }
        if !(raw.scale.is_finite() && raw.scale > 0.0) {
            return Err(self.bad("input.scale", raw.scale, "positive and finite"));
        }
        if !raw.mean.iter().all(|m| m.is_finite()) {
            return Err(self.bad("input.mean", raw.mean, "finite"));
        }
        if !raw.std.iter().all(|s| s.is_finite() && *s > 0.0) {
            return Err(self.bad("input.std", raw.std, "positive and finite"));
        }
        Ok(InputSpec {
            name: raw.name.clone(),
            width: w as usize,
            height: h as usize,
            scale: raw.scale as f32,
            mean: raw.mean.map(|v| v as f32),
            std: raw.std.map(|v| v as f32),
        })
    }

    fn unit(&self, field: &'static str, v: Option<f64>) -> Result<f32, CardError> {
        match v {
            Some(t) if t > 0.0 && t < 1.0 => Ok(t as f32),
            other => Err(self.bad(field, other, "a probability in (0, 1)")),
        }
    }

    fn decode(&self, name: NetName, raw: &DecodeRaw) -> Result<Decode, CardError> {
        Ok(match name {
            NetName::ScoopNet => Decode::ScoopNet {
                threshold: self.unit("decode.threshold", raw.threshold)?,
            },
            NetName::TargetNet => {
                let classes = raw.classes.clone().unwrap_or_default();
                if classes.len() < 2 || classes[0] != "background" {
                    return Err(self.bad(
                        "decode.classes",
                        &classes,
                        "[\"background\", class 1, ...]",
                    ));
                }
                Decode::TargetNet {
                    classes,
                    score_threshold: self.unit("decode.score_threshold", raw.score_threshold)?,
                    mask_threshold: self.unit("decode.mask_threshold", raw.mask_threshold)?,
                }
            }
            NetName::DepthNet => {
                if raw.unit.as_deref() != Some("m") {
                    return Err(self.bad("decode.unit", &raw.unit, "\"m\""));
                }
                let bins = raw.bins.clone().unwrap_or_default();
                let increasing = bins.windows(2).all(|w| w[0] < w[1]);
                if bins.is_empty() || !increasing || !bins.iter().all(|b| *b > 0.0 && *b < 0.2) {
                    return Err(self.bad("decode.bins", &bins, "increasing depths in (0, 0.2) m"));
                }
                Decode::DepthNet { bins }
            }
        })
    }
}

/// The body of the model-card fuzz target (`tests/fuzz`, which compiles this file on its own):
/// any bytes either parse into a card that keeps the invariants above or fail with a
/// [`CardError`] that names the file. A panic is a bug.
pub fn fuzz(data: &[u8]) {
    let path = Path::new("fuzz.card.toml");
    if let Err(e) = ModelCard::parse(path, &String::from_utf8_lossy(data)) {
        debug_assert!(e.to_string().contains("fuzz.card.toml"), "{e}");
    }
}
