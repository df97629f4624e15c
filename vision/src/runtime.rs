//! ONNX Runtime for this process: the one `ort` environment, and sessions built from model
//! cards, checked against them and warmed up before use.
//!
//! Owns [`Runtime`], [`Model`], [`RuntimeInitError`] and [`ModelLoadError`]. Invariants: ONNX
//! Runtime is loaded from a file (`ort` load-dynamic: `ORT_DYLIB_PATH` or an explicit path),
//! never downloaded; a [`Model`] exists only if its ONNX file matches the card's sha256, its
//! input name and shape are the card's, every output the card lists exists, and one run on a
//! zero image succeeded.

use crate::card::{CardError, ModelCard};
use ndarray::Array4;
use ort::session::Session;
use ort::value::TensorRef;
use sha2::{Digest, Sha256};
use std::path::{Path, PathBuf};
use thiserror::Error;

/// The environment variable naming the ONNX Runtime library.
pub const ORT_DYLIB_ENV: &str = "ORT_DYLIB_PATH";
/// Where scripts/setup installs the library, relative to the workspace.
pub const VENDORED: &str = "vendor-runtime/onnxruntime/libonnxruntime.so";

/// The library to load when none is given: `ORT_DYLIB_PATH`, else the vendored library of
/// the workspace this executable was built in (`target/<profile>/` two levels up), else of
/// the current directory.
fn find_library() -> Result<PathBuf, RuntimeInitError> {
    if let Some(p) = std::env::var_os(ORT_DYLIB_ENV) {
        return Ok(PathBuf::from(p));
    }
    let mut tried = Vec::new();
    if let Ok(exe) = std::env::current_exe() {
        for up in exe.ancestors().skip(1).take(4) {
            tried.push(up.join(VENDORED));
        }
    }
    tried.push(PathBuf::from(VENDORED));
    match tried.iter().find(|p| p.is_file()) {
        Some(p) => Ok(p.clone()),
        None => Err(RuntimeInitError::NotConfigured { tried }),
    }
}

/// ONNX Runtime could not be loaded.
#[derive(Debug, Error)]
pub enum RuntimeInitError {
    /// No library path given, `ORT_DYLIB_PATH` unset, and none where scripts/setup puts it.
    #[error("ONNX Runtime library not found: set {ORT_DYLIB_ENV} or run scripts/setup (it installs {VENDORED}); looked in {tried:?}")]
    NotConfigured {
        /// The places looked at.
        tried: Vec<PathBuf>,
    },
    /// The file does not exist.
    #[error("ONNX Runtime library {0} does not exist (run scripts/setup)")]
    Missing(PathBuf),
    /// `ort` refused it.
    #[error("cannot load ONNX Runtime from {path}: {message}")]
    Load {
        /// The library.
        path: PathBuf,
        /// `ort`'s message.
        message: String,
    },
}

/// A model that cannot be used.
#[derive(Debug, Error)]
pub enum ModelLoadError {
    /// The card is bad.
    #[error(transparent)]
    Card(#[from] CardError),
    /// The ONNX file is missing or unreadable.
    #[error("model file {path} (from card {card}): {source}")]
    Read {
        /// The ONNX file.
        path: PathBuf,
        /// The card.
        card: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The file is not the one the card describes.
    #[error("model file {path} has sha256 {actual}, its card {card} says {expected}: wrong or corrupt file")]
    Checksum {
        /// The ONNX file.
        path: PathBuf,
        /// The card.
        card: PathBuf,
        /// From the card.
        expected: String,
        /// Of the file.
        actual: String,
    },
    /// ONNX Runtime refused the file.
    #[error("ONNX Runtime cannot load {path}: {message}")]
    Session {
        /// The ONNX file.
        path: PathBuf,
        /// ONNX Runtime's message.
        message: String,
    },
    /// The model's input or outputs disagree with the card.
    #[error("model {path} disagrees with its card {card}: {what}")]
    Mismatch {
        /// The ONNX file.
        path: PathBuf,
        /// The card.
        card: PathBuf,
        /// What differs.
        what: String,
    },
    /// The warm-up run failed.
    #[error("warm-up run of {path} failed: {message}")]
    WarmUp {
        /// The ONNX file.
        path: PathBuf,
        /// ONNX Runtime's message.
        message: String,
    },
}

/// The process's ONNX Runtime environment.
#[derive(Debug)]
pub struct Runtime {
    env: ort::environment::Environment,
    library: PathBuf,
}

impl Runtime {
    /// Loads ONNX Runtime from `library`, or when `None` from `ORT_DYLIB_PATH` or the
    /// vendored library scripts/setup installs. Call once per process.
    pub fn init(library: Option<&Path>) -> Result<Runtime, RuntimeInitError> {
        let path = match library {
            Some(p) => p.to_owned(),
            None => find_library()?,
        };
        if !path.is_file() {
            return Err(RuntimeInitError::Missing(path));
        }
        let load = |message: String| RuntimeInitError::Load {
            path: path.clone(),
            message,
        };
        let env = ort::init_from(&path)
            .map_err(|e| load(e.to_string()))?
            .with_name("lava-vision")
            .build()
            .map_err(|e| load(e.to_string()))?;
        Ok(Runtime { env, library: path })
    }

    /// The library in use.
    pub fn library(&self) -> &Path {
        &self.library
    }

    /// Loads the model a card describes, with `threads` intra-op threads, checks it against
    /// the card and warms it up.
    pub fn load(&self, card_path: &Path, threads: usize) -> Result<Model, ModelLoadError> {
        let card = ModelCard::load(card_path)?;
        self.load_card(card, threads)
    }

    /// As [`Runtime::load`], from a parsed card.
    pub fn load_card(&self, card: ModelCard, threads: usize) -> Result<Model, ModelLoadError> {
        let bytes = std::fs::read(&card.onnx).map_err(|source| ModelLoadError::Read {
            path: card.onnx.clone(),
            card: card.path.clone(),
            source,
        })?;
        let actual = hex(&Sha256::digest(&bytes));
        if actual != card.onnx_sha256 {
            return Err(ModelLoadError::Checksum {
                path: card.onnx.clone(),
                card: card.path.clone(),
                expected: card.onnx_sha256.clone(),
                actual,
            });
        }
        let session = self.session(&card, &bytes, threads)?;
        let mut model = Model {
            card,
            session,
            threads,
        };
        model.check_io()?;
        model.warm_up()?;
        Ok(model)
    }

    fn session(
        &self,
        card: &ModelCard,
        bytes: &[u8],
        threads: usize,
    ) -> Result<Session, ModelLoadError> {
        let fail = |message: String| ModelLoadError::Session {
            path: card.onnx.clone(),
            message,
        };
        Session::builder(&self.env)
            .map_err(|e| fail(e.to_string()))?
            .with_log_level(ort::logging::LogLevel::Error)
            .map_err(|e| fail(e.to_string()))?
            .with_intra_threads(threads.max(1))
            .map_err(|e| fail(e.to_string()))?
            .commit_from_memory(bytes)
            .map_err(|e| fail(e.to_string()))
    }
}

fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

/// A loaded, checked, warmed-up network.
#[derive(Debug)]
pub struct Model {
    /// Its card.
    pub card: ModelCard,
    session: Session,
    threads: usize,
}

/// One output tensor, copied out of ONNX Runtime.
#[derive(Debug, Clone, PartialEq)]
pub enum OutputTensor {
    /// 32-bit floats.
    F32 {
        /// Shape.
        shape: Vec<usize>,
        /// Row-major values.
        data: Vec<f32>,
    },
    /// 64-bit integers (labels).
    I64 {
        /// Shape.
        shape: Vec<usize>,
        /// Row-major values.
        data: Vec<i64>,
    },
}

impl Model {
    /// Intra-op threads.
    pub fn threads(&self) -> usize {
        self.threads
    }

    fn mismatch(&self, what: String) -> ModelLoadError {
        ModelLoadError::Mismatch {
            path: self.card.onnx.clone(),
            card: self.card.path.clone(),
            what,
        }
    }

    fn check_io(&self) -> Result<(), ModelLoadError> {
        let want = &self.card.input;
        let inputs = self.session.inputs();
        let [input] = inputs else {
            return Err(self.mismatch(format!("{} inputs, the card has 1", inputs.len())));
        };
        if input.name() != want.name {
            return Err(self.mismatch(format!(
                "input is called {:?}, the card says {:?}",
                input.name(),
                want.name
            )));
        }
        let card_shape = [1, 3, want.height as i64, want.width as i64];
        if let Some(shape) = input.dtype().tensor_shape() {
            let dims: &[i64] = shape;
            let agrees = dims.len() == 4
                && dims
                    .iter()
                    .zip(card_shape)
                    .all(|(m, c)| *m == c || (*m == -1 && c == 1));
            if !agrees {
                return Err(self.mismatch(format!(
                    "input {:?} has shape {dims:?}, the card says {card_shape:?}",
                    want.name
                )));
            }
        }
        for out in &self.card.outputs {
            if !self.session.outputs().iter().any(|o| o.name() == out.name) {
                return Err(self.mismatch(format!("no output called {:?}", out.name)));
            }
        }
        Ok(())
    }

    fn warm_up(&mut self) -> Result<(), ModelLoadError> {
        let zeros = Array4::<f32>::zeros((1, 3, self.card.input.height, self.card.input.width));
        for _ in 0..2 {
            self.run(&zeros).map_err(|e| ModelLoadError::WarmUp {
                path: self.card.onnx.clone(),
                message: e.to_string(),
            })?;
        }
        Ok(())
    }

    /// Runs the model on one preprocessed input; returns the card's outputs in card order.
    pub fn run(&mut self, input: &Array4<f32>) -> Result<Vec<OutputTensor>, ModelRunError> {
        let name = self.card.input.name.clone();
        let tensor = TensorRef::from_array_view(input.view())
            .map_err(|e| ModelRunError::Input(e.to_string()))?;
        let outputs = self
            .session
            .run(ort::inputs![name.as_str() => tensor])
            .map_err(|e| ModelRunError::Run(e.to_string()))?;
        let mut out = Vec::with_capacity(self.card.outputs.len());
        for spec in &self.card.outputs {
            let value = outputs
                .get(&spec.name)
                .ok_or_else(|| ModelRunError::MissingOutput(spec.name.clone()))?;
            if let Ok(a) = value.try_extract_array::<f32>() {
                out.push(OutputTensor::F32 {
                    shape: a.shape().to_vec(),
                    data: a.iter().copied().collect(),
                });
            } else if let Ok(a) = value.try_extract_array::<i64>() {
                out.push(OutputTensor::I64 {
                    shape: a.shape().to_vec(),
                    data: a.iter().copied().collect(),
                });
            } else {
                return Err(ModelRunError::OutputType(spec.name.clone()));
            }
        }
        Ok(out)
    }
}

/// A run that failed.
#[derive(Debug, Error)]
pub enum ModelRunError {
    /// The input could not be handed to ONNX Runtime.
    #[error("input tensor: {0}")]
    Input(String),
    /// ONNX Runtime failed.
    #[error("run: {0}")]
    Run(String),
    /// The model did not return an output its card lists.
    #[error("no output {0:?}")]
    MissingOutput(String),
    /// An output is neither f32 nor i64.
    #[error("output {0:?} is neither f32 nor i64")]
    OutputType(String),
    /// An output's shape is not what the decoder needs.
    #[error("output {name:?} has shape {shape:?}: {why}")]
    OutputShape {
        /// The output.
        name: String,
        /// Its shape.
        shape: Vec<usize>,
        /// What was expected.
        why: &'static str,
    },
}
