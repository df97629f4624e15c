//! Camera frame -> network input, with OpenCV, exactly as a model card says: the whole
//! 640 x 480 RGB frame resized to the card's W x H with `INTER_AREA`, each 8-bit value times
//! `scale`, minus `mean`, over `std`, per RGB channel, laid out NCHW.
//!
//! Owns [`Preprocessor`], [`Image`] and [`FrameError`]. Invariants: an [`Image`] is always
//! 640 x 480 x 3 RGB bytes (anything else is refused with the size it had); PNG files are
//! decoded with OpenCV (BGR) and turned to RGB, as the training tools read them.

use crate::card::InputSpec;
use lava_msg::frame::{FRAME_BYTES, FRAME_HEIGHT, FRAME_WIDTH};
use ndarray::Array4;
use opencv::core::{Mat, Size};
use opencv::prelude::*;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// A frame that cannot be used.
#[derive(Debug, Error)]
pub enum FrameError {
    /// Not 640 x 480 x 3.
    #[error("image {what} is {width} x {height} x {channels}; the networks take {FRAME_WIDTH} x {FRAME_HEIGHT} x 3 RGB")]
    Size {
        /// Where it came from.
        what: String,
        /// Width found.
        width: usize,
        /// Height found.
        height: usize,
        /// Channels found.
        channels: usize,
    },
    /// The file could not be decoded.
    #[error("cannot read image {path}: {message}")]
    Read {
        /// The file.
        path: PathBuf,
        /// Why.
        message: String,
    },
    /// OpenCV failed.
    #[error("OpenCV {step}: {message}")]
    OpenCv {
        /// Which call.
        step: &'static str,
        /// OpenCV's message.
        message: String,
    },
}

fn cv(step: &'static str) -> impl Fn(opencv::Error) -> FrameError {
    move |e| FrameError::OpenCv {
        step,
        message: e.to_string(),
    }
}

/// A 640 x 480 RGB image.
#[derive(Debug, Clone, PartialEq)]
pub struct Image {
    rgb: Vec<u8>,
}

impl Image {
    /// Wraps RGB bytes of a `width` x `height` frame; refuses any other size.
    pub fn from_rgb(
        what: &str,
        width: usize,
        height: usize,
        rgb: Vec<u8>,
    ) -> Result<Image, FrameError> {
        if width != FRAME_WIDTH || height != FRAME_HEIGHT || rgb.len() != FRAME_BYTES {
            let channels = rgb.len().checked_div(width * height).unwrap_or(0);
            return Err(FrameError::Size {
                what: what.to_owned(),
                width,
                height,
                channels,
            });
        }
        Ok(Image { rgb })
    }

    /// Reads a PNG (or any format OpenCV reads) as RGB.
    pub fn read(path: &Path) -> Result<Image, FrameError> {
        let name = path.to_string_lossy();
        let bgr =
            opencv::imgcodecs::imread(path, opencv::imgcodecs::IMREAD_COLOR).map_err(|e| {
                FrameError::Read {
                    path: path.to_owned(),
                    message: e.to_string(),
                }
            })?;
        if bgr.empty() {
            return Err(FrameError::Read {
                path: path.to_owned(),
                message: "missing or not an image".to_owned(),
            });
        }
        let mut rgb = Mat::default();
        opencv::imgproc::cvt_color_def(&bgr, &mut rgb, opencv::imgproc::COLOR_BGR2RGB)
            .map_err(cv("cvtColor"))?;
        let (w, h) = (rgb.cols() as usize, rgb.rows() as usize);
        let bytes = rgb.data_bytes().map_err(cv("data"))?.to_vec();
        Image::from_rgb(&name, w, h, bytes)
    }

    /// The RGB bytes, row-major.
    pub fn rgb(&self) -> &[u8] {
        &self.rgb
    }

    /// The image as an OpenCV 8UC3 matrix (a copy).
    pub fn to_mat(&self) -> Result<Mat, FrameError> {
        let flat = Mat::from_slice(&self.rgb).map_err(cv("from_slice"))?;
        let shaped = flat
            .reshape(3, FRAME_HEIGHT as i32)
            .map_err(cv("reshape"))?;
        shaped.try_clone().map_err(cv("clone"))
    }
}

/// The preprocessing of one model card.
#[derive(Debug, Clone)]
pub struct Preprocessor {
    spec: InputSpec,
}

impl Preprocessor {
    /// For a card's input.
    pub fn new(spec: &InputSpec) -> Preprocessor {
        Preprocessor { spec: spec.clone() }
    }

    /// The network input for `image`.
    pub fn run(&self, image: &Image) -> Result<Array4<f32>, FrameError> {
        let src = image.to_mat()?;
        let (w, h) = (self.spec.width, self.spec.height);
        let mut small = Mat::default();
        opencv::imgproc::resize(
            &src,
            &mut small,
            Size::new(w as i32, h as i32),
            0.0,
            0.0,
            opencv::imgproc::INTER_AREA,
        )
        .map_err(cv("resize"))?;
        let bytes = small.data_bytes().map_err(cv("data"))?;
        let mut out = Array4::<f32>::zeros((1, 3, h, w));
        let s = &self.spec;
        for (i, px) in bytes.chunks_exact(3).enumerate() {
            let (y, x) = (i / w, i % w);
            for c in 0..3 {
                out[[0, c, y, x]] = (px[c] as f32 * s.scale - s.mean[c]) / s.std[c];
            }
        }
        Ok(out)
    }
}

/// Resizes a `w` x `h` probability map to 640 x 480 (bilinear), for masks.
pub fn upsample(map: &[f32], w: usize, h: usize) -> Result<Vec<f32>, FrameError> {
    if map.len() != w * h || w == 0 {
        return Err(FrameError::Size {
            what: "mask".to_owned(),
            width: w,
            height: h,
            channels: map.len() / (w * h).max(1),
        });
    }
    let flat = Mat::from_slice(map).map_err(cv("from_slice"))?;
    let shaped = flat.reshape(1, h as i32).map_err(cv("reshape"))?;
    let mut big = Mat::default();
    opencv::imgproc::resize(
        &shaped,
        &mut big,
        Size::new(FRAME_WIDTH as i32, FRAME_HEIGHT as i32),
        0.0,
        0.0,
        opencv::imgproc::INTER_LINEAR,
    )
    .map_err(cv("resize"))?;
    Ok(big.data_typed::<f32>().map_err(cv("data"))?.to_vec())
}
