//! The documentation images: one frame of each food kind at half resolution with its
//! instance masks tinted over it and outlined (`tests/sim/docs/<kind>_masks.png`).
//!
//! Owns [`render_docs`]. Invariant: the images are deterministic (fixed seeds, neutral
//! appearance) so that regenerating them changes nothing unless the renderer does.

use crate::camera::png_io::{overlay, write_rgb};
use crate::camera::{CameraModel, Frame, Randomisation};
use crate::dataset::DatasetError;
use crate::scene::BowlWorld;
use lava_config::{FoodKind, WorldConfig};
use nalgebra::Point3;
use std::path::{Path, PathBuf};

/// Half-resolution copy of an RGB image (2x2 box filter).
pub fn half(rgb: &[u8], w: usize, h: usize) -> Vec<u8> {
    let (hw, hh) = (w / 2, h / 2);
    let mut out = Vec::with_capacity(hw * hh * 3);
    for y in 0..hh {
        for x in 0..hw {
            for c in 0..3 {
                let at = |dx: usize, dy: usize| rgb[((2 * y + dy) * w + 2 * x + dx) * 3 + c] as u16;
                out.push(((at(0, 0) + at(1, 0) + at(0, 1) + at(1, 1) + 2) / 4) as u8);
            }
        }
    }
    out
}

/// Writes the images into `out`; returns the files written.
pub fn render_docs(base: &WorldConfig, out: &Path) -> Result<Vec<PathBuf>, DatasetError> {
    std::fs::create_dir_all(out).map_err(|source| DatasetError::Io {
        path: out.to_path_buf(),
        source,
    })?;
    let mut files = Vec::new();
    for kind in FoodKind::ALL {
        let mut cfg = base.clone();
        cfg.food.kind = kind;
        cfg.food.depth = if kind.has_depth() { 0.04 } else { 0.0 };
        cfg.food.chunks = if kind.has_chunks() { 4 } else { 0 };
        let mut world = BowlWorld::new(&cfg)?;
        world.settle(100);
        let cam = CameraModel::new(&cfg.camera);
        let [x, y, z, _] = cfg.bowl.pose;
        let flange = cam.flange_looking_down(&Point3::new(x, y, z), 0.32, 0.0);
        let frame = Frame::capture(&world, &cam, &flange, &Randomisation::none());
        let (w, h) = (frame.width, frame.height);
        let path = out.join(format!("{}_masks.png", kind.name()));
        write_rgb(&path, w / 2, h / 2, &half(&overlay(&frame), w, h))?;
        files.push(path);
    }
    Ok(files)
}
