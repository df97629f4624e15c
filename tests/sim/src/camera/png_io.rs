//! PNG output: frames, and frames with their instance masks drawn over them.
//!
//! Owns [`write_rgb`] and [`overlay`]. Invariant: files are 8-bit RGB PNGs of the frame's size.

use crate::camera::frame::Frame;
use crate::camera::{ID_BOWL, ID_FOOD, ID_SPOON};
use std::io::BufWriter;
use std::path::Path;

/// PNG writing failed.
#[derive(Debug, thiserror::Error)]
pub enum PngError {
    /// The file cannot be created or written.
    #[error("{0}: {1}")]
    Io(String, std::io::Error),
    /// The encoder refused the image.
    #[error("{0}: {1}")]
    Encode(String, png::EncodingError),
}

/// Writes 8-bit RGB pixels as a PNG.
pub fn write_rgb(path: &Path, width: usize, height: usize, rgb: &[u8]) -> Result<(), PngError> {
    let name = path.display().to_string();
    let file = std::fs::File::create(path).map_err(|e| PngError::Io(name.clone(), e))?;
    let mut enc = png::Encoder::new(BufWriter::new(file), width as u32, height as u32);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    let mut w = enc
        .write_header()
        .map_err(|e| PngError::Encode(name.clone(), e))?;
    w.write_image_data(rgb)
        .map_err(|e| PngError::Encode(name, e))
}

/// The frame with each instance's mask tinted over it and its outline drawn.
pub fn overlay(frame: &Frame) -> Vec<u8> {
    let (w, h) = (frame.width, frame.height);
    let mut out = frame.rgb.clone();
    let colour = |id: u16| -> [u8; 3] {
        match id {
            ID_BOWL => [40, 90, 255],
            ID_SPOON => [160, 160, 160],
            ID_FOOD => [255, 200, 0],
            c => {
                let k = (c as u32).wrapping_mul(2_654_435_761);
                [
                    (k >> 8) as u8 | 64,
                    (k >> 16) as u8 | 32,
                    (k >> 24) as u8 | 64,
                ]
            }
        }
    };
    for y in 0..h {
        for x in 0..w {
            let i = y * w + x;
            let id = frame.ids[i];
            if id == 0 {
                continue;
            }
            let c = colour(id);
            let edge = [(1i64, 0i64), (-1, 0), (0, 1), (0, -1)]
                .iter()
                .any(|(dx, dy)| {
                    let (nx, ny) = (x as i64 + dx, y as i64 + dy);
                    nx < 0
                        || ny < 0
                        || nx >= w as i64
                        || ny >= h as i64
                        || frame.ids[ny as usize * w + nx as usize] != id
                });
            for k in 0..3 {
                let p = &mut out[3 * i + k];
                *p = if edge {
                    c[k]
                } else {
                    ((*p as u16 + c[k] as u16) / 2) as u8
                };
            }
        }
    }
    out
}
