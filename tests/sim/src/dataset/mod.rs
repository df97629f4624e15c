//! Training datasets rendered from the simulated bowl world:
//! `lava-sim dataset --task scoopnet|targetnet|depthnet --n N --seed S --out DIR`.
//!
//! Owns [`Task`], [`sample`] (one seeded scene and frame per index), [`coco`] (COCO instance
//! JSON with run-length masks) and [`writer`] (the files, the progress bar).
//!
//! Layout of `DIR`: `images/000000.png`, ... (640x480 RGB) and
//! * scoopnet: `labels.csv` with `file,kind,primitive` (primitive `wide` or `deep`);
//! * targetnet: `annotations.json` in COCO format (categories `bowl`, `tofu`, `fruit`,
//!   `jelly`; one annotation per visible instance, but one per frame for jelly: the whole
//!   visible jelly region, every cube merged; `segmentation` as uncompressed RLE in
//!   column-major order, `bbox` `[x, y, w, h]`, `area` in pixels);
//! * depthnet: `labels.csv` with `file,kind,depth_h_m,fill_depth_m,part_eaten` (the measured food
//!   level, the configured fill, the paper's 0.02, 0.04 or 0.055 m, and 1 where the bowl was
//!   part-eaten before its picture: scoops taken out of the top, the rest settled).
//!
//! Invariants: sample `i` depends only on `(seed, i)` (so the same seed gives the same files,
//! and a larger `n` extends a smaller one); files are written only under `DIR`.

pub mod coco;
pub mod docs;
pub mod sample;
pub mod writer;

pub use writer::{write_dataset, DatasetError, DatasetReport};

/// Which network the dataset trains.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Task {
    /// Primitive class (wide or deep) per image.
    ScoopNet,
    /// Instance masks of the bowl and the chunks.
    TargetNet,
    /// Food level h per image.
    DepthNet,
}

impl Task {
    /// Parses `scoopnet`, `targetnet` or `depthnet`.
    pub fn parse(name: &str) -> Option<Task> {
        match name {
            "scoopnet" => Some(Task::ScoopNet),
            "targetnet" => Some(Task::TargetNet),
            "depthnet" => Some(Task::DepthNet),
            _ => None,
        }
    }

    /// Its name.
    pub fn name(self) -> &'static str {
        match self {
            Task::ScoopNet => "scoopnet",
            Task::TargetNet => "targetnet",
            Task::DepthNet => "depthnet",
        }
    }
}
