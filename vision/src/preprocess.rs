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
use opencv::boxed_ref::BoxedRef;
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
        self.with_mat(|m| m.try_clone().map_err(cv("clone")))
    }

    /// Calls `f` with the image as an OpenCV 8UC3 matrix borrowing the pixels (no copy).
    pub fn with_mat<T>(
        &self,
        f: impl FnOnce(&BoxedRef<'_, Mat>) -> Result<T, FrameError>,
    ) -> Result<T, FrameError> {
        let flat = Mat::from_slice(&self.rgb).map_err(cv("from_slice"))?;
        let shaped = flat
            .reshape(3, FRAME_HEIGHT as i32)
            .map_err(cv("reshape"))?;
        f(&shaped)
    }
}

/// The preprocessing of one model card. The frame is read in place (borrowed, not copied) and
/// the input tensor is kept from call to call; only OpenCV's small resized image is allocated
/// per call.
#[derive(Debug, Clone)]
pub struct Preprocessor {
    spec: InputSpec,
    /// Per channel: x * gain + offset = (x * scale - mean) / std.
    gain: [f32; 3],
    offset: [f32; 3],
    input: Array4<f32>,
}

impl Preprocessor {
    /// For a card's input.
    pub fn new(spec: &InputSpec) -> Preprocessor {
        let gain = std::array::from_fn(|c| spec.scale / spec.std[c]);
        let offset = std::array::from_fn(|c| -spec.mean[c] / spec.std[c]);
        Preprocessor {
            spec: spec.clone(),
            gain,
            offset,
            input: Array4::<f32>::zeros((1, 3, spec.height, spec.width)),
        }
    }

    /// The network input for `image`, in the preprocessor's own tensor (valid until the next
    /// call).
    pub fn run(&mut self, image: &Image) -> Result<&Array4<f32>, FrameError> {
        let (w, h) = (self.spec.width, self.spec.height);
        let mut small = Mat::default();
        image.with_mat(|src| {
            opencv::imgproc::resize(
                src,
                &mut small,
                Size::new(w as i32, h as i32),
                0.0,
                0.0,
                opencv::imgproc::INTER_AREA,
            )
            .map_err(cv("resize"))
        })?;
        let bytes = small.data_bytes().map_err(cv("data"))?;
        let plane = w * h;
        let bad = |message: &str| FrameError::OpenCv {
            step: "resize",
            message: message.to_owned(),
        };
        let out = self
            .input
            .as_slice_mut()
            .ok_or_else(|| bad("input tensor not contiguous"))?;
        if bytes.len() != 3 * plane || out.len() != 3 * plane {
            return Err(bad("resized frame of an unexpected size"));
        }
        let (r, rest) = out.split_at_mut(plane);
        let (g, b) = rest.split_at_mut(plane);
        let (ga, of) = (self.gain, self.offset);
        for (((px, r), g), b) in bytes.chunks_exact(3).zip(r).zip(g).zip(b) {
            *r = px[0] as f32 * ga[0] + of[0];
            *g = px[1] as f32 * ga[1] + of[1];
            *b = px[2] as f32 * ga[2] + of[2];
        }
        Ok(&self.input)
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
